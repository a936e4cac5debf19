"""How CVODES integrates: tolerances, step bounds, the result rate and the chunk length."""

from __future__ import annotations

from dataclasses import dataclass

from gaitsim.common.parameters import check, param


@dataclass(frozen=True)
class IntegratorSettings:
    """CVODES (BDF) settings; the defaults keep the ground reactions converged."""

    rtol: float = param(5e-6, "1", 1e-12, 1e-2, "relative tolerance")
    atol: float = param(5e-6, "state units", 1e-14, 1e-2, "absolute tolerance (m, rad, m/s, rad/s)")
    max_step: float = param(0.02, "s", 1e-6, 1.0, "largest step the solver may take")
    sample_rate: float = param(1000.0, "Hz", 1.0, 1e5, "rate at which results are recorded")
    chunk: float = param(0.5, "s", 1e-3, 100.0, "integration between two progress reports "
                         "(each restarts the BDF method at order 1)")
    max_steps: int = param(5000, "steps/ms", 1, 1e9, "most steps the solver may take per "
                           "millisecond simulated, counted between two result samples (the "
                           "default walk needs fewer than 100; a chattering or falling model fails "
                           "in seconds instead of grinding on)")

    direct: bool = True  # CVODES called directly where the machine has SUNDIALS (direct.py:
    # Jacobian reuse and a Schur-complement Newton solve, about two thirds of the time),
    # else through CasADi; False: always through CasADi

    def __post_init__(self):
        check(self, "integrator.")

