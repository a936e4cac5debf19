"""The reference body's parameters for another body, by dynamic similarity.

The default gains and the paper's contact law belong to the reference subject, the paper's
average male.  A body of mass m and height L (the reference's m0 and L0) walks like a copy of
the reference at its own scale, with the same closed-loop frequencies in proportion to
sqrt(g / L), the same damping ratios and the same penetration in proportion to its size, when
every dimensional parameter of the control, the contact law and the toes' MTP spring scales as
its unit does with mass m / m0 and length L / L0, gravity fixed (so a time as sqrt(L / g)):

    N/m    (psi of x, y, z; contact k)             m / L
    N s/m  (eta of x, y, z; contact cmax)          m / sqrt(L)
    N m/rad   (kappa; psi of yaw, pitch, roll; MTP stiffness)     m L
    N m s/rad (nu; eta of yaw, pitch, roll; MTP damping)          m L^1.5
    m      (contact h, half_step_width)            L
    m/s    (lambda, eps)                           sqrt(L)
    rad/m, rad s/m  (stabilisers of position, speed)   1 / L, 1 / sqrt(L)
    rad/rad, 1      (angle gains, mu)                  unchanged

(a segment's moment of inertia goes as m L^2, so kappa / I goes as g / L, and nu / sqrt(kappa I)
stays; a contact point's static penetration m g / k goes as L).  The reference itself keeps
every value to the bit (each factor is exactly 1).
"""

from __future__ import annotations

from dataclasses import fields, is_dataclass, replace

from gaitsim.body.subject import Subject, load_subject
from gaitsim.dynamics import ModelParameters

# each base unit's exponents of (mass, length) with g fixed: N = kg m/s^2 goes as m
_BASE = {"N": (1.0, 0.0), "m": (0.0, 1.0), "s": (0.0, 0.5), "rad": (0.0, 0.0), "1": (0.0, 0.0)}


def exponents(unit: str) -> tuple[float, float]:
    """(a, b) such that a quantity of this unit scales as m^a L^b ("N m s/rad": (1, 1.5))."""
    numerator, _, denominator = unit.partition("/")
    a = b = 0.0
    for sign, part in ((1.0, numerator), (-1.0, denominator)):
        for base in part.split():
            a, b = a + sign * _BASE[base][0], b + sign * _BASE[base][1]
    return a, b


def factor(unit: str, mass: float, length: float) -> float:
    """The factor of a quantity of this unit for mass and length ratios."""
    a, b = exponents(unit)
    return mass ** a * length ** b


def scaled(group, mass: float, length: float):
    """A parameter group (a frozen dataclass of param fields, or a dict of them, nested) with
    every value that has a unit scaled by its factor."""
    if isinstance(group, dict):
        return {name: scaled(value, mass, length) for name, value in group.items()}
    if not is_dataclass(group):
        return group
    changes = {}
    for f in fields(group):
        value = getattr(group, f.name)
        if "unit" in f.metadata:
            changes[f.name] = value * factor(f.metadata["unit"], mass, length)
        elif isinstance(value, dict) or is_dataclass(value):
            changes[f.name] = scaled(value, mass, length)
    return replace(group, **changes)


def ratios(subject: Subject, reference: Subject) -> tuple[float, float]:
    """(mass, length) of subject over reference's: the segments' mass, the standing height."""
    return subject.segment_mass / reference.segment_mass, subject.height / reference.height


def for_body(params: ModelParameters, subject: Subject,
             reference: Subject | None = None) -> ModelParameters:
    """params, given for the reference subject (default: the shipped average male), scaled
    to subject: the driving torques, the supporting wrench, the stabilisers, the contact law
    and the MTP joints."""
    mass, length = ratios(subject, load_subject() if reference is None else reference)
    return replace(params, **{name: scaled(getattr(params, name), mass, length)
                              for name in ("driving", "support", "stabilisers", "contact",
                                           "mtp")})
