"""The trial put on our body (walking/adaptation.py): on each shipped trial with plates, the
adapted pattern's feet meet the ground at the measured events, checked on the pattern itself
(denser than the samples the adaptation saw), with the legs still symmetric and the change
small."""

import json
import re

import numpy as np
import pytest

import gaitsim
from gaitsim.cli import main
from gaitsim.body.skeleton import index
from gaitsim.common.errors import InputError
from gaitsim.patterns.symmetry import half_stride_later
from gaitsim.walking.adaptation import HEEL, SAGITTAL, SLIP, TOUCH
from gaitsim.walking.footprints import HALF, contact_forward, contact_heights, heights_along
from gaitsim.walking.ground import measured_stance
from gaitsim.walking.start import static_penetration

from conftest import benchmark

VALIDITY = benchmark("validity")  # its shipped trials with plates, and how it fits them
TRIALS = {trial.name: trial for trial in VALIDITY.SUBJECTS}
FALISSE, UHLRICH = "Falisse subject1 (overground)", "Uhlrich subject1 (treadmill)"


def _walk(name, adapt=True):
    trial = TRIALS[name]
    fitted, height = VALIDITY.fitted_body(trial)
    return gaitsim.Walk(pattern=fitted.pattern, height=height, mass=trial.mass, adapt=adapt)


@pytest.mark.parametrize("name", sorted(TRIALS))
def test_feet_meet_the_ground_at_the_measured_events(name):
    walk = _walk(name)
    pattern, heights = walk.pattern, contact_heights(walk.model)
    stance = measured_stance(pattern.provenance["events"], pattern.period)
    at = heights_along(heights, pattern.value(np.array([0.0, stance * pattern.period])))
    assert abs(at[0, HEEL].min()) < 0.5e-3  # the heel touches at the heel strike
    assert abs(at[1, :HALF].min()) < 0.5e-3  # the foot's last point at the toe-off
    t = np.linspace(0.0, pattern.period, 1000, endpoint=False)
    z = heights_along(heights, pattern.value(t))
    deepest = static_penetration(walk.model, walk.params.contact.k) + TOUCH
    assert z.min() > -deepest - 1e-3  # between the samples it saw, within 1 mm
    report = pattern.provenance["adaptation"]
    assert report["solver"] == "Solve_Succeeded"
    assert abs(report["heel_at_strike_mm"][1]) < 0.5
    assert max(report["max_deg"].values()) < 6.0  # a small change of the measured angles
    for right in SAGITTAL:
        left = right[:-2] + "_l"
        assert np.allclose(pattern.coefficients[index(left)],
                           half_stride_later(pattern.coefficients[index(right)]), atol=1e-12)


@pytest.mark.parametrize("name", [FALISSE, UHLRICH])
def test_the_adapted_stance_foot_does_not_slide(name):
    """The out-of-sample trials' measured motion slides the stance foot on our body; adapted,
    the foot's points on the ground move at most SLIP through the stance, and a third as fast
    or less, checked also on the foot's lowest point at five times the samples the adaptation
    saw (away from the hand-over from one lowest point to the next)."""
    measured, walk = _walk(name, adapt=False), _walk(name)
    before, after = walk.pattern.provenance["adaptation"]["slip_rms_m_s"]
    assert after <= SLIP < before / 3

    def lowest_point_speed(pattern):
        stance = measured_stance(pattern.provenance["events"], pattern.period)
        t = np.linspace(0.1, stance - 0.1, 600) * pattern.period
        x = heights_along(contact_forward(walk.model), pattern.value(t))[:, :HALF]
        z = heights_along(contact_heights(walk.model), pattern.value(t))[:, :HALF]
        lowest = z.argmin(axis=1)
        same = lowest[1:] == lowest[:-1]
        speed = np.diff(x[np.arange(len(t)), lowest])[same] / np.diff(t)[same]
        return np.sqrt(np.mean(speed ** 2))
    slid = lowest_point_speed(measured.pattern)
    assert lowest_point_speed(walk.pattern) < min(2 * SLIP, slid / 2)


def test_the_unadapted_heel_misses_the_strike():
    """Without the adaptation the shipped out-of-sample trial's heel is far from the ground at
    its measured strike: the test above is not met by the measured motion alone."""
    walk = _walk(FALISSE, adapt=False)
    z = heights_along(contact_heights(walk.model), walk.pattern.value(np.array([0.0])))
    assert z[0, HEEL].min() > 10e-3


def test_walk_adapt_reports_the_change(tmp_path, capsys):
    subject01 = TRIALS["subject01 (treadmill)"]
    out = tmp_path / "adapted"
    assert main(["walk", "--trial", str(subject01.motion), "--grf", str(subject01.grf),
                 "--duration", "4.5", "--adapt", "--out", str(out), "--quiet"]) == 0
    printed = capsys.readouterr().out
    assert "pattern adapted to the body: largest changes hip flexion" in printed
    assert re.search(r"at the measured heel strike the heel from \d+\.\d to [0-]\.0 mm above "
                     "the ground", printed)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["walk"]["pattern_adaptation"]["solver"] == "Solve_Succeeded"


def test_a_pattern_without_events_is_refused():
    pattern = gaitsim.Walk().measured
    events = dict(pattern.provenance, events={})
    bare = type(pattern)(pattern.period, pattern.coefficients, events, pattern.residuals)
    with pytest.raises(InputError, match="no gait events"):
        gaitsim.Walk(pattern=bare, adapt=True).pattern


def test_tune_adapt_walks_every_pattern_adapted():
    from gaitsim.studies.tuning import TuneSettings, _walks

    walks = _walks(gaitsim.Walk().subject, TuneSettings(adapt=True, subjects=((1.6, 60.0),),
                                                        replays=(0.9,)))
    assert len(walks) == 3 and all(w.adapt for w in walks.values())  # own, scaled, replayed
    assert not any(w.adapt for w in _walks(gaitsim.Walk().subject, TuneSettings()).values())
