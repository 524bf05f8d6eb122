#!/bin/bash
# N runs of run_faults with the arguments of tests/test_faults.py, each watched by watch_outage.py, the sim's
# ticks traced (tick_trace/sitecustomize.py); then the table of outage_table.py. Measurement for
# docs/notebook.md, "The stall in the suite's fault test" (2026-12-22); not run by the suite.
# usage: scripts/stall/watch_outage.sh N OUTPUT_DIR   (ROS_DOMAIN_ID: the caller's, e.g. 81-89)
#   STALL_TRANSPORT=shm  without config/fastdds_udp_only.xml: rmw_fastrtps's LOCALHOST transports, shared
#                        memory included (the suite before 2026-12-22); default udp, scripts/env.sh's
#   STALL_BUSY=K         K Python busy loops (one core each) for the whole of every run: a controlled load
set -eu
here=$(cd "$(dirname "$0")" && pwd)
source "$here/../env.sh"
export ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST
[[ ${STALL_TRANSPORT:-udp} == shm ]] && unset FASTRTPS_DEFAULT_PROFILES_FILE
for i in $(seq 1 "$1"); do
  d=$2/$(date +%H%M%S)
  mkdir -p "$d/ticks"
  busy=()
  for _ in $(seq 1 "${STALL_BUSY:-0}"); do python -c 'while True: pass' & busy+=($!); done
  echo "{\"transport\": \"${STALL_TRANSPORT:-udp}\", \"busy\": ${STALL_BUSY:-0}, \"loadavg\": \"$(cat /proc/loadavg)\"}" \
    > "$d/variant.json"
  marker=$(python -c 'import uuid; print(uuid.uuid4().hex)')
  python "$here/watch_outage.py" "$marker" "$d/out" "$d/watch.jsonl" &
  watcher=$!
  AIC_WATCH_MARKER=$marker AIC_TICK_TRACE_DIR=$d/ticks PYTHONPATH=$here/tick_trace:$PYTHONPATH \
    timeout 400 "$AIC_ROOT/aic_ws/install/aic_experiments/lib/aic_experiments/run_faults" \
    --scenarios motor_current_controller muscle_stiffness_controller controllers --control-rate 250 \
    --settle 3 --outage 4 --recover 6 --output "$d/out" > "$d/stdout.log" 2>&1 || echo "run $d failed" >&2
  wait $watcher
  for pid in "${busy[@]}"; do kill "$pid"; done
  python "$here/outage_table.py" "$d" | tail -n 3
done
