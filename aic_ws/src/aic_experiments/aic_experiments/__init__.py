"""Orchestration: tools that start the graph (scripts/launch_graph.sh) and measure it. ``experiment_runner``
(run_experiment), ``fault_runner`` (run_faults), ``bench`` (run_bench), ``relay_chain`` and its node
``relay_chain_node`` (bench_relay). The analysis they end with is aic_analysis'."""
