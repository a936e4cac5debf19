"""Simulated ground reaction forces against measured force plates (the paper's Fig. 8a).

Each stance (vertical force above 20 N, as for the measured events) is normalised to 0-100 % of
its duration and each force to body weight; the mean simulated stance is compared with the mean
measured one, per foot and per component (vertical, fore-aft, medio-lateral): the largest
difference as a percentage of the measured maximum (the paper's figure, for the vertical: under
15 %), the RMS difference in % body weight, Pearson's r, and the peaks' values and timing
(vertical: the loading and push-off humps; fore-aft: braking and propulsion).  The stance
fraction (stance time over stride time) is compared too.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from gaitsim.analysis.gait import MIN_SWING
from gaitsim.patterns.forceplates import CONTACT_THRESHOLD

# The force plates validated against by default: subject01's, shipped (data/trials/README.md).
DEFAULT_PLATES = (Path(__file__).parents[1] / "data" / "trials" / "opensim_subject01_treadmill"
                  / "subject01_walk1_grf_15s.mot")
DEFAULT_MASS = 72.6  # kg, subject01 (its README)
VALIDATE_SKIP = 2.5  # s: simulated stances of the start's transient are left out

POINTS = 101  # samples of a normalised stance
FOOT = {"r": "right", "l": "left"}
COMPONENTS = {"vertical": 2, "fore_aft": 0, "medio_lateral": 1}  # index in (x, y, z)


def contacts(t: np.ndarray, fz: np.ndarray) -> list:
    """(start, end) times of every contact, the vertical force above CONTACT_THRESHOLD, as
    measured: taps included; end None for the contact the data ends in."""
    loaded = fz > CONTACT_THRESHOLD
    change = np.flatnonzero(loaded[1:] != loaded[:-1]) + 1
    on, off = change[loaded[change]], change[~loaded[change]]
    found = []
    for start in on:
        later = off[off > start]
        found.append((float(t[start]), float(t[later[0]]) if later.size else None))
    return found


def windows(t: np.ndarray, fz: np.ndarray, skip_before: float = -np.inf) -> list:
    """(start, end) times of every complete stance starting after skip_before.  A foot off the
    ground for less than MIN_SWING only tapped it (a toe bouncing after toe-off, say): its
    stance goes on through the tap, as the walk summary's strides do."""
    spans = []
    for begun, end in contacts(t, fz):
        if spans and begun - spans[-1][1] < MIN_SWING:  # a tap: the stance before goes on
            begun = spans.pop()[0]
        if end is None:  # the data ends in this contact: its stance is incomplete
            break
        spans.append((begun, end))
    return [(a, b) for a, b in spans if a >= skip_before]


def stance_starts(t: np.ndarray, fz: np.ndarray, skip_before: float = -np.inf) -> np.ndarray:
    """Times [s] at which each complete stance starts (the force's heel strikes)."""
    return np.array([a for a, _ in windows(t, fz, skip_before)])


def normalised(t: np.ndarray, values: np.ndarray, spans: list) -> np.ndarray:
    """values (n,) or (n, k) over each span, resampled at POINTS: (stances, POINTS[, k])."""
    values = np.asarray(values, dtype=float)
    columns = values.reshape(len(t), -1)
    curves = [np.column_stack([np.interp(np.linspace(a, b, POINTS), t, c) for c in columns.T])
              for a, b in spans]
    shape = (len(spans), POINTS) + values.shape[1:]
    return np.array(curves).reshape(shape)


def stances(t: np.ndarray, fz: np.ndarray, skip_before: float = -np.inf) -> np.ndarray:
    """Every complete stance starting after skip_before, as (n, POINTS) vertical curves."""
    return normalised(t, fz, windows(t, fz, skip_before))


def stance_fraction(spans: list) -> float | None:
    """Mean stance time over mean stride time (onset to onset), or None under two stances."""
    if len(spans) < 2:
        return None
    starts = np.array([a for a, _ in spans])
    return float(np.mean([b - a for a, b in spans]) / np.mean(np.diff(starts)))


def _peaks(curve: np.ndarray, component: str) -> dict:
    """The named peaks of a mean curve [BW]: value and timing [% stance]."""
    half = POINTS // 2
    if component == "vertical":
        found = {"loading": int(np.argmax(curve[:half])),
                 "push_off": half + int(np.argmax(curve[half:]))}
    elif component == "fore_aft":
        found = {"braking": int(np.argmin(curve[:half])),
                 "propulsion": half + int(np.argmax(curve[half:]))}
    else:
        return {}
    step = 100.0 / (POINTS - 1)
    return {name: {"value_bw": float(curve[i]), "at_percent": float(i * step)}
            for name, i in found.items()}


def _agreement(sim: np.ndarray, meas: np.ndarray, component: str) -> dict:
    """The figures of one component: sim, meas (stances, POINTS) in body weights."""
    s, m = sim.mean(axis=0), meas.mean(axis=0)
    scale = np.max(np.abs(m))
    return {"max_difference_percent_of_max": float(100 * np.max(np.abs(s - m)) / scale),
            "rmse_percent_bw": float(100 * np.sqrt(np.mean((s - m) ** 2))),
            "pearson_r": float(np.corrcoef(s, m)[0, 1]),
            "peaks": {"simulated": _peaks(s, component), "measured": _peaks(m, component)},
            "simulated_mean_bw": s.tolist(), "measured_mean_bw": m.tolist(),
            "measured_sd_bw": meas.std(axis=0).tolist()}


def compare(simulated: dict, measured: dict, sim_weight: float, meas_weight: float) -> dict:
    """Per foot: the figures of every component both sides have, the vertical's also at the
    foot's top level (None for a foot with no complete stance on either side).

    simulated / measured: foot -> (stances, POINTS, 3) curves in N (x forward, y left, z up),
    or (stances, POINTS) vertical curves; weights in N.
    """
    out = {}
    for foot in FOOT:
        sim, meas = simulated[foot] / sim_weight, measured[foot] / meas_weight
        if not len(sim) or not len(meas):
            out[foot] = None
            continue
        both = sim.ndim == 3 and meas.ndim == 3
        parts = {name: _agreement(sim[..., i] if sim.ndim == 3 else sim,
                                  meas[..., i] if meas.ndim == 3 else meas, name)
                 for name, i in COMPONENTS.items() if both or name == "vertical"}
        out[foot] = {"stances_simulated": int(len(sim)), "stances_measured": int(len(meas)),
                     **parts["vertical"], "components": parts}
    return out


def against_plates(t: np.ndarray, forces: dict, plates, sim_weight: float, meas_weight: float,
                   skip_before: float, plates_within: tuple = (-np.inf, np.inf)) -> dict:
    """compare() of a walk's stances (forces: foot -> (n, 3) force [N] at times t, or (n,)
    vertical force; stances starting after skip_before) with the stances of force plates
    (patterns.forceplates) that start within ``plates_within`` [s] of their recording (all, by
    default; a part of them keeps the others for validation, as `gaitsim tune` does), and each
    side's stance fraction."""
    simulated, measured, fractions = {}, {}, {}
    low, high = plates_within
    for f in FOOT:
        sim = np.asarray(forces[f], dtype=float)
        fz = sim if sim.ndim == 1 else sim[:, 2]
        spans = windows(t, fz, skip_before)
        plate_spans = [(a, b) for a, b in windows(plates.time, plates.vertical[f])
                       if low <= a < high]
        simulated[f] = normalised(t, sim, spans)
        full = plates.forces[f] if plates.forces is not None and sim.ndim == 2 else \
            plates.vertical[f]
        measured[f] = normalised(plates.time, full, plate_spans)
        fractions[f] = {"simulated": stance_fraction(spans),
                        "measured": stance_fraction(plate_spans)}
    out = compare(simulated, measured, sim_weight, meas_weight)
    for f in FOOT:
        if out[f] is not None:
            out[f]["stance_fraction"] = fractions[f]
    return out
