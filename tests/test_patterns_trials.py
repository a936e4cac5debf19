"""Gait patterns from the shared real trials: events, belt speed, joint ranges, the default."""

from __future__ import annotations

import argparse
import re

import numpy as np
import pytest

from gaitsim.body.skeleton import COORDINATES
from gaitsim.patterns import DEFAULT_PATTERN
from gaitsim.cli.fit import add_parser, run
from gaitsim.patterns.events import events_from_forces, events_from_kinematics
from gaitsim.patterns.forceplates import read_force_plates
from gaitsim.patterns.measurements import read_table
from gaitsim.patterns.opensim import to_gaitsim
from gaitsim.patterns.pattern import GaitPattern
from gaitsim.patterns.overground import estimate_belt_speed
from gaitsim.patterns.trial import fit_trial

TREADMILL = "opensim_subject01_treadmill"
OVERGROUND = "opensim_rajagopal_subject11_overground"
TRIALS = {
    "subject01 treadmill": (f"{TREADMILL}/subject01_walk1_ik.mot",
                            f"{TREADMILL}/subject01_walk1_grf_15s.mot"),
    "subject11 overground": (f"{OVERGROUND}/walk_ik_coordinates.mot",
                             f"{OVERGROUND}/grf_walk.mot"),
}
EVENT_ROWS = {"Right heel strike": ("heel_strikes", "r"), "Right toe-off": ("toe_offs", "r"),
              "Left heel strike": ("heel_strikes", "l"), "Left toe-off": ("toe_offs", "l")}
DEG = np.pi / 180


@pytest.fixture(scope="module")
def fitted(trials):
    return {name: fit_trial(trials / m, trials / g) for name, (m, g) in TRIALS.items()}


def readme_events(readme: str) -> dict[tuple[str, str], list[float]]:
    """The README's event table: '| Right heel strike | 0.618, 1.853, ... |' and the like."""
    out = {}
    for label, key in EVENT_ROWS.items():
        match = re.search(rf"^\|\s*{label}\s*\|\s*([0-9., ]+)\|", readme, re.M | re.I)
        out[key] = [float(x) for x in match.group(1).split(",")]
    return out


def overground_readme_events(readme: str) -> dict[tuple[str, str], list[float]]:
    """subject11's table: '| Right | heel strike | 0.268, 1.412 |'."""
    out = {}
    for label, key in EVENT_ROWS.items():
        side, event = label.split(" ", 1)
        match = re.search(rf"^\|\s*{side}\s*\|\s*{event}\s*\|\s*([0-9., ]+)\|", readme, re.M)
        out[key] = [float(x) for x in match.group(1).split(",")]
    return out


@pytest.mark.parametrize("folder, grf, rate, parse", [
    (TREADMILL, "subject01_walk1_grf_15s.mot", 600.0, readme_events),
    (OVERGROUND, "grf_walk.mot", 2000.0, overground_readme_events),
])
def test_force_plate_events_match_the_readme_within_one_sample(trials, folder, grf, rate,
                                                                parse):
    listed = parse((trials / folder / "README.md").read_text(encoding="utf-8"))
    events = events_from_forces(read_force_plates(trials / folder / grf))
    for (kind, side), times in listed.items():
        found = getattr(events, kind)[side]
        assert len(found) == len(times), (kind, side)
        assert np.max(np.abs(found - np.array(times))) <= 1.0 / rate + 1e-9, (kind, side)


def test_events_inside_the_ik_window_are_the_readme_ones(trials, fitted):
    readme = (trials / TREADMILL / "README.md").read_text(encoding="utf-8")
    match = re.search(r"right heel strikes at ([0-9.]+), ([0-9.]+) and ([0-9.]+) s; "
                      r"left at ([0-9.]+), ([0-9.]+) and ([0-9.]+) s", readme)
    listed = [float(x) for x in match.groups()]
    events = fitted["subject01 treadmill"].pattern.provenance["events"]
    found = events["heel_strikes_r"] + events["heel_strikes_l"]
    assert np.max(np.abs(np.array(found) - listed)) <= 1 / 600
    toe_offs = readme_events(readme)
    for side in "rl":
        inside = [t for t in toe_offs[("toe_offs", side)] if 0.5 <= t <= 4.0]
        assert np.max(np.abs(np.array(events[f"toe_offs_{side}"]) - inside)) <= 1 / 600


def test_stride_and_speed_of_the_trials(fitted):
    """README: subject01 stride ~1.23 s, belt ~1.1 m/s; subject11 stride ~1.144 s, ~1.26 m/s."""
    treadmill = fitted["subject01 treadmill"].pattern
    overground = fitted["subject11 overground"].pattern
    assert treadmill.period == pytest.approx(1.23, abs=0.01)
    assert overground.period == pytest.approx(1.144, abs=0.002)
    assert overground.provenance["belt_speed"]["m_per_s"] == 0.0
    assert overground.coefficients[0, 1] == pytest.approx(1.26, abs=0.02)
    belt = treadmill.provenance["belt_speed"]["m_per_s"]
    assert treadmill.coefficients[0, 1] == pytest.approx(belt, abs=0.01)


def test_belt_speed_estimate(trials):
    """Heel, midfoot and toe markers of subject01_walk1.trc move back at 1.12-1.14 m/s in the
    same foot-flat windows; on the overground trial the estimator must find (almost) no belt."""
    for folder, (m, g), expected, tol in (
            (TREADMILL, TRIALS["subject01 treadmill"], 1.12, 0.03),
            (OVERGROUND, TRIALS["subject11 overground"], 0.0, 0.03)):
        plates = read_force_plates(trials / g)
        kin = to_gaitsim(read_table(trials / m), plates.ground_height)
        estimate = estimate_belt_speed(kin, events_from_forces(plates))
        assert estimate.speed == pytest.approx(expected, abs=tol), folder
        assert np.ptp(estimate.per_stance) < 0.03


def test_height_estimate_from_the_legs(fitted):
    """subject01 is 1.803 m tall (its README); its legs imply 1.864 m (+3.4 %).  subject11's
    height is not published; its estimate must at least be an adult's."""
    known = fitted["subject01 treadmill"].pattern.provenance["stature"]
    assert known["height_m"] == pytest.approx(1.803, rel=0.05)
    other = fitted["subject11 overground"].pattern.provenance["stature"]["height_m"]
    assert 1.55 < other < 1.95


@pytest.mark.parametrize("trial", sorted(TRIALS))
def test_joint_ranges_are_in_the_normal_ranges_of_the_literature(fitted, trial):
    """Normal adult walking (Perry & Burnfield, Gait Analysis, 2nd ed. 2010, ch. 4-6; Winter,
    The Biomechanics and Motor Control of Human Gait, 2nd ed. 1991, ch. 2; Kadaba et al. 1990,
    J Orthop Res 8:383): hip flexion range about 40 deg (30 flexion to 10 extension), knee
    flexion peaking at about 60-70 deg in swing, ankle range about 25-30 deg."""
    pattern = fitted[trial].pattern
    q = pattern.value(np.linspace(0.0, pattern.period, 1001)) / DEG
    for side in "rl":
        hip, knee, ankle = (q[:, COORDINATES.index(f"{j}_{side}")]
                            for j in ("hip_flexion", "knee_flexion", "ankle_dorsiflexion"))
        assert 35 <= np.ptp(hip) <= 50
        assert 55 <= np.max(knee) <= 75 and np.min(knee) > -5
        assert 20 <= np.ptp(ankle) <= 35


@pytest.mark.parametrize("trial, strike_tol, off_tol", [("subject01 treadmill", 0.03, 0.04),
                                                         ("subject11 overground", 0.03, 0.08)])
def test_kinematic_events_are_close_to_the_force_plate_ones(trials, trial, strike_tol,
                                                            off_tol):
    """Every force-plate event inside the motion has a kinematic one near it (in s)."""
    motion, grf = TRIALS[trial]
    kin = to_gaitsim(read_table(trials / motion))
    from_forces = events_from_forces(read_force_plates(trials / grf))
    from_angles = events_from_kinematics(kin)
    for kind, tol in (("heel_strikes", strike_tol), ("toe_offs", off_tol)):
        for side in "rl":
            for t in getattr(from_forces, kind)[side]:
                if kin.time[0] + 0.1 < t < kin.time[-1] - 0.1:
                    nearest = np.min(np.abs(getattr(from_angles, kind)[side] - t))
                    assert nearest <= tol, (kind, side, t)


def test_overground_trial_fits_without_forces_too(trials, fitted):
    motion, _ = TRIALS["subject11 overground"]
    without = fit_trial(trials / motion).pattern
    with_forces = fitted["subject11 overground"].pattern
    assert without.provenance["events"]["source"].startswith("kinematics")
    assert without.period == pytest.approx(with_forces.period, abs=0.01)
    knee = COORDINATES.index("knee_flexion_r")
    t = np.linspace(0, 1, 200)
    assert np.max(without.value(t * without.period)[:, knee]) > 55 * DEG


def test_a_pattern_from_one_step(trials):
    """The Rajagopal RRA file (0.45-1.8 s) holds one step only: left heel strike 0.8365 s, right
    1.412 s (README).  The left-right symmetry gives the other half of the stride: the pattern
    lies within 1.5 deg RMS of the one fitted to the IK file's full stride, at hip, knee and
    ankle."""
    one = fit_trial(trials / OVERGROUND / "walk_rra_coordinates.sto",
                    trials / OVERGROUND / "grf_walk.mot")
    full = fit_trial(trials / OVERGROUND / "walk_ik_coordinates.mot",
                     trials / OVERGROUND / "grf_walk.mot")
    assert one.clock.strides == 0.5 and full.clock.strides >= 1.0
    assert one.pattern.period == pytest.approx(2 * (1.412 - 0.8365), abs=2e-3)
    phase = np.linspace(0.0, 1.0, 200, endpoint=False)
    a = one.pattern.value(phase * one.pattern.period)
    b = full.pattern.value(phase * full.pattern.period)
    for joint in ("hip_flexion", "knee_flexion", "ankle_dorsiflexion"):
        for side in ("r", "l"):
            i = COORDINATES.index(f"{joint}_{side}")
            assert np.sqrt(np.mean((a[:, i] - b[:, i]) ** 2)) < 1.5 * DEG, (joint, side)


def test_the_shipped_default_pattern_regenerates_unchanged(trials, tmp_path):
    motion, grf = TRIALS["subject01 treadmill"]
    parser = argparse.ArgumentParser(prog="gaitsim")
    add_parser(parser.add_subparsers())
    out = tmp_path / "default_pattern.json"
    args = parser.parse_args(["fit", str(trials / motion), "--grf", str(trials / grf),
                              "--out", str(out)])
    assert run(args) == 0
    assert out.read_bytes() == DEFAULT_PATTERN.read_bytes()


def test_the_steps_residuals_make_up_the_whole_trials(fitted):
    """Step by step (paper Fig. 6, per step): every sample in one step, and the steps' mean
    squares weighted by their samples give back each coordinate's RMS over the trial."""
    from gaitsim.patterns.report import display_unit, step_residuals

    trial = fitted["subject01 treadmill"]
    steps = step_residuals(trial)
    assert len(steps) == len(trial.clock.strikes) - 1 == 5
    assert sum(s["samples"] for s in steps) == len(trial.pattern_time)
    assert [s["first_foot"] for s in steps] == ["r", "l", "r", "l", "r"]
    for name, whole in trial.pattern.residuals.items():
        if whole["rms"] is None:
            assert all(s["rms"][name] is None for s in steps)
            continue
        factor = display_unit(name)[1]
        mean_square = sum(s["samples"] * s["rms"][name] ** 2 for s in steps) / sum(
            s["samples"] for s in steps)
        assert np.sqrt(mean_square) == pytest.approx(factor * whole["rms"], rel=1e-9), name


def test_a_fitted_pattern_is_the_pattern_its_file_holds(fitted, tmp_path):
    """A walk on a freshly fitted pattern (`gaitsim walk --trial`) and one on its file
    (`gaitsim fit`, then `--pattern`) are the same walk: the fit keeps the file's values."""
    for name, trial in fitted.items():
        path = tmp_path / "pattern.json"
        trial.pattern.to_json(path)
        read = GaitPattern.from_json(path)
        assert read.period == trial.pattern.period, name
        assert np.array_equal(read.coefficients, trial.pattern.coefficients), name
        assert read.provenance == trial.pattern.provenance, name
