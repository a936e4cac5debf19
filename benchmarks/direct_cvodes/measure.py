"""Measurement: the default 10 s walk integrated by SUNDIALS CVODES called directly (driver.c)
against gaitsim's CasADi interface, in one process.

Issue 15 asked whether CasADi's CVODES interface is the limit: it evaluates the Newton Jacobian
at every linear-solver setup, where CVODES alone would reuse it.  This builds driver.c against
the system's SUNDIALS (Debian: apt-get install libsundials-dev), runs the walk chunk by chunk
through it (the same chunks, samples and settings as `Walk.run`), and prints wall time, the
solver's counters and the vertical GRF's largest difference from the CasADi run, for several
Jacobian-reuse limits (GS_MSBJ: at most that many steps between evaluations).

    python benchmarks/direct_cvodes/measure.py [--repeat 3]
"""

from __future__ import annotations

import argparse
import ctypes
import os
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np

import gaitsim
from gaitsim.simulate import IntegratorSettings
from gaitsim.simulate import run as run_module
from gaitsim.simulate import solver
from gaitsim.simulate.solver import STAT_KEYS

HERE = Path(__file__).parent
LIBS = ["-lsundials_cvodes", "-lsundials_nvecserial", "-lsundials_sunmatrixdense",
        "-lsundials_sunlinsoldense"]
COUNTERS = ("nsteps", "nfevals", "nlinsetups", "netfails", "nniters", "nncfails", "n_call_jacF")
DOUBLES = ctypes.POINTER(ctypes.c_double)


def build(folder: str) -> ctypes.CDLL:
    lib = Path(folder) / "libdriver.so"
    subprocess.run(["gcc", "-O2", "-fPIC", "-shared", "-o", str(lib), str(HERE / "driver.c"),
                    *LIBS], check=True)
    return ctypes.CDLL(str(lib))


def direct_chunk(driver: ctypes.CDLL):
    """An integrate_chunk (simulate/solver.py) through the driver."""
    models: dict[str, ctypes.CDLL] = {}

    def integrate(compiled, x0, p, samples, dt, settings):
        model = models.setdefault(str(compiled.library), ctypes.CDLL(str(compiled.library)))
        x0, p = (np.ascontiguousarray(a, dtype=float) for a in (x0, p))
        out, stats = np.empty((samples, len(x0))), np.zeros(7, dtype=np.int64)
        flag, t_fail = ctypes.c_int(0), ctypes.c_double(0.0)
        per_sample = max(1, round(settings.max_steps * 1e3 * dt))
        got = driver.gs_integrate(
            model.dae, model.dae_work, model.jac_dae, model.jac_dae_work,
            model.jac_dae_sparsity_out, len(x0), x0.ctypes.data_as(DOUBLES),
            p.ctypes.data_as(DOUBLES), samples, ctypes.c_double(dt),
            ctypes.c_double(settings.rtol), ctypes.c_double(settings.atol),
            ctypes.c_double(settings.max_step), ctypes.c_long(per_sample),
            out.ctypes.data_as(DOUBLES), stats.ctypes.data_as(ctypes.POINTER(ctypes.c_long)),
            ctypes.byref(flag), ctypes.byref(t_fail))
        counted = dict(zip(COUNTERS, (int(v) for v in stats)))
        failure = "" if flag.value == 0 else f"CVODES flag {flag.value} at t = {t_fail.value}"
        outputs = compiled.evaluate_outputs(dt * np.arange(1, got + 1), out[:got], p)
        return out[:got], outputs, {k: counted.get(k, 0) for k in STAT_KEYS}, failure

    return integrate


THROUGH_CASADI = IntegratorSettings(direct=False)  # the baseline, and the same settings for
# this driver's runs (which replace the chunks' integration whatever direct says)


def timed(walk, duration: float, repeat: int):
    best = None
    for _ in range(repeat):
        start = time.perf_counter()
        result = walk.run(duration, THROUGH_CASADI)
        wall = time.perf_counter() - start
        best = (wall, result) if best is None or wall < best[0] else best
    return best


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--duration", type=float, default=10.0)
    args = ap.parse_args()
    walk = gaitsim.Walk()
    walk.run(0.1)
    with tempfile.TemporaryDirectory() as tmp:
        driver = build(tmp)
        wall, reference = timed(walk, args.duration, args.repeat)
        runs = [("CasADi (lapacklu, J at every setup)", wall, reference)]
        try:
            run_module.integrate_chunk = direct_chunk(driver)
            for schur, solver_name in (("0", "dense LU"), ("1", "Schur complement")):
                os.environ["GS_SCHUR"] = schur
                for msbj in ("1", "3", "51"):
                    os.environ["GS_MSBJ"] = msbj
                    runs.append((f"direct ({solver_name}, J every <= {msbj} steps)",
                                 *timed(walk, args.duration, args.repeat)))
        finally:
            run_module.integrate_chunk = solver.integrate_chunk
    peak = np.max(np.abs(reference.grf[:, :, 2]))
    for name, wall, result in runs:
        n = min(len(result.t), len(reference.t))
        change = np.max(np.abs(result.grf[:n, :, 2] - reference.grf[:n, :, 2])) / peak
        s = result.solver_stats
        print(f"{name}: {result.status}, {wall:.3f} s ({args.duration / wall:.1f}x real time), "
              f"{s['nsteps']} steps, {s['n_call_jacF']} Jacobians, {s['nncfails']} Newton "
              f"failures, {s['netfails']} error-test failures; GRF {100 * change:.3f} % of "
              "the peak from CasADi's")


if __name__ == "__main__":
    main()
