"""The parameter vector p of the compiled right-hand side, and what its outputs stack.

Gains, switches, the contact constants, the pattern's coefficients and the chunk's start time
are entries of p, so one compiled library serves every run of a subject.
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from gaitsim.body.skeleton import N_AXES, N_Q, N_REVOLUTES, N_ROOT, SIDES
from gaitsim.body.subject import N_POINTS, POINTS_PER_FOOT
from gaitsim.contact import BallPad, ContactParameters, HeelPad, SolePatches, ToePad
from gaitsim.control.toes import MtpJoint
from gaitsim.control.stabilisers import N_GAINS
from gaitsim.patterns.pattern import MAX_HARMONICS

N_HARMONICS_MAX = MAX_HARMONICS  # the compiled function takes this many (fewer are zero-padded)
FOOT_POINTS = tuple(slice(i * POINTS_PER_FOOT, (i + 1) * POINTS_PER_FOOT)
                    for i in range(len(SIDES)))  # each side's contact points: right, left
N_LANDMARKS = 3  # knee_r, knee_l, head


def outputs(n_q: int) -> tuple[tuple[str, tuple[int, ...]], ...]:
    """What the output function of a model with n_q coordinates stacks per sample: name and
    shape (column-major inside the stack).  ``target`` holds the pattern's 21 coordinates."""
    feet = len(SIDES)
    return (("qddot", (n_q,)), ("positions", (N_AXES, N_POINTS)),
            ("forces", (N_AXES, N_POINTS)), ("driving", (N_REVOLUTES,)), ("support", (N_ROOT,)),
            ("landmarks", (N_AXES, N_LANDMARKS)), ("weights", (feet,)), ("target", (N_Q,)),
            ("virtual", (N_REVOLUTES,)), ("wanted", (N_ROOT,)), ("spin", (feet,)))


def _size(group) -> int:
    """The entries of p a parameter group takes: one per field."""
    return len(fields(group))


@dataclass(frozen=True)
class Layout:
    """Named blocks of the parameter vector p, in order."""

    blocks: tuple[tuple[str, int], ...] = (
        ("contact", _size(ContactParameters)), ("contact_on", 1), ("kappa", N_REVOLUTES),
        ("nu", N_REVOLUTES), ("psi", N_ROOT), ("eta", N_ROOT), ("support_on", N_ROOT),
        ("virtual_on", N_ROOT), ("lever", 1), ("stabilisers", N_GAINS), ("push", N_AXES),
        ("mtp", _size(MtpJoint)), ("heel", _size(HeelPad)), ("ball", _size(BallPad)),
        ("toe", _size(ToePad)), ("patch", _size(SolePatches)), ("t0", 1), ("period", 1),
        ("pattern", N_Q * (2 + 2 * N_HARMONICS_MAX)),
        ("feedforward", N_REVOLUTES * (2 + 2 * N_HARMONICS_MAX)),
    )

    @property
    def size(self) -> int:
        return sum(n for _, n in self.blocks)

    def slices(self) -> dict[str, slice]:
        out, start = {}, 0
        for name, n in self.blocks:
            out[name] = slice(start, start + n)
            start += n
        return out

    def split(self, p) -> dict:
        return {name: p[s] for name, s in self.slices().items()}

    def pack(self, **values) -> np.ndarray:
        p = np.full(self.size, np.nan)
        for name, s in self.slices().items():
            v = np.asarray(values[name], dtype=float).ravel()
            if v.size != s.stop - s.start:
                raise ValueError(f"parameter block {name} needs {s.stop - s.start} values")
            p[s] = v
        return p


LAYOUT = Layout()
