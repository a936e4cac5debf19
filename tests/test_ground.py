"""Where a fitted pattern puts the feet against the ground (walking/ground.py)."""

import numpy as np
import pytest

import gaitsim
from gaitsim.analysis.gait import format_ground
from gaitsim.analysis.harmonics import plates_step_harmonics
from gaitsim.analysis.validation import DEFAULT_PLATES
from gaitsim.common.physics import GRAVITY
from gaitsim.body.subject import CONTACT_POINTS
from gaitsim.walking.footprints import contact_heights, heights_along
from gaitsim.patterns.pattern import GaitPattern
from gaitsim.walking.ground import (EDGE, ground_report, implied_force_harmonics,
                                    measured_stance)
from gaitsim.walking.start import static_penetration


def test_the_measured_stance_of_subject01_by_hand():
    """README events: right heel strikes 0.618, 1.853, 3.078 s, toe-offs 1.410, 2.635, 3.842 s;
    stride 1.2233 s: stances 0.792, 0.782, 0.764 s, 63.7 % of the stride."""
    events = gaitsim.default_pattern().provenance["events"]
    spans = [1.4099968694 - 0.6183319605, 2.6349941496 - 1.8533292185,
             3.8416581372 - 3.0783264987]
    assert measured_stance(events, 1.2233306172) == pytest.approx(np.mean(spans) / 1.2233306172,
                                                                  rel=1e-12)
    assert measured_stance({}, 1.2) is None


def test_the_report_of_the_default_pattern_on_the_default_body(compiled):
    walk = gaitsim.Walk()
    g = walk.pattern.provenance["ground"]
    q = walk.pattern.value(np.linspace(0.0, walk.pattern.period, 400, endpoint=False))
    depth = -heights_along(contact_heights(walk.model), q)[:, :5]
    assert g["deepest_mm"]["toe"] == pytest.approx(1000 * depth[:, 4].max(), rel=1e-12)
    assert g["stance_percent"] == pytest.approx(100 * (depth > 0).any(axis=1).mean())
    # the fit lowers the body so that the lowest point has the static penetration on average
    # over its 200 samples of a stride
    q200 = walk.pattern.value(np.linspace(0.0, walk.pattern.period, 200, endpoint=False))
    lowest = -heights_along(contact_heights(walk.model), q200).min(axis=1)
    assert lowest.mean() == pytest.approx(static_penetration(walk.model, 1.5e4), rel=1e-6)
    assert g["static_mm"] == pytest.approx(1000 * static_penetration(walk.model, 1.5e4))
    assert g["measured_stance_percent"] == pytest.approx(63.7, abs=0.1)
    assert g["stance_percent"] < g["measured_stance_percent"]  # our rigid foot lifts early
    assert g["at_measured_toe_off_mm"]["toe"] < 0.0
    # at the measured heel strike (t = 0) the heel is still above the ground: the simulated
    # strike comes later (docs/walking.md)
    assert g["at_measured_heel_strike_mm"] == pytest.approx(
        dict(zip(CONTACT_POINTS, depth[0] * 1000)), rel=1e-12)
    assert max(g["at_measured_heel_strike_mm"][p] for p in ("heel_medial", "heel_lateral")) < 0.0
    above = -1000 * depth[0, :2].max()
    assert f"at the measured heel strike the heel is {above:.1f} mm above the ground" in \
        format_ground(g)


def test_the_swing_clearance_is_the_swing_foots_lowest_point(compiled):
    """The clearance is the right foot's lowest point at its lowest between EDGE after the
    measured toe-off and EDGE before the next strike; lowering the whole pattern by 5 mm lowers
    it by 5 mm at the same instant, and a pattern without gait events has none."""
    walk = gaitsim.Walk()
    pattern, heights = walk.pattern, contact_heights(walk.model)
    g = pattern.provenance["ground"]
    share = np.linspace(0.0, 1.0, 400, endpoint=False)
    lowest = heights_along(heights, pattern.value(share * pattern.period))[:, :5].min(axis=1)
    stance = g["measured_stance_percent"] / 100
    swing = (share > stance + EDGE) & (share < 1.0 - EDGE)
    assert g["swing_clearance_mm"] == pytest.approx(1000 * lowest[swing].min(), rel=1e-12)
    assert g["swing_clearance_percent"] == pytest.approx(100 * share[swing][
        np.argmin(lowest[swing])])
    assert 0.0 < g["swing_clearance_mm"] < 1000 * lowest[swing].max()
    lowered = pattern.coefficients.copy()
    lowered[2, 0] -= 0.005  # lower_trunk_tz
    report = ground_report(GaitPattern(pattern.period, lowered, pattern.provenance,
                                       pattern.residuals), walk.model, heights, 0.01)
    assert report.swing_clearance_mm == pytest.approx(g["swing_clearance_mm"] - 5.0, abs=1e-9)
    assert report.swing_clearance_percent == g["swing_clearance_percent"]
    bare = ground_report(GaitPattern(pattern.period, pattern.coefficients, {},
                                     pattern.residuals), walk.model, heights, 0.01)
    assert bare.swing_clearance_mm is None and bare.swing_clearance_percent is None
    assert (f"in swing the foot passes {g['swing_clearance_mm']:.1f} mm above the ground at "
            f"{g['swing_clearance_percent']:.0f} % of the stride") in format_ground(g)


def test_the_force_a_rigid_bounce_needs_is_its_acceleration(compiled):
    """Every joint still and the trunk bouncing as z = z0 + A cos(2 w t) + B sin(4 w t), w the
    stride's angular frequency: the whole body moves rigidly, so the ground must give
    1 + z''/g body weights, step harmonics A (2 w)^2 / g and B (4 w)^2 / g and nothing else."""
    walk = gaitsim.Walk()
    period, n = 1.1, 4
    coefficients = np.zeros((21, 2 + 2 * n))
    tz = 2
    coefficients[tz, 0], coefficients[tz, 1 + 2], coefficients[tz, 2 + n + 3] = 0.95, 0.01, 0.002
    coefficients[0, 1] = 1.2  # walking forward at 1.2 m/s does not change the vertical force
    bounce = gaitsim.GaitPattern(period, coefficients)
    w = 2 * np.pi / period
    expected = [0.01 * (2 * w) ** 2 / GRAVITY, 0.002 * (4 * w) ** 2 / GRAVITY, 0.0, 0.0]
    np.testing.assert_allclose(implied_force_harmonics(bounce, walk.model), expected,
                               rtol=1e-9, atol=1e-12)


def test_the_default_pattern_needs_the_plates_vault_and_more_of_the_higher_harmonics(compiled):
    """subject01's motion on the default body against subject01's own plates (docs/walking.md):
    at the step frequency within 5 %, at twice it several times the plates'."""
    implied = gaitsim.Walk().pattern.provenance["ground"]["implied_force_harmonics_bw"]
    plates = plates_step_harmonics(gaitsim.read_force_plates(DEFAULT_PLATES))
    assert implied[0] == pytest.approx(plates[0], rel=0.05)
    assert implied[1] > 3 * plates[1]
    assert "its motion needs both feet's vertical force by harmonic of the step frequency " \
        f"{implied[0]:.3f}" in format_ground(gaitsim.Walk().pattern.provenance["ground"])
