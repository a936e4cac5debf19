"""A run: the integration chunk after chunk (:class:`Run`), or all in memory (:func:`simulate`).

The run is split into chunks: progress is shown between them, a caller may write each to disk
as it comes, and when the solver fails or the user interrupts, everything up to the last
finished chunk is kept and marked incomplete.
"""

from __future__ import annotations

import signal
import sys
import time
from typing import Callable, Iterator

import numpy as np
from tqdm import tqdm

from gaitsim.common import interrupts
from gaitsim.common.errors import InputError, shown
from gaitsim.control.push import changes, force_at
from gaitsim.dynamics import LAYOUT, CompiledModel, ModelParameters, pack_parameters
from gaitsim.dynamics.parameters import Pattern
from gaitsim.simulate.result import Result
from gaitsim.simulate.settings import IntegratorSettings
from gaitsim.simulate.solver import STAT_KEYS, integrate_chunk

Stop = Callable[[np.ndarray, np.ndarray, dict], "tuple[int, str, str] | None"]


class Run:
    """One integration from state x0 at time t_start, delivered chunk after chunk; ``pushes``
    (control/push.py) act on the lower trunk, their starts and ends on the sample grid.

    ``stop(t, x, outputs)`` sees each finished chunk and may end the run (a fall, say) by
    returning (index of the last sample to keep, status, message).  After :meth:`chunks` is
    exhausted, ``status`` is complete, failed, fell or interrupted, with ``message`` saying
    why, ``signal`` the signal number of an interruption, and the solver's counters in
    ``solver_stats``.  SIGINT (and SIGTERM under :func:`gaitsim.interrupts.catching`) ends the
    run after the chunk being integrated.
    """

    def __init__(self, compiled: CompiledModel, x0: np.ndarray, params: ModelParameters,
                 pattern: Pattern, settings: IntegratorSettings = IntegratorSettings(), *,
                 t_start: float = 0.0, stop: Stop | None = None, pushes: tuple = ()):
        self.compiled, self.params, self.pattern, self.settings = (compiled, params, pattern,
                                                                   settings)
        self.x0, self.t_start, self.stop = np.asarray(x0, dtype=float), float(t_start), stop
        self.pushes = tuple(pushes)
        self.p = pack_parameters(params, pattern, 0.0)
        self.parameters = {**Result.parameters_of(compiled, params, pattern, settings),
                           "pushes": [vars(p) for p in self.pushes]}
        self.status, self.message, self.signal = "running", "", None
        self.solver_stats = dict.fromkeys(STAT_KEYS, 0)
        self.wall_seconds = 0.0

    def chunks(self, duration: float, progress: bool = True) -> Iterator[Result]:
        """The samples of each chunk as a Result (the first one starts with x0 at t_start)."""
        if not (duration > 0 and np.isfinite(duration)):
            raise InputError(f"must be a positive number of seconds, got {shown(duration)}",
                             where="duration")
        dt = 1.0 / self.settings.sample_rate
        first, p0 = np.array([self.t_start]), self.p.copy()
        p0[LAYOUT.slices()["push"]] = force_at(self.pushes, self.t_start)
        yield self._chunk(first, self.x0[None, :], self.compiled.evaluate_outputs(
            first, self.x0[None, :], p0))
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
        slots = LAYOUT.slices()
        p_chunk = self.p.copy()
        t0, x_end, done = self.t_start, self.x0, 0
        breaks = [round((b - self.t_start) / dt) for b in changes(self.pushes)]
        while done < n_samples and self.status == "complete":
            if requested():
                self._interrupted(requested(), t0)
                return
            start = time.perf_counter()
            take = min([per_chunk, n_samples - done] + [b - done for b in breaks if b > done])
            p_chunk[slots["t0"]] = t0
            p_chunk[slots["push"]] = force_at(self.pushes, t0)
            x, out, counted, failure = integrate_chunk(self.compiled, x_end, p_chunk, take, dt,
                                                       self.settings)
            self.solver_stats = {k: self.solver_stats[k] + counted[k] for k in STAT_KEYS}
            if failure:
                self.status, self.message, take = "failed", failure, len(x)
                if not take:
                    self.wall_seconds += time.perf_counter() - start
                    return
            t = t0 + dt * np.arange(1, take + 1)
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

    def end(self, status: str, message: str, signum: int | None = None) -> None:
        """End the run from outside (its results could not be kept, or a signal came after
        the integration)."""
        self.status, self.message, self.signal = status, message, signum

    def _chunk(self, t, x, out) -> Result:
        return Result.from_outputs(t, x, out, self.parameters)

    def info(self) -> dict:
        """How the run went, for Result and the results folder."""
        return {"status": self.status, "message": self.message,
                "solver_stats": dict(self.solver_stats), "wall_seconds": self.wall_seconds}


def simulate(compiled: CompiledModel, x0: np.ndarray, params: ModelParameters, pattern: Pattern,
             duration: float, settings: IntegratorSettings = IntegratorSettings(), *,
             t_start: float = 0.0, progress: bool = True, stop: Stop | None = None,
             pushes: tuple = ()) -> Result:
    """Integrate from state x0 at time t_start for ``duration`` seconds, all in memory (a
    :class:`Run` whose chunks are joined; see there for ``stop`` and interruptions)."""
    run = Run(compiled, x0, params, pattern, settings, t_start=t_start, stop=stop, pushes=pushes)
    parts = list(run.chunks(duration, progress))
    return Result.joined(parts, **run.info())
