"""Benchmark: the default 10 s walk at the default tolerance, and its convergence.

Prints wall time and real-time factor at the default rtol = atol, and how much the vertical GRF
changes when the tolerances are ten times tighter (largest difference over the walk, as a
percentage of the peak): the paper changed its integrator settings until results stayed the
same.  Ten times looser is the baseline the ratio of wall times is against.  Targets
(issue 4): >= 100x real time on one core, GRF change < 1 % of its peak.

    python benchmarks/walk.py [--duration 10] [--height H --mass M]
"""

from __future__ import annotations

import argparse

import numpy as np

import gaitsim


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=10.0)
    ap.add_argument("--height", type=float, help="scale the body to this height [m]")
    ap.add_argument("--mass", type=float, help="scale the body to this mass [kg]")
    args = ap.parse_args()
    walk = gaitsim.Walk(height=args.height, mass=args.mass)
    default = gaitsim.IntegratorSettings().rtol
    tighter, looser = (float(f"{default * f:g}") for f in (0.1, 10))  # 5e-7, not 5e-6 / 10
    runs = {}
    for tol in (default, tighter, looser):
        settings = gaitsim.IntegratorSettings(rtol=tol, atol=tol)
        walk.run(0.1, settings)  # warm up: the integrator is built once per grid
        result = walk.run(args.duration, settings)
        runs[tol] = result
        simulated = result.t[-1] - result.t[0]
        print(f"rtol = atol = {tol:g}: {result.status}, {simulated:.2f} s in "
              f"{result.wall_seconds:.2f} s wall = {simulated / result.wall_seconds:.1f}x real "
              f"time, {result.solver_stats['nsteps']} steps, "
              f"{result.solver_stats['n_call_jacF']} Jacobians")
    base = runs[default].grf[:, :, 2]
    for other in (tighter, looser):
        grf = runs[other].grf[:, :, 2]
        n = min(len(base), len(grf))
        change = np.max(np.abs(base[:n] - grf[:n])) / np.max(np.abs(grf[:n]))
        print(f"GRF change, rtol {default:g} -> {other:g}: {100 * change:.4f} % of the peak")
    print(f"ratio of wall times {default:g} / {looser:g}: "
          f"{runs[default].wall_seconds / runs[looser].wall_seconds:.2f}")


if __name__ == "__main__":
    main()
