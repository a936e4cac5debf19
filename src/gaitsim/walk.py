"""A walk as one object: the subject and its scaling, the parameters scaled to the body, the
compiled model, the pattern fitted to the body and the initial state, made in one place and run.

    walk = gaitsim.Walk(height=1.60, mass=55.0)   # the average male scaled to that body
    result = walk.run(10.0)                        # in memory
    print(gaitsim.format_summary(result.summary()))
    result.save("results/small")                   # a results folder
    walk.run_to("results/long", 600.0)             # streamed to disk in bounded memory
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, field, replace
from functools import cached_property
from pathlib import Path
from typing import Iterable

from gaitsim.analysis.gait import Strides, summary
from gaitsim.body.subject import Subject, load_subject, scale_subject, with_foot
from gaitsim.common.physics import GRAVITY
from gaitsim.control.feedforward import FeedForward
from gaitsim.control.push import Push
from gaitsim.dynamics import CompiledModel, Model, ModelParameters, compile_model
from gaitsim.patterns import load_pattern
from gaitsim.patterns.pattern import GaitPattern
from gaitsim.results.folder import ResultsFolder, write_results
from gaitsim.results.recording import record
from gaitsim.simulate import IntegratorSettings, Result, Run, simulate
from gaitsim.viz.energy import power_figure
from gaitsim.viz.frames import frames_figure
from gaitsim.viz.plots import grf_figure, hip_flexion_figure
from gaitsim.viz.viewer import PAGE, motion_of, viewer_html
from gaitsim.walking import Fall, default_walk_parameters, fit_to_subject, for_body, initial_state
from gaitsim.walking.registry import Setup, parameter

FIGURES = ("grf.png", "hip_flexion.png", "power.png", "frames.png", PAGE)


class Walk:
    """A walk ready to run.

    subject: a Subject, a subject TOML file, or None for the shipped average male; foot: its
    feet's model (body/toes.py; None: the subject's own, foot_model); height [m] and mass [kg]
    scale it (scale_subject).  pattern: a GaitPattern, a pattern JSON file, or None for the
    shipped default.  params: the model's parameters (default: the default walk of the
    subject's foot model, default_walk_parameters); support: the supporting components that
    act from outside (None: as params says; () none).  params are the reference body's, and
    are scaled to this one by dynamic similarity (gains, contact law, MTP spring;
    walking/scaling.py) unless scale_to_body is False.  balance: the trunk-sway correction of
    the pattern (walking/balance.py); adapt: the measured motion adapted so that the feet meet
    the ground at its gait events (walking/adaptation.py).  feedforward: torques the driving
    torques carry beside their feedback, on this body (control/feedforward.py; a trial's own
    inverse dynamics: analysis/feedforward.py).  fall: the stop condition (None: never).
    """

    def __init__(self, subject: Subject | str | Path | None = None,
                 pattern: GaitPattern | str | Path | None = None,
                 params: ModelParameters | None = None, *, height: float | None = None,
                 mass: float | None = None, foot: str | None = None,
                 support: Iterable[str] | None = None,
                 balance: bool = True, adapt: bool = False,
                 feedforward: FeedForward | None = None, scale_to_body: bool = True,
                 fall: Fall | None = Fall()):
        subject = subject if isinstance(subject, Subject) else load_subject(subject)
        subject = with_foot(subject, foot)
        self.subject = subject = scale_subject(subject, height, mass)
        self.measured = load_pattern(pattern)
        params = default_walk_parameters(subject.foot_model) if params is None else params
        if support is not None:
            params = replace(params, support=params.support.from_outside(support))
        self.scale_to_body, self.balance, self.adapt, self.fall = (scale_to_body, balance, adapt,
                                                                   fall)
        self.params = for_body(params, subject) if scale_to_body else params
        if feedforward is not None:  # this body's torques: not scaled
            self.params = replace(self.params, feedforward=feedforward)
        self.model = Model(subject)

    def varied(self, params: ModelParameters) -> Walk:
        """This walk with other parameters (scaled to the body as this walk's were), sharing
        what this walk has made already: the compiled model, and the fitted pattern and start
        when the stiffness k is the same (they depend on it through the static penetration)."""
        return self._with(for_body(params, self.subject) if self.scale_to_body else params)

    def changed(self, name: str, factor: float,
                settings: IntegratorSettings = IntegratorSettings()
                ) -> tuple[Walk, IntegratorSettings]:
        """This walk and the integrator's settings with one parameter of the registry
        (walking/registry.py, `gaitsim sensitivity --list`) multiplied by factor.  The
        parameters are this walk's as they stand: a changed body keeps its controller."""
        setup = parameter(name).scale(Setup(self.subject, self.params, settings), factor)
        if setup.subject is not self.subject:
            walk = Walk(setup.subject, self.measured, setup.params, balance=self.balance,
                        adapt=self.adapt, scale_to_body=False, fall=self.fall)
        else:
            walk = self._with(setup.params)
        return walk, setup.settings

    def _with(self, params: ModelParameters) -> Walk:
        other = copy.copy(self)
        other.params = params
        if params.contact.k != self.params.contact.k:
            for name in ("pattern", "x0"):
                other.__dict__.pop(name, None)
        return other

    @cached_property
    def compiled(self) -> CompiledModel:
        """The model compiled to C, taken from the on-disk cache where it is there."""
        return compile_model(self.model)

    @cached_property
    def pattern(self) -> GaitPattern:
        """The measured pattern fitted to this body (walking/fitting.py)."""
        return fit_to_subject(self.measured, self.model, self.params.contact.k,
                              balance=self.balance, adapt=self.adapt)

    @cached_property
    def x0(self):
        """The initial state: the pattern's pose and rates at t = 0, on the ground."""
        return initial_state(self.pattern, self.model, self.params.contact.k)

    def runner(self, settings: IntegratorSettings = IntegratorSettings(),
               pushes: tuple[Push, ...] = ()) -> Run:
        """A Run of this walk, to be consumed chunk by chunk."""
        return Run(self.compiled, self.x0, self.params, self.pattern, settings, stop=self.fall,
                   pushes=pushes)

    def run(self, duration: float = 10.0, settings: IntegratorSettings = IntegratorSettings(),
            progress: bool = False, pushes: tuple[Push, ...] = ()) -> WalkResult:
        """Walk ``duration`` seconds, every sample in memory; ``pushes`` act on the trunk."""
        result = simulate(self.compiled, self.x0, self.params, self.pattern, duration, settings,
                          progress=progress, stop=self.fall, pushes=pushes)
        return WalkResult(**vars(result), pattern=self.pattern, model=self.model,
                          weight=self.weight)

    def run_to(self, folder: str | Path | ResultsFolder, duration: float = 10.0,
               settings: IntegratorSettings = IntegratorSettings(), progress: bool = False,
               pushes: tuple[Push, ...] = ()) -> tuple[Run, dict]:
        """Walk into a results folder as it goes (bounded memory, results/folder.py); the
        folder is checked before anything is compiled.  Returns the run (its status, message,
        solver counters) and the walk's summary."""
        if not isinstance(folder, ResultsFolder):
            folder = ResultsFolder(folder, FIGURES)
        run, strides, walked = self.runner(settings, pushes), Strides(self.weight), {}

        def extra() -> dict:
            walked.update(strides.summary(self.pattern, run.status, run.message))
            return {"walk": walked}

        record(run, folder, self.model.biomod, duration, progress=progress, observers=[strides],
               extra=extra, figures=lambda recent: _figures(recent, self))
        return run, walked

    @property
    def weight(self) -> float:
        """The body's weight [N]."""
        return self.subject.segment_mass * GRAVITY


@dataclass
class WalkResult(Result):
    """A walk's result: the samples and, to summarise and save them, its pattern and model."""

    pattern: GaitPattern | None = field(default=None, repr=False)
    model: Model | None = field(default=None, repr=False)
    weight: float = 0.0

    def summary(self) -> dict:
        """What the walk did (analysis/gait.py): strides, speed, drift, effort, status."""
        return summary(self, self.pattern, self.weight)

    def save(self, folder: str | Path) -> Path:
        """Write the results folder (as `gaitsim walk` does) at ``folder``."""
        return write_results(self, folder, self.model.biomod, extra={"walk": self.summary()},
                             figures=_figures(self, self))


def _figures(result: Result, walk: Walk | WalkResult) -> dict:
    """The results folder's figures (FIGURES) of a result: its last 10 s, the last stride for
    the superimposed frames, and the interactive viewer's page."""
    title = f"gaitsim walk of {walk.model.subject.name} ({result.status})"
    return {"grf.png": grf_figure(result, walk.weight),
            "hip_flexion.png": hip_flexion_figure(result),
            "power.png": power_figure(result, walk.weight / GRAVITY),
            "frames.png": frames_figure(walk.model, result.t, result.q, walk.pattern.period),
            PAGE: viewer_html(motion_of(result), walk.model, title)}

