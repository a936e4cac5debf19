"""Errors that the command line turns into a clear message and exit status 2."""

from __future__ import annotations

from pathlib import Path


class InputError(ValueError):
    """Bad user input: names the file and the field, line or column at fault."""

    def __init__(self, message: str, file: str | Path | None = None, where: str | None = None):
        self.file = None if file is None else str(file)
        self.where = where
        self.reason = message
        parts = [p for p in (self.file, where) if p]
        super().__init__(f"{': '.join(parts)}: {message}" if parts else message)
