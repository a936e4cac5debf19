"""`gaitsim tune`: one small generation runs end to end, from the shipped gains, in bounds."""

from gaitsim.tune import TuneSettings, tune
from gaitsim.walking import TUNABLE, tuned_gains


def test_one_generation_from_the_shipped_gains(compiled):
    settings = TuneSettings(duration=0.3, generations=1, popsize=2, variations=(("k", 0.8),))
    found = tune(None, settings, workers=1)
    assert found["start"] == tuned_gains()
    assert len(found["history"]) == 1 and found["cost"] >= 0.0
    for name, value in found["gains"].items():
        assert TUNABLE[name][1] <= value <= TUNABLE[name][2]
