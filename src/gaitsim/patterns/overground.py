"""Overground walking along +x: treadmill trials turned into overground ones, and the walking line.

On a treadmill the pelvis stays on the spot and the stance foot rides the belt backwards, so the
equivalent overground walk adds belt speed x t to the forward position.  Unless given, the belt
speed is estimated from the stance foot staying still on the ground: during foot-flat the ankle,
placed by a generic leg scaled to the subject, moves backwards at the belt speed.  Finally x is
turned along the mean walking direction over the complete strides and y = 0 put on the walking
line, so the pattern walks straight along +x (on a treadmill the belt gives the direction).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from gaitsim.body.skeleton import COORDINATES, SIDES
from gaitsim.patterns.clock import Clock
from gaitsim.patterns.events import Events
from gaitsim.patterns.legs import ankle_positions
from gaitsim.patterns.opensim import Kinematics

TREADMILL_SPEED = 0.3  # m/s: a pelvis advancing slower than this walks on a treadmill
# m: ankle-centre height above the sole, 0.039 x height for a 1.8 m adult (Winter, Biomechanics
# and Motor Control of Human Movement, 4th ed. 2009, Fig. 4.1 segment proportions).
ANKLE_HEIGHT = 0.07
FOOT_FLAT = (0.2, 0.7)  # parts of stance (heel strike to toe-off) with the foot flat
YAW = COORDINATES.index("lower_trunk_yaw")


@dataclass(frozen=True)
class BeltEstimate:
    """Belt speed (m/s), the mean of one estimate per foot-flat phase, and the leg scale (-)."""

    speed: float
    per_stance: tuple[float, ...]
    leg_scale: float


def is_treadmill(kin: Kinematics) -> bool:
    """True when the hips' mean forward speed is below TREADMILL_SPEED."""
    speed = np.polyfit(kin.time, kin.q[:, 0], 1)[0]
    return bool(abs(speed) < TREADMILL_SPEED)


def foot_flat_phases(kin: Kinematics, events: Events) -> list[tuple[str, np.ndarray]]:
    """(side, sample mask) of each complete stance's foot-flat part inside the motion."""
    return [(side, m) for side in SIDES for m in _foot_flat(kin.time, events, side)]


def ankle_offsets(kin: Kinematics) -> dict[str, np.ndarray]:
    """Each generic ankle centre relative to the hip-centre midpoint (m; samples x 3)."""
    return {s: ankle_positions(kin.q, s) - kin.q[:, 0:3] for s in SIDES}


def leg_scale(kin: Kinematics, phases, ankle: dict[str, np.ndarray]) -> float:
    """The generic leg's scale (-) that puts the ankle ANKLE_HEIGHT above the ground in the
    foot-flat phases (the median over their samples; ankle: ankle_offsets)."""
    heights = [(kin.q[m, 2] - ANKLE_HEIGHT) / -ankle[s][m, 2] for s, m in phases]
    return float(np.median(np.concatenate(heights)))


def estimate_belt_speed(kin: Kinematics, events: Events) -> BeltEstimate | None:
    """Belt speed from the ankle's forward motion in foot-flat phases; None if there are none.

    The generic leg is first scaled so that the ankle sits ANKLE_HEIGHT above the ground then.
    """
    phases = foot_flat_phases(kin, events)
    if not phases:
        return None
    ankle = ankle_offsets(kin)
    scale = leg_scale(kin, phases, ankle)
    speeds = tuple(-float(np.polyfit(kin.time[m], kin.q[m, 0] + scale * ankle[s][m, 0], 1)[0])
                   for s, m in phases)
    return BeltEstimate(float(np.mean(speeds)), speeds, scale)


def _foot_flat(t: np.ndarray, events: Events, side: str) -> list[np.ndarray]:
    """Sample masks of each complete stance's foot-flat part inside the motion."""
    masks = []
    for strike in events.heel_strikes[side]:
        offs = events.toe_offs[side][events.toe_offs[side] > strike]
        if strike < t[0] or not offs.size or offs[0] > t[-1]:
            continue
        start, end = (strike + f * (offs[0] - strike) for f in FOOT_FLAT)
        mask = (t >= start) & (t <= end)
        if np.count_nonzero(mask) >= 3:
            masks.append(mask)
    return masks


def overground(kin: Kinematics, clock: Clock, belt_speed: float,
               treadmill: bool) -> tuple[Kinematics, dict]:
    """Add belt_speed (m/s) x t, turn x along the walking direction, centre the walking line.

    On a treadmill the belt sets the walking direction (lab x); overground it is the hips'
    displacement over the complete strides.  Returns the motion and what was done: treadmill or
    not, the heading turned away (rad) and the lateral shift (m).
    """
    q = kin.q.copy()
    q[:, 0] += belt_speed * kin.time
    heading = 0.0 if treadmill else _heading(kin.time, q, clock)
    c, s = np.cos(heading), np.sin(heading)
    q[:, 0], q[:, 1] = c * q[:, 0] + s * q[:, 1], -s * q[:, 0] + c * q[:, 1]
    q[:, YAW] -= heading
    inside = (kin.time >= clock.window[0]) & (kin.time <= clock.window[1])
    shift = -float(np.mean(q[inside, 1]))
    q[:, 1] += shift
    return replace(kin, q=q), {"treadmill": treadmill, "heading_rad": heading,
                               "lateral_shift_m": shift}


def _heading(t: np.ndarray, q: np.ndarray, clock: Clock) -> float:
    """Direction (rad, from x towards y) of the hips' displacement over the complete strides."""
    x0, x1 = np.interp(clock.window, t, q[:, 0])
    y0, y1 = np.interp(clock.window, t, q[:, 1])
    return float(np.arctan2(y1 - y0, x1 - x0))
