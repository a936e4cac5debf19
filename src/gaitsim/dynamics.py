"""The equations of motion as one CasADi expression, compiled to C and cached on disk.

The right-hand side x' = f(t, x, p) with x = (q, qdot) holds everything: rigid-body dynamics
(biorbd-casadi), the ten contact forces, the driving torques, the supporting wrench, and the
gait-pattern targets as Fourier series of t.  Gains, targets, pattern coefficients and
switches are entries of p, so one compiled library serves every run of a subject.
"""

from __future__ import annotations

import fcntl
import hashlib
import os
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path

import biorbd_casadi as biorbd
import casadi as ca
import numpy as np

from . import __version__
from .body.biomod import biomod_text, marker_names
from .body.skeleton import N_Q
from .body.subject import Subject
from .contact import point_force
from .control.driving import driving_torque
from .control.phases import support_weight
from .control.stabilisers import N_GAINS, target_offsets
from .control.support import supporting_wrench
from .control.virtual import cartesian_moment, leg_shares
from .errors import InputError
from .patterns.pattern import MAX_HARMONICS, fourier_targets

N_HARMONICS_MAX = MAX_HARMONICS  # the compiled function takes this many (fewer are zero-padded)
N_POINTS = 10
_FEET = (slice(0, N_POINTS // 2), slice(N_POINTS // 2, N_POINTS))  # contact points: right, left
OUTPUT_BATCH = 256  # samples per call of the mapped output function
N_LANDMARKS = 3
# What the output function stacks per sample: name and shape (column-major inside the stack).
OUTPUTS = (("qddot", (N_Q,)), ("positions", (3, N_POINTS)), ("forces", (3, N_POINTS)),
           ("driving", (15,)), ("support", (6,)), ("landmarks", (3, N_LANDMARKS)),
           ("weights", (2,)), ("target", (N_Q,)), ("virtual", (15,)), ("wanted", (6,)))
OPT_LEVEL = "-O1"  # gcc: -O0 compiles 3x faster but makes the Jacobian 3.5x slower


@dataclass(frozen=True)
class Layout:
    """Named blocks of the parameter vector p, in order."""

    blocks: tuple[tuple[str, int], ...] = (
        ("contact", 6), ("contact_on", 1), ("kappa", 15), ("nu", 15),
        ("psi", 6), ("eta", 6), ("support_on", 6), ("virtual_on", 6), ("stabilisers", N_GAINS),
        ("t0", 1), ("period", 1), ("pattern", N_Q * (2 + 2 * N_HARMONICS_MAX)),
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


class Model:
    """A subject's multibody model and its symbolic pieces."""

    def __init__(self, subject: Subject):
        self.subject = subject
        self.biomod = biomod_text(subject)
        with tempfile.TemporaryDirectory() as tmp:
            path = Path(tmp) / "model.bioMod"
            path.write_text(self.biomod)
            self.biorbd = biorbd.Model(str(path))
        assert self.biorbd.nbQ() == N_Q and self.biorbd.nbMarkers() == N_POINTS + N_LANDMARKS
        self.marker_names = marker_names()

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
        q, qdot = ca.MX.sym("q", N_Q), ca.MX.sym("qdot", N_Q)
        force, moment = ca.MX.sym("F", 3), ca.MX.sym("M", 3)
        anchors = ca.MX.sym("anchors", 3, 2)
        jacobians = [ca.MX.sym(f"J_{side}", 3, N_Q) for side in ("r", "l")]
        names = [self.biorbd.segment(i).name().to_string() for i in range(self.biorbd.nbSegment())]
        omega = {n: self.biorbd.segmentAngularVelocity(q, qdot, names.index(n)).to_mx()
                 for n in ("lower_trunk", "foot_r", "foot_l")}
        out = []
        for k, side in enumerate(("r", "l")):
            v_foot = jacobians[k] @ qdot + ca.cross(omega[f"foot_{side}"], q[:3] - anchors[:, k])
            power = ca.dot(qdot[:3] - v_foot, force) + ca.dot(
                omega["lower_trunk"] - omega[f"foot_{side}"], moment)
            out.append(ca.gradient(power, qdot))
        return ca.Function("pair_forces", [q, qdot, force, moment, anchors, *jacobians], out)

    def anchored_pair_forces(self, q, qdot, force, moment, pos, jac):
        """pair_forces with the first contact point of each foot as its anchor."""
        a = (0, N_POINTS // 2)
        return self.pair_forces(q, qdot, force, moment, pos[:, a], jac[a[0]], jac[a[1]])

    @cached_property
    def pair_forces_function(self) -> ca.Function:
        """pair_forces as a function of (q, qdot, F, M) alone, for checks."""
        q, qdot = ca.MX.sym("q", N_Q), ca.MX.sym("qdot", N_Q)
        force, moment = ca.MX.sym("F", 3), ca.MX.sym("M", 3)
        pos, _, jac, _ = self.contact_kinematics(q, qdot)
        return ca.Function("pair_forces_check", [q, qdot, force, moment],
                           self.anchored_pair_forces(q, qdot, force, moment, pos, jac))

    def terms(self, t, x, p) -> dict:
        """Every force of the model at state x: the common core of the RHS and the outputs.

        Time is t0 + t: the integrator runs each chunk from t = 0 with its start in p.
        """
        q, qdot = x[:N_Q], x[N_Q:]
        b = LAYOUT.split(p)
        target, dtarget = _targets(t, b)
        pos, vel, jac, landmarks = self.contact_kinematics(q, qdot)
        forces = _contact_forces(pos, vel, b)
        weights, feet_y = _feet(pos, forces)
        offsets = target_offsets(q, target[:6] - q[:6], dtarget[:6] - qdot[:6], weights,
                                 b["stabilisers"], feet_y)
        drive = driving_torque(q[6:], qdot[6:], target[6:] + offsets, dtarget[6:], b["kappa"],
                               b["nu"])
        law = supporting_wrench(q[:6], qdot[:6], target[:6], dtarget[:6], b["psi"], b["eta"], 1.0)
        support, wanted = b["support_on"] * law, b["virtual_on"] * law  # outside, by the legs
        virtual = self._virtual_torques(q, qdot, wanted, weights, pos, jac)
        tau = ca.vertcat(support, drive + virtual)
        for i in range(N_POINTS):
            tau += jac[i].T @ forces[:, i]
        qddot = self.biorbd.ForwardDynamics(q, qdot, tau).to_mx()
        return {"qddot": qddot, "positions": pos, "velocities": vel, "forces": forces,
                "driving": drive, "support": support, "target": target, "landmarks": landmarks,
                "weights": weights, "virtual": virtual, "wanted": wanted}

    def _virtual_torques(self, q, qdot, wanted, weights, pos, jac):
        """The legs' joint torques (15) that produce the wanted wrench on the trunk."""
        share_r, share_l = leg_shares(weights)
        tau_r, tau_l = self._leg_torques(q, qdot, wanted, pos, jac)
        return share_r * tau_r + share_l * tau_l

    def _leg_torques(self, q, qdot, wanted, pos, jac):
        """Each leg's joint torques (15) that would produce the wanted wrench W alone."""
        moment = cartesian_moment(q[3], q[4], wanted[3:])
        legs = self.anchored_pair_forces(q, qdot, wanted[:3], moment, pos, jac)
        return [tau[6:] for tau in legs]

    @cached_property
    def symbols(self):
        return ca.MX.sym("t"), ca.MX.sym("x", 2 * N_Q), ca.MX.sym("p", LAYOUT.size)

    def dae_function(self) -> ca.Function:
        """x' = f(t, x, p) with CasADi's DAE signature, expanded to SX for flat C code."""
        t, x, p = self.symbols
        ode = ca.vertcat(x[N_Q:], self.terms(t, x, p)["qddot"])
        empty = ca.MX(0, 1)
        f = ca.Function("dae", [t, x, ca.MX(0, 1), p, ca.MX(0, 1)], [ode, empty, empty, empty],
                        ["t", "x", "z", "p", "u"], ["ode", "alg", "quad", "zero"])
        return f.expand()

    def dae_jacobian(self, dae: ca.Function) -> ca.Function:
        """The Newton Jacobian CVODES uses, in CasADi's ``jac_dae`` signature: d ode/dx with
        the stiff forces exact and the inertia frozen,

            d qddot/dq    ~ M^-1 (sum_i J_i^T dF_i/dp J_i - K),
            d qddot/dqdot ~ M^-1 (sum_i J_i^T dF_i/dv J_i - D),

        F_i the contact law at point i (position p, velocity v, Jacobian J_i), K and D the
        stiffness and damping of the driving torques, of the supporting wrench where it is on,
        and of the virtual support: its gains through the legs' map from wrench to torques (the
        map held fixed), and its hand-over between the legs, which follows the feet's contact
        forces (without it Newton failed on a third of the start's steps, docs/model.md).
        CVODES needs the Jacobian only for its Newton iterations; the error test on f sets the
        accuracy.  Dropping the slow terms (dM/dq, Coriolis and gravity, the
        stabilisers' dependence on the state, the friction's on q through the points'
        velocities) changes results only within the tolerance, and halves the compile time
        against the exact Jacobian (docs/model.md).  The blocks for t and p are declared zero:
        gaitsim never asks for sensitivities.
        """
        t, x, p = self.symbols
        parts = ca.Function("parts", [t, x, p], self._newton_parts(t, x, p)).expand()
        ts, xs, zs, ps, us = dae.sx_in()
        inverse_mass, stiffness, damping = parts(ts, xs, ps)
        zero, one = ca.SX.zeros(N_Q, N_Q), ca.SX.eye(N_Q)
        jx = ca.vertcat(ca.horzcat(zero, one),
                        ca.horzcat(inverse_mass @ stiffness, inverse_mass @ damping))
        outs = [ca.SX.sym(f"out_{n}", dae.sparsity_out(i)) for i, n in enumerate(dae.name_out())]
        blocks, names = [], []
        for i, oname in enumerate(dae.name_out()):
            for var, vname in zip((ts, xs, zs, ps, us), dae.name_in()):
                shape = (dae.size1_out(i), var.numel())
                blocks.append(jx if (i, vname) == (0, "x") else ca.SX(ca.Sparsity(*shape)))
                names.append(f"jac_{oname}_{vname}")
        return ca.Function("jac_dae", [ts, xs, zs, ps, us, *outs], blocks,
                           [*dae.name_in(), *(f"out_{n}" for n in dae.name_out())], names)

    def _newton_parts(self, t, x, p):
        """M^-1 (biorbd's recursive algorithm: a product is cheaper in C than a symbolic solve
        with M), and the stiff forces' slopes with respect to q and qdot (N_Q x N_Q)."""
        q, qdot = x[:N_Q], x[N_Q:]
        b = LAYOUT.split(p)
        pos, vel, jac, _ = self.contact_kinematics(q, qdot)
        d, v = ca.MX.sym("d", 3), ca.MX.sym("v", 3)
        force = b["contact_on"] * point_force(d, v, *ca.vertsplit(b["contact"]))
        slopes = ca.Function("slopes", [d, v, p], [ca.jacobian(force, d), ca.jacobian(force, v)])
        stiffness = -ca.diag(ca.vertcat(b["psi"] * b["support_on"], b["kappa"]))
        damping = -ca.diag(ca.vertcat(b["eta"] * b["support_on"], b["nu"]))
        fz_by_q, fz_by_qdot = [ca.MX(1, N_Q), ca.MX(1, N_Q)], [ca.MX(1, N_Q), ca.MX(1, N_Q)]
        for i in range(N_POINTS):
            by_position, by_velocity = slopes(pos[:, i], vel[:, i], p)
            stiffness += jac[i].T @ by_position @ jac[i]
            damping += jac[i].T @ by_velocity @ jac[i]
            foot = i // (N_POINTS // 2)
            fz_by_q[foot] += by_position[2, :] @ jac[i]
            fz_by_qdot[foot] += by_velocity[2, :] @ jac[i]
        foot_fz = _foot_fz(_contact_forces(pos, vel, b))
        maps = self._leg_maps(q, qdot, pos, jac)
        shares = leg_shares(_weights(foot_fz))
        joints = ca.vertcat(ca.MX(6, 6), shares[0] * maps[0] + shares[1] * maps[1])
        stiffness[:, :6] -= joints @ ca.diag(b["psi"] * b["virtual_on"])
        damping[:, :6] -= joints @ ca.diag(b["eta"] * b["virtual_on"])
        # The hand-over: d(virtual torques)/d(shares) d(shares)/d(foot forces) dFz/dx.
        target, dtarget = _targets(t, b)
        wanted = b["virtual_on"] * supporting_wrench(q[:6], qdot[:6], target[:6], dtarget[:6],
                                                     b["psi"], b["eta"], 1.0)
        fz = ca.MX.sym("fz", 2)
        by_force = ca.Function("by_force", [fz], [ca.jacobian(
            ca.vertcat(*leg_shares(_weights(fz))), fz)])
        handover = ca.horzcat(maps[0] @ wanted, maps[1] @ wanted) @ by_force(foot_fz)
        stiffness[6:, :] += handover @ ca.vertcat(*fz_by_q)
        damping[6:, :] += handover @ ca.vertcat(*fz_by_qdot)
        return [self.biorbd.massMatrixInverse(q).to_mx(), stiffness, damping]

    def _leg_maps(self, q, qdot, pos, jac):
        """Each leg's joint torques (15 x 6) per unit of the wanted wrench W on the trunk: the
        virtual torques are linear in W, so this is their Jacobian at W = 0."""
        wanted = ca.MX.sym("W", 6)
        return [ca.substitute(ca.jacobian(tau, wanted), wanted, ca.DM.zeros(6))
                for tau in self._leg_torques(q, qdot, wanted, pos, jac)]

    def output_function(self) -> ca.Function:
        """The quantities results are made of, at one instant, stacked in one column."""
        t, x, p = self.symbols
        r = self.terms(t, x, p)
        return ca.Function("outputs", [t, x, p], [ca.vertcat(*[ca.vec(r[n]) for n, _ in OUTPUTS])],
                           ["t", "x", "p"], ["outputs"]).expand()

    def energy_function(self) -> ca.Function:
        """Kinetic and potential energy [J], linear and angular momentum (about the CoM)."""
        q, qdot = ca.MX.sym("q", N_Q), ca.MX.sym("qdot", N_Q)
        m = self.biorbd
        ke = m.KineticEnergy(q, qdot).to_mx()
        pe = m.PotentialEnergy(q).to_mx()
        lin = m.mass().to_mx() * m.CoMdot(q, qdot).to_mx()
        ang = m.angularMomentum(q, qdot).to_mx()
        return ca.Function("energy", [q, qdot], [ke, pe, lin, ang], ["q", "qdot"],
                           ["kinetic", "potential", "linear", "angular"])

    def cache_key(self) -> str:
        """Changes whenever the compiled code could: model text, layout, versions, sources."""
        h = hashlib.sha256()
        for part in (self.biomod, repr(LAYOUT), OPT_LEVEL, ca.__version__, __version__):
            h.update(part.encode())
        here = Path(__file__).parent
        for src in ("dynamics.py", "contact.py", "control/driving.py", "control/support.py",
                    "control/phases.py", "control/stabilisers.py", "control/virtual.py",
                    "patterns/pattern.py"):
            h.update((here / src).read_bytes())
        return h.hexdigest()[:20]


def _contact_forces(pos, vel, b: dict):
    """The ground's force (3 x 10) on each contact point, from the split parameter vector b."""
    return ca.horzcat(*[b["contact_on"] * point_force(pos[:, i], vel[:, i],
                                                      *ca.vertsplit(b["contact"]))
                        for i in range(N_POINTS)])


def _targets(t, b: dict):
    """The pattern's targets and their rates (21 each) at time t0 + t."""
    coefficients = ca.reshape(b["pattern"], 2 + 2 * N_HARMONICS_MAX, N_Q).T
    return fourier_targets(b["t0"] + t, b["period"], coefficients)


def _foot_fz(forces):
    """Each foot's vertical contact force [N] (right, left)."""
    return ca.vertcat(*[ca.sum2(forces[2, s]) for s in _FEET])


def _weights(foot_fz):
    """Support weights (right, left) from the feet's vertical forces."""
    return ca.vertcat(*[support_weight(f) for f in ca.vertsplit(foot_fz)])


def _feet(pos, forces):
    """Support weight (right, left) from each foot's vertical force, and each foot's mean
    lateral position [m]."""
    weights = _weights(_foot_fz(forces))
    feet_y = ca.vertcat(*[ca.sum2(pos[1, s]) for s in _FEET]) / (N_POINTS // 2)
    return weights, feet_y


def cache_dir() -> Path:
    """Where compiled libraries live: $GAITSIM_CACHE or ~/.cache/gaitsim."""
    return Path(os.environ.get("GAITSIM_CACHE", Path.home() / ".cache" / "gaitsim"))


def find_compiler() -> str | None:
    """The C compiler to use: $CC, gcc or cc, whichever exists first."""
    for name in (os.environ.get("CC"), "gcc", "cc"):
        if name and shutil.which(name):
            return shutil.which(name)
    return None


@dataclass
class CompiledModel:
    """The RHS with its Newton Jacobian and the output function, compiled or interpreted."""

    model: Model
    dae: ca.Function
    outputs: ca.Function
    compiled: bool
    build_seconds: float  # 0 when loaded from the cache
    library: Path | None = None  # the shared library, when compiled
    integrators: dict = field(default_factory=dict, repr=False)  # built once per grid/settings

    @cached_property
    def outputs_batch(self) -> ca.Function:
        """``outputs`` over OUTPUT_BATCH samples at once, p shared (given once)."""
        return self.outputs.map("outputs_batch", "serial", OUTPUT_BATCH, [2], [])

    @cached_property
    def _outputs_buffer(self):
        """``outputs_batch`` bound to preallocated arrays (t, x, p, result): evaluating it needs
        no conversion between numpy and CasADi's matrices, which cost twice the evaluation."""
        f = self.outputs_batch
        arrays = [np.zeros(f.nnz_in(i)) for i in range(f.n_in())] + [np.zeros(f.nnz_out(0))]
        buffer, evaluate = f.buffer()
        for i in range(f.n_in()):
            buffer.set_arg(i, memoryview(arrays[i]))
        buffer.set_res(0, memoryview(arrays[-1]))
        return buffer, evaluate, arrays

    def evaluate_outputs(self, t: np.ndarray, x: np.ndarray, p: np.ndarray) -> dict:
        """Every output at samples t (n,) and states x (n, 42), by name, samples first."""
        n = len(t)
        pad = (-n) % OUTPUT_BATCH
        t = np.concatenate([t, np.repeat(t[-1:], pad)])
        x = np.vstack([x, np.repeat(x[-1:], pad, axis=0)])
        _, evaluate, (t_in, x_in, p_in, result) = self._outputs_buffer
        p_in[:] = p
        batches = []
        for i in range(0, n + pad, OUTPUT_BATCH):  # CasADi's column-major: sample after sample
            t_in[:] = t[i:i + OUTPUT_BATCH]
            x_in[:] = x[i:i + OUTPUT_BATCH].ravel()
            evaluate()
            batches.append(result.reshape(OUTPUT_BATCH, -1).copy())
        stacked = np.vstack(batches)[:n]
        out, start = {}, 0
        for name, shape in OUTPUTS:
            size = int(np.prod(shape))
            block = stacked[:, start:start + size]
            out[name] = block.reshape((n, *shape[::-1]))  # a 3 x 10 output: (n, 10 points, 3)
            start += size
        return out

    def jacobian(self) -> ca.Function:
        """The Newton Jacobian that CVODES uses (``jac_dae``)."""
        if self.library is None:
            return self.model.dae_jacobian(self.dae)
        return ca.external("jac_dae", str(self.library))


def compile_model(model: Model, *, log=sys.stderr) -> CompiledModel:
    """Load the compiled library from the cache, building it first if needed (process-safe).

    A library is loaded only when its SHA-256 digest, written beside it after the build,
    matches: a truncated or damaged library (a full disk, a killed copy) is rebuilt, never
    loaded, since loading a damaged shared library can crash the process."""
    cc = find_compiler()
    if cc is None:
        print("gaitsim: no C compiler found ($CC, gcc, cc); using CasADi's interpreter, "
              "about 15x slower", file=log)
        return CompiledModel(model, model.dae_function(), model.output_function(), False, 0.0)
    folder = _cache_folder()
    lib = folder / f"gaitsim_{model.cache_key()}.so"
    start = time.perf_counter()
    built = 0.0
    with open(folder / f"{lib.stem}.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)  # one builder at a time; the others then load its result
        if not _intact(lib):
            print(f"gaitsim: compiling the model (once per subject) into {lib}", file=log)
            _build(model, cc, lib)
            built = time.perf_counter() - start
    return CompiledModel(model, ca.external("dae", str(lib)), ca.external("outputs", str(lib)),
                         True, built, lib)


def _cache_folder() -> Path:
    """The cache folder, made if needed; a path that cannot be one is bad input."""
    folder = cache_dir()
    where = "$GAITSIM_CACHE" if "GAITSIM_CACHE" in os.environ else "cache folder"
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise InputError(f"cannot be made a folder for compiled models ({err.strerror})",
                         file=folder, where=where) from None
    if not os.access(folder, os.W_OK | os.X_OK):
        raise InputError("cannot be written", file=folder, where=where)
    return folder


def _digest(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def _intact(lib: Path) -> bool:
    """Whether lib exists and matches the digest recorded when it was built."""
    record = lib.with_suffix(".sha256")
    try:
        return lib.is_file() and record.read_text().strip() == _digest(lib)
    except (OSError, UnicodeDecodeError):
        return False


def _build(model: Model, cc: str, lib: Path) -> None:
    """Generate C (the RHS with the outputs, and apart the Newton Jacobian), compile the two
    files in parallel on two cores, link them and move the library into place."""
    dae = model.dae_function()
    units = {"gaitsim_rhs": [dae, model.output_function()],
             "gaitsim_jac": [model.dae_jacobian(dae)]}
    with tempfile.TemporaryDirectory(dir=lib.parent) as tmp:
        jobs, objects = [], []
        for name, functions in units.items():
            gen = ca.CodeGenerator(f"{name}.c", {"with_header": False})
            for f in functions:
                gen.add(f)
            gen.generate(tmp + os.sep)
            objects.append(str(Path(tmp) / f"{name}.o"))
            cmd = [cc, "-c", "-fPIC", OPT_LEVEL, "-o", objects[-1], str(Path(tmp) / f"{name}.c")]
            jobs.append((cmd, subprocess.Popen(cmd, stderr=subprocess.PIPE, text=True)))
        for cmd, job in jobs:
            stderr = job.communicate()[1]
            _check_compiler(cmd, job.returncode, stderr)
        out = Path(tmp) / lib.name
        cmd = [cc, "-shared", "-o", str(out), *objects, "-lm"]
        done = subprocess.run(cmd, capture_output=True, text=True)
        _check_compiler(cmd, done.returncode, done.stderr)
        install(out, lib)


def install(built: Path, lib: Path) -> None:
    """Move a built library into the cache, its digest beside it (written last: a library
    without a matching digest is never loaded)."""
    record = built.with_suffix(".sha256")
    record.write_text(_digest(built) + "\n")
    lib.unlink(missing_ok=True)  # a process that still maps the old file keeps its copy
    os.replace(built, lib)
    os.replace(record, lib.with_suffix(".sha256"))


def _check_compiler(cmd: list[str], status: int, stderr: str) -> None:
    if status != 0:
        raise RuntimeError(f"compiling the model failed: {' '.join(cmd)}\n{stderr[-2000:]}")
