"""The subject's 21-DOF body as a MuJoCo MJCF text, built independently of the ``.bioMod``.

Geometry comes from the Subject and the axes from ``gaitsim.body.skeleton`` only, so MuJoCo's
accelerations are an independent check of biorbd's.  Each body carries all the hinges of its
joint chain (MuJoCo applies a body's joints in order, each about its axis as already turned by
the ones before, like the paper's massless bodies), so qpos holds our q: same coordinates, signs
and names, and for the paper foot the same order (MuJoCo orders joints along its tree, so the
toes foot's MTP joints follow each leg's ankle there, and come last in our q).  Units: m, kg,
kg m^2, rad.
"""

from __future__ import annotations

from xml.sax.saxutils import quoteattr

from gaitsim.common.outputs import starts_with
from gaitsim.common.physics import GRAVITY
from gaitsim.body.skeleton import (ROOT_COORDINATES, SIDES, TRUNK_REVOLUTE, Revolute,
                                   leg_revolutes, mtp_revolute)
from gaitsim.body.subject import CONTACT_POINTS, Subject
from gaitsim.body.toes import TOE_POINTS, foot_parts
from gaitsim.contact import SolePatches

SPHERE_RADIUS = 0.005  # m, the contact spheres (contact=True)
FRICTION = 0.45  # sliding friction of the contact spheres and the ground
# Root joint axes in ROOT_COORDINATES order: slides x, y, z; hinges z (yaw), y (pitch), x (roll).
_ROOT_AXES = ((1, 0, 0), (0, 1, 0), (0, 0, 1), (0, 0, 1), (0, 1, 0), (1, 0, 0))


def _v(values) -> str:
    """Numbers as MJCF text, round-trip exact."""
    return " ".join(repr(float(x)) if x != 0 else "0" for x in values)


def _joint(name: str, axis, kind: str = "hinge") -> str:
    return f'<joint name="{name}" type="{kind}" axis="{_v(axis)}"/>'


def _hinges(chain: tuple[Revolute, ...]) -> list[str]:
    return [_joint(r.name, r.axis) for r in chain]


def _inertial(mass: float, com, diag) -> str:
    return f'<inertial mass="{_v([mass])}" pos="{_v(com)}" diaginertia="{_v(diag)}"/>'


def _look(start, end, d1: float, d2: float, name: str) -> str:
    """A cylinder of the frustum's mean radius [m], for display only: never collides, no mass."""
    return (f'<geom name="{name}" type="cylinder" fromto="{_v(list(start) + list(end))}" '
            f'size="{_v([(d1 + d2) / 4])}" contype="0" conaffinity="0" group="1" '
            f'rgba="0.8 0.6 0.5 0.6"/>')


def _vertical(subject: Subject, name: str, body: str, up: bool) -> list[str]:
    """Inertial and look of a segment standing up from (trunk) or hanging down to (legs) z=0."""
    seg = subject.segments[name]
    mp = seg.mass_properties()
    sign = 1.0 if up else -1.0
    return [_inertial(mp.mass, (0, 0, sign * mp.com), (mp.transverse, mp.transverse, mp.axial)),
            _look((0, 0, 0), (0, 0, sign * seg.length), seg.proximal_diameter,
                  seg.distal_diameter, f"{body}_geom")]


def _foot(subject: Subject, side: str, contact: bool) -> list[str]:
    """Inertial, look, sites and (with contact) spheres of a foot (frustum along +x from heel);
    with the toes foot, the rear part and the toes as a child body on the MTP hinge."""
    seg = subject.segments["foot"]
    x0, z = -subject.heel_to_ankle, -subject.ankle_height + seg.proximal_diameter / 2
    toes = subject.foot_model == "toes"
    parts = foot_parts(subject) if toes else None
    mp = parts.rear if toes else seg.mass_properties()
    x_end = parts.toes_start if toes else x0 + seg.length
    out = [_inertial(mp.mass, (x0 + mp.com, 0, z), (mp.axial, mp.transverse, mp.transverse)),
           _look((x0, 0, z), (x_end, 0, z), seg.proximal_diameter,
                 parts.cut_diameter if toes else seg.distal_diameter, f"foot_{side}_geom")]
    rear = [p for p in CONTACT_POINTS if not (toes and p in TOE_POINTS)]
    out += _sites(subject, side, rear, (0.0, 0.0, 0.0), contact)
    if toes:
        origin = parts.mtp
        m = parts.toes
        local_z = z - origin[2]
        content = [_joint(mtp_revolute(side).name, mtp_revolute(side).axis),
                   _inertial(m.mass, (parts.toes_start + m.com - origin[0], 0, local_z),
                             (m.axial, m.transverse, m.transverse)),
                   _look((parts.toes_start - origin[0], 0, local_z),
                         (x0 + seg.length - origin[0], 0, local_z), parts.cut_diameter,
                         seg.distal_diameter, f"toes_{side}_geom")]
        content += _sites(subject, side, TOE_POINTS, origin, contact)
        out += _body(f"toes_{side}", origin, content)
    return out


def _sites(subject: Subject, side: str, points, origin, contact: bool) -> list[str]:
    """Sites (and with contact, spheres) of contact points, in a body at ``origin`` of the foot
    frame; site names follow gaitsim.body.biomod.marker_names()."""
    medial = 1.0 if side == "r" else -1.0  # contact points: right foot's y is medial (+y)
    out = []
    for point in points:
        x, y, zp = subject.contact_points[point]
        pos = _v((x - origin[0], medial * y - origin[1], zp - origin[2]))
        out.append(f'<site name="{point}_{side}" pos="{pos}" size="{_v([SPHERE_RADIUS])}"/>')
        if contact:
            out.append(f'<geom name="{point}_{side}_sphere" type="sphere" pos="{pos}" '
                       f'size="{_v([SPHERE_RADIUS])}" contype="1" conaffinity="0" '
                       f'{_friction(subject)}/>')
    return out


def _friction(subject: Subject) -> str:
    """The spheres' friction: sliding, and for the heelpad foot's sole patches torsional too
    (MuJoCo's condim 4, its coefficient mu r, contact.SolePatches)."""
    if subject.foot_model != "heelpad":
        return f'friction="{_v([FRICTION])}"'
    torsion = round(FRICTION * SolePatches().radius, 9)
    return f'condim="4" friction="{_v([FRICTION, torsion, 1e-4])}"'


def _body(name: str, pos, content: list[str], children: list[list[str]] = ()) -> list[str]:
    """An MJCF <body> element as indented lines."""
    inner = content + [line for child in children for line in child]
    return ([f'<body name="{name}" pos="{_v(pos)}">'] + ["  " + line for line in inner]
            + ["</body>"])


def _leg(subject: Subject, side: str, contact: bool) -> list[str]:
    """Thigh, shank and foot of one leg, hanging from its hip (right at negative y)."""
    chains, seg = leg_revolutes(side), subject.segments
    lateral = -1.0 if side == "r" else 1.0
    foot = _body(f"foot_{side}", (0, 0, -seg["shank"].length),
                 _hinges(chains["ankle"]) + _foot(subject, side, contact))
    shank = _body(f"shank_{side}", (0, 0, -seg["thigh"].length),
                  _hinges(chains["knee"]) + _vertical(subject, "shank", f"shank_{side}", False),
                  [foot])
    return _body(f"thigh_{side}", (0, lateral * subject.hip_distance / 2, 0),
                 _hinges(chains["hip"]) + _vertical(subject, "thigh", f"thigh_{side}", False),
                 [shank])


def _root(subject: Subject, contact: bool) -> list[str]:
    """The free lower trunk: slides x, y, z, then hinges z, y, x (R = Rz Ry Rx), and its tree."""
    joints = [_joint(n, a, "slide" if i < 3 else "hinge")
              for i, (n, a) in enumerate(zip(ROOT_COORDINATES, _ROOT_AXES))]
    upper = _body("upper_trunk", (0, 0, subject.segments["lower_trunk"].length),
                  _hinges((TRUNK_REVOLUTE,)) + _vertical(subject, "upper_trunk", "upper_trunk",
                                                         True))
    return _body("lower_trunk", (0, 0, 0),
                 joints + _vertical(subject, "lower_trunk", "lower_trunk", True),
                 [upper] + [_leg(subject, side, contact) for side in SIDES])


SIGNATURE = "<!-- written by gaitsim (generated from the subject; edits are overwritten) -->"


def written_by_gaitsim(path) -> bool:
    """Whether an MJCF file starts with the signature mjcf_text puts on its first line."""
    return starts_with(path, [SIGNATURE])


def mjcf_text(subject: Subject, *, contact: bool = False) -> str:
    """The MJCF of ``subject``; ``contact=True`` adds sphere contacts on a ground plane at z=0.

    Without contact, MuJoCo's contact is disabled and every geom is collision-free, so its qacc
    is the rigid-body forward dynamics under gravity and ``qfrc_applied``.  With contact, the ten
    sites' spheres meet the plane through MuJoCo's own soft contact (default solref/solimp) --
    for speed comparisons, not for agreement with our contact law.
    """
    flag = "" if contact else '<flag contact="disable"/>'
    ground = ([f'<geom name="ground" type="plane" size="0 0 1" contype="0" conaffinity="1" '
               f'friction="{_v([FRICTION])}"/>'] if contact else [])
    lines = [SIGNATURE, f"<mujoco model={quoteattr(subject.name)}>",
             '  <compiler angle="radian" inertiafromgeom="false"/>',
             f'  <option gravity="0 0 {_v([-GRAVITY])}">{flag}</option>',
             "  <worldbody>"]
    lines += ["    " + line for line in ground + _root(subject, contact)]
    lines += ["  </worldbody>", "</mujoco>"]
    return "\n".join(lines) + "\n"
