"""Solving with the mass matrix along the kinematic tree (dynamics/tree.py), as the Newton
Jacobian does: the tree is biorbd's (M vanishes wherever no coordinate is the other's
ancestor), and the solve is numpy's dense one to rounding, for both coordinate sets."""

import casadi as ca
import numpy as np
import pytest

from gaitsim.body.skeleton import COORDINATES, coordinates_of, parents
from gaitsim.body.subject import load_subject, with_foot
from gaitsim.dynamics import Model
from gaitsim.dynamics.tree import ltdl, solve


@pytest.fixture(scope="module", params=["paper", "toes"])
def mass_matrix(request):
    """The subject's M(q) as an SX expression of q, and q."""
    model = Model(with_foot(load_subject(), request.param))
    q = ca.MX.sym("q", model.n_q)
    f = ca.Function("m", [q], [model.biorbd.massMatrix(q).to_mx()]).expand()
    qs = f.sx_in(0)
    return f(qs), qs


def _ancestry(tree, i):
    out, j = set(), tree[i]
    while j != -1:
        out.add(j)
        j = tree[j]
    return out


def test_each_parent_comes_first_and_names_the_chain():
    tree = parents(len(COORDINATES))
    names = coordinates_of(len(tree))
    assert all(parent < child for child, parent in enumerate(tree) if parent != -1)
    assert names[tree[names.index("knee_flexion_l")]] == "hip_rotation_l"
    assert names[tree[names.index("hip_flexion_r")]] == "lower_trunk_roll"
    toes = parents(23)
    assert coordinates_of(23)[toes[-1]] == "ankle_inversion_l"


def test_the_mass_matrix_vanishes_off_the_tree(mass_matrix):
    """biorbd's M is zero, as an expression, for every pair of coordinates on different
    branches: the factorisation's no-fill-in rests on it."""
    m, _ = mass_matrix
    n = m.size1()
    tree = parents(n)
    off = [(i, j) for i in range(n) for j in range(n)
           if i != j and j not in _ancestry(tree, i) and i not in _ancestry(tree, j)]
    assert len(off) > n  # the legs and the trunk are branches
    assert all(m[i, j].is_zero() for i, j in off)


def test_the_tree_solve_is_the_dense_solve(mass_matrix):
    m, q = mass_matrix
    n = m.size1()
    b = ca.SX.sym("b", n, 4)
    f = ca.Function("s", [q, b], [solve(ltdl(m, parents(n)), parents(n), b), m])
    rng = np.random.default_rng(5)
    for _ in range(5):
        qv, bv = rng.uniform(-0.6, 0.6, n), rng.normal(size=(n, 4)) * 100.0
        x, mv = (np.array(v) for v in f(qv, bv))
        expected = np.linalg.solve(mv, bv)
        assert np.max(np.abs(x - expected)) < 1e-12 * np.max(np.abs(expected))
