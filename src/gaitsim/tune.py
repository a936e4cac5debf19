"""`gaitsim tune`: stabiliser and virtual-support gains found by CMA-ES (the `cma` package).

The paper chose delta 'in the next few simulations'; here an evolution strategy does it.  Each
candidate walks with the nominal contact law, with a few contact variations, and as a few
scaled subjects (its gains scaled to each body); candidates of a generation run in parallel,
one process per core.  The cost adds, in this order of weight: how early the walk fell, the
external supporting effort (RMS per body weight), and the trunk's deviation from its pattern.
Gains are searched on a log scale within the bounds of walking.TUNABLE.
"""

from __future__ import annotations

import json
import os
import signal
import sys
import time
from dataclasses import dataclass
from multiprocessing import get_context

import numpy as np

from . import interrupts
from .parameters import check, param
from .simulate import IntegratorSettings

FORMAT = "gaitsim-tuned-gains/1"
FALL_WEIGHT = 100.0     # cost of falling at once (scaled by the part of the walk lost)
EFFORT_WEIGHT = 10.0    # per body weight of RMS external supporting force
DEVIATION_WEIGHT = 10.0  # per m of RMS trunk position error (and per rad of yaw error)

_worker: dict = {}


@dataclass(frozen=True)
class TuneSettings:
    """How candidates are judged: each walks ``duration`` seconds with the nominal contact law
    and with each of ``variations`` (contact parameter, factor); its cost is the mean, so that
    the gains found are robust rather than lucky (a gain set tuned on 8 s nominal walks only
    fell at 14.5 s of a 20 s walk)."""

    duration: float = param(20.0, "s", 0.1, 600.0, "walk of each candidate")
    generations: int = param(8, "1", 1, 1000, "CMA-ES generations")
    popsize: int = param(8, "1", 2, 1000, "candidates per generation")
    sigma: float = param(0.5, "1", 1e-3, 5.0, "initial step on the log scale of the gains")
    seed: int = param(1, "1", 0, 2**31 - 1, "random seed of CMA-ES")
    rtol: float = param(IntegratorSettings().rtol, "1", 1e-10, 1e-2, "tolerance of the "
                        "candidate walks: the default walk's, so that the walk tuned is the "
                        "walk run")
    variations: tuple = tuple((name, factor) for name in ("k", "cmax", "h", "mu")
                              for factor in (0.8, 1.2))  # the paper's claim of insensitivity
    subjects: tuple = ((1.55, 50.0), (1.95, 95.0), (1.90, 110.0))  # (height m, mass kg):
    # scale_subject of the subject, each walked with the nominal contact law and its gains
    # scaled to it (control/scaling.py), so that the gains are not one body's

    def __post_init__(self):
        check(self, "tune.")


def _gains(z: np.ndarray) -> dict[str, float]:
    from .walking import TUNABLE

    out = {}
    for name, zi in zip(TUNABLE, z):
        default, low, high = TUNABLE[name]
        out[name] = float(np.clip(default * np.exp(zi), low, high))
    return out


def _models(subject_path, settings: TuneSettings) -> dict:
    """The subject (key None) and its scaled versions (key (height, mass))."""
    from .body.subject import load_subject, scale_subject
    from .dynamics import Model

    subject = load_subject(subject_path)
    return {None: Model(subject)} | {
        (h, m): Model(scale_subject(subject, h, m)) for h, m in settings.subjects}


def _setup(subject_path, settings: TuneSettings) -> None:
    """Each worker compiles nothing: it loads the cached models once, and fits the pattern and
    the start to each body and stiffness k walked (the static penetration depends on it), as a
    walk with that k does.  Ctrl-C is the parent's to handle: workers ignore it."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    from .dynamics import compile_model
    from .patterns import default_pattern
    from .walking import fit_to_subject, initial_state, walk_parameters

    nominal = walk_parameters({}).contact.k
    varied = {nominal * f for name, f in settings.variations if name == "k"}
    compiled, starts = {}, {}
    quiet = open(os.devnull, "w")
    models = _models(subject_path, settings)
    for key, model in models.items():
        compiled[key] = compile_model(model, log=quiet)
        for k in {nominal} | (varied if key is None else set()):  # scaled bodies: nominal k
            pattern = fit_to_subject(default_pattern(), model, k)
            starts[key, k] = (pattern, initial_state(pattern, model, k))
    _worker.update(compiled=compiled, starts=starts, settings=settings,
                   reference=models[None].subject)


def cost(z: np.ndarray) -> float:
    """One candidate's cost: the mean over the nominal walk, the contact variations and the
    scaled subjects."""
    from dataclasses import replace

    from .walking import walk_parameters

    params = walk_parameters(_gains(z))
    settings: TuneSettings = _worker["settings"]
    runs = [(None, params)] + [(None, replace(params, contact=replace(params.contact, **{
        name: getattr(params.contact, name) * factor}))) for name, factor in settings.variations]
    runs += [(tuple(body), params) for body in settings.subjects]
    return float(np.mean([_walk_cost(body, p) for body, p in runs]))


def _walk_cost(body, params) -> float:
    """Fall, external effort and deviation of one walk of a body (None: the subject), its
    gains scaled to that body (control/scaling.py)."""
    from .body.biomod import GRAVITY
    from .control.scaling import for_body
    from .simulate import simulate
    from .walking import Fall

    w = _worker
    s: TuneSettings = w["settings"]
    compiled = w["compiled"][body]
    pattern, x0 = w["starts"][body, params.contact.k]
    params = for_body(params, compiled.model.subject, w["reference"])
    result = simulate(compiled, x0, params, pattern, s.duration,
                      IntegratorSettings(rtol=s.rtol, atol=s.rtol),
                      progress=False, stop=Fall())
    lost = (s.duration - (result.t[-1] - result.t[0])) / s.duration
    weight = compiled.model.subject.segment_mass * GRAVITY
    effort = np.sqrt(np.mean(result.supporting_wrench[:, :3] ** 2)) / weight
    error = result.targets[:, :6] - result.q[:, :6]
    deviation = np.sqrt(np.mean(error[:, :3] ** 2)) + np.sqrt(np.mean(error[:, 3] ** 2))
    failed = 1.0 if result.status == "failed" else 0.0
    return float(FALL_WEIGHT * (lost + failed) + EFFORT_WEIGHT * effort
                 + DEVIATION_WEIGHT * deviation)


def tune(subject_path=None, settings: TuneSettings = TuneSettings(), workers: int | None = None,
         log=sys.stderr) -> dict:
    """Run CMA-ES; return the best gains with the history of how they were found."""
    import cma

    from .dynamics import compile_model

    for model in _models(subject_path, settings).values():
        compile_model(model)  # build the caches once, before the workers
    workers = workers or os.cpu_count() or 1
    from .walking import TUNABLE, tuned_gains

    shipped = tuned_gains()  # the search goes on from the shipped result
    start = [np.log(shipped[name] / TUNABLE[name][0]) for name in TUNABLE]
    es = cma.CMAEvolutionStrategy(start, settings.sigma,
                                  {"popsize": settings.popsize, "seed": settings.seed,
                                   "maxiter": settings.generations, "verbose": -9})
    history, status = [], "complete"
    with get_context("spawn").Pool(workers, _setup, (subject_path, settings)) as pool:
        try:
            while not es.stop():
                start = time.perf_counter()
                candidates = es.ask()
                costs = pool.map(cost, candidates)
                es.tell(candidates, costs)
                history.append({"generation": es.countiter, "best": min(costs),
                                "median": float(np.median(costs))})
                print(f"generation {es.countiter}: best {min(costs):.3f}, median "
                      f"{np.median(costs):.3f} ({time.perf_counter() - start:.0f} s)", file=log)
        except interrupts.Interrupted as stop:
            if not history:
                raise
            status = f"interrupted by {stop} after {len(history)} generations"
    best = es.result.xbest
    return {"format": FORMAT, "status": status, "gains": _gains(best),
            "cost": float(es.result.fbest), "history": history, "start": shipped,
            "method": {"optimizer": "CMA-ES (cma package)", "settings": vars(settings),
                       "workers": workers, "weights": {"fall": FALL_WEIGHT,
                                                       "effort": EFFORT_WEIGHT,
                                                       "deviation": DEVIATION_WEIGHT}}}


def write(found: dict, path) -> None:
    from .atomic import write_text

    write_text(path, json.dumps(found, indent=1, sort_keys=True) + "\n")
