"""MuJoCo's own tendon lengths and moment arms of an MJCF, for the tests that compare against them."""

import mujoco
import numpy as np


class TendonProbe:
    """MuJoCo tendon lengths (m) and moment arms dl/dq (m/rad, dense muscles x joints) of an MJCF."""

    def __init__(self, xml):
        self.model = mujoco.MjModel.from_xml_string(xml)
        self.data = mujoco.MjData(self.model)
        self._dense = np.zeros((self.model.ntendon, self.model.nv))

    def __call__(self, q):
        m, d = self.model, self.data
        d.qpos[:] = q
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)
        mujoco.mj_tendon(m, d)
        # ten_J is stored sparse (as in MuJoCo 4.0.1); the sparsity pattern is fixed in the model.
        mujoco.mju_sparse2dense(self._dense, d.ten_J, m.ten_J_rownnz, m.ten_J_rowadr, m.ten_J_colind)
        return d.ten_length.copy(), self._dense.copy()


def mujoco_lengths(xml, postures):
    """Tendon lengths (postures x tendons, m) and moment arms (postures x tendons x dofs, m/rad)."""
    probe = TendonProbe(xml)
    lengths, moments = zip(*(probe(q) for q in postures))
    return np.array(lengths), np.array(moments)
