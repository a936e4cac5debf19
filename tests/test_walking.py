"""Walking: the stabilisers' laws, phase detection, the virtual support, and a short walk."""

import casadi as ca
from dataclasses import replace

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from gaitsim.analysis.gait import MIN_SWING, landings, summary
from gaitsim.analysis.validation import stances
from gaitsim.common.physics import GRAVITY
from gaitsim.body.skeleton import N_Q, REVOLUTE_NAMES, index, leg_revolutes
from gaitsim.control.driving import DrivingTorques, driving_torque
from gaitsim.control.phases import support_weight
from gaitsim.control.stabilisers import Stabilisers, target_offsets
from gaitsim.control.support import ForceGains, SupportingWrench, TorqueGains
from gaitsim.walking.scenarios import stand
from gaitsim.dynamics import ModelParameters
from gaitsim.simulate import simulate
import gaitsim

J = {n: i for i, n in enumerate(REVOLUTE_NAMES)}


def _offsets(q, error, weights, **gains):
    out = target_offsets(ca.DM(q), ca.DM(error), ca.DM.zeros(6), ca.DM(weights),
                         ca.DM(replace(Stabilisers.off(), **gains).as_list()),
                         ca.DM([-0.08, 0.08]))
    return np.array(out).ravel()


def test_yaw_stabiliser_torques_by_hand():
    """delta = 2, yaw error 0.1 rad, right foot in support, right alpha1 = 0.3 rad."""
    q = np.zeros(N_Q)
    q[index("hip_flexion_r")] = 0.3
    q[index("hip_flexion_l")] = -0.2
    off = _offsets(q, [0, 0, 0, 0.1, 0, 0], [1.0, 0.0], delta=2.0)
    d_xi = 2.0 * 0.1
    assert off[J["hip_adduction_r"]] == pytest.approx(-np.sin(0.3) * d_xi, rel=1e-12)  # -0.0591
    assert off[J["hip_rotation_r"]] == pytest.approx(-np.cos(0.3) * d_xi, rel=1e-12)   # -0.1911
    assert np.count_nonzero(off) == 2  # the swinging left hip gets nothing
    gains = DrivingTorques().gains
    kappa, nu = gains["hip_rotation_r"].kappa, gains["hip_rotation_r"].nu
    phi, phi0, dphi, dphi0 = 0.05, 0.02, 0.3, 0.1
    m = float(driving_torque(phi, dphi, phi0 + off[J["hip_rotation_r"]], dphi0, kappa, nu))
    assert m == pytest.approx(kappa * (0.02 - 0.05 - np.cos(0.3) * 0.2) + nu * (0.1 - 0.3))
    left = _offsets(q, [0, 0, 0, 0.1, 0, 0], [0.0, 1.0], delta=2.0)
    assert left[J["hip_adduction_l"]] == pytest.approx(+np.sin(-0.2) * d_xi, rel=1e-12)
    assert left[J["hip_rotation_l"]] == pytest.approx(+np.cos(-0.2) * d_xi, rel=1e-12)


@pytest.mark.parametrize("side", ["r", "l"])
def test_yaw_offsets_turn_the_pelvis_about_the_vertical(side):
    """With the thigh planted, the offsets turn the pelvis by +Delta_xi about the vertical."""
    chain = leg_revolutes(side)["hip"]
    s = 1.0 if side == "r" else -1.0
    alpha = np.array([0.4, 0.05 * s, -0.1 * s])
    q = np.zeros(N_Q)
    q[index(f"hip_flexion_{side}")] = alpha[0]
    d_xi = 1e-5
    off = _offsets(q, [0, 0, 0, d_xi, 0, 0], [1.0, 1.0], delta=1.0)
    step = np.array([0.0, off[J[f"hip_adduction_{side}"]], off[J[f"hip_rotation_{side}"]]])

    def thigh_in_pelvis(a):
        r = Rotation.identity()
        for joint, angle in zip(chain, a):
            r = r * Rotation.from_rotvec(angle * np.array(joint.axis))
        return r

    relative = thigh_in_pelvis(alpha + step) * thigh_in_pelvis(alpha).inv()
    # the thigh turns by -Delta_xi about z relative to the pelvis (to first order, at alpha2 ~ 0)
    np.testing.assert_allclose(relative.as_rotvec(), [0, 0, -d_xi], atol=0.06 * d_xi)


def test_phase_detection_on_a_known_contact_history():
    fz = np.array([0.0, 10.0, 20.0, 50.0, 80.0, 400.0, 80.0, 50.0, 19.0, 0.0])
    w = np.array([float(support_weight(f)) for f in fz])
    np.testing.assert_allclose(w, [0, 0, 0, 0.5, 1, 1, 1, 0.5, 0, 0])
    assert np.all(np.diff(w[:6]) >= 0) and np.all(np.diff(w[5:]) <= 0)
    t = np.arange(0.0, 3.0, 0.001)
    fz = np.where((t % 1.0) < 0.6, 700.0 * np.sin(np.pi * (t % 1.0) / 0.6), 0.0)
    curves = stances(t, fz)
    assert curves.shape == (3, 101) and curves.max() == pytest.approx(700.0, rel=1e-3)


def test_virtual_support_is_internal(compiled):
    """+W on the trunk and -W on a foot at the same point: no generalized force on the root."""
    rng = np.random.default_rng(5)
    pair = compiled.model.pair_forces_function
    for _ in range(10):
        q, qdot = rng.uniform(-0.5, 0.5, N_Q), rng.uniform(-1, 1, N_Q)
        force, moment = rng.uniform(-300, 300, 3), rng.uniform(-50, 50, 3)
        for tau in pair(q, qdot, force, moment):
            tau = np.array(tau).ravel()
            assert np.max(np.abs(tau[:6])) < 1e-9 * np.max(np.abs(tau))
            assert tau[index("trunk_flexion")] == 0.0


def _stand_tilted(compiled, virtual_pitch: bool):
    components = {c: (ForceGains(on=c in "xy", virtual=c == "z") if c in "xyz" else
                      TorqueGains(on=c == "yaw", virtual=c == "roll" or
                                  (c == "pitch" and virtual_pitch)))
                  for c in ("x", "y", "z", "yaw", "pitch", "roll")}
    params = ModelParameters(support=SupportingWrench(components), stabilisers=Stabilisers.off())
    x0, params, pattern = stand(compiled.model.subject, params)
    x0[index("lower_trunk_pitch")] += 0.05  # leaning forward, joints at their targets
    return simulate(compiled, x0, params, pattern, 2.0, progress=False)


def test_virtual_support_holds_a_standing_body(compiled):
    """Height, pitch and roll by the legs alone: no external force on those, the weight on
    the feet, and the lean reduced against the joints' own PD (which holds the tilted pose)."""
    result = _stand_tilted(compiled, virtual_pitch=True)
    without = _stand_tilted(compiled, virtual_pitch=False)
    assert np.all(result.supporting_wrench[:, [2, 4, 5]] == 0.0)
    weight = compiled.model.subject.segment_mass * GRAVITY
    late = result.t > 1.5
    assert np.allclose(result.grf[late, :, 2].sum(axis=1), weight, rtol=1e-3)
    pitch = index("lower_trunk_pitch")
    assert without.q[-1, pitch] > 0.045  # nothing straightens it
    assert result.q[-1, pitch] < 0.7 * 0.05  # the stance legs do


@pytest.fixture(scope="module")
def short_walk(compiled):
    return gaitsim.Walk().run(2.0)


def test_short_walk_does_not_fall(short_walk):
    result = short_walk
    assert result.status == "complete", result.message
    s = result.summary()
    assert s["strides"] >= 1
    assert abs(s["mean_speed_m_per_s"] / s["pattern_speed_m_per_s"] - 1) < 0.1
    assert np.all(result.supporting_wrench == 0.0)  # nothing from outside


def test_newton_converges_through_the_start(compiled):
    """At the start the left forefoot's load falls from 219 to 20 N and rises again within
    3 ms, and its support weight with it: the Newton Jacobian holds the virtual support's
    dependence on the feet's forces.  Without it Newton failed on 4,324 of the first 10 ms's
    11,802 steps (with it: 1 of 209)."""
    result = gaitsim.Walk(fall=None).run(0.01)
    stats = result.solver_stats
    assert result.complete, result.message
    assert stats["nsteps"] < 500
    assert stats["nncfails"] < 0.05 * stats["nsteps"]


def test_fall_is_detected_and_kept(compiled):
    """Without any support or stabiliser the model falls; results stop at the fall."""
    walk = gaitsim.Walk(params=ModelParameters(support=SupportingWrench.off(),
                                               stabilisers=Stabilisers.off()))
    result = walk.run(5.0)
    assert result.status == "fell" and result.message.startswith("fell at t = ")
    assert result.t[-1] < 5.0 and np.isfinite(result.q).all()


def _stepping(strike_times, end, rate=1000.0):
    """A result whose right foot lands at strike_times (support weight rising through 0.5) and
    whose trunk moves forward at 1 m/s."""
    t = np.arange(0.0, end, 1.0 / rate)
    n = len(t)
    weights = np.zeros((n, 2))
    for a in strike_times:
        weights[(t >= a) & (t < a + 0.004), 0] = 1.0
    q = np.zeros((n, N_Q))
    q[:, index("lower_trunk_tx")] = t
    zeros = lambda *shape: np.zeros((n, *shape))  # noqa: E731
    from gaitsim.simulate.result import Result
    return Result(t=t, q=q, qdot=zeros(N_Q), qddot=zeros(N_Q), point_positions=zeros(10, 3),
                  point_forces=zeros(10, 3), driving_torques=zeros(15), supporting_wrench=zeros(6),
                  landmarks=zeros(3, 3), support_weights=weights, targets=zeros(N_Q),
                  virtual_torques=zeros(15), virtual_wrench=zeros(6), spin_moments=zeros(2),
                  status="fell",
                  message="fell at t = 5.100 s")


def test_the_summary_after_a_fall_counts_only_the_strides_before_it():
    """Three strides of 1.2 s, then the feet stumble as the body goes down: strides of 0.2 s
    (each a real landing, after more than MIN_SWING off), which a fallen walk's summary does
    not count, nor take its speed from."""
    strikes = [0.1, 1.3, 2.5, 3.7, 3.9, 4.1, 4.3]
    result = _stepping(strikes, 4.4)
    pattern = gaitsim.default_pattern()
    s = summary(result, pattern)
    assert s["strides"] == 3 and s["stride_times_s"] == pytest.approx([1.2, 1.2, 1.2])
    assert s["mean_speed_m_per_s"] == pytest.approx(1.0, rel=1e-9)
    assert len(s["supporting_effort"]["x"]["per_stride_rms"]) == 3
    complete = summary(replace(result, status="complete"), pattern)
    assert complete["strides"] == 6  # a complete walk counts what its feet did


def test_a_toe_tap_after_toe_off_is_no_heel_strike():
    """A foot lifted at 0.6 s that touches down 40 ms later for 5 ms (the toes after toe-off)
    and lands for good at 1.0 s has one heel strike, at 1.0 s; chunk boundaries do not
    matter, and the first sample's state is no landing."""
    t = np.round(np.arange(0.0, 1.5, 0.001), 3)
    w = np.where((t < 0.6) | ((t >= 0.64) & (t < 0.645)) | (t >= 1.0), 1.0, 0.0)
    whole, _ = landings(t, w, None, None)
    assert t[whole].tolist() == [1.0] and 0.04 < MIN_SWING
    first, lifted = landings(t[:700], w[:700], None, None)
    second, _ = landings(t[700:], w[700:], w[699], lifted)
    assert first.size == 0 and t[700 + second].tolist() == [1.0]
