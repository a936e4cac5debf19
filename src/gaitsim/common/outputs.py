"""What gaitsim may write over: only what it wrote itself, checked before any work starts.

An output folder (a results folder, a fit's report folder) carries a marker file, ``.gaitsim``,
listing the files gaitsim puts there.  Such a folder is replaced only while it holds nothing
else; a file, a folder of the user's, or a gaitsim folder with a file added is refused.  A
single output file (a pattern, tuned gains, a .bioMod) is replaced only when its content says
gaitsim wrote it.  Every output's folder is probed for writability first, so that a run never
ends in an unwritable path.
"""

from __future__ import annotations

import json
import os
import shutil
import tempfile
from pathlib import Path
from typing import Callable, Iterable

from gaitsim.common.atomic import write_text
from gaitsim.common.errors import InputError

MARKER = ".gaitsim"
FORMAT = "gaitsim-output-folder/1"


def _writable(folder: Path) -> bool:
    """Whether a file can be created in folder (tried: permissions alone do not bind root)."""
    try:
        handle, probe = tempfile.mkstemp(dir=folder, prefix=".gaitsim-probe.")
    except OSError:
        return False
    os.close(handle)
    os.unlink(probe)
    return True


def _nearest_existing(path: Path) -> Path:
    while not path.exists() and path != path.parent:
        path = path.parent
    return path


def check_parent(path: Path, where: str) -> None:
    """The folder that will hold path exists or can be made, and can be written."""
    parent = _nearest_existing(path.parent)
    if not parent.is_dir():
        raise InputError(f"cannot be created: {parent} is not a folder", file=path, where=where)
    if not _writable(parent):
        raise InputError(f"cannot be written: no permission to create files in {parent}",
                         file=path, where=where)


def listed(folder: Path) -> set[str] | None:
    """The files a gaitsim output folder's marker lists, or None when it has no valid one."""
    try:
        doc = json.loads((folder / MARKER).read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, ValueError, RecursionError):
        return None
    if not isinstance(doc, dict) or doc.get("format") != FORMAT:
        return None
    files = doc.get("files")
    if not isinstance(files, list) or not all(isinstance(f, str) for f in files):
        return None
    return set(files)


def _foreign(folder: Path, names: set[str]) -> list[str]:
    """Entries of folder that gaitsim did not write: not listed, or not a plain file."""
    out = []
    for entry in sorted(folder.iterdir()):
        temp = entry.name.startswith(".") and entry.name.endswith(".tmp") and any(
            entry.name.startswith(f".{n}.") for n in (*names, MARKER))  # atomic.write_text's
        ours = entry.name == MARKER or temp
        ours = ours or (entry.name in names and entry.is_file() and not entry.is_symlink())
        ours = ours or (f"{entry.name}/" in names and _files_only(entry))
        if not ours:
            out.append(entry.name)
    return out


def _files_only(entry: Path) -> bool:
    """A sub-folder a marker lists as ``name/``: a real folder of plain files only."""
    return (entry.is_dir() and not entry.is_symlink()
            and all(f.is_file() and not f.is_symlink() for f in entry.iterdir()))


def check_folder(path: str | Path, where: str) -> Path:
    """That an output folder may be (re)written at path: absent, empty, or a gaitsim folder
    holding only what gaitsim wrote.  Writes nothing."""
    path = Path(path)
    if path.is_symlink() or (path.exists() and not path.is_dir()):
        raise InputError("exists and is not a folder that gaitsim wrote; choose another path "
                         "or remove it", file=path, where=where)
    if not path.exists():
        check_parent(path, where)
        return path
    names = listed(path)
    if names is None and any(path.iterdir()):
        raise InputError("is a folder that gaitsim did not write (it has no .gaitsim marker); "
                         "choose another path or empty it", file=path, where=where)
    foreign = _foreign(path, names or set())
    if foreign:
        shown = ", ".join(foreign[:5]) + (", ..." if len(foreign) > 5 else "")
        raise InputError(f"holds files that gaitsim did not write ({shown}); choose another "
                         "path or move them", file=path, where=where)
    if not _writable(path):
        raise InputError("cannot be written: no permission to create files there", file=path,
                         where=where)
    return path


def claim_folder(path: Path, names: Iterable[str], where: str) -> Path:
    """Make path an output folder for ``names``: checked again, emptied of gaitsim's old files,
    and marked before anything else is written, so that a run killed at any moment leaves a
    folder that the next run may replace."""
    check_folder(path, where)
    path.mkdir(parents=True, exist_ok=True)
    for old in listed(path) or ():
        if old.endswith("/"):
            shutil.rmtree(path / old, ignore_errors=True)
        else:
            (path / old).unlink(missing_ok=True)
    mark(path, names)
    return path


def mark(folder: Path, names: Iterable[str]) -> None:
    """Write the marker listing ``names`` (and whatever it listed before)."""
    files = sorted(set(names) | (listed(folder) or set()))
    write_text(folder / MARKER, json.dumps({"format": FORMAT, "files": files}, indent=1) + "\n")


def starts_with(path, lines: list[str]) -> bool:
    """Whether a text file's first lines are ``lines`` (a signature gaitsim writes)."""
    try:
        with open(path, encoding="utf-8") as f:
            return [f.readline().rstrip("\n") for _ in lines] == lines
    except (OSError, UnicodeDecodeError):
        return False


def check_file(path: str | Path, where: str, ours: Callable[[Path], bool], kind: str) -> Path:
    """That an output file may be written at path: absent, or a ``kind`` gaitsim wrote."""
    path = Path(path)
    if path.is_symlink() or (path.exists() and not (path.is_file() and ours(path))):
        raise InputError(f"exists and is not a {kind} that gaitsim wrote; choose another path "
                         "or remove it", file=path, where=where)
    check_parent(path, where)
    return path


def json_format(path: Path, prefix: str) -> bool:
    """Whether path is a JSON document whose "format" starts with prefix."""
    try:
        doc = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, ValueError, RecursionError):
        return False
    return isinstance(doc, dict) and str(doc.get("format", "")).startswith(prefix)
