"""One chunk integrated by SUNDIALS CVODES (variable-order BDF), and its failures in words.

Chunks go to CVODES directly (direct.py) where the machine has SUNDIALS and the settings ask
for it (IntegratorSettings.direct), through CasADi's interface otherwise.  There Newton systems
are solved by LAPACK's dense LU: the 42 x 42 matrix is half dense (the Jacobian's lower blocks
are full); on the default walk it is 1.3-1.5x faster than CSparse.
"""

from __future__ import annotations

import io
import os
import re
import sys
import tempfile
import time
from contextlib import contextmanager, redirect_stderr

import casadi as ca
import numpy as np

from gaitsim.dynamics import LAYOUT, CompiledModel
from gaitsim.simulate import direct
from gaitsim.simulate.settings import IntegratorSettings

LINEAR_SOLVER = "lapacklu"
COUNTED = ("n_call_", "t_")  # CasADi's own counters and timings: they add up over a buffer's
# evaluations (CVODES's counters, nsteps and the like, start again at each)
STAT_KEYS = (*direct.COUNTERS, "direct_chunks")  # the last: chunks integrated directly, so
# that a run's summary says which way it went


def _integrator(compiled: CompiledModel, samples: int, dt: float, settings: IntegratorSettings):
    """A CVODES integrator over ``samples`` steps of dt from t = 0, built once and reused, and
    bound to arrays (:class:`_Bound`)."""
    key = (samples, dt, settings.rtol, settings.atol, settings.max_step, settings.max_steps)
    if key not in compiled.integrators:
        per_sample = max(1, round(settings.max_steps * 1e3 * dt))  # CVODES counts per sample
        opts = {"reltol": settings.rtol, "abstol": settings.atol,
                "max_step_size": settings.max_step, "max_num_steps": per_sample,
                "linear_solver": LINEAR_SOLVER}
        grid = dt * np.arange(1, samples + 1)
        compiled.integrators[key] = _Bound(ca.integrator("cvodes", "cvodes", compiled.dae, 0.0,
                                                         grid, opts))
    return compiled.integrators[key]


class _Bound:
    """An integrator evaluated over preallocated arrays through CasADi's function buffer:
    the states come back without a conversion from CasADi's matrices (6 ms of a 47 ms chunk
    of 500 samples), the values the same to the bit."""

    def __init__(self, f: ca.Function):
        self.inputs = [np.zeros(f.nnz_in(i)) for i in range(f.n_in())]
        self.outputs = [np.zeros(f.nnz_out(i)) for i in range(f.n_out())]
        self.buffer, self.evaluate = f.buffer()
        for i, array in enumerate(self.inputs):
            self.buffer.set_arg(i, memoryview(array))
        for i, array in enumerate(self.outputs):
            self.buffer.set_res(i, memoryview(array))
        self.x0, self.p = self.inputs[f.index_in("x0")], self.inputs[f.index_in("p")]
        self.xf = self.outputs[f.index_out("xf")]
        self._before: dict = {}  # the buffer's counters add up over its evaluations

    def __call__(self, x0: np.ndarray, p: np.ndarray) -> np.ndarray:
        """The states at the grid's samples (samples x n); CVODES's failures raise."""
        self._before = self._totals()
        self.x0[:], self.p[:] = x0, p
        self.evaluate()
        return self.xf.reshape(-1, len(x0)).copy()

    def _totals(self) -> dict:
        try:
            return self.buffer.stats()
        except RuntimeError:  # not evaluated yet
            return {}

    def stats(self) -> dict:
        """CVODES's counters and CasADi's timings of the last evaluation (CasADi's, COUNTED:
        the buffer's totals less those before it)."""
        now = self._totals()
        return {k: v - self._before.get(k, 0) if k.startswith(COUNTED) else v
                for k, v in now.items() if isinstance(v, (int, float))}


FLAGS = {
    "CV_TOO_MUCH_WORK": "more than max_steps steps per millisecond; the contacts chatter, as "
                        "when the model falls",
    "CV_TOO_MUCH_ACC": "the tolerances cannot be met",
    "CV_ERR_FAILURE": "the error test failed repeatedly (the step became too small)",
    "CV_CONV_FAILURE": "the Newton iteration failed to converge repeatedly",
    "CV_LSETUP_FAIL": "the linear solver setup failed",
    "CV_LSOLVE_FAIL": "the linear solver failed",
    "CV_RHSFUNC_FAIL": "the right-hand side failed (NaN or infinity)",
    "CV_FIRST_RHSFUNC_ERR": "the right-hand side is not finite at the start (NaN or infinity "
                            "in the state or the parameters)",
    "CV_REPTD_RHSFUNC_ERR": "the right-hand side failed repeatedly (NaN or infinity)",
    "CV_UNREC_RHSFUNC_ERR": "the right-hand side failed (NaN or infinity) and could not "
                            "recover",
    "OUTPUTS_FAILED": "the output function failed",
}
TIMES = direct.TIMES


@contextmanager
def _solver_messages():
    """Collect what the solver reports (CVODES gives the failure time there).

    CasADi's Python build sends the C++ messages to ``sys.stderr``; anything printed by C code
    directly goes to file descriptor 2; both are caught.
    """
    sys.stderr.flush()
    saved = os.dup(2)
    text: list[str] = []
    with tempfile.TemporaryFile(mode="w+b") as capture, io.StringIO() as python_side:
        os.dup2(capture.fileno(), 2)
        try:
            with redirect_stderr(python_side):
                yield text
        finally:
            os.dup2(saved, 2)
            os.close(saved)
            capture.seek(0)
            text.append(python_side.getvalue() + capture.read().decode(errors="replace"))


def _failure(err: Exception, solver_text: str, t0: float, kept: float) -> str:
    """Where and why CVODES stopped (CasADi's error and CVODES's text), in its own flag names
    and in words."""
    flags = list(dict.fromkeys(re.findall(r"CV_[A-Z_]+", str(err))))
    at = re.findall(r"t = ([-+0-9.eE]+)", solver_text)
    where = f"t = {t0 + float(at[-1]):.6f} s" if at else f"some t after {t0:.6f} s"
    return _message(flags, where, kept) if flags else (
        f"solver failed at {where} ({str(err).strip().splitlines()[-1]}); results kept up to "
        f"t = {kept:.6f} s")


def _message(flags: list[str], where: str, kept: float) -> str:
    why = "; ".join(f"{f}: {FLAGS.get(f, 'see the SUNDIALS CVODES documentation')}"
                    for f in flags)
    return f"solver failed at {where} ({why}); results kept up to t = {kept:.6f} s"


def integrate_chunk(compiled: CompiledModel, x0: np.ndarray, p: np.ndarray, samples: int,
                    dt: float, settings: IntegratorSettings
                    ) -> tuple[np.ndarray, dict, dict, str]:
    """States at a chunk's samples (samples x n), the outputs there by name
    (CompiledModel.split_outputs), the solver's counters (and TIMES), and "" or, when CVODES
    fails, why: then the samples before the failure are kept.  Times are from the chunk's start
    (t0 in p), whichever path the chunk takes."""
    if settings.direct and direct.available(compiled):
        x, y, stats, failure = direct.integrate_chunk(compiled, x0, p, samples, dt, settings)
        why = _message([failure[0]], f"t = {failure[1]:.6f} s", failure[2]) if failure else ""
        return x, compiled.split_outputs(y), stats, why
    x, stats, why = _through_casadi(compiled, x0, p, samples, dt, settings)
    start = time.perf_counter()
    outputs = compiled.evaluate_outputs(dt * np.arange(1, len(x) + 1), x, p)
    return x, outputs, stats | {"t_wall_outputs": time.perf_counter() - start}, why


def _through_casadi(compiled: CompiledModel, x0: np.ndarray, p: np.ndarray, samples: int,
                    dt: float, settings: IntegratorSettings) -> tuple[np.ndarray, dict, str]:
    """integrate_chunk through CasADi's interface: after a failure the samples before it are
    integrated again."""
    integrator = _integrator(compiled, samples, dt, settings)
    error = None
    with _solver_messages() as said:
        try:
            x = integrator(x0, p)
        except RuntimeError as err:
            error = err
    counted = integrator.stats()
    stats = {key: int(counted.get(key, 0)) for key in STAT_KEYS}
    stats |= {key: float(counted.get(key, 0.0)) for key in TIMES}
    if error is None:
        if said[0].strip():
            print(said[0].strip(), file=sys.stderr)
        return x, stats, ""
    reached = re.findall(r"t = ([-+0-9.eE]+)", said[0])
    done = min(samples - 1, int(float(reached[-1]) / dt)) if reached else 0
    x = np.empty((0, len(x0)))
    if done > 0:  # integrated again on a shorter grid, which may fail earlier still
        x, again, earlier = _through_casadi(compiled, x0, p, done, dt, settings)
        stats = {key: stats[key] + again[key] for key in (*STAT_KEYS, *TIMES)}
        if earlier:
            return x, stats, earlier
    t0 = float(p[LAYOUT.slices()["t0"]][0])
    return x, stats, _failure(error, said[0], t0, t0 + dt * len(x))


