"""The heelpad foot (body/toes.py, contact.HeelPad, BallPad and ToePad): the paper's rigid foot
whose two heel points, two metatarsal points and toe point follow the paper's law with their own
k, cmax and h; every point of the paper foot keeps the law's own constants."""

import casadi as ca
import numpy as np
import pytest

import gaitsim
from gaitsim.body.skeleton import N_Q
from gaitsim.body.subject import CONTACT_POINTS, N_POINTS, load_subject, with_foot
from gaitsim.cli import main
from gaitsim.contact import BallPad, ContactParameters, HeelPad, ToePad, point_force
from gaitsim.control.stabilisers import Stabilisers
from gaitsim.control.support import SupportingWrench
from gaitsim.dynamics import LAYOUT, Model, ModelParameters, compile_model, pack_parameters
from gaitsim.dynamics.build import cache_key
from gaitsim.simulate import simulate
from gaitsim.walking import tuned_gains
from gaitsim.walking.scenarios import HeldPose, stand
from mujoco_forces import Engine

HEELS = {0, 1, 5, 6}  # heel_medial and heel_lateral of the right foot, then the left's
BALLS = {2, 3, 7, 8}  # first_metatarsal and fifth_metatarsal, the same
TOES = {4, 9}  # the toe point of the right foot, then the left's
PADS = {"heel": HEELS, "ball": BALLS, "toe": TOES}


def _pad(i: int) -> str:
    return next(name for name, points in PADS.items() if i in points)


def _contact(model: Model) -> ca.Function:
    """(x, p) -> the points' positions, velocities and contact forces (3 x 10 each)."""
    t, x, p = model.symbols
    r = model.terms(t, x, p)
    return ca.Function("contact", [x, p], [r["positions"], r["velocities"], r["forces"]])


def _states(n: int) -> np.ndarray:
    """Random poses with the feet in and out of the ground, moving down and sideways."""
    rng = np.random.default_rng(4)
    x = np.zeros((n, 2 * N_Q))
    x[:, :N_Q] = rng.uniform(-0.15, 0.15, (n, N_Q))
    x[:, 2] = rng.uniform(0.90, 0.93, n)
    x[:, N_Q:] = rng.uniform(-0.5, 0.5, (n, N_Q))
    x[:, N_Q + 2] = rng.uniform(-0.6, -0.1, n)  # the trunk, and so the feet, moving down
    return x


def _law(d, v, c: ContactParameters) -> np.ndarray:
    return np.array(point_force(d, v, *c.as_list())).ravel()


def test_each_point_follows_the_law_with_its_pads_constants():
    """Each point's force is the paper's law at its own position and velocity, with k, cmax and
    h times the heel pad's ratios at the heel points, the ball pad's at the metatarsal points
    and the toe pad's at the toe points."""
    params = ModelParameters(heel=HeelPad(k_ratio=0.8, cmax_ratio=0.4, h_ratio=1.7),
                             ball=BallPad(k_ratio=0.9, cmax_ratio=0.3, h_ratio=2.2),
                             toe=ToePad(k_ratio=1.3, cmax_ratio=0.6, h_ratio=2.5))
    c = params.contact
    laws = {"heel": ContactParameters(k=c.k * 0.8, cmax=c.cmax * 0.4, h=c.h * 1.7),
            "ball": ContactParameters(k=c.k * 0.9, cmax=c.cmax * 0.3, h=c.h * 2.2),
            "toe": ContactParameters(k=c.k * 1.3, cmax=c.cmax * 0.6, h=c.h * 2.5)}
    contact = _contact(Model(with_foot(load_subject(), "heelpad")))
    p = pack_parameters(params, HeldPose(np.zeros(N_Q)))
    differs = dict.fromkeys(PADS, 0)
    for x in _states(12):
        pos, vel, forces = (np.array(a) for a in contact(x, p))
        for i in range(N_POINTS):
            want = _law(pos[:, i], vel[:, i], laws[_pad(i)])
            np.testing.assert_allclose(forces[:, i], want, rtol=1e-12, atol=1e-9)
            if forces[2, i] > 0.0:
                differs[_pad(i)] += not np.allclose(forces[:, i], _law(pos[:, i], vel[:, i], c))
    assert min(differs.values()) >= 3  # the pads really act: in the ground, not at the law's


def test_the_pads_are_under_the_points_named_heel_metatarsal_and_toe():
    assert {CONTACT_POINTS[i % 5] for i in HEELS} == {"heel_medial", "heel_lateral"}
    assert {CONTACT_POINTS[i % 5] for i in BALLS} == {"first_metatarsal", "fifth_metatarsal"}
    assert {CONTACT_POINTS[i % 5] for i in TOES} == {"toe"}
    pads = {i: _pad(i) for i in range(N_POINTS)}
    assert Model(with_foot(load_subject(), "heelpad")).pads == pads
    assert Model(load_subject()).pads == pads  # the default foot
    assert Model(with_foot(load_subject(), "paper")).pads == {}


def test_the_paper_foot_does_not_see_the_pads():
    """The paper foot's forces are the law's at every point, whatever p's pads hold."""
    contact = _contact(Model(with_foot(load_subject(), "paper")))
    plain = pack_parameters(ModelParameters(), HeldPose(np.zeros(N_Q)))
    padded = plain.copy()
    padded[LAYOUT.slices()["heel"]] = (0.3, 0.1, 4.0)
    padded[LAYOUT.slices()["ball"]] = (0.6, 0.3, 3.0)
    padded[LAYOUT.slices()["toe"]] = (2.0, 0.2, 0.5)
    for x in _states(6):
        a, b = (np.array(contact(x, p)[2]) for p in (plain, padded))
        assert np.array_equal(a, b)


@pytest.fixture(scope="module")
def heelpad():
    """The average male with the heelpad foot, compiled."""
    return compile_model(Model(with_foot(load_subject(), "heelpad")))


def test_the_newton_jacobian_has_the_pads_damping(heelpad):
    """Standing at rest on the ground, with nothing but the normal contact forces and the
    driving torques depending on the velocities (support, stabilisers and friction off: the
    friction's eps makes its slope at rest differ from a difference quotient's), the Newton
    Jacobian's velocity block is the exact one: central differences of f agree to 1e-6, the
    pads' damping included (every point's penetration lies inside its pad's ramp)."""
    params = ModelParameters(contact=ContactParameters(mu=0.0), support=SupportingWrench.off(),
                             stabilisers=Stabilisers.off())
    x, params, pattern = stand(heelpad.model.subject, params)
    p = pack_parameters(params, pattern, 0.0)
    j = np.array(heelpad.jacobian()(0.0, x, [], p, [], np.zeros(2 * N_Q), [], [], [])[1])
    f = lambda xx: np.array(heelpad.dae(0.0, xx, [], p, [])[0]).ravel()
    h = 1e-7
    fd = np.column_stack([(f(x + h * e) - f(x - h * e)) / (2 * h) for e in np.eye(2 * N_Q)[N_Q:]])
    block = j[N_Q:, N_Q:]
    assert np.linalg.norm(block - fd[N_Q:]) < 1e-6 * np.linalg.norm(fd[N_Q:])
    depth = -heelpad.evaluate_outputs(np.zeros(1), x[None], p)["positions"][0, :, 2]
    for points, pad in ((HEELS, params.heel), (BALLS, params.ball), (TOES, params.toe)):
        inside = depth[sorted(points)]
        assert np.all((0.0 < inside) & (inside < pad.h_ratio * params.contact.h))


def _drop(compiled, params=None):
    """Standing, dropped from 2 cm, the paper's support on: 0.6 s."""
    x0, params, pattern = stand(compiled.model.subject, params)
    x0[2] += 0.02
    result = simulate(compiled, x0, params, pattern, 0.6, progress=False)
    assert result.complete, result.message
    return result


def test_a_drop_onto_the_pad_settles_and_mujoco_agrees_on_the_accelerations(heelpad):
    """Through the impact and the settling MuJoCo's accelerations under the same applied
    forces agree with ours (1e-8 of the acceleration scale).  The softer heel takes the
    impact's peak off the heel points (against the paper foot's drop), and at rest the feet
    carry the weight, each point on its own spring: k times its pad's k_ratio, so the heels
    stand deeper than the paper's."""
    result = _drop(heelpad)
    engine = Engine(heelpad.model.subject, heelpad.model.coordinates, heelpad.model.marker_names)
    impact = int(np.argmax(result.point_forces[:, :, 2].sum(axis=1) > 0.0))
    for i in [impact, impact + 2, impact + 10, impact + 50, len(result.t) - 1]:
        ours = result.qddot[i]
        theirs = engine.accelerations(result, i)
        np.testing.assert_allclose(theirs, ours, rtol=0, atol=1e-8 * max(1.0, np.abs(ours).max()))
    paper = _drop(compile_model(Model(with_foot(load_subject(), "paper"))))
    heels = sorted(HEELS)
    peak = [r.point_forces[:, heels, 2].max() for r in (result, paper)]
    assert peak[0] < 0.9 * peak[1]
    weight = heelpad.model.subject.segment_mass * 9.81
    last = result.t > 0.5
    vertical = result.grf[last, :, 2].sum(axis=1) + result.supporting_wrench[last, 2]
    assert np.max(np.abs(vertical / weight - 1.0)) < 1e-2
    depth = [-r.point_positions[-1, :, 2] for r in (result, paper)]
    params = ModelParameters()
    ratio = np.array([getattr(params, _pad(i)).k_ratio for i in range(N_POINTS)])
    down = depth[0] > 1e-3
    assert down[heels].all()
    np.testing.assert_allclose(result.point_forces[-1, down, 2],
                               params.contact.k * ratio[down] * depth[0][down], rtol=1e-3)
    assert np.all(depth[0][heels] > depth[1][heels])


def test_each_foot_model_compiles_to_its_own_library():
    """The heelpad foot has the paper foot's bodies (the same model text) but other code."""
    keys = {foot: cache_key(Model(with_foot(load_subject(), foot)))
            for foot in ("paper", "toes", "heelpad")}
    assert len(set(keys.values())) == 3


@pytest.mark.parametrize("field, value", [("cmax_ratio", -0.1), ("h_ratio", 0.0),
                                          ("k_ratio", 50.0)])
@pytest.mark.parametrize("pad, name", [(HeelPad, "heel"), (BallPad, "ball"), (ToePad, "toe")])
def test_out_of_bounds_ratios_are_named(pad, name, field, value):
    with pytest.raises(gaitsim.InputError, match=f"{name}.{field}"):
        pad(**{field: value})


def test_the_heelpad_foot_walks_with_its_own_gains(tmp_path, capsys):
    pad, paper = tuned_gains("heelpad"), tuned_gains("paper")
    assert tuned_gains() == pad  # the default foot
    assert pad != paper
    assert gaitsim.Walk(foot="heelpad").params.support.components["z"].psi == pad["psi_z"]
    assert main(["walk", "--foot", "heelpad", "--duration", "0.2", "--out",
                 str(tmp_path / "w"), "--quiet"]) == 0
    assert (tmp_path / "w").is_dir()
