"""The driving torques' feedforward (control/feedforward.py, analysis/feedforward.py): added to
the PD torques exactly, fitted to the trial's own inverse dynamics, and carrying enough of the
walk that the feedback's gains can be halved."""

import json
from dataclasses import replace

import numpy as np
import pytest

import gaitsim
from gaitsim.analysis.feedforward import trial_feedforward
from gaitsim.analysis.trial_inverse import measured_inverse
from gaitsim.body.skeleton import REVOLUTE_NAMES
from gaitsim.cli import main
from gaitsim.common.errors import InputError
from gaitsim.control.feedforward import FeedForward
from gaitsim.dynamics.layout import N_HARMONICS_MAX
from gaitsim.dynamics.parameters import pack_parameters
from gaitsim.patterns.pattern import fourier_targets

from test_noisy_trial import MOTION, PLATES  # subject01's trial



def _series(rng, n=3):
    """15 random torque series [N m] of n harmonics, no slope."""
    rows = rng.normal(scale=20.0, size=(len(REVOLUTE_NAMES), 2 + 2 * n))
    rows[:, 1] = 0.0
    return rows


def test_the_feedforward_adds_to_the_driving_torques_exactly():
    walk = gaitsim.Walk()
    rows = _series(np.random.default_rng(3))
    t = np.array([0.0, 0.137, 0.61, 1.05])
    x = np.repeat(walk.x0[None, :], len(t), axis=0)
    p0 = pack_parameters(walk.params, walk.pattern)
    p1 = pack_parameters(replace(walk.params, feedforward=FeedForward(tuple(map(tuple, rows)))),
                         walk.pattern)
    plain = walk.compiled.evaluate_outputs(t, x, p0)["driving"]
    carried = walk.compiled.evaluate_outputs(t, x, p1)["driving"]
    expected = fourier_targets(t, walk.pattern.period, rows)[0]
    assert np.allclose(carried - plain, expected, rtol=0, atol=1e-9)


def test_feedforward_rows_are_checked():
    with pytest.raises(InputError, match="15 rows"):
        FeedForward(((1.0, 0.0),))
    with pytest.raises(InputError, match="finite"):
        FeedForward(tuple((float("nan"), 0.0) for _ in REVOLUTE_NAMES))
    with pytest.raises(InputError, match="slope"):
        FeedForward(tuple((0.0, 1.0) for _ in REVOLUTE_NAMES))
    assert FeedForward().padded(N_HARMONICS_MAX).shape == (15, 2 + 2 * N_HARMONICS_MAX)
    assert not FeedForward().padded(2).any()


@pytest.fixture(scope="module")
def trial(trials):
    fitted = gaitsim.fit_trial(trials / MOTION, trials / PLATES)
    walk = gaitsim.Walk(pattern=fitted.pattern, height=1.8034, mass=72.6)
    return fitted, walk, trial_feedforward(fitted, trials / MOTION, trials / PLATES, walk.subject)


def test_the_feedforward_follows_the_trials_inverse_dynamics(trials, trial):
    fitted, walk, ff = trial
    moments = measured_inverse(trials / MOTION, trials / PLATES, subject=walk.subject).moments
    inside = (moments.t >= fitted.clock.window[0]) & (moments.t <= fitted.clock.window[1])
    s = fitted.clock.pattern_time(moments.t[inside])
    series = fourier_targets(s, fitted.pattern.period, np.array(ff.coefficients))[0]
    for joint in ("hip_flexion_r", "knee_flexion_r", "ankle_dorsiflexion_r"):
        j = REVOLUTE_NAMES.index(joint)
        r = np.corrcoef(series[:, j], moments.joints[inside, j])[0, 1]
        assert r > 0.9, (joint, r)


@pytest.mark.acceptance
def test_with_the_feedforward_the_gains_can_be_halved(trial):
    _, walk, ff = trial
    halved = {k: replace(g, kappa=g.kappa / 2, nu=g.nu / 2)
              for k, g in walk.params.driving.gains.items()}
    params = replace(walk.params, driving=replace(walk.params.driving, gains=halved),
                     feedforward=ff)
    result = _with(walk, params).run(20.0)
    assert result.status == "complete", result.message


def _with(walk, params):
    """The walk with these parameters as they are (already this body's)."""
    return gaitsim.Walk(walk.subject, walk.measured, params, scale_to_body=False)


def test_walk_feedforward_walks_on_the_trials_torques(tmp_path, trials, capsys):
    out = tmp_path / "ff"
    assert main(["walk", "--trial", str(trials / MOTION), "--grf", str(trials / PLATES),
                 "--height", "1.8034", "--mass", "72.6", "--feedforward", "--duration", "4.5",
                 "--out", str(out), "--quiet"]) == 0
    assert "feedforward: the trial's joint moments" in capsys.readouterr().err
    summary = json.loads((out / "summary.json").read_text())
    recorded = summary["parameters"]["model"]["feedforward"]
    assert len(recorded["coefficients"]) == len(REVOLUTE_NAMES)


def test_walk_feedforward_needs_the_trials_plates(tmp_path, trials, capsys):
    assert main(["walk", "--trial", str(trials / MOTION), "--feedforward", "--out",
                 str(tmp_path / "w"), "--quiet"]) == 2
    assert "--feedforward" in capsys.readouterr().err
    assert not (tmp_path / "w").exists()
