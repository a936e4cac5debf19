"""Integration of the equations of motion with SUNDIALS CVODES (variable-order BDF).

The run is split into chunks: progress is shown between them, a caller may write each to disk
as it comes, and when the solver fails or the user interrupts, everything up to the last
finished chunk is kept and marked incomplete.
"""

from __future__ import annotations

import io
import os
import re
import signal
import sys
import tempfile
import time
from contextlib import contextmanager, redirect_stderr
from dataclasses import dataclass, field
from typing import Callable, Iterator, Protocol

import casadi as ca
import numpy as np
from tqdm import tqdm

from . import interrupts
from .body.skeleton import N_Q
from .contact import ContactParameters
from .control.driving import DrivingTorques
from .control.stabilisers import Stabilisers
from .control.support import SupportingWrench
from .dynamics import LAYOUT, N_HARMONICS_MAX, CompiledModel
from .errors import InputError
from .parameters import check, param
from .results.result import Result

# Newton systems: LAPACK's dense LU.  The 42 x 42 matrix is half dense (the Jacobian's lower
# blocks are full); on the default walk it is 1.3-1.5x faster than CSparse (docs/model.md).
LINEAR_SOLVER = "lapacklu"
STAT_KEYS = ("nsteps", "nfevals", "nlinsetups", "netfails", "nniters", "nncfails",
             "n_call_jacF")


Stop = Callable[[np.ndarray, np.ndarray, dict], "tuple[int, str, str] | None"]


class Pattern(Protocol):
    """What the integrator needs of a gait pattern: rows [c0, v, a_1..a_N, b_1..b_N]."""

    period: float
    coefficients: np.ndarray


@dataclass(frozen=True)
class IntegratorSettings:
    """CVODES (BDF) settings; the defaults keep the ground reactions converged."""

    rtol: float = param(5e-6, "1", 1e-12, 1e-2, "relative tolerance")
    atol: float = param(5e-6, "state units", 1e-14, 1e-2, "absolute tolerance (m, rad, m/s, rad/s)")
    max_step: float = param(0.02, "s", 1e-6, 1.0, "largest step the solver may take")
    sample_rate: float = param(1000.0, "Hz", 1.0, 1e5, "rate at which results are recorded")
    chunk: float = param(0.5, "s", 1e-3, 100.0, "integration between two progress reports "
                         "(each restarts the BDF method at order 1)")
    max_steps: int = param(5000, "steps/ms", 1, 1e9, "most steps the solver may take per "
                           "millisecond simulated, counted between two result samples (the "
                           "default walk needs fewer than 100; a chattering or falling model fails "
                           "in seconds instead of grinding on)")

    def __post_init__(self):
        check(self, "integrator.")


@dataclass(frozen=True)
class ModelParameters:
    """Everything of a run that enters p: contact law, driving torques, supporting wrench."""

    contact: ContactParameters = field(default_factory=ContactParameters)
    driving: DrivingTorques = field(default_factory=DrivingTorques)
    support: SupportingWrench = field(default_factory=SupportingWrench)
    stabilisers: Stabilisers = field(default_factory=Stabilisers)
    contact_on: bool = True


def pack_parameters(params: ModelParameters, pattern: Pattern, t0: float = 0.0) -> np.ndarray:
    """The parameter vector p of the compiled right-hand side."""
    coefficients = np.asarray(pattern.coefficients, dtype=float)
    n = (coefficients.shape[1] - 2) // 2
    if coefficients.shape != (N_Q, 2 + 2 * n) or n > N_HARMONICS_MAX:
        raise ValueError(f"pattern coefficients must be ({N_Q}, 2 + 2N), N <= {N_HARMONICS_MAX}")
    padded = np.zeros((N_Q, 2 + 2 * N_HARMONICS_MAX))
    padded[:, :2 + n] = coefficients[:, :2 + n]
    padded[:, 2 + N_HARMONICS_MAX:2 + N_HARMONICS_MAX + n] = coefficients[:, 2 + n:]
    return LAYOUT.pack(
        contact=params.contact.as_list(), contact_on=float(params.contact_on),
        kappa=params.driving.kappa(), nu=params.driving.nu(), psi=params.support.psi(),
        eta=params.support.eta(), support_on=params.support.switches(),
        virtual_on=params.support.virtual_switches(),
        stabilisers=params.stabilisers.as_list(), t0=t0,
        period=pattern.period, pattern=padded.ravel())


def _integrator(compiled: CompiledModel, samples: int, dt: float, settings: IntegratorSettings):
    """A CVODES integrator over ``samples`` steps of dt from t = 0, built once and reused."""
    key = (samples, dt, settings.rtol, settings.atol, settings.max_step, settings.max_steps)
    if key not in compiled.integrators:
        per_sample = max(1, round(settings.max_steps * 1e3 * dt))  # CVODES counts per sample
        opts = {"reltol": settings.rtol, "abstol": settings.atol,
                "max_step_size": settings.max_step, "max_num_steps": per_sample,
                "linear_solver": LINEAR_SOLVER}
        grid = dt * np.arange(1, samples + 1)
        compiled.integrators[key] = ca.integrator("cvodes", "cvodes", compiled.dae, 0.0, grid, opts)
    return compiled.integrators[key]


FLAGS = {
    "CV_TOO_MUCH_WORK": "more than max_steps steps per millisecond; the contacts chatter, as "
                        "when the model falls",
    "CV_TOO_MUCH_ACC": "the tolerances cannot be met",
    "CV_ERR_FAILURE": "the error test failed repeatedly (the step became too small)",
    "CV_CONV_FAILURE": "the Newton iteration failed to converge repeatedly",
    "CV_LSETUP_FAIL": "the linear solver setup failed",
    "CV_LSOLVE_FAIL": "the linear solver failed",
    "CV_RHSFUNC_FAIL": "the right-hand side failed (NaN or infinity)",
}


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
    """Where and why CVODES stopped, in its own flag names and in words."""
    flags = list(dict.fromkeys(re.findall(r"CV_[A-Z_]+", str(err))))
    why = "; ".join(f"{f}: {FLAGS.get(f, 'see the SUNDIALS CVODES documentation')}"
                    for f in flags) or str(err).strip().splitlines()[-1]
    at = re.findall(r"t = ([-+0-9.eE]+)", solver_text)
    where = f"t = {t0 + float(at[-1]):.6f} s" if at else f"some t after {t0:.6f} s"
    return f"solver failed at {where} ({why}); results kept up to t = {kept:.6f} s"


def _integrate(compiled: CompiledModel, x0: np.ndarray, p: np.ndarray, samples: int, dt: float,
               settings: IntegratorSettings) -> tuple[np.ndarray, dict, str]:
    """States at a chunk's samples (samples x n), the solver's counters, and "" or, when
    CVODES fails, why: then the samples before the failure are integrated again and kept."""
    integrator = _integrator(compiled, samples, dt, settings)
    error = None
    with _solver_messages() as said:
        try:
            x = np.array(integrator(x0=x0, p=p)["xf"]).T
        except RuntimeError as err:
            error = err
    stats = {key: int(integrator.stats().get(key, 0)) for key in STAT_KEYS}
    if error is None:
        if said[0].strip():
            print(said[0].strip(), file=sys.stderr)
        return x, stats, ""
    reached = re.findall(r"t = ([-+0-9.eE]+)", said[0])
    done = min(samples - 1, int(float(reached[-1]) / dt)) if reached else 0
    x = np.empty((0, len(x0)))
    if done > 0:  # integrated again on a shorter grid, which may fail earlier still
        x, again, earlier = _integrate(compiled, x0, p, done, dt, settings)
        stats = {key: stats[key] + again[key] for key in STAT_KEYS}
        if earlier:
            return x, stats, earlier
    t0 = float(p[LAYOUT.slices()["t0"]][0])
    return x, stats, _failure(error, said[0], t0, t0 + dt * len(x))


class Run:
    """One integration from state x0 at time t_start, delivered chunk after chunk.

    ``stop(t, x, outputs)`` sees each finished chunk and may end the run (a fall, say) by
    returning (index of the last sample to keep, status, message).  After :meth:`chunks` is
    exhausted, ``status`` is complete, failed, fell or interrupted, with ``message`` saying
    why, ``signal`` the signal number of an interruption, and the solver's counters in
    ``solver_stats``.  SIGINT (and SIGTERM under :func:`gaitsim.interrupts.catching`) ends the
    run after the chunk being integrated.
    """

    def __init__(self, compiled: CompiledModel, x0: np.ndarray, params: ModelParameters,
                 pattern: Pattern, settings: IntegratorSettings = IntegratorSettings(), *,
                 t_start: float = 0.0, stop: Stop | None = None):
        self.compiled, self.params, self.pattern, self.settings = (compiled, params, pattern,
                                                                   settings)
        self.x0, self.t_start, self.stop = np.asarray(x0, dtype=float), float(t_start), stop
        self.p = pack_parameters(params, pattern, 0.0)
        self.parameters = Result.parameters_of(compiled, params, pattern, settings)
        self.status, self.message, self.signal = "running", "", None
        self.solver_stats = dict.fromkeys(STAT_KEYS, 0)
        self.wall_seconds = 0.0

    def chunks(self, duration: float, progress: bool = True) -> Iterator[Result]:
        """The samples of each chunk as a Result (the first one starts with x0 at t_start)."""
        if not (duration > 0 and np.isfinite(duration)):
            raise InputError(f"must be a positive number of seconds, got {duration!r}",
                             where="duration")
        dt = 1.0 / self.settings.sample_rate
        first = np.array([self.t_start])
        yield self._chunk(first, self.x0[None, :], self.compiled.evaluate_outputs(
            first, self.x0[None, :], self.p))
        self.status = "complete"
        bar = tqdm(total=round(duration, 6), unit="s", disable=not progress, file=sys.stderr,
                   bar_format="{l_bar}{bar}| {n:.2f}/{total:.2f} s simulated [{elapsed}]")
        try:
            with interrupts.deferred() as requested:
                yield from self._integrate(int(round(duration / dt)), dt, bar, requested)
        finally:
            bar.close()

    def _integrate(self, n_samples: int, dt: float, bar, requested) -> Iterator[Result]:
        per_chunk = max(1, int(round(self.settings.chunk / dt)))
        p_chunk, t0_slot = self.p.copy(), LAYOUT.slices()["t0"]
        t0, x_end, done = self.t_start, self.x0, 0
        while done < n_samples and self.status == "complete":
            if requested():
                self._interrupted(requested(), t0)
                return
            start = time.perf_counter()
            take = min(per_chunk, n_samples - done)
            p_chunk[t0_slot] = t0
            x, counted, failure = _integrate(self.compiled, x_end, p_chunk, take, dt,
                                             self.settings)
            self.solver_stats = {k: self.solver_stats[k] + counted[k] for k in STAT_KEYS}
            if failure:
                self.status, self.message, take = "failed", failure, len(x)
                if not take:
                    self.wall_seconds += time.perf_counter() - start
                    return
            t = t0 + dt * np.arange(1, take + 1)
            out = self.compiled.evaluate_outputs(t, x, self.p)
            ended = self.stop(t, x, out) if self.stop else None
            if ended:  # a fall in a failed chunk's samples is the better explanation
                keep, self.status, self.message = ended
                t, x, out = t[:keep + 1], x[:keep + 1], {k: v[:keep + 1] for k, v in out.items()}
            t0, x_end, done = float(t[-1]), x[-1], done + take
            self.wall_seconds += time.perf_counter() - start  # not the caller's time
            bar.update(take * dt)
            yield self._chunk(t, x, out)

    def _interrupted(self, signum: int, t: float) -> None:
        self.status, self.signal = "interrupted", signum
        self.message = (f"interrupted by {signal.Signals(signum).name} at t = {t:.6f} s; "
                        "results kept up to then")

    def _chunk(self, t, x, out) -> Result:
        return Result.from_outputs(t, x, out, self.parameters)

    def info(self) -> dict:
        """How the run went, for Result and the results folder."""
        return {"status": self.status, "message": self.message,
                "solver_stats": dict(self.solver_stats), "wall_seconds": self.wall_seconds}


def simulate(compiled: CompiledModel, x0: np.ndarray, params: ModelParameters, pattern: Pattern,
             duration: float, settings: IntegratorSettings = IntegratorSettings(), *,
             t_start: float = 0.0, progress: bool = True, stop: Stop | None = None) -> Result:
    """Integrate from state x0 at time t_start for ``duration`` seconds, all in memory (a
    :class:`Run` whose chunks are joined; see there for ``stop`` and interruptions)."""
    run = Run(compiled, x0, params, pattern, settings, t_start=t_start, stop=stop)
    parts = list(run.chunks(duration, progress))
    return Result.joined(parts, **run.info())
