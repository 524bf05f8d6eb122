from setuptools import find_packages, setup

package_name = 'aic_controller'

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
    description='Antagonist inhibition control, joint space control and the geometric model server.',
    license='Apache-2.0',
    tests_require=['pytest'],
    entry_points={
        'console_scripts': [
            'fit_muscle_polynomials = aic_controller.fit_muscle_polynomials:main',
            'geometric_model_server = aic_controller.geometric_model_server_node:main',
            'antagonist_inhibition = aic_controller.antagonist_inhibition_node:main',
            'joint_space_controller = aic_controller.joint_space_controller_node:main',
        ],
        # Composable nodes (aic_common.node.composition): one per node executable, under its name.
        'aic_common.components': [
            'geometric_model_server = aic_controller.geometric_model_server_node:GeometricModelServer',
            'antagonist_inhibition = aic_controller.antagonist_inhibition_node:AntagonistInhibitionNode',
            'joint_space_controller = aic_controller.joint_space_controller_node:JointSpaceControllerNode',
        ],
    },
)
