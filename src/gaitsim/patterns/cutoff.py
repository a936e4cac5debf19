"""The low-pass cut-off of a trial's kinematics, chosen from its data: Winter's residual analysis
(Biomechanics and Motor Control of Human Movement, 4th ed. 2009, section 3.4.4).

For each measured angle, the RMS residual R(fc) between the signal and the signal low-passed
at fc (second-order Butterworth, forwards and backwards) falls with fc towards a straight line,
the noise's share, over the upper half (NOISE_BAND) of the cut-offs tried, which end at the
lower of 0.9 Nyquist and 30 Hz (HIGHEST), well above walking's 6-10 Hz whatever the sampling
rate.  The line's value at 0 Hz estimates the noise's RMS, and the cut-off is the lowest fc
whose residual is no larger: below it, signal is lost; above it, noise kept.  The trial's
cut-off is the median of its angles'.  The pattern's Fourier series is itself a low-pass at
N / T (N harmonics, stride T), so fit_trial takes as many harmonics as the cut-off allows, at
most DEFAULT_HARMONICS.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gaitsim.body.skeleton import COORDINATES
from gaitsim.patterns.fit import DEFAULT_HARMONICS

HIGHEST = (0.9, 30.0)  # the highest cut-off tried: the lower of this share of Nyquist and Hz
NOISE_BAND = 0.5       # the residual above this share of the highest is taken as noise
STEP = 0.5             # Hz between the cut-offs tried
LOWEST = 1.0           # Hz: the lowest cut-off tried


@dataclass(frozen=True)
class Cutoff:
    """The trial's cut-off [Hz], each angle's [Hz], and the sampling rate [Hz]."""

    hz: float
    per_coordinate: dict[str, float]
    sampling_hz: float


def residual_cutoff(time: np.ndarray, q: np.ndarray, neutral: tuple[str, ...] = ()) -> Cutoff:
    """The cut-off of the angles of q (samples x 21, COORDINATES order) at times [s]; the
    neutral coordinates (no data) and the trunk's positions are left out."""
    from scipy import signal  # noqa: PLC0415 (0.5 s to import: only when fitting)

    rate = (len(time) - 1) / (time[-1] - time[0])
    nyquist = rate / 2
    tried = np.arange(LOWEST, min(HIGHEST[0] * nyquist, HIGHEST[1]) + STEP / 2, STEP)
    band = tried >= NOISE_BAND * tried[-1]
    filters = [signal.butter(2, fc / nyquist, output="sos") for fc in tried]
    per = {}
    for i, name in enumerate(COORDINATES):
        if name in neutral or name.startswith("lower_trunk_t"):
            continue
        x = q[:, i]
        residual = np.array([np.sqrt(np.mean((x - signal.sosfiltfilt(sos, x)) ** 2))
                             for sos in filters])
        noise = np.polyfit(tried[band], residual[band], 1)[1]
        below = residual <= noise
        per[name] = float(tried[np.argmax(below)] if below.any() else tried[-1])
    return Cutoff(float(np.median(list(per.values()))), per, float(rate))


def chosen_harmonics(cutoff: Cutoff, period: float) -> int:
    """The harmonics of a stride of ``period`` [s] below the cut-off, at least one and at most
    DEFAULT_HARMONICS (where a walk's kinematics hold their power)."""
    return int(min(DEFAULT_HARMONICS, max(1, np.floor(cutoff.hz * period))))
