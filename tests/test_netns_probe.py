"""scripts/netns_probe.sh: whether this process can make network namespaces, tried rather than guessed from
the user id (issue 28: root in a default Docker container cannot, and tests/test_two_hosts.py failed there
instead of skipping). Run both ways: with every capability dropped (what such a container gives) it says
"cannot" with the OS's error, and with this process's own capabilities it says what they allow. Neither
way needs `ip`: where namespaces can be made, a missing `ip` fails two_hosts.sh, and so its test."""

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

from graph_runs import ROOT

PROBE = ROOT / 'scripts/netns_probe.sh'
TWO_HOSTS = ROOT / 'scripts/two_hosts.sh'
NO_CAPABILITIES = ['setpriv', '--inh-caps=-all', '--bounding-set=-all', '--no-new-privs']
"""Every capability dropped, for this process's children too, as in a default Docker container (as a user
without root, who has none, dropping the bounding set is refused quietly and changes nothing)."""
CAP_SYS_ADMIN = 21
"""linux/capability.h: unshare(CLONE_NEWNET) and mount(2) need it."""
EPERM = os.strerror(1)  # 'Operation not permitted'


def effective_capabilities() -> int:
    for line in Path('/proc/self/status').read_text().splitlines():
        if line.startswith('CapEff:'):
            return int(line.split()[1], 16)
    raise AssertionError('no CapEff in /proc/self/status')


def path_without(tool: str, tmp_path: Path) -> str:
    """PATH with ``tool`` hidden: each directory that holds it replaced, in its place, by one of links to
    everything else in it."""
    directories = []
    for index, directory in enumerate(os.environ['PATH'].split(os.pathsep)):
        if not (Path(directory) / tool).exists():
            directories.append(directory)
            continue
        links = tmp_path / f'path{index}'
        links.mkdir()
        for entry in os.scandir(directory):
            if entry.name != tool:
                (links / entry.name).symlink_to(entry.path)
        directories.append(str(links))
    path = os.pathsep.join(directories)
    assert shutil.which(tool, path=path) is None
    return path


def probe(*prefix, env=None):
    return subprocess.run([*prefix, str(PROBE)], capture_output=True, text=True, timeout=30, env=env)


def test_without_capabilities_the_probe_says_cannot_with_the_os_error():
    result = probe(*NO_CAPABILITIES)
    assert result.returncode == 1, result
    assert result.stdout.startswith('network namespaces cannot be made here (unshare: '), result.stdout
    assert EPERM in result.stdout, result.stdout
    assert result.stderr == ''


def test_with_this_process_capabilities_the_probe_says_what_they_allow():
    # The oracle is this process's effective capabilities, not the probe's own try: as root with them (this
    # machine, CI) it says "can"; as a user without root, or in a default Docker container, "cannot".
    result = probe()
    if effective_capabilities() >> CAP_SYS_ADMIN & 1:
        assert (result.returncode, result.stdout, result.stderr) == (0, '', ''), result
    else:
        assert result.returncode == 1, result
        assert EPERM in result.stdout, result.stdout


def test_the_probe_does_not_need_ip(tmp_path):
    env = dict(os.environ, PATH=path_without('ip', tmp_path))
    for prefix in ((), NO_CAPABILITIES):
        with_ip, without_ip = probe(*prefix), probe(*prefix, env=env)
        assert (without_ip.returncode, without_ip.stdout) == (with_ip.returncode, with_ip.stdout), prefix


def test_two_hosts_without_ip_fails_where_namespaces_can_be_made(tmp_path):
    can = probe().returncode == 0
    before = set(os.listdir('/run/netns')) if os.path.isdir('/run/netns') else set()
    result = subprocess.run([str(TWO_HOSTS), '--output', str(tmp_path / 'out')], cwd=ROOT, capture_output=True,
                            text=True, timeout=60, env=dict(os.environ, PATH=path_without('ip', tmp_path)))
    assert result.returncode == 2, result
    if can:
        assert result.stderr == 'two_hosts: needs ip (iproute2) for the namespaces and the veth pair\n'
    else:
        assert result.stderr == f'two_hosts: {probe().stdout}'
    after = set(os.listdir('/run/netns')) if os.path.isdir('/run/netns') else set()
    assert after == before
    assert not (tmp_path / 'out').exists()


def test_without_capabilities_two_hosts_fails_with_the_probe_reason(tmp_path):
    reason = probe(*NO_CAPABILITIES).stdout
    result = subprocess.run([*NO_CAPABILITIES, str(TWO_HOSTS), '--output', str(tmp_path / 'out')], cwd=ROOT,
                            capture_output=True, text=True, timeout=60)
    assert (result.returncode, result.stdout, result.stderr) == (2, '', f'two_hosts: {reason}'), result


def test_without_capabilities_the_two_host_test_is_skipped_with_the_reason():
    # The real test module, collected in a pytest of its own with every capability dropped: one skip, its
    # reason printed (-rs, as run_tests.sh), and no failure.
    reason = probe(*NO_CAPABILITIES).stdout.strip()
    result = subprocess.run([*NO_CAPABILITIES, sys.executable, '-m', 'pytest', '-p', 'no:cacheprovider',
                             '--import-mode=importlib', '-q', '-rs', 'tests/test_two_hosts.py'],
                            cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]
    # pytest names the line of the skip mark: 'SKIPPED [1] tests/test_two_hosts.py:95: <reason>'.
    assert re.search(rf'^SKIPPED \[1\] tests/test_two_hosts\.py:\d+: {re.escape(reason)}$', result.stdout, re.M), \
        result.stdout[-3000:]
    assert re.search(r'^1 skipped in [\d.]+s$', result.stdout, re.M), result.stdout[-3000:]  # and nothing else
