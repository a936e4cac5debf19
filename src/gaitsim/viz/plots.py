"""Plots that go into a results folder (matplotlib, Agg backend: no screen needed)."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from gaitsim.body.skeleton import index
from gaitsim.simulate.result import Result

FOOT_LABEL = {"r": "right foot", "l": "left foot"}


def grf_figure(result: Result, body_weight: float) -> Figure:
    """Vertical ground reaction force of each foot, and the supporting force, against time."""
    fig = Figure(figsize=(8, 4.5), layout="constrained")
    ax = fig.add_subplot()
    for i, foot in enumerate(("r", "l")):
        ax.plot(result.t, result.grf[:, i, 2], label=FOOT_LABEL[foot])
    ax.plot(result.t, result.supporting_wrench[:, 2], label="supporting force (z)", ls="--")
    ax.axhline(body_weight, color="0.6", lw=0.8, label="body weight")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("vertical force [N]")
    title = "Vertical ground reaction forces"
    if not result.complete:
        title += f" ({result.status}: {result.message})"
    ax.set_title(title, fontsize=10)
    ax.legend(loc="best", fontsize=8)
    ax.grid(alpha=0.3)
    return fig


def hip_flexion_figure(result: Result) -> Figure:
    """Right hip flexion simulated against the gait pattern (the paper's Fig. 8b)."""
    j = index("hip_flexion_r")
    fig = Figure(figsize=(8, 4), layout="constrained")
    ax = fig.add_subplot()
    ax.plot(result.t, np.degrees(result.q[:, j]), label="simulated")
    ax.plot(result.t, np.degrees(result.targets[:, j]), "--", label="gait pattern")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("right hip flexion [deg]")
    ax.set_title("Right hip flexion: simulation against the pattern", fontsize=10)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return fig
