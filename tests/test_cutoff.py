"""The kinematics' cut-off by residual analysis (patterns/cutoff.py): a walking-like signal
with white noise gets a cut-off above its content and below the noise's band, lower the more
noise there is; the shipped trials keep the default harmonics, a noisy cut of one keeps fewer."""

import numpy as np

import gaitsim
from gaitsim.body.skeleton import COORDINATES
from gaitsim.patterns.cutoff import chosen_harmonics, residual_cutoff
from gaitsim.patterns.fit import DEFAULT_HARMONICS

from test_noisy_trial import MOTION, PLATES, _noisy_cut


def _walking_like(noise_deg: float, rate: float = 100.0, seconds: float = 6.0) -> tuple:
    """Every angle a stride-periodic signal of 0.85 Hz with harmonics up to 5 Hz, plus noise."""
    t = np.arange(0.0, seconds, 1.0 / rate)
    rng = np.random.default_rng(7)
    q = np.zeros((len(t), len(COORDINATES)))
    for i in range(len(COORDINATES)):
        for n, amplitude in ((1, 20.0), (2, 6.0), (3, 3.0), (4, 1.5), (5, 0.8), (6, 0.4)):
            q[:, i] += amplitude * np.sin(2 * np.pi * 0.85 * n * t + rng.uniform(0, 2 * np.pi))
    q += rng.normal(scale=noise_deg, size=q.shape)
    return t, np.radians(q)


def test_the_cutoff_lies_between_the_signal_and_the_noise():
    quiet, noisy = (residual_cutoff(*_walking_like(s)) for s in (0.1, 1.0))
    assert 3.0 <= noisy.hz < quiet.hz <= 15.0, (noisy.hz, quiet.hz)
    assert abs(quiet.sampling_hz - 100.0) < 1e-9


def test_the_harmonics_follow_the_cutoff():
    t, q = _walking_like(1.0)
    cutoff = residual_cutoff(t, q)
    assert chosen_harmonics(cutoff, 1.2) == min(DEFAULT_HARMONICS, int(cutoff.hz * 1.2))
    assert chosen_harmonics(cutoff, 100.0) == DEFAULT_HARMONICS  # never more than the default


def test_a_noisy_cut_keeps_fewer_harmonics_than_the_trial(trials, tmp_path):
    clean = gaitsim.fit_trial(trials / MOTION, trials / PLATES).pattern.provenance["low_pass"]
    noisy = gaitsim.fit_trial(_noisy_cut(trials / MOTION, tmp_path / "n.mot", seed=1),
                              trials / PLATES).pattern.provenance["low_pass"]
    assert clean["harmonics"] == DEFAULT_HARMONICS and clean["harmonics_chosen"]
    assert noisy["cutoff_hz"] < clean["cutoff_hz"] and noisy["harmonics"] < DEFAULT_HARMONICS
