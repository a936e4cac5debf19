"""Where a pattern puts the feet: the contact points' heights over a stride, and which foot is
down.  Shared by fitting the pattern to the model (fitting.py) and balancing it (balance.py).
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from gaitsim.body.subject import CONTACT_POINTS, N_POINTS
from gaitsim.dynamics import Model

HALF = N_POINTS // 2  # the right foot's points come first, then the left's


def contact_heights(model: Model) -> ca.Function:
    """A function of a pattern's pose q (21) -> heights (10,) of the contact points [m]; map it
    for many poses.

    The toes foot's toes bend on their spring to lie on the ground when the pattern lifts the
    heel: a toe point below the MTP axis (the metatarsal points' midpoint, body/toes.py) is
    taken at the axis' height, where the toes would lie flat.
    """
    toes = model.subject.foot_model == "toes"

    def heights(q):
        z = [m.to_mx()[2] for m in model.biorbd.markers(q)][:N_POINTS]
        if toes:
            for foot in (0, HALF):
                first, fifth, toe = (foot + CONTACT_POINTS.index(n) for n in
                                     ("first_metatarsal", "fifth_metatarsal", "toe"))
                z[toe] = ca.fmax(z[toe], 0.5 * (z[first] + z[fifth]))
        return ca.vertcat(*z)
    return model.pose_function("heights", heights)


def contact_forward(model: Model) -> ca.Function:
    """A function of a pattern's pose q (21) -> the contact points' forward positions x (10,)
    [m]; map it for many poses."""
    return model.pose_function("forward", lambda q: ca.vertcat(
        *[m.to_mx()[0] for m in model.biorbd.markers(q)[:N_POINTS]]))


def heights_along(heights: ca.Function, q: np.ndarray) -> np.ndarray:
    """Heights (n, 10) for poses q (n, 21), in one mapped call."""
    return np.array(heights.map(len(q))(q.T)).T


def feet_down(z: np.ndarray, tolerance: float) -> tuple[np.ndarray, np.ndarray]:
    """Per sample, whether the right and the left foot's lowest point is within ``tolerance``
    [m] of its lowest over the samples (z: heights (n, 10))."""
    right, left = z[:, :HALF].min(axis=1), z[:, HALF:].min(axis=1)
    return right < right.min() + tolerance, left < left.min() + tolerance
