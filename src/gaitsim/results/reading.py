"""Reading a results folder back: what `gaitsim validate` compares with force plates.  A damaged
file is bad input that names it."""

from __future__ import annotations

import json
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from gaitsim.body.subject import Subject, subject_from_dict
from gaitsim.common.errors import InputError

FORCES = tuple(f"{foot}_F{axis}" for foot in ("r", "l") for axis in "xyz")


@dataclass(frozen=True)
class WalkForces:
    """A results folder's ground reaction forces, its subject and how its run ended."""

    time: np.ndarray
    forces: dict[str, np.ndarray]  # foot -> (n, 3) [N], x forward, y left, z up
    support_z: np.ndarray | None   # the vertical supporting force [N], None without a table
    subject: Subject
    status: str
    message: str


def walk_forces(folder: Path) -> WalkForces:
    """The forces, subject and status of a results folder."""
    grf = folder / "grf.csv"
    table = _table(grf, ("time", *FORCES))
    forces = {f: np.column_stack([table[f"{f}_F{a}"] for a in "xyz"]) for f in ("r", "l")}
    summary = folder / "summary.json"
    try:
        doc = json.loads(summary.read_text(encoding="utf-8"))
        subject = subject_from_dict(doc["parameters"]["subject"])
        if not subject.segment_mass > 0:
            raise ValueError(f"segments weighing {subject.segment_mass!r} kg")
        status, message = str(doc["status"]), str(doc.get("message", ""))
    except FileNotFoundError:
        raise InputError("missing: not a results folder", file=summary) from None
    except (OSError, ValueError, UnicodeDecodeError, RecursionError, KeyError, TypeError,
            AttributeError, ZeroDivisionError) as err:
        raise InputError(f"does not hold the run's subject and status ({type(err).__name__}: "
                         f"{err})", file=summary, where="parameters.subject") from None
    torques = folder / "torques.csv"
    support = _table(torques, ("time", "support_z"))["support_z"] if torques.is_file() else None
    if support is not None and len(support) != len(table):
        raise InputError(f"has {len(support)} rows, grf.csv {len(table)}", file=torques)
    return WalkForces(table["time"], forces, support, subject, status, message)


def _table(path: Path, needed: tuple[str, ...]) -> np.ndarray:
    """A CSV table of the results folder with at least the ``needed`` columns, all finite."""
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")  # numpy warns of an empty or short table
            table = np.genfromtxt(path, delimiter=",", names=True, invalid_raise=True)
    except (OSError, ValueError, UnicodeDecodeError, UserWarning) as err:
        raise InputError(f"cannot be read as gaitsim's table ({str(err).splitlines()[0]})",
                         file=path) from None
    names = table.dtype.names or ()
    missing = [n for n in needed if n not in names]
    if missing or table.ndim != 1 or table.size < 2:
        raise InputError(f"not a walk's table (columns missing: {', '.join(missing) or 'none'}; "
                         f"{table.size} rows)", file=path)
    if not all(np.all(np.isfinite(table[n])) for n in needed):
        raise InputError("holds values that are not numbers", file=path)
    return table
