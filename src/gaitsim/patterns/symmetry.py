"""Left-right symmetry of walking (paper 3.1), imposed by the terms each coordinate may have.

One leg is the other shifted by half a stride, T/2.  gaitsim's leg angles are positive in the
same clinical sense on both sides (flexion, adduction towards the midline, internal rotation,
inversion): the left leg's adduction, rotation and inversion axes are the right leg's mirrored in
the sagittal plane, and mirroring maps a rotation by an angle about an axis onto a rotation by
the same angle about the mirrored axis (a pseudo-vector flips with the mirror).  So
left(t) = right(t - T/2) with no sign change; the test suite checks this on the skeleton's axes.

The lower trunk mirrored is itself one step later.  Mirroring y -> -y keeps rotations about y
and reverses those about x and z, so R = Rz(yaw) Ry(pitch) Rx(roll) becomes
Rz(-yaw) Ry(pitch) Rx(-roll):
- height, pitch and trunk flexion repeat every step: period T/2, a mean and even harmonics;
- lateral position, yaw and roll change sign every step: odd harmonics only, zero mean;
- forward position is mean speed x t plus an every-step part: mean, slope, even harmonics.
So does anything of the whole body's that the mirror keeps, as the ground's vertical force:
its harmonics of the step frequency are the stride's even ones (step_amplitudes).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gaitsim.body.skeleton import REVOLUTE_NAMES

EVERY_STEP = ("lower_trunk_tz", "lower_trunk_pitch", "trunk_flexion")
ALTERNATING = ("lower_trunk_ty", "lower_trunk_yaw", "lower_trunk_roll")
STEP_HARMONICS = 4  # multiples of the step frequency that step_amplitudes reports
FORWARD = "lower_trunk_tx"
RIGHT_LEG = tuple(n for n in REVOLUTE_NAMES if n.endswith("_r"))


@dataclass(frozen=True)
class Terms:
    """Which terms of the series a coordinate has: mean c0, slope v, harmonics n."""

    mean: bool
    slope: bool
    harmonics: tuple[int, ...]


def terms(name: str, n_max: int) -> Terms:
    """The terms coordinate ``name`` may have with up to n_max harmonics."""
    every = tuple(range(1, n_max + 1))
    if name == FORWARD:
        return Terms(True, True, every[1::2])
    if name in EVERY_STEP:
        return Terms(True, False, every[1::2])
    if name in ALTERNATING:
        return Terms(False, False, every[0::2])
    return Terms(True, False, every)


def left_of(right: str) -> str:
    """The left-leg coordinate that mirrors a right-leg one."""
    return right[:-2] + "_l"


def half_stride_later(row: np.ndarray) -> np.ndarray:
    """Coefficients [c0, v, a.., b..] of f(t - T/2) from those of f(t), for a row without
    slope (v = 0, as for the legs): harmonic n gets (-1)^n."""
    n = (len(row) - 2) // 2
    sign = (-1.0) ** np.arange(1, n + 1)
    return np.concatenate([row[:2], sign * row[2:2 + n], sign * row[2 + n:]])


def step_amplitudes(samples: np.ndarray) -> list[float]:
    """Amplitudes at 1..STEP_HARMONICS times the step frequency (the stride's even harmonics)
    of a quantity sampled evenly over exactly one stride, the last sample one interval before
    its end: the discrete Fourier transform, exact for fewer than len(samples) / 2 harmonics of
    the stride."""
    phase = 2 * np.pi * np.arange(len(samples)) / len(samples)
    return [float(2 * abs(np.mean(samples * np.exp(-2j * k * phase))))
            for k in range(1, STEP_HARMONICS + 1)]
