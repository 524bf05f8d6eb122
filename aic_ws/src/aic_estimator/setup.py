from setuptools import find_packages, setup

package_name = 'aic_estimator'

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
    description='Joint-angle EKF from muscle lengths.',
    license='Apache-2.0',
    tests_require=['pytest'],
    entry_points={
        'console_scripts': [
            'joint_angle_ekf = aic_estimator.joint_angle_ekf_node:main',
            'muscle_model_learner = aic_estimator.muscle_model_learner_node:main',
        ],
        # Composable nodes (aic_common.node.composition): one per node executable, under its name.
        'aic_common.components': [
            'joint_angle_ekf = aic_estimator.joint_angle_ekf_node:JointAngleEkfNode',
            'muscle_model_learner = aic_estimator.muscle_model_learner_node:MuscleModelLearnerNode',
        ],
    },
)
