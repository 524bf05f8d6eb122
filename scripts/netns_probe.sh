#!/usr/bin/env bash
# Can this process make network namespaces, as scripts/two_hosts.sh does (ip netns add)? It tries, rather
# than guessing from the user id: root in a default Docker container has every capability that this needs
# dropped and cannot (issue 28), a user with them granted can.
#   scripts/netns_probe.sh
# Exit 0, nothing printed: they can be made. Exit 1: they cannot; stdout says why, with the OS's error.
# Exit 2: the probe itself cannot run (no unshare, util-linux).
# The try: a child in a network and a mount namespace of its own (unshare(2) with CLONE_NEWNET and
# CLONE_NEWNS, then a mount(2) that makes its mounts private), the calls `ip netns add` makes for its
# namespace and its shared /run/netns, all needing CAP_SYS_ADMIN. The child's namespaces go with it: nothing
# of this machine's network or mounts changes. `ip` (iproute2) is not needed here, so a missing `ip` where
# namespaces can be made is no "cannot": two_hosts.sh and its test fail on it.
set -uo pipefail

command -v unshare >/dev/null || { echo "netns_probe: needs unshare (util-linux)"; exit 2; }
if error=$(unshare --net --mount --propagation private true 2>&1); then
    exit 0
fi
# The OS's error decides; the user id only chooses the advice.
if ((EUID == 0)); then
    advice='two_hosts.sh needs CAP_SYS_ADMIN and CAP_NET_ADMIN, which a default Docker container drops even for root: run it with --cap-add SYS_ADMIN --cap-add NET_ADMIN, or --privileged'
else
    advice='run as root'
fi
echo "network namespaces cannot be made here (${error//$'\n'/; }); $advice"
exit 1
