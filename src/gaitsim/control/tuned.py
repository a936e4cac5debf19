"""The default walks' feedback gains, data: what `gaitsim tune` found for each foot model, in
the shipped data/tuned_walk_heelpad.json (the default foot), data/tuned_walk.json (the paper
foot) and data/tuned_walk_toes.json (the files also say how they were found).  tuned_gains reads
a foot's file when first asked for it (nothing is read at import); read_gains reads these files
and those an earlier `gaitsim tune` wrote, for --gains.  BOUNDS are where the search may take
the gains.

LEVER is how each foot's default walk shares the virtual support between the legs
(SupportingWrench.lever): the heelpad foot by the lever rule (docs/walking.md).  ANKLE_DAMPING is
each foot's damping of the ankles' dorsiflexion actuators (DrivingTorques): the heelpad foot's
is raised, which brings its ground reaction forces closer to the force plates.
walking/gains.py puts the three into a foot's default walk.
"""

from __future__ import annotations

import json
import math
from functools import cache
from importlib import resources
from pathlib import Path

from gaitsim.body.toes import DEFAULT_FOOT
from gaitsim.common.errors import InputError, shown

BOUNDS = {
    "delta": (0.1, 20.0),                        # yaw, the paper's delta [rad/rad]
    "psi_z": (2e3, 2e5), "eta_z": (2e2, 2e4),    # virtual vertical support [N/m], [N s/m]
    "psi_pitch": (2e2, 2e4), "eta_pitch": (20.0, 2e3),  # virtual pitch [N m/rad], [N m s/rad]
    "psi_roll": (2e2, 2e4), "eta_roll": (20.0, 2e3),    # virtual roll
    "delta_y": (0.02, 5.0), "delta_vy": (0.005, 2.0),   # lateral: swing hip [rad/m], [rad s/m]
    "delta_ankle_y": (0.1, 10.0),                       # lateral: stance ankle [rad/m]
    "delta_roll": (0.05, 10.0),                         # roll: stance hip [rad/rad]
    "delta_swing": (0.05, 2.0),                         # swing leg in the world [rad/rad]
}
STABILISER_GAINS = ("delta", "delta_y", "delta_vy", "delta_ankle_y", "delta_roll", "delta_swing")
FORMAT = "gaitsim-tuned-gains/1"  # what `gaitsim tune` writes
FILES = {"paper": "tuned_walk.json", "toes": "tuned_walk_toes.json",
         "heelpad": "tuned_walk_heelpad.json"}  # per foot model
LEVER = {"paper": 0.0, "toes": 0.0, "heelpad": 1.0}  # SupportingWrench.lever, per foot model
ANKLE_DAMPING = {"paper": 30.0, "toes": 30.0, "heelpad": 120.0}  # N m s/rad, per foot model


def centre_gains() -> dict[str, float]:
    """Each gain of BOUNDS at the geometric centre of its bounds: a search's start that no
    walk chose (`gaitsim tune --gains centre`)."""
    return {name: math.sqrt(low * high) for name, (low, high) in BOUNDS.items()}


def read_gains(path: str | Path) -> tuple[dict[str, float], str | None]:
    """A tuned-gains file of `gaitsim tune`: every gain of BOUNDS, a finite number within its
    bounds, and the foot model it was tuned for (None if the file does not say)."""
    path = path if hasattr(path, "read_text") else Path(path)  # a package resource, or a path
    try:
        doc = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, ValueError, RecursionError) as err:
        raise InputError(f"cannot be read as a tuned-gains JSON file: {err}", file=path) from None
    if not (isinstance(doc, dict) and str(doc.get("format", "")).startswith(FORMAT)):
        raise InputError(f"is not a tuned-gains file (format {FORMAT!r}, as `gaitsim tune` "
                         "writes)", file=path, where="format")
    gains = doc.get("gains")
    if not isinstance(gains, dict) or set(gains) != set(BOUNDS):
        names = sorted(gains) if isinstance(gains, dict) else []
        raise InputError(f"must give each of {', '.join(BOUNDS)}; missing "
                         f"{sorted(set(BOUNDS) - set(names))}, unknown "
                         f"{sorted(set(names) - set(BOUNDS))}", file=path, where="gains")
    for name, value in gains.items():
        low, high = BOUNDS[name]
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not (
                math.isfinite(value) and low <= value <= high):
            raise InputError(f"must be a number from {low:g} to {high:g}, got {shown(value)}",
                             file=path, where=f"gains.{name}")
    foot = doc.get("foot")
    return {name: float(gains[name]) for name in BOUNDS}, foot if isinstance(foot, str) else None


@cache
def _shipped(foot: str) -> dict[str, float]:
    return read_gains(resources.files("gaitsim") / "data" / FILES[foot])[0]


def tuned_gains(foot: str = DEFAULT_FOOT) -> dict[str, float]:
    """The shipped tuned gains of a foot model (body/toes.py), read once when first asked for."""
    if foot not in FILES:
        raise KeyError(f"no tuned gains for the foot model {foot!r}; there are {sorted(FILES)}")
    return dict(_shipped(foot))
