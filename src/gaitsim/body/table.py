"""The paper's Table 1 (geometry and mass properties) for any subject."""

from __future__ import annotations

from gaitsim.body.subject import SEGMENTS, Subject

LABELS = {"upper_trunk": "Upper trunk", "lower_trunk": "Lower trunk", "thigh": "Thigh",
          "shank": "Shank", "foot": "Foot"}


def table1(subject: Subject) -> str:
    """Table 1 as text: frustum dimensions, density, mass and central moments of inertia."""
    props = {n: subject.segments[n].mass_properties() for n in SEGMENTS}
    rows = [
        ("Frustum length [m]", lambda n: f"{subject.segments[n].length:.4g}"),
        ("Bigger diameter [m]", lambda n: f"{max(_d(subject, n)):.4g}"),
        ("Smaller diameter [m]", lambda n: f"{min(_d(subject, n)):.4g}"),
        ("Density [kg/m^3]", lambda n: f"{subject.segments[n].density:.4g}"),
        ("Mass [kg]", lambda n: f"{props[n].mass:.3f}"),
        ("Izz (axial) [kg m^2]", lambda n: f"{props[n].axial:.3e}"),
        ("Ixx = Iyy [kg m^2]", lambda n: f"{props[n].transverse:.3e}"),
    ]
    lines = [f"Subject: {subject.name}",
             f"Height [m] {subject.height:g}   Body mass [kg] {subject.mass:g} "
             f"(segments {subject.segment_mass:.2f})   Distance between hips [m] "
             f"{subject.hip_distance:g}",
             f"{'':24}" + "".join(f"{LABELS[n]:>13}" for n in SEGMENTS)]
    lines += [f"{label:24}" + "".join(f"{fmt(n):>13}" for n in SEGMENTS) for label, fmt in rows]
    return "\n".join(lines)


def _d(subject: Subject, name: str) -> tuple[float, float]:
    s = subject.segments[name]
    return s.proximal_diameter, s.distal_diameter
