"""The default walk's gains: what `gaitsim tune` found (data/tuned_walk.json), within the
bounds it searches."""

from __future__ import annotations

import json
from pathlib import Path

from gaitsim.control.stabilisers import Stabilisers
from gaitsim.control.support import ForceGains, SupportingWrench, TorqueGains
from gaitsim.dynamics import ModelParameters

# Gains of the default walk that `gaitsim tune` searches, within these bounds (low, high).  Their
# values are the shipped search's result, data/tuned_walk.json, and nowhere else.
TUNABLE = {
    "delta": (0.1, 20.0),                        # yaw, the paper's delta [rad/rad]
    "psi_z": (2e3, 2e5), "eta_z": (2e2, 2e4),    # virtual vertical support [N/m], [N s/m]
    "psi_pitch": (2e2, 2e4), "eta_pitch": (20.0, 2e3),  # virtual pitch support [N m/rad], ...
    "psi_roll": (2e2, 2e4), "eta_roll": (20.0, 2e3),    # virtual roll support
    "delta_y": (0.02, 5.0), "delta_vy": (0.005, 2.0),   # lateral: swing hip [rad/m], [rad s/m]
    "delta_ankle_y": (0.1, 10.0),                       # lateral: stance ankle [rad/m]
    "delta_roll": (0.05, 10.0),                         # roll: stance hip [rad/rad]
    "delta_swing": (0.05, 2.0),                         # swing leg in the world [rad/rad]
}
STABILISER_GAINS = ("delta", "delta_y", "delta_vy", "delta_ankle_y", "delta_roll", "delta_swing")
TUNED = Path(__file__).parents[1] / "data" / "tuned_walk.json"


def tuned_gains() -> dict[str, float]:
    """The default walk's gains: the shipped result of `gaitsim tune` (its file also says how
    it was found)."""
    found = json.loads(TUNED.read_text(encoding="utf-8"))["gains"]
    return {name: float(found[name]) for name in TUNABLE}


def walk_parameters(gains: dict[str, float] | None = None) -> ModelParameters:
    """The default walk's structure with its gains, changed by ``gains``: all six supporting
    components off from outside.

    Yaw by the paper's algorithm; vertical position, pitch and roll by the virtual support
    through the legs in support; lateral balance by the swing hip (the trunk's offset from the
    stance foot and its lateral speed), the stance ankle and the stance hip (roll), with the
    swing leg kept in the world frame; forward position left to the pattern (the walk keeps its
    speed within a few per cent).  docs/walking.md has the equations.
    """
    g = tuned_gains() | (gains or {})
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
    return walk_parameters()

