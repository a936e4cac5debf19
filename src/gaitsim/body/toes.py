"""The foot models: the paper's rigid foot, a foot that rolls over its toes, and the paper's
foot with padded points and sole patches, the default (it validates better against force
plates and walks more patterns: docs/model.md).

``paper``: the foot is one rigid frustum carrying all five force points (section 2.3).

``toes``: the same frustum cut at the metatarsophalangeal (MTP) joint into a rear foot and the
toes, joined by a revolute about the foot's transverse axis.  The axis lies on the sole under
the metatarsal heads (at the mean x of the first and fifth metatarsal points), so that the rear
foot rolls about the ground line where those points touch.  The heel and metatarsal points stay
on the rear foot; the toe point moves to the toes.  Both parts are pieces of the one frustum, so
the foot's mass, centre of mass and Table 1 figures are unchanged.  The MTP angle is not driven
by the pattern (the measured trials lock it at 0): a passive spring-damper (control/toes.py)
holds it, and its motion comes from the dynamics.

``heelpad``: the paper's rigid foot and five points, each under a pad: its heel, metatarsal and
toe points follow the paper's law with k, cmax and h of their own (contact.HeelPad, BallPad,
ToePad).  The paper's rigid heel takes the weight within 15 ms of touching down, where the force
plates show a smooth rise; the paper's toe, rising fast at push-off, lets its load go at once
while still deep, where the plates show the trailing foot unloading over the double support
(docs/walking.md).  Its points are patches of sole, which resist the foot turning about the
vertical (contact.SolePatches): a rigid foot on its toe point alone resists no turning at all.
"""

from __future__ import annotations

from dataclasses import dataclass

from gaitsim.body.frustum import FrustumMass, frustum_mass

FOOT_MODELS = ("paper", "toes", "heelpad")
DEFAULT_FOOT = "heelpad"
TOE_POINTS = ("toe",)  # carried by the toes in the toes model; under the heelpad foot's toe pad
HEEL_POINTS = ("heel_medial", "heel_lateral")  # the points under the heelpad foot's pad
BALL_POINTS = ("first_metatarsal", "fifth_metatarsal")  # under the heelpad foot's ball pad


@dataclass(frozen=True)
class FootParts:
    """The rear foot and the toes of a subject's foot frustum, in the foot frame (x forward
    from the ankle, z up from the ankle): the MTP axis point [m], each part's mass properties
    and the x where the toes' frustum piece starts [m] (the rear part's starts at the heel)."""

    mtp: tuple[float, float, float]
    rear: FrustumMass
    toes: FrustumMass
    toes_start: float
    cut_diameter: float  # m, the frustum's diameter at the cut


def foot_parts(subject) -> FootParts:
    """Cut the foot frustum at the MTP axis (subject: a body.subject.Subject)."""
    seg = subject.segments["foot"]
    points = subject.contact_points
    x_mtp = 0.5 * (points["first_metatarsal"][0] + points["fifth_metatarsal"][0])
    start = -subject.heel_to_ankle
    cut = x_mtp - start
    if not 0.0 < cut < seg.length:
        raise ValueError(f"the MTP axis (x = {x_mtp:g} m) must lie within the foot frustum")
    d_cut = seg.proximal_diameter + (seg.distal_diameter - seg.proximal_diameter) * cut / seg.length
    rear = frustum_mass(cut, seg.proximal_diameter, d_cut, seg.density)
    toes = frustum_mass(seg.length - cut, d_cut, seg.distal_diameter, seg.density)
    return FootParts((x_mtp, 0.0, -subject.ankle_height), rear, toes, x_mtp, d_cut)


def point_on(subject, point: str, side: str) -> tuple[str, tuple[float, float, float]]:
    """The segment a contact point moves with and its position in that segment's frame [m]
    (the subject's points are the right foot's, y medial; the left foot mirrors them)."""
    x, y, z = subject.contact_points[point]
    y = y if side == "r" else -y
    if subject.foot_model == "toes" and point in TOE_POINTS:
        ox, oy, oz = foot_parts(subject).mtp
        return f"toes_{side}", (x - ox, y - oy, z - oz)
    return f"foot_{side}", (x, y, z)
