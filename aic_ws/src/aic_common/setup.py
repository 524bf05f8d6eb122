from setuptools import find_packages, setup

package_name = 'aic_common'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='AIC developers',
    maintainer_email='aic-dev@example.com',
    description='Shared pieces of the AIC nodes.',
    license='Apache-2.0',
    tests_require=['pytest'],
    entry_points={'console_scripts': [
        'component_container = aic_common.node.component_container:main',
    ]},
)
