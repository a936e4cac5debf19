"""CVODES called directly (simulate/direct.py) against CasADi's interface: the same walk within
the integrator's accuracy, the same failures, and CasADi's path wherever SUNDIALS is missing.

CI installs SUNDIALS (libsundials-dev), so there the driver must build and these tests run
it; on a machine without SUNDIALS's headers they skip, and every walk goes through CasADi."""

import numpy as np
import pytest

import gaitsim
from gaitsim.simulate import IntegratorSettings, direct, simulate
from gaitsim.dynamics import pack_parameters
from gaitsim.simulate.solver import STAT_KEYS, TIMES, integrate_chunk
from test_dynamics import BUDGET, LOOSE, _drop

needs_sundials = pytest.mark.skipif(direct.sundials_include() is None,
                                    reason="no SUNDIALS headers (apt-get install libsundials-dev)")


@needs_sundials
def test_the_driver_builds_where_sundials_is():
    assert direct.driver() is not None


@pytest.fixture(scope="module")
def both_paths():
    """The default walk's first 2 s, directly and through CasADi."""
    walk = gaitsim.Walk()
    return [walk.run(2.0, IntegratorSettings(direct=flag)) for flag in (True, False)]


@needs_sundials
def test_both_paths_walk_the_same_within_the_accuracy(both_paths):
    """The vertical ground reactions within 0.1 % of their peak (the speed work's bound,
    tests/test_reference.py), the states within the reference test's bounds; the direct path
    reuses the Jacobian, so it evaluates fewer than CasADi's one per linear-solver setup."""
    fast, base = both_paths
    assert fast.status == base.status == "complete"
    peak = np.max(np.abs(base.grf[:, :, 2]))
    assert np.max(np.abs(fast.grf[:, :, 2] - base.grf[:, :, 2])) < 1e-3 * peak
    assert np.max(np.abs(fast.q - base.q)) < 2e-4 and np.max(np.abs(fast.qdot - base.qdot)) < 1e-2
    assert set(STAT_KEYS) <= set(fast.solver_stats)
    s = fast.solver_stats
    assert 0 < s["n_call_jacF"] < s["nlinsetups"] <= s["nsteps"] < s["nfevals"]
    assert s["direct_chunks"] == 4 and base.solver_stats["direct_chunks"] == 0  # 0.5 s each


@needs_sundials
def test_the_drivers_newton_matrix_converges_as_casadis_does(both_paths):
    """The driver's Newton matrix (M left in, reused, solved by its Schur complement) is CVODES's
    I - gamma J: its Newton iterations per step are within 10 % of CasADi's, which sets the
    matrix up from the Jacobian at every setup (a wrong M or a wrong right-hand side of the
    Schur system takes more iterations, fails them, and shrinks the steps)."""
    fast, base = (r.solver_stats for r in both_paths)
    per_step = [s["nniters"] / s["nsteps"] for s in (fast, base)]
    assert per_step[0] < 1.1 * per_step[1]
    assert fast["nsteps"] < base["nsteps"]


@needs_sundials
@pytest.mark.parametrize("through", ["direct", "casadi"])
def test_a_failure_keeps_every_sample_before_it_on_either_path(compiled, through):
    """A drop with too few steps allowed per millisecond fails at the impact, named by its
    flag, with every sample before it, on both paths."""
    x0, params, pattern = _drop(compiled)
    settings = IntegratorSettings(max_steps=BUDGET, chunk=0.02, direct=through == "direct",
                                  **LOOSE)
    result = simulate(compiled, x0, params, pattern, 1.0, settings, progress=False)
    assert result.status == "failed" and "CV_TOO_MUCH_WORK" in result.message
    at = float(result.message.split("failed at t = ")[1].split(" s")[0])
    assert result.t[-1] < at < result.t[-1] + 1.0 / settings.sample_rate
    assert 0.02 <= result.t[-1] < 0.1


def test_without_sundials_a_walk_goes_through_casadi(monkeypatch):
    """No SUNDIALS headers: the walk that asks for the driver is the CasADi path's to the bit."""
    walk = gaitsim.Walk()
    base = walk.run(0.3, IntegratorSettings(direct=False))
    monkeypatch.setattr(direct, "sundials_include", lambda: None)
    direct.driver.cache_clear()
    try:
        asked = walk.run(0.3, IntegratorSettings(direct=True))
    finally:
        direct.driver.cache_clear()
    assert np.array_equal(asked.q, base.q) and asked.solver_stats == base.solver_stats


def test_each_chunk_reports_the_time_in_the_rhs_the_jacobian_and_the_outputs(compiled):
    """Both paths give the seconds spent in the RHS, the Jacobian and the outputs
    (benchmarks/walk.py); the driver also those of the outputs on their own thread."""
    x0, params, pattern = _drop(compiled)
    p = pack_parameters(params, pattern, 0.0)
    for flag in (True, False):
        _, _, stats, failure = integrate_chunk(compiled, x0, p, 20, 1e-3,
                                               IntegratorSettings(direct=flag))
        assert not failure and all(stats[k] > 0 for k in TIMES)
        assert (stats.get(direct.THREAD_OUTPUTS, 0.0) > 0) == (flag and direct.available(compiled))


@needs_sundials
def test_the_drivers_outputs_are_the_output_function_at_its_samples():
    """The outputs the driver evaluates at each sample are, to the bit, those of the output
    function through CasADi at the same times (from the chunk's start in p) and states."""
    walk = gaitsim.Walk()
    p = pack_parameters(walk.params, walk.pattern, 0.25)
    x, out, _, failure = integrate_chunk(walk.compiled, np.array(walk.x0, dtype=float), p, 30,
                                         1e-3, IntegratorSettings())
    again = walk.compiled.evaluate_outputs(1e-3 * np.arange(1, 31), x, p)
    assert not failure and out.keys() == again.keys()
    assert all(np.array_equal(out[k], again[k]) for k in out)
    assert np.ptp(out["target"][:, 6]) > 0  # the times differ from sample to sample


def test_a_driver_that_does_not_build_leaves_the_walks_to_casadi(monkeypatch, tmp_path,
                                                                  capsys):
    """SUNDIALS's headers found but unusable (here an empty cvodes.h): the build fails, a note
    says so once, and walks go through CasADi."""
    (tmp_path / "include" / "cvodes").mkdir(parents=True)
    (tmp_path / "include" / "cvodes" / "cvodes.h").write_text("")
    monkeypatch.setenv("GAITSIM_CACHE", str(tmp_path / "cache"))
    monkeypatch.setattr(direct, "sundials_include", lambda: tmp_path / "include")
    direct.driver.cache_clear()
    try:
        assert direct.driver() is None and direct.driver() is None
    finally:
        direct.driver.cache_clear()
    assert capsys.readouterr().err.count("did not build; integrating through CasADi") == 1
    assert not list((tmp_path / "cache").glob("*.so"))


@pytest.mark.parametrize("through", [True, False])
def test_a_start_that_is_not_finite_fails_at_once_on_either_path(through):
    """A NaN in the start state: no sample, and the failure named and said in words."""
    walk = gaitsim.Walk()
    x0 = np.array(walk.x0, dtype=float)
    x0[3] = np.nan
    x, out, _, failure = integrate_chunk(walk.compiled, x0, pack_parameters(walk.params, walk.pattern,
                                                                        0.0), 50, 1e-3,
                                    IntegratorSettings(direct=through))
    assert len(x) == 0 and all(len(v) == 0 for v in out.values())
    assert "CV_FIRST_RHSFUNC_ERR: the right-hand side is not finite at the start" in failure
