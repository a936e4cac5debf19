"""Benchmark: what the walks lack, by which supporting components must act from outside.

The supporting wrench measures how far model and pattern are from a walk that balances by
itself (paper, 3.3).  Switching its components on from outside one set at a time shows which
of them a walk lacks:
- each shipped trial (its pattern adapted to its body, the shipped foot and gains) walked
  --duration seconds with none, y, yaw, y and yaw, and x, y and yaw from outside: how long it
  walks;
- the default walk with its trunk's height, pitch and roll held from outside (so that the legs
  produce no support), alone and with the lateral force from outside too: how long it walks,
  the yaw error's RMS and largest, and the share of the lateral force that repeats with the
  stride (a pattern's inconsistency repeats; a disturbance does not).

    python benchmarks/isolation.py [--duration 20] [--json FILE]
"""

from __future__ import annotations

import argparse
import json
from dataclasses import replace

import numpy as np

import gaitsim
from gaitsim.walking import default_walk_parameters
from validity import SUBJECTS, fitted_body

OUTSIDE = ((), ("y",), ("yaw",), ("y", "yaw"), ("x", "y", "yaw"))
HELD = ("z", "pitch", "roll")


def supported(walk: gaitsim.Walk, outside: tuple[str, ...]) -> gaitsim.Walk:
    """The walk on its foot's default parameters with exactly the outside components from
    outside, sharing its adapted pattern, start and compiled model (Walk.varied)."""
    params = default_walk_parameters(walk.subject.foot_model)
    return walk.varied(replace(params, support=params.support.from_outside(outside)))


def trial_walks(trial, duration: float) -> dict[str, float]:
    """How long a trial's adapted pattern walks with each set of OUTSIDE components [s]."""
    fitted, height = fitted_body(trial)
    walk = gaitsim.Walk(pattern=fitted.pattern, height=height, mass=trial.mass, adapt=True)
    walked = {}
    for outside in OUTSIDE:
        result = supported(walk, outside).run(duration)
        walked[",".join(outside) or "none"] = float(result.t[-1] - result.t[0])
    return walked


def held_walk(walk: gaitsim.Walk, lateral: bool, duration: float) -> dict:
    """The default walk with HELD (and y, if lateral) from outside: its yaw error and the
    lateral force's stride-periodic share."""
    walk = supported(walk, HELD + ("y",) * lateral)
    result = walk.run(duration)
    yaw = np.degrees(result.q[:, 3] - result.targets[:, 3])
    row = {"walked_s": float(result.t[-1] - result.t[0]),
           "yaw_error_rms_deg": float(np.sqrt(np.mean(yaw ** 2))),
           "yaw_error_max_deg": float(np.max(np.abs(yaw)))}
    if lateral:
        row["lateral_force_rms_n"], row["periodic_rms_n"] = periodic_share(
            result.t, result.supporting_wrench[:, 1], walk.pattern.period)
    return row


def periodic_share(t: np.ndarray, force: np.ndarray, period: float, skip: float = 2.0,
                   bins: int = 100) -> tuple[float, float]:
    """RMS of a force after ``skip`` seconds and of its mean over the stride's phase [N]."""
    keep = t > skip
    phase = np.minimum((t[keep] % period / period * bins).astype(int), bins - 1)
    mean = np.bincount(phase, force[keep], bins) / np.maximum(np.bincount(phase, None, bins), 1)
    rms = lambda f: float(np.sqrt(np.mean(f ** 2)))
    return rms(force[keep]), rms(mean[phase])


def tables(trials: dict[str, dict], held: dict[str, dict], duration: float) -> str:
    walks = lambda s: f"{duration:g} s" if s >= duration - 1e-9 else f"falls at {s:.2f} s"
    names = [",".join(o) or "none" for o in OUTSIDE]
    lines = ["| trial | " + " | ".join(f"from outside: {n}" for n in names) + " |",
             "|" + "---|" * (len(names) + 1)]
    lines += [f"| {name} | " + " | ".join(walks(row[n]) for n in names) + " |"
              for name, row in trials.items()]
    lines += ["", "| default walk, from outside | walks | yaw error RMS / largest deg | "
              "lateral force RMS N (periodic with the stride) |", "|---|---|---|---|"]
    for name, row in held.items():
        force = (f"{row['lateral_force_rms_n']:.0f} ({row['periodic_rms_n']:.0f})"
                 if "periodic_rms_n" in row else "-")
        lines.append(f"| {name} | {walks(row['walked_s'])} | {row['yaw_error_rms_deg']:.1f} / "
                     f"{row['yaw_error_max_deg']:.1f} | {force} |")
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=20.0, help="each walk [s] (20)")
    parser.add_argument("--json", help="also write the figures as JSON here")
    args = parser.parse_args()
    trials = {}
    for trial in SUBJECTS:
        trials[trial.name] = trial_walks(trial, args.duration)
        print(f"{trial.name}: done", flush=True)
    default = gaitsim.Walk()
    held = {", ".join(HELD + ("y",) * lateral): held_walk(default, lateral, args.duration)
            for lateral in (False, True)}
    print(tables(trials, held, args.duration))
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"duration_s": args.duration, "trials": trials, "held": held}, f,
                      indent=1)


if __name__ == "__main__":
    main()
