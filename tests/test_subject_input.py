"""Bad subject files: a clear message naming file and field, exit status 2, nothing written."""

import re

import pytest

from gaitsim.body.subject import default_subject_path, load_subject, scale_subject
from gaitsim.cli import main
from gaitsim.common.errors import InputError

DEFAULT = default_subject_path().read_text()


def _variant(tmp_path, old, new):
    assert re.search(old, DEFAULT, flags=re.M), old
    path = tmp_path / "subject.toml"
    path.write_text(re.sub(old, new, DEFAULT, count=1, flags=re.M))
    return path


CASES = [
    ("missing field", r"^height = 1\.75.*$", "", "height", "missing"),
    ("negative length", r"^length = 0\.435$", "length = -0.435", "segments.thigh.length",
     "positive"),
    ("zero density", r"^density = 1200\.0$", "density = 0", "segments.shank.density", "positive"),
    ("non-positive mass", r"^mass = 72\.0.*$", "mass = -72", "mass", "positive"),
    ("unknown key", r"^hip_distance = 0\.18.*$", "hip_distance = 0.18\nhip_distnce = 0.2",
     "hip_distnce", "unknown"),
    ("nan", r"^ankle_height = 0\.072.*$", "ankle_height = nan", "foot.ankle_height", "finite"),
    ("string", r"^length = 0\.25$", 'length = "long"', "segments.foot.length", "number"),
    ("bad point", r"^toe = .*$", "toe = [0.1, 0.0]", "contact_points.toe", "three"),
    ("mass disagrees", r"^mass = 72\.0.*$", "mass = 80.0", "mass", "disagrees"),
    ("missing segment", r"^\[segments\.shank\]$", "[segments.shin]", "segments.shin", "unknown"),
]


@pytest.mark.parametrize("label,old,new,field,words", CASES, ids=[c[0] for c in CASES])
def test_bad_subject_names_file_and_field(tmp_path, label, old, new, field, words):
    path = _variant(tmp_path, old, new)
    with pytest.raises(InputError) as err:
        load_subject(path)
    assert str(path) in str(err.value)
    assert err.value.where == field
    assert words in str(err.value)


def test_not_toml_and_missing_file(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("height = = 3\n")
    with pytest.raises(InputError, match="not valid TOML"):
        load_subject(bad)
    with pytest.raises(InputError, match="no such file"):
        load_subject(tmp_path / "nowhere.toml")


def test_cli_exit_2_and_nothing_written(tmp_path, capsys):
    path = _variant(tmp_path, r"^length = 0\.435$", "length = -0.435")
    out = tmp_path / "model.bioMod"
    assert main(["model", str(path), "--biomod", str(out)]) == 2
    assert not out.exists()
    folder = tmp_path / "results"
    assert main(["simulate", "--subject", str(path), "--out", str(folder), "--quiet"]) == 2
    assert not folder.exists()
    err = capsys.readouterr().err
    assert str(path) in err and "segments.thigh.length" in err


def test_scaling_rejects_nonsense():
    with pytest.raises(InputError, match="height"):
        scale_subject(load_subject(), -1.0, 70.0)
