"""Orchestration: tools that start the graph (scripts/launch_graph.sh) and measure it. run_experiment:
``experiment_runner`` (the run) and ``experiment_cli`` (its command line); run_bench: ``bench`` (the
measurement), ``bench_results`` (bench.json), ``bench_tables``, ``bench_figure`` and ``bench_cli``;
run_faults: ``fault_runner`` (the scenarios), ``fault_tables`` (faults.md's table) and ``fault_cli``;
``relay_chain`` and its node ``relay_chain_node`` (bench_relay). Shared by the tools: ``graph_tools``
(options, the results directory, an rclpy node, spinning) and ``processes`` (stopping a launcher's session,
the processes' CPU time from /proc). The analysis they end with is aic_analysis'."""
