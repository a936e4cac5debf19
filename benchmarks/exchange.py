"""Benchmark: whether a trial's walk fails by its pattern or by its body, and by which rows.

Each shipped trial with joint angles and per-foot plates is fitted as `benchmarks/validity.py`
fits it (its pattern, its body) and walked --duration seconds on the shipped foot and gains,
without support, four ways:
- its pattern on subject01's body (the default subject's height and mass);
- subject01's pattern on its body;
- its pattern with the sagittal rows of subject01's (SAGITTAL: the lower trunk's pitch, the
  trunk's flexion, both legs' hip and knee flexion and ankle dorsiflexion), on subject01's body;
- its pattern with the frontal and transverse rows of subject01's (the others of ROWS), the same.
A row exchanged keeps its Fourier coefficients: it plays at the receiving pattern's stride
period.  The receiving pattern's gait events and provenance stay, and each walk fits its
pattern to its body (balance sway, sole levelling, height) as any walk does.

    python benchmarks/exchange.py [--duration 20] [--json FILE]
"""

from __future__ import annotations

import argparse
import json

import gaitsim
from gaitsim.body.skeleton import index
from gaitsim.patterns.pattern import GaitPattern
from validity import SAGITTAL as SAGITTAL_JOINTS
from validity import SUBJECTS, fitted_body

SAGITTAL = ("lower_trunk_pitch", "trunk_flexion") + tuple(
    f"{joint}_{side}" for joint in SAGITTAL_JOINTS for side in "rl")
ROWS = SAGITTAL + ("lower_trunk_ty", "lower_trunk_roll", "lower_trunk_yaw") + tuple(
    f"{joint}_{side}" for joint in ("hip_adduction", "hip_rotation") for side in "rl")
OTHERS = tuple(r for r in ROWS if r not in SAGITTAL)


def exchanged(host: GaitPattern, donor: GaitPattern, rows: tuple[str, ...]) -> GaitPattern:
    """The host pattern with the named rows' coefficients taken from the donor (the same
    harmonics), at the host's period, with the host's provenance."""
    coefficients = host.coefficients.copy()
    for name in rows:
        coefficients[index(name)] = donor.coefficients[index(name)]
    return GaitPattern(host.period, coefficients, host.provenance, host.residuals)


def walked(pattern: GaitPattern, height: float, mass: float, duration: float,
           params=None) -> float | None:
    """How long the pattern walks on that body (params: the reference body's parameters; None:
    the foot's default walk): None for the whole duration, else when it falls [s]."""
    result = gaitsim.Walk(pattern=pattern, params=params, height=height, mass=mass).run(duration)
    return None if result.status == "complete" else float(result.t[-1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=20.0, help="each walk [s] (20)")
    parser.add_argument("--json", help="also write the rows as JSON here")
    args = parser.parse_args()
    default, *others = SUBJECTS
    reference, height = fitted_body(default)
    rows = []
    for trial in others:
        fitted, own_height = fitted_body(trial)
        pattern, donor = fitted.pattern, reference.pattern
        ways = {"on subject01's body": walked(pattern, height, default.mass, args.duration),
                "subject01's pattern on its body": walked(donor, own_height, trial.mass,
                                                          args.duration),
                "with subject01's sagittal rows": walked(exchanged(pattern, donor, SAGITTAL),
                                                         height, default.mass, args.duration),
                "with subject01's other rows": walked(exchanged(pattern, donor, OTHERS),
                                                      height, default.mass, args.duration)}
        rows.append({"subject": trial.name, **ways})
        print(f"{trial.name}: done", flush=True)
    names = list(rows[0])[1:]
    print("| subject | " + " | ".join(names) + " |\n|" + "---|" * (len(names) + 1))
    for r in rows:
        cells = [f"{args.duration:g} s" if r[n] is None else f"falls at {r[n]:.2f} s"
                 for n in names]
        print(f"| {r['subject']} | " + " | ".join(cells) + " |")
    if args.json:
        with open(args.json, "w", encoding="utf-8") as out:
            json.dump(rows, out, indent=1)


if __name__ == "__main__":
    main()
