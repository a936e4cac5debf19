"""Generated C for the right-hand side, its Newton Jacobian and the outputs, compiled with the
system's C compiler and cached on disk (cache.py), checked by a digest before every load.

A process loads a private copy of the cached library (removed once loaded), so that
the cache's file may be replaced, removed or truncated while a walk runs.  A compile that an
exception or a signal interrupts kills its compilers (each runs in a process group of its own)
before the exception goes on."""

from __future__ import annotations

import ctypes
import hashlib
import os
import shutil
import signal
import subprocess
import sys
import time
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path

import casadi as ca
import numpy as np

from gaitsim.common.version import VERSION
from gaitsim.dynamics.equations import Model
from gaitsim.dynamics.cache import built_into, cache_folder, cached, private_copy
from gaitsim.dynamics.layout import LAYOUT
from gaitsim.dynamics.newton import dae_jacobian, newton_matrix

OPT_LEVEL = "-O1"  # gcc: -O0 compiles 3x faster but makes the Jacobian 3.5x slower
OUTPUT_BATCH = 256  # samples per call of the mapped output function
# The layers at and below dynamics (the import-linter contract in pyproject.toml keeps the
# compiled code from depending on anything else).
COMPILED_FROM = ("common", "body", "contact.py", "control", "patterns", "dynamics")


def cache_key(model: Model) -> str:
    """Changes whenever the compiled code could: the model's text, its foot model (the heel
    pad has the paper foot's text), the parameter layout, the compiler flags, the versions,
    and every source file of the layers the compiled code is made of (COMPILED_FROM; a new
    file there counts without being named)."""
    h = hashlib.sha256()
    for part in (model.biomod, model.subject.foot_model, repr(LAYOUT), OPT_LEVEL,
                 ca.__version__, VERSION):
        h.update(part.encode())
    root = Path(__file__).parents[1]
    files = sorted(f for name in COMPILED_FROM for f in
                   ([root / name] if name.endswith(".py") else (root / name).rglob("*.py")))
    for f in files:
        h.update(str(f.relative_to(root)).encode() + b"\0" + f.read_bytes())
    return h.hexdigest()[:20]


def find_compiler() -> str | None:
    """The C compiler to use: $CC, gcc or cc, whichever exists first."""
    for name in (os.environ.get("CC"), "gcc", "cc"):
        if name and shutil.which(name):
            return shutil.which(name)
    return None


@dataclass
class CompiledModel:
    """The RHS with its Newton Jacobian and the output function, compiled or interpreted."""

    model: Model
    dae: ca.Function
    outputs: ca.Function
    compiled: bool
    build_seconds: float  # 0 when loaded from the cache
    library: Path | None = None  # the cached shared library, when compiled
    jac_dae: ca.Function | None = None  # the Newton Jacobian, loaded with dae when compiled
    native: ctypes.CDLL | None = None  # the same loaded library, for C callers (simulate/direct)
    integrators: dict = field(default_factory=dict, repr=False)  # built once per grid/settings

    @cached_property
    def outputs_batch(self) -> ca.Function:
        """``outputs`` over OUTPUT_BATCH samples at once, p shared (given once)."""
        return self.outputs.map("outputs_batch", "serial", OUTPUT_BATCH, [2], [])

    @cached_property
    def _outputs_buffer(self):
        """``outputs_batch`` bound to preallocated arrays (t, x, p, result): evaluating it needs
        no conversion between numpy and CasADi's matrices, which cost twice the evaluation."""
        f = self.outputs_batch
        arrays = [np.zeros(f.nnz_in(i)) for i in range(f.n_in())] + [np.zeros(f.nnz_out(0))]
        buffer, evaluate = f.buffer()
        for i in range(f.n_in()):
            buffer.set_arg(i, memoryview(arrays[i]))
        buffer.set_res(0, memoryview(arrays[-1]))
        return buffer, evaluate, arrays

    def evaluate_outputs(self, t: np.ndarray, x: np.ndarray, p: np.ndarray) -> dict:
        """Every output at samples t (n,) and states x (n, 2 n_q), by name, samples first."""
        n = len(t)
        pad = (-n) % OUTPUT_BATCH
        t = np.concatenate([t, np.repeat(t[-1:], pad)])
        x = np.vstack([x, np.repeat(x[-1:], pad, axis=0)])
        _, evaluate, (t_in, x_in, p_in, result) = self._outputs_buffer
        p_in[:] = p
        batches = [np.empty((0, self.outputs.nnz_out(0)))]
        for i in range(0, n + pad, OUTPUT_BATCH):  # CasADi's column-major: sample after sample
            t_in[:] = t[i:i + OUTPUT_BATCH]
            x_in[:] = x[i:i + OUTPUT_BATCH].ravel()
            evaluate()
            batches.append(result.reshape(OUTPUT_BATCH, -1).copy())
        return self.split_outputs(np.vstack(batches)[:n])

    def split_outputs(self, stacked: np.ndarray) -> dict:
        """The output function's stacked values (n samples, its rows) by name, samples first."""
        out, start = {}, 0
        for name, shape in self.model.outputs:  # a 3 x 10 output becomes (n, 10 points, 3)
            size = int(np.prod(shape))
            out[name] = stacked[:, start:start + size].reshape((len(stacked), *shape[::-1]))
            start += size
        return out

    def jacobian(self) -> ca.Function:
        """The Newton Jacobian that CVODES uses (``jac_dae``)."""
        if self.jac_dae is None:
            return dae_jacobian(self.model, self.dae)
        return self.jac_dae


def compile_model(model: Model, *, log=sys.stderr) -> CompiledModel:
    """Load the compiled library from the cache, building it first if needed (process-safe).

    A library is loaded only when its SHA-256 digest, written beside it after the build,
    matches: a truncated or damaged library (a full disk, a killed copy) is rebuilt, never
    loaded, since loading a damaged shared library can crash the process."""
    cc = find_compiler()
    if cc is None:
        print("gaitsim: no C compiler found ($CC, gcc, cc); using CasADi's interpreter, "
              "about 15x slower", file=log)
        return CompiledModel(model, model.dae_function(), model.output_function(), False, 0.0)
    lib = cache_folder() / f"gaitsim_{cache_key(model)}.so"
    built = []

    def build(target: Path) -> None:
        print(f"gaitsim: compiling the model (once per subject) into {target}", file=log)
        start = time.perf_counter()
        _build(model, cc, target)
        built.append(time.perf_counter() - start)

    dae, outputs, jac, native = cached(lib, build, _load)
    return CompiledModel(model, dae, outputs, True, sum(built), lib, jac, native)


def _load(lib: Path) -> tuple | None:
    """dae, outputs and jac_dae from a private copy of lib, and the copy loaded for ctypes (the
    same mapping), or None when lib is missing or damaged (cache.private_copy)."""
    with private_copy(lib) as copy:
        if copy is None:
            return None
        functions = tuple(ca.external(name, str(copy)) for name in ("dae", "outputs", "jac_dae"))
        return (*functions, ctypes.CDLL(str(copy)))


def _build(model: Model, cc: str, lib: Path) -> None:
    """Generate C (the RHS with the outputs, and apart the Newton Jacobian with the parts of the
    Newton matrix it is made of, newton.newton_matrix, for the direct driver), compile the two
    files in parallel on two cores, link them and move the library into place."""
    dae, newton = model.dae_function(), newton_matrix(model)
    units = {"gaitsim_rhs": [dae, model.output_function()],
             "gaitsim_jac": [dae_jacobian(model, dae, newton), newton]}

    def make(out: Path) -> None:
        tmp = out.parent
        commands, objects = [], []
        for name, functions in units.items():
            gen = ca.CodeGenerator(f"{name}.c", {"with_header": False})
            for f in functions:
                gen.add(f)
            gen.generate(str(tmp) + os.sep)
            objects.append(str(tmp / f"{name}.o"))
            commands.append([cc, "-c", "-fPIC", OPT_LEVEL, "-o", objects[-1],
                             str(tmp / f"{name}.c")])
        run_compiler(commands)
        run_compiler([[cc, "-shared", "-o", str(out), *objects, "-lm"]])

    built_into(lib, make)


def run_compiler(commands: list[list[str]]) -> None:
    """Run the compiler commands in parallel, each in a process group of its own; whatever
    interrupts the wait (a signal's exception, a failed command) kills every group first, so
    that no compiler outlives the build."""
    jobs = [subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                             errors="replace", process_group=0) for cmd in commands]
    try:
        for cmd, job in zip(commands, jobs):
            stderr = job.communicate()[1]
            _check_compiler(cmd, job.returncode, stderr)
    finally:
        for job in jobs:
            _kill(job)


def _kill(job: subprocess.Popen) -> None:
    """Kill a compiler's process group (the driver and its cc1, as and ld) unless it has been
    reaped (its group id may then be another's), and reap it."""
    if job.returncode is None:
        try:
            os.killpg(job.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass  # the group has ended
    job.stderr.close()
    job.wait()


def _check_compiler(cmd: list[str], status: int, stderr: str) -> None:
    if status != 0:
        raise RuntimeError(f"compiling the model failed: {' '.join(cmd)}\n{stderr[-2000:]}")
