"""`gaitsim fit MOTION [--grf GRF]`: fit a gait pattern to a measured walking trial.

Writes the pattern (JSON) and, with --report-dir, the residual table (CSV), the Fig. 6-like
plot (PNG) and where the pattern puts the feet of the built-in body against the ground
(reports/ground.py, JSON); prints the residual table.  Bad input is reported with its file and
line or column and exit status 2, and then nothing is written.  A pattern file edited by hand
since gaitsim wrote it (its signature no longer matches) is not overwritten.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from gaitsim.analysis.gait import format_ground
from gaitsim.body.subject import load_subject
from gaitsim.cli import options
from gaitsim.common.atomic import write_png
from gaitsim.common.errors import InputError
from gaitsim.common.outputs import check_file, check_folder, claim_folder, json_format
from gaitsim.common.signed import edited
from gaitsim.patterns import report
from gaitsim.patterns.fit import DEFAULT_HARMONICS
from gaitsim.patterns.pattern import FORMAT, MAX_HARMONICS
from gaitsim.patterns.trial import fit_trial
from gaitsim.reports.ground import GROUND_JSON, ground_report
from gaitsim.viz import residuals

RESIDUALS_CSV = "pattern_residuals.csv"
RESIDUALS_PNG = "pattern_residuals.png"
STEPS_CSV = "pattern_steps.csv"
MAX_BELT_SPEED = 10.0  # m/s: beyond any treadmill's belt (a speed in km/h is refused above it)


def add_parser(subparsers) -> argparse.ArgumentParser:
    """Register the `fit` subcommand on an argparse subparsers object."""
    parser = subparsers.add_parser(
        "fit", help="fit a periodic, symmetric gait pattern to a measured walking trial",
        description=__doc__.splitlines()[0])
    parser.add_argument("motion", metavar="MOTION",
                        help="joint angles: OpenSim .mot/.sto or CSV (gait2392 or Rajagopal)")
    parser.add_argument("--grf", metavar="GRF",
                        help="per-foot ground reaction forces for the gait events "
                             "(default: events from the kinematics)")
    parser.add_argument("--harmonics", metavar="N", type=int,
                        help="number of Fourier harmonics (default: as many as the kinematics' "
                             "low-pass cut-off allows, by Winter's residual analysis, at most "
                             f"{DEFAULT_HARMONICS})")
    parser.add_argument("--belt-speed", metavar="M_PER_S", type=float,
                        help="treadmill belt speed in m/s (default: estimated on a treadmill)")
    parser.add_argument("--out", metavar="PATTERN.json", default="pattern.json",
                        help="pattern file to write (default pattern.json)")
    parser.add_argument("--report-dir", metavar="DIR",
                        help=f"folder for {RESIDUALS_CSV} and {RESIDUALS_PNG}")
    options.refuse_empty(parser)
    parser.set_defaults(func=run)
    return parser


def run(args: argparse.Namespace) -> int:
    """Fit, write and report; 0 on success, 2 on bad input (with nothing written)."""
    try:
        _numbers(args)
        out, folder = _outputs(args)
        trial = fit_trial(args.motion, args.grf, args.harmonics, args.belt_speed)
        rows = report.residual_table(trial.pattern.residuals)
        fig = residuals.figure(trial) if folder is not None else None
    except InputError as exc:
        print(f"gaitsim fit: error: {exc}", file=sys.stderr)
        return 2
    if fig is not None:  # claimed first: the pattern file may be in it
        inside = (out.name,) if out.resolve().parent == folder.resolve() else ()
        claim_folder(folder, (RESIDUALS_CSV, RESIDUALS_PNG, GROUND_JSON, STEPS_CSV, *inside),
                     "--report-dir")
    trial.pattern.to_json(out)
    per_step = report.step_residuals(trial)
    if fig is not None:
        report.write_csv(rows, folder / RESIDUALS_CSV)
        report.write_steps_csv(per_step, folder / STEPS_CSV)
        write_png(fig, folder / RESIDUALS_PNG)
    belt = trial.pattern.provenance["belt_speed"]
    for warning in trial.warnings:
        print(f"gaitsim fit: warning: {warning}", file=sys.stderr)
    steps = len(trial.clock.strikes) - 1
    print(f"stride {trial.pattern.period:.4f} s, {steps} step{'s' * (steps != 1)} "
          f"({trial.clock.strides:g} strides) fitted, "
          f"{trial.pattern.harmonics} harmonics, belt speed {belt['m_per_s']:.3f} m/s "
          f"({belt['how']})")
    low = trial.pattern.provenance["low_pass"]
    print(f"the kinematics' cut-off by residual analysis: {low['cutoff_hz']:.1f} Hz "
          f"(sampled at {low['sampling_hz']:.0f} Hz); the series' {low['harmonics']} harmonics "
          f"keep up to {low['series_cutoff_hz']:.1f} Hz"
          + ("" if low["harmonics_chosen"] else " (--harmonics)"))
    stature = trial.pattern.provenance["stature"]
    if stature is not None:
        print(f"the subject's height, {stature['how']}: {stature['height_m']:.2f} m")
    print(report.format_table(rows))
    print(report.format_steps(per_step))
    if folder is not None:  # the pattern on the built-in body: where it puts the feet
        ground = ground_report(trial, folder)
        stance, plates = ground["stance_fit"], ground["plates_force_harmonics_bw"]
        print(f"on the built-in body ({load_subject().height:g} m): " + format_ground(ground))
        if plates is not None:
            print("the trial's force plates, by harmonic of the step frequency: "
                  + " ".join(f"{a:.3f}" for a in plates) + " body weights (as their mean force)")
        if stance is not None:
            print(f"its trailing foot fitted to the ground: {stance['misfit_rms_before_mm']:.1f}"
                  f" mm RMS off the hand-over of the weight before, "
                  f"{stance['misfit_rms_after_mm']:.1f} mm after")
    print(f"wrote {out}")
    return 0


def _numbers(args: argparse.Namespace) -> None:
    """--harmonics and --belt-speed within what any trial allows, before the trial is read
    (fit_trial then checks the harmonics against the samples of the trial's stride)."""
    if args.harmonics is not None and not 1 <= args.harmonics <= MAX_HARMONICS:
        raise InputError(f"must be a whole number from 1 to {MAX_HARMONICS}, got "
                         f"{args.harmonics}", where="--harmonics")
    speed = args.belt_speed
    if speed is not None and not 0 <= speed <= MAX_BELT_SPEED:
        raise InputError(f"must be a belt speed from 0 to {MAX_BELT_SPEED:g} m/s, got {speed}",
                         where="--belt-speed")


def _outputs(args: argparse.Namespace) -> tuple[Path, Path | None]:
    """The pattern file and the report folder (None: no report), both checked before the fit:
    writable, and nothing there that gaitsim did not write (common/outputs.py) or that was edited
    since."""
    out = check_file(args.out, "--out", lambda p: json_format(p, FORMAT), "gait pattern")
    if edited(out):
        raise InputError("was edited since gaitsim wrote it (its content no longer matches "
                         "its signature); choose another path or remove it", file=out,
                         where="--out")
    folder = check_folder(args.report_dir, "--report-dir") if args.report_dir else None
    return out, folder

