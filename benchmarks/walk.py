"""Benchmark: the default 10 s walk against MuJoCo on the same body, where the time goes, and
the tolerance's convergence.

Prints, in one process:
- gaitsim's real-time factor with results at 1 kHz (best of --repeat, the spread of the runs
  beside it; the engines' runs alternate, one of each in turn, so that the machine's slower
  and faster minutes fall on all of them alike), its cost per step, and where its time goes:
  the right-hand side, the Newton Jacobian and the outputs at the samples (all timed inside
  the integrator calls), CVODES with its Newton solves (the rest of those calls), and Python
  around them with making the results; with the engine it used (CVODES directly where the
  machine has SUNDIALS, simulate/direct.py), and the same walk through CasADi's interface as
  the baseline, with the ratio of the two;
- MuJoCo's real-time factor for the same body (the MJCF export with contact) and duration: its
  own integrator (1 ms, implicitfast) with PD position actuators of the same gains following
  the same gait pattern, qpos, qvel and the actuators' and constraints' forces copied every
  step, best of --repeat with the spread, and its cost per step; and the ratio of the two bests
  and of the two medians (the target: gaitsim at least MuJoCo's);
- how much the vertical GRF changes when the tolerances are ten times tighter (largest
  difference over the walk, % of the peak): the tolerance must keep it under 1 %.

    python benchmarks/walk.py [--duration 10] [--repeat 5] [--foot paper] [--json FILE]
"""

from __future__ import annotations

import argparse
import json
import platform
import time

import mujoco
import numpy as np

import gaitsim
from gaitsim.body.skeleton import COORDINATES, N_Q
from gaitsim.body.toes import DEFAULT_FOOT, FOOT_MODELS
from gaitsim.export.mujoco import mjcf_text
from gaitsim.simulate import direct, run as run_module


class Timed:
    """Wall time of the integrator calls with the RHS, Jacobian and outputs times inside them
    (solver.TIMES), gathered while a walk runs."""

    def __init__(self):
        self.integrator = self.rhs = self.jacobian = self.outputs = self.overlapped = 0.0
        self._integrate = run_module.integrate_chunk

    def __enter__(self):
        def integrate(compiled, x0, p, samples, dt, settings):
            start = time.perf_counter()
            out = self._integrate(compiled, x0, p, samples, dt, settings)
            self.integrator += time.perf_counter() - start
            stats = out[2]  # with solver.TIMES, whichever way the chunk went
            self.rhs += stats["t_wall_daeF"]
            self.jacobian += stats["t_wall_jacF"]
            self.outputs += stats["t_wall_outputs"]
            self.overlapped += stats.get(direct.THREAD_OUTPUTS, 0.0)
            return out

        run_module.integrate_chunk = integrate
        return self

    def __exit__(self, *exc):
        run_module.integrate_chunk = self._integrate


def gaitsim_run(walk, duration, settings):
    """One walk (results at 1 kHz, in memory): its wall time, the result, the time's breakdown
    and the seconds the outputs took beside it, on the driver's second thread."""
    with Timed() as timed:
        start = time.perf_counter()
        result = walk.run(duration, settings)
        wall = time.perf_counter() - start
    parts = {"rhs": timed.rhs, "jacobian": timed.jacobian,
             "cvodes_and_linear_solves": (timed.integrator - timed.rhs - timed.jacobian
                                          - timed.outputs),
             "outputs": timed.outputs,
             "python_and_results": wall - timed.integrator}
    return wall, result, parts, timed.overlapped


def interleaved(runs: dict, repeat: int) -> dict:
    """Each engine's runs (name -> a function of no arguments whose first value is its wall
    time), one of each in turn, ``repeat`` times: the machine's slower and faster minutes fall
    on every engine alike.  Per engine: its best run's values and every run's wall time."""
    best, walls = {}, {name: [] for name in runs}
    for _ in range(repeat):
        for name, run in runs.items():
            out = run()
            walls[name].append(out[0])
            if name not in best or out[0] < best[name][0]:
                best[name] = out
    return {name: (best[name], walls[name]) for name in runs}


def mujoco_walk(walk, duration):
    """The same body in MuJoCo following the same pattern: a function that runs it once and
    gives its wall time, and the steps it takes."""
    subject, params, pattern = walk.subject, walk.params, walk.pattern
    kappa, nu = params.driving.kappa(), params.driving.nu()
    acts = "".join(f'<position joint="{c}" kp="{kp}" kv="{kv}"/>'
                   for c, kp, kv in zip(COORDINATES[6:], kappa, nu))
    xml = mjcf_text(subject, contact=True).replace(
        "</mujoco>", f"<actuator>{acts}</actuator></mujoco>")
    model = mujoco.MjModel.from_xml_string(xml)
    model.opt.timestep = 1e-3
    model.opt.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    data = mujoco.MjData(model)
    steps = int(round(duration / model.opt.timestep))
    times = model.opt.timestep * np.arange(1, steps + 1)
    x0 = np.asarray(walk.x0)

    def run():
        mujoco.mj_resetData(model, data)
        data.qpos[:], data.qvel[:] = x0[:N_Q], x0[N_Q:]
        targets = np.asarray(pattern.value(times))[:, 6:N_Q]  # the pattern, as gaitsim's
        qpos, qvel = np.empty((steps, model.nq)), np.empty((steps, model.nv))
        forces = np.empty((steps, model.nu)), np.empty((steps, model.nv))
        for i in range(steps):
            data.ctrl[:] = targets[i]
            mujoco.mj_step(model, data)
            qpos[i], qvel[i] = data.qpos, data.qvel
            forces[0][i], forces[1][i] = data.actuator_force, data.qfrc_constraint
        return qpos

    def timed():
        start = time.perf_counter()
        run()
        return (time.perf_counter() - start,)

    return timed, steps


def spread(walls: list[float]) -> dict:
    """Best, median and worst of the runs' wall times [s]."""
    return {"best_s": min(walls), "median_s": float(np.median(walls)), "worst_s": max(walls),
            "runs": len(walls)}


def convergence(walk, duration, default):
    """The vertical GRF's largest change [% of its peak] with ten times tighter tolerances."""
    tighter = float(f"{default * 0.1:g}")
    runs = [walk.run(duration, gaitsim.IntegratorSettings(rtol=tol, atol=tol))
            for tol in (default, tighter)]
    n = min(len(r.t) for r in runs)
    base, tight = (r.grf[:n, :, 2] for r in runs)
    return tighter, float(100 * np.max(np.abs(base - tight)) / np.max(np.abs(tight)))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=10.0)
    ap.add_argument("--repeat", type=int, default=5, help="runs of each engine (5)")
    ap.add_argument("--foot", default=DEFAULT_FOOT, choices=FOOT_MODELS,
                    help=f"the walk's foot model (default: {DEFAULT_FOOT})")
    ap.add_argument("--json", help="also write the figures to this file")
    args = ap.parse_args()
    walk = gaitsim.Walk(foot=args.foot)
    settings = gaitsim.IntegratorSettings()
    base_settings = gaitsim.IntegratorSettings(direct=False)
    for warm_up in (settings, base_settings):  # each integrator is built once per grid
        walk.run(0.1, warm_up)
    mujoco_run, mj_steps = mujoco_walk(walk, args.duration)
    runs = interleaved({"gaitsim": lambda: gaitsim_run(walk, args.duration, settings),
                        "casadi": lambda: gaitsim_run(walk, args.duration, base_settings),
                        "mujoco": mujoco_run}, args.repeat)
    (wall, result, parts, overlapped), walls = runs["gaitsim"]
    (base_wall, base, base_parts, _), base_walls = runs["casadi"]
    (mj_wall,), mj_walls = runs["mujoco"]
    engine = "CVODES directly" if result.solver_stats["direct_chunks"] else "CasADi"
    simulated = float(result.t[-1] - result.t[0])
    stats = result.solver_stats
    tighter, change = convergence(walk, args.duration, settings.rtol)
    figures = {
        "duration_s": simulated, "status": result.status, "foot": args.foot,
        "gaitsim": {"wall_s": wall, "real_time_factor": simulated / wall,
                    "sample_rate_hz": settings.sample_rate, "rtol": settings.rtol,
                    "steps": stats["nsteps"], "rhs_evaluations": stats["nfevals"],
                    "jacobians": stats["n_call_jacF"], "error_test_failures": stats["netfails"],
                    "us_per_step": 1e6 * wall / stats["nsteps"],
                    "breakdown_s": parts, "outputs_on_a_second_thread_s": overlapped,
                    "spread": spread(walls), "engine": engine},
        "gaitsim_through_casadi": {"wall_s": base_wall, "steps": base.solver_stats["nsteps"],
                                   "us_per_step": 1e6 * base_wall / base.solver_stats["nsteps"],
                                   "spread": spread(base_walls), "breakdown_s": base_parts,
                                   "jacobians": base.solver_stats["n_call_jacF"]},
        "ratio_gaitsim_over_casadi_path": base_wall / wall,
        "mujoco": {"wall_s": mj_wall, "real_time_factor": args.duration / mj_wall,
                   "steps": mj_steps, "timestep_s": 1e-3, "integrator": "implicitfast",
                   "us_per_step": 1e6 * mj_wall / mj_steps, "spread": spread(mj_walls),
                   "version": mujoco.__version__},
        "ratio_gaitsim_over_mujoco": (simulated / wall) / (args.duration / mj_wall),
        "ratio_gaitsim_over_mujoco_medians": (simulated / float(np.median(walls)))
        / (args.duration / float(np.median(mj_walls))),
        "grf_change_percent_of_peak": {"rtol": tighter, "value": change},
        "machine": {"processor": platform.processor() or platform.machine(),
                    "python": platform.python_version()},
    }
    g, m = figures["gaitsim"], figures["mujoco"]
    print(f"gaitsim: {simulated:.2f} s walk ({result.status}) in {wall:.3f} s = "
          f"{g['real_time_factor']:.1f}x real time, results at {settings.sample_rate:g} Hz; "
          f"{g['steps']} steps, {g['rhs_evaluations']} RHS, {g['jacobians']} Jacobians, "
          f"{g['error_test_failures']} error-test failures, {g['us_per_step']:.1f} us a step")
    for name, seconds in parts.items():
        print(f"  {name:26s} {seconds:7.3f} s  {100 * seconds / wall:5.1f} %")
    print(f"  and beside them, the outputs on a second thread: {overlapped:.3f} s")
    print(f"  {_spread(g['spread'])}; engine: {engine}")
    c = figures["gaitsim_through_casadi"]
    print(f"baseline, through CasADi's CVODES interface: {base_wall:.3f} s, {c['steps']} steps, "
          f"{c['us_per_step']:.1f} us a step, {c['jacobians']} Jacobians of "
          f"{1e6 * base_parts['jacobian'] / c['jacobians']:.1f} us; {_spread(c['spread'])}; "
          f"speed-up {figures['ratio_gaitsim_over_casadi_path']:.2f}")
    print(f"MuJoCo {m['version']} (1 ms, implicitfast): {args.duration:g} s in {mj_wall:.3f} s = "
          f"{m['real_time_factor']:.1f}x real time, {m['us_per_step']:.1f} us a step")
    print(f"  {_spread(m['spread'])}")
    print(f"ratio gaitsim / MuJoCo: {figures['ratio_gaitsim_over_mujoco']:.2f} (of the medians "
          f"{figures['ratio_gaitsim_over_mujoco_medians']:.2f})")
    print(f"GRF change, rtol {settings.rtol:g} -> {tighter:g}: {change:.4f} % of the peak")
    if args.json:
        with open(args.json, "w", encoding="utf-8") as out:
            json.dump(figures, out, indent=1, sort_keys=True)
            out.write("\n")
        print(f"wrote {args.json}")


def _spread(s: dict) -> str:
    return (f"{s['runs']} runs: best {s['best_s']:.3f} s, median {s['median_s']:.3f} s, worst "
            f"{s['worst_s']:.3f} s")


if __name__ == "__main__":
    main()
