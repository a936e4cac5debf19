"""Benchmark: how far from its pattern a walk holds, on seen data alone.

A pattern that no search has seen differs from the seen ones by degrees in every row.  Here the
seen patterns themselves are changed: each named row gets a random periodic change of the
stride's lower harmonics (1 to HARMONICS, only those the row's symmetry allows; the left leg the
right's half a stride later) of a given RMS over the stride, and the changed pattern is walked
--duration seconds on its own body with the shipped foot and gains (or --gains), without
support.  Per change size and group of rows: how many of --seeds seeds walk the whole
duration, and when the others fall.  A controller that holds the unseen trials must hold
changes of their size; this measures it without them.

    python benchmarks/margin.py [--duration 20] [--seeds 6] [--sigma 0.5,1,2]
        [--trial subject01] [--gains FILE] [--json FILE]
"""

from __future__ import annotations

import argparse
import json

import numpy as np

from gaitsim.body.skeleton import index
from gaitsim.control.tuned import read_gains
from gaitsim.patterns.pattern import GaitPattern
from gaitsim.patterns.symmetry import half_stride_later, left_of, terms
from gaitsim.walking.gains import walk_parameters
from exchange import SAGITTAL, walked
from validity import SUBJECTS, fitted_body

HARMONICS = 4  # the stride's harmonics a change may have
RIGHT = tuple(r for r in SAGITTAL if not r.endswith("_l"))  # a right row brings its left twin
GROUPS = {"sagittal": RIGHT, "lower trunk pitch": ("lower_trunk_pitch",),
          "legs' flexion": tuple(r for r in RIGHT if r.endswith("_r"))}


def perturbed(pattern: GaitPattern, rows: tuple[str, ...], sigma_deg: float,
              seed: int) -> GaitPattern:
    """The pattern with each named row (a right leg's row brings its left twin half a stride
    later) changed by random harmonics 1..HARMONICS that its symmetry allows, scaled to an RMS
    of sigma_deg over the stride."""
    rng = np.random.default_rng(seed)
    n, coefficients = pattern.harmonics, pattern.coefficients.copy()
    for name in rows:
        change = np.zeros(2 + 2 * n)
        for h in (h for h in terms(name, n).harmonics if h <= HARMONICS):
            change[1 + h], change[1 + n + h] = rng.normal(size=2)
        change *= np.radians(sigma_deg) / np.sqrt(0.5 * np.sum(change ** 2))  # Parseval
        coefficients[index(name)] += change
        if name.endswith("_r"):
            coefficients[index(left_of(name))] += half_stride_later(change)
    return GaitPattern(pattern.period, coefficients, pattern.provenance, pattern.residuals)


def held(pattern: GaitPattern, height: float, mass: float, params, sigma_deg: float,
         rows: tuple[str, ...], seeds: int, duration: float) -> list[float | None]:
    """Each seed's walk of the changed pattern on that body (exchange.walked): None for the
    whole duration, else when it falls [s]."""
    return [walked(perturbed(pattern, rows, sigma_deg, seed), height, mass, duration, params)
            for seed in range(seeds)]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=20.0, help="each walk [s] (20)")
    parser.add_argument("--seeds", type=int, default=6, help="changes per cell (6)")
    parser.add_argument("--sigma", default="0.5,1,2", help="RMS of a row's change [deg], "
                        "comma-separated (0.5,1,2)")
    parser.add_argument("--trial", default="subject01", help="the seen trial whose pattern "
                        "and body are walked (subject01; subject11)")
    parser.add_argument("--gains", help="a tuned-gains file of `gaitsim tune` (default: the "
                        "shipped gains)")
    parser.add_argument("--json", help="also write the rows as JSON here")
    args = parser.parse_args()
    trial = next(t for t in SUBJECTS if t.name.startswith(args.trial))
    params = walk_parameters(read_gains(args.gains)[0]) if args.gains else None
    fitted, height = fitted_body(trial)  # once: every cell walks the same fitted trial
    rows = []
    for sigma in (float(s) for s in args.sigma.split(",")):
        for group, names in GROUPS.items():
            falls = held(fitted.pattern, height, trial.mass, params, sigma, names, args.seeds,
                         args.duration)
            rows.append({"sigma_deg": sigma, "rows": group, "falls_s": falls})
            print(f"{sigma:g} deg, {group}: done", flush=True)
    print(f"| RMS change deg | rows | walk {args.duration:g} s | the others fall at s |\n"
          "|---|---|---|---|")
    for r in rows:
        fell = sorted(t for t in r["falls_s"] if t is not None)
        print(f"| {r['sigma_deg']:g} | {r['rows']} | {len(r['falls_s']) - len(fell)} of "
              f"{len(r['falls_s'])} | {', '.join(f'{t:.1f}' for t in fell) or '-'} |")
    if args.json:
        with open(args.json, "w", encoding="utf-8") as out:
            json.dump(rows, out, indent=1)


if __name__ == "__main__":
    main()
