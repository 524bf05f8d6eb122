"""The robot description: joints, bodies, muscles and their routes, the actual robot's deviations, and
the muscle-module spec, read from ``models/<name>.yaml``. Every other package reads the robot from here."""

from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

import numpy as np
import yaml

from .compose import expand
from .mjcf_import import expand_import


@dataclass(frozen=True)
class Joint:
    """A hinge. ``axis`` is a unit vector in the frame of ``body``; ``range`` is (lower, upper) in rad."""

    name: str
    body: str
    axis: np.ndarray
    range: tuple
    damping: float = 0.0
    """Viscous joint friction (N m s/rad)."""
    armature: float = 0.0
    """Extra rotational inertia of the joint (kg m^2): bearings and cover. On the light girdle bones it
    also keeps the stiff wire modes stable at the 0.5 ms physics step."""


@dataclass(frozen=True)
class Shape:
    """A collision/visual shape of a body (capsule or sphere), in the body frame (m)."""

    type: str
    radius: float
    fromto: tuple = None
    pos: tuple = None


@dataclass(frozen=True)
class Body:
    """A rigid link. ``pos`` is its origin in the parent frame (m); its joints (hinges at that origin,
    applied in order) connect it to the parent. ``mass`` in kg, ``com`` in m, ``inertia`` (kg m^2) about the
    centre of mass: the principal moments along the body's axes, or the full tensor (Ixx, Iyy, Izz, Ixy,
    Ixz, Iyz) of a body whose principal axes are not its own (an imported model, mjcf_import.py)."""

    name: str
    parent: str
    pos: np.ndarray
    joints: tuple
    mass: float
    com: np.ndarray
    inertia: np.ndarray
    shapes: tuple
    floating: bool = False
    """A free body (the root of a robot that is not bolted down): six unactuated degrees of freedom in the
    simulation, not joints of the description (no muscle crosses them; the estimator leaves them out)."""


@dataclass(frozen=True)
class RoutePoint:
    """A start, relay or end point of a wire: a position (m) in the frame of ``body``."""

    body: str
    pos: np.ndarray


@dataclass(frozen=True)
class Muscle:
    """A muscle wire. ``joints`` are the joints it crosses (its polynomial's variables)."""

    name: str
    joints: tuple
    route: tuple


@dataclass(frozen=True)
class Obstacle:
    """A part of the actual robot's structure (bone plus cover) that wires cling around: a ``cylinder``
    (infinite for wrapping, along ``axis``) or a ``sphere`` (``axis`` unused)."""

    name: str
    body: str
    pos: np.ndarray
    axis: np.ndarray
    radius: float
    """Radius (m) at model_error_scale 1."""
    type: str = 'cylinder'


@dataclass(frozen=True)
class Wrap:
    """Muscle ``muscle`` passes over ``obstacle`` between route points ``segment`` and ``segment + 1``,
    on the side of ``side`` (a point, m, outside the obstacle, in the frame of ``side_body``: the obstacle's
    body unless given; a side fixed to the wire's origin body keeps a wrap from flipping when the obstacle
    turns under the wire)."""

    muscle: str
    segment: int
    obstacle: str
    side: np.ndarray = None
    """None: no side site; MuJoCo wraps only where the straight segment passes through the obstacle."""
    side_body: str = None


@dataclass(frozen=True)
class Guide:
    """The actual wire of ``muscle`` runs through a guide the geometric model leaves out (a hole, pulley or
    edge of the structure, at ``pos``, m, in the frame of ``body``), between route points ``segment`` and
    ``segment + 1`` (after any wrap of that segment). The model's route ignores it, so the wire is
    deflected by an amount that depends on the posture: a route "deviating from the desired path
    depending on the joint angle" (the paper, Sec. 2.3)."""

    muscle: str
    segment: int
    body: str
    pos: np.ndarray


@dataclass(frozen=True)
class JointCentre:
    """The actual robot turns ``joint`` about ``pos`` (m, in the frame of the joint's body) where the
    geometric model turns it about the body's origin: a hinge that is not where the design put it (a
    joint that slides as it turns, such as the scapula on the ribcage). At model_error_scale s the
    centre is at ``s * pos``."""

    joint: str
    pos: np.ndarray


@dataclass(frozen=True)
class Grasp:
    """A hand holding the world's bar: the point ``pos`` (m, in the frame of ``body``) is held where it is at
    the calibration posture (a ball-joint grasp: the hand may turn on the bar, not slide along it or let go).
    The simulation holds it by an equality constraint; the controllers know nothing of it."""

    name: str
    body: str
    pos: np.ndarray


@dataclass(frozen=True)
class ActualRobot:
    """How the actual robot differs from the geometric model, at model_error_scale 1."""

    obstacles: tuple
    wraps: tuple
    guides: tuple
    joint_centres: tuple
    """JointCentre per joint whose actual hinge is off the model's."""
    attachment_offset_std: float
    """Standard deviation (m) of the per-axis offset of every route point."""
    attachment_seed: int


@dataclass(frozen=True)
class ModuleSpec:
    """The muscle module: motor, gear, pulley, wire, sensors. SI units; see models/*.yaml for values."""

    gear_ratio: float
    gear_efficiency: float
    pulley_radius: float
    torque_constant: float
    rotor_inertia: float
    motor_viscous_friction: float
    max_current: float
    winding_resistance: float
    wire_axial_stiffness: float
    wire_damping_ratio: float
    load_cell_limit: float
    load_cell_noise: float
    encoder_resolution: float
    ambient_temperature: float
    thermal_resistance: float
    thermal_time_constant: float
    tension_limit: float
    """Wire tension (N) above which the driver's firmware cuts the motor current (tension limiting), below
    the load cell's saturation so that the limiter still sees the true tension (50 kgf on Kengoro). The
    controllers' max_target_tension defaults to it: a higher target could not be reached."""
    bias_tension: float = 19.6133
    """T_bias (N): the tension every wire keeps so that it never goes slack. 2 kgf, the paper's value in all
    of its AIC and MSC experiments (section 5: "T_bias is 2 [kgf]"); a robot file sets ``bias_tension`` in
    its ``module`` only if it differs. The one value of it, which no parameter overrides: the stiffness and
    joint-space controllers' T_bias, the current controller's fallback, the driver's pre-tension at
    calibration and its safe hold all read it."""
    route_friction: float = 0.0
    """Coulomb friction (N) of the wire sliding over its route (relay points, guides, covers) on the actual
    robot: MuJoCo tendon frictionloss, scaled by model_error_scale; the geometric model has none."""
    derating_start_temperature: float = 60.0
    """Module temperature (degC) at which the driver starts to lower its current limit (derating)."""
    derating_end_temperature: float = 80.0
    """Module temperature (degC) at which the current limit has fallen to the safe-hold current."""

    def tension_per_current(self) -> float:
        """Wire tension (N) that one ampere of motor current holds statically, through gear and pulley."""
        return self.torque_constant * self.gear_ratio * self.gear_efficiency / self.pulley_radius


@dataclass(frozen=True)
class RobotDescription:
    name: str
    bodies: tuple
    joints: tuple
    muscles: tuple
    actual_robot: ActualRobot
    module: ModuleSpec
    calibration_posture: dict = field(default_factory=dict)
    grasps: tuple = ()
    """Grasp per hand on the bar (empty: nothing held)."""

    @property
    def joint_names(self) -> list:
        return [j.name for j in self.joints]

    @property
    def muscle_names(self) -> list:
        return [m.name for m in self.muscles]

    @property
    def joint_lower(self) -> np.ndarray:
        """Lower joint limits (rad), in joint order."""
        return np.array([j.range[0] for j in self.joints])

    @property
    def joint_upper(self) -> np.ndarray:
        """Upper joint limits (rad), in joint order."""
        return np.array([j.range[1] for j in self.joints])

    def joint_index(self) -> dict:
        return {name: i for i, name in enumerate(self.joint_names)}

    def muscle_index(self) -> dict:
        return {name: i for i, name in enumerate(self.muscle_names)}

    def calibration_vector(self) -> np.ndarray:
        """Joint angles (rad) of the calibration posture, in joint order."""
        return np.array([self.calibration_posture.get(name, 0.0) for name in self.joint_names])

    def muscle_groups(self) -> list:
        """The description split into independent groups: the connected components of the joints, two joints
        connected when a muscle crosses both. Each group is (joint indices, muscle indices), ascending, in
        order of their first joint; no muscle crosses joints of two groups, so the estimator and the
        controllers can work group by group (the body: each arm, each leg, trunk, neck). A joint that no
        muscle crosses is a group of its own with no muscles."""
        joint_index = self.joint_index()
        group_of = list(range(len(self.joints)))

        def root(i):
            while group_of[i] != i:
                group_of[i] = group_of[group_of[i]]
                i = group_of[i]
            return i

        for m in self.muscles:
            first = root(joint_index[m.joints[0]])
            for name in m.joints[1:]:
                group_of[root(joint_index[name])] = first
        groups = {}
        for i in range(len(self.joints)):
            groups.setdefault(root(i), ([], []))[0].append(i)
        for k, m in enumerate(self.muscles):
            groups[root(joint_index[m.joints[0]])][1].append(k)
        return [(np.array(j), np.array(mu, dtype=int)) for j, mu in sorted(groups.values(), key=lambda g: g[0][0])]

    def body(self, name: str) -> Body:
        for b in self.bodies:
            if b.name == name:
                return b
        raise KeyError(name)


def _vec(values) -> np.ndarray:
    return np.asarray(values, dtype=float)


def available_models() -> list:
    """Names of the models shipped with this package."""
    return sorted(p.name[:-5] for p in resources.files('kengoro_description').joinpath('models').iterdir()
                  if p.name.endswith('.yaml'))


def load_raw(model: str) -> dict:
    """The YAML data of a shipped model (by name, ``elbow``) or of a description file (by path), parts
    not yet expanded."""
    if model.endswith('.yaml') or '/' in model:
        text = Path(model).read_text()
    else:
        path = resources.files('kengoro_description').joinpath('models', f'{model}.yaml')
        if not path.is_file():
            raise ValueError(f'unknown model {model!r}; available: {", ".join(available_models())}')
        text = path.read_text()
    return yaml.safe_load(text)


def load_description(model: str) -> RobotDescription:
    """Load a shipped model by name (``elbow``) or a description YAML file by path."""
    return parse_description(load_raw(model))


def _obstacle(o: dict) -> Obstacle:
    kind = o.get('type', 'cylinder')
    if kind not in ('cylinder', 'sphere'):
        raise ValueError(f'obstacle {o["name"]}: type must be cylinder or sphere, not {kind!r}')
    axis = _vec(o.get('axis', [0.0, 0.0, 1.0]))
    return Obstacle(name=o['name'], body=o['body'], pos=_vec(o['pos']), axis=axis / np.linalg.norm(axis),
                    radius=float(o['radius']), type=kind)


def _check_actual_robot(actual: ActualRobot, muscles: dict, body_names: set, joint_names: set) -> None:
    """Wraps and guides name a known muscle, a segment of its route and known obstacles and bodies;
    joint centres name a known joint, once."""
    obstacles = {o.name for o in actual.obstacles}
    for kind, items in (('wrap', actual.wraps), ('guide', actual.guides)):
        for item in items:
            if item.muscle not in muscles:
                raise ValueError(f'{kind} of unknown muscle {item.muscle!r}')
            if not 0 <= item.segment < len(muscles[item.muscle].route) - 1:
                raise ValueError(f'{kind} of {item.muscle}: no segment {item.segment}')
    for w in actual.wraps:
        if w.obstacle not in obstacles:
            raise ValueError(f'wrap of {w.muscle}: unknown obstacle {w.obstacle!r}')
    for body in [o.body for o in actual.obstacles] + [g.body for g in actual.guides] + \
            [w.side_body for w in actual.wraps if w.side_body]:
        if body not in body_names:
            raise ValueError(f'actual robot: unknown body {body!r}')
    centred = [c.joint for c in actual.joint_centres]
    for joint in centred:
        if joint not in joint_names:
            raise ValueError(f'joint centre of unknown joint {joint!r}')
        if centred.count(joint) > 1:
            raise ValueError(f'joint centre of {joint} given twice')


def parse_description(data: dict) -> RobotDescription:
    """A description from its YAML data; ``parts`` and ``symmetric_muscles`` are expanded first
    (compose.py), shipped models for the parts."""
    data = expand(expand_import(data, load_raw), load_raw)
    bodies, joints = [], []
    for b in data['bodies']:
        body_joints = []
        for j in b.get('joints', []):
            axis = _vec(j['axis'])
            joint = Joint(name=j['name'], body=b['name'], axis=axis / np.linalg.norm(axis),
                          range=(float(j['range'][0]), float(j['range'][1])),
                          damping=float(j.get('damping', 0.0)), armature=float(j.get('armature', 0.0)))
            body_joints.append(joint)
            joints.append(joint)
        shapes = tuple(Shape(type=s['type'], radius=float(s['radius']),
                             fromto=tuple(s['fromto']) if 'fromto' in s else None,
                             pos=tuple(s['pos']) if 'pos' in s else None) for s in b.get('shapes', []))
        if len(b['inertia']) not in (3, 6):
            raise ValueError(f'body {b["name"]}: inertia is 3 principal moments or 6 tensor entries')
        bodies.append(Body(name=b['name'], parent=b['parent'], pos=_vec(b['pos']), joints=tuple(body_joints),
                           mass=float(b['mass']), com=_vec(b['com']), inertia=_vec(b['inertia']),
                           shapes=shapes, floating=bool(b.get('floating', False))))
        if bodies[-1].floating and (b['parent'] != 'world' or body_joints):
            raise ValueError(f'floating body {b["name"]} must hang from the world and have no joints')
    names = [b.name for b in bodies]
    for name in set(names):
        if names.count(name) > 1:
            raise ValueError(f'body {name} given twice')
    body_names = {b.name for b in bodies} | {'world'}
    joint_names = {j.name for j in joints}
    if len(joint_names) < len(joints):
        raise ValueError('a joint name is given twice')
    muscles = []
    for m in data['muscles']:
        route = tuple(RoutePoint(body=p['body'], pos=_vec(p['pos'])) for p in m['route'])
        if len(route) < 2:
            raise ValueError(f'muscle {m["name"]}: a route needs a start and an end point')
        for p in route:
            if p.body not in body_names:
                raise ValueError(f'muscle {m["name"]}: unknown body {p.body!r}')
        unknown = set(m['joints']) - joint_names
        if unknown:
            raise ValueError(f'muscle {m["name"]}: unknown joints {sorted(unknown)}')
        muscles.append(Muscle(name=m['name'], joints=tuple(m['joints']), route=route))
    if len({m.name for m in muscles}) < len(muscles):
        raise ValueError('a muscle name is given twice')
    grasps = tuple(Grasp(name=g['name'], body=g['body'], pos=_vec(g['pos'])) for g in data.get('grasps', []))
    for g in grasps:
        if g.body not in body_names - {'world'}:
            raise ValueError(f'grasp {g.name}: unknown body {g.body!r}')
    a = data.get('actual_robot', {})
    actual = ActualRobot(
        obstacles=tuple(_obstacle(o) for o in a.get('obstacles', [])),
        wraps=tuple(Wrap(muscle=w['muscle'], segment=int(w['segment']), obstacle=w['obstacle'],
                         side=_vec(w['side']) if 'side' in w else None, side_body=w.get('side_body'))
               for w in a.get('wraps', [])),
        guides=tuple(Guide(muscle=g['muscle'], segment=int(g['segment']), body=g['body'], pos=_vec(g['pos']))
                     for g in a.get('guides', [])),
        joint_centres=tuple(JointCentre(joint=c['joint'], pos=_vec(c['pos'])) for c in a.get('joint_centres', [])),
        attachment_offset_std=float(a.get('attachment_offset_std', 0.0)),
        attachment_seed=int(a.get('attachment_seed', 0)))
    _check_actual_robot(actual, {m.name: m for m in muscles}, body_names, joint_names)
    module = ModuleSpec(**{k: float(v) for k, v in data['module'].items()})
    if not 0.0 < module.bias_tension < module.tension_limit:
        raise ValueError(f'module bias_tension {module.bias_tension} N must be in (0, tension_limit '
                         f'{module.tension_limit} N)')
    if not 0.0 < module.tension_limit <= module.load_cell_limit:
        raise ValueError(f'module tension_limit {module.tension_limit} N must be in (0, load_cell_limit '
                         f'{module.load_cell_limit} N]: above it the limiter reads a saturated load cell')
    if not module.ambient_temperature < module.derating_start_temperature < module.derating_end_temperature:
        raise ValueError('module temperatures must rise: ambient < derating_start < derating_end')
    for name in data.get('calibration_posture', {}):
        if name not in joint_names:
            raise ValueError(f'calibration posture names unknown joint {name!r}')
    return RobotDescription(name=data['name'], bodies=tuple(bodies), joints=tuple(joints),
                            muscles=tuple(muscles), actual_robot=actual, module=module,
                            calibration_posture=dict(data.get('calibration_posture', {})), grasps=grasps)
