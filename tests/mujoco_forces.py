"""MuJoCo's accelerations under the forces our model applied: the independent engine's check
of a simulated drop (used by the toes and heelpad feet's tests)."""

import mujoco
import numpy as np

from gaitsim.body.skeleton import N_Q
from gaitsim.body.subject import N_POINTS
from gaitsim.control.toes import MtpJoint, mtp_torque
from gaitsim.export.mujoco import mjcf_text


class Engine:
    """A subject's MJCF model, with our coordinates' and contact points' places in it."""

    def __init__(self, subject, coordinates, marker_names):
        self.mj = mujoco.MjModel.from_xml_string(mjcf_text(subject))
        self.data = mujoco.MjData(self.mj)
        self.order = [self.mj.joint(n).qposadr[0] for n in coordinates]
        self.sites = [self.mj.site(n).id for n in marker_names]

    def accelerations(self, result, i, mtp: MtpJoint = MtpJoint()) -> np.ndarray:
        """MuJoCo's qacc (in our order) under the forces of sample i: contact forces at the
        points, the sole patches' moments about the vertical on the feet (heelpad foot), driving
        torques, the supporting wrench and (toes foot) the MTP torques."""
        mj, data, order = self.mj, self.data, self.order
        data.qpos[order], data.qvel[order] = result.q[i], result.qdot[i]
        tau = np.zeros(len(order))
        tau[:6] = result.supporting_wrench[i]
        tau[6:N_Q] = result.driving_torques[i]
        tau[N_Q:] = mtp_torque(result.q[i, N_Q:], result.qdot[i, N_Q:], mtp.stiffness,
                               mtp.damping)
        mujoco.mj_forward(mj, data)
        data.qfrc_applied[:] = 0.0
        data.qfrc_applied[order] = tau
        for k, site in enumerate(self.sites):
            mujoco.mj_applyFT(mj, data, result.point_forces[i, k], np.zeros(3),
                              result.point_positions[i, k], mj.site_bodyid[site],
                              data.qfrc_applied)
        for k, first in enumerate((0, N_POINTS // 2)):  # on each foot's body
            mujoco.mj_applyFT(mj, data, np.zeros(3), [0.0, 0.0, result.spin_moments[i, k]],
                              result.point_positions[i, first], mj.site_bodyid[self.sites[first]],
                              data.qfrc_applied)
        mujoco.mj_forward(mj, data)
        return data.qacc[order].copy()
