"""Import of a musculoskeletal MJCF (MuJoCo's XML: bodies, hinges, spatial tendons through sites, wrapping
geoms) into the stack's description, so that a body someone else designed runs through the same graph.

What goes where:

- **Bodies, inertias, hinges, ranges, damping, armature** become the description's bodies and joints. Each
  body is re-expressed in a frame at its hinge's anchor whose axes are the world's at the MJCF's reference
  pose (the description's bodies have no orientation of their own, only positions; hinge axes, points and
  the inertia tensor are rotated into that frame, so the kinematics are the MJCF's exactly).
- **Each spatial tendon's sites** are the geometric model's route (start, relay and end points, straight
  segments in between): the via-point model the controllers believe.
- **The wrapping geoms** (spheres, cylinders) with their side sites go to the actual robot only
  (``actual_robot.obstacles`` and ``wraps``): the gap between the via-point route and the path around the
  bones is the model's own geometry, the model error the controllers face. The actual robot has no
  attachment offsets of its own (``attachment_offset_std`` 0): its wire lengths are the MJCF's tendon
  lengths.
- **The MJCF's actuators** (muscles, or any actuator on a spatial tendon) are replaced by the stack's
  muscle modules; a muscle is named after the one actuator on its tendon, else after the tendon.
- **Display shapes**: the MJCF's capsules and spheres that are not wrapping obstacles; a body that moves
  or carries a wire and has no such shape gets a thin capsule from its origin to each child (or through
  its centre of mass), so that the renders show its bone. Meshes are not imported (they only draw).

Bodies welded to the world that carry no wire and no moving body (decoration) are left out: nothing moves
them and no wire touches them.

What the description cannot represent is refused with a ValueError naming every such element (nothing is
half-imported): ball, free and slide joints, hinges without a range, with a spring, friction or a reference
angle other than 0, two hinges of one body at different anchors, equality constraints, fixed tendons,
pulleys, tendon springs, dampers, friction and limits, tendons that cross no joint (and a model without a
tendon that crosses one), actuators on anything
but a spatial tendon, contact pairs and geoms that can collide, flexes, mocap bodies and a gravity other
than the geometric model's.

The importer knows no model's names; ``mjcf_import`` in a description file says which MJCF to read:

    mjcf_import:
      package: myo_sim                                   # a Python package holding the file, or omitted
      path: models/legacy/elbow/myoelbow_1dof6muscles.xml
      module_from: elbow                                 # the muscle modules of this shipped model

Needs mujoco (imported only when a description asks for an import).
"""

import copy
import functools
from importlib import resources
from pathlib import Path

import numpy as np

from .physics import GRAVITY

DISPLAY_RADIUS = 0.008
"""m: radius of the capsule drawn for a bone that has no primitive shape (display only)."""

_GEOM_SPHERE, _GEOM_CAPSULE, _GEOM_CYLINDER = 2, 3, 5   # mjtGeom
_MUJOCO_FREE, _MUJOCO_BALL, _MUJOCO_SLIDE, _MUJOCO_HINGE = 0, 1, 2, 3   # mjtJoint
_JOINT_TYPE_NAMES = {_MUJOCO_FREE: 'free', _MUJOCO_BALL: 'ball', _MUJOCO_SLIDE: 'slide', _MUJOCO_HINGE: 'hinge'}
_WRAP_JOINT, _WRAP_PULLEY, _WRAP_SITE, _WRAP_SPHERE, _WRAP_CYLINDER = 1, 2, 3, 4, 5   # mjtWrap
_TRN_TENDON = 3   # mjtTrn
_EQUALITY_TYPES = {0: 'connect', 1: 'weld', 2: 'joint', 3: 'tendon', 4: 'flex', 5: 'flexvert', 6: 'flexstrain'}
_TOLERANCE = 1e-12
"""m: two hinges of one body closer than this share their anchor (the MJCF's own numbers, not a fit)."""


class ImportRefused(ValueError):
    """The MJCF has elements the description cannot represent; ``elements`` lists each, with the reason."""

    def __init__(self, source: str, elements: list):
        self.elements = list(elements)
        super().__init__(f'{source}: cannot import, {len(elements)} unsupported element(s):\n  '
                         + '\n  '.join(elements))


def resolve_path(spec: dict) -> Path:
    """The MJCF file an ``mjcf_import`` entry names: ``path`` inside the installed Python ``package``, or a
    path of its own."""
    if spec.get('package'):
        return Path(str(resources.files(spec['package']).joinpath(spec['path'])))
    return Path(spec['path'])


def _name(model, kind: str, index: int) -> str:
    name = getattr(model, kind)(index).name
    return name or f'{kind}{index}'


def _quat_matrix(quat) -> np.ndarray:
    import mujoco
    matrix = np.zeros(9)
    mujoco.mju_quat2Mat(matrix, np.asarray(quat, dtype=float))
    return matrix.reshape(3, 3)


def _refusals(model, collisions=None) -> list:
    """Every element of ``model`` the description cannot represent, as 'kind name: reason'."""
    out = []
    if not np.allclose(model.opt.gravity, GRAVITY):
        out.append(f'option gravity {model.opt.gravity.tolist()}: the geometric model holds against {GRAVITY.tolist()}')
    for j in range(model.njnt):
        kind, name = int(model.jnt_type[j]), _name(model, 'joint', j)
        if kind != _MUJOCO_HINGE:
            out.append(f'joint {name}: a {_JOINT_TYPE_NAMES[kind]} joint (only hinges can be imported)')
            continue
        dof = model.jnt_dofadr[j]
        if not model.jnt_limited[j]:
            out.append(f'joint {name}: a hinge without a range')
        if model.jnt_stiffness[j] != 0.0:
            out.append(f'joint {name}: a joint spring (stiffness {model.jnt_stiffness[j]:g})')
        if model.dof_frictionloss[dof] != 0.0:
            out.append(f'joint {name}: joint friction (frictionloss {model.dof_frictionloss[dof]:g})')
        if model.qpos0[model.jnt_qposadr[j]] != 0.0:
            out.append(f'joint {name}: reference angle {model.qpos0[model.jnt_qposadr[j]]:g} (the description\'s 0 '
                       f'is the MJCF\'s pose)')
    for b in range(1, model.nbody):
        first, count = model.body_jntadr[b], model.body_jntnum[b]
        anchors = model.jnt_pos[first:first + count]
        if count > 1 and np.ptp(anchors, axis=0).max() > _TOLERANCE:
            out.append(f'body {_name(model, "body", b)}: hinges at different anchors')
        if model.body_mocapid[b] >= 0:
            out.append(f'body {_name(model, "body", b)}: a mocap body')
    for e in range(model.neq):
        out.append(f'equality {_name(model, "eq", e)}: a {_EQUALITY_TYPES.get(int(model.eq_type[e]), "")} '
                   f'constraint (joints and wires must be independent)')
    for t in range(model.ntendon):
        name = _name(model, 'tendon', t)
        kinds = model.wrap_type[model.tendon_adr[t]:model.tendon_adr[t] + model.tendon_num[t]]
        if _WRAP_JOINT in kinds:
            out.append(f'tendon {name}: a fixed tendon (a sum of joint angles, not a wire path)')
        if _WRAP_PULLEY in kinds:
            out.append(f'tendon {name}: a pulley (branched wire)')
        for attribute, label in (('tendon_stiffness', 'spring'), ('tendon_damping', 'damper'),
                                 ('tendon_frictionloss', 'friction')):
            value = np.ravel(getattr(model, attribute)[t])
            if np.any(value != 0.0):
                out.append(f'tendon {name}: a tendon {label} ({value.tolist()})')
        if model.tendon_limited[t]:
            out.append(f'tendon {name}: a tendon length limit')
    for a in range(model.nu):
        trn, target = int(model.actuator_trntype[a]), int(model.actuator_trnid[a, 0])
        fixed = trn == _TRN_TENDON and _WRAP_JOINT in model.wrap_type[
            model.tendon_adr[target]:model.tendon_adr[target] + model.tendon_num[target]]
        if trn != _TRN_TENDON:
            out.append(f'actuator {_name(model, "actuator", a)}: acts on a joint, site or body, not a wire')
        elif fixed:
            out.append(f'actuator {_name(model, "actuator", a)}: acts on a fixed tendon')
    for p in range(model.npair):
        out.append(f'contact pair {_name(model, "pair", p)}: the description has no contacts')
    out.extend(_colliding_geoms(model) if collisions is None else collisions)
    if model.nflex:
        out.append(f'flex {_name(model, "flex", 0)}: deformable bodies')
    return out


def _colliding_geoms(model) -> list:
    """Geoms of different bodies whose contype and conaffinity let them collide (the description's shapes
    never collide): the first such pair."""
    names = [_name(model, 'geom', g) for g in range(model.ngeom)]
    return _first_collision(model.geom_contype, model.geom_conaffinity, model.geom_bodyid, names)


def _first_collision(contype, conaffinity, body, names) -> list:
    contype, conaffinity, body = np.asarray(contype), np.asarray(conaffinity), np.asarray(body)
    for i in range(len(names)):
        if not contype[i] and not conaffinity[i]:
            continue
        hits = ((contype[i] & conaffinity) | (conaffinity[i] & contype)) != 0
        hits &= body != body[i]
        if hits.any():
            j = int(np.flatnonzero(hits)[0])
            return [f'geom {names[i]}: can collide with geom {names[j]} (the description has no contacts)']
    return []


def import_model(model, source: str = 'MJCF', collisions=None) -> dict:
    """The description's bodies, muscles, actual robot and calibration posture (raw YAML data, for
    ``description.parse_description``) of a compiled ``mujoco.MjModel``. Raises ImportRefused listing every
    element it cannot represent. ``collisions``: the colliding geoms, when found before the model was
    compiled without some of its geoms (``compile_file``); by default found in ``model``."""
    import mujoco

    refused = _refusals(model, collisions)
    parent = model.body_parentid
    moving = np.zeros(model.nbody, dtype=bool)
    for b in range(1, model.nbody):
        moving[b] = moving[parent[b]] or model.body_jntnum[b] > 0

    # Tendons: route sites and wraps, and the bodies they touch.
    tendons = []
    for t in range(model.ntendon):
        sites, wraps = [], []
        for w in range(model.tendon_adr[t], model.tendon_adr[t] + model.tendon_num[t]):
            kind, obj = int(model.wrap_type[w]), int(model.wrap_objid[w])
            if kind == _WRAP_SITE:
                sites.append(obj)
            elif kind in (_WRAP_SPHERE, _WRAP_CYLINDER):
                side = int(model.wrap_prm[w])
                wraps.append((len(sites) - 1, obj, side if side >= 0 else None))
        tendons.append((t, sites, wraps))
    touched = {int(model.site_bodyid[s]) for _, sites, wraps in tendons for s in sites}
    touched |= {int(model.geom_bodyid[g]) for _, _, wraps in tendons for _, g, _ in wraps}
    touched |= {int(model.site_bodyid[s]) for _, _, wraps in tendons for _, _, s in wraps if s is not None}
    keep = np.zeros(model.nbody, dtype=bool)
    for b in range(1, model.nbody):
        if moving[b] or b in touched:
            while b > 0 and not keep[b]:
                keep[b] = True
                b = parent[b]

    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    body_names = {b: _name(model, 'body', b) for b in range(model.nbody)}
    body_names[0] = 'world'
    rotation = {b: data.xmat[b].reshape(3, 3).copy() for b in range(model.nbody)}
    anchor_local = {b: (model.jnt_pos[model.body_jntadr[b]].copy() if model.body_jntnum[b] else np.zeros(3))
                    for b in range(model.nbody)}
    origin = {b: data.xpos[b] + rotation[b] @ anchor_local[b] for b in range(model.nbody)}

    def local(b: int, pos) -> list:
        """A position (m) in MuJoCo's frame of body b, in the description's frame of b."""
        return (rotation[b] @ (np.asarray(pos) - anchor_local[b])).tolist()

    def direction(b: int, vector) -> list:
        return (rotation[b] @ np.asarray(vector)).tolist()

    joint_of_body, joint_names = {}, []
    bodies, wrap_geoms = [], {g for _, _, wraps in tendons for _, g, _ in wraps}
    children = {}
    for b in range(1, model.nbody):
        if keep[b]:
            children.setdefault(int(parent[b]), []).append(b)
    for b in range(1, model.nbody):
        if not keep[b]:
            continue
        joints = []
        for j in range(model.body_jntadr[b], model.body_jntadr[b] + model.body_jntnum[b]):
            if model.jnt_type[j] != _MUJOCO_HINGE:
                continue
            dof = model.jnt_dofadr[j]
            joints.append({'name': _name(model, 'joint', j), 'axis': direction(b, model.jnt_axis[j]),
                           'range': model.jnt_range[j].tolist(), 'damping': float(model.dof_damping[dof]),
                           'armature': float(model.dof_armature[dof])})
            joint_names.append(joints[-1]['name'])
        joint_of_body[b] = [j['name'] for j in joints]
        inertial = _quat_matrix(model.body_iquat[b])
        tensor = rotation[b] @ inertial @ np.diag(model.body_inertia[b]) @ inertial.T @ rotation[b].T
        shapes = []
        for g in range(model.body_geomadr[b], model.body_geomadr[b] + model.body_geomnum[b]):
            if g in wrap_geoms or model.geom_type[g] not in (_GEOM_SPHERE, _GEOM_CAPSULE):
                continue
            centre = np.asarray(local(b, model.geom_pos[g]))
            if model.geom_type[g] == _GEOM_SPHERE:
                shapes.append({'type': 'sphere', 'pos': centre.tolist(), 'radius': float(model.geom_size[g, 0])})
            else:
                half = np.asarray(direction(b, _quat_matrix(model.geom_quat[g])[:, 2])) * model.geom_size[g, 1]
                shapes.append({'type': 'capsule', 'fromto': np.concatenate([centre - half, centre + half]).tolist(),
                               'radius': float(model.geom_size[g, 0])})
        if not shapes and (moving[b] or b in touched):
            ends = [origin[c] - origin[b] for c in children.get(b, [])] or [2.0 * (np.asarray(
                local(b, model.body_ipos[b])))]
            shapes = [{'type': 'capsule', 'fromto': [0.0, 0.0, 0.0, *np.asarray(end).tolist()],
                       'radius': DISPLAY_RADIUS} for end in ends if np.linalg.norm(end) > DISPLAY_RADIUS]
        bodies.append({'name': body_names[b], 'parent': body_names[int(parent[b])],
                       'pos': (origin[b] - origin[parent[b]]).tolist(),
                       'joints': joints, 'mass': float(model.body_mass[b]), 'com': local(b, model.body_ipos[b]),
                       'inertia': [tensor[0, 0], tensor[1, 1], tensor[2, 2], tensor[0, 1], tensor[0, 2],
                                   tensor[1, 2]],
                       'shapes': shapes})

    def chain(b: int) -> list:
        out = []
        while b > 0:
            out.append(b)
            b = parent[b]
        return out

    names_by_tendon = {}
    for a in range(model.nu):
        if model.actuator_trntype[a] == _TRN_TENDON:
            names_by_tendon.setdefault(int(model.actuator_trnid[a, 0]), []).append(_name(model, 'actuator', a))
    muscles, obstacles, wraps_out = [], {}, []
    for t, sites, wraps in tendons:
        name = names_by_tendon[t][0] if len(names_by_tendon.get(t, [])) == 1 else _name(model, 'tendon', t)
        if not sites:
            continue  # a fixed tendon, refused above
        route_bodies = [int(model.site_bodyid[s]) for s in sites]
        crossed = set()
        for a_body, b_body in zip(route_bodies, route_bodies[1:]):
            crossed |= set(chain(a_body)) ^ set(chain(b_body))
        joints = [j for j in joint_names if any(j in joint_of_body.get(b, []) for b in crossed)]
        if not joints:
            refused.append(f'tendon {_name(model, "tendon", t)}: crosses no joint (its length never changes)')
            continue
        muscles.append({'name': name, 'joints': joints,
                        'route': [{'body': body_names[bb], 'pos': local(bb, model.site_pos[s])}
                                  for s, bb in zip(sites, route_bodies)]})
        for segment, g, side in wraps:
            gb = int(model.geom_bodyid[g])
            geom_name = _name(model, 'geom', g)
            obstacles[geom_name] = {
                'name': geom_name, 'body': body_names[gb], 'pos': local(gb, model.geom_pos[g]),
                'axis': direction(gb, _quat_matrix(model.geom_quat[g])[:, 2]),
                'radius': float(model.geom_size[g, 0]),
                'type': 'sphere' if model.geom_type[g] == _GEOM_SPHERE else 'cylinder'}
            wrap = {'muscle': name, 'segment': segment, 'obstacle': geom_name}
            if side is not None:
                sb = int(model.site_bodyid[side])
                wrap['side'] = local(sb, model.site_pos[side])
                if sb != gb:
                    wrap['side_body'] = body_names[sb]
            wraps_out.append(wrap)
    if not muscles and not refused:
        refused.append('model: no spatial tendon across a joint (nothing for the muscle modules to drive)')
    if refused:
        raise ImportRefused(source, refused)
    calibration = {}
    for j in range(model.njnt):
        low, high = model.jnt_range[j]
        calibration[_name(model, 'joint', j)] = float(np.clip(0.0, low, high))
    return {'bodies': bodies, 'muscles': muscles, 'calibration_posture': calibration,
            'actual_robot': {'obstacles': list(obstacles.values()), 'wraps': wraps_out,
                             'attachment_offset_std': 0.0, 'attachment_seed': 0}}


def compile_file(path: str):
    """The MJCF at ``path`` compiled without the mesh geoms that change nothing the importer reads, and the
    colliding geoms found before they were removed. A mesh only draws, collides or gives its body mass and
    inertia; the collisions are checked on every geom first, and a mesh is kept where it gives mass: on a body
    without an explicit inertial (or when the compiler takes inertia from geoms) that is not welded to the
    world. Compiling MyoSuite's meshes (convex hulls, inertias) is most of the cost of a load: 1.0 s of the
    myoElbow's 1.4 s on an idle core, 13 s at a load of 50, in every node that loads the description."""
    import mujoco

    spec = mujoco.MjSpec.from_file(path)
    # Each geom with the index of its body (a spec's elements have no ids before compiling).
    owned = [(g, k) for k, body in enumerate(spec.bodies) for g in body.geoms]
    geoms = [g for g, _ in owned]
    if len(geoms) != len(spec.geoms):   # a geom not listed under its body: check and keep everything
        return spec.compile(), None
    collisions = _first_collision([g.contype for g in geoms], [g.conaffinity for g in geoms],
                                  [k for _, k in owned], [g.name or f'geom{k}' for k, g in enumerate(geoms)])

    def welded(body) -> bool:
        while body is not None:
            if len(body.joints):
                return False
            body = body.parent
        return True

    mass_from_geoms = spec.compiler.inertiafromgeom == mujoco.mjtInertiaFromGeom.mjINERTIAFROMGEOM_TRUE
    for g in geoms:
        if g.type == mujoco.mjtGeom.mjGEOM_MESH and (
                welded(g.parent) or (g.parent.explicitinertial and not mass_from_geoms)):
            spec.delete(g)
    used = {g.meshname for g in spec.geoms}
    for mesh in list(spec.meshes):
        if mesh.name not in used:
            spec.delete(mesh)
    return spec.compile(), collisions


@functools.lru_cache(maxsize=8)
def _import_file(path: str) -> dict:
    model, collisions = compile_file(path)
    return import_model(model, source=path, collisions=collisions)


def expand_import(data: dict, load_raw) -> dict:
    """``data`` with its ``mjcf_import`` entry replaced by what the MJCF holds: bodies, muscles, actual robot
    and (unless ``data`` gives them) calibration posture; ``module_from`` takes another model's muscle
    module (``load_raw(model)['module']``) unless ``data`` has its own."""
    if 'mjcf_import' not in data:
        return data
    spec = data['mjcf_import']
    imported = _import_file(str(resolve_path(spec)))
    out = {k: v for k, v in data.items() if k != 'mjcf_import'}
    for key in ('bodies', 'muscles', 'actual_robot'):
        if key in out:
            raise ValueError(f'{data.get("name")}: {key} come from the imported MJCF, not the file')
        out[key] = copy.deepcopy(imported[key])
    out.setdefault('calibration_posture', dict(imported['calibration_posture']))
    if 'module' not in out and spec.get('module_from'):
        out['module'] = load_raw(spec['module_from'])['module']
    return out
