"""Joint moments of two sources over the gait cycle: inverse dynamics of a measured trial
against a simulation's driving torques (driving + virtual).

Each source's cycles run from a right heel strike to the next (vertical force rising above the
plates' 20 N threshold), resampled at 0-100 % (POINTS) and averaged; left-side joints are taken
on the same right-foot cycle, as they come.  Per joint: Pearson's r of the two mean curves and
their RMS difference, in N m and as a percentage of the inverse dynamics' peak (largest
magnitude).
"""

from __future__ import annotations

import numpy as np

from gaitsim.analysis.trial_inverse import MeasuredInverse
from gaitsim.analysis.validation import POINTS, VALIDATE_SKIP, normalised, stance_starts
from gaitsim.body.skeleton import REVOLUTE_NAMES
from gaitsim.common.errors import InputError
from gaitsim.simulate.result import Result


def cycles(t: np.ndarray, strikes: np.ndarray) -> list[tuple[float, float]]:
    """(start, end) of every complete cycle: two consecutive strikes within t's span."""
    inside = np.asarray(strikes)[(strikes >= t[0]) & (strikes <= t[-1])]
    return [(float(a), float(b)) for a, b in zip(inside[:-1], inside[1:])]


def cycle_mean(t: np.ndarray, values: np.ndarray, strikes: np.ndarray) -> tuple[np.ndarray, int]:
    """The mean over the complete cycles of values (n, k): (POINTS, k), and how many cycles;
    NaN when there is none."""
    spans = cycles(t, strikes)
    if not spans:
        return np.full((POINTS, values.shape[1]), np.nan), 0
    return normalised(t, values, spans).mean(axis=0), len(spans)


def _r(a: np.ndarray, b: np.ndarray) -> float | None:
    """Pearson's r, or None where either curve is constant."""
    if np.std(a) == 0 or np.std(b) == 0:
        return None
    return float(np.corrcoef(a, b)[0, 1])


def compare_moments(measured: np.ndarray, simulated: np.ndarray,
                    names: tuple[str, ...] = REVOLUTE_NAMES) -> dict:
    """Per joint, for mean curves (POINTS, joints) [N m]: r, RMSE [N m and % of the measured
    peak], both peaks [N m] (the largest magnitude, signed)."""
    out = {}
    for k, name in enumerate(names):
        m, s = measured[:, k], simulated[:, k]
        rmse = float(np.sqrt(np.mean((m - s) ** 2)))
        peak = float(m[np.argmax(np.abs(m))])
        out[name] = {"pearson_r": _r(m, s), "rmse_nm": rmse,
                     "rmse_percent_of_peak": 100.0 * rmse / abs(peak) if peak else None,
                     "measured_peak_nm": peak,
                     "simulated_peak_nm": float(s[np.argmax(np.abs(s))])}
    return out


def residual_rms(t: np.ndarray, root: np.ndarray, strikes: np.ndarray, weight: float) -> dict:
    """The root residual over the complete cycles: RMS of each force [N] and % body weight
    (weight [N]), of each generalized moment [N m], and the force's RMS magnitude."""
    spans = cycles(t, strikes)
    inside = np.zeros(len(t), dtype=bool)
    for a, b in spans:
        inside |= (t >= a) & (t <= b)
    rms = np.sqrt(np.mean(root[inside] ** 2, axis=0)) if inside.any() else np.full(6, np.nan)
    magnitude = float(np.sqrt(np.sum(rms[:3] ** 2)))
    return {"forces_n": dict(zip("xyz", rms[:3].tolist())),
            "forces_percent_bw": dict(zip("xyz", (100 * rms[:3] / weight).tolist())),
            "force_magnitude_n": magnitude,
            "force_magnitude_percent_bw": 100 * magnitude / weight,
            "moments_nm": dict(zip(("yaw", "pitch", "roll"), rms[3:].tolist())),
            "cycles": len(spans)}


def against_simulation(measured: MeasuredInverse, result: Result,
                       skip_before: float = VALIDATE_SKIP) -> dict:
    """The comparison of a measured trial's inverse dynamics with a simulated walk's driving +
    virtual torques (its cycles starting after skip_before [s]): per joint figures, both mean
    curves [N m], the cycles used and the measured root residual."""
    moments = measured.moments
    id_mean, id_cycles = cycle_mean(moments.t, moments.joints, measured.right_strikes)
    strikes = stance_starts(result.t, result.grf[:, 0, 2], skip_before)
    torques = result.driving_torques + result.virtual_torques
    sim_mean, sim_cycles = cycle_mean(result.t, torques, strikes)
    if not id_cycles or not sim_cycles:
        which = "measured trial" if not id_cycles else "simulation"
        raise InputError(f"the {which} has no complete right gait cycle (heel strike to heel "
                         "strike) to average", where="motion" if not id_cycles else "duration")
    return {"joints": compare_moments(id_mean, sim_mean),
            "cycles": {"measured": id_cycles, "simulated": sim_cycles},
            "residual": residual_rms(moments.t, moments.root, measured.right_strikes,
                                     measured.weight),
            "measured_mass_kg": measured.subject.segment_mass,
            "measured_mean_nm": id_mean, "simulated_mean_nm": sim_mean}
