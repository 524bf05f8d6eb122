"""The actual robot as the videos and the viewer draw it. No rclpy; the GL context is the caller's.

``DisplayModel`` compiles the sim's own MJCF of the actual robot (``build_mjcf(description, 'actual', ...)``:
the same bodies, joint centres, wraps and guides, so MuJoCo draws the wires where the simulated ones run)
with what only drawing needs: the wires get a material that shows their colour of the tension scale
unshaded where they face the camera, and the route sites are hidden. Its posture comes from a recording:
the joint angles by name; a floating body held on a bar (the full body hanging) is placed from its grasps
(``place_on_bar``), since the recording has the joints, not where the pelvis is.

Cameras come from the model and the recorded motion (``moving_points``, ``fit_camera``): the points of
every part that moves in the recording and of every wire whose path moves, and a free camera that has them
all in its image, centred, looking at the robot's front or at its right side."""

import math

import mujoco
import numpy as np

from kengoro_description import build_mjcf

from .colours import TensionScale

WIRE_MATERIAL = 'aic_wire'
HEADLIGHT_AMBIENT = 0.3
HEADLIGHT_DIFFUSE = 1.0 - HEADLIGHT_AMBIENT
"""MuJoCo's headlight (it sits at the camera) with ambient and diffuse adding up to 1: a surface facing the
camera shows its own colour, one seen edge-on the ambient part of it. The wires' material has no specular
highlight, so a wire is drawn in exactly its colour of the scale on its centre line and darker towards its
edges: the legend shows what the wires show."""

WIRE_WIDTH_PX = 5.0
"""Drawn wire diameter (pixels, at the distance of the camera's target): the real wires (2 mm) would be a
pixel or less in a view of a whole arm; at 5 px a wire's colour reads at a glance and its centre line keeps
the exact colour of its tension."""

RENDER_SLICES = 12
"""Facets around a drawn capsule or sphere, and no multisampling: with Mesa's software renderer (llvmpipe,
what a machine without a GPU has) MuJoCo's defaults (28 facets, 4x multisampling) cost 20 times as much
(measured: the full body at 480 px, 242 ms against 12 ms an image) for edges a little smoother."""

BACKGROUND_TOP, BACKGROUND_BOTTOM = (0.42, 0.45, 0.50), (0.10, 0.10, 0.12)
"""RGB of the background's gradient (a skybox): dark enough for the white bones, grey-blue so that no wire
colour is lost in it."""

VIEW_AZIMUTH_DEG = {'front': 180.0, 'side': 90.0}
"""Free-camera azimuth of each view: 'front' looks at the robot's front (the camera on +x, the robot's
anterior side), 'side' at its right side (the camera on -y; the arm model is a right arm)."""

ELEVATION_DEG = -12.0
"""Camera elevation: slightly from above, so that limbs in front of each other are told apart, as in the
paper's photographs."""

FRAME_MARGIN = 1.12
"""The moving parts fill 1/FRAME_MARGIN of the image: a little room around the motion."""

MOVE_TOLERANCE = 0.005
"""m: a body (or a wire's path point) that moves less than this over the recording does not move."""


class DisplayModel:
    """The actual robot of ``description`` for display: ``model``, ``data`` and the colour ``scale``.
    ``model_error_scale`` as the sim ran it (None: ``build_mjcf``'s default); ``max_image_size`` (px) sizes
    the offscreen buffer."""

    def __init__(self, description, model_error_scale=None, max_image_size: int = 640):
        self.description = description
        extra = {} if model_error_scale is None else {'model_error_scale': float(model_error_scale)}
        spec = mujoco.MjSpec.from_string(build_mjcf(description, 'actual', **extra))
        spec.add_material(name=WIRE_MATERIAL, specular=0.0, shininess=0.0, reflectance=0.0)
        for tendon in spec.tendons:
            tendon.material = WIRE_MATERIAL
        spec.visual.headlight.ambient = [HEADLIGHT_AMBIENT] * 3
        spec.visual.headlight.diffuse = [HEADLIGHT_DIFFUSE] * 3
        spec.add_texture(name='aic_background', type=mujoco.mjtTexture.mjTEXTURE_SKYBOX,
                         builtin=mujoco.mjtBuiltin.mjBUILTIN_GRADIENT, rgb1=list(BACKGROUND_TOP),
                         rgb2=list(BACKGROUND_BOTTOM), width=64, height=384)
        spec.visual.quality.offsamples = 0
        spec.visual.quality.numslices = RENDER_SLICES
        spec.visual.quality.numstacks = RENDER_SLICES // 2
        spec.visual.global_.offwidth = max(spec.visual.global_.offwidth, int(max_image_size))
        spec.visual.global_.offheight = max(spec.visual.global_.offheight, int(max_image_size))
        self.model = spec.compile()
        self.data = mujoco.MjData(self.model)
        self.scale = TensionScale.of(description)
        self.option = mujoco.MjvOption()
        self.option.sitegroup[:] = 0          # the route points: the wires show where they run
        model = self.model
        self._qpos_adr = {j.name: model.joint(j.name).qposadr[0] for j in description.joints}
        self._tendon_id = {name: model.tendon(name).id for name in description.muscle_names}
        self._bar = _Bar(model, description)
        self.set_joints(description.joint_names, description.calibration_vector())

    # --- posture -----------------------------------------------------------------------------------------
    def set_joints(self, names, positions) -> None:
        """Joint angles (rad) by name (joints the recording does not name keep theirs); a floating body on
        a bar is placed from its grasps. Then the model's positions and wire paths are computed."""
        qpos = self.data.qpos
        for name, value in zip(names, positions):
            adr = self._qpos_adr.get(name)
            if adr is not None and math.isfinite(value):
                qpos[adr] = value
        if self._bar.holds:
            self._bar.place(self.model, self.data)
        mujoco.mj_fwdPosition(self.model, self.data)

    def set_qpos(self, qpos) -> None:
        """The whole configuration (the sim's ``qpos``, same layout: the live viewer)."""
        self.data.qpos[:] = qpos
        mujoco.mj_fwdPosition(self.model, self.data)

    def set_tensions(self, names, tension) -> None:
        """Colour the wires of muscles ``names`` by their tension (N)."""
        ids = [self._tendon_id[n] for n in names if n in self._tendon_id]
        known = np.array([n in self._tendon_id for n in names])
        self.model.tendon_rgba[ids] = self.scale.rgba(np.asarray(tension, dtype=float)[known])

    def set_wire_width(self, camera: mujoco.MjvCamera, image_height: int) -> None:
        """Draw every wire WIRE_WIDTH_PX wide at the distance of ``camera``'s target in an image
        ``image_height`` px high."""
        metres_per_px = 2.0 * camera.distance * math.tan(math.radians(self.model.vis.global_.fovy) / 2.0) \
            / image_height
        self.model.tendon_width[:] = 0.5 * WIRE_WIDTH_PX * metres_per_px

    def tendon_path(self, name: str) -> np.ndarray:
        """World points (m) of a wire's path as drawn: its sites and the tangent points of its wraps."""
        tendon = self._tendon_id[name]
        start, count = self.data.ten_wrapadr[tendon], self.data.ten_wrapnum[tendon]
        return self.data.wrap_xpos.reshape(-1, 3)[start:start + count].copy()


class _Bar:
    """A floating body held on the bar by its grasps (the full body hanging): where its root is, from the
    joint angles alone. The recording has the joints, not the pelvis; the pelvis is placed so that the two
    outermost grasps lie on their bar points (along the bar) and the body's centre of mass hangs straight
    below the bar, as a body at rest hangs. A body swinging about the bar is drawn at rest (the sim's
    swing, measured at the start of a hang: +-2.5 cm of the centre of mass, about 1.5 deg)."""

    def __init__(self, model, description):
        floating = [b.name for b in description.bodies if b.floating]
        grasps = list(description.grasps)
        self.holds = bool(floating) and len(grasps) >= 2
        if not self.holds:
            return
        self.root = model.body(floating[0]).id
        self.qpos_adr = model.joint(f'{floating[0]}_free').qposadr[0]
        self.qpos0 = model.qpos0[self.qpos_adr:self.qpos_adr + 7].copy()
        bars = [model.site(f'bar_{g.name}').id for g in grasps]
        hands = [model.site(f'grasp_{g.name}').id for g in grasps]
        data = mujoco.MjData(model)
        mujoco.mj_kinematics(model, data)
        y = data.site_xpos[bars, 1]
        # The bar runs between the outermost grasps (as mjcf.py builds it).
        first, last = int(np.argmin(y)), int(np.argmax(y))
        self.hands = (hands[first], hands[last])
        self.bar_points = data.site_xpos[[bars[first], bars[last]]].copy()
        self.subtree = np.flatnonzero(model.body_rootid == self.root)
        self.mass = model.body_mass[self.subtree]

    def place(self, model, data) -> None:
        """Set the free joint in ``data.qpos`` from the joint angles already there."""
        adr = self.qpos_adr
        data.qpos[adr:adr + 7] = self.qpos0
        mujoco.mj_kinematics(model, data)
        hand_a, hand_b = data.site_xpos[self.hands[0]].copy(), data.site_xpos[self.hands[1]].copy()
        com = self.mass @ data.xipos[self.subtree] / self.mass.sum()
        bar_a, bar_b = self.bar_points
        hand_mid, bar_mid = 0.5 * (hand_a + hand_b), 0.5 * (bar_a + bar_b)
        along = (bar_b - bar_a) / np.linalg.norm(bar_b - bar_a)
        # The hands' line onto the bar's line, then a turn about the bar that puts the centre of mass below.
        first = _rotation_between(hand_b - hand_a, along)
        arm = first @ (com - hand_mid)
        arm -= (arm @ along) * along
        down = -(np.array([0.0, 0.0, 1.0]) - along[2] * along)
        angle = math.atan2(np.cross(arm, down) @ along, arm @ down) if np.linalg.norm(arm) > 1e-9 else 0.0
        rotation = _axis_angle(along, angle) @ first
        root_pos = self.qpos0[:3]
        quat = np.empty(4)
        mujoco.mju_mat2Quat(quat, rotation.ravel())
        new_quat = np.empty(4)
        mujoco.mju_mulQuat(new_quat, quat, self.qpos0[3:])
        data.qpos[adr:adr + 3] = rotation @ (root_pos - hand_mid) + bar_mid
        data.qpos[adr + 3:adr + 7] = new_quat


def _axis_angle(axis, angle) -> np.ndarray:
    """Rotation matrix of ``angle`` (rad) about the unit vector ``axis``."""
    x, y, z = axis
    k = np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])
    return np.eye(3) + math.sin(angle) * k + (1.0 - math.cos(angle)) * (k @ k)


def _rotation_between(a, b) -> np.ndarray:
    """The smallest rotation taking the direction of ``a`` to that of ``b``."""
    a, b = a / np.linalg.norm(a), b / np.linalg.norm(b)
    axis = np.cross(a, b)
    s, c = np.linalg.norm(axis), float(a @ b)
    if s < 1e-12:
        if c > 0.0:
            return np.eye(3)
        ortho = np.cross(a, [1.0, 0.0, 0.0] if abs(a[0]) < 0.9 else [0.0, 1.0, 0.0])
        return _axis_angle(ortho / np.linalg.norm(ortho), math.pi)
    return _axis_angle(axis / s, math.atan2(s, c))


# --- cameras -------------------------------------------------------------------------------------------------
_AXES = np.concatenate([np.eye(3), -np.eye(3)])


def geom_ends(model, data) -> np.ndarray:
    """(geoms, 2, 3): the end points (m, world) of each geom's axis: a capsule's or cylinder's two ends, a
    sphere's centre twice; the geom's radius (``geom_size[:, 0]``) reaches around them."""
    half = np.where(np.isin(model.geom_type, (mujoco.mjtGeom.mjGEOM_CAPSULE, mujoco.mjtGeom.mjGEOM_CYLINDER)),
                    model.geom_size[:, 1], 0.0)
    axis = data.geom_xmat.reshape(-1, 3, 3)[:, :, 2] * half[:, None]
    return np.stack([data.geom_xpos - axis, data.geom_xpos + axis], axis=1)


def geom_points(model, ends, which=None) -> np.ndarray:
    """(n, 3) points (m) around geoms: their ends (``geom_ends``) a radius away along each axis; ``which``
    selects geoms (all by default)."""
    which = np.arange(model.ngeom) if which is None else which
    reach = model.geom_size[which, 0]
    return (ends[which][:, :, None, :] + reach[:, None, None, None] * _AXES[None, None]).reshape(-1, 3)


def moving_points(display: DisplayModel, postures) -> np.ndarray:
    """(n, 3) world points (m) of what moves over ``postures`` (an iterable of (joint names, angles)):
    around every geom whose ends move by more than MOVE_TOLERANCE (``geom_points``), and every point of a
    wire whose path moves, at every posture. With nothing moving, the whole robot."""
    model, data = display.model, display.data
    ends, wire_points = [], []
    for names, angles in postures:
        display.set_joints(names, angles)
        ends.append(geom_ends(model, data))
        wire_points.append({n: display.tendon_path(n) for n in display.description.muscle_names})
    if not ends:
        raise ValueError('no posture to frame')
    moved = np.flatnonzero(np.ptp(np.array(ends), axis=0).max(axis=(1, 2)) > MOVE_TOLERANCE)
    points = [geom_points(model, e, moved) for e in ends]
    for name in display.description.muscle_names:
        paths = [w[name] for w in wire_points]
        if len({len(p) for p in paths}) > 1 or np.ptp(np.array(paths), axis=0).max() > MOVE_TOLERANCE:
            points += paths
    points = np.concatenate(points)
    return points if len(points) else geom_points(model, ends[-1])


def view_facing_motion(points) -> str:
    """The view that sees the motion in its plane: 'side' when the moving parts spread more front to back
    (x) than left to right (y), else 'front'."""
    extent = np.ptp(np.asarray(points), axis=0)
    return 'side' if extent[0] >= extent[1] else 'front'


def fit_camera(model, points, view: str, aspect: float = 1.0) -> mujoco.MjvCamera:
    """A free camera of ``view`` ('front' or 'side') from which every one of ``points`` (m, world) is in the
    image (``aspect`` = width / height) with FRAME_MARGIN, aimed so that they are centred in it."""
    if view not in VIEW_AZIMUTH_DEG:
        raise ValueError(f'unknown view {view!r}; views: {", ".join(VIEW_AZIMUTH_DEG)}')
    points = np.asarray(points, dtype=float)
    camera = mujoco.MjvCamera()
    camera.type = mujoco.mjtCamera.mjCAMERA_FREE
    camera.azimuth = VIEW_AZIMUTH_DEG[view]
    camera.elevation = ELEVATION_DEG
    forward, up, right = camera_axes(camera.azimuth, camera.elevation)
    tan_y = math.tan(math.radians(model.vis.global_.fovy) / 2.0) / FRAME_MARGIN
    tan_x = tan_y * aspect
    lookat = 0.5 * (points.min(axis=0) + points.max(axis=0))
    for _ in range(3):      # perspective shifts the picture off centre: aim again at the middle of it
        relative = points - lookat
        # A point at depth (d + p.forward) must have |p.right| <= tan_x (d + p.forward), |p.up| likewise.
        distance = max(float(np.max(np.maximum(np.abs(relative @ right) / tan_x, np.abs(relative @ up) / tan_y)
                                    - relative @ forward)), 1e-3)
        depth = distance + relative @ forward
        x, y = (relative @ right) / depth, (relative @ up) / depth
        lookat = lookat + distance * (0.5 * (x.min() + x.max()) * right + 0.5 * (y.min() + y.max()) * up)
    relative = points - lookat
    camera.lookat[:] = lookat
    camera.distance = max(float(np.max(np.maximum(np.abs(relative @ right) / tan_x, np.abs(relative @ up) / tan_y)
                                       - relative @ forward)), 1e-3)
    return camera


def camera_axes(azimuth_deg: float, elevation_deg: float) -> tuple:
    """(forward, up, right) unit vectors of a free camera (MuJoCo's convention, mjv_cameraInModel)."""
    a, e = math.radians(azimuth_deg), math.radians(elevation_deg)
    forward = np.array([math.cos(e) * math.cos(a), math.cos(e) * math.sin(a), math.sin(e)])
    up = np.array([-math.sin(e) * math.cos(a), -math.sin(e) * math.sin(a), math.cos(e)])
    return forward, up, np.cross(forward, up)
