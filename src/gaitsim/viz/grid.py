"""The figure of a parameter grid (gaitsim sweep): a few effects against the first axis's
factor, one line per combination of the other axes' factors."""

from __future__ import annotations

from matplotlib.figure import Figure

SHOWN = {"walked_s": "walked [s]", "speed_m_per_s": "speed [m/s]",
         "lateral_drift_m": "lateral drift [m]",
         "grf_difference_percent_bw": "GRF difference\nfrom nominal [% BW]",
         "cost_of_transport": "cost of transport"}


def grid_figure(rows: list[dict], names: list[str]) -> Figure:
    runs = [r for r in rows if r["run"] != "nominal"]
    first, others = names[0], names[1:]
    lines: dict[tuple, list] = {}
    for r in runs:
        lines.setdefault(tuple(r["factors"][n] for n in others), []).append(r)
    fig = Figure(figsize=(8, 1.9 * len(SHOWN) + 0.8), layout="constrained")
    axes = fig.subplots(len(SHOWN), 1, sharex=True)
    for ax, (effect, label) in zip(axes, SHOWN.items()):
        for combination, members in lines.items():
            members = sorted(members, key=lambda r: r["factors"][first])
            points = [(r["factors"][first], r[effect]) for r in members if r[effect] is not None]
            name = ", ".join(f"{n} x{f:g}" for n, f in zip(others, combination)) or None
            if points:
                ax.plot(*zip(*points), "o-", ms=3, label=name)
            for r in members:
                if r["status"] != "complete" and r[effect] is not None:
                    ax.plot(r["factors"][first], r[effect], "kx", ms=7)
        ax.set_ylabel(label, fontsize=9)
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel(f"factor of {first} (x: the walk fell or failed)")
    if others and len(lines) <= 12:
        axes[0].legend(fontsize=7)
    axes[0].set_title(f"Parameter grid: {len(runs)} walks", fontsize=10)
    return fig
