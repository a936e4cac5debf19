"""The default walk is what it was: a 2 s walk's states against a stored reference, to 1e-9.

The reference (tests/data/walk_2s_reference.npz: time, the 21 coordinates and their rates at
every 10th sample) was written by the code before the library was restructured into layers
(commit 3d510a7 gave the same states to the last bit), so any change of the walk's numbers
shows here; a deliberate change of the physics writes a new reference with its reason in the
commit.
"""

import numpy as np

import gaitsim
from conftest import REPO

REFERENCE = REPO / "tests" / "data" / "walk_2s_reference.npz"


def test_the_default_walk_matches_its_reference(compiled):
    result = gaitsim.Walk().run(2.0)
    states = np.column_stack([result.t, result.q, result.qdot])[::10]
    reference = np.load(REFERENCE)["states"]
    assert states.shape == reference.shape
    np.testing.assert_allclose(states, reference, rtol=0, atol=1e-9)
