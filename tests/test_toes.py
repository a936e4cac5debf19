"""The toes foot (body/toes.py): the foot cut at the MTP joint, its passive spring-damper, energy
conservation in flight, a drop onto the ground with MuJoCo agreeing on the accelerations, and
its pattern fitted to the ground (walking/stance.py)."""

import casadi as ca
import mujoco
import numpy as np
import pytest

from gaitsim.body.biomod import biomod_text
from gaitsim.cli import main
from gaitsim.body.skeleton import MTP_NAMES, N_Q, coordinates
from gaitsim.body.subject import load_subject, with_foot
from gaitsim.body.toes import foot_parts
from gaitsim.control.driving import DrivingTorques
from gaitsim.control.stabilisers import Stabilisers
from gaitsim.control.support import SupportingWrench
from gaitsim.control.toes import MtpJoint, mtp_torque
from gaitsim.dynamics import Model, ModelParameters, compile_model, pack_parameters
from gaitsim.simulate import IntegratorSettings, simulate
from gaitsim.walk import Walk
from gaitsim.walking.scenarios import HeldPose, stand
from gaitsim.walking.stance import handover, needed_depth
from mujoco_forces import Engine

N_TOES = N_Q + 2


@pytest.fixture(scope="module")
def toes():
    """The average male with toes, compiled."""
    return compile_model(Model(with_foot(load_subject(), "toes")))


def test_the_toes_are_the_foot_frustum_ahead_of_the_metatarsal_heads():
    subject = load_subject()
    parts = foot_parts(subject)
    whole = subject.segments["foot"].mass_properties()
    assert parts.mtp == (0.12, 0.0, -0.072)  # mean x of the metatarsal points, on the sole
    assert parts.rear.mass + parts.toes.mass == pytest.approx(whole.mass, rel=1e-14)
    com = (parts.rear.mass * (-subject.heel_to_ankle + parts.rear.com)
           + parts.toes.mass * (parts.toes_start + parts.toes.com)) / whole.mass
    assert com == pytest.approx(-subject.heel_to_ankle + whole.com, abs=1e-15)
    d1, d2 = 0.072 + (0.06 - 0.072) * 0.17 / 0.25, 0.06  # m: the cut 0.17 m from the heel
    assert parts.cut_diameter == pytest.approx(d1, abs=1e-15)
    cone = 1300.0 * np.pi * 0.08 * (d1 * d1 + d1 * d2 + d2 * d2) / 12.0  # frustum volume
    assert parts.toes.mass == pytest.approx(cone, rel=1e-12)
    toes_text = biomod_text(with_foot(subject, "toes"))
    assert "segment toes_r" in toes_text and "segment mtp_l" in toes_text
    assert "toes" not in biomod_text(subject)


def test_mtp_torque_by_hand():
    """M = -stiffness angle - damping rate, at the published defaults."""
    d = MtpJoint()
    assert (d.stiffness, d.damping) == (25.0, 0.03)
    assert mtp_torque(0.2, -1.5, d.stiffness, d.damping) == pytest.approx(-5.0 + 0.045,
                                                                           abs=1e-15)
    assert mtp_torque(-0.1, 0.0, 40.0, 1.0) == pytest.approx(4.0, abs=1e-15)


def test_the_compiled_model_applies_the_mtp_torque_to_the_toes_alone(toes):
    """In flight with everything else off, the accelerations equal biorbd's forward dynamics
    under tau = (0, ..., 0, -k angle_r - d rate_r, -k angle_l - d rate_l) by hand."""
    mtp = MtpJoint(stiffness=40.0, damping=0.7)
    params = ModelParameters(driving=DrivingTorques(on=False), support=SupportingWrench.off(),
                             stabilisers=Stabilisers.off(), contact_on=False, mtp=mtp)
    p = pack_parameters(params, HeldPose(np.zeros(N_Q)))
    rng = np.random.default_rng(3)
    biorbd = toes.model.biorbd
    for _ in range(5):
        q, qdot = rng.uniform(-0.5, 0.5, N_TOES), rng.uniform(-2.0, 2.0, N_TOES)
        q[2] = 1.5
        x = np.concatenate([q, qdot])
        qddot = np.array(toes.dae(0.0, x, [], p, [])[0]).ravel()[N_TOES:]
        tau = np.zeros(N_TOES)
        tau[N_Q:] = [-40.0 * q[i] - 0.7 * qdot[i] for i in (N_Q, N_Q + 1)]
        expected = np.array(ca.Function("fd", [], [biorbd.ForwardDynamics(
            q, qdot, tau).to_mx()])()["o0"]).ravel()
        np.testing.assert_allclose(qddot, expected, rtol=0, atol=1e-9 * np.abs(expected).max())


def test_free_flight_conserves_energy_with_the_mtp_spring(toes):
    """No contact, no damping, no actuation: kinetic + gravity + the MTP springs' 0.5 k angle^2
    stays constant while the toes swing."""
    mtp = MtpJoint(stiffness=25.0, damping=0.0)
    params = ModelParameters(driving=DrivingTorques(on=False), support=SupportingWrench.off(),
                             stabilisers=Stabilisers.off(), contact_on=False, mtp=mtp)
    rng = np.random.default_rng(5)
    x0 = np.zeros(2 * N_TOES)
    x0[:N_TOES] = rng.uniform(-0.3, 0.3, N_TOES)
    x0[2] = 1.5
    x0[N_TOES:] = rng.uniform(-2.0, 2.0, N_TOES)
    x0[N_Q:N_TOES] = [0.4, -0.3]  # toes bent, to swing on their springs
    settings = IntegratorSettings(rtol=1e-12, atol=1e-12, max_step=0.005, sample_rate=200.0)
    result = simulate(toes, x0, params, HeldPose(np.zeros(N_Q)), 1.0, settings, progress=False)
    assert result.complete, result.message
    energy = toes.model.energy_function()
    spring = 0.5 * mtp.stiffness * (result.q[:, N_Q:] ** 2).sum(axis=1)
    total = np.array([float(sum(energy(q, v)[:2])) for q, v in zip(result.q, result.qdot)])
    total += spring
    assert np.ptp(spring) > 1.0  # J: the springs really work
    assert np.max(np.abs(total - total[0])) / abs(total[0]) < 1e-7


def test_a_drop_onto_the_toes_settles_and_mujoco_agrees_on_the_accelerations(toes):
    """Standing pose dropped from 2 cm, the paper's support on: through the impact and the
    settling, MuJoCo's accelerations under the same applied forces agree with ours (1e-8 of
    the acceleration scale); at the end the feet carry the weight and the toes rest."""
    subject = toes.model.subject
    x0, params, pattern = stand(subject)
    assert len(x0) == 2 * N_TOES and toes.model.coordinates == coordinates("toes")
    x0[2] += 0.02
    result = simulate(toes, x0, params, pattern, 1.0, progress=False)
    assert result.complete, result.message
    assert result.coordinates[N_Q:] == MTP_NAMES
    engine = Engine(subject, toes.model.coordinates, toes.model.marker_names)
    impact = int(np.argmax(result.point_forces[:, :, 2].sum(axis=1) > 0.0))
    for i in [impact, impact + 2, impact + 10, impact + 50, len(result.t) - 1]:
        ours = result.qddot[i]
        theirs = engine.accelerations(result, i, params.mtp)
        np.testing.assert_allclose(theirs, ours, rtol=0, atol=1e-8 * max(1.0, np.abs(ours).max()))
    weight = subject.segment_mass * 9.81
    last = result.t > 0.8
    vertical = result.grf[last, :, 2].sum(axis=1) + result.supporting_wrench[last, 2]
    assert np.max(np.abs(vertical / weight - 1.0)) < 1e-2
    assert np.all(result.grf[last, :, 2] > 0.3 * weight)
    assert np.max(np.abs(result.q[last, N_Q:])) < np.radians(5.0)
    assert np.max(np.abs(result.qdot[-1, N_Q:])) < 0.05


def test_needed_depth_by_hand():
    """sum_i k max(0, D - r_i) = F: on one point D = F/k; on two level points F/(2k); with a
    point 1 cm up that the first reaches only beyond 1 cm, it joins in."""
    k = 1.5e4
    assert needed_depth(np.array([0.0, 0.05]), 150.0, k) == pytest.approx(0.01, abs=1e-15)
    assert needed_depth(np.array([0.0, 0.0]), 300.0, k) == pytest.approx(0.01, abs=1e-15)
    depth = needed_depth(np.array([0.01, 0.0]), 450.0, k)  # one point alone: 3 cm > 1 cm
    assert depth == pytest.approx((450.0 / k + 0.01) / 2, abs=1e-15)
    assert k * (depth + depth - 0.01) == pytest.approx(450.0, rel=1e-12)
    assert needed_depth(np.array([0.0, 0.02]), 0.0, k) == 0.0


def test_the_hand_over_is_smooth_and_complete():
    u = np.linspace(0.0, 1.0, 11)
    share = handover(u)
    assert share[0] == 0.0 and share[-1] == 1.0 and share[5] == pytest.approx(0.5, abs=1e-15)
    assert np.all(np.diff(share) > 0)
    assert handover(np.array([-0.5, 1.5])).tolist() == [0.0, 1.0]


def test_the_toes_pattern_shares_the_weight_in_double_support():
    """On the toes foot the fit brings the trailing foot to where the hand-over needs it: the
    measured RMS misfit falls from about 2 cm to under 3 mm; the paper foot is not touched."""
    walk = Walk(foot="toes")
    stance = walk.pattern.provenance["stance"]
    assert stance["misfit_rms_before_mm"] > 10.0
    assert stance["misfit_rms_after_mm"] < 3.0
    assert 0.0 < stance["correction_max_deg"] <= 10.0
    assert "stance" not in Walk(foot="paper").pattern.provenance


def test_the_foot_is_chosen_on_the_command_line(tmp_path, capsys):
    biomod = tmp_path / "toes.bioMod"
    assert main(["model", "--foot", "toes", "--biomod", str(biomod)]) == 0
    assert "segment toes_r" in biomod.read_text() and "72.09" in capsys.readouterr().out
    with pytest.raises(SystemExit) as exit_:
        main(["model", "--foot", "flat"])
    assert exit_.value.code == 2
    assert "invalid choice: 'flat'" in capsys.readouterr().err


def test_the_mjcf_export_is_a_user_feature(tmp_path, capsys):
    """`gaitsim model --mjcf` writes a model MuJoCo loads, with the subject's mass and, with
    toes, the MTP hinges; a file gaitsim did not write is not overwritten."""
    path = tmp_path / "toes.xml"
    assert main(["model", "--foot", "toes", "--mjcf", str(path)]) == 0
    mj = mujoco.MjModel.from_xml_path(str(path))
    assert float(np.sum(mj.body_mass)) == pytest.approx(load_subject().segment_mass, rel=1e-14)
    assert {mj.joint(n).name for n in MTP_NAMES} == set(MTP_NAMES) and mj.nq == N_TOES
    assert main(["model", "--mjcf", str(path)]) == 0  # ours: replaced
    mine = tmp_path / "mine.xml"
    mine.write_text("<mujoco/>\n")
    assert main(["model", "--mjcf", str(mine)]) == 2
    assert mine.read_text() == "<mujoco/>\n" and "--mjcf" in capsys.readouterr().err


def test_the_toes_foot_walks_with_its_own_tuned_gains():
    from gaitsim.walking import tuned_gains
    toes, paper = tuned_gains("toes"), tuned_gains()
    assert toes != paper
    assert Walk(foot="toes").params.support.components["z"].psi == toes["psi_z"]
    assert Walk().params.support.components["z"].psi == paper["psi_z"]
