"""The largest push survived, per direction and phase of the stride: grouped bars."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure


def figure(found: dict) -> Figure:
    """One group of bars per direction, a bar per phase; the bisection's bracket as whiskers."""
    cells = found["cells"]
    directions = list(dict.fromkeys(c["direction"] for c in cells))
    phases = sorted({c["phase"] for c in cells})
    fig = Figure(figsize=(8, 4), layout="constrained")
    ax = fig.add_subplot()
    width = 0.8 / len(phases)
    for k, phase in enumerate(phases):
        row = [next(c for c in cells if c["direction"] == d and c["phase"] == phase)
               for d in directions]
        survived = np.array([c["survived_n_s"] for c in row])
        fell = np.array([c["fell_n_s"] if c["fell_n_s"] is not None else c["survived_n_s"]
                         for c in row])
        x = np.arange(len(directions)) + (k - (len(phases) - 1) / 2) * width
        ax.bar(x, survived, width, label=f"{100 * phase:.0f} % of the stride",
               yerr=[np.zeros_like(survived), fell - survived], capsize=2)
    ax.set_xticks(np.arange(len(directions)), directions)
    ax.set_ylabel("largest push survived [N s]")
    ax.set_title("Pushes on the lower trunk: the largest impulse survived (whisker: the "
                 "smallest that fell)", fontsize=9)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3, axis="y")
    return fig
