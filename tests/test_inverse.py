"""Inverse dynamics (analysis/inverse.py, trial_inverse.py, moment_comparison.py) and
`gaitsim inverse`: known answers from simulations, a standing body by hand, the measured
subject01 trial against the literature, and bad input."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from gaitsim import Walk
from gaitsim.analysis.inverse import ANCHORS, InverseDynamics, from_result, from_wrenches
from gaitsim.analysis.moment_comparison import cycle_mean, residual_rms
from gaitsim.analysis.trial_inverse import measured_inverse
from gaitsim.body.skeleton import REVOLUTE_NAMES
from gaitsim.body.subject import load_subject
from gaitsim.cli import main
from gaitsim.common.physics import GRAVITY
from gaitsim.control.support import COMPONENTS
from gaitsim.control.toes import mtp_torque
from gaitsim.dynamics import Model

KNOWN_ANSWER = 1e-6  # of the torques' peak


@pytest.mark.parametrize("kwargs", [{}, {"support": COMPONENTS}, {"foot": "toes"}],
                         ids=["default", "supported", "toes"])
def test_moments_of_a_simulation_give_back_its_torques(kwargs):
    walk = Walk(**kwargs)
    result = walk.run(1.0)
    moments = from_result(result, walk.model)
    joints = result.driving_torques + result.virtual_torques
    mtp = mtp_torque(result.q[:, 21:], result.qdot[:, 21:], walk.params.mtp.stiffness,
                     walk.params.mtp.damping)
    peak = max(np.abs(joints).max(), np.abs(result.supporting_wrench).max())
    assert np.abs(moments.root - result.supporting_wrench).max() < KNOWN_ANSWER * peak
    assert np.abs(moments.joints - joints).max() < KNOWN_ANSWER * peak
    assert moments.mtp.shape == mtp.shape
    assert np.abs(moments.mtp - mtp).max(initial=0.0) < KNOWN_ANSWER * peak
    if "support" in kwargs:  # the root terms were not zero to begin with
        assert np.abs(result.supporting_wrench[:, 2]).max() > 10.0


@pytest.fixture(scope="module")
def standing():
    """The average male's model, its inverse dynamics and an upright pose."""
    model = Model(load_subject())
    q = np.zeros(model.n_q)
    q[3:6] = [0.1, 0.05, -0.03]  # a turned, tilted trunk: the root's angles matter
    q[[7, 10, 12]] = [0.2, 0.3, -0.1]  # some hip, knee, ankle flexion on the right
    return model, InverseDynamics(model), q


def test_a_body_at_rest_on_plates_under_its_centre_of_mass_has_no_residual(standing):
    """Statics by hand: qdot = qddot = 0 and each foot carrying half the weight, straight up,
    at points either side of the centre of mass: the root's six forces vanish."""
    model, inverse, q = standing
    qs = ca.MX.sym("q", model.n_q)
    com = np.asarray(ca.Function("com", [qs], [model.biorbd.CoM(qs).to_mx()])(q)).ravel()
    weight = model.subject.segment_mass * GRAVITY
    force = np.array([[[0, 0, weight / 2]] * 2])
    cop = np.array([[[com[0] + 0.03, com[1] - 0.1, 0.0], [com[0] - 0.03, com[1] + 0.1, 0.0]]])
    zero = np.zeros((1, model.n_q))
    moments = from_wrenches([0.0], q[None], zero, zero, force, cop, np.zeros((1, 2)), model,
                            inverse)
    assert np.abs(moments.root).max() < 1e-9 * weight
    assert np.abs(moments.joints).max() > 1.0  # the joints do hold the body up
    off = from_wrenches([0.0], q[None], zero, zero, force, cop + [0.05, 0, 0], np.zeros((1, 2)),
                        model, inverse)
    assert abs(off.root[0, 4]) == pytest.approx(weight * 0.05, rel=0.1)  # the pitch moment


def test_a_foot_wrench_at_a_contact_point_acts_as_that_point_s_force(standing):
    """The centre of pressure's Jacobian: a force at the (non-anchor) first metatarsal point and
    a free moment give what the point's own Jacobian and the foot's rotation give; a sole
    patch's moment about the vertical acts as a free moment."""
    model, inverse, q = standing
    qdot = np.linspace(-1, 1, model.n_q)
    qddot = np.linspace(2, -2, model.n_q)
    qs, qd = ca.MX.sym("q", model.n_q), ca.MX.sym("qd", model.n_q)
    pos = np.asarray(ca.Function("p", [qs, qd], [model.contact_kinematics(qs, qd)[0]])(q, qdot))
    forces = np.zeros((3, 10))
    forces[:, 2], forces[:, 7] = [30.0, -20.0, 400.0], [-10.0, 5.0, 300.0]
    by_points = np.asarray(inverse.with_points(q, qdot, qddot, forces, [0.0, 0.0])).ravel()
    by_feet = np.asarray(inverse.with_feet(q, qdot, qddot, forces[:, [2, 7]], pos[:, [2, 7]],
                                           [0.0, 0.0])).ravel()
    np.testing.assert_allclose(by_feet, by_points, atol=1e-9)
    spun = np.asarray(inverse.with_points(q, qdot, qddot, forces, [3.0, -2.0])).ravel()
    by_feet = np.asarray(inverse.with_feet(q, qdot, qddot, forces[:, [2, 7]], pos[:, [2, 7]],
                                           [3.0, -2.0])).ravel()
    np.testing.assert_allclose(by_feet, spun, atol=1e-9)
    assert np.abs(spun - by_points).max() > 1.0  # the patches' moments act
    rigid = np.asarray(inverse.rigid(q, qdot, qddot)).ravel()
    flight = np.asarray(inverse.with_feet(q, qdot, qddot, np.zeros((3, 2)), pos[:, [2, 7]],
                                          [0.0, 0.0])).ravel()
    np.testing.assert_allclose(flight, rigid, atol=1e-12)
    twisted = np.asarray(inverse.with_feet(q, qdot, qddot, np.zeros((3, 2)), pos[:, list(ANCHORS)],
                                           [5.0, 0.0])).ravel()
    assert twisted[3] == pytest.approx(rigid[3] - 5.0, abs=1e-9)  # yaw takes the free moment


@pytest.fixture(scope="module")
def subject01():
    return measured_inverse()


def test_subject01_moments_are_physiological(subject01):
    """Peaks of the mean right and left cycles [N m/kg] within normal walking's ranges
    (Winter 2009, Biomechanics and Motor Control of Human Movement, ch. 5: ankle plantarflexor
    about 1.5, knee extensor 0.5-1, hip extensor and flexor 0.5-1.2 at natural cadence),
    widened: ankle 1.0-2.0, knee 0.3-1.5, hip 0.4-2.0; the ankle's is plantarflexion
    (negative: the coordinate's positive is dorsiflexion)."""
    m = subject01
    mean, n = cycle_mean(m.moments.t, m.moments.joints, m.right_strikes)
    assert n == 2
    mass = m.subject.segment_mass
    assert mass == pytest.approx(72.6)
    for side in ("r", "l"):
        peak = {j: mean[:, REVOLUTE_NAMES.index(f"{j}_{side}")] / mass
                for j in ("ankle_dorsiflexion", "knee_flexion", "hip_flexion")}
        assert 1.0 < -peak["ankle_dorsiflexion"].min() < 2.0
        assert peak["ankle_dorsiflexion"].max() < 0.5
        assert 0.3 < np.abs(peak["knee_flexion"]).max() < 1.5
        assert 0.4 < np.abs(peak["hip_flexion"]).max() < 2.0


def test_subject01_residual_is_small_beside_the_weight(subject01):
    """The root residual over the complete cycles: its force under 10 % of body weight in RMS
    (a plate component of the wrong sign or the wrong body mass gives far more), the vertical
    under 5 % and on average under 2 %."""
    m = subject01
    res = residual_rms(m.moments.t, m.moments.root, m.right_strikes, m.weight)
    assert res["force_magnitude_percent_bw"] < 10.0
    assert res["forces_percent_bw"]["z"] < 5.0
    inside = (m.moments.t >= m.right_strikes[0]) & (m.moments.t <= m.right_strikes[-1])
    assert abs(m.moments.root[inside, 2].mean()) < 0.02 * m.weight


def test_subject01_on_the_toes_foot_gives_the_rigid_foot_s_moments(subject01):
    """The toes foot is the paper foot cut in two: with the MTPs held at 0 and the plates on the
    rear foot, the joints' moments are the same, and the MTPs carry only the toes' weight."""
    toes = measured_inverse(foot="toes")
    np.testing.assert_allclose(toes.moments.joints, subject01.moments.joints, atol=1e-8)
    assert toes.moments.mtp.shape[1] == 2
    assert 0.0 < np.abs(toes.moments.mtp).max() < 2.0


@pytest.mark.parametrize("argv, named", [
    (["--motion", "nowhere.mot", "--grf", "{grf}", "--mass", "70", "--height", "1.8"],
     "nowhere.mot"),
    (["--motion", "{motion}"], "--grf"),
    (["--motion", "{motion}", "--grf", "{grf}", "--mass", "-3", "--height", "1.8"], "--mass"),
    (["--cutoff", "100"], "--cutoff"),
    (["--motion", "{motion}", "--grf", "{vertical}", "--mass", "70", "--height", "1.8"],
     "vertical.mot"),
    (["--duration", "0"], "--duration"),
], ids=["missing-motion", "motion-without-grf", "bad-mass", "cutoff", "no-cop", "duration"])
def test_inverse_bad_input_exits_2_naming_it_and_writes_nothing(tmp_path, capsys, trials, argv,
                                                                named):
    folder = trials / "opensim_subject01_treadmill"
    vertical = tmp_path / "vertical.mot"
    vertical.write_text("endheader\ntime\tright_foot_force_vy\tleft_foot_force_vy\n"
                        + "".join(f"{0.1 * i:.1f}\t700\t0\n" for i in range(50)))
    paths = {"grf": folder / "subject01_walk1_grf_15s.mot",
             "motion": folder / "subject01_walk1_ik.mot", "vertical": vertical}
    out = tmp_path / "out"
    assert main(["inverse", *[a.format(**paths) for a in argv], "--out", str(out)]) == 2
    assert named in capsys.readouterr().err
    assert not out.exists()


@pytest.mark.acceptance
def test_inverse_command_writes_its_folder(tmp_path, capsys):
    out = tmp_path / "inv"
    assert main(["inverse", "--duration", "8", "--out", str(out)]) == 0
    assert {p.name for p in out.iterdir()} >= {"inverse_dynamics.csv", "comparison.csv",
                                               "comparison.json", "inverse_dynamics.png"}
    rows = (out / "comparison.csv").read_text().splitlines()
    assert len(rows) == 1 + len(REVOLUTE_NAMES)
    assert "knee_flexion_r" in capsys.readouterr().out
