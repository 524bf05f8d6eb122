"""The geometric model of the paper: each wire is a chain of straight segments through its start point,
relay points and end point, fixed to the bones; forward kinematics over the joint tree gives its length.
This is what the controllers believe; the actual robot (see mjcf.py) differs from it."""

import numpy as np

from .description import RobotDescription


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

    def route_points_world(self, q: np.ndarray, frames: dict = None, muscles=None) -> dict:
        """World positions (m) of the route points of every muscle (or of the muscles at indices
        ``muscles``): name -> (n_points, 3) array."""
        frames = frames or self.body_frames(q)
        chosen = self.description.muscles if muscles is None else [self.description.muscles[i] for i in muscles]
        points = {}
        for muscle in chosen:
            points[muscle.name] = np.array([frames[p.body][1] + frames[p.body][0] @ p.pos for p in muscle.route])
        return points

    def muscle_lengths(self, q: np.ndarray, muscles=None) -> np.ndarray:
        """Length (m) of every muscle (or of the muscles at indices ``muscles``, in that order) at joint
        angles ``q`` (rad)."""
        points = self.route_points_world(q, muscles=muscles)
        return np.array([np.linalg.norm(np.diff(p, axis=0), axis=1).sum() for p in points.values()])

    def muscle_jacobian(self, q: np.ndarray) -> np.ndarray:
        """dl/dtheta (m/rad), muscles x joints: the analytic derivative of the segment lengths."""
        frames = self.body_frames(q)
        points = self.route_points_world(q, frames)
        jacobian = np.zeros((len(self.muscle_names), len(self.joint_names)))
        for i, muscle in enumerate(self.description.muscles):
            p = points[muscle.name]
            for k in range(len(muscle.route) - 1):
                segment = p[k + 1] - p[k]
                unit = segment / max(np.linalg.norm(segment), 1e-12)
                for end, sign in ((k + 1, 1.0), (k, -1.0)):
                    for joint in self._ancestor_joints(muscle.route[end].body):
                        axis, anchor = frames['joint:' + joint]
                        velocity = np.cross(axis, p[end] - anchor)
                        jacobian[i, self._joint_index[joint]] += sign * unit @ velocity
        return jacobian
