"""A subject's standing height estimated from a walking trial's kinematics alone.

In the foot-flat part of each stance the ankle centre is ANKLE_HEIGHT above the ground, so the
hip-centre height then fixes the scale of the generic leg that reads the joint angles
(patterns/overground.leg_scale).  The subject's hip-to-ankle length is that scale times the
generic thigh and shank; the height is the one at which the reference body's thigh and shank,
scaled in proportion to height as scale_subject does, have that length.  On subject01, whose
height is known (1.803 m), the estimate is 1.864 m (+3.4 %).
"""

from __future__ import annotations

from gaitsim.body.subject import Subject, load_subject
from gaitsim.patterns.events import Events
from gaitsim.patterns.legs import SHANK_LENGTH, THIGH_LENGTH
from gaitsim.patterns.opensim import Kinematics
from gaitsim.patterns.overground import ANKLE_HEIGHT, ankle_offsets, foot_flat_phases, leg_scale

HOW = (f"estimated from the trial: the hip-centre height in foot-flat, the ankle "
       f"{ANKLE_HEIGHT:g} m above the ground, the leg in the reference body's proportions")


def estimate_height(kin: Kinematics, events: Events,
                    reference: Subject | None = None) -> dict | None:
    """{"height_m", "leg_scale", "how"}: the standing height [m] the trial's legs imply; None
    without a complete stance in the motion."""
    phases = foot_flat_phases(kin, events)
    if not phases:
        return None
    reference = load_subject() if reference is None else reference
    legs = reference.segments["thigh"].length + reference.segments["shank"].length
    scale = leg_scale(kin, phases, ankle_offsets(kin))
    height = scale * (THIGH_LENGTH + SHANK_LENGTH) * reference.height / legs
    return {"height_m": float(height), "leg_scale": scale, "how": HOW}
