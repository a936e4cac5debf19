"""Feedforward driving torques: a torque pattern of the stride carried by each actuator beside
its PD feedback,

    M = M0(t) + kappa (phi0 + offset - phi) + nu (dphi0 - dphi),

M0 a periodic Fourier series of the pattern's time, on the pattern's period, with the rows
[c0, v, a_1..a_N, b_1..b_N] of a gait pattern (v zero: a torque does not grow with time), in
N m.  With the torques a walk needs carried by M0, the feedback has only the departures to
correct (analysis/feedforward.py finds M0 in a trial's inverse dynamics).  None by default:
the paper's actuators.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gaitsim.body.skeleton import N_REVOLUTES
from gaitsim.common.errors import InputError

TORQUE_LIMIT = 1000.0  # N m: a joint torque of walking stays far inside


@dataclass(frozen=True)
class FeedForward:
    """The feedforward torque series of the 15 revolutes (REVOLUTE_NAMES order): rows
    [c0, v, a_1..a_N, b_1..b_N] [N m], or () for none."""

    coefficients: tuple[tuple[float, ...], ...] = ()

    def __post_init__(self):
        rows = np.asarray(self.coefficients, dtype=float)
        if rows.size == 0:
            return
        if rows.ndim != 2 or rows.shape[0] != N_REVOLUTES or rows.shape[1] % 2:
            raise InputError(f"needs {N_REVOLUTES} rows of 2 + 2N coefficients",
                             where="feedforward.coefficients")
        if not np.all(np.isfinite(rows)) or np.abs(rows).sum(axis=1).max() > TORQUE_LIMIT:
            raise InputError(f"must be finite, each series within {TORQUE_LIMIT:g} N m",
                             where="feedforward.coefficients")
        if np.any(rows[:, 1]):
            raise InputError("must have no slope v: a torque of the stride does not grow with "
                             "time", where="feedforward.coefficients")

    def padded(self, n_max: int) -> np.ndarray:
        """The rows zero-padded to n_max harmonics: (15, 2 + 2 n_max); zeros for none."""
        out = np.zeros((N_REVOLUTES, 2 + 2 * n_max))
        rows = np.asarray(self.coefficients, dtype=float)
        if rows.size:
            n = (rows.shape[1] - 2) // 2
            out[:, :2 + n] = rows[:, :2 + n]
            out[:, 2 + n_max:2 + n_max + n] = rows[:, 2 + n:]
        return out
