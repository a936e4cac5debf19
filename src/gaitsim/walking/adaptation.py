"""The trial put on our body: the measured motion changed as little as possible so that each
foot meets the ground when the trial's force plates (or its kinematic events) say.

Joint angles measured on another skeleton, replayed on our segments, land the heel late or
never and lift the toe early.  The adaptation changes the right leg's sagittal angles (hip and
knee flexion, ankle dorsiflexion; the left leg is the same half a stride later) and the trunk's
height and forward position (their mean and step harmonics, as symmetry allows; the speed
kept), by the least squares of the change over a stride (Parseval: the mean square of the
angles, a shift counted as the angle of a LEG lever), subject to, for the contact points'
heights z and forward positions x:

- at the measured heel strike (the pattern's t = 0) the heel's lower point touching the ground
  (z = 0: no force yet), and at the measured toe-off the foot's last point touching it;
- through the stance, EDGE after the strike and before the toe-off, the foot's lowest point
  within TOUCH of the static penetration (down and carrying weight), the heel too for the first
  HEEL_OFF of the stance and the forefoot after FOREFOOT_ON of it (a foot flat, then the heel
  rise); in swing, EDGE after the toe-off and before the next strike, the foot TOUCH clear;
- no point ever deeper than the static penetration plus TOUCH;
- through the stance, EDGE after the strike and before the toe-off, the points on the ground
  (a softmax of depth, GRIP) sliding forward or back at most SLIP: a pattern whose stance foot
  slides makes the contact's friction brake or push the body where the person was not.

The lowest of several points is a smooth minimum (SOFTNESS), so that IPOPT sees a smooth
problem.  How far each coordinate moved goes into the report, with where the heel and the
foot's last point were at the measured events before and after.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from gaitsim.body.skeleton import index
from gaitsim.body.subject import CONTACT_POINTS
from gaitsim.common.errors import InputError
from gaitsim.patterns.pattern import GaitPattern, fourier_targets
from gaitsim.patterns.symmetry import half_stride_later, left_of, terms
from gaitsim.walking.ground import EDGE, depths_at

SAGITTAL = ("hip_flexion_r", "knee_flexion_r", "ankle_dorsiflexion_r")
CHANGED = SAGITTAL + ("lower_trunk_tz", "lower_trunk_tx")
SAMPLES = 120      # per stride
TOUCH = 0.002      # m: how far from the static penetration a foot in stance may be
SOFTNESS = 0.0005  # m: the smooth minimum's length scale
LEG = 0.9          # m: a height change weighs as the angle of this lever (rad = m / LEG)
HEEL_OFF = 0.5     # share of the stance the heel stays down (foot flat, then heel rise)
FOREFOOT_ON = 0.2  # share of the stance the forefoot takes to come down
SLIP = 0.03        # m/s: how fast the stance foot's points on the ground may slide forward
GRIP = 0.002       # m: the length scale of which points are on the ground (softmax of depth)
TZ, TX = CHANGED.index("lower_trunk_tz"), CHANGED.index("lower_trunk_tx")
HEEL = [CONTACT_POINTS.index(n) for n in ("heel_medial", "heel_lateral")]
FOREFOOT = [CONTACT_POINTS.index(n) for n in ("first_metatarsal", "fifth_metatarsal", "toe")]
FOOT = list(range(len(CONTACT_POINTS)))
IPOPT = {"ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes",
         "ipopt.hessian_approximation": "limited-memory"}  # quiet; no exact Hessian to build
SOLVED = ("Solve_Succeeded", "Solved_To_Acceptable_Level")


@dataclass(frozen=True)
class Adaptation:
    """How far the adapted pattern moved from the measured one: per changed angle the RMS and
    the largest change over a stride [deg], those of the trunk's height [mm], the largest of its
    forward position [mm], how fast the stance foot slides forward (the RMS of _slip through
    the stance, before and after) [m/s], the heel's lower point at the measured heel strike and
    the foot's lowest at the measured toe-off, before and after [mm above the ground; 0
    touching], and IPOPT's return status."""

    rms_deg: dict[str, float]
    max_deg: dict[str, float]
    height_rms_mm: float
    height_max_mm: float
    forward_max_mm: float
    slip_rms_m_s: tuple[float, float]
    heel_at_strike_mm: tuple[float, float]
    last_point_at_toe_off_mm: tuple[float, float]
    solver: str


def adapted(pattern: GaitPattern, heights: ca.Function, forward: ca.Function,
            penetration: float, stance: float) -> tuple[GaitPattern, Adaptation]:
    """The pattern adapted to the body whose contact heights and forward positions are
    ``heights`` and ``forward`` (footprints.contact_heights, contact_forward), with its static
    penetration [m] and the measured stance [share of the stride]."""
    n, period = pattern.harmonics, pattern.period
    rows = [index(name) for name in CHANGED]
    change = ca.SX.sym("change", len(rows), 1 + 2 * n)
    allowed = _allowed(n)
    changed = change * ca.DM(allowed)

    def pose(t: np.ndarray) -> ca.SX:  # the adapted coordinates (21, len(t))
        added = ca.mtimes(changed, ca.DM(_basis(t, period, n).T))
        q = ca.SX(ca.DM(pattern.value(t).T))
        for i, row in enumerate(rows):
            q[row, :] += added[i, :]
        return q

    t = np.linspace(0.0, period, SAMPLES, endpoint=False)
    share = t / period
    body = (heights, forward, penetration)
    z, x = _on_ground(pose(t), body)
    off = heights(pose(np.array([stance * period])))[FOOT] + penetration
    inner = _interior(share, stance)
    problem = _Constraints()
    problem.add(_lowest(z[HEEL, 0]), penetration, penetration)  # touching: no force yet
    problem.add(_lowest(off), penetration, penetration)
    problem.add(z, -TOUCH, ca.inf)
    problem.add(_lowest(z[:, np.flatnonzero(inner)]), -ca.inf, TOUCH)
    problem.add(_lowest(z[HEEL, np.flatnonzero(inner & (share < HEEL_OFF * stance))]),
                -ca.inf, TOUCH)
    problem.add(_lowest(z[FOREFOOT, np.flatnonzero(inner & (share > FOREFOOT_ON * stance))]),
                -ca.inf, TOUCH)
    swing = (share > stance + EDGE) & (share < 1.0 - EDGE)
    problem.add(_lowest(z[:, np.flatnonzero(swing)]), penetration + TOUCH, ca.inf)
    problem.add(_slip(x, z, t[1] - t[0], np.flatnonzero(inner)), -SLIP, SLIP)
    scale = np.array([1.0] * len(SAGITTAL) + [1.0 / LEG] * 2)  # a trunk's shift as a leg's angle
    parseval = np.concatenate([[1.0], np.full(2 * n, 0.5)])  # the mean square over a stride
    cost = ca.sum1(ca.sum2(changed ** 2 * ca.DM(np.outer(scale ** 2, parseval))))
    found, status = problem.solve(change, cost)
    found = found * allowed
    coefficients = pattern.coefficients.copy()
    for i, row in enumerate(rows):
        added = np.concatenate([found[i, :1], [0.0], found[i, 1:]])
        coefficients[row] += added
        if CHANGED[i] in SAGITTAL:
            coefficients[index(left_of(CHANGED[i]))] += half_stride_later(added)
    result = GaitPattern(period, coefficients, pattern.provenance, pattern.residuals)
    return result, _report(pattern, result, body, stance, found, status)


class _Constraints:
    """Bounded constraint expressions, collected and solved by IPOPT."""

    def __init__(self):
        self.expressions, self.lower, self.upper = [], [], []

    def add(self, expr: ca.SX, low: float, high: float) -> None:
        self.expressions.append(ca.vec(expr))
        self.lower += [low] * expr.numel()
        self.upper += [high] * expr.numel()

    def solve(self, x: ca.SX, cost: ca.SX) -> tuple[np.ndarray, str]:
        nlp = {"x": ca.vec(x), "f": cost, "g": ca.vertcat(*self.expressions)}
        solver = ca.nlpsol("adapt", "ipopt", nlp, IPOPT)
        solution = solver(x0=0.0, lbg=self.lower, ubg=self.upper)
        status = solver.stats()["return_status"]
        if status not in SOLVED:
            raise InputError(f"cannot be adapted to this body: IPOPT ends with {status} (the "
                             "feet cannot meet the ground at its gait events within the "
                             "constraints)", where="pattern")
        return np.asarray(solution["x"]).reshape(x.shape, order="F"), status


def _allowed(n: int) -> np.ndarray:
    """1 where a changed coordinate may have a term (symmetry.terms), per [c0, a.., b..]."""
    mask = np.ones((len(CHANGED), 1 + 2 * n))
    for i, name in enumerate(CHANGED):
        kept = terms(name, n)
        harmonic = np.isin(np.arange(1, n + 1), kept.harmonics)
        mask[i] = np.concatenate([[float(kept.mean)], harmonic, harmonic])
    return mask


def _on_ground(q, body: tuple):
    """The foot's points' heights above the static depth and forward positions, (5, SAMPLES)
    each, at poses q (21, SAMPLES; symbols or numbers); body: heights, forward, static
    penetration."""
    heights, forward, penetration = body
    return (heights.map(SAMPLES)(q)[FOOT, :] + penetration, forward.map(SAMPLES)(q)[FOOT, :])


def _interior(share: np.ndarray, stance: float) -> np.ndarray:
    """Where the stride's shares lie in the stance, EDGE after the strike and before the
    toe-off."""
    return (share > EDGE) & (share < stance - EDGE)


def _slip(x: ca.SX, z: ca.SX, dt: float, samples: np.ndarray) -> ca.SX:
    """How fast the foot's points on the ground slide forward at each of the samples [m/s]
    (1, len(samples)): their central-difference speeds weighted by a softmax of their depth
    (GRIP), so that the points carrying the foot count."""
    speeds = []
    for k in samples:
        z_k = z[:, k]
        w = ca.exp(-(z_k - ca.mmin(z_k)) / GRIP)
        speeds.append(ca.dot(w, x[:, k + 1] - x[:, k - 1]) / (2.0 * dt * ca.sum1(w)))
    return ca.hcat(speeds)


def _lowest(z: ca.SX) -> ca.SX:
    """The smooth minimum of each column of z (SOFTNESS): a foot's lowest point, (1, columns)."""
    return ca.hcat([_smooth_min(z[:, i]) for i in range(z.shape[1])])


def _smooth_min(z: ca.SX) -> ca.SX:
    """-SOFTNESS log sum exp(-z / SOFTNESS) of a column."""
    floor = ca.mmin(z)  # shifted out for range; the sum's derivative cancels the shift's
    return floor - SOFTNESS * ca.log(ca.sum1(ca.exp(-(z - floor) / SOFTNESS)))


def _basis(t: np.ndarray, period: float, n: int) -> np.ndarray:
    """The series' basis at times t without its slope column: 1, cos, sin of each harmonic,
    (len(t), 1 + 2n)."""
    basis = fourier_targets(np.atleast_1d(t), period, np.eye(2 + 2 * n))[0]
    return np.delete(basis, 1, axis=1)


def _slip_rms(pattern: GaitPattern, body: tuple, stance: float) -> float:
    """The RMS of the stance foot's forward sliding (_slip) through the stance's interior [m/s];
    body: heights, forward, static penetration."""
    t = np.linspace(0.0, pattern.period, SAMPLES, endpoint=False)
    z, x = _on_ground(ca.DM(pattern.value(t).T), body)
    inner = np.flatnonzero(_interior(t / pattern.period, stance))
    return float(np.sqrt(np.mean(np.array(_slip(x, z, t[1] - t[0], inner)) ** 2)))


def _report(before: GaitPattern, after: GaitPattern, body: tuple, stance: float,
            found: np.ndarray, status: str) -> Adaptation:
    """How far the coordinates moved (found: the changes' coefficients), how fast the stance
    foot slides, and where the feet meet the ground at the gait events (body: heights,
    forward, static penetration)."""
    heights = body[0]
    t = np.linspace(0.0, before.period, SAMPLES, endpoint=False)
    moved = _basis(t, before.period, before.harmonics) @ found.T  # (samples, changed)
    angles = np.degrees(moved[:, :len(SAGITTAL)])

    def above(pattern, share, points):  # the lowest of the points [mm above the ground]
        depths = depths_at(pattern, heights, share)
        return -max(depths[CONTACT_POINTS[i]] for i in points)

    return Adaptation(
        rms_deg={name: float(np.sqrt(np.mean(angles[:, i] ** 2)))
                 for i, name in enumerate(SAGITTAL)},
        max_deg={name: float(np.abs(angles[:, i]).max()) for i, name in enumerate(SAGITTAL)},
        height_rms_mm=float(1000 * np.sqrt(np.mean(moved[:, TZ] ** 2))),
        height_max_mm=float(1000 * np.abs(moved[:, TZ]).max()),
        forward_max_mm=float(1000 * np.abs(moved[:, TX]).max()),
        slip_rms_m_s=(_slip_rms(before, body, stance), _slip_rms(after, body, stance)),
        heel_at_strike_mm=(above(before, 0.0, HEEL), above(after, 0.0, HEEL)),
        last_point_at_toe_off_mm=(above(before, stance, FOOT), above(after, stance, FOOT)),
        solver=status)
