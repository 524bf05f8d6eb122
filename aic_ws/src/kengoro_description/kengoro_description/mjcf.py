"""MJCF generators. Both variants come from the same description:

- ``geometric``: every wire is a spatial tendon through the geometric model's route points, straight
  segments only. MuJoCo's tendon length of this model equals GeometricModel.muscle_lengths (a test).
- ``actual``: the simulated actual robot. Wires wrap around the structure (cylinder or sphere wrapping
  geoms with a side site) where the model's straight line sinks into it, runs through guides the model
  leaves out, turns some joints about a centre off the model's (``joint_centres``), and every attachment
  point is moved by a seeded offset of a few millimetres.
  The wire slides over its route with ``module.route_friction`` (tendon frictionloss).
  ``model_error_scale`` scales the wrap radii, the joint-centre shifts, the offsets and the friction;
  guides are there for any scale above 0 (0 gives the geometric routes).
  The wire's stretch under tension is part of the muscle module (kengoro_sim), not of the MJCF.

A floating body (the body's pelvis) gets a free joint; each grasp a site on its hand, a site on the bar
where that hand is at the calibration posture in the variant's own kinematics, and a connect constraint
between the two (the hands hold the bar).

Each muscle has a spatial tendon named after it and a ``general`` actuator of the same name acting on it
with unit gain: the actuator's control is the tendon force, so a wire tension T (N) is applied as ctrl = -T.
"""

from xml.sax.saxutils import quoteattr

import numpy as np

from .description import RobotDescription

_CYLINDER_HALF_LENGTH = 0.05  # m; wrapping treats the cylinder as infinite, this is only for display
_BAR_RADIUS = 0.015  # m, the bar the hands hold (display only: it has no collision)
_BAR_OVERHANG = 0.15  # m, the bar's length beyond the outermost grasp


def _fmt(values) -> str:
    return ' '.join(f'{float(v):.9g}' for v in np.atleast_1d(values))


def attachment_offsets(description: RobotDescription, model_error_scale: float) -> dict:
    """Offset (m) of every route point of the actual robot: muscle name -> (n_points, 3) array."""
    actual = description.actual_robot
    rng = np.random.default_rng(actual.attachment_seed)
    offsets = {}
    for muscle in description.muscles:
        draw = rng.normal(0.0, actual.attachment_offset_std, size=(len(muscle.route), 3))
        offsets[muscle.name] = model_error_scale * draw
    return offsets


def _by_segment(items) -> dict:
    """Wraps or guides grouped by (muscle, segment), in description order."""
    grouped = {}
    for item in items:
        grouped.setdefault((item.muscle, item.segment), []).append(item)
    return grouped


def _grasp_points(description, variant, model_error_scale, timestep) -> list:
    """World positions (m) of the grasp points at the calibration posture in this variant's own kinematics
    (the actual robot's shifted joint centres move its hands): where its bar must be for the hands to hold
    it without a jolt at the first step."""
    import mujoco  # only for descriptions with grasps

    text = build_mjcf(description, variant, model_error_scale, timestep, grasp_points=[np.zeros(3)] * len(
        description.grasps))
    model = mujoco.MjModel.from_xml_string(text)
    data = mujoco.MjData(model)
    data.qpos[[model.joint(n).qposadr[0] for n in description.joint_names]] = description.calibration_vector()
    mujoco.mj_kinematics(model, data)
    return [data.site(f'grasp_{g.name}').xpos.copy() for g in description.grasps]


def build_mjcf(description: RobotDescription, variant: str = 'actual', model_error_scale: float = 1.0,
               timestep: float = 0.0005, grasp_points=None) -> str:
    """MJCF text of ``variant`` ('geometric' or 'actual'); ``timestep`` is the physics step (s).
    ``grasp_points``: the bar's points (m, world) the grasps hold, by default where the hands are at the
    calibration posture in this variant."""
    if variant not in ('geometric', 'actual'):
        raise ValueError(f'variant must be geometric or actual, not {variant!r}')
    if model_error_scale < 0.0:
        raise ValueError('model_error_scale must be >= 0')
    actual = variant == 'actual' and model_error_scale > 0.0
    offsets = attachment_offsets(description, model_error_scale) if actual else {}
    obstacles = {o.name: o for o in description.actual_robot.obstacles} if actual else {}
    wraps = _by_segment(description.actual_robot.wraps) if actual else {}
    guides = _by_segment(description.actual_robot.guides) if actual else {}
    joint_centres = ({c.joint: c.pos * model_error_scale for c in description.actual_robot.joint_centres}
                     if actual else {})

    sites_by_body, geoms_by_body = {}, {}
    for muscle in description.muscles:
        for k, point in enumerate(muscle.route):
            pos = point.pos + offsets[muscle.name][k] if actual else point.pos
            sites_by_body.setdefault(point.body, []).append(
                f'<site name={quoteattr(f"{muscle.name}_p{k}")} pos="{_fmt(pos)}" size="0.004"/>')
    for obstacle in obstacles.values():
        radius = obstacle.radius * model_error_scale
        shape = (f'type="sphere" size="{radius:.9g}"' if obstacle.type == 'sphere' else
                 f'type="cylinder" zaxis="{_fmt(obstacle.axis)}" size="{radius:.9g} {_CYLINDER_HALF_LENGTH}"')
        geoms_by_body.setdefault(obstacle.body, []).append(
            f'<geom name={quoteattr(obstacle.name)} {shape} pos="{_fmt(obstacle.pos)}" '
            f'contype="0" conaffinity="0" group="1" rgba="0.8 0.8 0.6 0.3"/>')
    for (muscle_name, segment), muscle_guides in guides.items():
        for n, g in enumerate(muscle_guides):
            sites_by_body.setdefault(g.body, []).append(
                f'<site name={quoteattr(f"{muscle_name}_g{segment}_{n}")} pos="{_fmt(g.pos)}" size="0.003"/>')
    for (muscle_name, segment), muscle_wraps in wraps.items():
        for w in muscle_wraps:
            if w.side is None:
                continue
            body = w.side_body or obstacles[w.obstacle].body
            sites_by_body.setdefault(body, []).append(
                f'<site name={quoteattr(f"{muscle_name}_s{segment}_{w.obstacle}")} pos="{_fmt(w.side)}" '
                f'size="0.002" group="3"/>')

    equality = []
    if description.grasps:
        for g in description.grasps:
            sites_by_body.setdefault(g.body, []).append(
                f'<site name={quoteattr(f"grasp_{g.name}")} pos="{_fmt(g.pos)}" size="0.01"/>')
        bar_points = grasp_points or _grasp_points(description, variant, model_error_scale, timestep)
        for g, point in zip(description.grasps, bar_points):
            sites_by_body.setdefault('world', []).append(
                f'<site name={quoteattr(f"bar_{g.name}")} pos="{_fmt(point)}" size="0.01"/>')
            equality.append(f'    <connect name={quoteattr(f"grasp_{g.name}")} site1={quoteattr(f"grasp_{g.name}")} '
                            f'site2={quoteattr(f"bar_{g.name}")}/>')
        ends = np.array(bar_points)
        span = ends[np.argmax(ends[:, 1])] - ends[np.argmin(ends[:, 1])]
        direction = span / np.linalg.norm(span) if np.linalg.norm(span) > 0 else np.array([0.0, 1.0, 0.0])
        fromto = np.concatenate([ends[np.argmin(ends[:, 1])] - _BAR_OVERHANG * direction,
                                 ends[np.argmax(ends[:, 1])] + _BAR_OVERHANG * direction])
        geoms_by_body.setdefault('world', []).append(
            f'<geom name="bar" type="capsule" fromto="{_fmt(fromto)}" size="{_BAR_RADIUS}" contype="0" '
            f'conaffinity="0" rgba="0.5 0.5 0.5 1"/>')

    children = {}
    for body in description.bodies:
        children.setdefault(body.parent, []).append(body)

    def body_xml(body, indent):
        pad = ' ' * indent
        lines = [f'{pad}<body name={quoteattr(body.name)} pos="{_fmt(body.pos)}">']
        inertia = 'diaginertia' if len(body.inertia) == 3 else 'fullinertia'
        lines.append(f'{pad}  <inertial pos="{_fmt(body.com)}" mass="{body.mass:.9g}" '
                     f'{inertia}="{_fmt(body.inertia)}"/>')
        if body.floating:
            lines.append(f'{pad}  <freejoint name={quoteattr(f"{body.name}_free")}/>')
        for joint in body.joints:
            centre = f' pos="{_fmt(joint_centres[joint.name])}"' if joint.name in joint_centres else ''
            lines.append(f'{pad}  <joint name={quoteattr(joint.name)} type="hinge"{centre} '
                         f'axis="{_fmt(joint.axis)}" '
                         f'limited="true" range="{_fmt(joint.range)}" damping="{joint.damping:.9g}" '
                         f'armature="{joint.armature:.9g}"/>')
        for shape in body.shapes:
            where = f'fromto="{_fmt(shape.fromto)}"' if shape.fromto else f'pos="{_fmt(shape.pos)}"'
            lines.append(f'{pad}  <geom type="{shape.type}" {where} size="{shape.radius:.9g}" '
                         f'contype="0" conaffinity="0" rgba="0.9 0.9 0.9 1"/>')
        lines.extend(f'{pad}  {g}' for g in geoms_by_body.get(body.name, []))
        lines.extend(f'{pad}  {s}' for s in sites_by_body.get(body.name, []))
        for child in children.get(body.name, []):
            lines.extend(body_xml(child, indent + 2))
        lines.append(f'{pad}</body>')
        return lines

    world = []
    world.extend(f'    {g}' for g in geoms_by_body.get('world', []))
    world.extend(f'    {s}' for s in sites_by_body.get('world', []))
    for body in children.get('world', []):
        world.extend(body_xml(body, 4))

    tendons, actuators = [], []
    for muscle in description.muscles:
        items = []
        for k in range(len(muscle.route)):
            items.append(f'<site site={quoteattr(f"{muscle.name}_p{k}")}/>')
            for w in wraps.get((muscle.name, k), []):
                side = '' if w.side is None else f' sidesite={quoteattr(f"{muscle.name}_s{k}_{w.obstacle}")}'
                items.append(f'<geom geom={quoteattr(w.obstacle)}{side}/>')
            items.extend(f'<site site={quoteattr(f"{muscle.name}_g{k}_{n}")}/>'
                         for n in range(len(guides.get((muscle.name, k), []))))
        friction = (f' frictionloss="{description.module.route_friction * model_error_scale:.9g}"'
                    if actual and description.module.route_friction > 0.0 else '')
        tendons.append(f'    <spatial name={quoteattr(muscle.name)} width="0.002"{friction}>\n'
                       + '\n'.join(f'      {i}' for i in items) + '\n    </spatial>')
        actuators.append(f'    <general name={quoteattr(muscle.name)} tendon={quoteattr(muscle.name)} '
                         f'gainprm="1" ctrllimited="false"/>')

    label = f'{description.name}_{variant}' + (f'_error{model_error_scale:g}' if variant == 'actual' else '')
    return '\n'.join([
        f'<mujoco model={quoteattr(label)}>',
        '  <compiler angle="radian"/>',
        f'  <option timestep="{timestep:.9g}" integrator="implicitfast"/>',
        '  <worldbody>',
        *world,
        '  </worldbody>',
        '  <tendon>',
        *tendons,
        '  </tendon>',
        '  <actuator>',
        *actuators,
        '  </actuator>',
        *(['  <equality>', *equality, '  </equality>'] if equality else []),
        '</mujoco>',
        '',
    ])
