from setuptools import find_packages, setup

package_name = 'kengoro_sim'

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
    description='MuJoCo-backed stand-in for the muscle-module drivers.',
    license='Apache-2.0',
    tests_require=['pytest'],
    entry_points={
        'console_scripts': [
            'muscle_driver_sim = kengoro_sim.muscle_driver_sim_node:main',
        ],
        # Composable nodes (aic_common.node.composition): one per node executable, under its name.
        'aic_common.components': [
            'muscle_driver_sim = kengoro_sim.muscle_driver_sim_node:MuscleDriverSimNode',
        ],
    },
)
