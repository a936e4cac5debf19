"""The compiled model's build and cache under faults: a compile interrupted by SIGINT or
SIGTERM, the cached library truncated under a running walk, a directory in its place, an
empty $GAITSIM_CACHE, a library damaged before the start."""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from gaitsim.body.subject import load_subject
from gaitsim.common.errors import InputError
from gaitsim.dynamics import Model, build, pack_parameters
from gaitsim.dynamics import cache as cache_module
from gaitsim.walking.scenarios import stand

GAITSIM = Path(sys.executable).with_name("gaitsim")
COMPILERS = {"gcc", "cc", "cc1", "as", "collect2", "ld"}


@pytest.fixture(scope="module")
def model():
    return Model(load_subject())


@pytest.fixture(scope="module")
def shared_cache(model, tmp_path_factory):
    """This module's cache folder, seeded from the user's cache when it has the library."""
    folder = tmp_path_factory.mktemp("cache")
    user = cache_module.cache_dir() / f"gaitsim_{build.cache_key(model)}.so"
    if cache_module.intact(user):
        for suffix in (".so", ".sha256"):
            shutil.copy(user.with_suffix(suffix), folder)
    return folder


@pytest.fixture
def cache(model, shared_cache, tmp_path):
    """A copy of a cache holding the default model's library, free to damage: built once
    for the module (again only if the sources changed since, as they do under editing)."""
    with pytest.MonkeyPatch.context() as patch:
        patch.setenv("GAITSIM_CACHE", str(shared_cache))
        build.compile_model(model)
    folder = tmp_path / "cache"
    shutil.copytree(shared_cache, folder)
    return folder


@pytest.fixture
def own_cache(cache, monkeypatch):
    """That copy as $GAITSIM_CACHE."""
    monkeypatch.setenv("GAITSIM_CACHE", str(cache))
    return cache


def _environment(cache: Path) -> dict:
    return {**os.environ, "GAITSIM_CACHE": str(cache)}


def _processes() -> dict[int, tuple[int, str, str]]:
    """Every process: pid -> (parent pid, command name, state)."""
    table = {}
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            stat = (entry / "stat").read_text()
        except (OSError, ValueError):
            continue
        name = stat[stat.index("(") + 1:stat.rindex(")")]
        state, ppid = stat[stat.rindex(")") + 2:].split()[:2]
        table[int(entry.name)] = (int(ppid), name, state)
    return table


def _descendants(pid: int) -> dict[int, str]:
    """The processes descended from pid: pid -> command name."""
    table, found, todo = _processes(), {}, [pid]
    while todo:
        parent = todo.pop()
        for child, (ppid, name, _) in table.items():
            if ppid == parent and child not in found:
                found[child] = name
                todo.append(child)
    return found


def _running(pids) -> list[int]:
    """Those of pids still alive (a zombie is not: it uses nothing)."""
    table = _processes()
    return [p for p in pids if p in table and table[p][2] not in ("Z", "X")]


def _wait_for(condition, timeout: float, what: str):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        value = condition()
        if value:
            return value
        time.sleep(0.02)
    pytest.fail(f"timed out waiting for {what}")


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM])
def test_an_interrupted_compile_kills_the_compiler_and_leaves_no_library(tmp_path, signum):
    """A signal to gaitsim (not to its process group) while gcc compiles the model: the
    compilers die with it, the cache holds no library, and the command exits 128 + signal
    without a traceback."""
    cache = tmp_path / "cache"
    walk = subprocess.Popen([str(GAITSIM), "walk", "--duration", "0.1", "--quiet", "--out",
                             str(tmp_path / "walk")], env=_environment(cache),
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        _wait_for(lambda: "cc1" in _descendants(walk.pid).values(), 120, "cc1 to start")
        compilers = [p for p, name in _descendants(walk.pid).items() if name in COMPILERS]
        walk.send_signal(signum)
        _, stderr = walk.communicate(timeout=60)
    finally:
        walk.kill()
        walk.wait()
    assert walk.returncode == 128 + signum, stderr
    assert "Traceback" not in stderr and "Exception ignored" not in stderr, stderr
    assert f"interrupted by {signum.name}" in stderr
    time.sleep(0.5)  # SIGKILL is delivered at once, but let the kernel tear them down
    assert _running(compilers) == []
    assert sorted(p.suffix for p in cache.iterdir()) == [".lock"]
    assert not (tmp_path / "walk").exists()


def test_a_walk_survives_its_cached_library_being_truncated(cache, tmp_path):
    """The walk runs on a private copy of the cached library: truncating the cache's file
    (a user clearing it, another version installing) cannot crash it with SIGBUS."""
    own, out = cache, tmp_path / "walk"
    walk = subprocess.Popen([str(GAITSIM), "walk", "--duration", "20", "--quiet", "--out",
                             str(out)], env=_environment(own),
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        states = out / "states.csv"
        _wait_for(lambda: states.is_file() and states.read_text().count("\n") > 2, 120,
                  "the walk to integrate its first chunk")
        walk.send_signal(signal.SIGSTOP)  # the truncation lands in the middle of the walk
        truncated = list(own.glob("gaitsim_*.so"))
        for lib in truncated:
            os.truncate(lib, 0)
        walk.send_signal(signal.SIGCONT)
        _, stderr = walk.communicate(timeout=120)
    finally:
        walk.kill()
        walk.wait()
    assert truncated
    assert walk.returncode == 0, stderr
    assert '"status": "complete"' in (out / "summary.json").read_text()


def test_a_library_damaged_before_the_start_is_rebuilt_and_the_copy_loaded_is_removed(
        model, own_cache, monkeypatch):
    """A truncated library fails its digest and is rebuilt, never loaded; the private copy
    that is loaded leaves no file behind, in the cache or in the temporary folder."""
    lib = own_cache / f"gaitsim_{build.cache_key(model)}.so"
    good = lib.read_bytes()
    builds = []

    def fake_build(model, cc, target):  # the real build takes 15 s: install a good copy
        builds.append(target)
        (own_cache / "built.so").write_bytes(good)
        cache_module.install(own_cache / "built.so", target)

    monkeypatch.setattr(build, "_build", fake_build)
    lib.write_bytes(good[: len(good) // 2])
    temporary = set(Path(os.environ.get("TMPDIR", "/tmp")).iterdir())
    compiled = build.compile_model(model)
    assert builds == [lib] and lib.read_bytes() == good
    assert sorted(p.name for p in own_cache.iterdir()) == [lib.stem + s for s in
                                                           (".lock", ".sha256", ".so")]
    assert set(Path(os.environ.get("TMPDIR", "/tmp")).iterdir()) <= temporary
    x0, params, pattern = stand(model.subject)
    ode = np.array(compiled.dae(0.0, x0, [], pack_parameters(params, pattern), [])[0])
    assert np.all(np.isfinite(ode))
    jac = compiled.jacobian()(0.0, x0, [], pack_parameters(params, pattern), [], ode, [], [],
                              [])[1]
    assert np.all(np.isfinite(np.array(jac)))


@pytest.mark.parametrize("suffix", [".so", ".sha256", ".lock"])
def test_a_directory_in_place_of_a_cache_entry_is_refused_before_compiling(
        model, tmp_path, monkeypatch, suffix):
    """A directory where the library (or its digest, or its lock) belongs is not gaitsim's:
    refused with its path named, before any compile, and left as it is."""
    monkeypatch.setenv("GAITSIM_CACHE", str(tmp_path))
    entry = tmp_path / f"gaitsim_{build.cache_key(model)}{suffix}"
    (entry / "yours").mkdir(parents=True)
    monkeypatch.setattr(build, "_build", lambda *a: pytest.fail("compiled"))
    with pytest.raises(InputError, match=str(entry)):
        build.compile_model(model)
    assert [p.name for p in entry.iterdir()] == ["yours"]


def test_a_directory_in_place_of_the_library_exits_2(model, tmp_path):
    """The same through the command line: exit 2, the path named, no traceback."""
    (tmp_path / f"gaitsim_{build.cache_key(model)}.so").mkdir()
    done = subprocess.run([str(GAITSIM), "walk", "--duration", "0.1", "--quiet", "--out",
                           str(tmp_path / "walk")], env=_environment(tmp_path),
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 2, done.stderr
    assert str(tmp_path / "gaitsim_") in done.stderr and "Traceback" not in done.stderr
    assert "compiling" not in done.stderr


def test_an_empty_gaitsim_cache_means_the_default_folder(tmp_path, monkeypatch):
    """GAITSIM_CACHE= (empty) is unset, as for most variables: not the current folder."""
    monkeypatch.setenv("HOME", str(tmp_path))
    monkeypatch.setenv("GAITSIM_CACHE", "")
    assert cache_module.cache_dir() == tmp_path / ".cache" / "gaitsim"


def test_a_failing_compiler_s_message_in_any_encoding_is_reported():
    """gcc quotes names in UTF-8 quotes; under an ASCII locale its message must still make the
    RuntimeError that names the command, not a decoding error."""
    fails = [sys.executable, "-c",
             "import sys; sys.stderr.buffer.write(b'\\xe2\\x80\\x98x\\xe2\\x80\\x99 \\xff'); "
             "sys.exit(1)"]
    with pytest.raises(RuntimeError, match="compiling the model failed"):
        build.run_compiler([fails])
