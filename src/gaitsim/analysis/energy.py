"""Mechanical energy of the joints: power, positive and negative work per stride, and the
cost of transport (paper, introduction: energy consumption is a reason for gait analysis).

A joint's power is its actuator torque (driving plus virtual-support torque) times its angular
velocity; positive work is the integral of the power where it is positive (the actuator adds
energy), negative work where it is negative (it absorbs energy).  The toes' passive MTP springs
are not actuators and are left out.  The mechanical cost of transport is the positive work of
all joints per body weight and distance walked (dimensionless, no metabolic model).
"""

from __future__ import annotations

import numpy as np

from gaitsim.body.skeleton import N_Q, REVOLUTE_NAMES

JOINTS = slice(6, N_Q)  # the 15 revolutes in q


def joint_torques(chunk) -> np.ndarray:
    """The actuators' torques (n, 15) [N m]: driving plus the virtual support's share."""
    return chunk.driving_torques + chunk.virtual_torques


def joint_power(chunk) -> np.ndarray:
    """Each actuator's mechanical power (n, 15) [W]."""
    return joint_torques(chunk) * chunk.qdot[:, JOINTS]


class StrideWork:
    """Sums over the samples of one stride, per joint: positive and negative work [J] and the
    squared torque (for its RMS)."""

    def __init__(self):
        n = len(REVOLUTE_NAMES)
        self.positive, self.negative, self.torque_sq = np.zeros(n), np.zeros(n), np.zeros(n)
        self.n = 0

    def add(self, power: np.ndarray, dt: np.ndarray, torque: np.ndarray) -> None:
        """power, torque (n, 15) at samples standing for dt (n,) seconds each."""
        work = power * dt[:, None]
        self.positive += np.where(work > 0, work, 0.0).sum(axis=0)
        self.negative += np.where(work < 0, work, 0.0).sum(axis=0)
        self.torque_sq += (torque ** 2).sum(axis=0)
        self.n += len(dt)


def energy_summary(strides: list[StrideWork], weight: float | None, distance: float) -> dict:
    """Per joint: mean positive and negative work per stride [J] and torque RMS [N m]; their
    totals; the cost of transport (positive work / (weight x distance)) over the strides."""
    if not strides:
        return {"strides": 0}
    positive = np.mean([s.positive for s in strides], axis=0)
    negative = np.mean([s.negative for s in strides], axis=0)
    torque_rms = np.sqrt(np.sum([s.torque_sq for s in strides], axis=0)
                         / sum(s.n for s in strides))
    total = float(np.sum([s.positive.sum() for s in strides]))
    cot = total / (weight * distance) if weight and distance > 0 else None
    return {
        "strides": len(strides),
        "joints": {name: {"positive_work_j": float(positive[i]),
                          "negative_work_j": float(negative[i]),
                          "torque_rms_n_m": float(torque_rms[i])}
                   for i, name in enumerate(REVOLUTE_NAMES)},
        "positive_work_per_stride_j": float(positive.sum()),
        "negative_work_per_stride_j": float(negative.sum()),
        "torque_rms_n_m": float(np.sqrt(np.mean(torque_rms ** 2))),
        "cost_of_transport": cot,
    }
