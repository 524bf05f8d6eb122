"""How far a pull-up can go at all: the elbow flexion torque the hanging body needs against what the elbow
flexors can give at the 50 kgf limit, at the pull-up's postures. No rclpy.

- Needed (N m, per elbow): MuJoCo's inverse dynamics (mj_inverse, constraints off, zero velocity and
  acceleration: the generalised gravity force) of the actual robot at the posture, less what the bar's
  forces on the hands carry: tau = qfrc_inverse - J_hands^T f, with f the hands' forces that balance the
  floating pelvis (its 6 rows of the same equation, least squares; the one force the two point grips leave
  free, the hands pulling apart or together along the bar, is taken as none). The body hangs as a body at
  rest does: its pitch about the bar is the one that puts its centre of mass under the hands, found by
  bisection. ``pelvis_residual`` (N or N m) says how well the pelvis is balanced (0 for a symmetric body).
  Reported as the flexion torque needed (elbow_pitch < 0 flexes); negative where the load itself flexes the
  elbow and the extensors must hold it.
- Available (N m, per elbow): the elbow flexors (the muscles whose length grows with elbow_pitch, G > 0 in
  the geometric model's Jacobian G = dl/dtheta) all at the module's ``tension_limit``:
  sum_flexors G_i T_limit; ``net_available`` subtracts the extensors held at T_bias.
- The bound: the largest elbow flexion along the pull-up at which the needed torque is within the net
  available one (``flexion_bound``).
- What the paper's stiffness law gives (N m, per elbow; ``stiffness_law_torque``): the elbow's flexors as
  agonists, T_i = T_bias + k max(0, l_i(q) - l_i(q_target)), the extensors inhibited at T_bias, with the
  lengths of the geometric model (an exact model: the actual robot's error left out) and q_target the
  commanded pulled posture; k is ``PAPER_STIFFNESS``. Where it falls below the need, a stiffness
  controller holds the elbow (its equilibrium, ``flexion_bound(rows, side, 'stiffness_law')``), however the
  load is shared among the flexors: sharing that keeps the law's joint torque keeps this.
- The same for every joint of the arm (``available_torque``: the muscles crossing it at the limit, in the
  direction the joint needs, each counted at that joint alone): an upper bound of what the arm can hold,
  which says which joint gives out first.

The pull-up's postures: from the hanging posture to the pulled one, every joint linearly in the elbow's
fraction, as config/experiments/dangling.yaml's targets move (``pullup_postures``).

    pullup_bound     # the tables of docs/load_sharing.md
    pullup_bound --hold shoulder_abduction=120.5 ...   # other arm joints held
"""

import argparse
import math

import mujoco
import numpy as np

from aic_common.constants import PAPER_STIFFNESS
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


def elbow_flexor_torque(description, geometric_model, q, joint, bias_tension=None):
    """(available, net) flexion torque (N m, magnitude) at ``joint`` from its flexors at the module's
    tension_limit; net with its extensors at T_bias (``bias_tension`` N, the module's by default)."""
    column = geometric_model.muscle_jacobian(q)[:, description.joint_index()[joint]]
    module = description.module
    bias = module.bias_tension if bias_tension is None else bias_tension
    available = float(np.sum(column[column > 0.0]) * module.tension_limit)
    return available, available + float(np.sum(column[column < 0.0]) * bias)


def stiffness_law_torque(description, geometric_model, q, q_target, joint, stiffness=PAPER_STIFFNESS):
    """Flexion torque (N m; < 0 extends) at ``joint`` from the stiffness law at posture ``q`` (rad) with the
    target ``q_target``: the joint's flexors (G > 0 at q) at T_bias + ``stiffness`` (N/m) times their length
    above the target length, its extensors at T_bias, every other muscle left out."""
    column = geometric_model.muscle_jacobian(q)[:, description.joint_index()[joint]]
    stretch = geometric_model.muscle_lengths(q) - geometric_model.muscle_lengths(q_target)
    bias = description.module.bias_tension
    tension = np.where(column > 0.0, bias + stiffness * np.clip(stretch, 0.0, None), bias)
    return float(column @ tension)


ARM_JOINTS = ('scapula_elevation', 'scapula_abduction', 'scapula_upward_rotation', 'shoulder_abduction',
              'shoulder_flexion', 'shoulder_rotation', 'elbow_pitch')


def available_torque(description, geometric_model, q, joint, needed):
    """Torque (N m, magnitude) the muscles crossing ``joint`` can give in the direction of ``needed`` (N m,
    signed, the joint's own sign) at the module's tension_limit, each muscle counted at this joint alone (an
    upper bound: a muscle that crosses other joints too loads them as well). A wire pulls the way that
    shortens it: its torque is -G T."""
    column = geometric_model.muscle_jacobian(q)[:, description.joint_index()[joint]]
    helping = np.clip(-np.sign(needed) * column, 0.0, None)
    return float(np.sum(helping) * description.module.tension_limit)


def held_postures(description, held, flexions_deg):
    """Postures (rad) with the arm joints of ``held`` (name without side -> deg, both sides) fixed and the
    elbows at each of ``flexions_deg`` (deg of flexion); every other joint at the hanging posture."""
    index = description.joint_index()
    base = description.calibration_vector()
    for side in ('right', 'left'):
        for joint, degrees in held.items():
            base[index[f'{side}_{joint}']] = math.radians(degrees)
    postures = []
    for flexion in flexions_deg:
        q = base.copy()
        for side in ('right', 'left'):
            q[index[f'{side}_elbow_pitch']] = -math.radians(flexion)
        postures.append(q)
    return postures


def bound_table(model='body', steps=19, model_error_scale=1.0, held=None):
    """Rows along the pull-up: elbow flexion (deg), per side the needed, available and net available
    flexion torque (N m), and the pelvis residual."""
    description = load_description(model)
    body = HangingBody(description, model_error_scale)
    index = description.joint_index()
    rows = []
    postures = (held_postures(description, held, np.linspace(0.0, 90.0, steps)) if held else
                pullup_postures(description, np.linspace(0.0, 1.0, steps)))
    commanded = pullup_postures(description, [1.0])[0]
    for q in postures:
        tau, residual = body.joint_torques(q)
        row = {'flexion_deg': -math.degrees(q[index['right_elbow_pitch']]), 'pelvis_residual': residual}
        for side in ('right', 'left'):
            joint = f'{side}_elbow_pitch'
            available, net = elbow_flexor_torque(description, body.geometric_model, q, joint)
            needed = -float(tau[index[joint]])  # flexion is negative elbow_pitch; < 0: the load flexes it
            row[side] = {'needed': needed, 'available': available, 'net_available': net,
                         'stiffness_law': stiffness_law_torque(description, body.geometric_model, q, commanded,
                                                               joint),
                         'joints': {j: (float(tau[index[f'{side}_{j}']]),
                                        available_torque(description, body.geometric_model, q, f'{side}_{j}',
                                                         tau[index[f'{side}_{j}']]))
                                    for j in ARM_JOINTS}}
        rows.append(row)
    return rows


def flexion_bound(rows, side, supply='net_available'):
    """The largest flexion (deg) of ``rows`` up to which the needed torque never exceeded ``supply`` (the
    net available torque, or 'stiffness_law': the stiffness law's equilibrium), linearly interpolated
    between the last feasible row and the first infeasible one."""
    last = None
    for row in rows:
        margin = row[side][supply] - row[side]['needed']
        if margin < 0.0:
            if last is None:
                return 0.0
            m0 = last[side][supply] - last[side]['needed']
            x0, x1 = last['flexion_deg'], row['flexion_deg']
            return x0 + (x1 - x0) * m0 / (m0 - margin)
        last = row
    return rows[-1]['flexion_deg']


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--model', default='body')
    parser.add_argument('--steps', type=int, default=19)
    parser.add_argument('--model-error-scale', type=float, default=1.0)
    parser.add_argument('--hold', nargs='*', default=[], metavar='JOINT=DEG',
                        help='arm joints (without side) held at these angles on both sides while the elbows '
                             'sweep 0..90 deg, instead of the pull-up postures')
    args = parser.parse_args(argv)
    held = {name: float(value) for name, value in (item.split('=') for item in args.hold)}
    rows = bound_table(args.model, args.steps, args.model_error_scale, held)
    print('| elbow flexion (deg) | needed R / L (N m) | flexors at 50 kgf R / L (N m) | net of T_bias R / L (N m) '
          '| stiffness law R / L (N m) | pelvis residual |')
    print('|---|---|---|---|---|---|')
    for r in rows:
        print(f"| {r['flexion_deg']:.0f} | {r['right']['needed']:.1f} / {r['left']['needed']:.1f} | "
              f"{r['right']['available']:.1f} / {r['left']['available']:.1f} | "
              f"{r['right']['net_available']:.1f} / {r['left']['net_available']:.1f} | "
              f"{r['right']['stiffness_law']:.1f} / {r['left']['stiffness_law']:.1f} | {r['pelvis_residual']:.2g} |")
    for side in ('right', 'left'):
        print(f"{side}: bound {flexion_bound(rows, side):.1f} deg, stiffness law's equilibrium "
              f"{flexion_bound(rows, side, 'stiffness_law'):.1f} deg")
    print()
    print('| elbow flexion (deg) | ' + ' | '.join(ARM_JOINTS) + ' |')
    print('|---|' + '---|' * len(ARM_JOINTS))
    for r in rows:
        cells = [f'{need:.0f} / {avail:.0f}' + (' **over**' if abs(need) > avail else '')
                 for need, avail in (r['right']['joints'][j] for j in ARM_JOINTS)]
        print(f"| {r['flexion_deg']:.0f} | " + ' | '.join(cells) + ' |')


if __name__ == '__main__':
    main()
