"""How good a pattern is, seen (paper Fig. 6): each coordinate's measured cycles and pattern over
one stride, and their difference below, so one sees where periodicity and symmetry cost
accuracy."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from gaitsim.body.skeleton import COORDINATES
from gaitsim.patterns.report import FORWARD, display_unit
from gaitsim.patterns.trial import FittedTrial

COLUMNS = 3


def figure(trial: FittedTrial) -> Figure:
    """Measured cycles (grey) and pattern (black) over one stride, difference (red) below."""
    pattern, s, q = trial.pattern, trial.pattern_time, trial.measured
    names = [n for n in COORDINATES if pattern.residuals.get(n, {}).get("rms") is not None]
    rows = -(-len(names) // COLUMNS)
    fig = Figure(figsize=(4.2 * COLUMNS, 3.0 * rows), layout="constrained")
    cells = fig.add_gridspec(rows, COLUMNS)
    one = np.linspace(0.0, pattern.period, 201)
    fitted, curve = pattern.value(s), pattern.value(one)
    speed = pattern.coefficients[FORWARD, 1]
    for k, name in enumerate(names):
        i = COORDINATES.index(name)
        unit, factor = display_unit(name)
        trend_s, trend_one = (speed * s, speed * one) if i == FORWARD else (0.0, 0.0)
        top, bottom = cells[k // COLUMNS, k % COLUMNS].subgridspec(2, 1, height_ratios=[3, 1])
        ax, dx = fig.add_subplot(top), fig.add_subplot(bottom)
        _cycles(ax, s, factor * (q[:, i] - trend_s), pattern.period, color="0.6")
        ax.plot(100 * one / pattern.period, factor * (curve[:, i] - trend_one), "k", lw=1.5)
        _cycles(dx, s, factor * (q[:, i] - fitted[:, i]), pattern.period, color="tab:red")
        dx.axhline(0.0, color="k", lw=0.5)
        r = pattern.residuals[name]
        ax.set_title(f"{name}: RMS {factor * r['rms']:.2f}, max {factor * r['max']:.2f} {unit}",
                     fontsize=8)
        ax.set_ylabel(unit if i != FORWARD else f"{unit} - v t", fontsize=7)
        dx.set_xlabel("% of stride from right heel strike", fontsize=7)
        for a in (ax, dx):
            a.set_xlim(0, 100)
            a.tick_params(labelsize=6)
    fig.suptitle(f"Gait pattern ({pattern.harmonics} harmonics, stride {pattern.period:.3f} s): "
                 "measured cycles (grey), pattern (black), measured - pattern (red)")
    return fig


def _cycles(ax, s: np.ndarray, y: np.ndarray, period: float, color: str) -> None:
    """y against % of stride, one line per measured cycle."""
    phase = 100.0 * np.mod(s, period) / period
    breaks = np.flatnonzero(np.diff(phase) < 0) + 1
    for p, v in zip(np.split(phase, breaks), np.split(y, breaks)):
        ax.plot(p, v, color=color, lw=0.8)
