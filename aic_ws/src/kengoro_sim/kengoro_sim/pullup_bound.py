"""How far a pull-up can go at all: the elbow flexion torque the hanging body needs against what the elbow
flexors can give at the 50 kgf limit, at the pull-up's postures. No rclpy.

- Needed (N m, per elbow): MuJoCo's inverse dynamics (mj_inverse, constraints off, zero velocity and
  acceleration: the generalised gravity force) of the actual robot at the posture, less what the bar's
  forces on the hands carry: tau = qfrc_inverse - J_hands^T f, with f the hands' forces that balance the
  floating pelvis (its 6 rows of the same equation, least squares; the one force the two point grips leave
  free, the hands pulling apart or together along the bar, is taken as none). The body hangs as a body at
  rest does: its pitch about the bar is the one that puts its centre of mass under the hands, found by
  bisection. ``pelvis_residual`` (N or N m) says how well the pelvis is balanced (0 for a symmetric body).
  Negative = the flexion direction (elbow_pitch < 0 flexes).
- Available (N m, per elbow): the elbow flexors (the muscles whose length grows with elbow_pitch, G > 0 in
  the geometric model's Jacobian G = dl/dtheta) all at the module's ``tension_limit``:
  sum_flexors G_i T_limit; ``net_available`` subtracts the extensors held at T_bias.
- The bound: the largest elbow flexion along the pull-up at which the needed torque is within the net
  available one (``flexion_bound``).

The pull-up's postures: from the hanging posture to the pulled one, every joint linearly in the elbow's
fraction, as config/experiments/dangling.yaml's targets move (``pullup_postures``).

    python -m kengoro_sim.pullup_bound     # the table of docs/load_sharing.md
"""

import argparse
import math

import mujoco
import numpy as np
from kengoro_description import GeometricModel, build_mjcf, load_description

PULLED = {'elbow_pitch': -90.0, 'shoulder_abduction': 60.0, 'scapula_upward_rotation': 20.0}
"""deg: dangling.yaml's pulled posture, per arm (the hanging one is the body's calibration posture)."""


class HangingBody:
    """The actual robot (MuJoCo) hanging from its grasps, for static torques at given joint postures."""

    def __init__(self, description, model_error_scale=1.0):
        self.description = description
        self.model = mujoco.MjModel.from_xml_string(build_mjcf(description, 'actual', model_error_scale))
        self.model.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONSTRAINT)
        self.data = mujoco.MjData(self.model)
        self.geometric_model = GeometricModel(description)
        names = description.joint_names
        self.qpos_adr = np.array([self.model.joint(n).qposadr[0] for n in names])
        self.dof_adr = np.array([self.model.joint(n).dofadr[0] for n in names])
        free = [j for j in range(self.model.njnt) if self.model.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE]
        if len(free) != 1 or not description.grasps:
            raise ValueError(f'{description.name}: needs one floating body and grasps')
        self.free_qpos = self.model.jnt_qposadr[free[0]]
        self.free_dof = self.model.jnt_dofadr[free[0]]
        self.sites = [self.model.site(f'grasp_{g.name}').id for g in description.grasps]
        self.root_body = self.model.jnt_bodyid[free[0]]
        self.weight = -float(self.model.opt.gravity[2]) * float(np.sum(self.model.body_mass))

    def _pose(self, q, pitch):
        d = self.data
        d.qpos[self.qpos_adr] = q
        d.qpos[self.free_qpos + 3:self.free_qpos + 7] = [math.cos(pitch / 2), 0.0, math.sin(pitch / 2), 0.0]
        d.qvel[:] = 0.0
        d.qacc[:] = 0.0
        mujoco.mj_kinematics(self.model, d)
        mujoco.mj_comPos(self.model, d)
        hands = np.array([d.site_xpos[s] for s in self.sites])
        return float(d.subtree_com[self.root_body][0] - hands[:, 0].mean())

    def hang(self, q):
        """Pitch (rad) about the bar's axis (world y) that puts the centre of mass under the hands."""
        low, high = -math.pi / 2, math.pi / 2
        if self._pose(q, low) * self._pose(q, high) > 0.0:
            raise ValueError('no pitch puts the centre of mass under the hands')
        for _ in range(60):
            mid = 0.5 * (low + high)
            if self._pose(q, low) * self._pose(q, mid) <= 0.0:
                high = mid
            else:
                low = mid
        return 0.5 * (low + high)

    def joint_torques(self, q):
        """(tau N m per joint of the description, pelvis residual) with the body hanging at rest at q."""
        self._pose(q, self.hang(q))
        m, d = self.model, self.data
        mujoco.mj_inverse(m, d)
        gravity = d.qfrc_inverse.copy()
        jacobian = []
        for s in self.sites:
            jp = np.zeros((3, m.nv))
            mujoco.mj_jacSite(m, d, jp, None, s)
            jacobian.append(jp)
        jacobian = np.vstack(jacobian)
        base = slice(self.free_dof, self.free_dof + 6)
        forces, *_ = np.linalg.lstsq(jacobian[:, base].T, gravity[base], rcond=None)
        residual = float(np.max(np.abs(gravity[base] - jacobian[:, base].T @ forces)))
        tau = gravity - jacobian.T @ forces
        return tau[self.dof_adr], residual


def pullup_postures(description, fractions):
    """Joint postures (rad, description order) at ``fractions`` of the pull-up, 0 hanging, 1 pulled."""
    hanging = description.calibration_vector()
    pulled = hanging.copy()
    index = description.joint_index()
    for side in ('right', 'left'):
        for joint, degrees in PULLED.items():
            pulled[index[f'{side}_{joint}']] = math.radians(degrees)
    return [hanging + f * (pulled - hanging) for f in fractions]


def elbow_flexor_torque(description, geometric_model, q, joint, tension_bias=None):
    """(available, net) flexion torque (N m, magnitude) at ``joint`` from its flexors at the module's
    tension_limit; net with its extensors at T_bias (``tension_bias`` N, the module's by default)."""
    column = geometric_model.muscle_jacobian(q)[:, description.joint_index()[joint]]
    module = description.module
    bias = module.bias_tension if tension_bias is None else tension_bias
    available = float(np.sum(column[column > 0.0]) * module.tension_limit)
    return available, available + float(np.sum(column[column < 0.0]) * bias)


def bound_table(model='body', steps=19, model_error_scale=1.0):
    """Rows along the pull-up: elbow flexion (deg), per side the needed, available and net available
    flexion torque (N m), and the pelvis residual."""
    description = load_description(model)
    body = HangingBody(description, model_error_scale)
    index = description.joint_index()
    rows = []
    for q in pullup_postures(description, np.linspace(0.0, 1.0, steps)):
        tau, residual = body.joint_torques(q)
        row = {'flexion_deg': -math.degrees(q[index['right_elbow_pitch']]), 'pelvis_residual': residual}
        for side in ('right', 'left'):
            joint = f'{side}_elbow_pitch'
            available, net = elbow_flexor_torque(description, body.geometric_model, q, joint)
            needed = max(0.0, -float(tau[index[joint]]))  # flexion is negative elbow_pitch
            row[side] = {'needed': needed, 'available': available, 'net_available': net}
        rows.append(row)
    return rows


def flexion_bound(rows, side):
    """The largest flexion (deg) of ``rows`` up to which the needed torque never exceeded the net available,
    linearly interpolated between the last feasible row and the first infeasible one."""
    last = None
    for row in rows:
        margin = row[side]['net_available'] - row[side]['needed']
        if margin < 0.0:
            if last is None:
                return 0.0
            m0 = last[side]['net_available'] - last[side]['needed']
            x0, x1 = last['flexion_deg'], row['flexion_deg']
            return x0 + (x1 - x0) * m0 / (m0 - margin)
        last = row
    return rows[-1]['flexion_deg']


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--model', default='body')
    parser.add_argument('--steps', type=int, default=19)
    parser.add_argument('--model-error-scale', type=float, default=1.0)
    args = parser.parse_args(argv)
    rows = bound_table(args.model, args.steps, args.model_error_scale)
    print('| elbow flexion (deg) | needed R / L (N m) | flexors at 50 kgf R / L (N m) | net of T_bias R / L (N m) '
          '| pelvis residual |')
    print('|---|---|---|---|---|')
    for r in rows:
        print(f"| {r['flexion_deg']:.0f} | {r['right']['needed']:.1f} / {r['left']['needed']:.1f} | "
              f"{r['right']['available']:.1f} / {r['left']['available']:.1f} | "
              f"{r['right']['net_available']:.1f} / {r['left']['net_available']:.1f} | {r['pelvis_residual']:.2g} |")
    for side in ('right', 'left'):
        print(f'{side}: bound {flexion_bound(rows, side):.1f} deg')


if __name__ == '__main__':
    main()
