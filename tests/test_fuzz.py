"""Every reader fuzzed: the real files mutated (truncated, bytes flipped, inserted, deleted,
lines repeated, numbers made huge or odd, other encodings, deep nesting).  A command either
succeeds or exits 2 with a message naming the file, never a traceback, and then writes nothing;
a pattern that reads is one the walk takes.  500 cases per reader in the full suite (marked
acceptance), 25 in the quick one; derandomised, so that every run sees the same cases.
"""

from __future__ import annotations

import contextlib
import io
import re
import shutil
import tempfile
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from gaitsim.body.subject import default_subject_path
from gaitsim.cli import main, options
from gaitsim.control.support import COMPONENTS
from gaitsim.common.errors import InputError
from gaitsim.patterns import DEFAULT_PATTERN
from gaitsim.patterns.pattern import GaitPattern
from gaitsim.dynamics import ModelParameters, pack_parameters

from conftest import TRIALS

CAMPAIGNS = [pytest.param(500, marks=pytest.mark.acceptance, id="500"), pytest.param(25, id="25")]


def cases(n: int):
    return settings(max_examples=n, deadline=None, derandomize=True, database=None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
ODD_NUMBERS = ["1e308", "-1e400", "nan", "inf", "-0", "0", "1e-320", "99999999999999999999",
               "-7", "true", '"3"', "[]", "{}", ""]
NUMBER = re.compile(rb"-?\d+\.?\d*(?:[eE][-+]?\d+)?")
OVERGROUND = TRIALS / "opensim_rajagopal_subject11_overground"
MOTION = OVERGROUND / "walk_ik_coordinates.mot"
GRF = OVERGROUND / "grf_walk.mot"


@st.composite
def mutated(draw, original: bytes) -> bytes:
    """The file with one to three mutations."""
    data = original
    for _ in range(draw(st.integers(1, 3))):
        kind = draw(st.sampled_from(["truncate", "flip", "insert", "delete", "repeat", "number",
                                     "encoding", "nest"]))
        at = draw(st.integers(0, max(len(data) - 1, 0)))
        if kind == "truncate":
            data = data[:at]
        elif kind == "flip" and data:
            data = data[:at] + bytes([data[at] ^ draw(st.integers(1, 255))]) + data[at + 1:]
        elif kind == "insert":
            data = data[:at] + draw(st.binary(min_size=1, max_size=8)) + data[at:]
        elif kind == "delete":
            data = data[:at] + data[at + draw(st.integers(1, 200)):]
        elif kind == "repeat":
            lines = data.split(b"\n")
            i = draw(st.integers(0, len(lines) - 1))
            data = b"\n".join(lines[:i] + [lines[i]] * draw(st.integers(2, 50)) + lines[i:])
        elif kind == "number":
            numbers = list(NUMBER.finditer(data))
            if numbers:
                m = numbers[draw(st.integers(0, len(numbers) - 1))]
                odd = draw(st.sampled_from(ODD_NUMBERS)).encode()
                data = data[:m.start()] + odd + data[m.end():]
        elif kind == "encoding":
            codec = draw(st.sampled_from(["utf-16", "utf-32", "latin-1"]))
            data = data.decode("utf-8", errors="replace").replace("e", "é").encode(
                codec, errors="replace")
        elif kind == "nest":
            depth = draw(st.sampled_from([10, 1000, 100_000]))
            data = b"[" * depth + data + b"]" * depth
    return data


def _run(argv: list[str], outputs: list[Path], allowed=(0, 2)) -> int:
    """main(argv): 0, or 2 with a message and none of ``outputs`` written; never a traceback
    (validate may also find nothing to compare: 1, with a message)."""
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        try:
            status = main(argv)
        except SystemExit as exit_:  # argparse
            status = exit_.code
    assert status in allowed, err.getvalue()
    if status in (1, 2):
        assert "error" in err.getvalue()
        assert not [p for p in outputs if p.exists()], err.getvalue()
    return status


def _trimmed(path: Path, rows: int) -> bytes:
    """A real file cut after its header and ``rows`` whole data rows (a smaller seed)."""
    lines = path.read_bytes().split(b"\n")
    end = next(i for i, line in enumerate(lines) if line.strip().lower() == b"endheader")
    return b"\n".join(lines[:end + 2 + rows]) + b"\n"


@pytest.mark.parametrize("n", CAMPAIGNS)
def test_subject_reader(n):
    @cases(n)
    @given(data=mutated(default_subject_path().read_bytes()))
    def check(data):
        with tempfile.TemporaryDirectory() as tmp:
            subject, biomod = Path(tmp) / "s.toml", Path(tmp) / "m.bioMod"
            subject.write_bytes(data)
            _run(["model", str(subject), "--biomod", str(biomod)], [biomod])

    check()


@pytest.mark.parametrize("n", CAMPAIGNS)
def test_pattern_reader(n):
    @cases(n)
    @given(data=mutated(DEFAULT_PATTERN.read_bytes()))
    def check(data):
        with tempfile.TemporaryDirectory() as tmp:
            path = Path(tmp) / "p.json"
            path.write_bytes(data)
            try:
                pattern = GaitPattern.from_json(path)
            except InputError as err:
                assert str(path) in str(err)
                return
            pack_parameters(ModelParameters(), pattern)  # what walk does with it

    check()


@pytest.mark.parametrize("n", CAMPAIGNS)
def test_motion_reader(n):
    @cases(n)
    @given(data=mutated(MOTION.read_bytes()))
    def check(data):
        with tempfile.TemporaryDirectory() as tmp:
            motion, out = Path(tmp) / "m.mot", Path(tmp) / "p.json"
            motion.write_bytes(data)
            if _run(["fit", str(motion), "--out", str(out)], [out]) == 0:
                GaitPattern.from_json(out)

    check()


@pytest.mark.parametrize("n", CAMPAIGNS)
def test_force_plate_reader(n):
    @cases(n)
    @given(data=mutated(_trimmed(GRF, 1400)))
    def check(data):
        with tempfile.TemporaryDirectory() as tmp:
            grf, out = Path(tmp) / "g.mot", Path(tmp) / "p.json"
            grf.write_bytes(data)
            if _run(["fit", str(MOTION), "--grf", str(grf), "--out", str(out)], [out]) == 0:
                GaitPattern.from_json(out)

    check()


@pytest.fixture(scope="module")
def results(tmp_path_factory, compiled):
    out = tmp_path_factory.mktemp("fuzz") / "r"
    assert main(["simulate", "--duration", "0.3", "--out", str(out), "--quiet"]) == 0
    return out


@pytest.mark.parametrize("n", CAMPAIGNS)
@pytest.mark.parametrize("name", ["grf.csv", "summary.json"])
def test_results_folder_reader(results, name, n, tmp_path):
    """validate reads a results folder's grf.csv and summary.json (against the first 2.3 s of
    subject01's plates: the reading, not the comparison, is fuzzed)."""
    plates = tmp_path / "plates.mot"
    plates.write_bytes(_trimmed(TRIALS / "opensim_subject01_treadmill" /
                                "subject01_walk1_grf_15s.mot", 1400))

    @cases(n)
    @given(data=mutated((results / name).read_bytes()))
    def check(data):
        with tempfile.TemporaryDirectory() as tmp:
            folder = Path(tmp) / "r"
            shutil.copytree(results, folder)
            (folder / name).write_bytes(data)
            written = [folder / "grf_validation.json", folder / "grf_validation.png"]
            _run(["validate", str(folder), "--grf", str(plates), "--mass", "72.6"], written,
                 allowed=(0, 1, 2))

    check()


OPTIONS = {"--height": st.floats(allow_nan=True, allow_infinity=True),
           "--mass": st.floats(allow_nan=True, allow_infinity=True),
           "--duration": st.sampled_from(["0", "-1", "nan", "inf", "1e400", "x", ""]),
           "--rtol": st.sampled_from(["0", "-1", "nan", "1", "1e-30", "x"]),
           "--max-step": st.sampled_from(["0", "-1", "nan", "1e9", "x"]),
           "--support": st.text(max_size=12)}


def _valid_support(text: str) -> bool:
    try:
        names = options.support(text)
    except InputError:
        return False
    return not text.startswith("-") and all(n in COMPONENTS for n in names)


@pytest.mark.parametrize("n", CAMPAIGNS)
def test_walk_options(n):
    """Out-of-range options exit 2 naming the option, before anything is built; in-range
    ones are left to the other tests (they would walk)."""
    plausible = {"--height": lambda v: 0.5 <= v <= 2.5, "--mass": lambda v: 10 <= v <= 300,
                 "--support": _valid_support}

    @cases(n)
    @given(option=st.sampled_from(sorted(OPTIONS)), data=st.data())
    def check(option, data):
        value = data.draw(OPTIONS[option])
        text = repr(value) if isinstance(value, float) else value
        if option in plausible and plausible[option](value):
            return
        with tempfile.TemporaryDirectory() as tmp:
            out = Path(tmp) / "w"
            assert _run(["walk", option, text, "--out", str(out), "--quiet"], [out]) == 2

    check()
