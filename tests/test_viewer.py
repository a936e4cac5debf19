"""The interactive viewer (viz/viewer.py): one self-contained page per results folder, opened
in a real headless browser (Debian's chromium-headless-shell, installed by .ci/run): it runs
without errors, draws the model, and moving its time slider moves the body."""

import os
import re
import shutil
import subprocess

import numpy as np
import pytest
from PIL import Image

from gaitsim.cli import main

BROWSER = shutil.which("chromium-headless-shell") or shutil.which("chromium")
BLUE = np.array([0x1F, 0x77, 0xB4])  # the right leg's colour in the page


@pytest.fixture(scope="module")
def page(tmp_path_factory, compiled):
    out = tmp_path_factory.mktemp("viewer") / "walk"
    assert main(["walk", "--duration", "2.0", "--out", str(out), "--quiet"]) == 0
    return out / "viewer.html"


def _browser():
    if BROWSER is None:
        if os.environ.get("CI"):
            pytest.fail("CI needs a headless chromium: .ci/run installs chromium-headless-shell")
        pytest.skip("no headless chromium (apt-get install chromium-headless-shell)")
    return BROWSER


def _run(page, *args, at):
    flags = ["--no-sandbox", "--disable-gpu", "--window-size=940,900",
             "--virtual-time-budget=3000", "--enable-logging=stderr", "--v=0"]
    return subprocess.run([_browser(), *flags, *args, f"file://{page}#t={at}"],
                          capture_output=True, text=True, timeout=120)


def test_the_page_is_self_contained(page):
    text = page.read_text()
    assert "http://" not in text.replace("http://www.w3.org", "")
    assert "https://" not in text and "<script src" not in text
    assert "viewer.html" in (page.parent / ".gaitsim").read_text()


def test_the_page_runs_draws_the_model_and_follows_the_time(page, tmp_path):
    dom = _run(page, "--dump-dom", at=1.0)
    assert dom.returncode == 0, dom.stderr[-2000:]
    assert "Uncaught" not in dom.stderr and "CONSOLE" not in dom.stderr, dom.stderr[-2000:]
    assert re.search(r'data-frame="(\d+)"', dom.stdout).group(1) == "100"  # 1.0 s at 100 Hz
    moved = _run(page, "--dump-dom", at="0.2&slider=150")
    assert re.search(r'data-frame="(\d+)"', moved.stdout).group(1) == "150"  # the slider's
    shots = []
    for k, at in enumerate(("0.5", "0.5&slider=150")):
        path = tmp_path / f"shot{k}.png"
        done = _run(page, f"--screenshot={path}", at=at)
        assert done.returncode == 0 and path.is_file(), done.stderr[-2000:]
        shots.append(np.asarray(Image.open(path).convert("RGB"), dtype=int)[:560])
    for shot in shots:
        assert shot.std() > 10.0  # not blank
        right_leg = np.all(np.abs(shot - BLUE) < 40, axis=2).sum()
        assert right_leg > 200  # pixels of the right leg's frusta (482 and 749 measured)
    assert np.mean(np.any(shots[0] != shots[1], axis=2)) > 0.005  # the body moved
