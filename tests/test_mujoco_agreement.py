"""biorbd's rigid-body dynamics against an independent MuJoCo model of the same bodies.

The MJCF is built from the Subject and the skeleton's axes (gaitsim.export.mujoco), never from
the .bioMod, so agreement checks the .bioMod writer, biorbd and our conventions at once.
Accelerations must agree to 1e-10 relative to the state's acceleration scale, max(1,
|qddot|_inf) in m/s^2 or rad/s^2 (the requirement is 1e-8; measured 3e-13); mass matrices and
total mass to 1e-12 relative to the largest entry; markers to 1e-12 m.  The .bioMod's hinge
segments say "mass 0": biorbd's default of 1e-8 kg alone would cost 6e-9 here.  The toes foot
is checked the same way; MuJoCo orders its MTP joints after each leg's ankle, so its qpos is our
q permuted by joint name.
"""

import casadi as ca
import mujoco
import numpy as np
import pytest

from gaitsim.body.biomod import marker_names
from gaitsim.body.skeleton import COORDINATES, N_Q
from gaitsim.body.subject import load_subject, scale_subject, with_foot
from gaitsim.dynamics import Model
from gaitsim.export.mujoco import mjcf_text
from mujoco_forces import Engine

N_STATES = 25
# Realistic generalized-force magnitudes: root forces [N], root torques [N m], joint torques [N m].
# Order per leg: hip flexion, adduction, rotation, knee flexion, rotation, ankle dorsiflexion,
# inversion.
TAU_SCALE = np.array([300.0, 300.0, 800.0, 100.0, 100.0, 100.0, 150.0]
                     + 2 * [150.0, 100.0, 20.0, 100.0, 10.0, 120.0, 20.0])


def _subjects():
    base = load_subject()
    return {"default": base, "scaled": scale_subject(base, 1.9, 95.0),
            "toes": with_foot(scale_subject(base, 1.9, 95.0), "toes")}


class Pair:
    """One subject's biorbd functions and its MuJoCo model."""

    def __init__(self, subject):
        self.subject = subject
        model = Model(subject)
        self.n_q, self.coordinates = model.n_q, model.coordinates
        q, qdot, tau = (ca.MX.sym(n, model.n_q) for n in ("q", "qdot", "tau"))
        rb = model.biorbd
        self.rb = rb
        self.fd = ca.Function("fd", [q, qdot, tau], [rb.ForwardDynamics(q, qdot, tau).to_mx()])
        self.mass_matrix = ca.Function("M", [q], [rb.massMatrix(q).to_mx()])
        contact = rb.markers(q)[:len(marker_names())]  # the landmarks after them are not sites
        self.markers = ca.Function("mk", [q], [ca.horzcat(*[m.to_mx() for m in contact])])
        engine = Engine(subject, model.coordinates, model.marker_names)
        self.mj, self.data, self.order = engine.mj, engine.data, engine.order  # q[i] at qpos

    def mujoco_forward(self, q, qdot=None, tau=None):
        """mj_forward at (q, qdot) [m, rad, m/s, rad/s] under tau [N, N m]; returns MjData."""
        d = self.data
        d.qpos[self.order] = q
        d.qvel[self.order] = 0.0 if qdot is None else qdot
        d.qfrc_applied[self.order] = 0.0 if tau is None else tau
        mujoco.mj_forward(self.mj, d)
        return d

    def ours(self, values: np.ndarray) -> np.ndarray:
        """MuJoCo's vector (qacc, a row or column of M) in the order of our q."""
        return values[self.order]


def _full_mass_matrix(mj, d) -> np.ndarray:
    """MuJoCo's dense mass matrix [kg, kg m, kg m^2] (mj_fullM's arguments changed in 4.0)."""
    out = np.zeros((mj.nv, mj.nv))
    if hasattr(d, "qM"):
        mujoco.mj_fullM(mj, out, d.qM)  # MuJoCo 3
    else:
        mujoco.mj_fullM(mj, d, out)  # MuJoCo 4
    return out


@pytest.fixture(scope="module", params=["default", "scaled", "toes"])
def pair(request):
    return Pair(_subjects()[request.param])


def _states(seed: int, n_q: int = N_Q):
    """Deterministic random states: any position [m], angles within +-0.6 rad, rates, forces
    (the toes' MTP torques up to 20 N m)."""
    rng = np.random.default_rng(seed)
    scale = np.concatenate([TAU_SCALE, np.full(n_q - N_Q, 20.0)])
    for _ in range(N_STATES):
        q = np.concatenate([rng.uniform(-3.0, 3.0, 3), rng.uniform(-0.6, 0.6, n_q - 3)])
        qdot = np.concatenate([rng.normal(0.0, 1.5, 3), rng.normal(0.0, 3.0, n_q - 3)])
        tau = scale * rng.uniform(-1.0, 1.0, n_q)
        yield q, qdot, tau


def test_same_coordinates_bodies_and_sites(pair):
    names = [mujoco.mj_id2name(pair.mj, mujoco.mjtObj.mjOBJ_JOINT, i) for i in range(pair.mj.njnt)]
    assert pair.mj.nq == pair.mj.nv == pair.n_q and sorted(names) == sorted(pair.coordinates)
    assert tuple(names[:N_Q]) == COORDINATES or pair.n_q > N_Q
    sites = [mujoco.mj_id2name(pair.mj, mujoco.mjtObj.mjOBJ_SITE, i) for i in range(pair.mj.nsite)]
    assert sites == marker_names() == [n.to_string() for n in pair.rb.markerNames()][:len(sites)]
    assert pair.mj.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_CONTACT
    assert np.all(pair.mj.geom_contype == 0) and np.all(pair.mj.geom_conaffinity == 0)


def test_total_mass(pair):
    mj_mass = float(np.sum(pair.mj.body_mass))
    assert mj_mass == pytest.approx(pair.subject.segment_mass, rel=1e-14)
    assert mj_mass == pytest.approx(float(pair.rb.mass().to_mx()), rel=1e-12)


def test_mass_matrix(pair):
    for q, _, _ in _states(1, pair.n_q):
        d = pair.mujoco_forward(q)
        m_mj = _full_mass_matrix(pair.mj, d)[np.ix_(pair.order, pair.order)]
        m_rb = np.array(pair.mass_matrix(q))
        np.testing.assert_allclose(m_mj, m_rb, rtol=0, atol=1e-12 * np.abs(m_rb).max())


def test_markers_are_sites(pair):
    for q, _, _ in _states(2, pair.n_q):
        d = pair.mujoco_forward(q)
        np.testing.assert_allclose(d.site_xpos.T, np.array(pair.markers(q)), rtol=0, atol=1e-12)


def test_forward_dynamics(pair):
    for q, qdot, tau in _states(3, pair.n_q):
        a_mj = pair.ours(pair.mujoco_forward(q, qdot, tau).qacc)
        a_rb = np.array(pair.fd(q, qdot, tau)).ravel()
        scale = max(1.0, np.abs(a_rb).max())
        np.testing.assert_allclose(a_mj, a_rb, rtol=0, atol=1e-10 * scale)


def test_free_fall_under_gravity_only(pair):
    """Zero pose, no forces: every coordinate's acceleration is zero except tz = -9.81 m/s^2."""
    q = np.zeros(pair.n_q)
    a_mj = pair.ours(pair.mujoco_forward(q).qacc)
    a_rb = np.array(pair.fd(q, q, q)).ravel()
    expected = np.zeros(pair.n_q)
    expected[2] = -9.81
    np.testing.assert_allclose(a_mj, expected, atol=1e-12)
    np.testing.assert_allclose(a_rb, expected, atol=1e-12)


def test_contact_variant_has_spheres_on_the_sites():
    subject = load_subject()
    mj = mujoco.MjModel.from_xml_string(mjcf_text(subject, contact=True))
    d = mujoco.MjData(mj)
    mujoco.mj_forward(mj, d)
    spheres = [i for i in range(mj.ngeom) if mj.geom_type[i] == mujoco.mjtGeom.mjGEOM_SPHERE]
    assert len(spheres) == mj.nsite == 10
    assert not mj.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_CONTACT
    np.testing.assert_allclose(d.geom_xpos[spheres], d.site_xpos, atol=1e-15)
    assert np.all(mj.geom_friction[spheres, 0] == 0.45)
