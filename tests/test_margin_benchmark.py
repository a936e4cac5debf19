"""benchmarks/margin.py's changes of a pattern: each named row changed by its RMS, at the
harmonics its symmetry allows, the left leg the right's half a stride later, the rest kept."""

import numpy as np

import gaitsim
from conftest import benchmark
from gaitsim.body.skeleton import COORDINATES, index


def test_a_change_has_its_rms_its_symmetry_and_nothing_else():
    margin = benchmark("margin")
    pattern = gaitsim.default_pattern()
    rows = margin.GROUPS["sagittal"]
    changed = margin.perturbed(pattern, rows, 1.5, seed=4)
    t = np.linspace(0.0, pattern.period, 2000, endpoint=False)
    delta = np.degrees(changed.value(t) - pattern.value(t))
    twins = {name[:-2] + "_l" for name in rows if name.endswith("_r")}
    for name in COORDINATES:
        i = index(name)
        if name in rows:
            assert abs(np.sqrt(np.mean(delta[:, i] ** 2)) - 1.5) < 1e-9  # sampled: Parseval
        elif name in twins:  # the left leg: the right's change half a stride later
            right = index(name[:-2] + "_r")
            later = np.degrees(changed.value(t - pattern.period / 2) -
                               pattern.value(t - pattern.period / 2))[:, right]
            assert np.allclose(delta[:, i], later, atol=1e-9)
        else:
            assert np.array_equal(changed.coefficients[i], pattern.coefficients[i])
    n = pattern.harmonics
    pitch = changed.coefficients[index("lower_trunk_pitch")] - \
        pattern.coefficients[index("lower_trunk_pitch")]
    assert pitch[0] == pitch[1] == 0.0  # no mean, no slope
    harmonics = [h for h in range(1, n + 1) if pitch[1 + h] or pitch[1 + n + h]]
    assert harmonics == [2, 4]  # the pitch repeats every step: even harmonics, up to 4
    again = margin.perturbed(pattern, rows, 1.5, seed=4)
    assert np.array_equal(again.coefficients, changed.coefficients)
