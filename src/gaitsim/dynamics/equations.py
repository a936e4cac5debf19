"""The equations of motion as one CasADi expression: x' = f(t, x, p) with x = (q, qdot).

It holds everything: rigid-body dynamics (biorbd-casadi), the ten contact forces, the driving
torques, the supporting wrench, the toes' passive MTP torques (toes foot), and the gait-pattern
targets as Fourier series of t, with every constant an entry of p (layout.py).  The pattern
drives the paper's 21 coordinates; the toes foot's two MTP coordinates follow them in q.
"""

from __future__ import annotations

import tempfile
from functools import cached_property
from pathlib import Path

import casadi as ca

from gaitsim.body.biomod import biomod_text, marker_names
from gaitsim.body.skeleton import JOINTS, N_Q, N_REVOLUTES, N_ROOT, ROOT, SIDES, coordinates
from gaitsim.body.subject import CONTACT_POINTS, N_POINTS, POINTS_PER_FOOT, Subject
from gaitsim.body.toes import BALL_POINTS, HEEL_POINTS, TOE_POINTS
from gaitsim.contact import padded_law, point_force, spin_moment
from gaitsim.control.driving import driving_torque
from gaitsim.control.phases import support_weight
from gaitsim.control.stabilisers import target_offsets
from gaitsim.control.support import supporting_wrench
from gaitsim.control.toes import mtp_torque
from gaitsim.control.virtual import cartesian_moment, leg_shares, lever_position
from gaitsim.dynamics.layout import FOOT_POINTS, LAYOUT, N_HARMONICS_MAX, N_LANDMARKS, outputs
from gaitsim.patterns.pattern import fourier_targets

FLAT = {"cse": True}  # expanded to SX with each common subexpression evaluated once (CasADi's
# cse): the same values to the bit in a sixth fewer operations


class Model:
    """A subject's multibody model and its symbolic pieces.

    coordinates: the names of q, the paper's 21 and, with the toes foot, the two MTPs
    (n_q in all); outputs: what the output function stacks (layout.outputs); pads: the
    contact points under the heelpad foot's pads, each with its pad's name in p ("heel",
    "ball", "toe"; none for the other feet); patched: whether the feet's points are sole
    patches that resist turning (the heelpad foot's, contact.SolePatches).
    """

    def __init__(self, subject: Subject):
        self.subject = subject
        self.biomod = biomod_text(subject)
        self.coordinates = coordinates(subject.foot_model)
        self.n_q = len(self.coordinates)
        self.outputs = outputs(self.n_q)
        self.marker_names = marker_names()
        self.pads = pads(subject.foot_model)
        self.patched = subject.foot_model == "heelpad"

    @cached_property
    def biorbd(self):
        """The biorbd-casadi model of the biomod text, made when first needed: a run whose
        compiled library is cached never needs it, and importing biorbd-casadi takes most of
        a cached start (about 1 s)."""
        import biorbd_casadi as biorbd

        with tempfile.TemporaryDirectory() as tmp:
            path = Path(tmp) / "model.bioMod"
            path.write_text(self.biomod)
            model = biorbd.Model(str(path))
        assert model.nbQ() == self.n_q
        assert model.nbMarkers() == N_POINTS + N_LANDMARKS
        return model

    @cached_property
    def segment_names(self) -> list[str]:
        """The biorbd segments' names, in biorbd's order."""
        return [self.biorbd.segment(i).name().to_string() for i in range(self.biorbd.nbSegment())]

    def segment_index(self, name: str) -> int:
        """The biorbd index of the segment called name."""
        return self.segment_names.index(name)

    def full_pose(self, q):
        """A pattern's pose (21, CasADi) as this model's q: the toes at rest (MTP angle 0)."""
        return ca.vertcat(q, ca.DM.zeros(self.n_q - N_Q)) if self.n_q > N_Q else q

    def pose_function(self, name: str, output) -> ca.Function:
        """A function of a pattern's pose (21) -> output(model q), expanded to SX."""
        q = ca.MX.sym("q", N_Q)
        return ca.Function(name, [q], [output(self.full_pose(q))]).expand()

    def contact_kinematics(self, q, qdot):
        """Positions (3 x 10), velocities (3 x 10) and Jacobians of the contact points, and
        the positions of the landmarks (3 x 3)."""
        jac = [j.to_mx() for j in self.biorbd.markersJacobian(q)][:N_POINTS]
        markers = [m.to_mx() for m in self.biorbd.markers(q)]
        pos = ca.horzcat(*markers[:N_POINTS])
        vel = ca.horzcat(*[j @ qdot for j in jac])
        return pos, vel, jac, ca.horzcat(*markers[N_POINTS:])

    @cached_property
    def pair_forces(self) -> ca.Function:
        """(q, qdot, F, M, anchors, J_anchor_r, J_anchor_l) -> generalized forces (right leg,
        left leg) of +W on the lower trunk and -W on each foot, both at the hip-centre midpoint
        P (control/virtual.py); their root components vanish.  anchors: a contact point on each
        foot (3 x 2) with its Jacobian, taken from the contact kinematics so that the
        right-hand side computes them once."""
        q, qdot = ca.MX.sym("q", self.n_q), ca.MX.sym("qdot", self.n_q)
        force, moment = ca.MX.sym("F", 3), ca.MX.sym("M", 3)
        anchors = ca.MX.sym("anchors", 3, 2)
        jacobians = [ca.MX.sym(f"J_{side}", 3, self.n_q) for side in ("r", "l")]
        omega = {n: self.biorbd.segmentAngularVelocity(q, qdot, self.segment_index(n)).to_mx()
                 for n in ("lower_trunk", "foot_r", "foot_l")}
        out = []
        for k, side in enumerate(SIDES):
            v_foot = jacobians[k] @ qdot + ca.cross(omega[f"foot_{side}"], q[:3] - anchors[:, k])
            power = ca.dot(qdot[:3] - v_foot, force) + ca.dot(
                omega["lower_trunk"] - omega[f"foot_{side}"], moment)
            out.append(ca.gradient(power, qdot))
        return ca.Function("pair_forces", [q, qdot, force, moment, anchors, *jacobians], out)

    def anchored_pair_forces(self, q, qdot, force, moment, pos, jac):
        """pair_forces with the first contact point of each foot as its anchor."""
        a = (0, POINTS_PER_FOOT)
        return self.pair_forces(q, qdot, force, moment, pos[:, a], jac[a[0]], jac[a[1]])

    @cached_property
    def pair_forces_function(self) -> ca.Function:
        """pair_forces as a function of (q, qdot, F, M) alone, for checks."""
        q, qdot = ca.MX.sym("q", self.n_q), ca.MX.sym("qdot", self.n_q)
        force, moment = ca.MX.sym("F", 3), ca.MX.sym("M", 3)
        pos, _, jac, _ = self.contact_kinematics(q, qdot)
        return ca.Function("pair_forces_check", [q, qdot, force, moment],
                           self.anchored_pair_forces(q, qdot, force, moment, pos, jac))

    def terms(self, t, x, p) -> dict:
        """Every force of the model at state x: the common core of the RHS and the outputs.

        Time is t0 + t: the integrator runs each chunk from t = 0 with its start in p.
        """
        q, qdot = x[:self.n_q], x[self.n_q:]
        b = LAYOUT.split(p)
        target, dtarget, feedforward = targets(t, b)
        pos, vel, jac, landmarks = self.contact_kinematics(q, qdot)
        forces = contact_forces(pos, vel, b, self.pads)
        fz_feet = foot_fz(forces)
        weights, centres = weights_of(fz_feet), feet_centres(pos)
        offsets = target_offsets(q, target[ROOT] - q[ROOT], dtarget[ROOT] - qdot[ROOT], weights,
                                 b["stabilisers"], ca.vertcat(*[c[1] for c in centres]))
        drive = driving_torque(q[JOINTS], qdot[JOINTS], target[JOINTS] + offsets, dtarget[JOINTS],
                               b["kappa"], b["nu"]) + feedforward
        law = supporting_wrench(q[ROOT], qdot[ROOT], target[ROOT], dtarget[ROOT], b["psi"],
                                b["eta"], 1.0)
        support, wanted = b["support_on"] * law, b["virtual_on"] * law  # outside, by the legs
        shares = leg_shares(weights, lever_position(q[:2], *centres), b["lever"])
        virtual = self._virtual_torques(q, qdot, wanted, shares, pos, jac)
        pushed = support + ca.vertcat(b["push"], ca.DM.zeros(3))  # world forces on the trunk
        tau = ca.vertcat(pushed, drive + virtual, self.passive(q, qdot, b))
        for i in range(N_POINTS):
            tau += jac[i].T @ forces[:, i]
        rows = self.turning_rows(q) if self.patched else []
        spin = self.spin_moments(qdot, b, fz_feet, rows)
        for row, moment in zip(rows, ca.vertsplit(spin)):
            tau += row.T * moment
        qddot = self.biorbd.ForwardDynamics(q, qdot, tau).to_mx()
        return {"qddot": qddot, "positions": pos, "velocities": vel, "forces": forces,
                "driving": drive, "support": support, "target": target, "landmarks": landmarks,
                "weights": weights, "virtual": virtual, "wanted": wanted, "spin": spin}

    @cached_property
    def turning_rows_function(self) -> ca.Function:
        """q -> each foot's (right, left) row (1 x n_q) of d omega_z / d qdot: the foot's rate
        of turning about the vertical is row @ qdot, and a moment Mz on it is row^T Mz."""
        q, qdot = ca.MX.sym("q", self.n_q), ca.MX.sym("qdot", self.n_q)
        rows = [ca.jacobian(self.biorbd.segmentAngularVelocity(
            q, qdot, self.segment_index(f"foot_{side}")).to_mx()[2], qdot) for side in ("r", "l")]
        return ca.Function("turning_rows", [q, qdot], rows)

    def turning_rows(self, q):
        """turning_rows_function at q (omega is linear in qdot: its rows do not depend on it)."""
        return self.turning_rows_function(q, ca.DM.zeros(self.n_q))

    @staticmethod
    def spin_moments(qdot, b: dict, fz_feet, rows):
        """Each foot's torsional friction moment about the vertical (2) [N m] from its turning
        row (turning_rows): its sole patches' (patch_moment) for the heelpad foot, zero for the
        feet of points only (no rows)."""
        if not rows:
            return ca.MX.zeros(2)
        return ca.vertcat(*[patch_moment(row @ qdot, fz, b)
                            for row, fz in zip(rows, ca.vertsplit(fz_feet))])

    def passive(self, q, qdot, b: dict):
        """The toes' passive MTP torques (none for the paper foot)."""
        mtp = ca.vertsplit(b["mtp"])
        return mtp_torque(q[N_Q:], qdot[N_Q:], *mtp) if self.n_q > N_Q else ca.MX(0, 1)

    def _virtual_torques(self, q, qdot, wanted, shares, pos, jac):
        """The legs' joint torques (15) that produce the wanted wrench on the trunk, each leg's
        times its share (control/virtual.py)."""
        share_r, share_l = shares
        tau_r, tau_l = self.leg_torques(q, qdot, wanted, pos, jac)
        return share_r * tau_r + share_l * tau_l

    def leg_torques(self, q, qdot, wanted, pos, jac):
        """Each leg's joint torques (15) that would produce the wanted wrench W alone."""
        moment = cartesian_moment(q[3], q[4], wanted[3:])
        legs = self.anchored_pair_forces(q, qdot, wanted[:3], moment, pos, jac)
        return [tau[JOINTS] for tau in legs]

    @cached_property
    def symbols(self):
        return ca.MX.sym("t"), ca.MX.sym("x", 2 * self.n_q), ca.MX.sym("p", LAYOUT.size)

    def dae_function(self) -> ca.Function:
        """x' = f(t, x, p) with CasADi's DAE signature, expanded to SX for flat C code."""
        t, x, p = self.symbols
        ode = ca.vertcat(x[self.n_q:], self.terms(t, x, p)["qddot"])
        empty = ca.MX(0, 1)
        f = ca.Function("dae", [t, x, ca.MX(0, 1), p, ca.MX(0, 1)], [ode, empty, empty, empty],
                        ["t", "x", "z", "p", "u"], ["ode", "alg", "quad", "zero"])
        return f.expand("dae", FLAT)

    def output_function(self) -> ca.Function:
        """The quantities results are made of, at one instant, stacked in one column."""
        t, x, p = self.symbols
        r = self.terms(t, x, p)
        return ca.Function("outputs", [t, x, p],
                           [ca.vertcat(*[ca.vec(r[n]) for n, _ in self.outputs])],
                           ["t", "x", "p"], ["outputs"]).expand("outputs", FLAT)

    def energy_function(self) -> ca.Function:
        """Kinetic and potential energy [J], linear and angular momentum (about the CoM)."""
        q, qdot = ca.MX.sym("q", self.n_q), ca.MX.sym("qdot", self.n_q)
        m = self.biorbd
        ke = m.KineticEnergy(q, qdot).to_mx()
        pe = m.PotentialEnergy(q).to_mx()
        lin = m.mass().to_mx() * m.CoMdot(q, qdot).to_mx()
        ang = m.angularMomentum(q, qdot).to_mx()
        return ca.Function("energy", [q, qdot], [ke, pe, lin, ang], ["q", "qdot"],
                           ["kinetic", "potential", "linear", "angular"])


def pads(foot_model: str) -> dict[int, str]:
    """The contact points (of both feet's N_POINTS) under a pad, each with its pad's name in p:
    the heelpad foot's heel points ("heel"), metatarsal points ("ball") and toe point ("toe"),
    none for the other feet."""
    if foot_model != "heelpad":
        return {}
    per_foot = len(CONTACT_POINTS)
    return {side * per_foot + CONTACT_POINTS.index(name): pad for side in (0, 1)
            for pad, names in (("heel", HEEL_POINTS), ("ball", BALL_POINTS), ("toe", TOE_POINTS))
            for name in names}


def point_law(b: dict, pad: str | None) -> list:
    """The contact law's constants at a point: under the named pad's ratios, if any."""
    law = ca.vertsplit(b["contact"])
    return padded_law(law, ca.vertsplit(b[pad])) if pad else law


def patch_moment(omega_z, fz, b: dict):
    """A foot's sole-patch moment about the vertical (contact.spin_moment) at its turning rate
    omega_z and vertical force fz, from the split parameter vector b."""
    _, _, _, mu, lambda_, _ = ca.vertsplit(b["contact"])
    return b["contact_on"] * spin_moment(omega_z, fz, b["patch"], mu, lambda_)


def contact_forces(pos, vel, b: dict, pads: dict[int, str]):
    """The ground's force (3 x 10) on each contact point, from the split parameter vector b
    (pads: the points under a pad, Model.pads)."""
    return ca.horzcat(*[b["contact_on"] * point_force(pos[:, i], vel[:, i],
                                                      *point_law(b, pads.get(i)))
                        for i in range(N_POINTS)])


def targets(t, b: dict):
    """The pattern's targets and their rates (21 each) and the driving torques' feedforward
    (15, control/feedforward.py) at time t0 + t: both series of the stride on one basis, its
    sines and cosines evaluated once."""
    rows = ca.vertcat(ca.reshape(b["pattern"], 2 + 2 * N_HARMONICS_MAX, N_Q).T,
                      ca.reshape(b["feedforward"], 2 + 2 * N_HARMONICS_MAX, N_REVOLUTES).T)
    value, rate = fourier_targets(b["t0"] + t, b["period"], rows)
    return value[:N_Q], rate[:N_Q], value[N_Q:]


def foot_fz(forces):
    """Each foot's vertical contact force [N] (right, left)."""
    return ca.vertcat(*[ca.sum2(forces[2, s]) for s in FOOT_POINTS])


def feet_centres(pos):
    """Each foot's (right, left) horizontal centre, the mean of its contact points [m]."""
    return [ca.sum2(pos[:2, s]) / POINTS_PER_FOOT for s in FOOT_POINTS]


def trunk_between_feet(q, pos):
    """lever_position of the trunk between the feet's centres."""
    return lever_position(q[:2], *feet_centres(pos))


def weights_of(foot_fz):
    """Support weights (right, left) from the feet's vertical forces."""
    return ca.vertcat(*[support_weight(f) for f in ca.vertsplit(foot_fz)])
