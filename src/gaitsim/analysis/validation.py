"""Simulated vertical ground reaction forces against measured force plates (the paper's Fig. 8a).

Each stance (vertical force above 20 N, as for the measured events) is normalised to 0-100 % of
its duration and to body weight; the mean simulated stance is compared with the mean measured
one, per foot: the largest difference as a percentage of the measured maximum (the paper's
figure: under 15 %), the RMS difference in % body weight and Pearson's r.
"""

from __future__ import annotations

import numpy as np

from gaitsim.patterns.forceplates import CONTACT_THRESHOLD

POINTS = 101  # samples of a normalised stance
FOOT = {"r": "right", "l": "left"}


def stances(t: np.ndarray, fz: np.ndarray, skip_before: float = -np.inf) -> np.ndarray:
    """Every complete stance starting after skip_before, as (n, POINTS) normalised curves."""
    loaded = fz > CONTACT_THRESHOLD
    change = np.flatnonzero(loaded[1:] != loaded[:-1]) + 1
    on, off = change[loaded[change]], change[~loaded[change]]
    curves = []
    for start in on:
        later = off[off > start]
        if later.size and t[start] >= skip_before:
            s = np.linspace(t[start], t[later[0]], POINTS)
            curves.append(np.interp(s, t, fz))
    return np.array(curves).reshape(-1, POINTS)


def compare(simulated: dict, measured: dict, sim_weight: float, meas_weight: float) -> dict:
    """Per foot: mean curves (in body weights) and the three figures of agreement.

    simulated / measured: foot -> (n, POINTS) stance curves in N; weights in N.
    """
    out = {}
    for foot in ("r", "l"):
        sim, meas = simulated[foot] / sim_weight, measured[foot] / meas_weight
        if not len(sim) or not len(meas):
            out[foot] = None
            continue
        s, m = sim.mean(axis=0), meas.mean(axis=0)
        out[foot] = {
            "stances_simulated": int(len(sim)), "stances_measured": int(len(meas)),
            "max_difference_percent_of_max": float(100 * np.max(np.abs(s - m)) / np.max(m)),
            "rmse_percent_bw": float(100 * np.sqrt(np.mean((s - m) ** 2))),
            "pearson_r": float(np.corrcoef(s, m)[0, 1]),
            "simulated_mean_bw": s.tolist(), "measured_mean_bw": m.tolist(),
            "measured_sd_bw": meas.std(axis=0).tolist()}
    return out


def against_plates(t: np.ndarray, fz: dict, plates, sim_weight: float, meas_weight: float,
                   skip_before: float) -> dict:
    """compare() of a walk's stances (fz: foot -> vertical force [N] at times t, stances
    starting after skip_before) with every stance of force plates (patterns.forceplates)."""
    simulated = {f: stances(t, fz[f], skip_before) for f in FOOT}
    measured = {f: stances(plates.time, plates.vertical[f]) for f in FOOT}
    return compare(simulated, measured, sim_weight, meas_weight)
