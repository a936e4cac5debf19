"""The on-disk cache of compiled libraries: its folder, each library's SHA-256 digest written
beside it after the build and checked before every load, a lock per library so that one
process builds it while the others wait, and private copies to load from (so that the cache's
file may be replaced, removed or truncated while a process runs on it)."""

from __future__ import annotations

import fcntl
import hashlib
import os
import stat
import tempfile
from contextlib import contextmanager
from pathlib import Path

from gaitsim.common.errors import InputError


def cache_dir() -> Path:
    """Where compiled libraries live: $GAITSIM_CACHE or, unset or empty, ~/.cache/gaitsim."""
    return Path(os.environ.get("GAITSIM_CACHE") or Path.home() / ".cache" / "gaitsim")


def check_entry(entry: Path) -> None:
    """A cache entry is a regular file or absent: anything else there (a folder, a device) is
    not gaitsim's to replace, and is refused before any compile."""
    try:
        mode = os.lstat(entry).st_mode
    except FileNotFoundError:
        return
    if not stat.S_ISREG(mode):
        raise InputError("is in the place of a compiled model's cache file and is not a "
                         "regular file; move it away", file=entry, where="cache folder")


def cached(lib: Path, build, load):
    """load(lib), building lib first by build(lib) where load finds it absent or damaged
    (None): one process builds while the others wait on the library's lock, then load its
    result.  build must leave the library with its digest (install); RuntimeError when the
    library just built does not load."""
    for entry in (lib, lib.with_suffix(".sha256"), lib.with_suffix(".lock")):
        check_entry(entry)
    with open(lib.with_suffix(".lock"), "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        loaded = load(lib)
        if loaded is None:
            build(lib)
            loaded = load(lib)
        if loaded is None:
            raise RuntimeError(f"the library just built does not match its digest: {lib}")
    return loaded


@contextmanager
def private_copy(lib: Path):
    """A private copy of lib to load from, or None when lib is missing or does not match its
    recorded digest (a damaged library is never loaded: that can crash the process).  The
    copy is removed on leaving: a mapping of it stays, with no file left."""
    try:
        record = lib.with_suffix(".sha256").read_text().strip()
        data = lib.read_bytes()
    except (OSError, UnicodeDecodeError):
        yield None
        return
    if hashlib.sha256(data).hexdigest() != record:
        yield None
        return
    with tempfile.TemporaryDirectory(prefix="gaitsim-load-") as tmp:
        copy = Path(tmp) / lib.name
        copy.write_bytes(data)
        yield copy


def built_into(lib: Path, make) -> None:
    """make(path) writes a library into a temporary folder beside lib; it is then installed."""
    with tempfile.TemporaryDirectory(dir=lib.parent) as tmp:
        out = Path(tmp) / lib.name
        make(out)
        install(out, lib)


def cache_folder() -> Path:
    """The cache folder, made if needed; a path that cannot be one is bad input."""
    folder = cache_dir()
    where = "$GAITSIM_CACHE" if "GAITSIM_CACHE" in os.environ else "cache folder"
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise InputError(f"cannot be made a folder for compiled models ({err.strerror})",
                         file=folder, where=where) from None
    if not os.access(folder, os.W_OK | os.X_OK):
        raise InputError("cannot be written", file=folder, where=where)
    return folder


def digest(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def intact(lib: Path) -> bool:
    """Whether lib exists and matches the digest recorded when it was built."""
    record = lib.with_suffix(".sha256")
    try:
        return lib.is_file() and record.read_text().strip() == digest(lib)
    except (OSError, UnicodeDecodeError):
        return False


def install(built: Path, lib: Path) -> None:
    """Move a built library into the cache, its digest beside it (written last: a library
    without a matching digest is never loaded)."""
    record = built.with_suffix(".sha256")
    record.write_text(digest(built) + "\n")
    lib.unlink(missing_ok=True)  # a process that still maps the old file keeps its copy
    os.replace(built, lib)
    os.replace(record, lib.with_suffix(".sha256"))
