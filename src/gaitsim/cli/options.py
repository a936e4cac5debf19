"""Options shared by the commands, checked with the option's name in every message."""

from __future__ import annotations

import math
import sys
from pathlib import Path

from gaitsim.body.subject import BOUNDS, Subject, load_subject, scale_subject, with_foot
from gaitsim.body.toes import DEFAULT_FOOT, FOOT_MODELS
from gaitsim.common.errors import InputError
from gaitsim.common.outputs import check_folder, listed
from gaitsim.control.push import Push
from gaitsim.control.tuned import read_gains
from gaitsim.dynamics import ModelParameters
from gaitsim.simulate import IntegratorSettings
from gaitsim.walking import walk_parameters

EXIT_FAILED = 1  # a run that failed or fell; nothing sound to validate
# Fields the library checks that an option of the same name sets: its errors name the option.
OPTION_FIELDS = ("height", "mass", "support", "replay", "fraction")


def as_option(err: InputError) -> InputError:
    """A library error about a field set by an option, naming the option instead."""
    if err.file is None and err.where in OPTION_FIELDS:
        return InputError(err.reason, where=f"--{err.where}")
    return err


def add_body(command) -> None:
    (low_h, high_h), (low_m, high_m) = BOUNDS["height"], BOUNDS["mass"]
    command.add_argument("--height", type=float, help=f"scale the subject to this height [m] "
                         f"({low_h:g}-{high_h:g}): lengths in proportion")
    command.add_argument("--mass", type=float, help=f"scale the subject to this mass [kg] "
                         f"({low_m:g}-{high_m:g}): diameters so that the segments weigh it")
    add_foot(command)


def add_foot(command) -> None:
    command.add_argument("--foot", choices=FOOT_MODELS, help="the feet's model: paper (one "
                         "rigid body, the paper's five points), toes (a toe segment on a "
                         "passive MTP joint) or heelpad (the paper's foot with its heel, "
                         "metatarsal and toe points under pads, and sole patches) (default: "
                         f"{DEFAULT_FOOT})")


def add_gains(command) -> None:
    command.add_argument("--gains", metavar="FILE", help="the stabiliser and virtual-support "
                         "gains of a tuned-gains file that `gaitsim tune` wrote (default: the "
                         "foot's shipped gains)")


def gains(args, subject: Subject) -> dict[str, float] | None:
    """--gains: the gains of a tuned-gains file, or None.  A file tuned for another foot model
    is taken, with a warning."""
    if not args.gains:
        return None
    values, foot = read_gains(args.gains)
    if foot is not None and foot != subject.foot_model:
        print(f"gaitsim: warning: {args.gains} was tuned for the {foot} foot, used on the "
              f"{subject.foot_model} foot", file=sys.stderr)
    return values


def params(args, subject: Subject) -> ModelParameters | None:
    """The walk's parameters with --gains, or None (the foot's default walk)."""
    values = gains(args, subject)
    return None if values is None else walk_parameters(values, subject.foot_model)


def add_integrator(command) -> None:
    d = IntegratorSettings()
    command.add_argument("--rtol", type=float, default=d.rtol,
                         help=f"relative tolerance ({d.rtol:g})")
    command.add_argument("--atol", type=float, default=d.atol,
                         help=f"absolute tolerance ({d.atol:g})")
    command.add_argument("--max-step", type=float, default=d.max_step,
                         help=f"largest step [s] ({d.max_step:g})")
    command.add_argument("--quiet", action="store_true", help="no progress bar")


def results_folder(path: str) -> Path:
    """A results folder that gaitsim wrote and may add files to (validate, view, animate)."""
    folder = Path(path)
    if listed(folder) is None:
        raise InputError("not a results folder of gaitsim (no .gaitsim marker)", file=folder)
    check_folder(folder, "results")
    return folder


def subject(args, height: float | None = None) -> Subject:
    """The subject TOML (default: the average male) with --foot, scaled to --height (or
    height, where the command found one) and --mass if given."""
    return scale_subject(with_foot(load_subject(args.subject), args.foot),
                         args.height if height is None else height, args.mass)


def settings(args) -> IntegratorSettings:
    return IntegratorSettings(rtol=args.rtol, atol=args.atol, max_step=args.max_step)


def duration(value: float) -> float:
    if not (value > 0 and math.isfinite(value)):
        raise InputError(f"must be a positive number of seconds, got {value!r}",
                         where="--duration")
    return value


def workers(value: int | None) -> int | None:
    """--workers: a number of processes, or None for one per core."""
    if value is not None and not 1 <= value <= 1024:
        raise InputError(f"must be a number of processes from 1 to 1024, got {value}",
                         where="--workers")
    return value


def support(text: str | None) -> list[str] | None:
    """--support "x,y" -> ["x", "y"]; "none" -> []; absent -> None (the walk's own)."""
    if text is None:
        return None
    names = [n.strip() for n in text.split(",") if n.strip()]
    if names == ["none"]:
        return []
    if not names:
        raise InputError("needs component names or 'none'", where="--support")
    return names  # their names are checked by SupportingWrench.from_outside


def push(text: str) -> Push:
    """--push START,DURATION,FX,FY,FZ (s, s, N in the world's axes) -> a Push."""
    try:
        values = [float(v) for v in text.split(",")]
    except ValueError:
        values = []
    if len(values) != 5:
        raise InputError(f"expected START,DURATION,FX,FY,FZ (s, s, N), got {text!r}",
                         where="--push")
    try:
        return Push(*values)
    except InputError as err:
        raise InputError(f"{err.where}: {err.reason}", where="--push") from None
