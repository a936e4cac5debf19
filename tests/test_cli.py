"""The command line: Table 1, and a results folder that is complete and reproducible."""

import json

import numpy as np

from gaitsim.cli import EXIT_FAILED, main

FILES = {"states.csv", "grf.csv", "points.csv", "torques.csv", "coordinates.mot", "grf.mot",
         "summary.json", "model.bioMod", "grf.png"}


def test_model_prints_table1(capsys, tmp_path):
    out = tmp_path / "m.bioMod"
    assert main(["model", "--biomod", str(out)]) == 0
    text = capsys.readouterr().out
    assert "39.794" in text and "7.448" in text and "9.228e-01" in text
    assert out.read_text().startswith("version 4")


def test_scaled_model(capsys):
    assert main(["model", "--height", "1.9", "--mass", "95"]) == 0
    assert "(segments 95.00)" in capsys.readouterr().out


def test_stand_results_folder_reproducible(tmp_path, compiled):
    folders = [tmp_path / "a", tmp_path / "b"]
    for folder in folders:
        assert main(["simulate", "--duration", "0.3", "--out", str(folder), "--quiet"]) == 0
    assert {p.name for p in folders[0].iterdir()} == FILES
    for name in FILES:
        assert (folders[0] / name).read_bytes() == (folders[1] / name).read_bytes(), name
    summary = json.loads((folders[0] / "summary.json").read_text())
    assert summary["status"] == "complete" and summary["samples"] == 301
    assert summary["parameters"]["model"]["contact"]["k"] == 1.5e4
    header = (folders[0] / "grf.csv").read_text().splitlines()[0]
    assert header.startswith("time,r_Fx,r_Fy,r_Fz,r_COPx,r_COPy,l_Fx")


def test_rerun_replaces_folder_atomically(tmp_path, compiled):
    folder = tmp_path / "r"
    folder.mkdir()
    (folder / "stale.txt").write_text("old")
    assert main(["simulate", "--duration", "0.05", "--out", str(folder), "--quiet"]) == 0
    assert not (folder / "stale.txt").exists()
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]


def test_walk_writes_summary_and_plots(tmp_path, compiled, shared_data):
    out = tmp_path / "walk"
    assert main(["walk", "--duration", "3", "--out", str(out), "--quiet"]) == 0
    names = {p.name for p in out.iterdir()}
    assert {"hip_flexion.png", "grf.png", "summary.json", "grf.csv"} <= names
    walk = json.loads((out / "summary.json").read_text())["walk"]
    assert walk["status"] == "complete" and walk["strides"] >= 1
    assert set(walk["supporting_effort"]) == {"x", "y", "z", "yaw", "pitch", "roll"}
    grf = shared_data / "opensim_subject01_treadmill" / "subject01_walk1_grf_15s.mot"
    assert main(["validate", str(out), "--grf", str(grf), "--mass", "72.6", "--skip", "1.0"]) == 0
    feet = json.loads((out / "grf_validation.json").read_text())["feet"]
    assert feet["r"]["pearson_r"] > 0.7 and feet["l"]["pearson_r"] > 0.7


def test_walk_bad_support_name_exits_2(tmp_path, capsys):
    out = tmp_path / "w"
    assert main(["walk", "--support", "x,sideways", "--out", str(out), "--quiet"]) == 2
    assert not out.exists()
    assert "--support" in capsys.readouterr().err


def test_bad_duration_exits_2(tmp_path, compiled):
    out = tmp_path / "r"
    assert main(["simulate", "--duration", "-1", "--out", str(out), "--quiet"]) == 2
    assert main(["walk", "--duration", "nan", "--out", str(out), "--quiet"]) == 2
    assert not out.exists()


def test_walk_without_any_support_ends_with_its_results(tmp_path, compiled, capsys):
    """--support none: all six components off; the walk does not yet stay up (docs/walking.md),
    and it ends within seconds with what happened and the results up to then."""
    out = tmp_path / "free"
    code = main(["walk", "--support", "none", "--duration", "3", "--out", str(out), "--quiet"])
    walk = json.loads((out / "summary.json").read_text())["walk"]
    assert code == EXIT_FAILED and walk["status"] in ("fell", "failed")
    assert all(v["rms"] == 0.0 for v in walk["supporting_effort"].values())
    states = np.genfromtxt(out / "states.csv", delimiter=",", names=True)
    assert 1.0 < states["time"][-1] < 3.0
    assert "t = " in capsys.readouterr().err


def test_walk_empty_support_list_exits_2(tmp_path):
    assert main(["walk", "--support", ",", "--out", str(tmp_path / "w"), "--quiet"]) == 2
