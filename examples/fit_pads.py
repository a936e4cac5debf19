"""The heelpad foot's pads fitted to force plates: CMA-ES over the log of the heel, ball and toe
pads' ratios (heel k, cmax, h; ball cmax, h; toe k, cmax, h), each candidate a walk compared with
the plates' stances that start before HELD_OUT s; the later stances validate the result.  The
cost: the larger foot's largest vertical difference over 15 %, plus the mean vertical RMSE over
8 % body weight (issue 13's targets), plus 0.5 if a foot taps the ground after its toe-off.  So
the shipped pads were found on subject01's plates (docs/walking.md says with which settings);
the defaults here are a quick look.  For your own trial, walk its pattern on its body
and pass its plates and mass (the comments show where).

python fit_pads.py [--generations 3] [--popsize 4] [--duration 8] [--seed 7]
"""

import argparse
from dataclasses import fields, replace

import cma
import numpy as np

import gaitsim
from gaitsim.analysis.validation import DEFAULT_MASS, DEFAULT_PLATES, contacts
from gaitsim.common.physics import GRAVITY

HELD_OUT = 7.5  # s of the plates' recording: stances from here on are not fitted to
SKIP = 2.5      # s: the walk's start is left out
TAP = 0.1       # s: a contact shorter than this is a tap, not a stance
NAMES = ("heel.k_ratio", "heel.cmax_ratio", "heel.h_ratio", "ball.cmax_ratio", "ball.h_ratio",
         "toe.k_ratio", "toe.cmax_ratio", "toe.h_ratio")
PLATES = gaitsim.read_force_plates(DEFAULT_PLATES)  # your plates: read_force_plates(path)
MASS = DEFAULT_MASS                                   # and the mass of their subject [kg]


def with_pads(params, ratios: dict):
    """params with the pads' ratios of ``ratios`` ("pad.field" -> value), each held within the
    bounds of its field."""
    for pad in ("heel", "ball", "toe"):
        group = getattr(params, pad)
        bounds = {f.name: f.metadata["bounds"] for f in fields(group)}
        changes = {n.split(".")[1]: v for n, v in ratios.items() if n.startswith(pad + ".")}
        changes = {n: float(np.clip(v, *bounds[n])) for n, v in changes.items()}
        params = replace(params, **{pad: replace(group, **changes)})
    return params


def taps(t, fz) -> int:
    """Contacts after the walk's start shorter than TAP: a toe bouncing after toe-off."""
    return sum(1 for start, end in contacts(t, fz)
               if start > SKIP and end is not None and end - start < TAP)


def figures(walk, ratios: dict, duration: float, within: tuple):
    """The walk with these pads against the plates' stances within ``within`` [s]."""
    result = walk.varied(with_pads(walk.params, ratios)).run(duration)
    if not result.complete:
        return None, result
    forces = {foot: result.grf[:, i, :] for i, foot in enumerate("rl")}
    return gaitsim.against_plates(result.t, forces, PLATES, walk.weight, MASS * GRAVITY, SKIP,
                                  within), result


def cost(walk, ratios: dict, duration: float) -> float:
    found, result = figures(walk, ratios, duration, (0.0, HELD_OUT))
    if found is None or None in found.values():
        return 10.0 + duration - float(result.t[-1])  # fell: the earlier, the worse
    vertical = [found[f]["components"]["vertical"] for f in "rl"]
    tapped = sum(taps(result.t, result.grf[:, i, 2]) for i in range(2))
    return (max(c["max_difference_percent_of_max"] for c in vertical) / 15.0
            + np.mean([c["rmse_percent_bw"] for c in vertical]) / 8.0 + 0.5 * (tapped > 0))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--generations", type=int, default=3)
    parser.add_argument("--popsize", type=int, default=4)
    parser.add_argument("--duration", type=float, default=8.0, help="each walk [s]")
    parser.add_argument("--seed", type=int, default=7)
    args = parser.parse_args()
    walk = gaitsim.Walk()  # your trial: Walk(pattern=..., height=..., mass=...)
    start = {n: getattr(getattr(walk.params, n.split(".")[0]), n.split(".")[1]) for n in NAMES}
    es = cma.CMAEvolutionStrategy(np.zeros(len(NAMES)), 0.25,
                                  {"popsize": args.popsize, "seed": args.seed, "verbose": -9,
                                   "bounds": [-1.2, 1.2]})
    for generation in range(args.generations):
        candidates = es.ask()
        costs = [cost(walk, {n: start[n] * np.exp(z) for n, z in zip(NAMES, c)},
                      args.duration) for c in candidates]
        es.tell(candidates, costs)
        print(f"generation {generation + 1}: best {min(costs):.3f}", flush=True)
    best = {n: start[n] * float(np.exp(z)) for n, z in zip(NAMES, es.result.xbest)}
    pads = with_pads(walk.params, best)
    print("best:", ", ".join(f"{n} {getattr(getattr(pads, n.split('.')[0]), n.split('.')[1]):.3g}"
                             for n in NAMES))
    for name, within in (("fitted on", (0.0, HELD_OUT)), ("held out", (HELD_OUT, np.inf))):
        found, _ = figures(walk, best, args.duration, within)
        if found is None or None in found.values():
            print(f"{name}: no complete comparison (the walk fell, or no stance there)")
            continue
        print(f"{name}: largest vertical difference " + " / ".join(
            f"{found[f]['components']['vertical']['max_difference_percent_of_max']:.1f}"
            for f in "rl") + " % (right / left)")


if __name__ == "__main__":
    main()
