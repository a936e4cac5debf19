"""Shared fixtures: the walking trials shipped with gaitsim, the default compiled model, and the
benchmarks' modules."""

from __future__ import annotations

import importlib
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
TRIALS = REPO / "src" / "gaitsim" / "data" / "trials"
BENCHMARKS = REPO / "benchmarks"


def benchmark(name: str):
    """The module benchmarks/NAME.py (the benchmarks import each other by name, so their folder
    goes on the path)."""
    if str(BENCHMARKS) not in sys.path:
        sys.path.insert(0, str(BENCHMARKS))
    return importlib.import_module(name)


@pytest.fixture(scope="session")
def trials() -> Path:
    """The real walking trials shipped inside the package (data/trials/README.md)."""
    return TRIALS


@pytest.fixture(scope="session")
def compiled():
    """The default subject's compiled model (built once, then loaded from the cache)."""
    from gaitsim.body.subject import load_subject
    from gaitsim.dynamics import Model, compile_model

    return compile_model(Model(load_subject()))
