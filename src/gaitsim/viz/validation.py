"""The paper's Fig. 8a, and the same for the horizontal components: the mean simulated stance
against the measured mean and its spread, per foot and per component."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from gaitsim.analysis.validation import FOOT, POINTS

LABEL = {"vertical": "vertical", "fore_aft": "fore-aft (+ forward)",
         "medio_lateral": "medio-lateral (+ left)"}


def figure(comparison: dict) -> Figure:
    """One row per component both sides have (the vertical first), one column per foot."""
    shown = [c for c in comparison.values() if c is not None]
    names = list(shown[0]["components"]) if shown else ["vertical"]
    fig = Figure(figsize=(9, 3.2 * len(names)), layout="constrained")
    x = np.linspace(0, 100, POINTS)
    for row, name in enumerate(names):
        for col, foot in enumerate(FOOT):
            ax = fig.add_subplot(len(names), 2, 2 * row + col + 1)
            c = comparison[foot]
            if c is None:
                ax.set_title(f"{FOOT[foot]} foot: no complete stance", fontsize=9)
                continue
            k = c["components"][name]
            m, sd = np.array(k["measured_mean_bw"]), np.array(k["measured_sd_bw"])
            ax.fill_between(x, m - sd, m + sd, alpha=0.3, color="C1", label="measured (mean, sd)")
            ax.plot(x, m, color="C1")
            ax.plot(x, k["simulated_mean_bw"], color="C0", label="simulated (mean)")
            ax.set_title(f"{FOOT[foot]} foot, {LABEL[name]}: max diff "
                         f"{k['max_difference_percent_of_max']:.1f} %, r = {k['pearson_r']:.3f}",
                         fontsize=9)
            ax.set_xlabel("stance [%]")
            ax.set_ylabel("force [body weight]")
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
    return fig
