"""Analysis of the graph's recordings (the bags read with aic_bags): ``experiment`` (experiment files), one
module per job of analyze_experiment: ``metrics`` (numbers from the bags), ``reports`` (the summary's
Markdown tables and text), ``figures`` (matplotlib) and ``cli`` (the command, ``run_analysis``); and
``compare``, ``results_doc``, ``fault_metrics`` and the offline studies. No module imports rclpy."""
