"""Starting a walk: the pattern fitted to the subject's legs, the initial state, falls.

The paper's motion generators, active only at the start, set the initial pose; here the pose
and velocities come straight from the pattern at the start time, and the body is lowered so
that its lowest contact point has the static penetration.
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass
from pathlib import Path

import casadi as ca
import numpy as np

from .balance import balance_sway
from .body.biomod import GRAVITY
from .body.skeleton import index
from .control.stabilisers import Stabilisers
from .control.support import ForceGains, SupportingWrench, TorqueGains
from .dynamics import N_POINTS, Model
from .footprints import contact_heights, feet_down, heights_along
from .parameters import check, param
from .patterns.fit import fit_series
from .patterns.pattern import GaitPattern
from .patterns.symmetry import half_stride_later
from .simulate import ModelParameters

TZ, YAW = index("lower_trunk_tz"), index("lower_trunk_yaw")
STANCE_HEIGHT = 0.02  # m: a foot this close to its lowest point is levelled as in stance
SWING_WEIGHT = 0.05   # weight of the neutral (zero) inversion in swing against level in stance


# Gains of the default walk that `gaitsim tune` may change: name -> (default, low, high).  The
# defaults are where a first CMA-ES search without any support ended (docs/walking.md).
TUNABLE = {
    "delta": (1.60, 0.1, 20.0),                  # yaw, the paper's delta [rad/rad]
    "psi_z": (4.43e4, 2e3, 2e5), "eta_z": (7.41e3, 2e2, 2e4),      # virtual vertical support
    "psi_pitch": (2.46e3, 2e2, 2e4), "eta_pitch": (399.0, 20.0, 2e3),  # virtual pitch support
    "psi_roll": (7.88e3, 2e2, 2e4), "eta_roll": (92.8, 20.0, 2e3),     # virtual roll support
    "delta_y": (0.41, 0.02, 5.0), "delta_vy": (0.122, 0.005, 2.0),     # lateral: swing hip
    "delta_ankle_y": (2.37, 0.1, 10.0),                                # lateral: stance ankle
    "delta_roll": (1.76, 0.05, 10.0),                                  # roll: stance hip
    "delta_swing": (0.80, 0.05, 2.0),                                  # swing leg in the world
}
STABILISER_GAINS = ("delta", "delta_y", "delta_vy", "delta_ankle_y", "delta_roll", "delta_swing")
TUNED = Path(__file__).parent / "data" / "tuned_walk.json"


def tuned_gains() -> dict[str, float]:
    """The shipped result of `gaitsim tune` (its file also says how it was found)."""
    gains = {k: v[0] for k, v in TUNABLE.items()}
    if TUNED.is_file():
        found = json.loads(TUNED.read_text())["gains"]
        gains.update({k: v for k, v in found.items() if k in TUNABLE})
    return gains


def walk_parameters(gains: dict[str, float]) -> ModelParameters:
    """The default walk's structure with the given gains: all six supporting components off.

    Yaw by the paper's algorithm; vertical position, pitch and roll by the virtual support
    through the legs in support; lateral balance by the swing hip (the trunk's offset from the
    stance foot and its lateral speed), the stance ankle and the stance hip (roll), with the
    swing leg kept in the world frame; forward position left to the pattern (the walk keeps its
    speed within a few per cent).  docs/walking.md has the equations.
    """
    g = {k: v[0] for k, v in TUNABLE.items()} | gains
    support = SupportingWrench({
        "x": ForceGains(on=False), "y": ForceGains(on=False),
        "z": ForceGains(psi=g["psi_z"], eta=g["eta_z"], on=False, virtual=True),
        "yaw": TorqueGains(on=False),
        "pitch": TorqueGains(psi=g["psi_pitch"], eta=g["eta_pitch"], on=False, virtual=True),
        "roll": TorqueGains(psi=g["psi_roll"], eta=g["eta_roll"], on=False, virtual=True)})
    stabilisers = Stabilisers(**{k: g[k] for k in STABILISER_GAINS})
    return ModelParameters(support=support, stabilisers=stabilisers)


def default_walk_parameters() -> ModelParameters:
    """The default walk with the shipped tuned gains."""
    return walk_parameters(tuned_gains())


def static_penetration(model: Model, k: float) -> float:
    """Penetration [m] with the body weight shared by five points (one foot)."""
    return model.subject.segment_mass * GRAVITY / (N_POINTS / 2 * k)


def fit_to_subject(pattern: GaitPattern, model: Model, k: float, samples: int = 200,
                   balance: bool = True) -> GaitPattern:
    """The pattern made to fit this model: feet flat, trunk balanced and at the right height.

    Measurements have no ankle inversion (a neutral pattern), but a sole tilted by the pelvis
    roll and hip adduction stands on its edge: the inversion pattern becomes the angle that keeps
    the sole level across.  With ``balance`` the trunk's lateral sway is corrected so that the
    centre of pressure the motion needs in single support lies under the stance foot
    (balance.py; the report goes into the provenance under "balance").  Measured trunk heights
    belong to another person's legs: the height is shifted so that, on average over a stride,
    the lowest contact point has the static penetration.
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
    return GaitPattern(pattern.period, coefficients, fitted.provenance, fitted.residuals)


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


def initial_state(pattern: GaitPattern, model: Model, k: float, t0: float = 0.0) -> np.ndarray:
    """Pose and rates of the pattern at t0, lowered onto the ground."""
    q = np.asarray(pattern.value(t0), dtype=float).copy()
    qdot = np.asarray(pattern.velocity(t0), dtype=float)
    lowest = float(ca.mmin(contact_heights(model)(q)))
    q[TZ] -= lowest + static_penetration(model, k)
    return np.concatenate([q, qdot])


@dataclass(frozen=True)
class Fall:
    """When a walk has fallen: the trunk too low, a knee or the head at the ground, or the
    trunk turned or tilted far from its pattern (a body spinning in place, or lying down)."""

    trunk_height: float = param(0.55, "m", 0.0, 2.0, "lower trunk (hip centres) below this")
    knee_height: float = param(0.05, "m", 0.0, 1.0, "a knee centre below this")
    head_height: float = param(0.5, "m", 0.0, 2.0, "the top of the upper trunk below this")
    turn: float = param(60.0, "deg", 1.0, 360.0, "the lower trunk's yaw this far from the "
                        "pattern's (the default walk stays within 5)")
    tilt: float = param(45.0, "deg", 1.0, 180.0, "its pitch or roll this far from the pattern's")

    def __post_init__(self):
        check(self, "fall.")

    def __call__(self, t, x, out):
        """The stop condition for simulate(): (last index kept, status, message) or None."""
        z = out["landmarks"][:, :, 2]
        off = np.degrees(np.abs(x[:, YAW:YAW + 3] - out["target"][:, YAW:YAW + 3]))
        tests = [(x[:, TZ] < self.trunk_height, "the lower trunk fell below "
                  f"{self.trunk_height} m"),
                 (z[:, 0] < self.knee_height, "the right knee reached the ground"),
                 (z[:, 1] < self.knee_height, "the left knee reached the ground"),
                 (z[:, 2] < self.head_height, "the upper trunk reached the ground"),
                 (off[:, 0] > self.turn, f"the trunk turned more than {self.turn:g} deg off "
                  "its pattern's heading"),
                 (off[:, 1:].max(axis=1) > self.tilt, f"the trunk tilted more than "
                  f"{self.tilt:g} deg off its pattern")]
        first = [(int(np.argmax(hit)), why) for hit, why in tests if hit.any()]
        if not first:
            return None
        i, why = min(first)
        return i, "fell", f"fell at t = {t[i]:.3f} s: {why}"
