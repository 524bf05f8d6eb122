#!/usr/bin/env bash
# Start the AIC graph and keep it in the foreground until Ctrl-C / SIGTERM:
#   scripts/launch_graph.sh --model elbow --controller jaic|jaic_intent|jaic_load|jaic_ls|jaic_ff|jaic_predict|maic|msc|jsc [--mode realtime|lockstep]
#                           [--record FILE.mcap] [--sim-param name:=value ...] [--recorder-param name:=value ...]
#                           [--param name:=value ...] [--controller-param name:=value ...]
#                           [--controller-remap from:=to ...] [--nodes LIST]
#                           [--keep-going] [--viewer] [--layout composed|separate] [--compose]
#                           [--container NAME=NODE,NODE,...] [--own-node COMPONENT ...]
# --param sets a parameter of every node (e.g. sched_priority:=80), --sim-param one of the sim,
# --controller-param one of the controller node (antagonist_inhibition, or joint_space_controller for jsc);
# a node's own (--sim-param, --controller-param, ...) wins over --param. --controller-remap remaps a topic
# of the controller node (rcl's -r): /estimated_joint_states:=/ground_truth/joint_states gives the rule the
# sim's true joint angles, a diagnostic that separates the estimate from the decision (no robot has them).
# Nodes: muscle_driver_sim, joint_angle_ekf, geometric_model_server, antagonist_inhibition (mode from
# --controller) or joint_space_controller (jsc), muscle_stiffness_controller (not for jsc),
# motor_current_controller, and mcap_recorder with --record.
# --nodes starts only part of the graph (the rest runs elsewhere, e.g. on another host): a comma-separated
# list of node names and the groups sim (muscle_driver_sim) and controllers (every other node but the
# recorder); mcap_recorder starts only with --record. Without it every node starts. --controller is not
# needed when no controller-side node is selected (--nodes sim on the robot). Each runs from
# $AIC_INSTALL_DIR/<pkg>/lib/<pkg>/<exe> (default aic_ws/install) with config/<node>.yaml; its output goes
# to $AIC_LOG_DIR/<node>.log (default results/logs/<model>_<controller>_<time>).
# On Ctrl-C / SIGTERM every node gets SIGINT, then SIGKILL after $AIC_STOP_TIMEOUT s (default 10); exit 0.
# If a node exits on its own, the others are stopped the same way and the script exits 1 naming the node;
# with --keep-going the others run on (fault tests kill and restart nodes; the first line of each node's
# log is its command line, for a restart) until Ctrl-C / SIGTERM or until every node has exited.
# --viewer opens MuJoCo's passive viewer on the sim (needs a display), wires coloured by tension.
# --container NAME=NODE,NODE,... runs those nodes (names as for --nodes, groups included; those not in this
# graph are left out) in one process, aic_common's component_container, on one executor; its output goes
# to NAME.log, and a signal, a crash or a kill of the container is one for all its nodes. Repeatable; a
# node in none runs alone. --layout composed (the default; --compose says it too) is the layout chosen by
# measurement (docs/composition.md): --container controllers=joint_angle_ekf,
# antagonist_inhibition,joint_space_controller,muscle_stiffness_controller,motor_current_controller,
# geometric_model_server (the sim apart, as a robot's drivers are another machine; the learner and the
# recorder apart). --layout separate runs every node in its own process. $AIC_LAYOUT (composed or
# separate) replaces the default, e.g. to run the test suite in the other layout; with --container and
# no --layout the nodes not named run alone.
# --own-node COMPONENT adds a node of your own, a class given as package.module:Class (README, "Your own
# controller"), with robot_model, lockstep and every --param: in the first container (the controllers'
# of --layout composed), or alone in a container of its own; its log is own_node_<n>.log when alone.
# Repeatable.
# --learn FILE also starts muscle_model_learner (writes each accepted model to FILE) and has the EKF and the
# antagonist inhibition take its models (model_update_period). With --record or --learn the sim starts once
# the recorder or the learner is subscribed (start_wait_for), and in lockstep the sim never runs more than
# RECORDER_WINDOW_TICKS ahead of what the recorder holds (recorder_progress_topic); --polynomial-file FILE
# starts every model user from FILE (a learned model) instead of config/muscle_polynomials/<model>.yaml;
# --learner-param sets one of the learner's parameters.
set -uo pipefail

usage() { sed -n '2,47p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; }
die() { echo "launch_graph: $*" >&2; exit 2; }

# The container of --layout composed: the tick path's controllers and the geometric model server.
composed_default=joint_angle_ekf,antagonist_inhibition,joint_space_controller,muscle_stiffness_controller,motor_current_controller,geometric_model_server
model=elbow controller='' mode=realtime record='' sim_params=() recorder_params=() node_params=() nodes=''
layout='' keep_going=0 learn='' polynomials='' learner_params=() controller_params=() containers=() own_nodes=()
while (($#)); do
    case $1 in
        --model) model=${2:?--model needs a value}; shift 2 ;;
        --controller) controller=${2:?--controller needs a value}; shift 2 ;;
        --mode) mode=${2:?--mode needs a value}; shift 2 ;;
        --record) record=${2:?--record needs a file}; shift 2 ;;
        --nodes) nodes=${2:?--nodes needs a comma-separated list}; shift 2 ;;
        --sim-param) [[ ${2:-} == *:=* ]] || die "--sim-param needs name:=value, got '${2:-}'"
                     sim_params+=(-p "$2"); shift 2 ;;
        --recorder-param) [[ ${2:-} == *:=* ]] || die "--recorder-param needs name:=value, got '${2:-}'"
                          recorder_params+=(-p "$2"); shift 2 ;;
        --param) [[ ${2:-} == *:=* ]] || die "--param needs name:=value, got '${2:-}'"
                 node_params+=(-p "$2"); shift 2 ;;
        --controller-param) [[ ${2:-} == *:=* ]] || die "--controller-param needs name:=value, got '${2:-}'"
                            controller_params+=(-p "$2"); shift 2 ;;
        --controller-remap) [[ ${2:-} == ?*:=?* ]] || die "--controller-remap needs from:=to, got '${2:-}'"
                            controller_params+=(-r "$2"); shift 2 ;;
        --keep-going) keep_going=1; shift ;;
        --learn) learn=${2:?--learn needs a file}; shift 2 ;;
        --polynomial-file) polynomials=${2:?--polynomial-file needs a file}; shift 2 ;;
        --learner-param) [[ ${2:-} == *:=* ]] || die "--learner-param needs name:=value, got '${2:-}'"
                         learner_params+=(-p "$2"); shift 2 ;;
        --viewer) sim_params+=(-p viewer:=true); shift ;;
        --container) [[ ${2:-} == ?*=?* ]] || die "--container needs NAME=NODE,NODE,..., got '${2:-}'"
                     containers+=("$2"); shift 2 ;;
        --compose) layout=composed; shift ;;
        --own-node) own_nodes+=("${2:?--own-node needs package.module:Class}"); shift 2 ;;
        --layout) layout=${2:?--layout needs composed or separate}; shift 2 ;;
        -h|--help) usage; exit 0 ;;
        *) usage >&2; die "unknown argument '$1'" ;;
    esac
done
controller_nodes=(joint_angle_ekf geometric_model_server antagonist_inhibition joint_space_controller
                  muscle_stiffness_controller motor_current_controller muscle_model_learner)
# node_list OPTION LIST: the node names of a comma-separated LIST of names and groups, between commas
# (',a,b,'), for matching.
node_list() {
    local option=$1 name list=''
    IFS=, read -r -a wanted <<<"$2"
    for name in "${wanted[@]}"; do
        case " sim controllers muscle_driver_sim mcap_recorder ${controller_nodes[*]} " in
            *" $name "*) ;;
            *) die "$option: unknown node or group '$name'" ;;
        esac
        case $name in
            sim) list+=,muscle_driver_sim ;;
            controllers) list+=$(printf ',%s' "${controller_nodes[@]}") ;;
            *) list+=,$name ;;
        esac
    done
    echo "$list,"
}
# The selected node names between commas; empty: the whole graph.
selected=''
[[ -n $nodes ]] && { selected=$(node_list --nodes "$nodes") || exit 2; }
# --layout composed adds its container to those of --container; without either, $AIC_LAYOUT chooses.
[[ -n $layout || ${#containers[@]} -gt 0 ]] || layout=${AIC_LAYOUT:-composed}
case ${layout:-separate} in
    separate) ;;
    composed) containers+=("controllers=$composed_default") ;;
    *) die "--layout (and AIC_LAYOUT) must be composed or separate, not '$layout'" ;;
esac
# The container of each node that runs in one, and the containers in the order given.
declare -A container_of=()
container_names=()
for entry in "${containers[@]}"; do
    container=${entry%%=*}
    [[ $container =~ ^[A-Za-z_][A-Za-z0-9_]*$ ]] || die "--container: '$container' is no name (letters, digits, _)"
    for known in "${container_names[@]}"; do [[ $known != "$container" ]] || die "--container $container given twice"; done
    case " muscle_driver_sim mcap_recorder ${controller_nodes[*]} " in
        *" $container "*) die "--container: '$container' is a node's name; name the container otherwise" ;;
    esac
    container_names+=("$container")
    members=$(node_list --container "${entry#*=}") || exit 2
    IFS=, read -r -a member_list <<<"${members#,}"
    for name in "${member_list[@]}"; do
        [[ -z ${container_of[$name]:-} ]] || die "--container: $name is in ${container_of[$name]} and $container"
        container_of[$name]=$container
    done
done
is_selected() { [[ -z $selected || $selected == *",$1,"* ]]; }
needs_controller=0
for name in "${controller_nodes[@]}"; do is_selected "$name" && needs_controller=1; done
if ((needs_controller)) || [[ -n $controller ]]; then
    case $controller in jaic|jaic_intent|jaic_load|jaic_ls|jaic_ff|jaic_predict|maic|msc|jsc) ;; *) usage >&2; die "--controller must be jaic, jaic_intent, jaic_load, jaic_ls, jaic_ff, jaic_predict, maic, msc or jsc" ;; esac
fi
case $mode in realtime) lockstep=false ;; lockstep) lockstep=true ;; *) die "--mode must be realtime or lockstep" ;; esac

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
# shellcheck disable=SC1091
. "$here/env.sh"
install_dir=${AIC_INSTALL_DIR:-$AIC_ROOT/aic_ws/install}
config_dir=$AIC_ROOT/config
log_dir=${AIC_LOG_DIR:-$AIC_ROOT/results/logs/${model}_${controller:-sim}_$(date +%Y%m%d_%H%M%S)}
stop_timeout=${AIC_STOP_TIMEOUT:-10}
mkdir -p "$log_dir" || die "cannot create log dir $log_dir"
polynomials=${polynomials:-$config_dir/muscle_polynomials/$model.yaml}
[[ -f $polynomials ]] || echo "launch_graph: warning: no polynomial file $polynomials" >&2
# The learner's decision period: one value for the learner and every node that takes its models.
model_updates=''
if [[ -n $learn ]]; then
    mkdir -p "$(dirname "$learn")" && learn=$(cd "$(dirname "$learn")" && pwd)/$(basename "$learn")
    model_updates="-p model_update_period:=0.1"
fi
if [[ -n $record ]]; then
    mkdir -p "$(dirname "$record")" && record=$(cd "$(dirname "$record")" && pwd)/$(basename "$record")
fi

# The sim starts once it sees these subscribed (a --sim-param start_wait_for overrides): the recorder on every
# per-tick topic, so the bag holds every tick; the learner on its inputs, of which it must not miss one in
# lockstep (a lost vision frame left its first decision slot open and the graph waiting for it).
start_wait_for=()
[[ -n $record ]] && start_wait_for+=(mcap_recorder)
[[ -n $learn ]] && start_wait_for+=(muscle_model_learner@/muscle_states muscle_model_learner@/vision/joint_states)
sim_start=''
((${#start_wait_for[@]})) && sim_start="-p start_wait_for:=$(IFS=,; echo "${start_wait_for[*]}")"
# In lockstep the recorder is in the handshake: the sim holds its next tick while the recorder is too far
# behind (RECORDER_WINDOW_TICKS, aic_common.node.qos), so the bag holds every tick however loaded the machine is.
[[ -n $record && $lockstep == true ]] && sim_start+=" -p recorder_progress_topic:=/mcap_recorder/recorded"

# name|package|executable|extra arguments (one word each)
specs=()
[[ -n $record ]] && specs+=("mcap_recorder|aic_tools|mcap_recorder|-p lockstep:=$lockstep -p output:=$record ${recorder_params[*]}")
specs+=("muscle_driver_sim|kengoro_sim|muscle_driver_sim|-p lockstep:=$lockstep $sim_start ${sim_params[*]}")
specs+=("joint_angle_ekf|aic_estimator|joint_angle_ekf|-p lockstep:=$lockstep -p polynomial_file:=$polynomials $model_updates")
[[ -n $learn ]] && specs+=("muscle_model_learner|aic_estimator|muscle_model_learner|-p lockstep:=$lockstep -p polynomial_file:=$polynomials $model_updates -p learned_model_file:=$learn ${learner_params[*]}")
specs+=("geometric_model_server|aic_controller|geometric_model_server|-p lockstep:=$lockstep")
if [[ $controller == jsc ]]; then
    specs+=("joint_space_controller|aic_controller|joint_space_controller|-p lockstep:=$lockstep -p polynomial_file:=$polynomials ${controller_params[*]}")
else
    specs+=("antagonist_inhibition|aic_controller|antagonist_inhibition|-p lockstep:=$lockstep -p mode:=$controller -p polynomial_file:=$polynomials $model_updates ${controller_params[*]}")
    specs+=("muscle_stiffness_controller|aic_msc|muscle_stiffness_controller|-p lockstep:=$lockstep")
fi
specs+=("motor_current_controller|aic_msc|motor_current_controller|-p lockstep:=$lockstep")

all_specs=("${specs[@]}") specs=()
for spec in "${all_specs[@]}"; do
    is_selected "${spec%%|*}" && specs+=("$spec")
done
# A node of the user's: no package of ours, the component given as it is.
for index in "${!own_nodes[@]}"; do
    specs+=("own_node_$((index + 1))||${own_nodes[$index]}|-p lockstep:=$lockstep")
    ((${#container_names[@]})) && container_of[own_node_$((index + 1))]=${container_names[0]}
done
((${#specs[@]} > 0)) || die "--nodes '$nodes' selects no node of the ${controller:-} graph"

container_executable=$install_dir/aic_common/lib/aic_common/component_container
missing=()
for spec in "${specs[@]}"; do
    IFS='|' read -r name pkg exe _ <<<"$spec"
    [[ -z $pkg || -x $install_dir/$pkg/lib/$pkg/$exe ]] || missing+=("$install_dir/$pkg/lib/$pkg/$exe")
done
((${#container_names[@]} == 0 && ${#own_nodes[@]} == 0)) || [[ -x $container_executable ]] ||
    missing+=("$container_executable")
((${#missing[@]} == 0)) || die "not built (run the workspace build first): ${missing[*]}"

# Job control: every node gets its own process group, so a terminal Ctrl-C reaches only this script,
# which then stops each node once (a second SIGINT could interrupt a node's clean-up).
set -m
declare -A node_of_pid=() log_of_pid=()
stop_requested=0
trap 'stop_requested=1' INT TERM

# The arguments of a node: its params file, the robot, every node's parameters, then its own (the last
# value of a parameter wins: --sim-param over --param).
node_arguments() {
    local name=$1 extra=$2
    args=(--ros-args)
    [[ -f $config_dir/$name.yaml ]] && args+=(--params-file "$config_dir/$name.yaml")
    args+=(-p "robot_model:=$model" "${node_params[@]}")
    # shellcheck disable=SC2206  # extra holds whitespace-free words by construction
    args+=($extra)
}
# start NAME COMMAND...: in the background, output to NAME.log (its first line the command, for a restart).
start() {
    local name=$1 log=$log_dir/$1.log
    shift
    echo "$*" >"$log"
    "$@" >>"$log" 2>&1 &
    node_of_pid[$!]=$name
    log_of_pid[$!]=$log
}
declare -A container_args=() container_members=()
for spec in "${specs[@]}"; do
    IFS='|' read -r name pkg exe extra <<<"$spec"
    node_arguments "$name" "$extra"
    container=${container_of[$name]:-}
    if [[ -n $container ]]; then
        container_args[$container]+=" --node $exe ${args[*]} --"
        container_members[$container]+=" $name"
        continue
    fi
    if [[ -z $pkg ]]; then      # a node of the user's, alone: a container of one
        start "$name" "$container_executable" --node "$exe" "${args[@]}"
    else
        start "$name" "$install_dir/$pkg/lib/$pkg/$exe" "${args[@]}"
    fi
    echo "launch_graph: started $name (pid $!), log ${log_of_pid[$!]}"
done
for container in "${container_names[@]}"; do
    [[ -n ${container_args[$container]:-} ]] || continue     # none of its nodes is in this graph
    # shellcheck disable=SC2206  # whitespace-free words by construction
    start "$container" "$container_executable" ${container_args[$container]}
    echo "launch_graph: started $container (pid $!), log ${log_of_pid[$!]}: container of${container_members[$container]}"
done
echo "launch_graph: ${controller:+$controller }graph of $model in $mode mode running${nodes:+ (nodes $nodes)}; Ctrl-C to stop"

alive() { kill -0 "$1" 2>/dev/null; }

stop_all() {
    local pid deadline
    for pid in "${!node_of_pid[@]}"; do
        alive "$pid" && kill -INT -- "-$pid" 2>/dev/null
    done
    deadline=$((SECONDS + stop_timeout))
    for pid in "${!node_of_pid[@]}"; do
        while alive "$pid" && ((SECONDS < deadline)); do sleep 0.1; done
        if alive "$pid"; then
            echo "launch_graph: ${node_of_pid[$pid]} did not stop within ${stop_timeout} s; killing it" >&2
            kill -KILL -- "-$pid" 2>/dev/null
        fi
        wait "$pid" 2>/dev/null
    done
}

failed=''
while :; do
    exited=''
    wait -n -p exited "${!node_of_pid[@]}"
    status=$?
    ((stop_requested)) && break
    if [[ -n $exited ]] && ((keep_going)); then
        echo "launch_graph: node ${node_of_pid[$exited]} exited with status $status; the others run on" >&2
        unset "node_of_pid[$exited]"
        ((${#node_of_pid[@]})) || break
        continue
    fi
    if [[ -n $exited ]]; then
        failed=${node_of_pid[$exited]}
        echo "launch_graph: node $failed exited on its own with status $status; stopping the others" >&2
        echo "launch_graph: last lines of ${log_of_pid[$exited]}:" >&2
        tail -n 15 "${log_of_pid[$exited]}" >&2
        unset "node_of_pid[$exited]"
        break
    fi
done
trap '' INT TERM   # the stop sequence runs to the end
stop_all
if [[ -n $failed ]]; then
    echo "launch_graph: stopped after $failed exited" >&2
    exit 1
fi
echo "launch_graph: stopped"
exit 0
