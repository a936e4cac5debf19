"""The default walk over 20 s: it does not fall, keeps speed, heading and line, and is regular;
it still walks with each contact constant 20 % off (the paper's claim of insensitivity), on
scaled bodies, replayed faster and slower and after pushes.  The default foot is the heelpad
foot (docs/model.md); the paper's foot (`foot="paper"`) is tested beside it.

The default walk has all six supporting components off: nothing acts on the body from outside
but gravity and the ground (docs/walking.md).
"""

import dataclasses

import numpy as np
import pytest

import gaitsim
from gaitsim.analysis.validation import DEFAULT_PLATES, against_plates
from gaitsim.common.physics import GRAVITY
from gaitsim.control.push import stride_push
from gaitsim.patterns.forceplates import read_force_plates
from gaitsim.patterns.trial import fit_trial

pytestmark = pytest.mark.acceptance
DURATION = 20.0


def _walk(walk: gaitsim.Walk):
    result = walk.run(DURATION)
    return result, result.summary()


def _against_plates(walk, result) -> dict:
    """Vertical GRF of the walk's stances from 2.5 s on against subject01's force plates."""
    return against_plates(result.t, {f: result.grf[:, i, :] for i, f in enumerate("rl")},
                          read_force_plates(DEFAULT_PLATES), walk.weight, 72.6 * GRAVITY, 2.5)


def _straight(result, s) -> None:
    """Issue 4's acceptance of a 20 s walk without support."""
    assert result.status == "complete", result.message
    assert abs(s["mean_speed_m_per_s"] / s["pattern_speed_m_per_s"] - 1) < 0.10
    assert abs(s["heading_drift_deg"]) < 10.0
    assert abs(s["lateral_drift_m"]) < 0.5
    assert s["stride_time_cv_after_two"] < 0.03
    assert s["strides"] >= 15
    assert np.all(result.supporting_wrench == 0.0)


@pytest.fixture(scope="module")
def nominal(compiled):
    return gaitsim.Walk()


@pytest.fixture(scope="module")
def default_walk(nominal):
    return _walk(nominal)


def test_default_walk_20_s(nominal, default_walk):
    assert nominal.subject.foot_model == "heelpad"
    _straight(*default_walk)


@pytest.fixture(scope="module")
def grf_agreement(default_walk, nominal) -> dict:
    return _against_plates(nominal, default_walk[0])


def test_default_walk_grf_against_subject01(grf_agreement):
    """Issue 13's targets (docs/walking.md, 'Against measured force plates'), per foot: the
    largest vertical difference under the paper's 15 % of the measured maximum, RMSE under 8 %
    body weight, r above 0.95, fore-aft r above 0.9 and stance within 2 points of the measured
    fraction.  Reached, right / left: 13.5 / 13.0 %, RMSE 7.66 / 7.26, r 0.970 / 0.973,
    fore-aft r 0.940 / 0.944, stance 62.6 % against 63.6 / 63.1 %."""
    for foot, c in grf_agreement.items():
        assert c["stances_simulated"] >= 12, foot
        assert c["max_difference_percent_of_max"] < 15.0, foot
        assert c["rmse_percent_bw"] < 8.0, foot
        assert c["pearson_r"] > 0.95, foot
        assert c["components"]["fore_aft"]["pearson_r"] > 0.9, foot
        fraction = c["stance_fraction"]
        assert abs(fraction["simulated"] - fraction["measured"]) < 0.02, foot


def test_scaled_to_subject01_the_walk_agrees_as_well(grf_agreement):
    """Scaled to subject01's own body (1.803 m, 72.6 kg), the walk is within the paper's 15 % of
    its plates, no further from them than the default body's (to the figure's 0.1 point), and
    its RMSE under 8 % body weight.  Reached: 13.46 / 12.97 % against the default body's
    13.52 / 13.02 %, RMSE 7.89 / 7.48 (the default body's 7.66 / 7.26)."""
    walk = gaitsim.Walk(height=1.803, mass=72.6)
    result, s = _walk(walk)
    _straight(result, s)
    for foot, c in _against_plates(walk, result).items():
        unscaled = grf_agreement[foot]["max_difference_percent_of_max"]
        assert c["max_difference_percent_of_max"] < 15.0, foot
        assert c["max_difference_percent_of_max"] < unscaled + 0.1, foot
        assert c["rmse_percent_bw"] < 8.0, foot


@pytest.mark.parametrize("name", ["k", "cmax", "h", "mu"])
@pytest.mark.parametrize("factor", [0.8, 1.2])
def test_walks_with_contact_constants_20_percent_off(nominal, name, factor):
    params = gaitsim.default_walk_parameters()
    contact = dataclasses.replace(params.contact, **{name: getattr(params.contact, name) * factor})
    result, s = _walk(nominal.varied(dataclasses.replace(params, contact=contact)))
    assert result.status == "complete", result.message
    assert abs(s["heading_drift_deg"]) < 10.0


@pytest.mark.parametrize("height, mass", [
    (1.50, 45.0), (1.95, 110.0), (1.55, 50.0), (1.95, 95.0), (1.60, 55.0), (1.75, 90.0),
    (1.90, 110.0), (1.45, 40.0)])
def test_scaled_subjects_walk_20_s(height, mass):
    """The default walk scaled to the body by dynamic similarity (walking/scaling.py) is not
    the default subject's alone: smaller, larger, lighter and heavier people (scale_subject)
    walk the default pattern 20 s too, as straight as the default walk must (issue 14: from
    1.50 m 45 kg to 1.95 m 110 kg).  The search that found the gains had 1.50 m 45 kg and
    1.95 m 110 kg in its cost, none of the others (docs/model.md)."""
    result, s = _walk(gaitsim.Walk(height=height, mass=mass))
    assert result.status == "complete", result.message
    assert abs(s["heading_drift_deg"]) < 10.0
    assert abs(s["lateral_drift_m"]) < 0.5


@pytest.mark.parametrize("direction, phase", [
    (d, p) for d in ("forward", "backward", "left", "right") for p in (0.0, 0.25, 0.5, 0.75)])
def test_default_walk_survives_pushes_of_15_n_s(nominal, direction, phase):
    """Issue 14's pushes (150 N for 0.1 s) in all of its 16 cells (docs/walking.md, 'Pushes');
    the paper foot falls after backward ones at heel strike.  The two sideways pushes at heel
    strike (left at 50 %, right at 0 %) are the weakest: the bisection finds 15.9 N s."""
    push = stride_push(nominal.pattern.period, 15.0, direction, phase, 0.1)
    result = nominal.run(8.0, pushes=(push,))
    assert result.status == "complete", result.message


@pytest.mark.parametrize("rate", [0.85, 1.15])
def test_the_default_pattern_replayed_15_percent_slower_and_faster(rate):
    walk = gaitsim.Walk(pattern=gaitsim.default_pattern().replayed(rate))
    result, s = _walk(walk)
    assert result.status == "complete", result.message
    assert abs(s["mean_speed_m_per_s"] / s["pattern_speed_m_per_s"] - 1) < 0.10
    assert abs(s["heading_drift_deg"]) < 10.0 and abs(s["lateral_drift_m"]) < 0.5


@pytest.fixture(scope="module")
def paper_walk():
    walk = gaitsim.Walk(foot="paper")
    return walk, *_walk(walk)


def test_the_paper_foot_walks_20_s(paper_walk):
    """The paper's foot (docs/model.md), with its own gains, walks the default pattern 20 s
    without support as the default walk must."""
    _straight(*paper_walk[1:])


def test_the_default_foot_is_closer_to_the_plates_than_the_papers(paper_walk, grf_agreement):
    """Against subject01's plates the paper foot's largest vertical difference is 50 % (guarded
    at 55 %); the heelpad foot takes it to 13.5 / 13.0 %, at least 30 points under it, and its
    RMSE and r are better too (7.7 / 7.3 against 16.4 / 16.2 % BW, 0.970 / 0.973 against
    0.884 / 0.892)."""
    found = _against_plates(paper_walk[0], paper_walk[1])
    for foot, paper in found.items():
        c = grf_agreement[foot]
        assert paper["stances_simulated"] >= 12, foot
        assert paper["max_difference_percent_of_max"] < 55.0, foot
        assert paper["pearson_r"] > 0.88, foot
        assert (c["max_difference_percent_of_max"]
                < paper["max_difference_percent_of_max"] - 30.0), foot
        assert c["rmse_percent_bw"] < paper["rmse_percent_bw"], foot
        assert c["pearson_r"] > paper["pearson_r"], foot


@pytest.mark.parametrize("name", ["k", "cmax", "h", "mu"])
@pytest.mark.parametrize("factor", [0.8, 1.2])
def test_the_paper_foot_walks_with_contact_constants_20_percent_off(paper_walk, name, factor):
    walk = paper_walk[0]
    contact = dataclasses.replace(walk.params.contact,
                                  **{name: getattr(walk.params.contact, name) * factor})
    result, s = _walk(walk.varied(dataclasses.replace(walk.params, contact=contact)))
    assert result.status == "complete", result.message
    assert abs(s["heading_drift_deg"]) < 10.0


@pytest.mark.parametrize("height, mass", [(1.50, 45.0), (1.95, 110.0), (1.45, 40.0)])
def test_the_paper_foot_walks_the_scaled_bodies(height, mass):
    result, s = _walk(gaitsim.Walk(height=height, mass=mass, foot="paper"))
    assert result.status == "complete", result.message
    assert abs(s["heading_drift_deg"]) < 10.0 and abs(s["lateral_drift_m"]) < 0.5


def test_the_toes_foot_walks_20_s():
    """The toes foot (docs/model.md), with its own tuned gains, walks the default pattern 20 s
    without support as the default walk must, and each foot is on the ground for the measured
    share of the stride within 2 points (the heelpad and paper feet: 6 points short)."""
    walk = gaitsim.Walk(foot="toes")
    result, s = _walk(walk)
    _straight(result, s)
    assert result.q.shape[1] == 23
    for c in _against_plates(walk, result).values():
        assert abs(c["stance_fraction"]["simulated"] - c["stance_fraction"]["measured"]) < 0.02


@pytest.mark.parametrize("height, mass", [(1.50, 45.0), (1.95, 110.0)])
def test_the_toes_foot_walks_the_scaled_bodies(height, mass):
    result, s = _walk(gaitsim.Walk(height=height, mass=mass, foot="toes"))
    assert result.status == "complete", result.message
    assert abs(s["heading_drift_deg"]) < 10.0 and abs(s["lateral_drift_m"]) < 0.5


@pytest.fixture(scope="module")
def subject11(trials):
    """subject11's own overground trial fitted (one stride, two steps), and its body: the
    height its legs imply (patterns/stature.py), 85 kg (its README)."""
    folder = trials / "opensim_rajagopal_subject11_overground"
    pattern = fit_trial(folder / "walk_ik_coordinates.mot", folder / "grf_walk.mot").pattern
    return pattern, pattern.provenance["stature"]["height_m"], 85.0


@pytest.mark.parametrize("foot, rate", [("heelpad", 1.0), ("heelpad", 0.85), ("heelpad", 1.15),
                                        ("toes", 1.0), ("toes", 0.85)])
def test_subject11s_own_trial_walks_on_its_body(subject11, foot, rate):
    """Another subject's walk (issue 14): subject11's pattern on its own body, with the default
    foot and with the toes foot, 20 s without support as the default walk must; replayed 15 %
    slower and (the default foot) faster, it still does not fall.  (The default foot without
    its sole patches fell at 1.3 s 15 % faster; the toes foot walks 15 % faster, but 1.14 or
    1.16 times as fast it falls: docs/walking.md.)"""
    pattern, height, mass = subject11
    walk = gaitsim.Walk(pattern=pattern.replayed(rate), height=height, mass=mass, foot=foot)
    result, s = _walk(walk)
    assert result.status == "complete", result.message
    assert s["stride_time_cv_after_two"] < 0.03  # no toe tap counted as a stride
    if rate == 1.0:
        assert abs(s["mean_speed_m_per_s"] / s["pattern_speed_m_per_s"] - 1) < 0.10
        assert abs(s["heading_drift_deg"]) < 10.0 and abs(s["lateral_drift_m"]) < 0.5
