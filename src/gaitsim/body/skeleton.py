"""The 21-DOF kinematic tree of the paper (section 2.2) and its sign conventions.

World frame: x forward (walking direction), y to the left, z up; the ground is z = 0.
The lower trunk is free: its origin (the midpoint of the hip joint centres) translates along
x, y, z and its orientation is R = Rz(yaw) Ry(pitch) Rx(roll), intrinsic.  Every other joint is
a chain of revolutes, each about a fixed axis of the parent frame at the zero pose (the paper's
massless bodies between consecutive revolutes).  At the zero pose the body stands upright, the
feet flat, every segment frame parallel to the world frame.  Positive angles follow clinical
usage on both sides:

- trunk_flexion: upper trunk leans forward;     hip_flexion: thigh swings forward;
- hip_adduction: thigh towards the midline;     hip_rotation: internal (toes inward);
- knee_flexion: shank swings backward;          knee_rotation: internal;
- ankle_dorsiflexion: toes up;                  ankle_inversion: sole turns medially;
- lower_trunk_pitch: leans forward;  lower_trunk_roll: leans right;  lower_trunk_yaw: turns left;
- mtp (the toes foot only, body/toes.py): toes up.

The 21 coordinates are the paper's, the ones a gait pattern drives.  The toes foot appends one
MTP revolute per foot after them (right, left), so q[:21] means the same in every foot model.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

SIDES = ("r", "l")
ROOT_COORDINATES = (
    "lower_trunk_tx", "lower_trunk_ty", "lower_trunk_tz",
    "lower_trunk_yaw", "lower_trunk_pitch", "lower_trunk_roll",
)


@dataclass(frozen=True)
class Revolute:
    """One revolute joint: its coordinate name and its axis (world frame, zero pose)."""

    name: str
    axis: tuple[float, float, float]


def _side_sign(side: str) -> float:
    """+1 for the right leg, -1 for the left: mirrors the medial direction (+y for the right)."""
    return 1.0 if side == "r" else -1.0


def leg_revolutes(side: str) -> dict[str, tuple[Revolute, ...]]:
    """Hip (3), knee (2) and ankle (2) revolutes of one leg, in chain order."""
    s = _side_sign(side)
    return {
        "hip": (
            Revolute(f"hip_flexion_{side}", (0.0, -1.0, 0.0)),
            Revolute(f"hip_adduction_{side}", (s, 0.0, 0.0)),
            Revolute(f"hip_rotation_{side}", (0.0, 0.0, s)),
        ),
        "knee": (
            Revolute(f"knee_flexion_{side}", (0.0, 1.0, 0.0)),
            Revolute(f"knee_rotation_{side}", (0.0, 0.0, s)),
        ),
        "ankle": (
            Revolute(f"ankle_dorsiflexion_{side}", (0.0, -1.0, 0.0)),
            Revolute(f"ankle_inversion_{side}", (s, 0.0, 0.0)),
        ),
    }


TRUNK_REVOLUTE = Revolute("trunk_flexion", (0.0, 1.0, 0.0))


def revolutes() -> tuple[Revolute, ...]:
    """The 15 actuated revolutes in coordinate order: trunk, right leg, left leg."""
    out = [TRUNK_REVOLUTE]
    for side in SIDES:
        for chain in leg_revolutes(side).values():
            out.extend(chain)
    return tuple(out)


def mtp_revolute(side: str) -> Revolute:
    """The toes' revolute on the rear foot (toes foot only): positive lifts the toes."""
    return Revolute(f"mtp_{side}", (0.0, -1.0, 0.0))


REVOLUTES = revolutes()
REVOLUTE_NAMES = tuple(r.name for r in REVOLUTES)
COORDINATES = ROOT_COORDINATES + REVOLUTE_NAMES
N_Q = len(COORDINATES)
N_ROOT = len(ROOT_COORDINATES)  # the lower trunk's free coordinates: 3 positions, 3 angles
N_REVOLUTES = len(REVOLUTE_NAMES)
N_AXES = 3  # a vector's x, y, z
ROOT = slice(0, N_ROOT)  # q's lower-trunk coordinates
JOINTS = slice(N_ROOT, N_Q)  # q's revolutes (the toes foot's MTPs follow them)
assert N_Q == 21
MTP_NAMES = tuple(mtp_revolute(side).name for side in SIDES)


def coordinates(foot: str) -> tuple[str, ...]:
    """The model's coordinates for a foot model: the paper's 21, then the MTPs of the toes."""
    return COORDINATES + (MTP_NAMES if foot == "toes" else ())


def parents(n_q: int) -> tuple[int, ...]:
    """Each coordinate's parent in the kinematic tree, by index in q (-1: the root's first):
    the lower trunk's six form a chain, the trunk and each leg hang from its last (roll), a
    leg's seven revolutes form a chain, and the toes foot's MTP hangs from its ankle's last.
    Every parent comes before its child."""
    names = coordinates_of(n_q)
    out = list(range(-1, N_ROOT - 1)) + [N_ROOT - 1]  # the root's chain, then the trunk
    for side in SIDES:
        chain = [names.index(r.name) for c in leg_revolutes(side).values() for r in c]
        out += [N_ROOT - 1] + chain[:-1]
    out += [names.index(f"ankle_inversion_{side}") for side in SIDES][:n_q - N_Q]
    return tuple(out)


def coordinates_of(n_q: int) -> tuple[str, ...]:
    """The coordinates of a model with n_q of them (21: paper foot, 23: toes)."""
    names = {len(c): c for c in (coordinates("paper"), coordinates("toes"))}
    return names[n_q]


def index(name: str) -> int:
    """Position of a named coordinate in q."""
    return COORDINATES.index(name)


def euler_zyx_matrix(yaw: float, pitch: float, roll: float) -> np.ndarray:
    """The lower trunk's orientation R = Rz(yaw) Ry(pitch) Rx(roll)."""
    cz, sz, cy, sy, cx, sx = (np.cos(yaw), np.sin(yaw), np.cos(pitch), np.sin(pitch),
                              np.cos(roll), np.sin(roll))
    rz = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
    ry = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
    rx = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    return rz @ ry @ rx
