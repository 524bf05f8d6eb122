#!/usr/bin/env bash
# Runs every test: the packages' own (aic_ws/src/*/test) and the cross-package ones (tests/).
# Every test reserves a ROS domain of its own (conftest.py, aic_common/ros_domain.py), with discovery kept on
# this host, so tests and parallel runs never cross-talk; the run-level id below only covers set-up.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$ROOT"
# shellcheck disable=SC1091
source scripts/env.sh
export ROS_DOMAIN_ID=${ROS_DOMAIN_ID:-$(( 30 + $$ % 70 ))}
export ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST
export MPLBACKEND=Agg
echo "[test] ROS_DOMAIN_ID=$ROS_DOMAIN_ID" >&2
# The linter first (ruff.toml): a finding fails the run before the tests start.
echo "[test] ruff check" >&2
ruff check --quiet aic_ws/src tests scripts conftest.py
# Test directories hold helper modules next to the tests (pytest's importlib mode does not add them).
for dir in aic_ws/src/*/test tests; do PYTHONPATH=$ROOT/$dir:$PYTHONPATH; done
export PYTHONPATH
# A test (its fixtures included) that runs for 15 minutes is hung: the longest, a module's graph runs, take
# 1-2 minutes. It fails with every thread's stack, and the rest of the suite runs on.
exec python -m pytest -p no:cacheprovider --import-mode=importlib -q -rs --timeout=900 \
  aic_ws/src/*/test tests "$@"
