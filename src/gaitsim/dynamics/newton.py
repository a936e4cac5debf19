"""The Newton Jacobian CVODES uses: d f / d x with the stiff forces exact, the inertia frozen;
and its parts M and [K, D], from which the direct driver sets its Newton matrix up."""

from __future__ import annotations

import casadi as ca

from gaitsim.body.skeleton import JOINTS, N_Q, N_ROOT, ROOT, parents
from gaitsim.body.subject import N_POINTS
from gaitsim.contact import point_force
from gaitsim.control.support import supporting_wrench
from gaitsim.control.virtual import leg_shares
from gaitsim.dynamics.equations import (FLAT, Model, contact_forces, foot_fz, patch_moment,
                                        point_law, targets, trunk_between_feet, weights_of)
from gaitsim.dynamics.layout import LAYOUT
from gaitsim.dynamics.tree import ltdl, solve


def newton_matrix(model: Model) -> ca.Function:
    """M and the stiff forces' slopes [K, D] (n_q x n_q, n_q x 2 n_q, their sparsity kept):
    d qddot/dx ~ M^-1 [K, D] (dae_jacobian).  The direct driver sets CVODES's Newton matrix up
    from them with its lower rows times M, [[I, -gamma I], [-gamma K, M - gamma D]], so that no
    solve with M is needed (simulate/cvodes_driver.c); the Newton iterations are the same."""
    t, x, p = model.symbols
    mass, stiffness, damping = _newton_parts(model, t, x, p)
    return ca.Function("newton", [t, x, p], [mass, ca.horzcat(stiffness, damping)],
                       ["t", "x", "p"], ["mass", "slopes"]).expand("newton", FLAT)


def dae_jacobian(model: Model, dae: ca.Function, newton: ca.Function | None = None
                 ) -> ca.Function:
    """The Newton Jacobian CVODES uses, in CasADi's ``jac_dae`` signature: d ode/dx with
    the stiff forces exact and the inertia frozen,

        d qddot/dq    ~ M^-1 (sum_i J_i^T dF_i/dp J_i - K),
        d qddot/dqdot ~ M^-1 (sum_i J_i^T dF_i/dv J_i - D),

    F_i the contact law at point i (position p, velocity v, Jacobian J_i), K and D the
    stiffness and damping of the driving torques, of the toes' MTP springs (toes foot), of the
    supporting wrench where it is on,
    and of the virtual support: its gains through the legs' map from wrench to torques (the
    map held fixed), and its hand-over between the legs, which follows the feet's contact
    forces (without it Newton failed on a third of the start's steps, docs/model.md).
    M^-1 is applied by solving with M along the kinematic tree (tree.py), in fewer operations
    than biorbd's M^-1 times both matrices.  CVODES needs the Jacobian only for its Newton
    iterations; the error test on f sets the accuracy.  Dropping the slow terms (dM/dq,
    Coriolis and gravity, the stabilisers' dependence on the state, the friction's on q through
    the points' velocities) changes results only within the tolerance, and halves the compile
    time against the exact Jacobian (docs/model.md).  The blocks for t and p are declared zero:
    gaitsim never asks for sensitivities.  It calls ``newton`` (newton_matrix's, made here
    unless given), so that generated together the two share its code.
    """
    newton = newton_matrix(model) if newton is None else newton
    ts, xs, zs, ps, us = dae.mx_in()
    n = model.n_q
    jx = ca.vertcat(ca.horzcat(ca.MX.zeros(n, n), ca.MX.eye(n)),
                    _tree_solve(newton, n)(*newton(ts, xs, ps)))
    outs = [ca.MX.sym(f"out_{n}", dae.sparsity_out(i)) for i, n in enumerate(dae.name_out())]
    blocks, names = [], []
    for i, oname in enumerate(dae.name_out()):
        for var, vname in zip((ts, xs, zs, ps, us), dae.name_in()):
            shape = (dae.size1_out(i), var.numel())
            blocks.append(jx if (i, vname) == (0, "x") else ca.MX(ca.Sparsity(*shape)))
            names.append(f"jac_{oname}_{vname}")
    return ca.Function("jac_dae", [ts, xs, zs, ps, us, *outs], blocks,
                       [*dae.name_in(), *(f"out_{n}" for n in dae.name_out())], names)


def _tree_solve(newton: ca.Function, n: int) -> ca.Function:
    """M^-1 [K, D] from newton's two outputs, by the LTDL factors along the tree (tree.py)."""
    mass, slopes = (ca.SX.sym(name, newton.sparsity_out(i)) for i, name in
                    enumerate(newton.name_out()))
    tree = parents(n)
    return ca.Function("tree_solve", [mass, slopes], [solve(ltdl(mass, tree), tree, slopes)])


def _newton_parts(model: Model, t, x, p):
    """M, and the stiff forces' slopes with respect to q and qdot (n_q x n_q)."""
    n = model.n_q
    q, qdot = x[:n], x[n:]
    b = LAYOUT.split(p)
    pos, vel, jac, _ = model.contact_kinematics(q, qdot)
    d, v = ca.MX.sym("d", 3), ca.MX.sym("v", 3)
    slopes = {}  # by the pad the point is under (None: none), for the laws the points use
    for pad in dict.fromkeys(model.pads.get(i) for i in range(N_POINTS)):
        force = b["contact_on"] * point_force(d, v, *point_law(b, pad))
        slopes[pad] = ca.Function(f"slopes_{pad or 'law'}", [d, v, p],
                                  [ca.jacobian(force, d), ca.jacobian(force, v)])
    toes = n - N_Q
    mtp_k, mtp_d = (ca.repmat(v, toes, 1) for v in ca.vertsplit(b["mtp"]))
    stiffness = -ca.diag(ca.vertcat(b["psi"] * b["support_on"], b["kappa"], mtp_k))
    damping = -ca.diag(ca.vertcat(b["eta"] * b["support_on"], b["nu"], mtp_d))
    fz_by_q, fz_by_qdot = [ca.MX(1, n), ca.MX(1, n)], [ca.MX(1, n), ca.MX(1, n)]
    for i in range(N_POINTS):
        by_position, by_velocity = slopes[model.pads.get(i)](pos[:, i], vel[:, i], p)
        stiffness += jac[i].T @ by_position @ jac[i]
        damping += jac[i].T @ by_velocity @ jac[i]
        foot = i // (N_POINTS // 2)
        fz_by_q[foot] += by_position[2, :] @ jac[i]
        fz_by_qdot[foot] += by_velocity[2, :] @ jac[i]
    fz_feet = foot_fz(contact_forces(pos, vel, b, model.pads))
    if model.patched:
        for k, (row, by_rate, by_force) in enumerate(_spin_slopes(model, q, qdot, p, fz_feet)):
            stiffness += row.T @ (by_force * fz_by_q[k])
            damping += row.T @ (by_rate * row + by_force * fz_by_qdot[k])
    maps = _leg_maps(model, q, qdot, pos, jac)
    s = trunk_between_feet(q, pos)
    shares = leg_shares(weights_of(fz_feet), s, b["lever"])
    joints = ca.vertcat(ca.MX(N_ROOT, N_ROOT), shares[0] * maps[0] + shares[1] * maps[1],
                        ca.MX(toes, N_ROOT))
    stiffness[:, ROOT] -= joints @ ca.diag(b["psi"] * b["virtual_on"])
    damping[:, ROOT] -= joints @ ca.diag(b["eta"] * b["virtual_on"])
    # The hand-over: d(virtual torques)/d(shares) d(shares)/d(foot forces) dFz/dx.
    target, dtarget, _ = targets(t, b)
    wanted = b["virtual_on"] * supporting_wrench(q[ROOT], qdot[ROOT], target[ROOT], dtarget[ROOT],
                                                 b["psi"], b["eta"], 1.0)
    fz, s_, lever = ca.MX.sym("fz", 2), ca.MX.sym("s"), ca.MX.sym("lever")
    by_force = ca.Function("by_force", [fz, s_, lever], [ca.jacobian(
        ca.vertcat(*leg_shares(weights_of(fz), s_, lever)), fz)])
    handover = ca.horzcat(maps[0] @ wanted, maps[1] @ wanted) @ by_force(fz_feet, s, b["lever"])
    stiffness[JOINTS, :] += handover @ ca.vertcat(*fz_by_q)
    damping[JOINTS, :] += handover @ ca.vertcat(*fz_by_qdot)
    return [model.biorbd.massMatrix(q).to_mx(), stiffness, damping]


def _spin_slopes(model: Model, q, qdot, p, fz_feet):
    """Each foot's turning row (Model.turning_rows) and the slopes of its sole patches' moment
    (contact.SolePatches) in the foot's turning rate (the stiff one) and in its vertical
    force."""
    rate, fz = ca.MX.sym("omega_z"), ca.MX.sym("fz")
    moment = patch_moment(rate, fz, LAYOUT.split(p))
    slopes = ca.Function("spin_slopes", [rate, fz, p],
                         [ca.jacobian(moment, rate), ca.jacobian(moment, fz)])
    return [(row, *slopes(row @ qdot, fz_feet[k], p))
            for k, row in enumerate(model.turning_rows(q))]


def _leg_maps(model: Model, q, qdot, pos, jac):
    """Each leg's joint torques (15 x 6) per unit of the wanted wrench W on the trunk: the
    virtual torques are linear in W, so this is their Jacobian at W = 0."""
    wanted = ca.MX.sym("W", N_ROOT)
    return [ca.substitute(ca.jacobian(tau, wanted), wanted, ca.DM.zeros(N_ROOT))
            for tau in model.leg_torques(q, qdot, wanted, pos, jac)]

