"""Integration of the equations of motion: settings, one chunk by CVODES, a run of chunks, and
its result."""

from gaitsim.simulate.result import Result
from gaitsim.simulate.run import Run, simulate
from gaitsim.simulate.settings import IntegratorSettings

__all__ = ["IntegratorSettings", "Result", "Run", "simulate"]
