"""The joints' mechanical power over the gait cycle (analysis/energy.py), for the results
folder: the sagittal joints of the right leg, the mean of the strides shown and their spread."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from gaitsim.analysis.energy import joint_power
from gaitsim.analysis.gait import heel_strikes
from gaitsim.body.skeleton import REVOLUTE_NAMES

SHOWN = ("hip_flexion_r", "knee_flexion_r", "ankle_dorsiflexion_r")
CYCLE = np.linspace(0.0, 100.0, 101)  # % of the stride, right heel strike to the next


def power_figure(result, body_mass: float) -> Figure:
    """Power [W/kg] of the right hip, knee and ankle against % of the stride."""
    fig = Figure(figsize=(8, 6.5), layout="constrained")
    axes = fig.subplots(len(SHOWN), 1, sharex=True)
    power = joint_power(result) / body_mass
    strikes = heel_strikes(result, 0)
    for ax, name in zip(axes, SHOWN):
        column = power[:, REVOLUTE_NAMES.index(name)]
        curves = np.array([np.interp(np.linspace(a, b, len(CYCLE)), result.t, column)
                           for a, b in zip(strikes[:-1], strikes[1:])])
        if len(curves):
            mean, sd = curves.mean(axis=0), curves.std(axis=0)
            ax.fill_between(CYCLE, mean - sd, mean + sd, alpha=0.25, lw=0)
            ax.plot(CYCLE, mean, lw=1.5)
        ax.axhline(0.0, color="0.5", lw=0.8)
        ax.set_ylabel(f"{name.replace('_', ' ')}\n[W/kg]", fontsize=9)
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("% of the right stride (heel strike to heel strike)")
    axes[0].set_title(f"Joint power, mean and SD of {max(len(strikes) - 1, 0)} strides "
                      "(positive: the actuator adds energy)", fontsize=10)
    return fig
