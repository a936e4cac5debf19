"""Output never destroys what gaitsim did not write, and an unwritable output is refused before
any work (outputs.py)."""

import json

import pytest

from gaitsim.cli import main
from gaitsim.common.outputs import MARKER

QUICK = ["--duration", "0.05", "--quiet"]


def _tree(folder):
    return sorted((str(p.relative_to(folder)), p.read_bytes() if p.is_file() else b"")
                  for p in folder.rglob("*"))


def _refused(capsys, argv, option, folder):
    before = _tree(folder)
    assert main(argv) == 2
    assert option in capsys.readouterr().err
    assert _tree(folder) == before


def test_out_onto_a_file_is_refused_and_the_file_kept(tmp_path, capsys):
    notes = tmp_path / "notes.txt"
    notes.write_text("my notes\n")
    _refused(capsys, ["walk", "--out", str(notes), *QUICK], "--out", tmp_path)


@pytest.mark.parametrize("where", [".", ".."])
def test_out_onto_the_current_or_parent_folder_is_refused(tmp_path, capsys, monkeypatch, where):
    inner = tmp_path / "work"
    inner.mkdir()
    (inner / "data.csv").write_text("1,2\n")
    (tmp_path / "thesis.tex").write_text("\\begin{document}\n")
    monkeypatch.chdir(inner)
    _refused(capsys, ["simulate", "--out", where, *QUICK], "--out", tmp_path)


def test_out_onto_a_users_folder_is_refused(tmp_path, capsys):
    mine = tmp_path / "mine"
    (mine / "sub").mkdir(parents=True)
    (mine / "sub" / "a.txt").write_text("a")
    _refused(capsys, ["walk", "--out", str(mine), *QUICK], "--out", tmp_path)


def test_a_results_folder_with_a_users_file_added_is_refused(tmp_path, capsys, compiled):
    out = tmp_path / "r"
    assert main(["simulate", "--out", str(out), *QUICK]) == 0
    (out / "my_analysis.py").write_text("print('mine')\n")
    _refused(capsys, ["simulate", "--out", str(out), *QUICK], "--out", tmp_path)


def test_a_results_folder_is_replaced_by_the_next_run(tmp_path, compiled):
    out = tmp_path / "r"
    assert main(["simulate", "--out", str(out), "--duration", "0.1", "--quiet"]) == 0
    assert main(["simulate", "--out", str(out), *QUICK]) == 0
    doc = json.loads((out / "summary.json").read_text())
    assert doc["t_end"] == pytest.approx(0.05) and doc["status"] == "complete"
    listed = set(json.loads((out / MARKER).read_text())["files"])
    assert {p.name for p in out.iterdir()} - {MARKER} <= listed
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]


def test_an_empty_folder_may_become_a_results_folder(tmp_path, compiled):
    out = tmp_path / "empty"
    out.mkdir()
    assert main(["simulate", "--out", str(out), *QUICK]) == 0
    assert (out / MARKER).is_file()


@pytest.mark.parametrize("command", [["walk"], ["simulate"]])
def test_an_unwritable_out_is_refused_before_the_run(tmp_path, capsys, command):
    blocker = tmp_path / "file"
    blocker.write_text("")
    _refused(capsys, [*command, "--out", str(blocker / "sub"), *QUICK], "--out", tmp_path)
    assert main([*command, "--out", "/proc/gaitsim-results", *QUICK]) == 2
    assert "--out" in capsys.readouterr().err


def test_fit_report_dir_under_a_file_is_refused_before_writing_the_pattern(tmp_path, capsys,
                                                                          trials):
    blocker = tmp_path / "file"
    blocker.write_text("")
    motion = trials / "opensim_subject01_treadmill" / "subject01_walk1_ik.mot"
    _refused(capsys, ["fit", str(motion), "--out", str(tmp_path / "p.json"),
                      "--report-dir", str(blocker / "sub")], "--report-dir", tmp_path)


def test_fit_will_not_overwrite_a_file_it_did_not_write(tmp_path, capsys, trials):
    mine = tmp_path / "pattern.json"
    mine.write_text('{"my": "own json"}\n')
    motion = trials / "opensim_subject01_treadmill" / "subject01_walk1_ik.mot"
    _refused(capsys, ["fit", str(motion), "--out", str(mine)], "--out", tmp_path)


def test_tune_checks_its_output_before_the_search(tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("")
    _refused(capsys, ["tune", "--out", str(blocker / "gains.json")], "--out", tmp_path)
    mine = tmp_path / "gains.json"
    mine.write_text("{}\n")
    _refused(capsys, ["tune", "--out", str(mine)], "--out", tmp_path)


@pytest.mark.parametrize("workers", ["-3", "0"])
def test_tune_workers_must_be_positive(tmp_path, capsys, workers):
    _refused(capsys, ["tune", "--workers", workers, "--out", str(tmp_path / "g.json")],
             "--workers", tmp_path)


def test_model_biomod_onto_a_folder_or_a_users_file_is_refused(tmp_path, capsys):
    _refused(capsys, ["model", "--biomod", str(tmp_path)], "--biomod", tmp_path)
    mine = tmp_path / "mine.bioMod"
    mine.write_text("version 4\n// my hand-made model\n")
    _refused(capsys, ["model", "--biomod", str(mine)], "--biomod", tmp_path)
    ours = tmp_path / "ours.bioMod"
    assert main(["model", "--biomod", str(ours)]) == 0
    assert main(["model", "--biomod", str(ours), "--height", "1.6", "--mass", "60"]) == 0
