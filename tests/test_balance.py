"""The pattern's balance: the whole-body momentum law against simulated contact forces, and
the sway correction that puts the needed centre of pressure under the stance foot."""

import numpy as np
import pytest

from gaitsim.walking.balance import balance_sway, momentum_function, required_cop_y
from gaitsim.common.physics import GRAVITY
from gaitsim.body.skeleton import index
from gaitsim.control.stabilisers import Stabilisers
from gaitsim.control.support import SupportingWrench
from gaitsim.patterns import default_pattern
from gaitsim.patterns.symmetry import half_stride_later
from gaitsim.dynamics import ModelParameters
import gaitsim
from gaitsim.walking import fit_to_subject


@pytest.fixture(scope="module")
def ground_only(compiled):
    """0.4 s of a walk start with every support off: the ground is the only external force."""
    off = ModelParameters(support=SupportingWrench.off(), stabilisers=Stabilisers.off())
    walk = gaitsim.Walk(params=off, balance=False, fall=None)
    return walk.run(0.4)


def test_momentum_law_matches_the_contact_forces(compiled, ground_only):
    """m (a_c + g) = sum F_i and dH_c/dt = sum (p_i - c) x F_i + Mz at every sample, Mz the
    feet's sole-patch moments about the vertical (the heelpad foot's, contact.SolePatches),
    which do act here."""
    r = ground_only
    mass = compiled.model.subject.segment_mass
    com, acc, h_rate, points = (np.array(v) for v in momentum_function(compiled.model).map(
        len(r.t))(r.q.T, r.qdot.T, r.qddot.T))
    forces = r.point_forces.sum(axis=1).T
    assert np.abs(mass * (acc + [[0.0], [0.0], [GRAVITY]]) - forces).max() < 1e-6 * mass * GRAVITY
    arms = r.point_positions - com.T[:, None, :]
    moments = np.cross(arms, r.point_forces).sum(axis=1).T
    moments[2] += r.spin_moments.sum(axis=1)
    assert np.abs(r.spin_moments).max() > 1.0  # N m
    assert np.abs(h_rate - moments).max() < 1e-6 * mass * GRAVITY
    assert np.allclose(points.reshape(3, len(r.t), -1).transpose(1, 2, 0), r.point_positions,
                       atol=1e-12)


def test_needed_cop_is_the_contact_cop(compiled, ground_only):
    """In single support the needed COP is the stance foot's own (Result.cop: the point of the
    ground plane about which its contact forces have no horizontal moment)."""
    r = ground_only
    com, acc, h_rate, _ = (np.array(v) for v in momentum_function(compiled.model).map(
        len(r.t))(r.q.T, r.qdot.T, r.qddot.T))
    needed = required_cop_y(com, acc, h_rate, compiled.model.subject.segment_mass)
    fz = r.grf[:, :, 2]
    checked = 0
    for foot, other in ((0, 1), (1, 0)):
        alone = (fz[:, foot] > 100.0) & (fz[:, other] == 0.0)
        checked += alone.sum()
        assert np.abs(needed[alone] - r.cop[alone, foot, 1]).max() < 1e-7
    assert checked > 100


@pytest.fixture(scope="module")
def balanced(compiled):
    model = compiled.model
    fitted = fit_to_subject(default_pattern(), model, 1.5e4, balance=False)
    return fitted, *balance_sway(fitted, model)


def test_balance_centres_the_needed_cop(balanced):
    _, _, report = balanced
    assert report.misfit_rms_before > 0.1       # the measured motion on this body: 0.14 m
    assert report.misfit_rms_after < 0.01       # on the foot's midline within 1 cm
    assert report.misfit_max_after < 0.03       # never past the foot's edge (about 3 cm)
    assert max(report.sway_added.values()) < 0.03       # m: a sway change, not a new gait


def test_balance_keeps_the_symmetry(balanced):
    before, after, _ = balanced
    c = after.coefficients
    n = after.harmonics
    assert np.allclose(c[index("hip_adduction_l")], half_stride_later(c[index("hip_adduction_r")]))
    sway = c[index("lower_trunk_ty")]
    even = [1 + h for h in range(2, n + 1, 2)] + [1 + n + h for h in range(2, n + 1, 2)]
    assert np.all(sway[even] == 0.0) and sway[0] == 0.0
    changed = {index(name) for name in ("lower_trunk_ty", "hip_adduction_r", "hip_adduction_l")}
    others = [i for i in range(c.shape[0]) if i not in changed]
    assert np.array_equal(c[others], before.coefficients[others])


def test_balance_keeps_the_footprints(compiled, balanced):
    """The trunk sways over the same footprints: the contact points move by millimetres."""
    before, after, _ = balanced
    t = np.linspace(0.0, before.period, 50, endpoint=False)
    points = momentum_function(compiled.model).map(len(t))
    where = [np.array(points(p.value(t).T, 0 * p.value(t).T, 0 * p.value(t).T)[3])
             for p in (before, after)]
    assert np.abs(where[1] - where[0]).max() < 0.006
