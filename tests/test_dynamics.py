"""The equations of motion: compiled against interpreted, and the conservation laws."""

from dataclasses import replace

import casadi as ca
import numpy as np
import pytest

from gaitsim.common.physics import GRAVITY
from gaitsim.contact import BallPad, HeelPad, ToePad
from gaitsim.body.skeleton import N_Q, index
from gaitsim.control.driving import DrivingTorques
from gaitsim.control.support import SupportingWrench
from gaitsim.walking.gains import walk_parameters
from gaitsim.walking.scenarios import HeldPose, stand
from gaitsim.dynamics import ModelParameters, pack_parameters
from gaitsim.dynamics.newton import dae_jacobian
from gaitsim.simulate import IntegratorSettings, simulate

FREE = ModelParameters(driving=DrivingTorques(on=False), support=SupportingWrench.off(),
                       contact_on=False)


def _random_states(n, seed=1):
    rng = np.random.default_rng(seed)
    x = np.zeros((n, 2 * N_Q))
    x[:, :N_Q] = rng.uniform(-0.4, 0.4, (n, N_Q))
    x[:, 2] = rng.uniform(0.90, 0.93, n)  # feet in and out of the ground
    x[:, N_Q:] = rng.uniform(-1.0, 1.0, (n, N_Q))
    return x


def test_compiled_equals_interpreted(compiled):
    interpreted = compiled.model.dae_function()
    rng = np.random.default_rng(2)
    pattern = HeldPose(rng.uniform(-0.2, 0.2, N_Q))
    p = pack_parameters(ModelParameters(), pattern, 0.3)
    for x in _random_states(20):
        a = np.array(compiled.dae(0.1, x, [], p, [])[0]).ravel()
        b = np.array(interpreted(0.1, x, [], p, [])[0]).ravel()
        assert np.max(np.abs(a - b)) <= 1e-9 * max(1.0, np.max(np.abs(b)))


def test_compiled_jacobian_equals_the_interpreted_one(compiled):
    """The compiled Newton Jacobian equals the same expression evaluated by CasADi."""
    p = pack_parameters(ModelParameters(), HeldPose(np.zeros(N_Q)), 0.0)
    jac = compiled.jacobian()
    interpreted = dae_jacobian(compiled.model, compiled.model.dae_function())
    for x in _random_states(5, seed=3):
        a = np.array(jac(0.0, x, [], p, [], np.zeros(2 * N_Q), [], [], [])[1])
        b = np.array(interpreted(0.0, x, [], p, [], np.zeros(2 * N_Q), [], [], [])[1])
        assert np.max(np.abs(a - b)) <= 1e-9 * max(1.0, np.max(np.abs(b)))


def test_the_newton_matrix_s_parts_make_the_jacobian(compiled):
    """The compiled parts the direct driver sets CVODES's Newton matrix up from (newton.py's
    newton_matrix, M and [K, D]) make the Jacobian's lower block: M J = [K, D] to 1e-9, M
    symmetric and positive definite, at states in and out of contact."""
    p = pack_parameters(ModelParameters(), HeldPose(np.zeros(N_Q)), 0.0)
    newton = ca.external("newton", str(compiled.library))
    for x in _random_states(5, seed=5):
        j = np.array(compiled.jacobian()(0.0, x, [], p, [], np.zeros(2 * N_Q), [], [], [])[1])
        mass, slopes = (np.array(a) for a in newton(0.0, x, p))
        assert np.max(np.abs(mass @ j[N_Q:] - slopes)) <= 1e-9 * np.max(np.abs(slopes))
        assert np.array_equal(mass, mass.T) and np.linalg.eigvalsh(mass).min() > 0


def test_newton_jacobian_has_the_stiff_part_of_the_exact_one(compiled):
    """Standing on both feet (contact, PD and support stiff), against central differences of
    f: the velocity block within 5 % and the stiffest modes of both blocks within 5 %."""
    x0, params, pattern = stand(compiled.model.subject)
    result = simulate(compiled, x0, params, pattern, 0.2, progress=False)
    x = np.concatenate([result.q[-1], result.qdot[-1]])
    p = pack_parameters(params, pattern, 0.0)
    j = np.array(compiled.jacobian()(0.0, x, [], p, [], np.zeros(2 * N_Q), [], [], [])[1])
    f = lambda xx: np.array(compiled.dae(0.0, xx, [], p, [])[0]).ravel()
    h = 1e-7
    fd = np.column_stack([(f(x + h * e) - f(x - h * e)) / (2 * h) for e in np.eye(2 * N_Q)])
    by_q, by_qdot = (slice(0, N_Q), slice(N_Q, 2 * N_Q))
    assert np.array_equal(j[:N_Q], fd[:N_Q].round())  # d qdot / dx: [0 I]
    velocity = j[N_Q:, by_qdot], fd[N_Q:, by_qdot]
    assert np.linalg.norm(velocity[0] - velocity[1]) < 0.05 * np.linalg.norm(velocity[1])
    for block in (by_q, by_qdot):
        radius = [np.abs(np.linalg.eigvals(a[N_Q:, block])).max() for a in (j, fd)]
        assert abs(radius[0] / radius[1] - 1.0) < 0.05


@pytest.fixture(scope="module")
def tumbling(compiled):
    """2 s of free flight: no contact, no actuation, limbs flailing, body spinning."""
    rng = np.random.default_rng(4)
    x0 = np.zeros(2 * N_Q)
    x0[:N_Q] = rng.uniform(-0.3, 0.3, N_Q)
    x0[2] = 1.5
    x0[N_Q:] = rng.uniform(-2.0, 2.0, N_Q)
    x0[N_Q + 2] = 4.0  # thrown upwards
    x0[N_Q + index("lower_trunk_roll")] = 3.0
    x0[N_Q + index("lower_trunk_yaw")] = 2.0
    settings = IntegratorSettings(rtol=1e-12, atol=1e-12, max_step=0.01, sample_rate=100.0)
    result = simulate(compiled, x0, FREE, HeldPose(np.zeros(N_Q)), 2.0, settings, progress=False)
    assert result.complete, result.message
    energy = compiled.model.energy_function()
    values = [energy(q, qd) for q, qd in zip(result.q, result.qdot)]
    return result, [np.array([float(v[0]), float(v[1])]) for v in values], \
        [np.array(v[2]).ravel() for v in values], [np.array(v[3]).ravel() for v in values]


def test_free_flight_conserves_energy(tumbling):
    result, energies, _, _ = tumbling
    total = np.array([e.sum() for e in energies])
    assert np.max(np.abs(result.q[:, index("lower_trunk_pitch")])) < 1.3  # away from gimbal lock
    kinetic = np.array([e[0] for e in energies])
    assert np.ptp(kinetic) > 100.0  # energy really moved between kinetic and potential
    assert np.max(np.abs(total - total[0])) / abs(total[0]) < 1e-7


def test_free_flight_momentum(tumbling, compiled):
    result, _, linear, angular = tumbling
    mass = compiled.model.subject.segment_mass
    expected = linear[0] + np.outer(result.t - result.t[0], [0.0, 0.0, -mass * GRAVITY])
    scale = np.max(np.abs(np.array(linear)))
    assert np.max(np.abs(np.array(linear) - expected)) / scale < 1e-8
    h = np.array(angular)
    assert np.linalg.norm(h[0]) > 1.0
    assert np.max(np.abs(h - h[0])) / np.linalg.norm(h[0]) < 1e-8  # no torque about the CoM


@pytest.fixture(scope="module")
def standing(compiled):
    x0, params, pattern = stand(compiled.model.subject)
    return simulate(compiled, x0, params, pattern, 5.0, progress=False)


def test_standing_carries_body_weight(standing, compiled):
    weight = compiled.model.subject.segment_mass * GRAVITY
    last = standing.t > 4.0
    vertical = standing.grf[last, :, 2].sum(axis=1) + standing.supporting_wrench[last, 2]
    assert np.max(np.abs(vertical / weight - 1)) < 1e-3
    assert np.all(standing.grf[last, :, 2] > 0.3 * weight)  # the feet carry it, not the support
    assert np.all(np.abs(standing.cop[last, :, 0]) < 0.2)  # under the feet


def test_two_runs_identical(standing, compiled):
    x0, params, pattern = stand(compiled.model.subject)
    again = simulate(compiled, x0, params, pattern, 5.0, progress=False)
    assert np.array_equal(again.q, standing.q) and np.array_equal(again.point_forces,
                                                                  standing.point_forces)


BUDGET = 16  # steps per ms: the drop's first millisecond needs 15 at rtol 1e-5, its impact 17
LOOSE = {"rtol": 1e-5, "atol": 1e-5}  # (at the default 5e-6 its first millisecond needs 19-20)
SAME_LAW = {"heel": HeelPad(1.0, 1.0, 1.0), "ball": BallPad(1.0, 1.0, 1.0),
            "toe": ToePad(1.0, 1.0, 1.0)}  # every point on the law's own k, cmax and h


def _drop(compiled):
    """Standing 2 cm above the ground, every point on the paper's contact constants and the
    ankles on the paper foot's damping: its impact is what needs the steps (on the heelpad foot's
    pads 15 a millisecond suffice; with its ankle damping the first millisecond needs 17, as
    many as the impact)."""
    x0, params, pattern = stand(compiled.model.subject)
    x0[2] += 0.02
    return x0, replace(params, **SAME_LAW, driving=walk_parameters(foot="paper").driving), pattern


def test_solver_failure_keeps_results(compiled):
    """A 2 cm drop with too few steps allowed per sample: the run fails at the impact and keeps
    every sample before it, also those of the failing chunk."""
    x0, params, pattern = _drop(compiled)
    settings = IntegratorSettings(max_steps=BUDGET, chunk=0.02, **LOOSE)
    result = simulate(compiled, x0, params, pattern, 1.0, settings, progress=False)
    assert result.status == "failed"
    assert "CV_TOO_MUCH_WORK" in result.message
    at = float(result.message.split("failed at t = ")[1].split(" s")[0])
    assert result.t[-1] < at < result.t[-1] + 1.0 / settings.sample_rate
    assert 0.02 <= result.t[-1] < 0.1 and np.all(np.isfinite(result.q))
    assert result.solver_stats["nsteps"] > 0


def test_step_budget_is_per_millisecond(compiled):
    """The same steps per ms that fail the drop at 1 kHz results let it finish at 10 Hz:
    the impact needs more than BUDGET steps in its millisecond, not in 100 ms."""
    x0, params, pattern = _drop(compiled)
    settings = IntegratorSettings(max_steps=BUDGET, chunk=0.1, sample_rate=10.0, **LOOSE)
    assert simulate(compiled, x0, params, pattern, 1.0, settings, progress=False).complete


def test_without_a_compiler_the_interpreter_is_used(monkeypatch, compiled):
    """No C compiler: CasADi's interpreter, said so, and the same right-hand side."""
    import io

    from gaitsim.dynamics import build

    monkeypatch.setattr(build, "find_compiler", lambda: None)
    log = io.StringIO()
    interpreted = build.compile_model(compiled.model, log=log)
    assert not interpreted.compiled and "interpreter" in log.getvalue()
    p = pack_parameters(ModelParameters(), HeldPose(np.zeros(N_Q)), 0.0)
    x = _random_states(1, seed=7)[0]
    a = np.array(interpreted.dae(0.0, x, [], p, [])[0]).ravel()
    b = np.array(compiled.dae(0.0, x, [], p, [])[0]).ravel()
    assert np.max(np.abs(a - b)) <= 1e-9 * max(1.0, np.max(np.abs(b)))
