"""How good a pattern is: the table of the RMS and maximum residual per coordinate (measured -
pattern; degrees for angles, mm for positions).  Its figure, the paper's Fig. 6, is
viz/residuals.py."""

from __future__ import annotations

import csv
import math
from pathlib import Path

from gaitsim.body.skeleton import COORDINATES

POSITIONS = COORDINATES[:3]
FORWARD = 0


def display_unit(name: str) -> tuple[str, float]:
    """Display unit and its factor from rad or m."""
    return ("mm", 1000.0) if name in POSITIONS else ("deg", 180.0 / math.pi)


def residual_table(residuals: dict) -> list[tuple[str, str, float | None, float | None]]:
    """Rows (coordinate, unit, RMS, max) in display units; None where there is no data."""
    rows = []
    for name in COORDINATES:
        unit, k = display_unit(name)
        values = [residuals.get(name, {}).get(key) for key in ("rms", "max")]
        rows.append((name, unit, *(None if v is None else k * v for v in values)))
    return rows


def format_table(rows) -> str:
    """The residual table as aligned text."""
    lines = [f"{'coordinate':<22} {'unit':<4} {'RMS':>7} {'max':>7}"]
    for name, unit, rms, top in rows:
        if rms is None:
            lines.append(f"{name:<22} {unit:<4} {'neutral (no data)':>15}")
        else:
            lines.append(f"{name:<22} {unit:<4} {rms:7.2f} {top:7.2f}")
    return "\n".join(lines)


def write_csv(rows, path: Path) -> None:
    """The residual table as CSV (empty cells where there is no data)."""
    with open(path, "w", newline="", encoding="utf-8") as out:
        writer = csv.writer(out, lineterminator="\n")
        writer.writerow(["coordinate", "unit", "rms", "max"])
        for name, unit, rms, top in rows:
            writer.writerow([name, unit, "" if rms is None else f"{rms:.3f}",
                             "" if top is None else f"{top:.3f}"])
