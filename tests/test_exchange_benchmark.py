"""benchmarks/exchange.py's exchange of pattern rows: the named rows the donor's, every other
coefficient, the period and the provenance the host's."""

import numpy as np

import gaitsim
from conftest import benchmark
from gaitsim.body.skeleton import COORDINATES, index
from gaitsim.patterns.pattern import GaitPattern


def test_the_named_rows_come_from_the_donor_and_the_rest_stays():
    exchange = benchmark("exchange")
    host = gaitsim.default_pattern()
    rng = np.random.default_rng(3)
    donor = GaitPattern(1.7, host.coefficients + rng.normal(0.0, 1e-3, host.coefficients.shape),
                        {"from": "elsewhere"}, host.residuals)
    mixed = exchange.exchanged(host, donor, exchange.SAGITTAL)
    assert mixed.period == host.period and mixed.provenance == host.provenance
    for name in COORDINATES:
        source = donor if name in exchange.SAGITTAL else host
        assert np.array_equal(mixed.coefficients[index(name)], source.coefficients[index(name)])
    assert set(exchange.SAGITTAL) | set(exchange.OTHERS) == set(exchange.ROWS)
    assert not set(exchange.SAGITTAL) & set(exchange.OTHERS)
    # the rows no group names: the trunk's forward position and height, the knees' rotation
    # (none in a pattern) and the ankles' inversion (the fit levels the sole)
    left = set(COORDINATES) - set(exchange.ROWS)
    assert left == {"lower_trunk_tx", "lower_trunk_tz", "knee_rotation_r", "knee_rotation_l",
                    "ankle_inversion_r", "ankle_inversion_l"}
