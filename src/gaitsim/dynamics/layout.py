"""The parameter vector p of the compiled right-hand side, and what its outputs stack.

Gains, switches, the contact constants, the pattern's coefficients and the chunk's start time
are entries of p, so one compiled library serves every run of a subject.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gaitsim.body.skeleton import N_Q
from gaitsim.body.subject import N_POINTS
from gaitsim.control.stabilisers import N_GAINS
from gaitsim.patterns.pattern import MAX_HARMONICS

N_HARMONICS_MAX = MAX_HARMONICS  # the compiled function takes this many (fewer are zero-padded)
FEET = (slice(0, N_POINTS // 2), slice(N_POINTS // 2, N_POINTS))  # contact points: right, left
N_LANDMARKS = 3  # knee_r, knee_l, head


def outputs(n_q: int) -> tuple[tuple[str, tuple[int, ...]], ...]:
    """What the output function of a model with n_q coordinates stacks per sample: name and
    shape (column-major inside the stack).  ``target`` holds the pattern's 21 coordinates."""
    return (("qddot", (n_q,)), ("positions", (3, N_POINTS)), ("forces", (3, N_POINTS)),
            ("driving", (15,)), ("support", (6,)), ("landmarks", (3, N_LANDMARKS)),
            ("weights", (2,)), ("target", (N_Q,)), ("virtual", (15,)), ("wanted", (6,)),
            ("spin", (2,)))


@dataclass(frozen=True)
class Layout:
    """Named blocks of the parameter vector p, in order."""

    blocks: tuple[tuple[str, int], ...] = (
        ("contact", 6), ("contact_on", 1), ("kappa", 15), ("nu", 15),
        ("psi", 6), ("eta", 6), ("support_on", 6), ("virtual_on", 6), ("lever", 1),
        ("stabilisers", N_GAINS), ("push", 3), ("mtp", 2), ("heel", 3), ("ball", 3), ("toe", 3),
        ("patch", 1), ("t0", 1), ("period", 1), ("pattern", N_Q * (2 + 2 * N_HARMONICS_MAX)),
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
