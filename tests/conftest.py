"""Shared fixtures: the walking trials shipped with gaitsim, the default compiled model."""

from __future__ import annotations

from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
TRIALS = REPO / "src" / "gaitsim" / "data" / "trials"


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
