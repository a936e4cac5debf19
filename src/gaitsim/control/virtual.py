"""The virtual support: the supporting wrench produced by the legs in support, not from outside.

The paper switched supporting components off one by one and moved their job into joint torques
of the legs.  This does it for any component at once, in the manner of virtual model control
(Pratt et al. 2001): the supporting law S = psi (zeta0 - zeta) + eta (dzeta0 - dzeta) gives a
wrench W = (F, M) wanted on the lower trunk; a leg in support produces it by the joint torques

    tau = J_trunk(P)^T W - J_foot(P)^T W,

the generalized forces of W on the lower trunk and of -W on the foot, both at the hip-centre
midpoint P.  Their root components cancel exactly (the pair is internal to the body), so only
leg joint torques remain, and with the foot on the ground they push the trunk with W.  In double
support the legs share W in proportion to their support weights.  What the foot cannot transmit
(friction, centre of pressure beyond the sole) it cannot: the law is physical, not an external
hand.  The torques conjugate to yaw, pitch and roll become the Cartesian moment M = E^-T tau_e,
with omega = E d(yaw, pitch, roll)/dt.
"""

from __future__ import annotations

import casadi as ca


def euler_rate_axes(yaw, pitch):
    """Columns a, b, c of E, omega (world) = E d(yaw, pitch, roll)/dt, R = Rz Ry Rx."""
    cz, sz, cy, sy = ca.cos(yaw), ca.sin(yaw), ca.cos(pitch), ca.sin(pitch)
    return ca.vertcat(0, 0, 1), ca.vertcat(-sz, cz, 0), ca.vertcat(cz * cy, sz * cy, -sy)


def cartesian_moment(yaw, pitch, tau_euler):
    """The moment M [N m] whose generalized forces on (yaw, pitch, roll) are tau_euler:
    M = E^-T tau_e, written with cross products (no linear solver, so it expands to SX)."""
    a, b, c = euler_rate_axes(yaw, pitch)
    det = ca.dot(a, ca.cross(b, c))  # = cos(pitch)
    return (ca.cross(b, c) * tau_euler[0] + ca.cross(c, a) * tau_euler[1]
            + ca.cross(a, b) * tau_euler[2]) / det


def leg_shares(weights, floor: float = 1e-3):
    """Fractions of the wrench each leg produces: in proportion to the support weights."""
    total = weights[0] + weights[1] + floor
    return weights[0] / total, weights[1] / total
