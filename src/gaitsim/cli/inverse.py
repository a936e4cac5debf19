"""`gaitsim inverse`: the inverse dynamics of a measured trial beside the default walk's
driving torques, into an output folder.

The simulation side is the default walk, run here (Walk().run(duration)): a results folder's
torques.csv holds the driving torques without the virtual support's share, so it cannot give
the joints' whole torques.
"""

from __future__ import annotations

import io
import json
import math
import sys
from pathlib import Path

import numpy as np

from gaitsim.analysis.moment_comparison import against_simulation
from gaitsim.analysis.trial_inverse import (DEFAULT_HEIGHT, DEFAULT_MOTION, Filtering,
                                            measured_inverse)
from gaitsim.analysis.validation import DEFAULT_MASS, DEFAULT_PLATES, VALIDATE_SKIP
from gaitsim.cli import options
from gaitsim.common.atomic import write_png, write_text
from gaitsim.common.errors import InputError
from gaitsim.common.outputs import check_folder, claim_folder
from gaitsim.viz.inverse import inverse_figure
from gaitsim.walk import Walk

FILES = ("inverse_dynamics.csv", "comparison.csv", "comparison.json", "inverse_dynamics.png")
FORMAT = "gaitsim-inverse/1"
FIGURES = ("pearson_r", "rmse_nm", "rmse_percent_of_peak", "measured_peak_nm",
           "simulated_peak_nm")


def add_parser(sub) -> None:
    inv = sub.add_parser("inverse", help="inverse dynamics of a measured trial beside the "
                         "default walk's driving torques, per joint over the gait cycle")
    inv.add_argument("--motion", help="the trial's OpenSim coordinates (.mot/.sto/.csv); "
                     "default: the shipped subject01 treadmill trial")
    inv.add_argument("--grf", help="its per-foot force plates (force, COP, free moment); "
                     "needed with --motion")
    inv.add_argument("--mass", type=float, help=f"the measured subject's mass [kg] (subject01: "
                     f"{DEFAULT_MASS:g}), needed with --motion")
    inv.add_argument("--height", type=float, help="the measured subject's height [m] "
                     f"(subject01: {DEFAULT_HEIGHT:g}), needed with --motion")
    inv.add_argument("--cutoff", type=float, default=Filtering().motion_cutoff,
                     help="low-pass cut-off of motion and forces [Hz] "
                     f"({Filtering().motion_cutoff:g})")
    inv.add_argument("--duration", type=float, default=20.0,
                     help="the default walk's simulated time [s] (20)")
    inv.add_argument("--skip", type=float, default=VALIDATE_SKIP, help="leave out the walk's "
                     f"cycles starting before this time [s] ({VALIDATE_SKIP:g})")
    inv.add_argument("--out", default="results/inverse", help="output folder "
                     "(results/inverse)")
    inv.set_defaults(func=command)


def _trial(args) -> tuple[Path, Path, float, float]:
    """--motion, --grf, --mass and --height, or the shipped subject01 trial without them."""
    given = {"--motion": args.motion, "--grf": args.grf, "--mass": args.mass,
             "--height": args.height}
    for name in ("--mass", "--height"):
        if given[name] is not None and not (given[name] > 0 and math.isfinite(given[name])):
            raise InputError(f"must be a positive number, got {given[name]!r}", where=name)
    if args.motion is None and args.grf is None:
        return (DEFAULT_MOTION, DEFAULT_PLATES, args.mass or DEFAULT_MASS,
                args.height or DEFAULT_HEIGHT)
    for name, value in given.items():
        if value is None:
            raise InputError("is needed with --motion and --grf", where=name)
    return Path(args.motion), Path(args.grf), args.mass, args.height


def command(args) -> int:
    out = check_folder(args.out, "--out")
    motion, grf, mass, height = _trial(args)
    duration = options.duration(args.duration)
    try:
        filtering = Filtering(args.cutoff, args.cutoff)
        measured = measured_inverse(motion, grf, mass, height, filtering=filtering)
    except InputError as err:
        if err.file is None and "cutoff" in str(err.where):
            raise InputError(err.reason, where="--cutoff") from None
        raise
    walk = Walk()
    result = walk.run(duration)
    if not result.complete:
        print(f"gaitsim: error: the default walk did not complete ({result.status}: "
              f"{result.message})", file=sys.stderr)
        return options.EXIT_FAILED
    try:
        doc = against_simulation(measured, result, args.skip)
    except InputError as err:
        print(f"gaitsim: error: {err}", file=sys.stderr)
        return options.EXIT_FAILED
    claim_folder(out, FILES, "--out")
    _write(out, measured, doc, walk.subject.segment_mass, args)
    for name in ("hip_flexion_r", "knee_flexion_r", "ankle_dorsiflexion_r"):
        c = doc["joints"][name]
        print(f"{name}: r {c['pearson_r']:.3f}, RMSE {c['rmse_nm']:.1f} N m "
              f"({c['rmse_percent_of_peak']:.0f} % of the measured peak)")
    res = doc["residual"]
    print(f"root residual force {res['force_magnitude_n']:.1f} N RMS "
          f"({res['force_magnitude_percent_bw']:.1f} % body weight)")
    print(f"wrote {out}/ ({', '.join(FILES)})")
    return 0


def _write(out: Path, measured, doc: dict, sim_mass: float, args) -> None:
    """The four files: per-sample moments, the figures as CSV and JSON, the figure."""
    names, values = measured.moments.table
    buf = io.StringIO()
    np.savetxt(buf, values, fmt="%.9g", delimiter=",", header=",".join(names), comments="")
    write_text(out / FILES[0], buf.getvalue())
    rows = ["joint," + ",".join(FIGURES)]
    rows += [name + "," + ",".join("" if c[k] is None else f"{c[k]:.6g}" for k in FIGURES)
             for name, c in doc["joints"].items()]
    write_text(out / FILES[1], "\n".join(rows) + "\n")
    plain = {**doc, "measured_mean_nm": doc["measured_mean_nm"].tolist(),
             "simulated_mean_nm": doc["simulated_mean_nm"].tolist()}
    write_text(out / FILES[2], json.dumps(
        {"format": FORMAT, "motion": str(measured.motion), "grf": str(measured.grf),
         "cutoff_hz": args.cutoff, "duration_s": args.duration, "skip_s": args.skip,
         "simulated_mass_kg": sim_mass, **plain}, indent=1, sort_keys=True) + "\n")
    write_png(inverse_figure(doc["measured_mean_nm"], doc["simulated_mean_nm"], doc["joints"]),
              out / FILES[3])
