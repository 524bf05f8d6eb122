"""Full message definition text the way rosbag2 stores it in MCAP schemas (encoding 'ros2msg'): the
type's .msg text, then for every type it depends on (recursively, each once) a separator line of 80 '='
characters, a line 'MSG: pkg/Name' and that type's .msg text; and the type names they are found by
(``split_type_name``). No rclpy; the .msg files come from the ament index."""

import re
from pathlib import Path

SEPARATOR = '=' * 80

PRIMITIVE_TYPES = {
    'bool', 'byte', 'char', 'float32', 'float64', 'int8', 'uint8', 'int16', 'uint16', 'int32', 'uint32',
    'int64', 'uint64', 'string', 'wstring', 'time', 'duration',
}

_ARRAY_SUFFIX = re.compile(r'\[[^\]]*\]$')
_BOUND_SUFFIX = re.compile(r'<=\d+$')


def split_type_name(type_name: str) -> tuple:
    """'pkg/msg/Name' or 'pkg/Name' -> ('pkg', 'Name')."""
    parts = type_name.split('/')
    if len(parts) == 3 and parts[1] == 'msg':
        return parts[0], parts[2]
    if len(parts) == 2:
        return parts[0], parts[1]
    raise ValueError(f'not a message type name: {type_name!r}')


def msg_file(package: str, name: str) -> Path:
    """Path of ``<share of package>/msg/<name>.msg`` from the ament index."""
    from ament_index_python.packages import get_package_share_directory
    return Path(get_package_share_directory(package)) / 'msg' / f'{name}.msg'


def field_types(text: str, package: str) -> list:
    """The non-primitive field types of a .msg text, as ('pkg', 'Name'), in order of appearance.
    Constants (``type NAME=value``) are primitive by definition and skipped; a bare type name refers to
    the same package, except ``Header`` which is std_msgs/Header (the ROS 1 legacy rule rosbag2 keeps)."""
    found = []
    for line in text.splitlines():
        line = line.split('#', 1)[0].strip()
        if not line:
            continue
        tokens = line.split()
        if len(tokens) < 2:
            continue
        type_token = _BOUND_SUFFIX.sub('', _ARRAY_SUFFIX.sub('', tokens[0]))
        if '=' in tokens[1] or (len(tokens) > 2 and tokens[2].startswith('=')):
            continue
        if type_token in PRIMITIVE_TYPES:
            continue
        if '/' in type_token:
            pkg, _, name = type_token.rpartition('/')
            pkg = pkg.split('/')[0]
        elif type_token == 'Header':
            pkg, name = 'std_msgs', 'Header'
        else:
            pkg, name = package, type_token
        if (pkg, name) not in found:
            found.append((pkg, name))
    return found


def full_definition(package: str, name: str, read_msg=None) -> str:
    """The schema text of ``package/msg/name`` with all dependencies appended (breadth first, each once).
    ``read_msg(pkg, name) -> str`` reads a .msg text (default: from the ament index)."""
    if read_msg is None:
        def read_msg(pkg, n):
            return msg_file(pkg, n).read_text()
    root_text = read_msg(package, name)
    blocks = [root_text.rstrip('\n')]
    seen = {(package, name)}
    queue = list(field_types(root_text, package))
    while queue:
        pkg, dep = queue.pop(0)
        if (pkg, dep) in seen:
            continue
        seen.add((pkg, dep))
        text = read_msg(pkg, dep)
        blocks.append(f'{SEPARATOR}\nMSG: {pkg}/{dep}\n{text.rstrip(chr(10))}')
        queue.extend(t for t in field_types(text, pkg) if t not in seen)
    return '\n'.join(blocks) + '\n'
