"""Tornado charts of a sensitivity table (gaitsim sensitivity): per effect, the parameters
whose change moved it most, the bar of each from the nominal walk's value to the value at
1 - fraction and at 1 + fraction."""

from __future__ import annotations

from matplotlib.figure import Figure

SHOWN = 15  # parameters per chart, the most influential


def _spread(row: dict, effect: str, nominal: float) -> float:
    values = [row[side][effect] for side in ("low", "high") if row[side][effect] is not None]
    return max((abs(v - nominal) for v in values), default=0.0)


def tornado(table: dict, effect: str, unit: str, description: str) -> Figure | None:
    """The chart of one effect, or None when the nominal walk has no value for it."""
    nominal = table["nominal"].get(effect)
    if nominal is None:
        return None
    rows = sorted(table["rows"], key=lambda r: _spread(r, effect, nominal), reverse=True)[:SHOWN]
    rows.reverse()  # the largest on top
    percent = 100 * table["fraction"]
    fig = Figure(figsize=(8, 0.35 * len(rows) + 1.6), layout="constrained")
    ax = fig.add_subplot()
    labelled = set()
    for i, row in enumerate(rows):
        for side, offset, colour, label in (("low", -0.2, "tab:blue", f"-{percent:g} %"),
                                            ("high", 0.2, "tab:red", f"+{percent:g} %")):
            value = row[side][effect]
            if value is not None:
                ax.barh(i + offset, value - nominal, left=nominal, height=0.38, color=colour,
                        alpha=0.8, label=None if side in labelled else label)
                labelled.add(side)
            if row[f"{side}_status"] != "complete":
                ax.text(nominal, i + offset, f" {row[side + '_status']}", fontsize=7,
                        va="center", color="0.2")
    ax.axvline(nominal, color="0.2", lw=1.0)
    ax.set_yticks(range(len(rows)), [r["parameter"] for r in rows], fontsize=8)
    ax.set_xlabel(f"{description} [{unit}]\n(bars from the nominal walk's {nominal:.4g}; "
                  "'fell': that walk fell)", fontsize=9)
    ax.set_title(f"Sensitivity of the {effect}: each parameter -/+{percent:g} %", fontsize=10)
    ax.legend(fontsize=8, loc="lower right")
    ax.grid(alpha=0.3, axis="x")
    return fig


def csv_text(table: dict, effects: dict) -> str:
    """One line per run: parameter, factor, status and every effect."""
    f = table["fraction"]
    lines = [",".join(["parameter", "group", "nominal_value", "factor", "status", *effects])]
    runs = [("nominal", "", "", 1.0, table["nominal"]["status"], table["nominal"])]
    for r in table["rows"]:
        runs += [(r["parameter"], r["group"], f"{r['nominal_value']:.6g}", 1.0 + sign * f,
                  r[f"{side}_status"], r[side]) for side, sign in (("low", -1), ("high", 1))]
    for name, group, value, factor, status, figures in runs:
        cells = ["" if figures.get(e) is None else f"{figures[e]:.6g}" for e in effects]
        lines.append(",".join([name, group, value, f"{factor:g}", status, *cells]))
    return "\n".join(lines) + "\n"


MARKDOWN_EFFECTS = ("walked_s", "speed_m_per_s", "lateral_drift_m", "fz_loading_bw",
                    "fz_push_off_bw", "grf_difference_percent_bw", "cost_of_transport")


def markdown(table: dict, effects: dict) -> str:
    """The table for reading: per parameter, each effect at -fraction / +fraction."""
    shown = [e for e in MARKDOWN_EFFECTS if e in effects]
    head = ["parameter", "nominal", *[f"{e} [{effects[e][0]}]" for e in shown]]
    nominal = table["nominal"]
    lines = [f"Sensitivity: each parameter changed by -/+{100 * table['fraction']:g} %; cells "
             "are the value at - / +.", "",
             "| " + " | ".join(head) + " |", "|" + "---|" * len(head),
             "| (nominal walk) | | " + " | ".join(_cell(nominal.get(e)) for e in shown) + " |"]
    for r in table["rows"]:
        cells = [f"{_cell(r['low'][e])} / {_cell(r['high'][e])}" for e in shown]
        lines.append(f"| {r['parameter']} | {r['nominal_value']:.4g} | " + " | ".join(cells)
                     + " |")
    return "\n".join(lines) + "\n"


def _cell(value) -> str:
    return "-" if value is None else f"{value:.3g}"
