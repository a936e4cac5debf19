"""The joints' mechanical energy (analysis/energy.py): the work-energy theorem in flight, the
split into positive and negative work by hand, and the figures of a walk's summary."""

import numpy as np
import gaitsim
import pytest
from scipy.integrate import cumulative_simpson

from gaitsim.analysis.energy import StrideWork, energy_summary, joint_power
from gaitsim.body.skeleton import N_Q, REVOLUTE_NAMES
from gaitsim.control.support import SupportingWrench
from gaitsim.dynamics import ModelParameters
from gaitsim.simulate import IntegratorSettings, simulate
from gaitsim.walking.gains import walk_parameters
from gaitsim.walking.scenarios import HeldPose

# The paper foot's ankle damping (30 N m s/rad): the default foot's 120 stops a foot's random
# rate within about 80 us (the foot's effective inertia about the ankle, 0.0099 kg m^2, over
# the damping), which the power's samples (50 us) do not resolve for the quadrature.
ACTUATED_FLIGHT = ModelParameters(support=SupportingWrench.off(), contact_on=False,
                                  driving=walk_parameters(foot="paper").driving)


def test_joint_work_is_the_change_of_mechanical_energy_in_flight(compiled):
    """No contact and no support: the actuators are the only forces besides gravity, so the
    integral of their power is the change of kinetic plus potential energy."""
    rng = np.random.default_rng(5)
    x0 = np.zeros(2 * N_Q)
    x0[:N_Q] = rng.uniform(-0.3, 0.3, N_Q)
    x0[2] = 2.0
    x0[N_Q:] = rng.uniform(-1.0, 1.0, N_Q)
    held = HeldPose(rng.uniform(-0.4, 0.4, N_Q))  # the PD torques pull the limbs towards it
    settings = IntegratorSettings(rtol=1e-11, atol=1e-11, max_step=1e-3, sample_rate=20000.0)
    result = simulate(compiled, x0, ACTUATED_FLIGHT, held, 0.3, settings, progress=False)
    assert result.complete, result.message
    energy = compiled.model.energy_function()
    total = np.array([float(e[0]) + float(e[1]) for e in
                      (energy(q, qd) for q, qd in zip(result.q, result.qdot))])
    work = cumulative_simpson(joint_power(result).sum(axis=1), x=result.t, initial=0.0)
    assert np.max(np.abs(work)) > 20.0  # the torques really work
    assert np.max(np.abs(total - total[0] - work)) < 2e-5 * np.max(np.abs(work))


def test_positive_and_negative_work_by_hand():
    power = np.zeros((4, 15))
    power[:, 0] = [2.0, -1.0, 3.0, -4.0]   # W, at samples of 0.5 s each
    torque = np.zeros((4, 15))
    torque[:, 0] = [1.0, 1.0, -1.0, 3.0]
    stride = StrideWork()
    stride.add(power, np.full(4, 0.5), torque)
    assert stride.positive[0] == 2.5 and stride.negative[0] == -2.5
    figures = energy_summary([stride], weight=500.0, distance=0.01)
    first = figures["joints"][REVOLUTE_NAMES[0]]
    assert first["torque_rms_n_m"] == pytest.approx(np.sqrt(12 / 4))
    assert figures["cost_of_transport"] == pytest.approx(2.5 / (500.0 * 0.01))
    assert energy_summary([], 500.0, 1.0) == {"strides": 0}


@pytest.mark.acceptance
def test_the_default_walk_s_energy_in_its_summary():


    result = gaitsim.Walk().run(6.0)
    energy = result.summary()["energy"]
    assert energy["strides"] >= 3
    joints = energy["joints"]
    mass = result.weight / 9.81
    # the ankle's push-off and the knee's absorption: the signs walking has (Winter 1983)
    assert joints["ankle_dorsiflexion_r"]["positive_work_j"] > 0.05 * mass
    assert joints["knee_flexion_r"]["negative_work_j"] < -0.05 * mass
    assert 0.0 < energy["cost_of_transport"] < 1.0
