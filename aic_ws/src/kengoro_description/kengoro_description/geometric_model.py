"""The geometric model of the paper: each wire is a chain of straight segments through its start point,
relay points and end point, fixed to the bones; forward kinematics over the joint tree gives its length.
This is what the controllers believe; the actual robot (see mjcf.py) differs from it."""

import numpy as np

from .description import RobotDescription
from .physics import GRAVITY


def axis_rotation(axis: np.ndarray, angle: float) -> np.ndarray:
    """Rotation matrix for ``angle`` (rad) about the unit vector ``axis`` (Rodrigues)."""
    x, y, z = axis
    c, s = np.cos(angle), np.sin(angle)
    C = 1.0 - c
    return np.array([[c + x * x * C, x * y * C - z * s, x * z * C + y * s],
                     [y * x * C + z * s, c + y * y * C, y * z * C - x * s],
                     [z * x * C - y * s, z * y * C + x * s, c + z * z * C]])


class GeometricModel:
    """Muscle lengths (m) and the muscle Jacobian dl/dtheta (m/rad) of the straight-segment route model.

    Joint vectors are in ``description.joint_names`` order, muscle vectors in ``muscle_names`` order.
    """

    def __init__(self, description: RobotDescription):
        self.description = description
        self._joint_index = description.joint_index()
        self._bodies = {b.name: b for b in description.bodies}
        # Bodies in an order where each parent precedes its children.
        order, placed = [], {'world'}
        pending = list(description.bodies)
        while pending:
            progress = [b for b in pending if b.parent in placed]
            if not progress:
                raise ValueError('body tree has a cycle or an unknown parent')
            for b in progress:
                order.append(b)
                placed.add(b.name)
                pending.remove(b)
        self._order = order
        self._build_tables()
        # (body, joint) for every joint between a body and the world: the joints whose torque holds it up.
        pairs = [(i, self._joint_index[j]) for i, b in enumerate(order) for j in self._ancestor_joints(b.name)]
        self._mass_pairs = tuple(np.array(a, dtype=int) for a in zip(*pairs)) if pairs else (
            np.zeros(0, dtype=int), np.zeros(0, dtype=int))
        # What holding_torque needs of the bodies, fixed: the weight (N, upwards) per pair, the local COMs.
        masses = np.array([b.mass for b in order])
        self._pair_weight_up = -masses[self._mass_pairs[0], None] * GRAVITY
        self._local_coms = np.stack([b.com for b in order]) if order else np.zeros((0, 3))

    @property
    def joint_names(self) -> list:
        return self.description.joint_names

    @property
    def muscle_names(self) -> list:
        return self.description.muscle_names

    def body_frames(self, q: np.ndarray) -> dict:
        """World pose of every body: name -> (rotation 3x3, origin (m)), plus each joint's world axis and
        anchor: ``'joint:<name>'`` -> (axis, anchor)."""
        q = np.asarray(q, dtype=float)
        frames = {'world': (np.eye(3), np.zeros(3))}
        for body in self._order:
            parent_rotation, parent_origin = frames[body.parent]
            origin = parent_origin + parent_rotation @ body.pos
            rotation = parent_rotation
            for joint in body.joints:
                axis_world = rotation @ joint.axis
                frames['joint:' + joint.name] = (axis_world, origin)
                rotation = rotation @ axis_rotation(joint.axis, q[self._joint_index[joint.name]])
            frames[body.name] = (rotation, origin)
        return frames

    def _ancestor_joints(self, body_name: str) -> list:
        joints = []
        while body_name != 'world':
            body = self._bodies[body_name]
            joints.extend(j.name for j in body.joints)
            body_name = body.parent
        return joints

    def _build_tables(self) -> None:
        """Index arrays over every route point and segment of every muscle, so that a posture's lengths and
        Jacobian are a few vectorised operations instead of Python loops over muscles, segments and
        joints (the service answers the 116-muscle body in well under a millisecond)."""
        description = self.description
        body_index = {b.name: i for i, b in enumerate(self._order)}
        body_index['world'] = len(self._order)
        self._frame_names = [b.name for b in self._order] + ['world']
        self._point_body, self._point_pos, self._muscle_rows = [], [], {}
        seg_from, seg_to, seg_muscle, pair_row, pair_point, pair_joint, pair_sign, pair_segment = ([] for _ in range(8))
        for row, muscle in enumerate(description.muscles):
            first = len(self._point_body)
            for point in muscle.route:
                self._point_body.append(body_index[point.body])
                self._point_pos.append(point.pos)
            self._muscle_rows[row] = np.arange(first, len(self._point_body))
            for k in range(len(muscle.route) - 1):
                segment = len(seg_from)
                seg_from.append(first + k)
                seg_to.append(first + k + 1)
                seg_muscle.append(row)
                for end, sign in ((k + 1, 1.0), (k, -1.0)):
                    for joint in self._ancestor_joints(muscle.route[end].body):
                        pair_row.append(row)
                        pair_point.append(first + end)
                        pair_joint.append(self._joint_index[joint])
                        pair_sign.append(sign)
                        pair_segment.append(segment)
        self._point_body = np.array(self._point_body, dtype=int)
        self._point_pos = np.array(self._point_pos, dtype=float).reshape(-1, 3)
        self._segments = (np.array(seg_from, dtype=int), np.array(seg_to, dtype=int), np.array(seg_muscle, dtype=int))
        self._pairs = tuple(np.array(a, dtype=dtype) for a, dtype in (
            (pair_row, int), (pair_point, int), (pair_joint, int), (pair_sign, float), (pair_segment, int)))

    def _points(self, frames: dict) -> np.ndarray:
        """World positions (m) of every route point, (points, 3)."""
        rotations = np.stack([frames[n][0] for n in self._frame_names])
        origins = np.stack([frames[n][1] for n in self._frame_names])
        return origins[self._point_body] + np.einsum('pij,pj->pi', rotations[self._point_body], self._point_pos)

    def route_points_world(self, q: np.ndarray, frames: dict = None, muscles=None) -> dict:
        """World positions (m) of the route points of every muscle (or of the muscles at indices
        ``muscles``): name -> (n_points, 3) array."""
        points = self._points(frames or self.body_frames(q))
        rows = range(len(self.description.muscles)) if muscles is None else muscles
        return {self.description.muscles[r].name: points[self._muscle_rows[r]] for r in rows}

    def muscle_lengths(self, q: np.ndarray, muscles=None) -> np.ndarray:
        """Length (m) of every muscle (or of the muscles at indices ``muscles``, in that order) at joint
        angles ``q`` (rad)."""
        points = self._points(self.body_frames(q))
        seg_from, seg_to, seg_muscle = self._segments
        lengths = np.bincount(seg_muscle, weights=np.linalg.norm(points[seg_to] - points[seg_from], axis=1),
                              minlength=len(self.description.muscles))
        return lengths if muscles is None else lengths[np.asarray(muscles, dtype=int)]

    def holding_torque(self, q: np.ndarray) -> np.ndarray:
        """Joint torque (N m, joint order) that holds posture ``q`` (rad) still against gravity: at each
        joint, the moment of the weight of every body it carries, about its axis (MuJoCo's qfrc_bias at
        zero velocity). A floating body's joints are counted from the floating body outwards, as if it were
        held; contacts (a hand on a bar) are not modelled."""
        frames = self.body_frames(q)
        body, joint = self._mass_pairs
        rotations = np.stack([frames[b.name][0] for b in self._order])
        origins = np.stack([frames[b.name][1] for b in self._order])
        coms = origins + np.einsum('bij,bj->bi', rotations, self._local_coms)
        axes = np.stack([frames['joint:' + name][0] for name in self.joint_names])
        anchors = np.stack([frames['joint:' + name][1] for name in self.joint_names])
        moments = np.einsum('ij,ij->i', axes[joint],
                            np.cross(coms[body] - anchors[joint], self._pair_weight_up))
        return np.bincount(joint, weights=moments, minlength=len(self.joint_names))

    def muscle_jacobian(self, q: np.ndarray) -> np.ndarray:
        """dl/dtheta (m/rad), muscles x joints: the analytic derivative of the segment lengths. Each end of
        a segment moves with the joints between its body and the world: d|p1 - p0| = u . (dp1 - dp0), with
        dp/dtheta_j = axis_j x (p - anchor_j)."""
        frames = self.body_frames(q)
        points = self._points(frames)
        seg_from, seg_to, _ = self._segments
        segment = points[seg_to] - points[seg_from]
        unit = segment / np.maximum(np.linalg.norm(segment, axis=1), 1e-12)[:, None]
        axes = np.stack([frames['joint:' + name][0] for name in self.joint_names])
        anchors = np.stack([frames['joint:' + name][1] for name in self.joint_names])
        row, point, joint, sign, seg = self._pairs
        velocity = np.cross(axes[joint], points[point] - anchors[joint])
        contribution = sign * np.einsum('ij,ij->i', unit[seg], velocity)
        jacobian = np.zeros((len(self.muscle_names), len(self.joint_names)))
        np.add.at(jacobian, (row, joint), contribution)
        return jacobian
