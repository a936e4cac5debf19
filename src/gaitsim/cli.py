"""The ``gaitsim`` command line: thin wrappers around the library."""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

from .errors import InputError

EXIT_BAD_INPUT, EXIT_FAILED, EXIT_INTERRUPTED = 2, 1, 130


BODY_BOUNDS = {"height": (0.5, 2.5), "mass": (10.0, 300.0)}  # m, kg: --height, --mass


def _subject(args):
    """The subject TOML (default: the average male), scaled to --height and --mass if given."""
    from .body.subject import load_subject, scale_subject

    subject = load_subject(args.subject)
    asked = {name: getattr(args, name) for name in BODY_BOUNDS}
    for name, value in asked.items():
        low, high = BODY_BOUNDS[name]
        if value is not None and not (math.isfinite(value) and low <= value <= high):
            raise InputError(f"must be between {low:g} and {high:g}, got {value!r}",
                             where=f"--{name}")
    if all(value is None for value in asked.values()):
        return subject
    return scale_subject(subject, subject.height if asked["height"] is None else asked["height"],
                         subject.mass if asked["mass"] is None else asked["mass"])


def _model(args) -> int:
    from .body.table import table1

    subject = _subject(args)
    print(table1(subject))
    if args.biomod:
        from .atomic import write_text
        from .body.biomod import biomod_text

        write_text(args.biomod, biomod_text(subject))
        print(f"wrote {args.biomod}")
    return 0


def _settings(args):
    from .simulate import IntegratorSettings

    return IntegratorSettings(rtol=args.rtol, atol=args.atol, max_step=args.max_step)


def _report(name: str, result, out: Path) -> int:
    simulated = result.t[-1] - result.t[0]
    print(f"{name}: {result.status}, {simulated:.3f} s simulated in "
          f"{result.wall_seconds:.2f} s ({simulated / result.wall_seconds:.1f}x real time), "
          f"{result.solver_stats['nsteps']} steps; results in {out}")
    if result.complete:
        return 0
    print(f"gaitsim: {result.message}", file=sys.stderr)
    return EXIT_INTERRUPTED if result.status == "interrupted" else EXIT_FAILED


def _simulate(args) -> int:
    from .body.biomod import GRAVITY
    from .body.subject import load_subject
    from .dynamics import Model, compile_model
    from .results.folder import write_results
    from .scenarios import stand
    from .simulate import simulate
    from .viz.plots import grf_figure

    subject = load_subject(args.subject)
    settings = _settings(args)
    out = Path(args.out or f"results/{args.scenario}")
    model = Model(subject)
    compiled = compile_model(model)
    x0, params, pattern = stand(subject)
    result = simulate(compiled, x0, params, pattern, args.duration, settings,
                      progress=not args.quiet)
    write_results(result, out, model.biomod,
                  figures={"grf.png": grf_figure(result, subject.segment_mass * GRAVITY)})
    return _report(args.scenario, result, out)


def _walk(args) -> int:
    from .analysis.gait import format_summary, summary
    from .body.biomod import GRAVITY
    from .control.scaling import for_body
    from .dynamics import Model, compile_model
    from .patterns import default_pattern
    from .patterns.pattern import GaitPattern
    from .results.folder import write_results
    from .simulate import simulate
    from .viz.plots import grf_figure, hip_flexion_figure
    from .walking import Fall, default_walk_parameters, fit_to_subject, initial_state

    subject = _subject(args)
    measured = GaitPattern.from_json(args.pattern) if args.pattern else default_pattern()
    settings = _settings(args)
    params = for_body(_with_support(default_walk_parameters(), args.support), subject)
    out = Path(args.out or "results/walk")
    model = Model(subject)
    compiled = compile_model(model)
    pattern = fit_to_subject(measured, model, params.contact.k, balance=not args.no_balance)
    x0 = initial_state(pattern, model, params.contact.k)
    result = simulate(compiled, x0, params, pattern, args.duration, settings,
                      progress=not args.quiet, stop=Fall())
    walk = summary(result, pattern)
    weight = subject.segment_mass * GRAVITY
    write_results(result, out, model.biomod, extra={"walk": walk},
                  figures={"grf.png": grf_figure(result, weight),
                           "hip_flexion.png": hip_flexion_figure(result)})
    print(format_summary(walk))
    return _report("walk", result, out)


def _tune(args) -> int:
    from .tune import TuneSettings, tune, write

    scaled = {} if args.scaled is None else {"subjects": _scaled_bodies(args.scaled)}
    settings = TuneSettings(duration=args.duration, generations=args.generations,
                            popsize=args.popsize, seed=args.seed, **scaled)
    found = tune(args.subject, settings, args.workers)
    write(found, args.out)
    print(f"best cost {found['cost']:.3f}: " + ", ".join(
        f"{k} {v:.4g}" for k, v in found["gains"].items()))
    print(f"wrote {args.out}")
    return 0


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
    from .body.subject import subject_from_dict
    from .patterns.forceplates import read_force_plates
    from .viz.plots import save

    folder = Path(args.results)
    grf_csv = folder / "grf.csv"
    for needed in (grf_csv, folder / "summary.json"):
        if not needed.is_file():
            raise InputError(f"no {needed.name}: not a results folder", file=folder)
    if not (args.mass > 0 and np.isfinite(args.mass)):
        raise InputError(f"must be a positive mass in kg, got {args.mass!r}", where="--mass")
    sim = np.genfromtxt(grf_csv, delimiter=",", names=True)
    doc = json.loads((folder / "summary.json").read_text())
    sim_weight = subject_from_dict(doc["parameters"]["subject"]).segment_mass * GRAVITY
    result = against_plates(sim["time"], {f: sim[f"{f}_Fz"] for f in ("r", "l")},
                            read_force_plates(args.grf), sim_weight, args.mass * GRAVITY,
                            args.skip)
    for foot, c in result.items():
        if c:
            print(f"{foot}: max difference {c['max_difference_percent_of_max']:.1f} % of the "
                  f"measured maximum, RMSE {c['rmse_percent_bw']:.1f} % BW, r = "
                  f"{c['pearson_r']:.3f} ({c['stances_simulated']} simulated, "
                  f"{c['stances_measured']} measured stances)")
        else:
            print(f"{foot}: no complete stance to compare")
    write_text(folder / "grf_validation.json", json.dumps(
        {"grf": str(args.grf), "mass_kg": args.mass, "skip_s": args.skip, "feet": result},
        indent=1, sort_keys=True) + "\n")
    save(figure(result), folder / "grf_validation.png")
    return 0


def _body_options(command) -> None:
    (low_h, high_h), (low_m, high_m) = BODY_BOUNDS["height"], BODY_BOUNDS["mass"]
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
    args = parser().parse_args(argv)
    try:
        return args.func(args)
    except InputError as err:
        print(f"gaitsim: error: {err}", file=sys.stderr)
        return EXIT_BAD_INPUT


if __name__ == "__main__":
    sys.exit(main())
