"""Where the ankles are: forward kinematics of a generic leg from gaitsim coordinates.

Used only to read gait events and belt speed off joint angles, so a generic leg suffices: the
unscaled OpenSim gait2392 dimensions (hip centres 0.0835 m either side of their midpoint, hip to
knee 0.396 m, knee to ankle 0.43 m), with the revolute axes of gaitsim's skeleton.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from gaitsim.body.skeleton import COORDINATES, leg_revolutes

if TYPE_CHECKING:
    from scipy.spatial.transform import Rotation

HIP_HALF_WIDTH = 0.0835  # m, from the hip-centre midpoint to either hip centre
THIGH_LENGTH = 0.396  # m, hip centre to knee centre
SHANK_LENGTH = 0.43  # m, knee centre to ankle centre


def ankle_positions(q: np.ndarray, side: str) -> np.ndarray:
    """World positions (m; samples x 3) of one ankle centre for q (samples x 21; rad, m)."""
    from scipy.spatial.transform import Rotation  # 0.4 s to import: only when fitting

    col = {name: q[:, i] for i, name in enumerate(COORDINATES)}
    trunk = Rotation.from_euler("ZYX", np.column_stack(
        [col["lower_trunk_yaw"], col["lower_trunk_pitch"], col["lower_trunk_roll"]]))
    joints = leg_revolutes(side)
    thigh = trunk * _chain(joints["hip"], col)
    shank = thigh * _chain(joints["knee"], col)
    lateral = HIP_HALF_WIDTH if side == "l" else -HIP_HALF_WIDTH
    hip = q[:, 0:3] + trunk.apply([0.0, lateral, 0.0])
    return hip + thigh.apply([0.0, 0.0, -THIGH_LENGTH]) + shank.apply([0.0, 0.0, -SHANK_LENGTH])


def _chain(revolutes, col: dict[str, np.ndarray]) -> Rotation:
    """The rotation of a chain of revolutes, each about its own axis by its angle."""
    from scipy.spatial.transform import Rotation

    out = Rotation.identity(len(next(iter(col.values()))))
    for joint in revolutes:
        out = out * Rotation.from_rotvec(np.outer(col[joint.name], joint.axis))
    return out
