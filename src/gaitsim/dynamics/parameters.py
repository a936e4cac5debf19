"""Everything of a run that enters p (contact law, driving torques, supporting wrench,
stabilisers), and its packing into the vector the compiled function takes."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from gaitsim.body.skeleton import N_Q
from gaitsim.contact import BallPad, ContactParameters, HeelPad, SolePatches, ToePad
from gaitsim.control.driving import DrivingTorques
from gaitsim.control.feedforward import FeedForward
from gaitsim.control.stabilisers import Stabilisers
from gaitsim.control.support import SupportingWrench
from gaitsim.control.toes import MtpJoint
from gaitsim.dynamics.layout import LAYOUT, N_HARMONICS_MAX


class Pattern(Protocol):
    """What the integrator needs of a gait pattern: rows [c0, v, a_1..a_N, b_1..b_N]."""

    period: float
    coefficients: np.ndarray


@dataclass(frozen=True)
class ModelParameters:
    """Everything of a run that enters p: contact law, driving torques, supporting wrench,
    stabilisers, the toes' MTP joints (used by the toes foot only), the heel, ball and toe pads
    and the sole patches (used by the heelpad foot only), and the driving torques' feedforward
    (none by default)."""

    contact: ContactParameters = field(default_factory=ContactParameters)
    driving: DrivingTorques = field(default_factory=DrivingTorques)
    support: SupportingWrench = field(default_factory=SupportingWrench)
    stabilisers: Stabilisers = field(default_factory=Stabilisers)
    contact_on: bool = True
    mtp: MtpJoint = field(default_factory=MtpJoint)
    heel: HeelPad = field(default_factory=HeelPad)
    ball: BallPad = field(default_factory=BallPad)
    toe: ToePad = field(default_factory=ToePad)
    patch: SolePatches = field(default_factory=SolePatches)
    feedforward: FeedForward = field(default_factory=FeedForward)


def pack_parameters(params: ModelParameters, pattern: Pattern, t0: float = 0.0,
                    push=(0.0, 0.0, 0.0)) -> np.ndarray:
    """The parameter vector p of the compiled right-hand side (push: the force [N] pushing
    the lower trunk, control/push.py)."""
    coefficients = np.asarray(pattern.coefficients, dtype=float)
    n = (coefficients.shape[1] - 2) // 2
    if coefficients.shape != (N_Q, 2 + 2 * n) or n > N_HARMONICS_MAX:
        raise ValueError(f"pattern coefficients must be ({N_Q}, 2 + 2N), N <= {N_HARMONICS_MAX}")
    padded = np.zeros((N_Q, 2 + 2 * N_HARMONICS_MAX))
    padded[:, :2 + n] = coefficients[:, :2 + n]
    padded[:, 2 + N_HARMONICS_MAX:2 + N_HARMONICS_MAX + n] = coefficients[:, 2 + n:]
    return LAYOUT.pack(
        contact=params.contact.as_list(), contact_on=float(params.contact_on),
        kappa=params.driving.kappa(), nu=params.driving.nu(), psi=params.support.psi(),
        eta=params.support.eta(), support_on=params.support.switches(),
        virtual_on=params.support.virtual_switches(), lever=params.support.lever,
        stabilisers=params.stabilisers.as_list(), push=push, mtp=params.mtp.as_list(),
        heel=params.heel.as_list(), ball=params.ball.as_list(), toe=params.toe.as_list(),
        patch=params.patch.as_list(), t0=t0,
        feedforward=params.feedforward.padded(N_HARMONICS_MAX).ravel(),
        period=pattern.period, pattern=padded.ravel())

