"""Input that is well-formed but cannot be right is refused with the reason (exit 2, nothing
written); damaged files give a message, never a traceback; the compile cache never loads a
damaged library; the fall detector sees a body that spins or lies down."""

import json
import re
import shutil

import numpy as np
import pytest

from gaitsim.dynamics import build as build_module
from gaitsim.dynamics import cache as cache_module
from gaitsim.body.subject import default_subject_path, load_subject
from gaitsim.cli import main
from gaitsim.common.errors import InputError
from gaitsim.patterns import DEFAULT_PATTERN
from gaitsim.walking.scenarios import stand
from gaitsim.dynamics import pack_parameters
from gaitsim.walking import Fall

IK = "opensim_subject01_treadmill/subject01_walk1_ik.mot"
DEFAULT = default_subject_path().read_text()


def _exit_2(capsys, argv, *words):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err
    for word in words:
        assert word in err, err
    return err


def test_radians_under_a_degrees_flag_are_refused(tmp_path, capsys, trials):
    lines = (trials / IK).read_text().splitlines()
    end = lines.index("endheader")
    names = lines[end + 1].split("\t")
    angle = [i for i, n in enumerate(names) if n not in ("time", "pelvis_tx", "pelvis_ty",
                                                         "pelvis_tz")]
    rows = []
    for line in lines[end + 2:]:
        v = line.split("\t")
        rows.append("\t".join(f"{np.radians(float(x)):.8f}" if i in angle else x
                              for i, x in enumerate(v)))
    motion = tmp_path / "radians.mot"
    motion.write_text("\n".join(lines[:end + 2] + rows) + "\n")
    out = tmp_path / "p.json"
    _exit_2(capsys, ["fit", str(motion), "--out", str(out)], "inDegrees", "radians")
    assert not out.exists()


def test_a_height_in_centimetres_is_refused(tmp_path, capsys):
    subject = tmp_path / "cm.toml"
    subject.write_text(re.sub(r"^height = 1.75", "height = 175", DEFAULT, flags=re.M))
    _exit_2(capsys, ["model", str(subject)], "height", "metres")
    with pytest.raises(InputError, match="height"):
        load_subject(subject)


def test_a_height_that_disagrees_with_the_legs_is_refused(tmp_path):
    subject = tmp_path / "tall.toml"
    subject.write_text(re.sub(r"^height = 1.75", "height = 2.40", DEFAULT, flags=re.M))
    with pytest.raises(InputError, match="disagrees with the legs"):
        load_subject(subject)


@pytest.mark.parametrize("content", [b"\x00\x01\xff\xfe\x89PNG" * 50,
                                     DEFAULT.encode("utf-16")])
def test_binary_and_utf16_subject_files_exit_2(tmp_path, capsys, content):
    subject = tmp_path / "s.toml"
    subject.write_bytes(content)
    _exit_2(capsys, ["model", str(subject)], str(subject))


def test_a_folder_as_subject_file_exits_2(tmp_path, capsys):
    _exit_2(capsys, ["model", str(tmp_path)], str(tmp_path))


def test_fit_and_walk_take_the_same_harmonics(tmp_path, capsys, trials):
    out = tmp_path / "p.json"
    _exit_2(capsys, ["fit", str(trials / IK), "--harmonics", "13", "--out", str(out)],
            "--harmonics", "12")
    assert not out.exists()
    doc = json.loads(DEFAULT_PATTERN.read_text())
    for name, row in doc["coefficients"].items():
        n = (len(row) - 2) // 2
        doc["coefficients"][name] = row[:2 + n] + [0.0] * 5 + row[2 + n:] + [0.0] * 5
    doc["harmonics"] = 13
    pattern = tmp_path / "thirteen.json"
    pattern.write_text(json.dumps(doc))
    _exit_2(capsys, ["walk", "--pattern", str(pattern), "--out", str(tmp_path / "w")],
            str(pattern), "12")
    assert not (tmp_path / "w").exists()


@pytest.mark.parametrize("change, words", [
    (lambda d: d.update(harmonics=3), ("harmonics", "8")),
    (lambda d: d.update(period_s=True), ("period_s",)),
    (lambda d: d.update(units={"angles": "deg"}), ("units",)),
    (lambda d: d["coefficients"]["hip_flexion_r"].__setitem__(2, 50.0),
     ("hip_flexion_r", "50")),
    (lambda d: d["coefficients"]["lower_trunk_tx"].__setitem__(1, 40.0), ("speed",)),
])
def test_a_pattern_whose_fields_disagree_or_cannot_be_walked_exits_2(tmp_path, capsys, change,
                                                                     words):
    doc = json.loads(DEFAULT_PATTERN.read_text())
    change(doc)
    pattern = tmp_path / "p.json"
    pattern.write_text(json.dumps(doc))
    _exit_2(capsys, ["walk", "--pattern", str(pattern), "--out", str(tmp_path / "w")],
            str(pattern), *words)


def test_a_deeply_nested_pattern_exits_2(tmp_path, capsys):
    pattern = tmp_path / "deep.json"
    pattern.write_text("[" * 200_000 + "]" * 200_000)
    _exit_2(capsys, ["walk", "--pattern", str(pattern), "--out", str(tmp_path / "w")],
            str(pattern))


@pytest.fixture(scope="module")
def results(tmp_path_factory, compiled):
    out = tmp_path_factory.mktemp("validate") / "r"
    assert main(["simulate", "--duration", "0.05", "--out", str(out), "--quiet"]) == 0
    return out


@pytest.mark.parametrize("damage", [
    lambda r: (r / "grf.csv").write_bytes((r / "grf.csv").read_bytes()[:3000]),
    lambda r: (r / "grf.csv").write_text(""),
    lambda r: (r / "summary.json").write_text('{"parameters": {"subject": 3'),
    lambda r: (r / "summary.json").write_text('{"parameters": {"subject": {"name": 1}}}'),
])
def test_validate_on_a_damaged_results_folder_exits_2(tmp_path, capsys, results, trials, damage):
    folder = tmp_path / "r"
    shutil.copytree(results, folder)
    damage(folder)
    grf = trials / "opensim_subject01_treadmill" / "subject01_walk1_grf_15s.mot"
    _exit_2(capsys, ["validate", str(folder), "--grf", str(grf), "--mass", "72.6"],
            str(folder))
    assert not (folder / "grf_validation.json").exists()


def _cached(compiled, tmp_path, monkeypatch):
    """A cache folder holding a copy of the compiled default model, and a counter of builds."""
    monkeypatch.setenv("GAITSIM_CACHE", str(tmp_path))
    shutil.copy(compiled.library, tmp_path / compiled.library.name)
    shutil.copy(compiled.library.with_suffix(".sha256"), tmp_path)
    builds = []

    def fake_build(model, cc, lib):  # the real build takes half a minute: install a good copy
        builds.append(lib)
        shutil.copy(compiled.library, tmp_path / "built.so")
        cache_module.install(tmp_path / "built.so", lib)

    monkeypatch.setattr(build_module, "_build", fake_build)
    return tmp_path / compiled.library.name, builds


@pytest.mark.parametrize("damage", [lambda b: b[: len(b) // 3], lambda b: b"",
                                    lambda b: b[:100] + bytes([b[100] ^ 0xFF]) + b[101:]])
def test_a_damaged_cached_library_is_rebuilt_not_loaded(tmp_path, monkeypatch, compiled,
                                                        damage):
    lib, builds = _cached(compiled, tmp_path, monkeypatch)
    build_module.compile_model(compiled.model)
    assert builds == []  # intact: loaded
    lib.write_bytes(damage(lib.read_bytes()))
    again = build_module.compile_model(compiled.model)
    assert builds == [lib] and lib.read_bytes() == compiled.library.read_bytes()
    x0, params, pattern = stand(compiled.model.subject)
    p = pack_parameters(params, pattern)
    np.testing.assert_array_equal(np.array(again.dae(0.0, x0, [], p, [])[0]),
                                  np.array(compiled.dae(0.0, x0, [], p, [])[0]))


def test_a_cache_path_that_is_a_file_exits_2(tmp_path, capsys, monkeypatch):
    cache = tmp_path / "cache"
    cache.write_text("")
    monkeypatch.setenv("GAITSIM_CACHE", str(cache))
    _exit_2(capsys, ["walk", "--duration", "0.1", "--out", str(tmp_path / "w"), "--quiet"],
            "GAITSIM_CACHE")
    assert not (tmp_path / "w").exists()


def _trunk(n, yaw=0.0, pitch=0.0):
    x = np.zeros((n, 42))
    x[:, 2] = 0.9
    x[:, 3] = np.linspace(0.0, yaw, n)
    x[:, 4] = np.linspace(0.0, pitch, n)
    out = {"landmarks": np.full((n, 3, 3), 1.0), "target": np.zeros((n, 21))}
    return np.linspace(0.0, 1.0, n), x, out


def test_the_fall_detector_ends_a_body_spinning_in_place():
    t, x, out = _trunk(101, yaw=np.radians(1473.0))
    keep, status, message = Fall()(t, x, out)
    assert status == "fell" and "turned" in message
    assert np.degrees(x[keep, 3]) > 60.0 and np.degrees(x[keep - 1, 3]) <= 60.0


def test_the_fall_detector_ends_a_trunk_lying_down_and_spares_an_upright_one():
    t, x, out = _trunk(101, pitch=np.radians(90.0))
    assert "tilted" in Fall()(t, x, out)[2]
    assert Fall()(*_trunk(101, yaw=np.radians(20.0), pitch=np.radians(20.0))) is None
