"""Parameters for another body (walking/scaling.py): dynamic similarity, checked by hand, on a
pendulum and on the contact's static penetration."""

import math

import numpy as np
import pytest

from gaitsim.body.subject import load_subject, scale_subject
from gaitsim.dynamics import Model
from gaitsim.walking import default_walk_parameters, static_penetration
from gaitsim.walking.scaling import exponents, for_body


def _gains(params):
    driving = [(g.kappa, g.nu) for g in params.driving.gains.values()]
    support = [(c.psi, c.eta) for c in params.support.components.values()]
    return np.array(driving + support)


def test_the_reference_keeps_its_gains():
    params = default_walk_parameters()
    assert for_body(params, load_subject()) == params


@pytest.mark.parametrize("height, mass", [(1.55, 50.0), (1.95, 95.0)])
def test_gains_scale_with_mass_and_height(height, mass):
    reference = load_subject()
    subject = scale_subject(reference, height, mass)
    params = default_walk_parameters()
    scaled = for_body(params, subject)
    m = subject.segment_mass / reference.segment_mass
    length = height / reference.height
    ratio = _gains(scaled) / _gains(params)
    n = len(params.driving.gains)
    np.testing.assert_allclose(ratio[:n], [[m * length, m * length ** 1.5]] * n, rtol=1e-12)
    np.testing.assert_allclose(ratio[n:n + 3], [[m / length, m / length ** 0.5]] * 3, rtol=1e-12)
    np.testing.assert_allclose(ratio[n + 3:], [[m * length, m * length ** 1.5]] * 3, rtol=1e-12)
    c, c0 = scaled.contact, params.contact
    assert (c.k / c0.k, c.cmax / c0.cmax, c.h / c0.h) == pytest.approx(
        (m / length, m / length ** 0.5, length), rel=1e-12)
    assert (c.mu, c.lambda_) == pytest.approx((c0.mu, c0.lambda_ * length ** 0.5), rel=1e-12)
    st, st0 = scaled.stabilisers, params.stabilisers
    assert st.delta == st0.delta and st.delta_roll == st0.delta_roll
    assert (st.delta_y, st.delta_vy, st.half_step_width) == pytest.approx(
        (st0.delta_y / length, st0.delta_vy / length ** 0.5, st0.half_step_width * length),
        rel=1e-12)
    assert (scaled.mtp.stiffness, scaled.mtp.damping) == pytest.approx(
        (params.mtp.stiffness * m * length, params.mtp.damping * m * length ** 1.5), rel=1e-12)


@pytest.mark.parametrize("unit, expected", [
    ("N/m", (1, -1)), ("N s/m", (1, -0.5)), ("N m/rad", (1, 1)), ("N m s/rad", (1, 1.5)),
    ("m", (0, 1)), ("m/s", (0, 0.5)), ("rad/m", (0, -1)), ("rad s/m", (0, -0.5)),
    ("rad/rad", (0, 0)), ("rad s/rad", (0, 0.5)), ("1", (0, 0))])
def test_each_unit_scales_as_mass_and_length_say(unit, expected):
    """m^a L^b with a time going as sqrt(L / g): the exponents by hand."""
    assert exponents(unit) == expected


@pytest.mark.parametrize("height, mass", [(1.50, 45.0), (1.95, 110.0)])
def test_the_feet_sink_in_proportion_to_the_body(height, mass):
    """With the contact law scaled, the static penetration under body weight over the body's
    height is the reference's (the paper's k: 9.4 mm for 72 kg)."""
    reference = load_subject()
    subject = scale_subject(reference, height, mass)
    k = for_body(default_walk_parameters(), subject).contact.k
    k0 = default_walk_parameters().contact.k
    ratio = static_penetration(Model(subject), k) / height
    assert ratio == pytest.approx(static_penetration(Model(reference), k0) / 1.75, rel=1e-12)


def test_a_held_pendulum_keeps_its_frequency_and_damping_ratio():
    """A segment of mass m and length L hanging from a joint with the driving law: its
    natural frequency over sqrt(g / L) and its damping ratio are the same for both bodies."""
    reference = load_subject()
    subject = scale_subject(reference, 1.55, 50.0)
    joint = "knee_flexion_r"

    def loop(body):
        gains = for_body(default_walk_parameters(), body).driving.gains[joint]
        m, length = body.segment_mass, body.height  # any mass and length that scale alike
        inertia = m * length ** 2
        omega = math.sqrt((gains.kappa + m * 9.81 * length) / inertia)
        return omega / math.sqrt(9.81 / length), gains.nu / (2 * math.sqrt(
            (gains.kappa + m * 9.81 * length) * inertia))

    assert loop(subject) == pytest.approx(loop(reference), rel=1e-12)
