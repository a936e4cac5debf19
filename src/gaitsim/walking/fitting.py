"""The pattern fitted to the subject's body: feet flat, trunk balanced and at the right height."""

from __future__ import annotations

from dataclasses import asdict

import casadi as ca
import numpy as np

from gaitsim.body.skeleton import index
from gaitsim.common.errors import InputError
from gaitsim.common.physics import GRAVITY
from gaitsim.dynamics import Model
from gaitsim.patterns.fit import fit_series
from gaitsim.patterns.pattern import GaitPattern
from gaitsim.patterns.symmetry import half_stride_later
from gaitsim.walking.adaptation import adapted
from gaitsim.walking.balance import balance_sway
from gaitsim.walking.footprints import contact_forward, contact_heights, feet_down, heights_along
from gaitsim.walking.ground import ground_report, measured_stance
from gaitsim.walking.stance import ground_stance
from gaitsim.walking.start import TZ, static_penetration

STANCE_HEIGHT = 0.02  # m: a foot this close to its lowest point is levelled as in stance
SWING_WEIGHT = 0.05   # weight of the neutral (zero) inversion in swing against level in stance


def fit_to_subject(pattern: GaitPattern, model: Model, k: float, samples: int = 200,
                   balance: bool = True, adapt: bool = False) -> GaitPattern:
    """The pattern made to fit this model: feet flat, trunk balanced and at the right height.

    Measurements have no ankle inversion (a neutral pattern), but a sole tilted by the pelvis
    roll and hip adduction stands on its edge: the inversion pattern becomes the angle that keeps
    the sole level across.  With ``balance`` the trunk's lateral sway is corrected so that the
    centre of pressure the motion needs in single support lies under the stance foot
    (balance.py; the report goes into the provenance under "balance").  Measured trunk heights
    belong to another person's legs: the height is shifted so that, on average over a stride,
    the lowest contact point has the static penetration.  On the toes foot the trailing leg is
    then fitted so that the feet share the weight in double support (stance.py; the report goes
    into the provenance under "stance"); the paper's foot keeps its pattern, on which the fit
    does not validate better (docs/walking.md).  With ``adapt`` the motion is first changed as
    little as possible so that the feet meet the ground at the pattern's gait events
    (adaptation.py; the report goes into the provenance under "adaptation").  Where the result
    puts the feet against the ground goes into the provenance under "ground" (ground.py).
    """
    t = np.linspace(0.0, pattern.period, samples, endpoint=False)
    heights = contact_heights(model)
    fitted = _levelled(pattern, heights, t)
    if balance:
        balanced, report = balance_sway(fitted, model, samples)
        provenance = {**pattern.provenance, "balance": asdict(report)}
        fitted = _levelled(GaitPattern(pattern.period, balanced.coefficients, provenance,
                                       pattern.residuals), heights, t)
    coefficients = fitted.coefficients.copy()
    lowest = heights_along(heights, fitted.value(t)).min(axis=1)
    coefficients[TZ, 0] -= lowest.mean() + static_penetration(model, k)
    placed = GaitPattern(pattern.period, coefficients, fitted.provenance, fitted.residuals)
    provenance = dict(fitted.provenance)
    if adapt:
        stance = measured_stance(pattern.provenance.get("events", {}), pattern.period)
        if stance is None:
            raise InputError("has no gait events (a heel strike and the toe-off after it) "
                             "to adapt the motion to", where="pattern provenance.events")
        placed, moved = adapted(placed, heights, contact_forward(model),
                                static_penetration(model, k), stance)
        provenance["adaptation"] = asdict(moved)
    if model.subject.foot_model == "toes":
        placed, report = ground_stance(placed, heights, model.subject.segment_mass * GRAVITY,
                                       k, samples)
        if report is not None:
            provenance["stance"] = asdict(report)
    report = ground_report(placed, model, heights, static_penetration(model, k))
    return GaitPattern(pattern.period, placed.coefficients,
                       {**provenance, "ground": asdict(report)}, fitted.residuals)


def _levelled(pattern: GaitPattern, heights: ca.Function, t: np.ndarray) -> GaitPattern:
    """The pattern with the inversion that levels the sole across in stance (zero in swing)."""
    coefficients = pattern.coefficients.copy()
    q = pattern.value(t)
    stance = feet_down(heights_along(heights, q), STANCE_HEIGHT)[0]  # the right foot
    inversion = np.zeros(len(t))
    inversion[stance] = _level_inversion(heights, q[stance])
    right = fit_series(t, inversion, pattern.period, pattern.harmonics, "ankle_inversion_r",
                       weights=np.where(stance, 1.0, SWING_WEIGHT))
    coefficients[index("ankle_inversion_r")] = right
    coefficients[index("ankle_inversion_l")] = half_stride_later(right)
    return GaitPattern(pattern.period, coefficients, pattern.provenance, pattern.residuals)


def _level_inversion(heights: ca.Function, q: np.ndarray, iterations: int = 4) -> np.ndarray:
    """Right ankle inversion [rad] for each pose (rows of q) that levels the line from the
    fifth to the first metatarsal."""
    first, fifth = 2, 3  # contact point order: heel medial, heel lateral, first, fifth, toe
    j = index("ankle_inversion_r")
    q = q.copy()
    for _ in range(iterations):  # Newton on the height difference, nearly linear in the angle
        z = heights_along(heights, q)
        q[:, j] += 1e-6
        dz = (heights_along(heights, q) - z) / 1e-6
        q[:, j] -= 1e-6
        q[:, j] -= (z[:, first] - z[:, fifth]) / (dz[:, first] - dz[:, fifth])
    return q[:, j]


