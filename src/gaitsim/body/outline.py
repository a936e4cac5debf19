"""Where each massive segment's frustum lies in its own frame: the axis' start, direction and
length, the diameters at its ends and its mass properties.  The .bioMod (biomod.py), the
OpenSim export and the drawings of the body (viz/) are made from it; the MJCF export is built
apart, as the independent check of the .bioMod.  The foot frustum lies along x from the heel,
its axis d1/2 above the sole; the others along z from their proximal joint."""

from __future__ import annotations

from dataclasses import dataclass

from gaitsim.body.frustum import FrustumMass
from gaitsim.body.skeleton import SIDES
from gaitsim.body.subject import Subject
from gaitsim.body.toes import foot_parts

UP, DOWN, FORWARD = (0.0, 0.0, 1.0), (0.0, 0.0, -1.0), (1.0, 0.0, 0.0)


@dataclass(frozen=True)
class Frustum:
    """A segment's frustum: the biorbd segment it moves with (and its side, "r", "l" or None),
    the axis from ``start`` [m] along the unit ``axis`` for ``length`` [m], with diameters d1 at
    the start and d2 at the end [m], and its mass properties.  Positions are in the segment's
    frame, less ``origin`` where they are given in its parent's (the toes: in the foot's)."""

    segment: str
    side: str | None
    start: tuple[float, float, float]
    axis: tuple[float, float, float]
    length: float
    d1: float
    d2: float
    mass: FrustumMass
    origin: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def along(self, distance: float) -> tuple[float, float, float]:
        """The point ``distance`` [m] along the axis, in the segment's frame."""
        return tuple(s + a * distance - o for s, a, o in zip(self.start, self.axis, self.origin))

    @property
    def ends(self) -> tuple[tuple, tuple]:
        """The axis' two ends in the segment's frame [m]."""
        return self.along(0.0), self.along(self.length)

    def inertial(self) -> tuple[float, tuple, tuple]:
        """Mass [kg], centre of mass [m] and central inertias about the frame's axes [kg m^2]
        (the axial moment about the axis the frustum lies along)."""
        mp = self.mass
        com = self.along(mp.com)
        along_x = self.axis == FORWARD
        inertia = ((mp.axial, mp.transverse, mp.transverse) if along_x
                   else (mp.transverse, mp.transverse, mp.axial))
        return mp.mass, com, inertia


def _segment(subject: Subject, name: str, body: str, side, axis) -> Frustum:
    s = subject.segments[name]
    return Frustum(body, side, (0.0, 0.0, 0.0), axis, s.length, s.proximal_diameter,
                   s.distal_diameter, s.mass_properties())


def _feet(subject: Subject, side: str) -> list[Frustum]:
    """The foot's frustum, or with the toes foot its rear part and the toes (in the toes' frame
    at the MTP axis)."""
    foot = subject.segments["foot"]
    x0, z = -subject.heel_to_ankle, -subject.ankle_height + foot.proximal_diameter / 2
    if subject.foot_model != "toes":
        return [Frustum(f"foot_{side}", side, (x0, 0.0, z), FORWARD, foot.length,
                        foot.proximal_diameter, foot.distal_diameter, foot.mass_properties())]
    parts = foot_parts(subject)
    cut = parts.toes_start - x0
    return [Frustum(f"foot_{side}", side, (x0, 0.0, z), FORWARD, cut, foot.proximal_diameter,
                    parts.cut_diameter, parts.rear),
            Frustum(f"toes_{side}", side, (parts.toes_start, 0.0, z), FORWARD, foot.length - cut,
                    parts.cut_diameter, foot.distal_diameter, parts.toes, parts.mtp)]


def outline(subject: Subject) -> list[Frustum]:
    """The frusta of the trunk, the legs and the feet (with toes: rear foot and toes)."""
    out = [_segment(subject, name, name, None, UP) for name in ("lower_trunk", "upper_trunk")]
    for side in SIDES:
        out += [_segment(subject, name, f"{name}_{side}", side, DOWN)
                for name in ("thigh", "shank")]
        out += _feet(subject, side)
    return out
