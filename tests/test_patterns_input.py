"""Reading measurements: formats, traps of the real files, and every bad input named precisely
(file and line or column) with exit status 2 and nothing written."""

from __future__ import annotations

import argparse
import json

import numpy as np
import pytest

from gaitsim.body.skeleton import COORDINATES
from gaitsim.common.errors import InputError
from gaitsim.cli.fit import GROUND_JSON, RESIDUALS_CSV, RESIDUALS_PNG, add_parser, run
from gaitsim.patterns.measurements import read_table
from gaitsim.patterns.opensim import to_gaitsim
from gaitsim.patterns.trial import fit_trial

TREADMILL = "opensim_subject01_treadmill"
IK = f"{TREADMILL}/subject01_walk1_ik.mot"
GRF = f"{TREADMILL}/subject01_walk1_grf_15s.mot"
RRA = f"{TREADMILL}/subject01_walk1_RRA_Kinematics_q.sto"
NAMES_LINE = 11  # in subject01_walk1_ik.mot: 10 header lines, then the names


def parse(*argv: str) -> argparse.Namespace:
    parser = argparse.ArgumentParser(prog="gaitsim")
    add_parser(parser.add_subparsers())
    return parser.parse_args(["fit", *argv])


@pytest.fixture
def ik_lines(trials):
    return (trials / IK).read_text().splitlines()


def write(tmp_path, name, lines):
    path = tmp_path / name
    path.write_text("\n".join(lines) + "\n")
    return path


def drop_column(lines, name):
    k = lines[NAMES_LINE - 1].split("\t").index(name)
    head, body = lines[:NAMES_LINE - 1], lines[NAMES_LINE - 1:]
    head = [h.replace("nColumns=24", "nColumns=23") for h in head]
    return head + ["\t".join(f for i, f in enumerate(line.split("\t")) if i != k)
                   for line in body]


def set_field(lines, line, column, text):
    out = list(lines)
    fields = out[line - 1].split("\t")
    k = lines[NAMES_LINE - 1].split("\t").index(column)
    fields[k] = text
    out[line - 1] = "\t".join(fields)
    return out


def shorter(lines, last_time):
    """Header (with its row count fixed) and the rows up to last_time (s)."""
    rows = [r for r in lines[NAMES_LINE:] if float(r.split("\t")[0]) <= last_time]
    head = [f"nRows={len(rows)}" if h.startswith("nRows") else h for h in lines[:NAMES_LINE]]
    return head + rows


BAD_MOTIONS = {
    "no endheader": (lambda ls: [x for x in ls if x != "endheader"], "endheader", "line "),
    "bad inDegrees": (lambda ls: [x.replace("=yes", "=maybe") for x in ls], "inDegrees",
                      "line 5"),
    "missing column": (lambda ls: drop_column(ls, "knee_angle_r"), "missing column 'knee_angle_r'",
                       f"line {NAMES_LINE}"),
    "NaN": (lambda ls: set_field(ls, 20, "hip_flexion_r", "nan"), "not a finite number",
            "line 20, column 'hip_flexion_r'"),
    "not a number": (lambda ls: set_field(ls, 21, "ankle_angle_l", "1.2.3"), "as a number",
                     "line 21, column 'ankle_angle_l'"),
    "short row": (lambda ls: ls[:29] + [ls[29].rsplit("\t", 1)[0]] + ls[30:], "24 columns",
                  "line 30"),
    "time repeats": (lambda ls: set_field(ls, 40, "time", ls[38].split("\t")[0]),
                     "time does not increase", "line 40, column 'time'"),
    "time goes back": (lambda ls: set_field(ls, 41, "time", "0.6"), "time does not increase",
                       "line 41, column 'time'"),
    "less than a step": (lambda ls: shorter(ls, 1.0), "less than one step", "lines 12-"),
}


@pytest.mark.parametrize("case", sorted(BAD_MOTIONS))
def test_bad_motion_files_are_named_by_file_and_line_or_column(tmp_path, trials, ik_lines,
                                                              case):
    edit, message, where = BAD_MOTIONS[case]
    motion = write(tmp_path, "bad.mot", edit(ik_lines))
    with pytest.raises(InputError) as err:
        fit_trial(motion, trials / GRF)
    assert err.value.file == str(motion)
    assert message in err.value.reason and err.value.where.startswith(where)
    _assert_exit_2_and_nothing_written(tmp_path, motion, "--grf", str(trials / GRF))


def test_unknown_coordinate_set_is_refused(tmp_path):
    motion = write(tmp_path, "angles.csv", ["time,hip,knee"] +
                   [f"{t:.2f},{np.sin(t):.4f},{np.cos(t):.4f}" for t in np.arange(0, 5, 0.01)])
    with pytest.raises(InputError) as err:
        fit_trial(motion)
    assert "unknown coordinate set" in err.value.reason and err.value.where == "line 1"
    _assert_exit_2_and_nothing_written(tmp_path, motion)


def test_a_force_file_without_a_foot_is_refused(tmp_path, trials):
    lines = (trials / GRF).read_text().splitlines()
    grf = write(tmp_path, "grf.mot", [x.replace("left_foot", "other_foot") for x in lines])
    with pytest.raises(InputError) as err:
        fit_trial(trials / IK, grf)
    assert "left-foot force column" in err.value.reason
    assert err.value.file == str(grf) and err.value.where == "line 6"
    _assert_exit_2_and_nothing_written(tmp_path, trials / IK, "--grf", str(grf))


@pytest.mark.parametrize("option, value", [("--harmonics", "0"), ("--harmonics", "40"),
                                           ("--belt-speed", "-1"), ("--belt-speed", "nan")])
def test_bad_options_are_named(tmp_path, trials, option, value):
    _assert_exit_2_and_nothing_written(tmp_path, trials / IK, option, value)
    args = parse(str(trials / IK), option, value)
    with pytest.raises(InputError) as err:
        fit_trial(args.motion, None, args.harmonics, args.belt_speed)
    assert err.value.where == option


def test_a_missing_file_is_an_input_error(tmp_path):
    _assert_exit_2_and_nothing_written(tmp_path, tmp_path / "none.mot")


def _assert_exit_2_and_nothing_written(tmp_path, motion, *options):
    out, reports = tmp_path / "out" / "p.json", tmp_path / "out" / "report"
    out.parent.mkdir(exist_ok=True)
    args = parse(str(motion), *options, "--out", str(out), "--report-dir", str(reports))
    assert run(args) == 2
    assert list(out.parent.iterdir()) == []


def test_csv_with_named_columns_gives_the_same_pattern(tmp_path, trials, ik_lines):
    rows = [",".join(line.split()) for line in ik_lines[NAMES_LINE - 1:]]
    csv = write(tmp_path, "ik.csv", ["# inDegrees=yes"] + rows)
    grf = trials / GRF
    a, b = fit_trial(csv, grf).pattern, fit_trial(trials / IK, grf).pattern
    np.testing.assert_array_equal(a.coefficients, b.coefficients)


def test_state_path_names_and_trailing_tabs_are_read(trials):
    rra = read_table(trials / "opensim_rajagopal_subject11_overground"
                     / "walk_rra_coordinates.sto")
    assert "knee_angle_r" in rra.columns and "pelvis_tilt" in rra.columns
    grf = read_table(trials / GRF)  # rows end in a tab
    assert len(grf.columns) == 18


def test_a_header_claiming_radians_for_degrees_is_read_as_degrees(trials):
    """subject01's RRA file says inDegrees=no, yet its angles are degrees (README)."""
    rra = to_gaitsim(read_table(trials / RRA))
    ik = to_gaitsim(read_table(trials / IK))
    assert any("read as degrees" in note for note in rra.notes)
    hip = 7  # hip_flexion_r
    assert abs(np.ptp(rra.q[:, hip]) - np.ptp(ik.q[:, hip])) < np.radians(3)


def test_rounded_600_hz_time_stamps_are_restored_to_their_grid(trials):
    """The GRF stamps are rounded to 4 decimals (dt shows as 0.0016 or 0.0017 s)."""
    table = read_table(trials / GRF)
    np.testing.assert_allclose(np.diff(table.time), 1 / 600, rtol=1e-4)
    assert table.time[0] == 0.0


def test_a_successful_fit_writes_pattern_table_and_plot(tmp_path, trials, capsys):
    out, reports = tmp_path / "p.json", tmp_path / "report"
    assert run(parse(str(trials / IK), "--grf", str(trials / GRF), "--out", str(out),
                     "--report-dir", str(reports))) == 0
    assert out.is_file() and (reports / RESIDUALS_CSV).is_file()
    assert (reports / RESIDUALS_PNG).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    printed = capsys.readouterr().out
    assert "hip_flexion_r" in printed and "neutral (no data)" in printed
    ground = json.loads((reports / GROUND_JSON).read_text())
    assert len(ground["plates_force_harmonics_bw"]) == len(ground["implied_force_harmonics_bw"])
    assert "the trial's force plates, by harmonic of the step frequency" in printed


def test_bad_output_places_are_refused(tmp_path, trials):
    motion = str(trials / IK)
    (tmp_path / "file").write_text("")
    assert run(parse(motion, "--out", str(tmp_path / "file" / "p.json"))) == 2
    assert run(parse(motion, "--out", str(tmp_path))) == 2
    assert run(parse(motion, "--out", str(tmp_path / "p.json"), "--report-dir",
                     str(tmp_path / "file"))) == 2
    assert sorted(p.name for p in tmp_path.iterdir()) == ["file"]


def test_a_wrong_row_count_is_read_by_the_contents_with_a_warning(tmp_path, trials, capsys):
    """nRows says 300, the file holds 211 complete rows: fitted, with a warning naming the file
    and line; the same file with its last row cut is refused."""
    lines = (trials / IK).read_text().splitlines()
    wrong = tmp_path / "wrong.mot"
    wrong.write_text("\n".join(x.replace("nRows=211", "nRows=300") for x in lines) + "\n")
    out = tmp_path / "p.json"
    assert run(parse(str(wrong), "--out", str(out))) == 0
    err = capsys.readouterr().err
    assert f"warning: {wrong}: line 3: the header states 300 data rows" in err
    assert out.exists()
    cut = tmp_path / "cut.mot"
    cut.write_text("\n".join(lines[:-1] + [lines[-1][:40]]) + "\n")
    (tmp_path / "c").mkdir()
    _assert_exit_2_and_nothing_written(tmp_path / "c", cut)


def test_a_rajagopal_knee_without_its_beta_column_still_flexes_positive(tmp_path, trials):
    """Models made from Rajagopal's (OpenCap's Lai-Uhlrich) drop knee_angle_beta: their knee,
    flexing positive, is told from gait2392's by its sign, and maps as Rajagopal's does."""
    path = trials / "opensim_rajagopal_subject11_overground/walk_ik_coordinates.mot"
    lines = path.read_text().splitlines()
    names = next(i for i, line in enumerate(lines) if line.startswith("time"))
    lines[names] = lines[names].replace("knee_angle_r_beta", "beta_r").replace(
        "knee_angle_l_beta", "beta_l")
    with_beta = to_gaitsim(read_table(path))
    without = to_gaitsim(read_table(write(tmp_path, "no_beta.mot", lines)))
    knee = COORDINATES.index("knee_flexion_r")
    assert with_beta.coordinate_set == "rajagopal"
    assert without.coordinate_set.startswith("rajagopal (no knee_angle_beta")
    assert np.array_equal(without.q, with_beta.q) and np.degrees(without.q[:, knee].max()) > 60
    gait2392 = to_gaitsim(read_table(trials / IK))
    assert gait2392.coordinate_set == "gait2392" and np.degrees(gait2392.q[:, knee].max()) > 60


def test_a_blank_line_after_endheader_is_skipped(tmp_path, ik_lines):
    """SIMM's older header leaves a blank line between 'endheader' and the names: the table
    reads as without it, its rows counted from the names line."""
    end = next(i for i, line in enumerate(ik_lines) if line.strip() == "endheader")
    spaced = write(tmp_path, "spaced.mot", ik_lines[:end + 1] + ["", "  "] + ik_lines[end + 1:])
    plain, table = read_table(write(tmp_path, "plain.mot", ik_lines)), read_table(spaced)
    assert np.array_equal(table.time, plain.time) and table.columns.keys() == plain.columns.keys()
    assert table.names_line == plain.names_line + 2
    bare = write(tmp_path, "bare.mot", ik_lines[:end + 1] + [""])
    with pytest.raises(InputError, match="no line of column names after 'endheader'"):
        read_table(bare)
