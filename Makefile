# The two entry points on a fresh machine: `make demo` and `make test`. Each sets everything up first.
SHELL := /bin/bash
EXP ?= elbow
CONTROLLERS ?=
SIM_PARAMS ?=
OUT ?= results/$(EXP)
# The results directories docs/results.md is generated from (make results-doc).
RESULTS ?= results/elbow results/elbow_flex_extend results/shoulder results/scapula results/arm_raise
RUN = source scripts/env.sh &&

.PHONY: setup test demo experiment video faults bench results-doc parameters-doc clean

setup:
	@scripts/setup_env.sh

test: setup
	@scripts/run_tests.sh

# The paper's elbow experiment with every controller: `make experiment` with EXP=elbow (a target-specific
# variable, so no recursive make).
demo: EXP = elbow
demo: experiment

experiment: setup
	@$(RUN) aic_ws/install/aic_experiments/lib/aic_experiments/run_experiment \
	  --experiment config/experiments/$(EXP).yaml --output $(OUT) \
	  $(if $(CONTROLLERS),--controllers $(CONTROLLERS)) $(foreach p,$(SIM_PARAMS),--sim-param $(p))

# The video and stills of a results directory again (make experiment renders them after the run), e.g.
# VIDEO_ARGS="--views front side".
video: setup
	@$(RUN) aic_ws/install/aic_render/lib/aic_render/render_experiment --results $(OUT) $(VIDEO_ARGS)

faults: setup
	@$(RUN) aic_ws/install/aic_experiments/lib/aic_experiments/run_faults --output results/faults

bench: setup
	@$(RUN) aic_ws/install/aic_experiments/lib/aic_experiments/run_bench --output results/bench $(BENCH_ARGS)

results-doc: setup
	@$(RUN) aic_ws/install/aic_analysis/lib/aic_analysis/results_doc $(RESULTS) --output docs/results.md

# docs/parameters.md from the nodes' parameter tables (tests/test_parameter_reference.py keeps it current).
parameters-doc: setup
	@$(RUN) aic_ws/install/aic_experiments/lib/aic_experiments/parameter_reference --output docs/parameters.md

clean:
	rm -rf aic_ws/build aic_ws/install aic_ws/log
