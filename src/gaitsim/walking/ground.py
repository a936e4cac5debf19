"""Where a fitted pattern puts the feet against the ground: how deep each contact point goes, how
long it is down, and how deep it still is when the pattern lifts the foot; and the vertical
force its motion needs from the ground.

A pattern measured on another person's skeleton drives our rigid foot into the floor or lifts
it early; these figures say where and by how much (positive depth: below the ground), for the
right foot (the left one is the same half a stride later).  The swing clearance is the foot's
lowest point at its lowest through the swing: how close to the ground, or how far through it,
the pattern carries the swing foot (a walk's stance foot sinks deeper than the static
penetration the pattern is placed at, so its swing foot passes lower still).
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from gaitsim.body.skeleton import N_Q
from gaitsim.body.subject import CONTACT_POINTS
from gaitsim.common.physics import GRAVITY
from gaitsim.dynamics import Model
from gaitsim.patterns.pattern import GaitPattern
from gaitsim.patterns.symmetry import step_amplitudes
from gaitsim.walking.footprints import heights_along

SAMPLES = 400  # per stride
EDGE = 0.04    # share of the stride for the force to rise after a strike, fall before a toe-off


@dataclass(frozen=True)
class Ground:
    """The right foot's contact points over a stride of the fitted pattern: each point's
    greatest depth [mm] and the share of the stride it is down [%]; the share of the stride
    the foot has any point down (its kinematic stance) [%] and the measured stance [%] (from the
    pattern's gait events, None without them); each point's depth at the measured heel strike
    (the pattern's t = 0, where the clock puts every right heel strike) and at the measured
    toe-off [mm] (negative: above the ground); the swing clearance, the foot's lowest point
    at its lowest from EDGE after the measured toe-off to EDGE before the next strike [mm above
    the ground; negative: through it], and where [% of the stride] (None without gait
    events); the static penetration the fit aims at; and the step harmonics of both feet's
    vertical force that the pattern's motion needs on this body [body weights]
    (implied_force_harmonics)."""

    deepest_mm: dict[str, float]
    down_percent: dict[str, float]
    stance_percent: float
    measured_stance_percent: float | None
    at_measured_heel_strike_mm: dict[str, float] | None
    at_measured_toe_off_mm: dict[str, float] | None
    swing_clearance_mm: float | None
    swing_clearance_percent: float | None
    static_mm: float
    implied_force_harmonics_bw: list[float]


def ground_report(pattern: GaitPattern, model: Model, heights: ca.Function,
                  static_penetration: float) -> Ground:
    """The figures of :class:`Ground` for the pattern on a model (heights: its contact points'
    heights, footprints.contact_heights; static_penetration in m)."""
    t = np.linspace(0.0, pattern.period, SAMPLES, endpoint=False)
    depth = -heights_along(heights, pattern.value(t))[:, :len(CONTACT_POINTS)]
    down = depth > 0.0
    measured = measured_stance(pattern.provenance.get("events", {}), pattern.period)
    at_strike = at_toe_off = clearance = None
    if measured is not None:
        at_strike, at_toe_off = (depths_at(pattern, heights, s) for s in (0.0, measured))
        clearance = swing_clearance(-depth.max(axis=1), t / pattern.period, measured)
    return Ground(deepest_mm={p: float(1000 * depth[:, i].max())
                              for i, p in enumerate(CONTACT_POINTS)},
                  down_percent={p: float(100 * down[:, i].mean())
                                for i, p in enumerate(CONTACT_POINTS)},
                  stance_percent=float(100 * down.any(axis=1).mean()),
                  measured_stance_percent=None if measured is None else 100 * measured,
                  at_measured_heel_strike_mm=at_strike, at_measured_toe_off_mm=at_toe_off,
                  swing_clearance_mm=None if clearance is None else clearance[0],
                  swing_clearance_percent=None if clearance is None else clearance[1],
                  static_mm=1000 * static_penetration,
                  implied_force_harmonics_bw=implied_force_harmonics(pattern, model))


def swing_clearance(lowest: np.ndarray, share: np.ndarray, stance: float
                    ) -> tuple[float, float] | None:
    """The foot's lowest point [m] at its lowest through the swing, EDGE after the toe-off at
    ``stance`` to EDGE before the next strike, in mm, and where [% of the stride]; None if the
    swing is too short to have such samples.  lowest: the foot's lowest point's height at
    each share of the stride (the strike at 0)."""
    swing = np.flatnonzero((share > stance + EDGE) & (share < 1.0 - EDGE))
    if swing.size == 0:
        return None
    i = swing[np.argmin(lowest[swing])]
    return float(1000 * lowest[i]), float(100 * share[i])


def implied_force_harmonics(pattern: GaitPattern, model: Model) -> list[float]:
    """Step harmonics [body weights] of the vertical force that the pattern's motion needs from
    the ground on this body: Newton's law for its centre of mass, 1 + z_c'' / g, with the
    pattern's own accelerations, over a stride (patterns/symmetry.py).  The measured motion
    on rigid segments against the same subject's force plates says which of a walk's
    departures from the plates the pattern brings and which the walk adds (docs/walking.md)."""
    q, qdot, qddot = (ca.MX.sym(n, N_Q) for n in ("q", "qdot", "qddot"))
    rise = model.biorbd.CoMddot(*(model.full_pose(v) for v in (q, qdot, qddot))).to_mx()[2]
    rise_along = ca.Function("com_zddot", [q, qdot, qddot], [rise]).expand().map(SAMPLES)
    t = np.linspace(0.0, pattern.period, SAMPLES, endpoint=False)
    motion = [np.asarray(f(t), dtype=float).T for f in
              (pattern.value, pattern.velocity, pattern.acceleration)]
    return step_amplitudes(1.0 + np.asarray(rise_along(*motion)).ravel() / GRAVITY)


def depths_at(pattern: GaitPattern, heights: ca.Function, share: float) -> dict[str, float]:
    """Each right-foot point's depth [mm] at ``share`` of the stride after the heel strike."""
    q = pattern.value(np.array([share * pattern.period]))
    return {p: float(-1000 * z) for p, z in
            zip(CONTACT_POINTS, heights_along(heights, q)[0, :len(CONTACT_POINTS)])}


def measured_stance(events: dict, period: float) -> float | None:
    """The right foot's mean stance [share of the stride]: each toe-off after a heel strike,
    within one stride of it; None without such pairs."""
    strikes, offs = events.get("heel_strikes_r", []), events.get("toe_offs_r", [])
    spans = [min(o for o in offs if o > h) - h for h in strikes if any(o > h for o in offs)]
    spans = [s for s in spans if s < period]
    return float(np.mean(spans) / period) if spans else None
