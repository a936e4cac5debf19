"""benchmarks/isolation.py's share of a force that repeats with the stride: all of a force
periodic with the stride, next to none of noise."""

import numpy as np

from conftest import benchmark


def test_a_force_periodic_with_the_stride_is_periodic_all_through_and_noise_is_not():
    share = benchmark("isolation").periodic_share
    t, period = np.arange(0.0, 20.0, 1e-3), 1.13
    periodic = 100.0 * np.sin(2 * np.pi * t / period) + 30.0 * np.cos(6 * np.pi * t / period)
    rms, repeating = share(t, periodic, period)
    assert abs(repeating / rms - 1.0) < 1e-3
    noise = np.random.default_rng(0).normal(0.0, 50.0, t.size)
    rms, repeating = share(t, noise, period)
    assert repeating / rms < 0.15  # 100 phase bins of about 160 samples each: 1 / sqrt(160)
    rms, repeating = share(t, periodic, 0.77 * period)  # another period than the force's
    assert repeating / rms < 0.15
