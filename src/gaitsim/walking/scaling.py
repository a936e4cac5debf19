"""Control gains for another body, by dynamic similarity.

The default gains belong to the reference subject, the paper's average male.  A body of mass m
and height L (the reference's m0 and L0) keeps the closed loops' natural frequencies in the
same proportion to sqrt(g / L), and their damping ratios, when each gain scales as dimensional
analysis with m, L and g gives:

    rotational stiffness     kappa, psi of yaw, pitch, roll  [N m/rad]    m g L
    rotational damping       nu, eta of yaw, pitch, roll     [N m s/rad]  m L sqrt(g L)
    translational stiffness  psi of x, y, z                  [N/m]        m g / L
    translational damping    eta of x, y, z                  [N s/m]      m sqrt(g / L)

(a segment's moment of inertia goes as m L^2, so kappa / I goes as g / L, and nu / sqrt(kappa I)
stays).  The stabilisers' gains (radians per radian or per metre of the trunk's error) and the
contact law (a property of foot and shoe) are not scaled.
"""

from __future__ import annotations

from dataclasses import replace

from gaitsim.body.subject import Subject, load_subject
from gaitsim.control.driving import DrivingTorques, JointGains
from gaitsim.control.support import COMPONENTS, SupportingWrench
from gaitsim.dynamics import ModelParameters

TRANSLATIONS = COMPONENTS[:3]


def factors(subject: Subject, reference: Subject) -> dict[str, float]:
    """The four scale factors of the module docstring for subject against reference."""
    m = subject.segment_mass / reference.segment_mass
    length = subject.height / reference.height
    return {"rotational_stiffness": m * length, "rotational_damping": m * length ** 1.5,
            "translational_stiffness": m / length, "translational_damping": m / length ** 0.5}


def for_body(params: ModelParameters, subject: Subject,
             reference: Subject | None = None) -> ModelParameters:
    """params with the driving torques' and supporting wrench's gains scaled from the
    reference subject (default: the shipped average male) to subject."""
    reference = load_subject() if reference is None else reference
    f = factors(subject, reference)
    return replace(params, driving=_driving(params.driving, f),
                   support=_support(params.support, f))


def _driving(driving: DrivingTorques, f: dict[str, float]) -> DrivingTorques:
    return replace(driving, gains={
        name: JointGains(kappa=g.kappa * f["rotational_stiffness"],
                         nu=g.nu * f["rotational_damping"])
        for name, g in driving.gains.items()})


def _support(support: SupportingWrench, f: dict[str, float]) -> SupportingWrench:
    scaled = {}
    for name, gains in support.components.items():
        kind = "translational" if name in TRANSLATIONS else "rotational"
        scaled[name] = replace(gains, psi=gains.psi * f[f"{kind}_stiffness"],
                               eta=gains.eta * f[f"{kind}_damping"])
    return SupportingWrench(scaled)
