"""The heelpad foot's sole patches (contact.SolePatches): the paper's friction law turned about
the vertical, by hand, in the model, in its Newton Jacobian and against MuJoCo."""

import math

import mujoco
import numpy as np
import pytest

from gaitsim.body.skeleton import N_Q, index
from gaitsim.body.subject import load_subject, with_foot
from gaitsim.common.errors import InputError
from gaitsim.contact import ContactParameters, SolePatches, spin_moment
from gaitsim.control.stabilisers import Stabilisers
from gaitsim.control.support import SupportingWrench
from gaitsim.export.mujoco import mjcf_text
from gaitsim.dynamics import LAYOUT, Model, ModelParameters, compile_model, pack_parameters
from gaitsim.simulate import simulate
from gaitsim.walking.scenarios import stand
from mujoco_forces import Engine

YAW = index("lower_trunk_yaw")


def test_the_moment_by_hand():
    """Mz = -mu (2/pi) arctan(omega r / lambda) r Fz at the paper's mu and lambda."""
    c = ContactParameters()
    cases = [(0.01, 800.0, 0.025, -0.45 * 2 / math.pi * math.atan(0.5) * 0.025 * 800.0),
             (-2.0, 500.0, 0.02, 0.45 * 2 / math.pi * math.atan(80.0) * 0.02 * 500.0),
             (3.0, 0.0, 0.025, 0.0), (3.0, 700.0, 0.0, 0.0)]
    for omega, fz, r, want in cases:
        got = float(spin_moment(omega, fz, r, c.mu, c.lambda_))
        assert got == pytest.approx(want, rel=1e-14, abs=1e-14)
    assert float(spin_moment(0.01, 800.0, 0.025, c.mu, c.lambda_)) == pytest.approx(-2.6565,
                                                                                   abs=1e-4)
    # far from rest it is Coulomb's: mu Fz r against the turning
    assert float(spin_moment(50.0, 800.0, 0.025, c.mu, c.lambda_)) == pytest.approx(
        -0.45 * 800.0 * 0.025, rel=3e-4)


def test_the_patches_only_take_energy():
    """The moment always opposes the turning: its power omega Mz is never positive."""
    rng = np.random.default_rng(5)
    c = ContactParameters()
    omega, fz = rng.uniform(-5, 5, 200), rng.uniform(0, 2000, 200)
    power = omega * np.array([float(spin_moment(w, f, 0.025, c.mu, c.lambda_))
                              for w, f in zip(omega, fz)])
    assert np.all(power <= 0.0) and power.min() < -1.0


def test_radius_is_a_bounded_parameter():
    assert SolePatches().radius == 0.04
    with pytest.raises(InputError, match="patch.radius"):
        SolePatches(radius=-0.01)


@pytest.fixture(scope="module")
def heelpad():
    return compile_model(Model(with_foot(load_subject(), "heelpad")))


def _turning_drop(compiled, radius):
    """Standing, dropped from 2 cm while the whole body turns at 1 rad/s about the vertical,
    the paper's support on but for yaw, which the ground alone stops: 0.4 s."""
    x0, params, pattern = stand(compiled.model.subject)
    x0[2] += 0.02
    x0[N_Q + YAW] = 1.0
    support = SupportingWrench.paper().from_outside(("x", "y", "z", "pitch", "roll"))
    params = ModelParameters(support=support, stabilisers=params.stabilisers,
                             driving=params.driving, patch=SolePatches(radius=radius))
    result = simulate(compiled, x0, params, pattern, 0.4, progress=False)
    assert result.complete, result.message
    return result


def test_a_turning_drop_mujoco_agrees_and_the_moments_follow_the_law(heelpad):
    """Feet landing while turning: MuJoCo's accelerations under the forces and patch moments
    we applied agree with ours (1e-8 of their scale), and the patches' moments are what the
    law gives at each foot's turning rate and vertical force, against the turning."""
    result = _turning_drop(heelpad, 0.025)
    engine = Engine(heelpad.model.subject, heelpad.model.coordinates, heelpad.model.marker_names)
    impact = int(np.argmax(result.point_forces[:, :, 2].sum(axis=1) > 0.0))
    spinning = np.abs(result.spin_moments).sum(axis=1)
    assert spinning.max() > 2.0  # N m: the patches work in this drop
    busiest = int(np.argmax(spinning))
    for i in [impact + 2, impact + 10, busiest, len(result.t) - 1]:
        ours = result.qddot[i]
        theirs = engine.accelerations(result, i)
        np.testing.assert_allclose(theirs, ours, rtol=0, atol=1e-8 * max(1.0, np.abs(ours).max()))
    c = ContactParameters()
    turning = _turning(heelpad, result)
    law = -c.mu * 2 / np.pi * np.arctan(turning * 0.025 / c.lambda_) * 0.025 * result.grf[..., 2]
    np.testing.assert_allclose(result.spin_moments, law, rtol=0, atol=1e-9)
    points_only = _turning_drop(heelpad, 0.0)
    assert np.abs(points_only.spin_moments).max() == 0.0
    assert np.all(turning * result.spin_moments <= 0.0)  # they only take energy


def _turning(compiled, result) -> np.ndarray:
    """Each foot's rate of turning about the vertical (n, 2) [rad/s]."""
    rows = compiled.model.turning_rows_function
    return np.array([[float(row @ qd) for row in rows(q, qd)]
                     for q, qd in zip(result.q, result.qdot)])


def test_the_newton_jacobian_has_the_patches_slope(heelpad):
    """The patches' part of the Newton Jacobian (radius 0.025 against 0) equals the part of
    central differences of f, standing at rest where the patches are stiffest."""
    x, params, pattern = stand(heelpad.model.subject)
    h = 1e-7
    parts = []
    for radius in (0.025, 0.0):
        p = pack_parameters(ModelParameters(support=params.support, driving=params.driving,
                                            stabilisers=Stabilisers.off(),
                                            patch=SolePatches(radius=radius)), pattern, 0.0)
        j = np.array(heelpad.jacobian()(0.0, x, [], p, [], np.zeros(2 * N_Q), [], [], [])[1])
        f = lambda xx: np.array(heelpad.dae(0.0, xx, [], p, [])[0]).ravel()  # noqa: E731
        fd = np.column_stack([(f(x + h * e) - f(x - h * e)) / (2 * h) for e in np.eye(2 * N_Q)])
        parts.append((j[N_Q:], fd[N_Q:]))
    newton, exact = parts[0][0] - parts[1][0], parts[0][1] - parts[1][1]
    assert np.linalg.norm(exact) > 10.0  # the patches are stiff here
    assert np.linalg.norm(newton - exact) < 1e-3 * np.linalg.norm(exact)


@pytest.mark.parametrize("foot", ["paper", "toes"])
def test_the_other_feet_do_not_see_the_patches(foot):
    """The paper and toes feet's right-hand side is the same whatever p's patch holds."""
    compiled = compile_model(Model(with_foot(load_subject(), foot)))
    x, params, pattern = stand(compiled.model.subject)
    x = x.copy()
    x[compiled.model.n_q + YAW] = 1.0
    plain = pack_parameters(params, pattern, 0.0)
    patched = plain.copy()
    patched[LAYOUT.slices()["patch"]] = 0.1
    a, b = (np.array(compiled.dae(0.0, x, [], p, [])[0]) for p in (plain, patched))
    assert np.array_equal(a, b)
    assert not Model(with_foot(load_subject(), foot)).patched


def test_the_mjcf_export_gives_the_heelpad_spheres_torsional_friction():
    """MuJoCo's contact (condim 4) turns the spheres' friction about the normal with the
    coefficient mu r; the paper foot's spheres have sliding friction only (condim 3)."""
    for foot, condim in (("heelpad", 4), ("paper", 3)):
        mj = mujoco.MjModel.from_xml_string(mjcf_text(with_foot(load_subject(), foot),
                                                      contact=True))
        spheres = [i for i in range(mj.ngeom) if mj.geom(i).name.endswith("_sphere")]
        assert len(spheres) == 10
        assert set(mj.geom_condim[spheres]) == {condim}
        if foot == "heelpad":
            np.testing.assert_allclose(mj.geom_friction[spheres, 1],
                                       0.45 * SolePatches().radius)
