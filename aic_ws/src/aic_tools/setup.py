from setuptools import find_packages, setup

package_name = 'aic_tools'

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
    description='Runtime tools next to the graph: MCAP recorder and posture sender.',
    license='Apache-2.0',
    tests_require=['pytest'],
    entry_points={
        'console_scripts': [
            'mcap_recorder = aic_tools.mcap_recorder_node:main',
            'send_posture = aic_tools.send_posture_node:main',
        ],
        # Composable nodes (aic_common.node.composition): one per node executable, under its name.
        'aic_common.components': [
            'mcap_recorder = aic_tools.mcap_recorder_node:McapRecorder',
        ],
    },
)
