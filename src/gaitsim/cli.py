"""The ``gaitsim`` command line: thin wrappers around the library."""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

from .errors import InputError

EXIT_BAD_INPUT, EXIT_FAILED = 2, 1



def _subject(args):
    """The subject TOML (default: the average male), scaled to --height and --mass if given."""
    from .body.subject import BOUNDS, load_subject, scale_subject

    subject = load_subject(args.subject)
    asked = {name: getattr(args, name) for name in BOUNDS}
    for name, value in asked.items():
        low, high = BOUNDS[name]
        if value is not None and not (math.isfinite(value) and low <= value <= high):
            raise InputError(f"must be between {low:g} and {high:g}, got {value!r}",
                             where=f"--{name}")
    if all(value is None for value in asked.values()):
        return subject
    return scale_subject(subject, subject.height if asked["height"] is None else asked["height"],
                         subject.mass if asked["mass"] is None else asked["mass"])


def _model(args) -> int:
    from .body.table import table1

    from .atomic import write_text
    from .body.biomod import biomod_text, written_by_gaitsim
    from .outputs import check_file

    subject = _subject(args)
    if args.biomod:
        check_file(args.biomod, "--biomod", written_by_gaitsim, ".bioMod")
    print(table1(subject))
    if args.biomod:
        write_text(args.biomod, biomod_text(subject))
        print(f"wrote {args.biomod}")
    return 0


def _settings(args):
    from .simulate import IntegratorSettings

    return IntegratorSettings(rtol=args.rtol, atol=args.atol, max_step=args.max_step)


PLOT_SECONDS = 10.0  # the figures show the run's last 10 s (all of a default walk)


def _stream(name: str, run, folder, biomod: str, args, observers=(), extra=None,
            figures=None) -> int:
    """Run into the results folder chunk by chunk; summary and figures at the end.  Signals
    only end the run (interrupts.py), so the folder is always finished and marked."""
    from . import interrupts
    from .results.window import Window

    window = Window(PLOT_SECONDS)
    with interrupts.deferred():
        folder.start(biomod, run.parameters)
        for chunk in run.chunks(args.duration, progress=not args.quiet):
            folder.add(chunk)
            window.add(chunk)
            for observer in observers:
                observer.add(chunk)
        recent = window.result(run.info())
        folder.finish(run.info(), extra() if extra else None, figures(recent) if figures else None)
    simulated = folder.t_span[1] - folder.t_span[0]
    wall = max(run.wall_seconds, 1e-9)
    print(f"{name}: {run.status}, {simulated:.3f} s simulated in {wall:.2f} s "
          f"({simulated / wall:.1f}x real time), {run.solver_stats['nsteps']} steps; "
          f"results in {folder.path}")
    if run.status == "complete":
        return 0
    print(f"gaitsim: {run.message}", file=sys.stderr)
    return 128 + run.signal if run.status == "interrupted" else EXIT_FAILED


def _simulate(args) -> int:
    from .body.biomod import GRAVITY
    from .body.subject import load_subject
    from .dynamics import Model, compile_model
    from .results.folder import ResultsFolder
    from .scenarios import stand
    from .simulate import Run
    from .viz.plots import grf_figure

    subject = load_subject(args.subject)
    settings = _settings(args)
    _duration(args.duration)
    folder = ResultsFolder(args.out or f"results/{args.scenario}", ("grf.png",), "--out")
    model = Model(subject)
    compiled = compile_model(model)
    x0, params, pattern = stand(subject)
    run = Run(compiled, x0, params, pattern, settings)
    weight = subject.segment_mass * GRAVITY
    return _stream(args.scenario, run, folder, model.biomod, args,
                   figures=lambda recent: {"grf.png": grf_figure(recent, weight)})


def _duration(value: float) -> None:
    if not (value > 0 and math.isfinite(value)):
        raise InputError(f"must be a positive number of seconds, got {value!r}",
                         where="--duration")


def _walk(args) -> int:
    from .analysis.gait import Strides, format_summary
    from .body.biomod import GRAVITY
    from .control.scaling import for_body
    from .dynamics import Model, compile_model
    from .patterns import default_pattern
    from .patterns.pattern import GaitPattern
    from .results.folder import ResultsFolder
    from .simulate import Run
    from .viz.plots import grf_figure, hip_flexion_figure
    from .walking import Fall, default_walk_parameters, fit_to_subject, initial_state

    subject = _subject(args)
    measured = GaitPattern.from_json(args.pattern) if args.pattern else default_pattern()
    settings = _settings(args)
    _duration(args.duration)
    params = for_body(_with_support(default_walk_parameters(), args.support), subject)
    folder = ResultsFolder(args.out or "results/walk", ("grf.png", "hip_flexion.png"), "--out")
    model = Model(subject)
    compiled = compile_model(model)
    pattern = fit_to_subject(measured, model, params.contact.k, balance=not args.no_balance)
    x0 = initial_state(pattern, model, params.contact.k)
    run = Run(compiled, x0, params, pattern, settings, stop=Fall())
    strides, walk = Strides(), {}

    def extra():
        walk.update(strides.summary(pattern, run.status, run.message))
        return {"walk": walk}

    weight = subject.segment_mass * GRAVITY
    status = _stream("walk", run, folder, model.biomod, args, [strides], extra,
                     lambda recent: {"grf.png": grf_figure(recent, weight),
                                     "hip_flexion.png": hip_flexion_figure(recent)})
    print(format_summary(walk))
    return status


def _tune(args) -> int:
    from . import interrupts
    from .outputs import check_file, json_format
    from .tune import FORMAT, TuneSettings, tune, write

    scaled = {} if args.scaled is None else {"subjects": _scaled_bodies(args.scaled)}
    settings = TuneSettings(duration=args.duration, generations=args.generations,
                            popsize=args.popsize, seed=args.seed, **scaled)
    if args.workers is not None and not 1 <= args.workers <= 1024:
        raise InputError(f"must be a number of processes from 1 to 1024, got {args.workers}",
                         where="--workers")
    check_file(args.out, "--out", lambda p: json_format(p, FORMAT), "tuned-gains file")
    found = tune(args.subject, settings, args.workers)
    write(found, args.out)
    print(f"best cost {found['cost']:.3f}: " + ", ".join(
        f"{k} {v:.4g}" for k, v in found["gains"].items()))
    print(f"wrote {args.out} ({found['status']})")
    stopped = interrupts.requested()
    return 128 + stopped if stopped else 0


def _scaled_bodies(text: str) -> tuple:
    """--scaled "1.60x55,1.95x95" -> ((1.6, 55.0), (1.95, 95.0)); "none" -> ()."""
    if text.strip() == "none":
        return ()
    bodies = []
    for item in text.split(","):
        try:
            height, mass = (float(v) for v in item.split("x"))
        except ValueError:
            raise InputError(f"expected HEIGHTxMASS (m, kg) items or none, got {item!r}",
                             where="--scaled") from None
        if not all(math.isfinite(v) and v > 0 for v in (height, mass)):
            raise InputError(f"height and mass must be positive, got {item!r}", where="--scaled")
        bodies.append((height, mass))
    return tuple(bodies)


def _with_support(params, names: str | None):
    """Exactly the named supporting components act from outside ("none": no support at all);
    a component not named that the default walk produces by the legs (virtual) stays so."""
    from dataclasses import replace

    from .control.support import COMPONENTS, SupportingWrench

    if names is None:
        return params
    chosen = [n.strip() for n in names.split(",") if n.strip()]
    if chosen == ["none"]:
        chosen = []
    elif not chosen:
        raise InputError("needs component names or 'none'", where="--support")
    for n in chosen:
        if n not in COMPONENTS:
            raise InputError(f"unknown component {n!r} (expected {', '.join(COMPONENTS)} or "
                             "none)", where="--support")
    comps = {c: replace(g, on=c in chosen, virtual=g.virtual and c not in chosen)
             for c, g in params.support.components.items()}
    return replace(params, support=SupportingWrench(comps))


def _validate(args) -> int:
    import json

    import numpy as np

    from .analysis.validation import against_plates, figure
    from .atomic import write_text
    from .body.biomod import GRAVITY
    from .outputs import check_folder, listed, mark
    from .patterns.forceplates import read_force_plates
    from .viz.plots import save

    folder = Path(args.results)
    if not (args.mass > 0 and np.isfinite(args.mass)):
        raise InputError(f"must be a positive mass in kg, got {args.mass!r}", where="--mass")
    if listed(folder) is None:
        raise InputError("not a results folder of gaitsim (no .gaitsim marker)", file=folder)
    check_folder(folder, "results")
    time, fz, subject = _walk_forces(folder)
    result = against_plates(time, fz, read_force_plates(args.grf),
                            subject.segment_mass * GRAVITY, args.mass * GRAVITY, args.skip)
    for foot, c in result.items():
        if c:
            print(f"{foot}: max difference {c['max_difference_percent_of_max']:.1f} % of the "
                  f"measured maximum, RMSE {c['rmse_percent_bw']:.1f} % BW, r = "
                  f"{c['pearson_r']:.3f} ({c['stances_simulated']} simulated, "
                  f"{c['stances_measured']} measured stances)")
        else:
            print(f"{foot}: no complete stance to compare")
    mark(folder, ("grf_validation.json", "grf_validation.png"))
    write_text(folder / "grf_validation.json", json.dumps(
        {"grf": str(args.grf), "mass_kg": args.mass, "skip_s": args.skip, "feet": result},
        indent=1, sort_keys=True) + "\n")
    save(figure(result), folder / "grf_validation.png")
    return 0


def _walk_forces(folder: Path):
    """Time, each foot's vertical GRF and the subject of a results folder; a damaged file is
    bad input naming it."""
    import json
    import warnings

    import numpy as np

    from .body.subject import subject_from_dict

    grf = folder / "grf.csv"
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")  # numpy warns of an empty or short table
            table = np.genfromtxt(grf, delimiter=",", names=True, invalid_raise=True)
    except (OSError, ValueError, UnicodeDecodeError, UserWarning) as err:
        raise InputError(f"cannot be read as gaitsim's table ({str(err).splitlines()[0]})",
                         file=grf) from None
    names = table.dtype.names or ()
    missing = [n for n in ("time", "r_Fz", "l_Fz") if n not in names]
    if missing or table.ndim != 1 or table.size < 2:
        raise InputError(f"not a walk's force table (columns {', '.join(missing) or 'fine'}, "
                         f"{table.size} rows)", file=grf)
    if not all(np.all(np.isfinite(table[n])) for n in ("time", "r_Fz", "l_Fz")):
        raise InputError("holds values that are not numbers", file=grf)
    summary = folder / "summary.json"
    try:
        doc = json.loads(summary.read_text(encoding="utf-8"))
        subject = subject_from_dict(doc["parameters"]["subject"])
        subject.segment_mass
    except FileNotFoundError:
        raise InputError("missing: not a results folder", file=summary) from None
    except (OSError, ValueError, UnicodeDecodeError, RecursionError, KeyError, TypeError,
            AttributeError, ZeroDivisionError) as err:
        raise InputError(f"does not hold the run's subject ({type(err).__name__}: {err})",
                         file=summary, where="parameters.subject") from None
    return table["time"], {f: table[f"{f}_Fz"] for f in ("r", "l")}, subject


def _body_options(command) -> None:
    from .body.subject import BOUNDS

    (low_h, high_h), (low_m, high_m) = BOUNDS["height"], BOUNDS["mass"]
    command.add_argument("--height", type=float, help=f"scale the subject to this height [m] "
                         f"({low_h:g}-{high_h:g}): lengths in proportion")
    command.add_argument("--mass", type=float, help=f"scale the subject to this mass [kg] "
                         f"({low_m:g}-{high_m:g}): diameters so that the segments weigh it")


def parser() -> argparse.ArgumentParser:
    from .patterns import command as fit_command

    top = argparse.ArgumentParser(prog="gaitsim", description=__doc__.splitlines()[0])
    sub = top.add_subparsers(dest="command", required=True)

    model = sub.add_parser("model", help="print the Table 1 figures of a subject")
    model.add_argument("subject", nargs="?", help="subject TOML (default: the average male)")
    _body_options(model)
    model.add_argument("--biomod", help="also write the generated .bioMod here")
    model.set_defaults(func=_model)

    sim = sub.add_parser("simulate", help="run a scenario and write a results folder")
    sim.add_argument("--scenario", choices=["stand"], default="stand",
                     help="stand: feet on the ground, support on (default)")
    sim.add_argument("--subject", help="subject TOML (default: the average male)")
    sim.add_argument("--duration", type=float, default=5.0, help="simulated time [s] (5)")
    sim.add_argument("--out", help="results folder (default results/SCENARIO)")
    _integrator_options(sim)
    sim.set_defaults(func=_simulate)

    walk = sub.add_parser("walk", help="walk on the gait pattern; the main job")
    walk.add_argument("--subject", help="subject TOML (default: the average male)")
    _body_options(walk)
    walk.add_argument("--pattern", help="gait pattern JSON from `gaitsim fit` (default: shipped)")
    walk.add_argument("--duration", type=float, default=10.0, help="simulated time [s] (10)")
    walk.add_argument("--out", help="results folder (default results/walk)")
    walk.add_argument("--support", help="the supporting components applied from outside, e.g. "
                      "x,y,z,yaw,pitch,roll, or none (default: none)")
    walk.add_argument("--no-balance", action="store_true", help="walk the pattern as measured, "
                      "without the trunk sway correction that centres the needed COP (balance.py)")
    _integrator_options(walk)
    walk.set_defaults(func=_walk)

    tune = sub.add_parser("tune", help="search stabiliser gains with CMA-ES, in parallel")
    tune.add_argument("--subject", help="subject TOML (default: the average male)")
    tune.add_argument("--duration", type=float, default=20.0, help="walk per candidate [s] (20)")
    tune.add_argument("--generations", type=int, default=8, help="CMA-ES generations (8)")
    tune.add_argument("--popsize", type=int, default=8, help="candidates per generation (8)")
    tune.add_argument("--seed", type=int, default=1, help="random seed (1)")
    tune.add_argument("--workers", type=int, help="processes (default: one per core)")
    tune.add_argument("--scaled", help="scaled subjects each candidate also walks, "
                      "HEIGHTxMASS in m and kg, comma-separated, or none (default: "
                      "TuneSettings.subjects, 1.55x50,1.95x95,1.90x110)")
    tune.add_argument("--out", default="tuned_walk.json", help="where to write the gains")
    tune.set_defaults(func=_tune)

    val = sub.add_parser("validate", help="compare a walk's vertical GRF with force plates")
    val.add_argument("results", help="results folder of `gaitsim walk`")
    val.add_argument("--grf", required=True, help="measured per-foot GRF (.mot/.sto/.csv)")
    val.add_argument("--mass", type=float, required=True, help="measured subject's mass [kg]")
    val.add_argument("--skip", type=float, default=2.5,
                     help="ignore simulated stances starting before this time [s] (2.5)")
    val.set_defaults(func=_validate)

    fit_command.add_parser(sub)
    return top


def _integrator_options(p) -> None:
    from .simulate import IntegratorSettings

    d = IntegratorSettings()
    p.add_argument("--rtol", type=float, default=d.rtol, help=f"relative tolerance ({d.rtol:g})")
    p.add_argument("--atol", type=float, default=d.atol, help=f"absolute tolerance ({d.atol:g})")
    p.add_argument("--max-step", type=float, default=d.max_step,
                   help=f"largest step [s] ({d.max_step:g})")
    p.add_argument("--quiet", action="store_true", help="no progress bar")


def main(argv: list[str] | None = None) -> int:
    from . import interrupts

    args = parser().parse_args(argv)
    with interrupts.catching():
        try:
            return args.func(args)
        except InputError as err:
            print(f"gaitsim: error: {err}", file=sys.stderr)
            return EXIT_BAD_INPUT
        except interrupts.Interrupted as stop:
            print(f"gaitsim: interrupted by {stop}", file=sys.stderr)
            return stop.exit_status


if __name__ == "__main__":
    sys.exit(main())
