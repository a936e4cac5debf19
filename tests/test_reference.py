"""The default walk is what it was: a 2 s walk's states against a stored reference.

The reference (tests/data/walk_2s_reference.npz: time, the 21 coordinates and their rates at
every 10th sample) was written by the code before the library was restructured into layers
(commit 3d510a7 gave the same states to the last bit), so any change of the walk's numbers
shows here; a deliberate change of the physics writes a new reference with its reason in the
commit.  On the machine that wrote it the states agree to 1e-9; on another the CPU's floating-
point kernels round differently, CVODES takes other steps, and the states move within the
integrator's accuracy (measured on an AMD EPYC: 5.4e-5 m or rad, 2.3e-3 m/s or rad/s), so the
bounds are 2e-4 and 1e-2.  A 1 % change of a knee, trunk, lateral-stabiliser gain or of mu
moved the 2 s walk by 0.11-1.7 mm or mrad and 0.016-0.55 m/s or rad/s, beyond them.  Runs on
one machine are equal bit for bit (test_cli).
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
    np.testing.assert_allclose(states[:, 0], reference[:, 0], rtol=0, atol=1e-12)
    np.testing.assert_allclose(states[:, 1:22], reference[:, 1:22], rtol=0, atol=2e-4)
    np.testing.assert_allclose(states[:, 22:], reference[:, 22:], rtol=0, atol=1e-2)
