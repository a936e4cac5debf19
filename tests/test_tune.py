"""`gaitsim tune`: one small generation runs end to end (a contact variation and a scaled
subject), from the shipped gains, in bounds, and the cost it reports is the cost of the gains
it returns."""

import numpy as np
import pytest

from gaitsim.studies import tuning
from gaitsim.body.toes import DEFAULT_FOOT
from gaitsim.walking import TUNABLE, tuned_gains, walk_parameters


@pytest.mark.acceptance
def test_one_generation_from_the_shipped_gains(compiled):
    settings = tuning.TuneSettings(duration=0.3, generations=1, popsize=2,
                                   variations=(("k", 0.8),), subjects=((1.95, 95.0),))
    found = tuning.tune(None, settings, workers=1)
    assert found["start"] == tuned_gains()
    assert len(found["history"]) == 1 and found["cost"] >= 0.0
    for name, value in found["gains"].items():
        assert TUNABLE[name][0] <= value <= TUNABLE[name][1]
    worker = tuning.prepared(tuning.tuning_key(tuning._subject(None), settings))
    z = np.array([np.log(found["gains"][name] / found["start"][name]) for name in TUNABLE])
    assert tuning.cost(z, worker) == pytest.approx(found["cost"], rel=1e-6)  # in this process


@pytest.mark.acceptance
def test_held_gains_keep_their_start_values(compiled):
    """`--hold`: the search moves the other gains alone; the cost reported is the cost of
    the gains returned."""
    held = ("eta_z", "psi_z")
    settings = tuning.TuneSettings(duration=0.3, generations=1, popsize=2, variations=(),
                                   subjects=(), hold=held, sigma=1.0)
    found = tuning.tune(None, settings, workers=1)
    start = tuned_gains()
    assert all(found["gains"][name] == start[name] for name in held)
    inside = [n for n in TUNABLE if n not in held and start[n] not in TUNABLE[n]]
    assert len(inside) >= 6  # a gain at a bound may stay there: the search clips to the bounds
    assert all(found["gains"][name] != start[name] for name in inside)
    worker = tuning.prepared(tuning.tuning_key(tuning._subject(None), settings))
    z = np.array([np.log(found["gains"][n] / start[n]) for n in tuning.free(settings)])
    assert tuning.cost(z, worker) == pytest.approx(found["cost"], rel=1e-6)


@pytest.mark.parametrize("hold", ["eta_z,kappa", ",".join(list(TUNABLE)[1:])])
def test_a_bad_hold_exits_2(tmp_path, capsys, hold):
    from gaitsim.cli import main

    assert main(["tune", "--hold", hold, "--out", str(tmp_path / "t.json")]) == 2
    assert "--hold" in capsys.readouterr().err and not (tmp_path / "t.json").exists()


def test_candidates_walk_every_pattern_given(trials, tmp_path, capsys):
    """`--patterns`: each candidate also walks those patterns on the subject's body; a file that
    is not a pattern exits 2 before any search."""
    from gaitsim.cli import main
    from gaitsim.patterns import default_pattern

    path = tmp_path / "other.json"
    default_pattern().to_json(path)
    walks = tuning._walks(None, tuning.TuneSettings(subjects=(), patterns=(str(path),)))
    assert set(walks) == {None, str(path)}
    assert walks[str(path)].measured.period == default_pattern().period
    bad = tmp_path / "bad.json"
    bad.write_text("{}")
    assert main(["tune", "--patterns", f"{path},{bad}", "--out", str(tmp_path / "t.json")]) == 2
    assert "bad.json" in capsys.readouterr().err and not (tmp_path / "t.json").exists()


def test_candidates_walk_patterns_on_their_bodies_and_replayed(tmp_path, capsys):
    """`--patterns FILE@HEIGHTxMASS` walks that pattern on the subject scaled to that body;
    `--replays` adds every pattern, the subject's own and each other, at each rate; a rate no
    one walks or a body out of bounds exits 2 before any search."""
    from gaitsim.cli import main
    from gaitsim.patterns import default_pattern

    path = tmp_path / "other.json"
    default_pattern().to_json(path)
    item = f"{path}@1.6x55"
    walks = tuning._walks(None, tuning.TuneSettings(subjects=(), patterns=(item,),
                                                    replays=(0.85, 1.15)))
    assert set(walks) == {None, item, (None, 0.85), (None, 1.15), (item, 0.85), (item, 1.15)}
    assert walks[item].subject.height == 1.6 and walks[item].subject.mass == 55.0
    assert walks[item, 1.15].subject == walks[item].subject
    assert walks[None, 0.85].measured.period == pytest.approx(default_pattern().period / 0.85,
                                                              rel=1e-15)
    for argv, option in ((["--replays", "0.85,3"], "--replays"),
                         (["--patterns", f"{path}@1.6x5000"], "mass")):
        assert main(["tune", *argv, "--out", str(tmp_path / "t.json")]) == 2
        assert option in capsys.readouterr().err and not (tmp_path / "t.json").exists()


@pytest.mark.acceptance
def test_a_push_no_one_survives_costs_a_fall(compiled):
    """`--pushes`: the nominal walk also walks pushed; a 400 N s push (5.5 m/s on 72 kg) fells
    it, and its share of the cost is the fall's, against the same walk unpushed."""
    costs = []
    for impulse in (0.0, 400.0):
        settings = tuning.TuneSettings(duration=0.3, variations=(), subjects=(),
                                       pushes=(("left", 0.0),), push_impulse=impulse,
                                       push_walk=5.0)
        worker = tuning.prepared(tuning.tuning_key(tuning._subject(None), settings))
        costs.append(tuning.cost(np.zeros(len(TUNABLE)), worker))
    assert costs[1] - costs[0] > 0.5 * tuning.FALL_WEIGHT * 0.1 / 2


@pytest.mark.parametrize("value", ["up@0.5", "left@1.5", "left"])
def test_tune_bad_pushes_exit_2(tmp_path, capsys, value):
    from gaitsim.cli import main

    out = tmp_path / "t.json"
    assert main(["tune", "--pushes", value, "--out", str(out)]) == 2
    assert "push" in capsys.readouterr().err and not out.exists()


@pytest.mark.acceptance
def test_the_search_starts_from_the_gains_given(compiled):
    """`--gains`: the search starts from a file's gains, holds its values and reports them as
    the start, with the foot it searched on."""
    start = {**tuned_gains(), "delta_y": 0.4, "eta_z": 3000.0}
    settings = tuning.TuneSettings(duration=0.3, generations=1, popsize=2, variations=(),
                                   subjects=(), hold=("eta_z", "psi_z"),
                                   start=tuple(start.items()))
    found = tuning.tune(None, settings, workers=1)
    assert found["start"] == start and found["foot"] == DEFAULT_FOOT
    assert found["gains"]["eta_z"] == 3000.0 and found["gains"]["psi_z"] == start["psi_z"]
    worker = tuning.prepared(tuning.tuning_key(tuning._subject(None), settings))
    z = np.array([np.log(found["gains"][n] / start[n]) for n in tuning.free(settings)])
    assert tuning.cost(z, worker) == pytest.approx(found["cost"], rel=1e-6)


def test_a_start_must_give_every_gain():
    from gaitsim.common.errors import InputError

    with pytest.raises(InputError, match="tune.start"):
        tuning.TuneSettings(start=(("delta", 1.0),))


@pytest.mark.acceptance
def test_the_drift_weight_adds_the_walks_lateral_drift(compiled):
    """`--drift-weight W`: a walk's cost grows by W times its lateral drift
    (tune.lateral_drift), the walk being the same."""
    from gaitsim.simulate import IntegratorSettings

    costs = {}
    for weight in (0.0, 100.0):
        settings = tuning.TuneSettings(duration=0.5, variations=(), subjects=(),
                                       drift_weight=weight)
        worker = tuning.prepared(tuning.tuning_key(tuning._subject(None), settings))
        costs[weight] = tuning.cost(np.zeros(len(TUNABLE)), worker)
    (nominal,) = [walk for (body, _), walk in worker["starts"].items() if body is None]
    walk = nominal.varied(walk_parameters(worker["reference"], worker["foot"]))
    result = walk.run(0.5, IntegratorSettings(rtol=settings.rtol, atol=settings.rtol))
    drift = tuning.lateral_drift(result, walk.pattern.period)
    assert drift > 0.0
    assert costs[100.0] - costs[0.0] == pytest.approx(100.0 * drift, rel=1e-9)


def test_the_nominal_walk_walks_the_pattern_given(tmp_path, capsys, monkeypatch):
    """`--pattern FILE@HEIGHTxMASS`: the nominal walk, its contact variations and the scaled
    subjects walk that pattern (no walk is left on the default one, subject01's), the nominal
    on that body; with --grf-weight (subject01's plates) or a body out of bounds it exits 2
    before any search."""
    from gaitsim.cli import main
    from gaitsim.patterns import default_pattern
    from gaitsim.patterns.pattern import GaitPattern

    path = tmp_path / "other.json"
    default_pattern().replayed(0.9).to_json(path)
    slower = GaitPattern.from_json(path)
    settings = tuning.TuneSettings(subjects=((1.95, 95.0),), replays=(1.1,),
                                   pattern=f"{path}@1.6x55")
    walks = tuning._walks(None, settings)
    assert set(walks) == {None, (1.95, 95.0), (None, 1.1)}
    assert walks[None].subject.height == 1.6 and walks[None].subject.mass == 55.0
    assert all(w.measured.period != default_pattern().period for w in walks.values())
    assert walks[1.95, 95.0].measured.period == slower.period
    for argv, option in ((["--pattern", str(path), "--grf-weight", "10"], "--grf-weight"),
                         (["--pattern", f"{path}@1.6x5000"], "mass")):
        assert main(["tune", *argv, "--out", str(tmp_path / "t.json")]) == 2
        assert option in capsys.readouterr().err and not (tmp_path / "t.json").exists()


def test_a_search_can_start_at_the_centre_of_the_bounds(monkeypatch, tmp_path):
    """`--gains centre`: every gain starts at the geometric centre of its bounds, which no
    walk chose."""
    from gaitsim.cli import main
    from gaitsim.cli import tune as command
    from gaitsim.control.tuned import centre_gains

    seen = {}
    monkeypatch.setattr(command, "tune", lambda subject, settings, *a, **k: seen.setdefault(
        "start", dict(settings.start)) and {"gains": {}, "cost": 0.0, "status": "complete"})
    monkeypatch.setattr(command, "write", lambda found, path: None)
    assert main(["tune", "--gains", "centre", "--out", str(tmp_path / "t.json")]) == 0
    assert seen["start"] == centre_gains()
    for name, (low, high) in TUNABLE.items():
        assert seen["start"][name] == pytest.approx(np.sqrt(low * high), rel=1e-15)
        assert low < seen["start"][name] < high
