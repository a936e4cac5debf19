"""Inverse dynamics of a measured trial beside a simulation's driving torques: one panel per
joint over the right foot's gait cycle, the mean curves overlaid, r and RMSE in the titles."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from gaitsim.analysis.validation import POINTS
from gaitsim.body.skeleton import REVOLUTE_NAMES

COLUMNS = 4


def inverse_figure(measured: np.ndarray, simulated: np.ndarray, comparison: dict,
                   labels: tuple[str, str] = ("inverse dynamics (measured)",
                                              "simulation (driving + virtual)"),
                   names: tuple[str, ...] = REVOLUTE_NAMES) -> Figure:
    """Mean curves (POINTS, joints) [N m] of both sources, a panel per joint."""
    rows = -(-len(names) // COLUMNS)
    fig = Figure(figsize=(3.2 * COLUMNS, 2.5 * rows), layout="constrained")
    x = np.linspace(0, 100, POINTS)
    for k, name in enumerate(names):
        ax = fig.add_subplot(rows, COLUMNS, k + 1)
        ax.plot(x, measured[:, k], color="C1", label=labels[0])
        ax.plot(x, simulated[:, k], color="C0", label=labels[1])
        ax.axhline(0.0, color="0.6", lw=0.6)
        c = comparison[name]
        r = "-" if c["pearson_r"] is None else f"{c['pearson_r']:.2f}"
        ax.set_title(f"{name}: r {r}, RMSE {c['rmse_nm']:.1f} N m", fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(alpha=0.3)
        if k % COLUMNS == 0:
            ax.set_ylabel("moment [N m]", fontsize=8)
        if k >= len(names) - COLUMNS:
            ax.set_xlabel("right gait cycle [%]", fontsize=8)
        if k == 0:
            ax.legend(fontsize=6)
    return fig
