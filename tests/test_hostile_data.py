"""Well-formed input with values no measurement or person has (a centre of pressure 6000 km
away, an angle of 1e300 deg, contact points in centimetres) is refused by its reader with the
file and the line and column (or field) at fault, exit status 2 and nothing written, instead of
a traceback or a silently wrong result."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from gaitsim.body.subject import default_subject_path, load_subject
from gaitsim.cli import main
from gaitsim.common.errors import InputError
from gaitsim.patterns.forceplates import read_force_plates
from gaitsim.patterns.measurements import read_table
from gaitsim.patterns.opensim import to_gaitsim
from gaitsim.patterns.trial import fit_trial

TREADMILL = "opensim_subject01_treadmill"
IK = f"{TREADMILL}/subject01_walk1_ik.mot"
GRF = f"{TREADMILL}/subject01_walk1_grf_15s.mot"
OVERGROUND_GRF = "opensim_rajagopal_subject11_overground/grf_walk.mot"
SUBJECT = default_subject_path().read_text()


def _names_at(lines: list[str]) -> int:
    """Index of the line of column names (the one after 'endheader')."""
    return next(i for i, x in enumerate(lines) if x.strip().lower() == "endheader") + 1


def _edit(src: Path, dst: Path, column: str, value: str, rows) -> int:
    """Copy src to dst with ``value`` in ``column`` of the data rows ``rows`` (0: the first);
    the 1-based line of the first row changed."""
    lines = src.read_text().splitlines()
    at = _names_at(lines)
    k = lines[at].split().index(column)
    for r in rows:
        fields = lines[at + 1 + r].split()
        fields[k] = value
        lines[at + 1 + r] = "\t".join(fields)
    dst.write_text("\n".join(lines) + "\n")
    return at + 2 + min(rows)


def _rows_where(src: Path, column: str, test) -> list[int]:
    """The data rows (0: the first) whose value in ``column`` passes ``test``."""
    table = read_table(src)
    return [int(i) for i in np.flatnonzero(test(table.columns[column]))]


def _exit_2(capsys, argv: list[str], *words: str) -> str:
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err and "np.float64" not in err, err
    for word in words:
        assert word in err, err
    return err


def _refused(call, path: Path, where: str) -> InputError:
    with pytest.raises(InputError) as caught:
        call()
    err = caught.value
    assert err.file == str(path) and err.where == where, str(err)
    assert "np.float64" not in str(err)
    return err


LOADED, UNLOADED = (lambda f: f > 100.0), (lambda f: f < 1.0)
# column, value, the rows changed (chosen by the foot's vertical force), words of the message
BAD_PLATES = {
    "COP 6000 km ahead": ("right_foot_force_px", "6e6", ("right_foot_force_vy", LOADED), "m"),
    "COP 6000 km aside": ("left_foot_force_pz", "-6e6", ("left_foot_force_vy", LOADED), "m"),
    "COP in mm": ("right_foot_force_px", "512.5", ("right_foot_force_vy", LOADED), "m"),
    "COP height 1e300": ("right_foot_force_py", "1e300", ("right_foot_force_vy", LOADED), "m"),
    "vertical force 1e300": ("left_foot_force_vy", "1e300", [5], "N"),
    "fore-aft force 50 kN": ("right_foot_force_vx", "-5e4", [7], "N"),
    "lateral force in mN": ("right_foot_force_vz", "-47448.7", [0], "N"),
    "free moment 1e300": ("right_foot_torque_y", "1e300", [3], "N m"),
    "COP not a number": ("right_foot_force_px", "nan", ("right_foot_force_vy", LOADED),
                         "finite"),
    "force infinite": ("left_foot_force_vz", "-inf", [9], "finite"),
}


def _bad_plates(tmp_path, trials, case) -> tuple[Path, str, str]:
    """The shipped subject01 plates with one column made implausible: path, where, words."""
    column, value, rows, words = BAD_PLATES[case]
    if isinstance(rows, tuple):
        rows = _rows_where(trials / GRF, *rows)[:200]
    path = tmp_path / "plates.mot"
    line = _edit(trials / GRF, path, column, value, rows)
    return path, f"line {line}, column {column!r}", words


@pytest.mark.parametrize("case", sorted(BAD_PLATES))
def test_implausible_force_plates_are_refused_by_line_and_column(tmp_path, trials, case):
    path, where, words = _bad_plates(tmp_path, trials, case)
    err = _refused(lambda: read_force_plates(path), path, where)
    assert words in err.reason


def test_inverse_on_plates_with_a_far_centre_of_pressure_exits_2_writing_nothing(
        tmp_path, trials, capsys):
    path, where, _ = _bad_plates(tmp_path, trials, "COP 6000 km ahead")
    out = tmp_path / "inverse"
    _exit_2(capsys, ["inverse", "--motion", str(trials / IK), "--grf", str(path), "--mass",
                     "72.6", "--height", "1.8", "--out", str(out)], str(path), where)
    assert not out.exists()


def test_a_far_centre_of_pressure_under_an_unloaded_foot_is_read(tmp_path, trials):
    """The centre of pressure means nothing while a foot is off the plate: the shipped
    overground plates put it 500 m away there."""
    assert np.max(np.abs(read_table(trials / OVERGROUND_GRF).columns["ground_force_l_pz"])) > 500
    read_force_plates(trials / OVERGROUND_GRF)
    rows = _rows_where(trials / GRF, "right_foot_force_vy", UNLOADED)
    path = tmp_path / "plates.mot"
    _edit(trials / GRF, path, "right_foot_force_px", "6e6", rows)
    assert read_force_plates(path).cop is not None


# column, value, data row; every one refused where it stands
BAD_MOTIONS = {
    "knee at 1e300 deg": ("knee_angle_r", "1e300", 30),
    "hip at 400 deg": ("hip_flexion_l", "400", 12),
    "ankle at -1e5 deg": ("ankle_angle_r", "-1e5", 50),
    "trunk at 1e300 deg": ("lumbar_extension", "1e300", 3),
    "pelvis tilt at 1e300 deg": ("pelvis_tilt", "1e300", 60),
    "pelvis turned 1e300 deg": ("pelvis_rotation", "1e300", 8),
    "pelvis 6000 km ahead": ("pelvis_tx", "6e6", 40),
    "pelvis height in mm": ("pelvis_ty", "1033.2", 2),
    "pelvis not a number": ("pelvis_tz", "nan", 20),
}


def _bad_motion(tmp_path, trials, case) -> tuple[Path, str]:
    column, value, row = BAD_MOTIONS[case]
    path = tmp_path / "motion.mot"
    line = _edit(trials / IK, path, column, value, [row])
    return path, f"line {line}, column {column!r}"


@pytest.mark.parametrize("case", sorted(BAD_MOTIONS))
def test_implausible_motions_are_refused_by_line_and_column(tmp_path, trials, case):
    path, where = _bad_motion(tmp_path, trials, case)
    _refused(lambda: fit_trial(path), path, where)


@pytest.mark.parametrize("command", ["fit", "inverse", "walk"])
def test_a_motion_with_an_angle_of_1e300_deg_exits_2_writing_nothing(tmp_path, trials, capsys,
                                                                      command):
    path, where = _bad_motion(tmp_path, trials, "knee at 1e300 deg")
    out = tmp_path / "out"
    argv = {"fit": ["fit", str(path), "--out", str(out)],
            "inverse": ["inverse", "--motion", str(path), "--grf", str(trials / GRF), "--mass",
                        "72.6", "--height", "1.8", "--out", str(out)],
            "walk": ["walk", "--trial", str(path), "--out", str(out), "--quiet"]}[command]
    _exit_2(capsys, argv, str(path), where)
    assert not out.exists()


def test_a_knee_in_radians_among_degrees_is_refused(tmp_path, trials):
    """One knee column in radians under inDegrees=yes (every other angle in degrees, as
    OpenSim writes a coupled coordinate): refused by its column, not walked as a knee that
    bends 1 deg."""
    lines = (trials / IK).read_text().splitlines()
    at = _names_at(lines)
    k = lines[at].split().index("knee_angle_l")
    for i in range(at + 1, len(lines)):
        fields = lines[i].split()
        fields[k] = repr(float(np.radians(float(fields[k]))))
        lines[i] = "\t".join(fields)
    path = tmp_path / "motion.mot"
    path.write_text("\n".join(lines) + "\n")
    _refused(lambda: fit_trial(path), path, "column 'knee_angle_l'")


def test_negative_zeros_read_as_zeros(tmp_path, trials):
    path = tmp_path / "motion.mot"
    _edit(trials / IK, path, "hip_adduction_r", "-0.0", range(20))
    _edit(path, path, "pelvis_tz", "-0.0", range(20))
    kin = to_gaitsim(read_table(path))
    assert np.all(np.isfinite(kin.q))


def _subject(tmp_path, *edits) -> Path:
    """The shipped subject with each (regex, replacement) applied once."""
    text = SUBJECT
    for old, new in edits:
        assert re.search(old, text, flags=re.M), old
        text = re.sub(old, new, text, count=1, flags=re.M)
    path = tmp_path / "subject.toml"
    path.write_text(text)
    return path


CENTIMETRES = [(rf"^{name} = \[(.*)\]$",
                lambda m: m.group(0).split("=")[0] + "= ["
                + ", ".join(f"{100 * float(v):g}" for v in m.group(1).split(",")) + "]")
               for name in ("heel_medial", "heel_lateral", "first_metatarsal",
                            "fifth_metatarsal", "toe")]
BAD_SUBJECTS = {
    "contact points in cm": (CENTIMETRES, "contact_points.heel_medial"),
    "toe point in cm": ([(r"^toe = .*$", "toe = [18.5, 1.5, -7.2]")], "contact_points.toe"),
    "heel point above the ankle": ([(r"^heel_lateral = .*$", "heel_lateral = [-0.035, -0.02, "
                                     "0.05]")], "contact_points.heel_lateral"),
    "heel point below the sole": ([(r"^heel_medial = .*$", "heel_medial = [-0.035, 0.02, "
                                    "-0.5]")], "contact_points.heel_medial"),
    "heel point behind the foot": ([(r"^heel_medial = .*$", "heel_medial = [-0.2, 0.02, "
                                     "-0.072]")], "contact_points.heel_medial"),
    "toe point beyond the foot": ([(r"^toe = .*$", "toe = [0.4, 0.015, -0.072]")],
                                  "contact_points.toe"),
    "metatarsal beside the foot": ([(r"^first_metatarsal = .*$", "first_metatarsal = [0.13, "
                                     "0.3, -0.072]")], "contact_points.first_metatarsal"),
    "point at 1e300": ([(r"^toe = .*$", "toe = [1e300, 0.015, -0.072]")], "contact_points.toe"),
    "hip distance in cm": ([(r"^hip_distance = 0\.18", "hip_distance = 18")], "hip_distance"),
    "heel to ankle in cm": ([(r"^heel_to_ankle = 0\.05", "heel_to_ankle = 5.0")],
                            "foot.heel_to_ankle"),
}


@pytest.mark.parametrize("case", sorted(BAD_SUBJECTS))
def test_implausible_subject_lengths_are_refused_by_field(tmp_path, case):
    edits, field = BAD_SUBJECTS[case]
    path = _subject(tmp_path, *edits)
    _refused(lambda: load_subject(path), path, field)


def test_model_writes_no_mjcf_for_contact_points_in_centimetres(tmp_path, capsys):
    path = _subject(tmp_path, *CENTIMETRES)
    mjcf = tmp_path / "body.xml"
    _exit_2(capsys, ["model", str(path), "--mjcf", str(mjcf)], str(path),
            "contact_points.heel_medial")
    assert not mjcf.exists()


def test_points_on_the_edges_of_the_foot_are_accepted(tmp_path):
    """A point may sit right at the heel's or the toe's end, on the sole, at y = -0.0."""
    path = _subject(tmp_path, (r"^heel_medial = .*$", "heel_medial = [-0.05, -0.0, -0.072]"),
                    (r"^toe = .*$", "toe = [0.2, 0.015, -0.072]"))
    assert load_subject(path).contact_points["toe"] == (0.2, 0.015, -0.072)
