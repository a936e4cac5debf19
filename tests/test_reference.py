"""The default walks are what they were: a 2 s walk's states against a stored reference, per
foot.

The references (tests/data: time, the 21 coordinates and their rates at every 10th sample)
were written for the paper foot by the code before the library was restructured into layers
(commit 3d510a7 gave the same states to the last bit), and for the heelpad foot when its pads,
yaw gain and sole patches were last chosen (on an AMD EPYC), so any change of a walk's numbers
shows here; a deliberate change of the physics writes a new reference with its reason in the
commit.  On the machine that wrote a reference the states agree to 1e-9; on another the CPU's
floating-point kernels round differently, CVODES takes other steps, and the states move within the
integrator's accuracy (measured on an AMD EPYC: 5.4e-5 m or rad, 2.3e-3 m/s or rad/s), so the
bounds are 2e-4 and 1e-2.  A 1 % change of a knee, trunk, lateral-stabiliser gain or of mu
moved the 2 s walk by 0.11-1.7 mm or mrad and 0.016-0.55 m/s or rad/s, beyond them.  Runs on
one machine are equal bit for bit (test_cli).
"""

import numpy as np
import pytest

import gaitsim
from conftest import REPO
from gaitsim.dynamics import pack_parameters

REFERENCES = {"paper": REPO / "tests" / "data" / "walk_2s_reference.npz",
              "heelpad": REPO / "tests" / "data" / "walk_2s_reference_heelpad.npz"}
FEET = pytest.mark.parametrize("foot", sorted(REFERENCES))


@FEET
def test_the_default_walk_matches_its_reference(foot):
    result = gaitsim.Walk(foot=foot).run(2.0)
    states = np.column_stack([result.t, result.q, result.qdot])[::10]
    reference = np.load(REFERENCES[foot])["states"]
    assert states.shape == reference.shape
    np.testing.assert_allclose(states[:, 0], reference[:, 0], rtol=0, atol=1e-12)
    np.testing.assert_allclose(states[:, 1:22], reference[:, 1:22], rtol=0, atol=2e-4)
    np.testing.assert_allclose(states[:, 22:], reference[:, 22:], rtol=0, atol=1e-2)


@FEET
def test_the_default_walk_s_ground_forces_match_the_reference_s(foot):
    """The vertical ground reaction forces of the reference's states (the output function at
    them) against today's walk: within 0.1 % of their peak (issue 15's bound for the speed
    work; measured 0.012 % on another machine than the reference's).  1 % changes of k, mu,
    the knee's kappa and delta_y move them 1.4, 2.1, 0.35 and 0.14 %; of the trunk's nu,
    0.063 % (the states' test above sees that one)."""
    walk = gaitsim.Walk(foot=foot)
    result = walk.run(2.0)
    reference = np.load(REFERENCES[foot])["states"]
    forces = walk.compiled.evaluate_outputs(reference[:, 0], reference[:, 1:],
                                            pack_parameters(walk.params, walk.pattern, 0.0))
    feet = lambda fz: np.stack([fz[:, :5].sum(axis=1), fz[:, 5:].sum(axis=1)], axis=1)
    expected = feet(forces["forces"][:, :, 2])
    now = feet(result.point_forces[::10, :, 2])
    assert np.max(expected) > 500.0  # the walk stands on its feet
    assert np.max(np.abs(now - expected)) < 1e-3 * np.max(np.abs(expected))
