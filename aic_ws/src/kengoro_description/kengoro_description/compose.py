"""Descriptions built from parts: the full body reuses the arm and leg models as they are, mirrored for the
left side, instead of a second copy of their bones, muscles and model error. Works on the raw YAML data,
before ``description.parse_description``. No rclpy.

A description may contain:

- ``parts``: a list of ``{model, prefix, mirror, shared_bodies}``. Every body, joint, muscle and obstacle of
  ``model`` (a shipped model's raw YAML) is renamed ``prefix + name`` and added, except the bodies named in
  ``shared_bodies`` (``{name: offset}``): those are the whole description's own body of that name, and
  everything the part fixes to them (child bodies, route points, obstacles, guides) is moved by ``offset``
  (m, in that body's frame): the part's frame of that body sits at ``offset`` in the whole's. The part's
  calibration posture and actual-robot deviations (obstacles, wraps, guides, joint centres) come along
  renamed. ``mirror: true`` reflects the part in the sagittal plane (y -> -y): a left limb from a right
  one. Positions flip y; hinge axes (pseudovectors) become (-x, y, -z), so that a positive angle is the
  mirror image of the right side's motion (abduction on both sides positive).
  Without a ``module`` of its own the whole takes the first part's muscle module.
- ``symmetric_muscles``: muscles of the midline joints (trunk, neck) written once for the right side;
  each becomes ``right_<name>`` and ``left_<name>``, the left one with every route point mirrored.
- ``borrow``: a list of ``{model, muscles}``: those muscles of ``model`` as they are there, with their wraps
  and guides and the obstacles the wraps go over, added after the description's own (same names and
  bodies: the description must have bodies of those names in the same frames). The arm takes the elbow's
  one-joint muscles and their cover from models/elbow.yaml, so that their routes live in one place.
"""

import copy

import numpy as np

MIRROR_POSITION = np.array([1.0, -1.0, 1.0])
MIRROR_AXIS = np.array([-1.0, 1.0, -1.0])


def _mirrored(values, flip: np.ndarray, mirror: bool) -> list:
    values = np.asarray(values, dtype=float)
    if mirror:
        values = (values.reshape(-1, 3) * flip).ravel()
    return values.tolist()


def _moved(pos, body: str, offsets: dict, mirror: bool) -> list:
    """A position of the part in the whole's frames: mirrored, then offset when on a shared body."""
    return (np.asarray(_mirrored(pos, MIRROR_POSITION, mirror)) + offsets.get(body, 0.0)).tolist()


def _part(data: dict, prefix: str, mirror: bool, shared: dict) -> dict:
    """The part's bodies, muscles, calibration and actual robot, renamed and placed in the whole."""
    offsets = {name: np.asarray(offset, dtype=float) for name, offset in shared.items()}
    unknown = set(offsets) - {b['name'] for b in data['bodies']}
    if unknown:
        raise ValueError(f'part {data["name"]}: shared bodies {sorted(unknown)} are not its bodies')

    def body_name(name: str) -> str:
        return name if name in offsets or name == 'world' else prefix + name

    bodies = []
    for b in data['bodies']:
        if b['name'] in offsets:
            continue
        if b['parent'] == 'world':
            raise ValueError(f'part {data["name"]}: its root body {b["name"]} must be a shared body')
        body = copy.deepcopy(b)
        body['name'] = prefix + b['name']
        body['parent'] = body_name(b['parent'])
        body['pos'] = _moved(b['pos'], b['parent'], offsets, mirror)
        body['com'] = _mirrored(b['com'], MIRROR_POSITION, mirror)
        for j in body.get('joints', []):
            j['name'] = prefix + j['name']
            j['axis'] = _mirrored(j['axis'], MIRROR_AXIS, mirror)
        for s in body.get('shapes', []):
            for key in ('fromto', 'pos'):
                if key in s:
                    s[key] = _mirrored(s[key], MIRROR_POSITION, mirror)
        bodies.append(body)

    muscles = []
    for m in data['muscles']:
        muscles.append({'name': prefix + m['name'], 'joints': [prefix + j for j in m['joints']],
                        'route': [{'body': body_name(p['body']), 'pos': _moved(p['pos'], p['body'], offsets, mirror)}
                                  for p in m['route']]})
    a = data.get('actual_robot', {})
    actual = {
        'obstacles': [{**o, 'name': prefix + o['name'], 'body': body_name(o['body']),
                       'pos': _moved(o['pos'], o['body'], offsets, mirror),
                       **({'axis': _mirrored(o['axis'], MIRROR_POSITION, mirror)} if 'axis' in o else {})}
                      for o in a.get('obstacles', [])],
        'wraps': [{**w, 'muscle': prefix + w['muscle'], 'obstacle': prefix + w['obstacle'],
                   'side': _moved(w['side'], w.get('side_body') or _obstacle_body(a, w['obstacle']), offsets,
                                  mirror),
                   **({'side_body': body_name(w['side_body'])} if w.get('side_body') else {})}
                  for w in a.get('wraps', [])],
        'guides': [{**g, 'muscle': prefix + g['muscle'], 'body': body_name(g['body']),
                    'pos': _moved(g['pos'], g['body'], offsets, mirror)} for g in a.get('guides', [])],
        'joint_centres': [{'joint': prefix + c['joint'], 'pos': _mirrored(c['pos'], MIRROR_POSITION, mirror)}
                          for c in a.get('joint_centres', [])],
    }
    calibration = {prefix + name: value for name, value in data.get('calibration_posture', {}).items()}
    return {'bodies': bodies, 'muscles': muscles, 'actual_robot': actual, 'calibration_posture': calibration}


def _obstacle_body(actual: dict, obstacle: str) -> str:
    for o in actual.get('obstacles', []):
        if o['name'] == obstacle:
            return o['body']
    raise ValueError(f'wrap around unknown obstacle {obstacle!r}')


def _symmetric(muscles: list) -> list:
    out = []
    for side, mirror in (('right_', False), ('left_', True)):
        for m in muscles:
            out.append({'name': side + m['name'], 'joints': list(m['joints']),
                        'route': [{'body': p['body'], 'pos': _mirrored(p['pos'], MIRROR_POSITION, mirror)}
                                  for p in m['route']]})
    return out


def _borrowed(data: dict, load_raw) -> dict:
    """``data`` with its ``borrow`` expanded (module docstring)."""
    if 'borrow' not in data:
        return data
    out = copy.deepcopy({k: v for k, v in data.items() if k != 'borrow'})
    actual = out.setdefault('actual_robot', {})
    for spec in data['borrow']:
        lender = load_raw(spec['model'])
        names = list(spec['muscles'])
        found = {m['name']: m for m in lender.get('muscles', []) if m['name'] in names}
        missing = [n for n in names if n not in found]
        if missing:
            raise ValueError(f'borrow: {spec["model"]} has no muscle {missing}')
        out.setdefault('muscles', []).extend(copy.deepcopy(found[n]) for n in names)
        lent = lender.get('actual_robot', {})
        wraps = [w for w in lent.get('wraps', []) if w['muscle'] in names]
        used = {w['obstacle'] for w in wraps}
        actual.setdefault('obstacles', []).extend(copy.deepcopy(o) for o in lent.get('obstacles', [])
                                                  if o['name'] in used)
        actual.setdefault('wraps', []).extend(copy.deepcopy(wraps))
        guides = [g for g in lent.get('guides', []) if g['muscle'] in names]
        if guides:
            actual.setdefault('guides', []).extend(copy.deepcopy(guides))
    return out


def expand(data: dict, load_raw) -> dict:
    """``data`` with its ``parts`` and ``symmetric_muscles`` expanded into plain bodies and muscles.
    ``load_raw(model)`` returns a shipped model's raw YAML data. The whole's own entries come first, then
    each part's in order. The whole's ``attachment_offset_std`` and seed draw the offset of every route point
    (a part's own are not used: two arms of one robot are not built with the same errors)."""
    data = _borrowed(data, load_raw)
    if 'parts' not in data and 'symmetric_muscles' not in data:
        return data
    whole = copy.deepcopy({k: v for k, v in data.items() if k not in ('parts', 'symmetric_muscles')})
    whole.setdefault('muscles', [])
    whole['muscles'] = whole['muscles'] + _symmetric(data.get('symmetric_muscles', []))
    actual = whole.setdefault('actual_robot', {})
    for key in ('obstacles', 'wraps', 'guides', 'joint_centres'):
        actual.setdefault(key, [])
    calibration = whole.setdefault('calibration_posture', {})
    for spec in data.get('parts', []):
        raw = _borrowed(load_raw(spec['model']), load_raw)
        whole.setdefault('module', raw.get('module'))
        part = _part(raw, spec.get('prefix', ''), bool(spec.get('mirror', False)), spec.get('shared_bodies', {}))
        whole['bodies'] = whole['bodies'] + part['bodies']
        whole['muscles'] = whole['muscles'] + part['muscles']
        for key in ('obstacles', 'wraps', 'guides', 'joint_centres'):
            actual[key] = actual[key] + part['actual_robot'][key]
        calibration.update({k: v for k, v in part['calibration_posture'].items() if k not in calibration})
    return whole
