from setuptools import find_packages, setup

package_name = 'aic_bags'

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
    description='MCAP bags of the graph: writing them as rosbag2 does, reading them into numpy (no rclpy).',
    license='Apache-2.0',
    tests_require=['pytest'],
)
