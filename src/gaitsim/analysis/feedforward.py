"""The driving torques' feedforward from a trial's own inverse dynamics (control/feedforward.py).

The joint moments that the trial's motion and plates call for on this body
(trial_inverse.py), over the steps the pattern was fitted to, are taken to pattern time by the
pattern's clock and fitted with its period, harmonics and left-right symmetry (patterns/fit.py:
the left leg's the right's half a stride later).  Carried as a feedforward, the torques of the
person's own walk leave the feedback the departures from it.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from gaitsim.analysis.trial_inverse import measured_inverse
from gaitsim.body.skeleton import COORDINATES, N_ROOT, ROOT_COORDINATES
from gaitsim.body.subject import Subject
from gaitsim.control.feedforward import FeedForward
from gaitsim.patterns.fit import fit_coefficients
from gaitsim.patterns.trial import FittedTrial


def trial_feedforward(fitted: FittedTrial, motion: str | Path, grf: str | Path,
                      subject: Subject) -> FeedForward:
    """The feedforward of the fitted trial's pattern from its motion and per-foot plates' inverse
    dynamics on ``subject``."""
    moments = measured_inverse(motion, grf, subject=subject).moments
    inside = (moments.t >= fitted.clock.window[0]) & (moments.t <= fitted.clock.window[1])
    columns = np.zeros((int(inside.sum()), len(COORDINATES)))
    columns[:, N_ROOT:] = moments.joints[inside]  # the root's residual is no actuator's
    rows = fit_coefficients(fitted.clock.pattern_time(moments.t[inside]), columns,
                            fitted.pattern.period, fitted.pattern.harmonics,
                            neutral=ROOT_COORDINATES)
    return FeedForward(tuple(map(tuple, rows[N_ROOT:])))
