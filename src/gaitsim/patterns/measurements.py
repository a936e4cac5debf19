"""Reading measured motion and force files: OpenSim .mot/.sto and CSV with named columns.

A .mot/.sto file has a header that ends at a line ``endheader``, then a line of column names,
then rows of numbers separated by tabs or spaces.  A CSV file has optional ``#`` comment lines
(``# inDegrees=yes`` is read as a header entry), then a line of names, then comma-separated rows.
The first column is time in s.  Every defect is reported as an InputError naming the file and
the line or column.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from gaitsim.common.errors import InputError

# Time stamps within this fraction of a step (-) of a uniform grid are treated as rounded, e.g.
# a 600 Hz force record whose stamps were rounded to 4 decimals (dt shows as 0.0016 or 0.0017 s).
ROUNDED_TIME_TOLERANCE = 0.1
# m: how far from its lab's origin a measured position (a pelvis, a loaded foot's centre of
# pressure) may lie.  Motion-capture volumes and instrumented walkways are some 10-20 m long; the
# shipped trials stay within 3 m of the origin.  Millimetres (a pelvis some 1000 mm up) exceed it.
LAB_REACH = 50.0
Header = dict[str, tuple[str, int]]  # lower-case key -> (value, 1-based line)


@dataclass(frozen=True)
class Table:
    """Numbers read from one file: time (s), one array per named column, header facts.

    ``in_degrees`` is the header's inDegrees flag (None when the file has none); line numbers
    are 1-based, for messages (``row_lines``: each data row's); ``warnings`` say where the file
    was read by its contents against its header.
    """

    path: Path
    time: np.ndarray
    columns: dict[str, np.ndarray]
    in_degrees: bool | None
    names_line: int
    first_line: int
    last_line: int
    warnings: tuple[str, ...] = ()
    row_lines: tuple[int, ...] = ()

    def column(self, name: str) -> np.ndarray:
        """The column called ``name``; a missing one is an InputError naming the header line."""
        if name not in self.columns:
            raise InputError(f"missing column {name!r}", file=self.path,
                             where=f"line {self.names_line}")
        return self.columns[name]

    @property
    def rows(self) -> str:
        """The data lines, for messages about the whole record."""
        return f"lines {self.first_line}-{self.last_line}"

    def check_within(self, name: str, limit: float, unit: str, why: str,
                     rows: np.ndarray | None = None) -> None:
        """Refuse the first value of column ``name`` (among the rows of the mask ``rows``; all
        by default) beyond -limit..limit, naming its line and column: a well-formed number no
        measurement gives would flow into the results unseen.  ``why`` says why it cannot be."""
        values = self.column(name)
        bad = np.abs(values) > limit
        if rows is not None:
            bad &= rows
        if bad.any():
            k = int(np.argmax(bad))
            raise InputError(f"{float(values[k]):g} {unit} is beyond {limit:g} {unit}: {why}",
                             file=self.path, where=f"line {self.row_lines[k]}, column {name!r}")


def read_table(path: str | Path) -> Table:
    """Read a .mot, .sto or .csv file into a Table, checking header, names, numbers and time."""
    path = Path(path)
    try:
        lines = path.read_text(encoding="utf-8", errors="replace").splitlines()
    except OSError as exc:
        raise InputError(f"cannot read the file ({exc.strerror})", file=path) from None
    if path.suffix.lower() == ".csv":
        header, names_at = _csv_header(lines, path)
        names = [n.strip() for n in next(csv.reader([lines[names_at]]))]
        split = _csv_splitter
    else:
        header, names_at = _opensim_header(lines, path)
        names = lines[names_at].split()
        split = str.split
    names = _short_names(names, path, names_at + 1)
    rows, numbers = _numbers(lines, names_at + 1, names, split, path)
    warnings = _check_counts(header, len(names), len(rows), path)
    time = _checked_time(numbers[:, 0], rows, path)
    columns = {name: numbers[:, i] for i, name in enumerate(names) if i > 0}
    return Table(path, time, columns, _in_degrees(header, path), names_at + 1, rows[0], rows[-1],
                 warnings, tuple(rows))


def _opensim_header(lines: list[str], path: Path) -> tuple[Header, int]:
    """Header entries (key=value or 'key value') up to 'endheader'; index of the names line,
    the first that is not blank after it (SIMM's older header leaves one blank line)."""
    header: Header = {}
    for i, line in enumerate(lines):
        text = line.strip()
        if text.lower() == "endheader":
            names = next((j for j in range(i + 1, len(lines)) if lines[j].strip()), None)
            if names is None:
                raise InputError("no line of column names after 'endheader'", file=path,
                                 where=f"line {i + 2}")
            return header, names
        key, value = _header_entry(text)
        if key:
            header[key] = (value, i + 1)
    raise InputError("malformed header: no 'endheader' line before the data", file=path,
                     where=f"line {len(lines)}")


def _header_entry(text: str) -> tuple[str, str]:
    """('inDegrees', 'yes') from 'inDegrees=yes' or ('datarows', '9009') from 'datarows 9009'."""
    if "=" in text:
        key, value = text.split("=", 1)
        return key.strip().lower(), value.strip()
    parts = text.split(None, 1)
    return (parts[0].lower(), parts[1].strip()) if len(parts) == 2 else ("", "")


def _csv_header(lines: list[str], path: Path) -> tuple[Header, int]:
    """Entries of '#' comment lines and the index of the first other line (the names)."""
    header: Header = {}
    for i, line in enumerate(lines):
        if not line.lstrip().startswith("#"):
            return header, i
        key, value = _header_entry(line.lstrip()[1:].strip())
        if key:
            header[key] = (value, i + 1)
    raise InputError("no line of column names", file=path, where=f"line {len(lines) + 1}")


def _csv_splitter(line: str) -> list[str]:
    return next(csv.reader([line]))


def _short_names(names: list[str], path: Path, line: int) -> list[str]:
    """Column names with OpenSim state paths shortened: '/jointset/hip_r/hip_flexion_r/value'
    becomes 'hip_flexion_r' (a '/speed' state becomes 'hip_flexion_r_speed')."""
    if not names or names[0].lower() != "time":
        raise InputError("the first column must be 'time'", file=path, where=f"line {line}")
    short = []
    for name in names:
        parts = [p for p in name.split("/") if p]
        if len(parts) > 1 and parts[-1] == "value":
            parts = parts[:-1]
        elif len(parts) > 1:
            parts = parts[:-2] + [f"{parts[-2]}_{parts[-1]}"]
        short.append(parts[-1] if parts else name)
    short[0] = "time"
    for i, name in enumerate(short):
        if name in short[:i]:
            raise InputError(f"column {i + 1} ({names[i]!r}) repeats the name {name!r}",
                             file=path, where=f"line {line}")
    return short


def _numbers(lines, start, names, split, path) -> tuple[list[int], np.ndarray]:
    """1-based line numbers of the data rows and their values as an array (rows x columns)."""
    rows, values = [], []
    for i in range(start, len(lines)):
        if not lines[i].strip():
            continue
        fields = split(lines[i])
        if len(fields) != len(names):
            raise InputError(f"{len(fields)} values where the header names {len(names)} columns",
                             file=path, where=f"line {i + 1}")
        values.append([_number(f, names[j], i + 1, path) for j, f in enumerate(fields)])
        rows.append(i + 1)
    if not rows:
        raise InputError("no data rows after the column names", file=path,
                         where=f"line {start}")
    return rows, np.array(values, dtype=float)


def _number(text: str, name: str, line: int, path: Path) -> float:
    try:
        value = float(text)
    except ValueError:
        raise InputError(f"cannot read {text.strip()!r} as a number", file=path,
                         where=f"line {line}, column {name!r}") from None
    if not math.isfinite(value):
        raise InputError(f"value is {text.strip()} (not a finite number)", file=path,
                         where=f"line {line}, column {name!r}")
    return value


def _in_degrees(header: Header, path: Path) -> bool | None:
    """The inDegrees flag: yes, no, or None when absent; anything else is a malformed header."""
    if "indegrees" not in header:
        return None
    value, line = header["indegrees"]
    if value.lower() not in ("yes", "no"):
        raise InputError(f"malformed header: inDegrees={value!r} (expected yes or no)",
                         file=path, where=f"line {line}")
    return value.lower() == "yes"


def _check_counts(header: Header, n_columns: int, n_rows: int, path: Path) -> tuple[str, ...]:
    """The header's row and column counts (nRows/datarows, nColumns/datacolumns) if stated.  A
    wrong row count, every row being complete (a cut row is refused where it is read), is a
    warning: the file is read by its contents."""
    warnings = []
    for keys, found, what in ((("nrows", "datarows"), n_rows, "data rows"),
                              (("ncolumns", "datacolumns"), n_columns, "columns")):
        for key in (k for k in keys if k in header):
            value, line = header[key]
            if not value.isdigit():
                raise InputError(f"malformed header: {key} {value!r} is not a count",
                                 file=path, where=f"line {line}")
            if int(value) != found and what == "data rows":
                warnings.append(f"{path}: line {line}: the header states {value} data rows, "
                                f"the file holds {found} complete ones: read by its contents")
            elif int(value) != found:
                raise InputError(f"malformed header: it states {value} {what} but the file "
                                 f"holds {found}", file=path, where=f"line {line}")
    return tuple(warnings)


def _checked_time(time: np.ndarray, rows: list[int], path: Path) -> np.ndarray:
    """Time strictly increasing; stamps rounded on a uniform grid are restored to that grid."""
    steps = np.diff(time)
    if np.any(steps <= 0):
        k = int(np.argmax(steps <= 0)) + 1
        raise InputError(f"time does not increase ({float(time[k])} s after "
                         f"{float(time[k - 1])} s)",
                         file=path, where=f"line {rows[k]}, column 'time'")
    if len(time) < 3:
        return time
    grid = np.linspace(time[0], time[-1], len(time))
    dt = (time[-1] - time[0]) / (len(time) - 1)
    return grid if np.max(np.abs(time - grid)) <= ROUNDED_TIME_TOLERANCE * dt else time
