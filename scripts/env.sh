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
# and the processes writing to it stall (the sim's tick thread waited 1 s in a futex of the killed
# controller's port; eProsima/Fast-DDS#5469); over loopback UDP the graph runs on. It is also what two hosts
# use. Two settings, because rmw_fastrtps configures the transports itself under
# ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST (the suite's and the tools'): there it adds shared memory whatever
# FASTDDS_BUILTIN_TRANSPORTS says, and only the profile's UDP-only user-data locators keep it unused
# (config/fastdds_udp_only.xml; docs/notebook.md, "The stall in the suite's fault test").
export FASTDDS_BUILTIN_TRANSPORTS=${FASTDDS_BUILTIN_TRANSPORTS:-UDPv4}
export FASTRTPS_DEFAULT_PROFILES_FILE=${FASTRTPS_DEFAULT_PROFILES_FILE:-$_aic_root/config/fastdds_udp_only.xml}
unset _aic_root _aic_nounset
