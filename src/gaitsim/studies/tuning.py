"""`gaitsim tune`: stabiliser and virtual-support gains found by CMA-ES (the `cma` package).

The paper chose delta 'in the next few simulations'; here an evolution strategy does it.  Each
candidate walks with the nominal contact law, a few contact variations, a few scaled subjects,
where asked other gait patterns, replays and pushes; a generation's candidates run in parallel.
The cost adds, by weight: how early the walk fell, the supporting effort (RMS per body weight),
the trunk's deviation from its pattern; with drift_weight, the trunk's lateral distance from its
path; with grf_weight, the nominal walk's GRF RMSE against subject01's plates on their stances
before TUNE_PLATES_UNTIL only (`gaitsim validate --plates-from` judges it on the others).  Gains
are searched on a log scale within the bounds of walking.TUNABLE.
"""

from __future__ import annotations

import contextlib
import io
import json
import os
import sys
import time
from dataclasses import asdict, dataclass, replace
from functools import cache

import numpy as np

from gaitsim.analysis.validation import (DEFAULT_MASS, DEFAULT_PLATES, FOOT, VALIDATE_SKIP,
                                         against_plates)
from gaitsim.body.person import parse_body
from gaitsim.body.subject import Subject, load_subject, subject_from_dict
from gaitsim.common import interrupts
from gaitsim.common.atomic import write_text
from gaitsim.common.errors import InputError
from gaitsim.common.parameters import check, param
from gaitsim.common.physics import GRAVITY
from gaitsim.control.push import DIRECTIONS, stride_push
from gaitsim.patterns.forceplates import read_force_plates
from gaitsim.simulate import IntegratorSettings
from gaitsim.studies.runner import Sweep
from gaitsim.walk import Walk
from gaitsim.control.tuned import FORMAT
from gaitsim.walking import TUNABLE, tuned_gains, walk_parameters

FALL_WEIGHT = 100.0     # cost of falling at once (scaled by the part of the walk lost)
EFFORT_WEIGHT = 10.0    # per body weight of RMS external supporting force
DEVIATION_WEIGHT = 10.0  # per m of RMS trunk position error (and per rad of yaw error)
TUNE_PLATES_UNTIL = 7.5  # s: the shipped plates' stances tuned on start before this (6 + 6)

@dataclass(frozen=True)
class TuneSettings:
    """How candidates are judged: each walks ``duration`` seconds with the nominal contact law
    and with each of ``variations`` (contact parameter, factor); its cost is the mean, so that
    the gains found are robust rather than lucky."""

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
    # scale_subject of the subject, each walked with the parameters scaled to it
    # (walking/scaling.py), so that the gains are not one body's
    grf_weight: float = param(0.0, "1", 0.0, 1000.0, "weight of the nominal walk's GRF error "
                              "against subject01's plates (vertical and fore-aft RMSE, in body "
                              "weights); 0: not counted")
    drift_weight: float = param(0.0, "1/m", 0.0, 1000.0, "cost per metre of the trunk's "
                                "lateral distance from its pattern's path, averaged over each "
                                "walk's last stride (the walk's lateral drift); 0: not counted "
                                "beyond the deviation")
    pattern: str = ""  # the nominal walk's, its contact variations' and scaled subjects' gait
    # pattern JSON, "FILE[@HEIGHTxMASS]" ("": the default, subject01's: a search can leave it out)
    patterns: tuple = ()  # gait pattern JSON files the subject also walks (nominal contact), so
    # that the gains are not one pattern's; "FILE@HEIGHTxMASS" walks it on that scaled body
    replays: tuple = ()  # rates (0.5-2) at which every pattern walked is also replayed
    # (GaitPattern.replayed), so that the gains are not one pace's
    pushes: tuple = ()  # (direction, phase) of robustness.DIRECTIONS and a share of the stride:
    # the nominal walk also walks push_walk seconds pushed there by push_impulse over 0.1 s
    push_impulse: float = param(15.0, "N s", 0.0, 500.0, "each push of pushes")
    push_walk: float = param(8.0, "s", 1.0, 600.0, "each pushed walk (the push lands in its "
                             "fourth stride)")
    hold: tuple = ()  # names of walking.TUNABLE held at their start values
    start: tuple = ()  # (name, value) of each gain of walking.TUNABLE to start from; (): the
    # foot's shipped gains
    adapt: bool = False  # every pattern adapted to its body first (walking/adaptation.py)

    def __post_init__(self):
        check(self, "tune.")
        if self.pattern and self.grf_weight > 0:  # the plates are subject01's
            raise InputError("needs the default pattern: give no --pattern with it",
                             where="tune.grf_weight")
        unknown = sorted(set(self.hold) - set(TUNABLE))
        if unknown or len(set(TUNABLE) - set(self.hold)) < 2:  # CMA-ES: two dimensions or more
            raise InputError(f"must name gains of {', '.join(TUNABLE)} and leave two or more "
                             f"free; got {', '.join(self.hold)}", where="tune.hold")
        if self.start and {name for name, _ in self.start} != set(TUNABLE):
            raise InputError(f"must give each of {', '.join(TUNABLE)}", where="tune.start")
        for direction, phase in self.pushes:
            if direction not in DIRECTIONS or not 0.0 <= phase < 1.0:
                raise InputError(f"a push is a direction of {sorted(DIRECTIONS)} and a share "
                                 f"of the stride in [0, 1), not {direction!r} at {phase!r}",
                                 where="tune.pushes")


def free(settings: TuneSettings) -> list[str]:
    """The gains the search moves: TUNABLE's, but those held."""
    return [name for name in TUNABLE if name not in settings.hold]


def _gains(z: np.ndarray, reference: dict[str, float], names: list[str]) -> dict[str, float]:
    """Gains on a log scale about the reference, within TUNABLE's bounds: z moves names, the
    others keep the reference's values."""
    moved = dict(zip(names, z))
    return {name: float(np.clip(reference[name] * np.exp(moved.get(name, 0.0)), *TUNABLE[name]))
            for name in TUNABLE}


def start_gains(subject: Subject, settings: TuneSettings) -> dict[str, float]:
    """Where the search starts: settings.start, or the subject's foot's shipped gains."""
    return dict(settings.start) if settings.start else tuned_gains(subject.foot_model)


def _subject(source) -> Subject:
    """A Subject, read from a subject TOML, or the average male for None."""
    return source if isinstance(source, Subject) else load_subject(source)


def pattern_body(item: str) -> tuple[str, float | None, float | None]:
    """A patterns item, "FILE" or "FILE@HEIGHTxMASS", as (file, height, mass)."""
    path, _, body = item.strip().partition("@")
    return (path, *parse_body(body, "tune.patterns")) if body else (path, None, None)


def _walks(subject, settings: TuneSettings) -> dict:
    """The nominal walk (key None, of settings.pattern), the scaled bodies' (key (height, mass)),
    the other patterns' (key the item) and the replays of each (key (None or item, rate))."""
    subject, adapt = _subject(subject), settings.adapt
    path, height, mass = pattern_body(settings.pattern) if settings.pattern else (None,) * 3
    walks = {None: Walk(subject, pattern=path, height=height, mass=mass, adapt=adapt)} | {
        (h, m): Walk(subject, pattern=path, height=h, mass=m, adapt=adapt)
        for h, m in settings.subjects}
    for item in settings.patterns:
        path, height, mass = pattern_body(item)
        walks[item] = Walk(subject, pattern=path, height=height, mass=mass, adapt=adapt)
    for item in (None, *settings.patterns):
        walk = walks[item]
        for rate in settings.replays:
            walks[item, rate] = Walk(walk.subject, walk.measured.replayed(rate), adapt=adapt)
    return walks


def tuning_key(subject: Subject, settings: TuneSettings) -> str:
    """A tuning as its workers receive it: subject and settings as JSON."""
    return json.dumps({"subject": asdict(subject), "settings": asdict(settings)}, sort_keys=True)


@cache
def prepared(key: str) -> dict:
    """What a worker needs for one tuning's candidates (key: its subject and settings as JSON),
    once per process: the models loaded, the pattern and start fitted to each body and k."""
    spec = json.loads(key)
    subject = subject_from_dict(spec["subject"])
    settings = TuneSettings(**{k: tuple(tuple(x) if isinstance(x, list) else x for x in v)
                               if isinstance(v, list) else v for k, v in spec["settings"].items()})
    nominal = walk_parameters(foot=subject.foot_model)
    ks = {nominal.contact.k * f for name, f in settings.variations if name == "k"}
    starts = {}
    with contextlib.redirect_stderr(io.StringIO()):
        for body, walk in _walks(subject, settings).items():
            walk.compiled  # noqa: B018 (loaded once, shared by the walks varied from it)
            for k in {nominal.contact.k} | (ks if body is None else set()):  # scaled: nominal k
                start = walk.varied(replace(nominal, contact=replace(nominal.contact, k=k)))
                start.compiled, start.x0  # noqa: B018 (load and fit once)
                starts[body, k] = start
    return {"starts": starts, "settings": settings, "foot": subject.foot_model,
            "reference": start_gains(subject, settings),
            "plates": read_force_plates(DEFAULT_PLATES)}


def candidate_cost(task: dict) -> dict:
    """One candidate's cost, as a sweep runs it (task: z, and the tuning's key)."""
    return {"cost": cost(np.asarray(task["z"]), prepared(task["tuning"]))}


def cost(z: np.ndarray, worker: dict) -> float:
    """One candidate's cost: the mean over the nominal walk, the contact variations and the
    scaled subjects (worker: what :func:`prepared` made)."""
    settings: TuneSettings = worker["settings"]
    params = walk_parameters(_gains(z, worker["reference"], free(settings)), worker["foot"])
    runs = [(None, params)] + [(None, replace(params, contact=replace(params.contact, **{
        name: getattr(params.contact, name) * factor}))) for name, factor in settings.variations]
    runs += [(tuple(body), params) for body in settings.subjects]
    runs += [(item, params) for item in settings.patterns]
    runs += [((item, rate), params) for item in (None, *settings.patterns)
             for rate in settings.replays]
    costs = [_walk_cost(worker, body, p, grf=i == 0) for i, (body, p) in enumerate(runs)]
    costs += [_walk_cost(worker, None, params, push=tuple(push)) for push in settings.pushes]
    return float(np.mean(costs))


def _walk_cost(worker: dict, body, params, grf: bool = False, push=None) -> float:
    """Fall, external effort and deviation of one walk of a body (None: the subject), its
    parameters scaled to that body (walking/scaling.py); with ``grf``, its GRF error too;
    with ``push`` (direction, phase), the push_walk seconds pushed there."""
    s: TuneSettings = worker["settings"]
    walk = worker["starts"][body, params.contact.k].varied(params)
    duration, pushes = s.duration, ()
    if push is not None:
        duration = s.push_walk
        pushes = (stride_push(walk.pattern.period, s.push_impulse, *push, 0.1),)
    result = walk.run(duration, IntegratorSettings(rtol=s.rtol, atol=s.rtol), pushes=pushes)
    lost = (duration - (result.t[-1] - result.t[0])) / duration
    effort = np.sqrt(np.mean(result.supporting_wrench[:, :3] ** 2)) / walk.weight
    error = result.targets[:, :6] - result.q[:, :6]
    deviation = np.sqrt(np.mean(error[:, :3] ** 2)) + np.sqrt(np.mean(error[:, 3] ** 2))
    failed = 1.0 if result.status == "failed" else 0.0
    cost = FALL_WEIGHT * (lost + failed) + EFFORT_WEIGHT * effort + DEVIATION_WEIGHT * deviation
    if s.drift_weight > 0:
        cost += s.drift_weight * lateral_drift(result, walk.pattern.period)
    if grf and s.grf_weight > 0:
        cost += s.grf_weight * grf_error(result, walk.weight, worker["plates"])
    return float(cost)


def lateral_drift(result, period: float) -> float:
    """The trunk's lateral distance from its pattern's path [m], averaged over the last stride
    walked (a whole walk's mean where it was shorter)."""
    error = result.targets[:, 1] - result.q[:, 1]
    return float(abs(np.mean(error[result.t >= result.t[-1] - period])))


def grf_error(result, weight: float, plates) -> float:
    """The mean over both feet of the vertical and the fore-aft RMSE [body weights] against
    the plates' stances that start before TUNE_PLATES_UNTIL; 1 for a foot with none to
    compare (a walk that fell early)."""
    found = against_plates(result.t, {f: result.grf[:, i, :] for i, f in enumerate(FOOT)},
                           plates, weight, DEFAULT_MASS * GRAVITY, VALIDATE_SKIP,
                           (0.0, TUNE_PLATES_UNTIL))
    errors = [1.0 if c is None else np.mean([c["components"][n]["rmse_percent_bw"] / 100.0
                                             for n in ("vertical", "fore_aft")])
              for c in found.values()]
    return float(np.mean(errors))


def tune(subject_path=None, settings: TuneSettings = TuneSettings(), workers: int | None = None,
         log=sys.stderr, scheduler: str | None = None) -> dict:
    """Run CMA-ES, each generation's candidates on the sweep runner (local processes, or the
    dask cluster at ``scheduler``); return the best gains with the history of how they were
    found."""
    subject = _subject(subject_path)
    workers = workers or os.cpu_count() or 1
    with Sweep(candidate_cost, scheduler, workers, log=log) as sweep:  # a dead scheduler first
        for walk in _walks(subject, settings).values():
            walk.compiled  # noqa: B018 (build the caches once, before the workers)
        es, history, status = _search(sweep, tuning_key(subject, settings), settings, log)
    origin = start_gains(subject, settings)  # the search goes on from an earlier result
    best = es.result.xbest
    return {"format": FORMAT, "foot": subject.foot_model, "status": status,
            "gains": _gains(best, origin, free(settings)), "cost": float(es.result.fbest),
            "history": history, "start": origin,
            "method": {"optimizer": "CMA-ES (cma package)", "settings": vars(settings),
                       "workers": scheduler or workers, "weights": {
                           "fall": FALL_WEIGHT, "effort": EFFORT_WEIGHT,
                           "deviation": DEVIATION_WEIGHT, "grf": settings.grf_weight,
                           "drift": settings.drift_weight},
                       "grf_stances_before_s": TUNE_PLATES_UNTIL}}


def _search(sweep: Sweep, tuning: str, settings: TuneSettings, log):
    """CMA-ES on the sweep: the strategy, each generation's figures, and how it ended."""
    import cma  # noqa: PLC0415 (0.45 s to import, with scipy.stats: every command's start paid it)

    es = cma.CMAEvolutionStrategy(np.zeros(len(free(settings))), settings.sigma,
                                  {"popsize": settings.popsize, "seed": settings.seed,
                                   "maxiter": settings.generations, "verbose": -9})
    history, status = [], "complete"
    try:
        while not es.stop():
            start = time.perf_counter()
            candidates = es.ask()
            found = sweep.map({f"g{es.countiter + 1}c{i}": {"z": z.tolist(), "tuning": tuning}
                               for i, z in enumerate(candidates)})
            costs = [run["cost"] for run in found.values()]
            es.tell(candidates, costs)
            history.append({"generation": es.countiter, "best": min(costs),
                            "median": float(np.median(costs))})
            print(f"generation {es.countiter}: best {min(costs):.3f}, median "
                  f"{np.median(costs):.3f} ({time.perf_counter() - start:.0f} s)", file=log)
    except interrupts.Interrupted as stop:
        if not history:
            raise
        status = f"interrupted by {stop} after {len(history)} generations"
    return es, history, status


def write(found: dict, path) -> None:
    write_text(path, json.dumps(found, indent=1, sort_keys=True) + "\n")
