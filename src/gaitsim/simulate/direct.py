"""SUNDIALS CVODES called directly on the compiled model (cvodes_driver.c), where the machine
has SUNDIALS's headers and libraries and LAPACK (Debian: apt-get install libsundials-dev
liblapack-dev).

CasADi's CVODES interface evaluates the Newton Jacobian at every linear-solver setup and
factorises the whole 2 n_q square Newton matrix; the driver lets CVODES reuse the Jacobian (at
most JACOBIAN_EVERY steps) and sets the Newton matrix up at most SETUP_EVERY steps apart, from
M and [K, D] (dynamics/newton.newton_matrix: no solve with M, its lower rows times M),
solves the Newton system by its n_q square Schur complement (with LAPACK's LU) and evaluates
the outputs at each sample on a second thread, behind the integrator.  The BDF method,
tolerances, step bound and output times are CasADi's, and so is the accuracy, which the error
test keeps; the walk takes about half the time (docs/model.md).  The driver is compiled once per
machine into the compiled models' cache; without SUNDIALS, or where it does not build, chunks
go through CasADi (solver.py).
"""

from __future__ import annotations

import ctypes
import hashlib
import os
import sys
from functools import cache
from pathlib import Path

import numpy as np

from gaitsim.dynamics import LAYOUT, CompiledModel
from gaitsim.dynamics.build import OPT_LEVEL, find_compiler, run_compiler
from gaitsim.dynamics.cache import built_into, cache_folder, cached, private_copy
from gaitsim.simulate.settings import IntegratorSettings

SOURCE = Path(__file__).with_name("cvodes_driver.c")
LIBRARIES = (("-lsundials_cvodes", "-lsundials_nvecserial", "-llapack"),
             ("-lsundials_cvodes", "-lsundials_nvecserial", "-lsundials_core", "-llapack"))
# SUNDIALS 6, then 7 (its core library apart)
JACOBIAN_EVERY = 6  # steps at most between two Newton Jacobians (CVODES's msbj; its default 51
# fails Newton more often than it saves)
SETUP_EVERY = 5  # steps at most between two setups of the Newton matrix (CVODES's msbp; its
# default 20 fails Newton more often and so takes more steps: docs/model.md)
COUNTERS = ("nsteps", "nfevals", "nlinsetups", "netfails", "nniters", "nncfails",
            "n_call_jacF")  # CasADi's names for CVODES's counters, in the driver's order
FLAGS = {-1: "CV_TOO_MUCH_WORK", -2: "CV_TOO_MUCH_ACC", -3: "CV_ERR_FAILURE",
         -4: "CV_CONV_FAILURE", -5: "CV_LINIT_FAIL", -6: "CV_LSETUP_FAIL", -7: "CV_LSOLVE_FAIL",
         -8: "CV_RHSFUNC_FAIL", -9: "CV_FIRST_RHSFUNC_ERR", -10: "CV_REPTD_RHSFUNC_ERR",
         -11: "CV_UNREC_RHSFUNC_ERR", -100: "OUTPUTS_FAILED"}  # cvodes.h; the last the
# driver's own
TIMES = ("t_wall_daeF", "t_wall_jacF", "t_wall_outputs")  # seconds in the RHS, the Jacobian
# (CasADi's names) and the outputs, per chunk, on the integrator's thread (the driver's last)
THREAD_OUTPUTS = "t_thread_outputs"  # the driver's seconds in the outputs on their own thread
DOUBLES = ctypes.POINTER(ctypes.c_double)


def sundials_include() -> Path | None:
    """The folder holding cvodes/cvodes.h: under $SUNDIALS_DIR, on $CPATH or the system's."""
    home = os.environ.get("SUNDIALS_DIR")
    folders = [Path(home) / "include"] if home else []
    folders += [Path(f) for f in os.environ.get("CPATH", "").split(os.pathsep) if f]
    folders += [Path("/usr/include"), Path("/usr/local/include")]
    return next((f for f in folders if (f / "cvodes" / "cvodes.h").is_file()), None)


def _key(cc: str, include: Path) -> str:
    """Changes with the driver's source, the compiler and SUNDIALS's version."""
    h = hashlib.sha256(SOURCE.read_bytes() + cc.encode() + OPT_LEVEL.encode())
    config = include / "sundials" / "sundials_config.h"
    h.update(config.read_bytes() if config.is_file() else b"")
    return h.hexdigest()[:20]


def _build(cc: str, include: Path, out: Path) -> None:
    """Compile and link the driver into out, with SUNDIALS 6's libraries or else 7's."""
    for libraries in LIBRARIES[:-1]:
        try:
            return _link(cc, include, out, libraries)
        except RuntimeError:
            pass
    _link(cc, include, out, LIBRARIES[-1])


def _link(cc: str, include: Path, out: Path, libraries) -> None:
    run_compiler([[cc, "-shared", "-fPIC", "-pthread", OPT_LEVEL, f"-I{include}", "-o",
                   str(out), str(SOURCE), *libraries, "-lm"]])


def _load(lib: Path) -> ctypes.CDLL | None:
    """The driver from a private copy of lib (cache.private_copy), or None."""
    with private_copy(lib) as copy:
        return None if copy is None else ctypes.CDLL(str(copy))


@cache
def driver() -> ctypes.CDLL | None:
    """The driver loaded, or None (noted once) where SUNDIALS or a C compiler is missing or the
    driver does not build."""
    cc, include = find_compiler(), sundials_include()
    if cc is None or include is None:
        return None
    try:
        lib = cache_folder() / f"gaitsim_cvodes_{_key(cc, include)}.so"
        native = cached(lib, lambda target: built_into(
            target, lambda out: _build(cc, include, out)), _load)
    except (RuntimeError, OSError) as err:
        print(f"gaitsim: SUNDIALS found in {include} but its direct driver did not build; "
              f"integrating through CasADi ({str(err).splitlines()[0]})", file=sys.stderr)
        return None
    native.gs_integrate.restype = ctypes.c_int
    return native


def available(compiled: CompiledModel) -> bool:
    """Whether chunks of this model can go through the driver: compiled, and a driver."""
    return compiled.native is not None and driver() is not None


def integrate_chunk(compiled: CompiledModel, x0: np.ndarray, p: np.ndarray, samples: int,
                    dt: float, settings: IntegratorSettings
                    ) -> tuple[np.ndarray, np.ndarray, dict, tuple]:
    """The states and the stacked outputs (the model's output function, evaluated by the driver
    at each sample) at the chunk's samples, the solver's counters (with the seconds spent in the
    RHS, the Jacobian and waiting for the outputs, solver.TIMES, and in the outputs on their
    thread, THREAD_OUTPUTS), and () or, when CVODES fails, its flag's
    name, the time it failed at and the last sample's [s] (the samples before it kept);
    solver.py says it in words."""
    model, native = compiled.native, driver()
    x0, p = (np.ascontiguousarray(a, dtype=float) for a in (x0, p))
    n_y = compiled.outputs.nnz_out(0)
    out, y = np.empty((samples, len(x0))), np.empty((samples, n_y))
    stats, seconds = np.zeros(7, np.int64), np.zeros(4)
    flag, t_fail = ctypes.c_int(0), ctypes.c_double(0.0)
    per_sample = max(1, round(settings.max_steps * 1e3 * dt))  # CVODES counts per sample
    reached = native.gs_integrate(
        model.dae, model.dae_work, model.newton, model.newton_work, model.newton_sparsity_out,
        model.outputs, model.outputs_work, n_y, len(x0), x0.ctypes.data_as(DOUBLES),
        p.ctypes.data_as(DOUBLES), samples, ctypes.c_double(dt), ctypes.c_double(settings.rtol),
        ctypes.c_double(settings.atol), ctypes.c_double(settings.max_step),
        ctypes.c_long(per_sample), ctypes.c_long(JACOBIAN_EVERY), ctypes.c_long(SETUP_EVERY),
        out.ctypes.data_as(DOUBLES),
        y.ctypes.data_as(DOUBLES), stats.ctypes.data_as(ctypes.POINTER(ctypes.c_long)),
        seconds.ctypes.data_as(DOUBLES), ctypes.byref(flag), ctypes.byref(t_fail))
    counted = dict(zip(COUNTERS, (int(v) for v in stats)))
    counted |= {"direct_chunks": 1} | dict(zip((*TIMES, THREAD_OUTPUTS),
                                               (float(v) for v in seconds)))
    if flag.value == 0:
        return out, y, counted, ()
    t0 = float(p[LAYOUT.slices()["t0"]][0])
    name = FLAGS.get(flag.value, f"CVODES flag {flag.value}")
    return out[:reached], y[:reached], counted, (name, t0 + t_fail.value, t0 + dt * reached)
