from glob import glob

from setuptools import find_packages, setup

package_name = 'kengoro_description'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    package_data={package_name: ['models/*.yaml']},
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/models', glob(package_name + '/models/*.yaml')),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='AIC developers',
    maintainer_email='aic-dev@example.com',
    description='Kengoro-like robot description and MJCF generators.',
    license='Apache-2.0',
    tests_require=['pytest'],
    entry_points={
        'console_scripts': [
            'generate_mjcf = kengoro_description.generate_mjcf:main',
            'report_model_error = kengoro_description.model_error:main',
        ],
    },
)
