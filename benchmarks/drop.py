"""Benchmark: a 2 s drop from 5 mm onto both feet (support on), rtol 1e-6.

Prints the compile time (into an empty cache), the cached start of the `gaitsim` command,
RHS and Jacobian evaluation times, steps, wall time and real-time factor, and the same body run
by MuJoCo's own integrator and soft contact (1 ms, implicitfast) as a ratio measured in the
same process.  Targets (issue 2): >= 150x real time, compile <= 20 s, cached start <= 3 s;
issue 15: compile <= 15 s, cached start <= 1.5 s.

    python benchmarks/drop.py [--repeat 5]
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import casadi as ca
import numpy as np

from gaitsim.body.skeleton import COORDINATES
from gaitsim.body.subject import load_subject
from gaitsim.dynamics import Model, compile_model
from gaitsim.export.mujoco import mjcf_text
from gaitsim.walking.scenarios import stand
from gaitsim.dynamics import pack_parameters
from gaitsim.simulate import IntegratorSettings, simulate

DURATION, DROP = 2.0, 0.005  # s, m


def best_of(repeat, run):
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        out = run()
        times.append(time.perf_counter() - start)
    return min(times), out


def gaitsim_drop(compiled, repeat):
    x0, params, pattern = stand(compiled.model.subject)
    x0[2] += DROP
    settings = IntegratorSettings(rtol=1e-6, atol=1e-6, chunk=DURATION)
    total, result = best_of(repeat, lambda: simulate(compiled, x0, params, pattern, DURATION,
                                                      settings, progress=False))
    grid = np.arange(1, int(DURATION * settings.sample_rate) + 1) / settings.sample_rate
    integrator = ca.integrator("bench", "cvodes", compiled.dae, 0.0, grid,
                               {"reltol": settings.rtol, "abstol": settings.atol,
                                "max_step_size": settings.max_step})
    p = pack_parameters(params, pattern)
    solver, _ = best_of(repeat, lambda: integrator(x0=x0, p=p))
    return total, solver, integrator.stats(), result


def mujoco_drop(subject, repeat):
    """The same bodies in MuJoCo, PD position actuators with the same gains, its own contact."""
    import mujoco

    x0, params, _ = stand(subject)
    kappa, nu = params.driving.kappa(), params.driving.nu()
    gains = list(zip(params.support.psi(), params.support.eta())) + list(zip(kappa, nu))
    acts = "".join(f'<position joint="{c}" kp="{kp}" kv="{kv}"/>'
                   for c, (kp, kv) in zip(COORDINATES, gains))
    xml = mjcf_text(subject, contact=True).replace("</mujoco>", f"<actuator>{acts}</actuator></mujoco>")
    model = mujoco.MjModel.from_xml_string(xml)
    model.opt.timestep = 1e-3
    model.opt.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    data = mujoco.MjData(model)
    steps = int(round(DURATION / model.opt.timestep))

    def run():
        mujoco.mj_resetData(model, data)
        data.qpos[:] = x0[:21]
        data.qpos[2] += DROP
        data.ctrl[:] = x0[:21]
        for _ in range(steps):
            mujoco.mj_step(model, data)
        return data.qpos.copy()

    wall, q = best_of(repeat, run)
    return wall, steps, q


def cold_compile(subject):
    with tempfile.TemporaryDirectory() as tmp:
        os.environ["GAITSIM_CACHE"] = tmp
        try:
            start = time.perf_counter()
            compiled = compile_model(Model(subject), log=open(os.devnull, "w"))
            return time.perf_counter() - start, compiled.build_seconds
        finally:
            del os.environ["GAITSIM_CACHE"]


def cached_start():
    """The `gaitsim` command from process start to the end of a 1 ms stand, cache warm."""
    with tempfile.TemporaryDirectory() as tmp:
        cmd = [sys.executable, "-m", "gaitsim.cli", "simulate", "--duration", "0.001",
               "--quiet", "--out", str(Path(tmp) / "r")]
        subprocess.run(cmd, check=True, capture_output=True)  # warm the cache
        wall, _ = best_of(3, lambda: subprocess.run(cmd, check=True, capture_output=True))
        return wall


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--skip-compile", action="store_true", help="do not time a cold compile")
    args = ap.parse_args()
    subject = load_subject()
    compiled = compile_model(Model(subject))
    total, solver, stats, result = gaitsim_drop(compiled, args.repeat)
    mj_wall, mj_steps, mj_q = mujoco_drop(subject, args.repeat)
    rhs = stats["t_proc_daeF"] / stats["n_call_daeF"] * 1e6
    jac = stats["t_proc_jacF"] / stats["n_call_jacF"] * 1e6
    print(f"gaitsim drop {DROP * 1e3:.0f} mm, {DURATION} s, rtol 1e-6 ({result.status})")
    print(f"  RHS evaluation            {rhs:8.2f} us   ({stats['n_call_daeF']} calls)")
    print(f"  Jacobian evaluation       {jac:8.2f} us   ({stats['n_call_jacF']} calls)")
    print(f"  steps                     {stats['nsteps']:8d}")
    print(f"  solver wall time          {solver * 1e3:8.2f} ms   {DURATION / solver:6.0f}x real time")
    print(f"  with results (1 kHz)      {total * 1e3:8.2f} ms   {DURATION / total:6.0f}x real time")
    print(f"  final hip height          {result.q[-1, 2]:.5f} m  (MuJoCo, own contact: "
          f"{mj_q[2]:.5f} m)")
    print(f"MuJoCo native, own soft contact, implicitfast 1 ms: {mj_wall * 1e3:.2f} ms, "
          f"{mj_steps} steps, {DURATION / mj_wall:.0f}x real time")
    print(f"  ratio gaitsim solver / MuJoCo wall time: {solver / mj_wall:.2f}")
    if not args.skip_compile:
        wall, build = cold_compile(subject)
        print(f"compile into an empty cache: {wall:.1f} s (C generation and gcc: {build:.1f} s)")
    print(f"cached `gaitsim simulate` start to finish (1 ms simulated): {cached_start():.2f} s")


if __name__ == "__main__":
    main()
