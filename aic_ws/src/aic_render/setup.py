from setuptools import find_packages, setup

package_name = 'aic_render'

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
    description='The robot drawn with its wires coloured by tension: experiment videos and stills from the '
                'bags, the live viewer of the sim (no rclpy).',
    license='Apache-2.0',
    tests_require=['pytest'],
    entry_points={'console_scripts': [
        'render_experiment = aic_render.cli:main',
    ]},
)
