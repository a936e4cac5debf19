"""Every script in examples/ runs as a user would run it, and does what it says."""

import json
import subprocess
import sys

import pytest

from conftest import REPO

EXAMPLES = sorted((REPO / "examples").glob("*.py"))


@pytest.mark.acceptance
@pytest.mark.parametrize("script", EXAMPLES, ids=[p.stem for p in EXAMPLES])
def test_example_runs(script, tmp_path, compiled):
    done = subprocess.run([sys.executable, str(script)], cwd=tmp_path, capture_output=True,
                          text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    assert "Traceback" not in done.stderr
    assert done.stdout.strip()
    if script.stem == "scripted_walk":  # 10 s on the built-in subject scaled to 1.60 m 55 kg
        doc = json.loads((tmp_path / "results" / "scripted_walk" / "summary.json").read_text())
        assert doc["status"] == "complete" and doc["t_end"] == 10.0
        assert doc["parameters"]["subject"]["height"] == 1.6
        assert doc["parameters"]["subject"]["mass"] == 55.0
    if script.stem == "own_trial":  # subject11's trial on its own body, the default foot
        doc = json.loads((tmp_path / "results" / "own_trial" / "summary.json").read_text())
        assert doc["status"] == "complete" and doc["t_end"] == 10.0
    if script.stem == "body_height":  # five bodies walked 20 s and drawn
        assert done.stdout.count(": complete,") == 5
        assert (tmp_path / "body_height.png").stat().st_size > 10_000


def test_the_scripted_walk_is_ten_lines_with_no_private_import():
    text = (REPO / "examples" / "scripted_walk.py").read_text()
    code = [line for line in text.split('"""', 2)[2].splitlines() if line.strip()]
    assert len(code) <= 10
    assert all("._" not in line and " _" not in line for line in code if "import" in line)
