from setuptools import find_packages, setup

package_name = 'aic_analysis'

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
    description='Experiment files, metrics, summaries and figures from the bags (no rclpy).',
    license='Apache-2.0',
    tests_require=['pytest'],
    entry_points={'console_scripts': [
        'analyze_experiment = aic_analysis.cli:main',
        'compare_results = aic_analysis.compare:main',
        'results_doc = aic_analysis.results_doc:main',
        'ekf_noise = aic_analysis.ekf_noise:main',
        'rest_swing = aic_analysis.rest_swing:main',
        'pullup_bound = aic_analysis.pullup_bound:main',
        'model_error_doc = aic_analysis.model_error_doc:main',
    ]},
)
