from setuptools import find_packages, setup

package_name = 'aic_msc'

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
    description='Muscle stiffness control and the motor current controller.',
    license='Apache-2.0',
    tests_require=['pytest'],
    entry_points={
        'console_scripts': [
            'muscle_stiffness_controller = aic_msc.muscle_stiffness_controller:main',
            'motor_current_controller = aic_msc.motor_current_controller:main',
        ],
        # Composable nodes (aic_common.node.composition): one per node executable, under its name.
        'aic_common.components': [
            'muscle_stiffness_controller = aic_msc.muscle_stiffness_controller:MuscleStiffnessController',
            'motor_current_controller = aic_msc.motor_current_controller:MotorCurrentController',
        ],
    },
)
