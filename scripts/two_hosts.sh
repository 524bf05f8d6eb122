#!/usr/bin/env bash
# Run the graph on two hosts, as between the robot and its PC: two network namespaces of this machine
# joined by a veth pair, so that every message between the sim and the controllers crosses a network link:
#   scripts/two_hosts.sh [--experiment FILE] [--controller jaic|jaic_intent|jaic_load|jaic_ls|jaic_predict|maic|msc|jsc] [--output DIR] [--subnet A.B.C]
# Robot: namespace aic_robot_<pid>, eth0 at A.B.C.1, runs muscle_driver_sim.
# PC: namespace aic_pc_<pid>, eth0 at A.B.C.2, runs every controller node, the MCAP recorder and
#   run_experiment, which sends the experiment's target postures, starts the sim and stops the graph.
# Lockstep. Defaults: tests/experiments/short_elbow.yaml, jaic, results/two_hosts, subnet 10.213.77 (a /24;
# the addresses exist only inside the two namespaces, so they clash with nothing outside them).
# Results as with run_experiment (the bag is recorded on the PC side); the node logs are in DIR/logs.
# Discovery: Fast DDS's SPDP multicast (239.255.0.1) over the veth, ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET;
# no ROS_STATIC_PEERS needed. Transport: UDPv4 only (FASTDDS_BUILTIN_TRANSPORTS): both namespaces share one
# kernel and /dev/shm, so Fast DDS takes the other host for a local one and its default shared-memory
# transport would not carry the samples across (measured: discovery but no data).
# On exit (the end, an error, Ctrl-C, SIGTERM) every process left in either namespace is stopped and both
# namespaces are deleted. Needs network namespaces (root with CAP_SYS_ADMIN and CAP_NET_ADMIN:
# scripts/netns_probe.sh tries to make one) and ip (iproute2).
set -uo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
die() { echo "two_hosts: $*" >&2; exit 2; }

# Second role: run_experiment, in the PC's namespace, starts this script as its graph launcher with
# launch_graph.sh's arguments; it starts the sim in the robot's namespace and the rest here.
if [[ -n ${AIC_TWO_HOSTS_ROBOT_NETNS:-} ]]; then
    # Background jobs of a script ignore SIGINT, so the launchers are stopped with SIGTERM.
    ip netns exec "$AIC_TWO_HOSTS_ROBOT_NETNS" "$here/launch_graph.sh" --nodes sim "$@" &
    robot_launcher=$!
    "$here/launch_graph.sh" --nodes controllers,mcap_recorder "$@" &
    pc_launcher=$!
    trap 'kill -TERM $robot_launcher $pc_launcher 2>/dev/null' INT TERM
    wait -n $robot_launcher $pc_launcher   # a stop request, or one side ended on its own (a node died)
    kill -TERM $robot_launcher $pc_launcher 2>/dev/null
    wait $robot_launcher; robot_status=$?
    wait $pc_launcher; pc_status=$?
    exit $((robot_status || pc_status))
fi

usage() { sed -n '2,17p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; }
experiment=$here/../tests/experiments/short_elbow.yaml controller=jaic output='' subnet=10.213.77
while (($#)); do
    case $1 in
        --experiment) experiment=${2:?--experiment needs a file}; shift 2 ;;
        --controller) controller=${2:?--controller needs a value}; shift 2 ;;
        --output) output=${2:?--output needs a directory}; shift 2 ;;
        --subnet) subnet=${2:?--subnet needs A.B.C}; shift 2 ;;
        -h|--help) usage; exit 0 ;;
        *) usage >&2; die "unknown argument '$1'" ;;
    esac
done
[[ $subnet =~ ^([0-9]{1,3}\.){2}[0-9]{1,3}$ ]] || die "--subnet must be the first three numbers of a /24, got '$subnet'"
# Tried, not guessed from the user id: root in a default Docker container cannot make them either.
reason=$("$here/netns_probe.sh") || die "$reason"
command -v ip >/dev/null || die "needs ip (iproute2) for the namespaces and the veth pair"
# shellcheck disable=SC1091
. "$here/env.sh"
output=${output:-$AIC_ROOT/results/two_hosts}
robot_netns=aic_robot_$$ pc_netns=aic_pc_$$ robot_ip=$subnet.1 pc_ip=$subnet.2
stop_timeout=${AIC_STOP_TIMEOUT:-30}
runner=''

alive() { kill -0 "$1" 2>/dev/null; }

remove_host() {
    local netns=$1 pids deadline
    [[ -e /run/netns/$netns ]] || return 0
    pids=$(ip netns pids "$netns")
    if [[ -n $pids ]]; then
        echo "two_hosts: stopping what is left in $netns: $(echo "$pids" | tr '\n' ' ')" >&2
        # shellcheck disable=SC2086  # one pid per word
        kill -TERM $pids 2>/dev/null
        deadline=$((SECONDS + 5))
        while [[ -n $(ip netns pids "$netns") ]] && ((SECONDS < deadline)); do sleep 0.1; done
        # shellcheck disable=SC2046
        kill -KILL $(ip netns pids "$netns") 2>/dev/null
    fi
    ip netns del "$netns" || echo "two_hosts: could not delete the namespace $netns" >&2
}

cleanup() {
    trap '' INT TERM   # the clean-up runs to the end
    local deadline
    if [[ -n $runner ]] && alive "$runner"; then
        # Ctrl-C lets run_experiment stop its graph in order and finish the bag.
        kill -INT "$runner"
        deadline=$((SECONDS + stop_timeout))
        while alive "$runner" && ((SECONDS < deadline)); do sleep 0.1; done
    fi
    remove_host "$pc_netns"
    remove_host "$robot_netns"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

# The hosts and the cable. Deleting a namespace deletes its end of the veth, and so the pair.
ip netns add "$robot_netns" || die "cannot create the namespace $robot_netns"
ip netns add "$pc_netns" || die "cannot create the namespace $pc_netns"
ip link add name eth0 netns "$robot_netns" type veth peer name eth0 netns "$pc_netns" || die "cannot create the veth pair"
for host in "$robot_netns $robot_ip" "$pc_netns $pc_ip"; do
    read -r netns ip_address <<<"$host"
    ip -n "$netns" addr add "$ip_address/24" dev eth0 &&
        ip -n "$netns" link set lo up &&
        ip -n "$netns" link set eth0 up &&
        # Fast DDS picks the interface of its multicast itself; anything that leaves that to the routing
        # table needs this route, the namespace having no default route.
        ip -n "$netns" route add 224.0.0.0/4 dev eth0 ||
        die "cannot set up the network of $netns"
done
echo "two_hosts: robot $robot_netns ($robot_ip, muscle_driver_sim), PC $pc_netns ($pc_ip, controllers," \
     "recorder, run_experiment), ROS_DOMAIN_ID=${ROS_DOMAIN_ID:-0}"

export ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET FASTDDS_BUILTIN_TRANSPORTS=UDPv4
unset ROS_LOCALHOST_ONLY
mkdir -p "$output" || die "cannot create $output"
# Job control while starting it: run_experiment gets a process group of its own, where it can get SIGINT
# (a script's background jobs ignore it), and a terminal Ctrl-C reaches only this script, which forwards
# it once. Off again afterwards, so that bash does not report the job's end.
set -m
ip netns exec "$pc_netns" env AIC_TWO_HOSTS_ROBOT_NETNS="$robot_netns" \
    "$AIC_ROOT/aic_ws/install/aic_experiments/lib/aic_experiments/run_experiment" --experiment "$experiment" \
    --controllers "$controller" --output "$output" --launcher "$here/two_hosts.sh" &
runner=$!
set +m
wait $runner
status=$?
runner=''
read -r rx_bytes rx_packets tx_bytes tx_packets < <(ip netns exec "$pc_netns" sh -c \
    'cd /sys/class/net/eth0/statistics && cat rx_bytes rx_packets tx_bytes tx_packets | tr "\n" " "')
echo "two_hosts: the PC's eth0 received $rx_bytes bytes in $rx_packets packets and sent $tx_bytes bytes in" \
     "$tx_packets packets"
exit $status
