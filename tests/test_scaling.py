"""Gains for another body (walking/scaling.py): dynamic similarity, checked on a pendulum."""

import math

import numpy as np
import pytest

from gaitsim.body.subject import load_subject, scale_subject
from gaitsim.walking.scaling import for_body
from gaitsim.walking import default_walk_parameters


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
    assert scaled.stabilisers == params.stabilisers and scaled.contact == params.contact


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
