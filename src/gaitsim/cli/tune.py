"""`gaitsim tune`: the stabiliser gains searched with CMA-ES, in parallel (studies/tuning.py)."""

from __future__ import annotations

import math

from gaitsim.body.person import parse_body
from gaitsim.body.subject import load_subject, with_foot
from gaitsim.cli import options
from gaitsim.common import interrupts
from gaitsim.common.errors import InputError
from gaitsim.common.outputs import check_file, json_format
from gaitsim.control.tuned import centre_gains
from gaitsim.patterns.pattern import REPLAY_RATES, GaitPattern
from gaitsim.studies.robustness import RobustnessSettings
from gaitsim.studies.tuning import (FORMAT, TUNE_PLATES_UNTIL, TuneSettings, pattern_body, tune,
                                    write)


def add_parser(sub) -> None:
    tuning = sub.add_parser("tune", help="search stabiliser gains with CMA-ES, in parallel")
    tuning.add_argument("--subject", help="subject TOML (default: the average male)")
    options.add_foot(tuning)
    d = TuneSettings()
    tuning.add_argument("--duration", type=float, default=d.duration,
                        help="walk per candidate [s] (%(default)g)")
    tuning.add_argument("--generations", type=int, default=d.generations,
                        help="CMA-ES generations (%(default)d)")
    tuning.add_argument("--popsize", type=int, default=d.popsize,
                        help="candidates per generation (%(default)d)")
    tuning.add_argument("--seed", type=int, default=d.seed, help="random seed (%(default)d)")
    tuning.add_argument("--workers", type=int, help="processes (default: one per core)")
    tuning.add_argument("--scheduler", help="a dask.distributed scheduler's address "
                        "(tcp://host:8786) to run the candidates on; default: local processes")
    tuning.add_argument("--scaled", help="scaled subjects each candidate also walks, "
                        "HEIGHTxMASS in m and kg, comma-separated, or none (default: "
                        + ",".join(f"{h:g}x{m:g}" for h, m in d.subjects) + ")")
    tuning.add_argument("--grf-weight", type=float, default=d.grf_weight,
                        help="weight of the nominal walk's GRF error against subject01's plates "
                        f"(their stances before {TUNE_PLATES_UNTIL:g} s) in the cost (0: none)")
    tuning.add_argument("--pattern", metavar="FILE[@HEIGHTxMASS]", help="the gait pattern "
                        "JSON (from `gaitsim fit`) of the nominal walk, its contact variations "
                        "and the scaled subjects, on the subject's body or the one given "
                        "(default: the shipped pattern, subject01's)")
    tuning.add_argument("--patterns", help="gait pattern JSON files (from `gaitsim fit`), "
                        "comma-separated, that each candidate also walks, on the subject's body "
                        "or, as FILE@HEIGHTxMASS, on the subject scaled to that body")
    tuning.add_argument("--replays", help="rates, comma-separated (0.85,1.15: 15 %% slower "
                        "and faster), at which each candidate also walks every pattern, the "
                        "subject's and each of --patterns, replayed")
    tuning.add_argument("--pushes", help="pushes each candidate's nominal walk also "
                        "survives, DIRECTION@PHASE comma-separated (forward, backward, left, "
                        "right; the share of the stride), or all (the four directions at 0, "
                        "0.25, 0.5, 0.75): 8 s pushed by --push-impulse over 0.1 s")
    tuning.add_argument("--push-impulse", type=float, default=d.push_impulse,
                        help="each push of --pushes [N s] (%(default)g)")
    tuning.add_argument("--hold", help="gains held at their start values (the shipped ones, or "
                        "--gains'), comma-separated, e.g. eta_z,psi_z: the search moves the "
                        "others")
    tuning.add_argument("--gains", metavar="FILE", help="a tuned-gains file of an earlier "
                        "`gaitsim tune` to start the search from, or centre: each gain at the "
                        "geometric centre of its bounds, a start no walk chose (default: the "
                        "foot's shipped gains)")
    tuning.add_argument("--drift-weight", type=float, default=d.drift_weight,
                        help="cost per metre of each walk's lateral drift (the trunk's lateral "
                        "distance from its pattern's path over the last stride), beyond its "
                        "share of the deviation (%(default)g: none)")
    tuning.add_argument("--adapt", action="store_true", help="every pattern walked adapted to "
                        "its body first, as walk --adapt does")
    tuning.add_argument("--out", default="tuned_walk.json", help="where to write the gains")
    options.refuse_empty(tuning)
    tuning.set_defaults(func=command)


def command(args) -> int:
    scaled = {} if args.scaled is None else {"subjects": scaled_bodies(args.scaled)}
    if args.patterns:
        scaled["patterns"] = tuple(_pattern_item(p, "--patterns")
                                   for p in args.patterns.split(","))
    if args.replays:
        scaled["replays"] = tuple(_replay_rate(r) for r in args.replays.split(","))
    if args.pushes:
        scaled["pushes"] = push_cells(args.pushes)
    if args.hold:
        scaled["hold"] = tuple(name.strip() for name in args.hold.split(","))
    subject = with_foot(load_subject(args.subject), args.foot)
    if args.pattern:
        scaled["pattern"] = _pattern_item(args.pattern, "--pattern")
    if args.gains == "centre":
        scaled["start"] = tuple(centre_gains().items())
    elif args.gains:
        scaled["start"] = tuple(options.gains(args, subject).items())
    settings = options.checked(
        TuneSettings, "tune.", {"start": "--gains", "subjects": "--scaled",
                                "pattern": "--pattern", "grf_weight": "--grf-weight"},
        duration=options.duration(args.duration), generations=args.generations,
        popsize=args.popsize, seed=args.seed, grf_weight=args.grf_weight,
        drift_weight=args.drift_weight, push_impulse=args.push_impulse, adapt=args.adapt,
        **scaled)
    options.workers(args.workers)
    check_file(args.out, "--out", lambda p: json_format(p, FORMAT), "tuned-gains file")
    found = tune(subject, settings, args.workers, scheduler=args.scheduler)
    write(found, args.out)
    print(f"best cost {found['cost']:.3f}: " + ", ".join(
        f"{k} {v:.4g}" for k, v in found["gains"].items()))
    print(f"wrote {args.out} ({found['status']})")
    stopped = interrupts.requested()
    return 128 + stopped if stopped else 0


def _pattern_item(item: str, where: str) -> str:
    """A --pattern or --patterns item, FILE or FILE@HEIGHTxMASS: the file read and the body
    checked once here, so that a bad one exits 2 before the search starts."""
    try:
        path, height, mass = pattern_body(item)
    except InputError as err:
        raise InputError(err.reason, where=where) from None
    GaitPattern.from_json(path)
    return path if height is None else f"{path}@{height:g}x{mass:g}"


def push_cells(text: str) -> tuple:
    """--pushes "left@0.5,right@0" -> (("left", 0.5), ("right", 0.0)); "all": every direction
    at the four phases of `gaitsim robustness`."""
    if text.strip() == "all":
        s = RobustnessSettings()
        return tuple((d, p) for d in s.directions for p in s.phases)
    cells = []
    for item in text.split(","):
        direction, _, phase = item.strip().partition("@")
        try:
            cells.append((direction, float(phase)))
        except ValueError:
            raise InputError(f"expected DIRECTION@PHASE items or all, got {item!r}",
                             where="--pushes") from None
    return tuple(cells)


def _replay_rate(text: str) -> float:
    """A --replays rate, within what GaitPattern.replayed takes."""
    low, high = REPLAY_RATES
    try:
        rate = float(text)
    except ValueError:
        rate = math.nan
    if not low <= rate <= high:
        raise InputError(f"expected rates from {low:g} to {high:g} such as 0.85,1.15, got "
                         f"{text!r}", where="--replays")
    return rate


def scaled_bodies(text: str, where: str = "--scaled") -> tuple:
    """--scaled "1.60x55,1.95x95" -> ((1.6, 55.0), (1.95, 95.0)); "none" -> ()."""
    if text.strip() == "none":
        return ()
    return tuple(parse_body(item, where) for item in text.split(","))
