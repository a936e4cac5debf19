"""A walk made to fit the body: the pattern fitted to the subject (fitting.py, balance.py,
footprints.py), the start (start.py), the gains (gains.py, scaling.py), falls (fall.py), and
ready-made scenarios (scenarios.py)."""

from gaitsim.walking.fall import Fall
from gaitsim.walking.fitting import fit_to_subject
from gaitsim.walking.gains import TUNABLE, default_walk_parameters, tuned_gains, walk_parameters
from gaitsim.walking.scaling import for_body
from gaitsim.walking.start import initial_state, static_penetration

__all__ = ["TUNABLE", "Fall", "default_walk_parameters", "fit_to_subject", "for_body",
           "initial_state", "static_penetration", "tuned_gains", "walk_parameters"]
