"""From the OpenSim gait2392 and Rajagopal (2016) coordinate sets to gaitsim's 21 coordinates.

OpenSim's lab frame is +X forward, +Y up, +Z right; ours is x forward, y left, z up, so a lab
vector v becomes C v with C = [[1,0,0],[0,0,-1],[0,1,0]] and a lab rotation R becomes C R C^T.
The pelvis (ground_pelvis joint: body-fixed Z tilt, X list, Y rotation) becomes the lower trunk:
its orientation is re-expressed as our intrinsic zyx (yaw, pitch, roll), and its origin is moved
to the midpoint of the hip joint centres.  Joint angles map one to one, except:
trunk_flexion = -lumbar_extension, knee_flexion = -knee_angle (gait2392) or +knee_angle
(Rajagopal, and the models made from it that drop its knee_angle_beta columns, as OpenCap's
Lai-Uhlrich model does: there a walking knee's median angle, positive, tells them from
gait2392's, whose knee flexes negative).  The data lack knee axial rotation and ankle
inversion (subtalar locked in IK): those get neutral (zero) patterns and are reported as such.
Angles and positions no person in a lab has (JOINT_LIMIT, HEADING_LIMIT, LAB_REACH) are refused
where they stand.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from gaitsim.body.skeleton import COORDINATES, SIDES
from gaitsim.common.errors import InputError
from gaitsim.patterns.measurements import LAB_REACH, Table
from gaitsim.patterns.pattern import JOINT_LIMIT

LAB_TO_WORLD = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])
NEUTRAL_JOINTS = ("knee_rotation", "ankle_inversion")
FULL_TURN = 2.0 * np.pi  # rad: walking angles in radians never exceed this; in degrees they do
# rad: the pelvis's heading may add up turn after turn over a trial that walks in circles, but
# not a hundred times.  Its tilt, its list and every joint stay within a half turn (JOINT_LIMIT).
HEADING_LIMIT = 100 * FULL_TURN


@dataclass(frozen=True)
class CoordinateSet:
    """One OpenSim model's coordinates: the generic (unscaled) hip-centre midpoint in its pelvis
    frame (m) and the sign that turns its knee_angle into knee flexion (-)."""

    name: str
    hip_midpoint: tuple[float, float, float]
    knee_flexion_sign: float


GAIT2392 = CoordinateSet("gait2392", (-0.0707, -0.0661, 0.0), -1.0)
RAJAGOPAL = CoordinateSet("rajagopal", (-0.0563, -0.0785, 0.0), 1.0)
RAJAGOPAL_KNEE_ONLY = CoordinateSet("rajagopal (no knee_angle_beta; the knee flexes positive)",
                                    RAJAGOPAL.hip_midpoint, 1.0)
PELVIS = ("pelvis_tilt", "pelvis_list", "pelvis_rotation")


@dataclass(frozen=True)
class Kinematics:
    """Measured motion in gaitsim coordinates: time (s) and q (samples x 21; rad and m)."""

    path: Path
    rows: str
    coordinate_set: str
    time: np.ndarray
    q: np.ndarray
    neutral: tuple[str, ...]
    notes: tuple[str, ...]


def identify(table: Table) -> CoordinateSet:
    """gait2392 or Rajagopal from the column names, and without Rajagopal's knee_angle_beta
    from the knees' median sign; anything else is an unknown set."""
    if "pelvis_tilt" not in table.columns or "hip_flexion_r" not in table.columns:
        raise InputError("unknown coordinate set: expected the OpenSim gait2392 or Rajagopal "
                         "names (pelvis_tilt, hip_flexion_r, knee_angle_r, ...)",
                         file=table.path, where=f"line {table.names_line}")
    if "knee_angle_r_beta" in table.columns:
        return RAJAGOPAL
    knees = np.concatenate([table.column(f"knee_angle_{s}") for s in SIDES])
    return RAJAGOPAL_KNEE_ONLY if np.median(knees) > 0 else GAIT2392


def to_gaitsim(table: Table, ground_height: float = 0.0) -> Kinematics:
    """Map a motion table to our 21 coordinates; ground_height (m) is the lab Y of the ground."""
    cset = identify(table)
    joints = _joint_angles(table, cset)
    scale, note = _angle_scale(table, [*joints.values(), *(table.column(n) for n in PELVIS)])
    _check_plausible(table, scale)
    _check_knees_in_degrees(table, scale)
    q = np.zeros((len(table.time), len(COORDINATES)))
    for name, values in joints.items():
        q[:, COORDINATES.index(name)] = scale * values
    q[:, 0:6] = _lower_trunk(table, cset, scale, ground_height)
    neutral = tuple(f"{j}_{s}" for s in SIDES for j in NEUTRAL_JOINTS)
    notes = (f"coordinate set {cset.name}", note,
             f"neutral (no data): {', '.join(neutral)}",
             f"ignored columns: {', '.join(_ignored(table))}", *table.warnings)
    return Kinematics(table.path, table.rows, cset.name, table.time, q, neutral, notes)


def _joint_angles(table: Table, cset: CoordinateSet) -> dict[str, np.ndarray]:
    """Our revolute angles (in the file's unit) from the OpenSim columns."""
    angles = {"trunk_flexion": -table.column("lumbar_extension")}
    for s in SIDES:
        for ours, theirs in (("hip_flexion", "hip_flexion"), ("hip_adduction", "hip_adduction"),
                             ("hip_rotation", "hip_rotation"),
                             ("ankle_dorsiflexion", "ankle_angle")):
            angles[f"{ours}_{s}"] = table.column(f"{theirs}_{s}")
        angles[f"knee_flexion_{s}"] = cset.knee_flexion_sign * table.column(f"knee_angle_{s}")
    return angles


def _angle_scale(table: Table, angles: list[np.ndarray]) -> tuple[float, str]:
    """rad per file unit: inDegrees=yes unless every angle stays within a full turn's value in
    radians (walking in degrees exceeds it: the knee alone flexes some 60 deg), which says the
    file holds radians under a wrong flag, and is refused; when the flag is absent or says
    radians while angles exceed a full turn (a known OpenSim 3.x RRA header defect), degrees,
    with a note."""
    largest = max(float(np.max(np.abs(a))) for a in angles)
    if table.in_degrees:
        if largest <= FULL_TURN:
            raise InputError(f"inDegrees=yes, but no joint angle exceeds {largest:.3g}: walking "
                             "in degrees does (the knee alone flexes some 60 deg); these look "
                             "like radians, so fix the flag", file=table.path, where="inDegrees")
        return np.pi / 180.0, "angles in degrees (inDegrees=yes)"
    said = "inDegrees=no" if table.in_degrees is False else "no inDegrees flag"
    if largest > FULL_TURN:
        return np.pi / 180.0, (f"angles read as degrees although the header has {said}: they "
                               f"reach {largest:.1f}, more than a full turn in radians")
    return 1.0, f"angles in radians ({said})"


def _check_plausible(table: Table, scale: float) -> None:
    """Refuse the first angle (in the file's unit, scale rad each) or pelvis position beyond
    what a person in a lab has: such a value would reach the fit and the inverse dynamics as
    NaN or a scipy traceback."""
    unit = "rad" if scale == 1.0 else "deg"
    for name in _used(table):
        if name in ("pelvis_tx", "pelvis_ty", "pelvis_tz"):
            table.check_within(name, LAB_REACH, "m", "no lab is that large; is the pelvis "
                               "position in metres?")
        elif name == "pelvis_rotation":
            table.check_within(name, HEADING_LIMIT / scale, unit, "the pelvis would have "
                               "turned a hundred times")
        else:
            what = "the pelvis tilts or lists" if name in PELVIS else "a joint turns"
            table.check_within(name, JOINT_LIMIT / scale, unit, f"no further than half a turn "
                               f"either way {what}")


def _check_knees_in_degrees(table: Table, scale: float) -> None:
    """In a file of degrees, refuse a knee column that flexes over less than a full turn's
    value in radians: a walking knee flexes some 60 deg, so that column holds radians among
    degrees (OpenSim writes a coordinate that is not a plain rotation, a coupled one say,
    unconverted) and would walk a knee that never bends."""
    if scale == 1.0:
        return
    for side in SIDES:
        name = f"knee_angle_{side}"
        values = table.column(name)
        span = float(np.ptp(values))
        if span < FULL_TURN:
            raise InputError(f"flexes over {span:.3g} only in a file of degrees, where a "
                             "walking knee flexes some 60 deg: these look like radians among "
                             "degrees (a coordinate OpenSim writes unconverted)",
                             file=table.path, where=f"column {name!r}")


def _lower_trunk(table: Table, cset: CoordinateSet, scale: float,
                 ground_height: float) -> np.ndarray:
    """tx, ty, tz (m; hip-centre midpoint, height above ground) and yaw, pitch, roll (rad)."""
    from scipy.spatial.transform import Rotation  # 0.4 s to import: only when fitting

    tilt, tilt_list, rotation = (scale * table.column(n) for n in PELVIS)
    pelvis = Rotation.from_euler("ZXY", np.column_stack([tilt, tilt_list, rotation]))
    origin = np.column_stack([table.column(f"pelvis_{a}") for a in ("tx", "ty", "tz")])
    hips_lab = origin + pelvis.apply(np.array(cset.hip_midpoint))
    hips_lab[:, 1] -= ground_height
    change = Rotation.from_matrix(LAB_TO_WORLD)
    yaw_pitch_roll = (change * pelvis * change.inv()).as_euler("ZYX")
    return np.column_stack([hips_lab @ LAB_TO_WORLD.T, yaw_pitch_roll])


def _used(table: Table) -> list[str]:
    """The columns read into the 21 coordinates, in the file's order."""
    used = {"lumbar_extension", *PELVIS, "pelvis_tx", "pelvis_ty", "pelvis_tz"}
    used |= {f"{j}_{s}" for s in SIDES for j in ("hip_flexion", "hip_adduction", "hip_rotation",
                                                 "knee_angle", "ankle_angle")}
    return [n for n in table.columns if n in used]


def _ignored(table: Table) -> list[str]:
    """Columns the 21-DOF model has no place for (lumbar bending, subtalar, mtp, arms...)."""
    used = set(_used(table))
    return [n for n in table.columns if n not in used]
