"""The paper's Fig. 8a: the mean simulated stance against the measured mean and its spread."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from gaitsim.analysis.validation import FOOT, POINTS


def figure(comparison: dict) -> Figure:
    """Mean simulated stance against the measured mean and its spread, per foot."""
    fig = Figure(figsize=(9, 4), layout="constrained")
    x = np.linspace(0, 100, POINTS)
    for i, foot in enumerate(("r", "l")):
        ax = fig.add_subplot(1, 2, i + 1)
        c = comparison[foot]
        if c is None:
            ax.set_title(f"{FOOT[foot]} foot: no complete stance")
            continue
        m, sd = np.array(c["measured_mean_bw"]), np.array(c["measured_sd_bw"])
        ax.fill_between(x, m - sd, m + sd, alpha=0.3, color="C1", label="measured (mean, sd)")
        ax.plot(x, m, color="C1")
        ax.plot(x, c["simulated_mean_bw"], color="C0", label="simulated (mean)")
        ax.set_title(f"{FOOT[foot]} foot: max diff {c['max_difference_percent_of_max']:.1f} %, "
                     f"r = {c['pearson_r']:.3f}", fontsize=9)
        ax.set_xlabel("stance [%]")
        ax.set_ylabel("vertical force [body weight]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    return fig
