from setuptools import find_packages, setup

package_name = 'aic_experiments'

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
    description='Experiment runner, fault scenarios and the benchmark: start graphs and measure them.',
    license='Apache-2.0',
    tests_require=['pytest'],
    entry_points={
        'console_scripts': [
            'run_experiment = aic_experiments.experiment_cli:main',
            'run_faults = aic_experiments.fault_cli:main',
            'run_bench = aic_experiments.bench_cli:main',
            'bench_relay = aic_experiments.relay_chain_node:main',
            'relay_chain = aic_experiments.relay_chain:main',
            'profile_steps = aic_experiments.profile_steps:main',
            'cdr_bench = aic_experiments.cdr_bench:main',
            'parameter_reference = aic_experiments.parameter_reference:main',
        ],
        # Composable nodes (aic_common.node.composition): one per node executable, under its name.
        'aic_common.components': [
            'bench_relay = aic_experiments.relay_chain_node:BenchRelay',
        ],
    },
)
