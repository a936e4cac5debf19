"""`gaitsim walk`: the main job, a walk on the gait pattern streamed into a results folder (with
--trial, on the pattern fitted to one's own trial, and with --grf validated against its plates)."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from gaitsim.analysis.feedforward import trial_feedforward
from gaitsim.analysis.gait import format_summary
from gaitsim.analysis.validation import VALIDATE_SKIP
from gaitsim.body.skeleton import REVOLUTE_NAMES
from gaitsim.body.subject import load_subject
from gaitsim.cli import options
from gaitsim.cli.validate import validated
from gaitsim.common.errors import InputError
from gaitsim.patterns import load_pattern
from gaitsim.patterns.trial import fit_trial
from gaitsim.reports.validation import VALIDATION
from gaitsim.results.folder import ResultsFolder
from gaitsim.simulate import Run
from gaitsim.walk import FIGURES, Walk

TRIAL_FILES = ("pattern.json",)


def add_parser(sub) -> None:
    walk = sub.add_parser("walk", help="walk on the gait pattern; the main job")
    walk.add_argument("--subject", help="subject TOML (default: the average male)")
    options.add_body(walk)
    walk.add_argument("--pattern", help="gait pattern JSON from `gaitsim fit` (default: shipped)")
    walk.add_argument("--trial", metavar="MOTION", help="walk on one's own trial: the pattern "
                      "fitted to this OpenSim motion (as `gaitsim fit` does), into the results "
                      "folder as pattern.json; without --height, the body gets the height "
                      "that the trial's legs imply")
    walk.add_argument("--grf", metavar="FORCES", help="with --trial: its per-foot force plates, "
                      "for the gait events and, after a complete walk, for `gaitsim validate` "
                      "into the same folder (against --mass, the measured body's)")
    walk.add_argument("--duration", type=float, default=10.0, help="simulated time [s] (10)")
    walk.add_argument("--out", help="results folder (default results/walk)")
    walk.add_argument("--support", help="the supporting components applied from outside, e.g. "
                      "x,y,z,yaw,pitch,roll, or none (default: none)")
    walk.add_argument("--push", action="append", default=[], metavar="START,DURATION,FX,FY,FZ",
                      help="push the lower trunk: from START for DURATION [s] with the force "
                      "(FX forward, FY left, FZ up) [N] at the hip-centre midpoint; repeatable")
    walk.add_argument("--no-balance", action="store_true", help="walk the pattern as measured, "
                      "without the trunk sway correction that centres the needed COP")
    walk.add_argument("--adapt", action="store_true", help="adapt the pattern to the body "
                      "first: the least change of the legs' sagittal angles and the trunk's "
                      "height that puts the heel at the ground at the measured heel strike and "
                      "the foot's last point at the measured toe-off (the pattern's gait events)")
    walk.add_argument("--feedforward", action="store_true", help="with --trial and --grf: "
                      "the driving torques carry the trial's own inverse dynamics (its joint "
                      "moments on this body, over the pattern's stride) beside their feedback")
    walk.add_argument("--replay", type=float, metavar="RATE", help="play the pattern RATE "
                      "times as fast (1.15: 15 %% faster, the same strides in less time)")
    options.add_gains(walk)
    options.add_integrator(walk)
    options.refuse_empty(walk)
    walk.set_defaults(func=command)


def command(args) -> int:
    settings, duration = options.settings(args), options.duration(args.duration)
    pushes = options.pushes(args.push, duration)
    if args.grf and duration <= VALIDATE_SKIP:
        raise InputError(f"with --grf, the walk is validated on its stances after "
                         f"{VALIDATE_SKIP:g} s: give more than that", where="--duration")
    extra = (TRIAL_FILES + VALIDATION) if args.trial else ()
    folder = ResultsFolder(args.out or "results/walk", FIGURES + extra, "--out")
    pattern, fitted = _pattern(args)
    if args.replay is not None:
        pattern = load_pattern(pattern).replayed(args.replay)
    subject = _subject(args, pattern)
    walk = Walk(subject, pattern, options.params(args, subject),
                support=options.support(args.support), balance=not args.no_balance,
                adapt=args.adapt, feedforward=_feedforward(args, fitted, subject))
    run, walked = walk.run_to(folder, duration, settings, progress=not args.quiet, pushes=pushes)
    print(format_summary(walked))
    status = report("walk", run, folder)
    if args.trial:
        pattern.to_json(folder.path / TRIAL_FILES[0])
        if args.grf and status == 0:
            status = validated(folder.path, Path(args.grf), walk.subject.mass, VALIDATE_SKIP)
    return status


def _pattern(args):
    """--pattern, or the pattern fitted to --trial (--grf: its force plates), or None; and the
    fitted trial (None without --trial)."""
    if args.trial and args.pattern:
        raise InputError("--trial and --pattern exclude each other", where="--trial")
    if args.grf and not args.trial:
        raise InputError("needs --trial: the forces of the trial walked", where="--grf")
    if args.trial:
        trial = fit_trial(args.trial, args.grf)
        for warning in trial.warnings:
            print(f"gaitsim walk: warning: {warning}", file=sys.stderr)
        return trial.pattern, trial
    return args.pattern, None


def _feedforward(args, fitted, subject):
    """The trial's own inverse dynamics as the driving torques' feedforward (--feedforward)."""
    if not args.feedforward:
        return None
    if fitted is None or args.grf is None:
        raise InputError("needs --trial and --grf: the inverse dynamics of the trial walked",
                         where="--feedforward")
    if args.replay is not None:
        raise InputError("the trial's torques belong to its own speed: not with --replay",
                         where="--feedforward")
    feedforward = trial_feedforward(fitted, args.trial, args.grf, subject)
    largest = np.abs(np.asarray(feedforward.coefficients)).sum(axis=1)
    print(f"gaitsim walk: feedforward: the trial's joint moments on this body, up to "
          f"{largest.max():.0f} N m ({REVOLUTE_NAMES[int(np.argmax(largest))]})", file=sys.stderr)
    return feedforward


def _subject(args, pattern):
    """The body walked: as options.subject makes it, except that a trial walked without
    --height or --subject gets the height its kinematics imply (patterns/stature.py)."""
    height = None
    if args.trial and args.height is None and args.subject is None:
        stature = pattern.provenance["stature"]
        if stature is None:
            raise InputError("no complete stance to estimate the subject's height from: give "
                             "--height", file=args.trial)
        print(f"gaitsim walk: height {stature['height_m']:.3f} m, {stature['how']} "
              f"(--height to give it)", file=sys.stderr)
        height = stature["height_m"]
    if args.trial and args.mass is None and args.subject is None:
        print(f"gaitsim walk: mass {load_subject().mass:g} kg, the average male's (--mass to "
              f"give the subject's)", file=sys.stderr)
    return options.subject(args, height)


def report(name: str, run: Run, folder: ResultsFolder) -> int:
    """One line on how the run went; the exit status: 0, 1 (failed or fell), 128 + signal."""
    simulated = folder.t_span[1] - folder.t_span[0]
    wall = max(run.wall_seconds, 1e-9)
    print(f"{name}: {run.status}, {simulated:.3f} s simulated in {wall:.2f} s "
          f"({simulated / wall:.1f}x real time), {run.solver_stats['nsteps']} steps "
          f"({'CVODES directly' if run.solver_stats['direct_chunks'] else 'through CasADi'}); "
          f"results in {folder.path}")
    if run.status == "complete":
        return 0
    print(f"gaitsim: {run.message}", file=sys.stderr)
    return 128 + run.signal if run.status == "interrupted" else options.EXIT_FAILED
