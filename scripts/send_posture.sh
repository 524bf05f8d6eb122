#!/usr/bin/env bash
# Send one target posture to the running graph (degrees):
#   scripts/send_posture.sh elbow_pitch=-45 [joint=deg ...] [--at SIM_SECONDS] [--timeout S]
# Uses the installed aic_tools send_posture; set ROS_DOMAIN_ID like the graph's.
set -eo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
# shellcheck disable=SC1091
. "$here/env.sh"
exe=$AIC_ROOT/aic_ws/install/aic_tools/lib/aic_tools/send_posture
if [[ -x $exe ]]; then
    exec "$exe" "$@"
fi
# Not built yet: run from the source tree.
exec env PYTHONPATH="$AIC_ROOT/aic_ws/src/aic_tools${PYTHONPATH:+:$PYTHONPATH}" python -m aic_tools.send_posture_node "$@"
