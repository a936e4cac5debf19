"""Reading a results folder back: what `gaitsim validate` compares with force plates.  A damaged
file is bad input that names it."""

from __future__ import annotations

import json
import warnings
from pathlib import Path

import numpy as np

from gaitsim.body.subject import subject_from_dict
from gaitsim.common.errors import InputError


def walk_forces(folder: Path):
    """Time, each foot's vertical GRF and the subject of a results folder; a damaged file is
    bad input naming it."""
    grf = folder / "grf.csv"
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")  # numpy warns of an empty or short table
            table = np.genfromtxt(grf, delimiter=",", names=True, invalid_raise=True)
    except (OSError, ValueError, UnicodeDecodeError, UserWarning) as err:
        raise InputError(f"cannot be read as gaitsim's table ({str(err).splitlines()[0]})",
                         file=grf) from None
    names = table.dtype.names or ()
    missing = [n for n in ("time", "r_Fz", "l_Fz") if n not in names]
    if missing or table.ndim != 1 or table.size < 2:
        raise InputError(f"not a walk's force table (columns {', '.join(missing) or 'fine'}, "
                         f"{table.size} rows)", file=grf)
    if not all(np.all(np.isfinite(table[n])) for n in ("time", "r_Fz", "l_Fz")):
        raise InputError("holds values that are not numbers", file=grf)
    summary = folder / "summary.json"
    try:
        doc = json.loads(summary.read_text(encoding="utf-8"))
        subject = subject_from_dict(doc["parameters"]["subject"])
        subject.segment_mass
    except FileNotFoundError:
        raise InputError("missing: not a results folder", file=summary) from None
    except (OSError, ValueError, UnicodeDecodeError, RecursionError, KeyError, TypeError,
            AttributeError, ZeroDivisionError) as err:
        raise InputError(f"does not hold the run's subject ({type(err).__name__}: {err})",
                         file=summary, where="parameters.subject") from None
    return table["time"], {f: table[f"{f}_Fz"] for f in ("r", "l")}, subject
