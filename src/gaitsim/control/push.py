"""Pushes: forces from outside on the lower trunk, at the hip-centre midpoint, in the world's
axes, each constant over its span of time (the integration restarts at its start and end, so
the solver never steps across the jump).  What the stabilisers are for is recovering from them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gaitsim.common.parameters import check, param


@dataclass(frozen=True)
class Push:
    """One push: from ``start`` for ``duration``, the force (fx, fy, fz)."""

    start: float = param(0.0, "s", 0.0, 1e6, "when the push begins (walk time)")
    duration: float = param(0.1, "s", 1e-3, 10.0, "how long it lasts")
    fx: float = param(0.0, "N", -1e4, 1e4, "force forward")
    fy: float = param(0.0, "N", -1e4, 1e4, "force to the left")
    fz: float = param(0.0, "N", -1e4, 1e4, "force upwards")

    def __post_init__(self):
        check(self, "push.")

    @property
    def end(self) -> float:
        return self.start + self.duration

    @property
    def force(self) -> np.ndarray:
        return np.array([self.fx, self.fy, self.fz])


DIRECTIONS = {"forward": (1.0, 0.0), "backward": (-1.0, 0.0), "left": (0.0, 1.0),
              "right": (0.0, -1.0)}  # unit vectors (x, y) of the pushes of a robustness test
START_STRIDE = 3  # such pushes land in the fourth stride, after the start's transient


def stride_push(period: float, impulse: float, direction: str, phase: float,
                duration: float) -> Push:
    """A push of ``impulse`` [N s] over ``duration`` [s] in one of DIRECTIONS, starting at
    ``phase`` of the stride START_STRIDE + 1 of a walk whose stride lasts ``period`` [s]."""
    start = round((START_STRIDE + phase) * period, 3)
    dx, dy = DIRECTIONS[direction]
    force = impulse / duration
    return Push(start, duration, fx=dx * force, fy=dy * force)


def force_at(pushes, t: float, tolerance: float = 1e-9) -> np.ndarray:
    """The pushes' total force [N] from time t on, until the next start or end."""
    total = np.zeros(3)
    for p in pushes:
        if p.start - tolerance <= t < p.end - tolerance:
            total += p.force
    return total


def changes(pushes) -> list[float]:
    """The times at which the pushing force changes, in order."""
    return sorted({p.start for p in pushes} | {p.end for p in pushes})
