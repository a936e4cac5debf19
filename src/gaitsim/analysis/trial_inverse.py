"""Inverse dynamics of a measured trial, the gait lab's way: joint moments from the measured
motion and force plates, on our body scaled to the subject.

The trial's coordinates are mapped to ours (patterns/opensim.py) in the lab frame (a treadmill
moving at constant speed is as inertial as the floor, so its belt-relative motion needs no
overground shift), low-passed and differentiated twice by central differences.  The plates'
forces and free moments are low-passed at the same cut-off (a common cut-off keeps the motion's
and the forces' timing together: Kristianslund et al. 2012, J Biomech 45:666) and taken at the
motion's samples; each foot's centre of pressure, meaningless while the foot is unloaded, is
held from its loaded samples there.  Kinematics and plates of the shipped subject01 trial share
one time base (its README).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from gaitsim.analysis.inverse import InverseDynamics, Moments, from_wrenches
from gaitsim.analysis.validation import DEFAULT_MASS, DEFAULT_PLATES, stance_starts
from gaitsim.body.skeleton import N_Q, SIDES
from gaitsim.body.subject import Subject, load_subject, scale_subject, with_foot
from gaitsim.common.errors import InputError
from gaitsim.common.parameters import check, param
from gaitsim.common.physics import GRAVITY
from gaitsim.dynamics import Model
from gaitsim.patterns.forceplates import CONTACT_THRESHOLD, ForcePlates, read_force_plates
from gaitsim.patterns.measurements import read_table
from gaitsim.patterns.opensim import to_gaitsim

DEFAULT_MOTION = DEFAULT_PLATES.parent / "subject01_walk1_ik.mot"
DEFAULT_HEIGHT = 1.8034  # m, subject01 (its README)
MIN_SAMPLES = 15  # motion samples inside the plates' record: fewer cannot be filtered


@dataclass(frozen=True)
class Filtering:
    """How the measured signals are smoothed: a second-order Butterworth low-pass run forwards
    and backwards (zero phase, fourth order in effect)."""

    motion_cutoff: float = param(6.0, "Hz", 0.5, 30.0, "cut-off of the coordinates (6 Hz: the "
                                 "gait lab's habit, Winter's residual analysis)")
    force_cutoff: float = param(6.0, "Hz", 0.5, 100.0, "cut-off of the plates' forces and free "
                                "moments (the motion's, so that neither leads the other)")

    def __post_init__(self):
        check(self, "filtering.")


@dataclass(frozen=True)
class MeasuredInverse:
    """A trial's inverse dynamics: the moments, what they were made of (q, qdot, qddot per
    sample; each foot's force (n, 2, 3) [N], centre of pressure (n, 2, 3) [m] and free moment
    (n, 2) [N m]), the right heel strikes [s] within the motion, and the body."""

    moments: Moments
    q: np.ndarray
    qdot: np.ndarray
    qddot: np.ndarray
    force: np.ndarray
    cop: np.ndarray
    free_moment: np.ndarray
    right_strikes: np.ndarray
    subject: Subject
    motion: Path
    grf: Path

    @property
    def weight(self) -> float:
        """The body's weight [N]."""
        return self.subject.segment_mass * GRAVITY


def low_pass(t: np.ndarray, values: np.ndarray, cutoff: float) -> np.ndarray:
    """values (n, ...) sampled at times t [s] low-passed at cutoff [Hz], zero phase."""
    rate = (len(t) - 1) / (t[-1] - t[0])
    if cutoff >= rate / 2:
        raise InputError(f"cut-off {cutoff:g} Hz is not below half the sampling rate "
                         f"({rate:g} Hz)", where="cutoff")
    from scipy import signal  # noqa: PLC0415 (0.5 s to import; every command's start paid it)

    b, a = signal.butter(2, cutoff / (rate / 2))
    return signal.filtfilt(b, a, values, axis=0)


def measured_inverse(motion: str | Path = DEFAULT_MOTION, grf: str | Path = DEFAULT_PLATES,
                     mass: float = DEFAULT_MASS, height: float = DEFAULT_HEIGHT,
                     foot: str | None = None, filtering: Filtering = Filtering(),
                     subject: Subject | None = None) -> MeasuredInverse:
    """The inverse dynamics of a measured trial (OpenSim motion and per-foot GRF files), on the
    average male scaled to the subject's height [m] and mass [kg], with the given foot model
    (toes: the MTPs held at 0, the plates' wrench on the rear foot), or on ``subject`` as it
    is where one is given."""
    plates = read_force_plates(grf)
    if plates.forces is None or plates.cop is None:
        raise InputError("needs each foot's three force components, centre of pressure (_px, "
                         "_py, _pz) and free moment (torque _y) columns", file=plates.path)
    kin = to_gaitsim(read_table(motion), ground_height=plates.ground_height)
    inside = (kin.time >= plates.time[0]) & (kin.time <= plates.time[-1])
    if inside.sum() < MIN_SAMPLES:
        raise InputError(f"only {int(inside.sum())} of its samples fall within the plates' "
                         f"record ({plates.time[0]:g}-{plates.time[-1]:g} s); at least "
                         f"{MIN_SAMPLES} are needed", file=kin.path, where="time")
    t = kin.time[inside]
    if subject is None:
        subject = scale_subject(with_foot(load_subject(None), foot), height, mass)
    model = Model(subject)
    q = np.zeros((len(t), model.n_q))
    q[:, :N_Q] = low_pass(t, _unwrapped(kin.q[inside]), filtering.motion_cutoff)
    qdot = np.gradient(q, t, axis=0)
    qddot = np.gradient(qdot, t, axis=0)
    force, cop, free = _wrenches(plates, t, filtering.force_cutoff)
    moments = from_wrenches(t, q, qdot, qddot, force, cop, free, model, InverseDynamics(model))
    strikes = stance_starts(plates.time, plates.vertical["r"])
    strikes = strikes[(strikes >= t[0]) & (strikes <= t[-1])]
    return MeasuredInverse(moments, q, qdot, qddot, force, cop, free, strikes, subject,
                           kin.path, plates.path)


def _unwrapped(q: np.ndarray) -> np.ndarray:
    """The root's angles without 2 pi jumps, so that the filter sees them smooth."""
    q = q.copy()
    q[:, 3:6] = np.unwrap(q[:, 3:6], axis=0)
    return q


def _wrenches(plates: ForcePlates, t: np.ndarray, cutoff: float):
    """Each foot's force (n, 2, 3), centre of pressure (n, 2, 3) and free moment (n, 2) at the
    times t: forces and moments low-passed, the centre of pressure held from loaded samples."""
    force, cop, free = [], [], []
    for s in SIDES:
        loaded = plates.vertical[s] > CONTACT_THRESHOLD
        if not loaded.any():
            raise InputError(f"the {'right' if s == 'r' else 'left'} foot is never loaded "
                             f"(vertical force above {CONTACT_THRESHOLD:g} N)", file=plates.path)
        smooth = low_pass(plates.time, plates.forces[s], cutoff)
        force.append(np.column_stack([np.interp(t, plates.time, c) for c in smooth.T]))
        cop.append(np.column_stack([np.interp(t, plates.time[loaded], c[loaded])
                                    for c in plates.cop[s].T]))
        moment = low_pass(plates.time, plates.free_moment[s], cutoff)
        free.append(np.interp(t, plates.time, moment))
    return np.stack(force, axis=1), np.stack(cop, axis=1), np.stack(free, axis=1)
