"""One walking trial, from its files to a gait pattern: the steps of paper section 3.1 in order.

Read the motion (and forces), map it to gaitsim's coordinates, find the gait events, cut the
cycles at heel strikes, make it overground along +x, fit the Fourier series, keep the residuals.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from gaitsim.common.errors import InputError, shown
from gaitsim.patterns.clock import Clock, clock_from_events
from gaitsim.patterns.events import Events, events_from_forces, events_from_kinematics
from gaitsim.patterns.cutoff import chosen_harmonics, residual_cutoff
from gaitsim.patterns.fit import fit_coefficients, residuals
from gaitsim.patterns.forceplates import ForcePlates, read_force_plates
from gaitsim.patterns.measurements import read_table
from gaitsim.patterns.opensim import Kinematics, to_gaitsim
from gaitsim.patterns.overground import estimate_belt_speed, is_treadmill, overground
from gaitsim.patterns.pattern import MAX_HARMONICS, GaitPattern
from gaitsim.patterns.sources import describe
from gaitsim.patterns.stature import estimate_height

@dataclass(frozen=True)
class FittedTrial:
    """The pattern and what it was fitted to: pattern times s (s) and coordinates q (rad, m),
    and the force plates of the gait events (None: events from the kinematics)."""

    pattern: GaitPattern
    pattern_time: np.ndarray
    measured: np.ndarray
    events: Events
    clock: Clock
    warnings: tuple[str, ...] = ()  # where a file was read by its contents against its header
    plates: ForcePlates | None = None


def fit_trial(motion: str | Path, grf: str | Path | None = None,
              harmonics: int | None = None, belt_speed: float | None = None) -> FittedTrial:
    """Fit a pattern to a motion file (and its per-foot GRF file); belt_speed in m/s.  Without
    ``harmonics``, as many as the kinematics' cut-off allows (cutoff.py), at most
    DEFAULT_HARMONICS; the cut-off goes into the provenance under "low_pass"."""
    plates = read_force_plates(grf) if grf is not None else None
    ground = plates.ground_height if plates else 0.0
    kin = to_gaitsim(read_table(motion), ground_height=ground)
    events = events_from_forces(plates) if plates else events_from_kinematics(kin)
    clock = clock_from_events(events, kin)
    cutoff = residual_cutoff(kin.time, kin.q, kin.neutral)
    chosen = harmonics is None
    harmonics = chosen_harmonics(cutoff, clock.period) if chosen else harmonics
    _check_harmonics(harmonics, kin, clock)
    treadmill = is_treadmill(kin)
    belt = _belt(kin, events, belt_speed, treadmill)
    stature = estimate_height(kin, events)
    kin, frame = overground(kin, clock, belt["m_per_s"], treadmill)
    inside = (kin.time >= clock.window[0]) & (kin.time <= clock.window[1])
    s, q = clock.pattern_time(kin.time[inside]), kin.q[inside]
    coefficients = fit_coefficients(s, q, clock.period, harmonics, kin.neutral)
    low_pass = {"cutoff_hz": cutoff.hz, "sampling_hz": cutoff.sampling_hz,
                "harmonics": harmonics, "series_cutoff_hz": harmonics / clock.period,
                "harmonics_chosen": chosen}
    provenance = _provenance(motion, grf, kin, events, clock, belt, frame, ground) | {
        "stature": stature, "low_pass": low_pass}
    stored = GaitPattern(clock.period, coefficients, provenance).as_stored()
    pattern = GaitPattern(stored.period, stored.coefficients, stored.provenance,
                          residuals(s, q, stored.period, stored.coefficients, kin.neutral))
    warnings = tuple(n for n in kin.notes if n.startswith(str(kin.path))) + (
        plates.warnings if plates else ())
    return FittedTrial(pattern, s, q, events, clock, warnings, plates)


def _check_harmonics(harmonics: int, kin: Kinematics, clock: Clock) -> None:
    """At least one harmonic, fewer than half the samples of a stride (Nyquist), and no more
    than a walk takes (MAX_HARMONICS)."""
    per_stride = clock.period / float(np.median(np.diff(kin.time)))
    limit = min(int(per_stride // 2) - 1, MAX_HARMONICS)
    if not isinstance(harmonics, int) or not 1 <= harmonics <= limit:
        raise InputError(f"harmonics must be a whole number from 1 to {limit} (the samples of "
                         f"one stride and the walk's {MAX_HARMONICS} allow no more), not "
                         f"{shown(harmonics)}", where="--harmonics")


def _belt(kin: Kinematics, events: Events, given: float | None, treadmill: bool) -> dict:
    """The belt speed (m/s) used and how it was found."""
    if given is not None:
        if not math.isfinite(given) or given < 0:
            raise InputError(f"belt speed must be a speed >= 0 m/s, not {shown(given)}",
                             where="--belt-speed")
        return {"m_per_s": float(given), "how": "given"}
    if not treadmill:
        return {"m_per_s": 0.0, "how": "overground trial: none"}
    estimate = estimate_belt_speed(kin, events)
    if estimate is None:
        raise InputError("treadmill trial without a complete stance phase to estimate the "
                         "belt speed from: give --belt-speed", file=kin.path, where=kin.rows)
    return {"m_per_s": estimate.speed, "how": "estimated: stance ankle still on the ground",
            "per_stance_m_per_s": list(estimate.per_stance), "leg_scale": estimate.leg_scale}


def _provenance(motion, grf, kin: Kinematics, events: Events, clock: Clock, belt: dict,
                frame: dict, ground: float) -> dict:
    """What the pattern was made from and how, for the pattern file."""
    t0, t1 = kin.time[0], kin.time[-1]
    inside = {f"{kind}_{side}": [float(t) for t in times if t0 <= t <= t1]
              for kind, table in (("heel_strikes", events.heel_strikes),
                                  ("toe_offs", events.toe_offs))
              for side, times in table.items()}
    return {
        "generator": "gaitsim fit",
        "motion": describe(motion),
        "grf": describe(grf) if grf is not None else None,
        "coordinate_set": kin.coordinate_set,
        "notes": list(kin.notes),
        "neutral": list(kin.neutral),
        "events": {"source": events.source, **inside},
        "cycles": {"window_s": list(clock.window), "strides": clock.strides,
                   "first_heel_strike": clock.first_side},
        "belt_speed": belt,
        "ground_height_m": ground,
        "frame": frame,
    }
