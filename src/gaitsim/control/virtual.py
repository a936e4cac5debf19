"""The virtual support: the supporting wrench produced by the legs in support, not from outside.

The paper switched supporting components off one by one and moved their job into joint torques
of the legs.  This does it for any component at once, in the manner of virtual model control
(Pratt et al. 2001): the supporting law S = psi (zeta0 - zeta) + eta (dzeta0 - dzeta) gives a
wrench W = (F, M) wanted on the lower trunk; a leg in support produces it by the joint torques

    tau = J_trunk(P)^T W - J_foot(P)^T W,

the generalized forces of W on the lower trunk and of -W on the foot, both at the hip-centre
midpoint P.  Their root components cancel exactly (the pair is internal to the body), so only
leg joint torques remain, and with the foot on the ground they push the trunk with W.  In double
support the legs share W in proportion to their support weights, each weight times, with the
lever rule on (SupportingWrench.lever), the other foot's distance from the trunk: the share a
beam on two supports gives the support nearer its load.  What the foot cannot transmit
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


def lever_position(trunk_xy, right_xy, left_xy, least: float = 0.05):
    """Where the trunk stands between the feet, in the horizontal plane: its projection on the
    line from the right foot's centre (0) to the left's (1), kept within [least, 1 - least]."""
    d = left_xy - right_xy
    s = ca.dot(trunk_xy - right_xy, d) / (ca.dot(d, d) + 1e-6)
    return ca.fmin(1.0 - least, ca.fmax(least, s))


def leg_shares(weights, s, lever, floor: float = 1e-3):
    """Fractions of the wrench each leg produces: in proportion to the support weights, each
    times 1 + lever (1 - 2 s) for the right leg and 1 + lever (2 s - 1) for the left, s the
    lever_position (lever 0: the weights alone; 1: the lever rule, 2 (1 - s) and 2 s)."""
    right = weights[0] * (1.0 + lever * (1.0 - 2.0 * s))
    left = weights[1] * (1.0 + lever * (2.0 * s - 1.0))
    total = right + left + floor
    return right / total, left / total
