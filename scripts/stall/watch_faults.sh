#!/bin/bash
# N runs of run_faults (the scenarios of tests/test_faults.py), each watched by watch_faults.py; then the table
# of stall_table.py. Extra run_faults options in FAULT_ARGS (e.g. "--sched-priority 50").
# usage: scripts/stall/watch_faults.sh N OUTPUT_DIR
set -eu
here=$(cd "$(dirname "$0")" && pwd)
source "$here/../env.sh"
export ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST
for i in $(seq 1 "$1"); do
  d=$2/$(date +%H%M%S)
  mkdir -p "$d"
  python "$here/watch_faults.py" "$d/out" "$d/watch.jsonl" &
  watcher=$!
  timeout 300 "$AIC_ROOT/aic_ws/install/aic_experiments/lib/aic_experiments/run_faults" ${FAULT_ARGS:-} \
    --scenarios motor_current_controller muscle_stiffness_controller --control-rate 250 --settle 3 --outage 4 \
    --recover 6 --output "$d/out" > "$d/stdout.log" 2>&1 || echo "run $d failed" >&2
  wait $watcher
done
python "$here/stall_table.py" "$2"
