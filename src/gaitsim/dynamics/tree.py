"""Solves with the mass matrix along the kinematic tree (Featherstone, Rigid Body Dynamics
Algorithms, 2008, section 6.5: the LTDL factorisation).

M = L^T D L with L unit lower triangular and zero wherever M is zero by the tree's branching
(M[i, j] vanishes unless one coordinate is an ancestor of the other), so nothing fills in:
factorising and solving cost what the tree's depth costs, not what a dense n x n matrix does.
The Newton Jacobian (newton.py) solves M X = K this way instead of multiplying M^-1 and K as
dense matrices.
"""

from __future__ import annotations

import casadi as ca


def _ancestors(parents, i: int):
    """i's ancestors, nearest first."""
    j = parents[i]
    while j != -1:
        yield j
        j = parents[j]


def ltdl(m: ca.SX, parents) -> list[list]:
    """The factors of M (n x n, SX) in one table H: 1 / D on its diagonal (a solve multiplies
    by it), L below it, for the tree given by parents (body/skeleton.parents: each parent
    before its child)."""
    n = m.size1()
    h = [[m[i, j] for j in range(n)] for i in range(n)]
    for k in reversed(range(n)):
        h[k][k] = 1.0 / h[k][k]
        for i in _ancestors(parents, k):
            a = h[k][i] * h[k][k]
            for j in (i, *_ancestors(parents, i)):
                h[i][j] = h[i][j] - a * h[k][j]
            h[k][i] = a
    return h


def solve(h: list[list], parents, b: ca.SX) -> ca.SX:
    """X with M X = B, M factorised by ltdl into h: L^T, then D, then L."""
    n = len(h)
    columns = []
    for c in range(b.size2()):
        x = [b[i, c] for i in range(n)]
        for i in reversed(range(n)):
            for j in _ancestors(parents, i):
                x[j] = x[j] - h[i][j] * x[i]
        x = [x[i] * h[i][i] for i in range(n)]
        for i in range(n):
            for j in _ancestors(parents, i):
                x[i] = x[i] - h[i][j] * x[j]
        columns.append(ca.vertcat(*x))
    return ca.horzcat(*columns)
