"""When a walk has fallen: the stop condition of a walk's run."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gaitsim.body.skeleton import index
from gaitsim.common.parameters import check, param

TZ, YAW = index("lower_trunk_tz"), index("lower_trunk_yaw")


@dataclass(frozen=True)
class Fall:
    """When a walk has fallen: the trunk too low, a knee or the head at the ground, or the
    trunk turned or tilted far from its pattern (a body spinning in place, or lying down)."""

    trunk_height: float = param(0.55, "m", 0.0, 2.0, "lower trunk (hip centres) below this")
    knee_height: float = param(0.05, "m", 0.0, 1.0, "a knee centre below this")
    head_height: float = param(0.5, "m", 0.0, 2.0, "the top of the upper trunk below this")
    turn: float = param(60.0, "deg", 1.0, 360.0, "the lower trunk's yaw this far from the "
                        "pattern's (the default walk stays within 5)")
    tilt: float = param(45.0, "deg", 1.0, 180.0, "its pitch or roll this far from the pattern's")

    def __post_init__(self):
        check(self, "fall.")

    def __call__(self, t, x, out):
        """The stop condition for simulate(): (last index kept, status, message) or None."""
        z = out["landmarks"][:, :, 2]
        off = np.degrees(np.abs(x[:, YAW:YAW + 3] - out["target"][:, YAW:YAW + 3]))
        tests = [(x[:, TZ] < self.trunk_height, "the lower trunk fell below "
                  f"{self.trunk_height} m"),
                 (z[:, 0] < self.knee_height, "the right knee reached the ground"),
                 (z[:, 1] < self.knee_height, "the left knee reached the ground"),
                 (z[:, 2] < self.head_height, "the upper trunk reached the ground"),
                 (off[:, 0] > self.turn, f"the trunk turned more than {self.turn:g} deg off "
                  "its pattern's heading"),
                 (off[:, 1:].max(axis=1) > self.tilt, f"the trunk tilted more than "
                  f"{self.tilt:g} deg off its pattern")]
        first = [(int(np.argmax(hit)), why) for hit, why in tests if hit.any()]
        if not first:
            return None
        i, why = min(first)
        return i, "fell", f"fell at t = {t[i]:.3f} s: {why}"
