# Source this file to get the project's environment: the virtual environment, the ROS wheels' ament
# prefix and the built workspace.   . scripts/env.sh
_aic_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# shellcheck disable=SC1091
. "${AIC_VENV:-$_aic_root/.venv}/bin/activate"
export AMENT_PREFIX_PATH=$VIRTUAL_ENV${AMENT_PREFIX_PATH:+:$AMENT_PREFIX_PATH}
export CMAKE_PREFIX_PATH=$VIRTUAL_ENV${CMAKE_PREFIX_PATH:+:$CMAKE_PREFIX_PATH}
# colcon's setup scripts read unset variables; relax nounset while sourcing them.
_aic_nounset=$(set +o | grep nounset); set +u
# shellcheck disable=SC1091
. "$_aic_root/aic_ws/install/setup.bash"
eval "$_aic_nounset"
export AIC_ROOT=$_aic_root
# Fast DDS over UDP only, no shared memory: a node killed with SIGKILL leaves its shared-memory port behind
# and the processes writing to it stall for seconds (measured: the sim stopped publishing for more than
# 2.5 s after the current controller was killed; eProsima/Fast-DDS#5469); over loopback UDP the graph runs
# on. It is also what two hosts use. Set FASTDDS_BUILTIN_TRANSPORTS=DEFAULT to get shared memory back.
export FASTDDS_BUILTIN_TRANSPORTS=${FASTDDS_BUILTIN_TRANSPORTS:-UDPv4}
unset _aic_root _aic_nounset
