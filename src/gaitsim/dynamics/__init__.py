"""The equations of motion (equations.py, newton.py), their parameter vector (layout.py,
parameters.py), compiled to C and cached (build.py)."""

from gaitsim.dynamics.build import CompiledModel, compile_model
from gaitsim.dynamics.equations import Model
from gaitsim.dynamics.layout import LAYOUT, N_HARMONICS_MAX
from gaitsim.dynamics.parameters import ModelParameters, pack_parameters

__all__ = ["CompiledModel", "LAYOUT", "Model", "ModelParameters", "N_HARMONICS_MAX",
           "compile_model", "pack_parameters"]
