"""The paper's ground reaction force law against hand-computed values."""

import math

import casadi as ca
import numpy as np
import pytest

from gaitsim.contact import ContactParameters, damping, friction_coefficient, point_force
from gaitsim.common.errors import InputError

P = ContactParameters()
K, CMAX, H, MU, LAM, EPS = P.as_list()


def force(d, v, params=P):
    return np.array(point_force(ca.DM(d), ca.DM(v), *params.as_list())).ravel()


def test_defaults_are_the_papers():
    assert (K, CMAX, H, MU, LAM, EPS) == (1.5e4, 1500.0, 0.01, 0.45, 5e-4, 1e-8)


def test_above_ground_and_touching_give_no_force():
    assert np.all(force([0, 0, 0.01], [1, 0, -1]) == 0)
    assert np.all(force([0, 0, 0.0], [0.3, 0.2, -2.0]) == 0)  # d_z = 0: no force


def test_full_damping_at_p_equal_h():
    """At p = h the ramp 3 - 2 = 1 reaches cmax: Fz = -k dz - cmax vz."""
    assert float(damping(H, CMAX, H)) == pytest.approx(CMAX, rel=1e-15)
    fz = force([0, 0, -H], [0, 0, -0.1])[2]
    assert fz == pytest.approx(1.5e4 * 0.01 + 1500 * 0.1, rel=1e-14)  # 150 + 150 = 300 N


def test_ramped_damping_below_h():
    p, vz = 0.004, -0.2
    c = 1500 * (3 * (0.004 / 0.01) ** 2 - 2 * (0.004 / 0.01) ** 3)  # 1500 * 0.352 = 528 N s/m
    assert c == pytest.approx(528.0)
    assert force([0, 0, -p], [0, 0, vz])[2] == pytest.approx(1.5e4 * p + c * 0.2, rel=1e-14)


def test_beyond_h_damping_is_constant():
    assert float(damping(0.02, CMAX, H)) == CMAX
    assert force([0, 0, -0.02], [0, 0, 0.05])[2] == pytest.approx(300 - 75, rel=1e-14)


def test_normal_force_never_pulls():
    """Leaving the ground fast: -k dz - c vz < 0 is clipped to zero (MAX(0, ...))."""
    assert force([0, 0, -0.002], [0, 0, 1.0])[2] == 0.0


def test_friction_reaches_099_mu_at_0032():
    """The paper: mu' = 0.99 mu at a sliding speed of 0.032 m/s."""
    ratio = float(friction_coefficient(0.032, MU, LAM)) / MU
    assert ratio == pytest.approx(0.99, abs=2e-4)
    assert (2 / math.pi) * math.atan(0.032 / 5e-4) == pytest.approx(ratio, rel=1e-12)


def test_friction_opposes_sliding():
    d, v = [0, 0, -0.005], [0.3, -0.4, 0.0]  # vp = 0.5 m/s
    fx, fy, fz = force(d, v)
    assert fz == pytest.approx(75.0)
    mu_eff = MU * 2 / math.pi * math.atan(0.5 / LAM)
    assert fx == pytest.approx(-mu_eff * 75.0 * 0.3 / (0.5 + EPS), rel=1e-9)
    assert fy == pytest.approx(-mu_eff * 75.0 * -0.4 / (0.5 + EPS), rel=1e-9)


def test_no_sliding_no_friction_and_finite_jacobian():
    d, v = ca.SX.sym("d", 3), ca.SX.sym("v", 3)
    f = point_force(d, v, *P.as_list())
    jac = ca.Function("j", [d, v], [ca.jacobian(f, v)])
    value = force([0, 0, -0.005], [0, 0, 0])
    assert value[0] == 0 and value[1] == 0
    j = np.array(jac([0, 0, -0.005], [0, 0, 0]))
    assert np.all(np.isfinite(j))
    # at rest vp = sqrt(1e-20) = 1e-10 m/s (the derivative guard): dFx/dvx = -mu' Fz / (vp + eps)
    vp = 1e-10
    assert j[0, 0] == pytest.approx(-MU * 2 / math.pi * math.atan(vp / LAM) * 75.0 / (vp + EPS),
                                    rel=1e-9)


def test_slow_sliding_is_a_stiff_viscous_damper():
    """For eps << vp << lambda, Fx ~ -mu Fz (2 / pi) vx / lambda: 4.3e4 N s/m at Fz = 75 N."""
    vx = 1e-5
    fx = force([0, 0, -0.005], [vx, 0, 0])[0]
    assert fx / vx == pytest.approx(-MU * 75.0 * 2 / (math.pi * LAM), rel=2e-3)


@pytest.mark.parametrize("field,value", [("k", -1.0), ("h", 0.0), ("mu", float("nan")),
                                         ("lambda_", 2.0)])
def test_out_of_bounds_parameters_are_named(field, value):
    with pytest.raises(InputError, match=f"contact.{field}"):
        ContactParameters(**{field: value})
