"""Measurements on a solved pattern, independent of the solver's residual: cut ratios
measured as ratios of geodesic distances, the great-circle condition as triple products of
3D vectors, and the SM's printed system (eq:supp-sp-EqSys-1, eq:supp-sp-EqSys-2,
eq:supp-sp-EqSysBC) evaluated literally with its own indices.
"""
from __future__ import annotations

import math

import numpy as np

from numeric.patterns.geodesic import FloatLib, geodesic_distance, to_point

__all__ = ["measured_ratios", "great_circle_residual", "sm_residuals"]


def measured_ratios(pat):
    """(kb, kd) arrays (M-1, N-1) measured on the solved vertices: kb = |X1 F1|/|F2 F1|,
    kd = |X2 F2|/|F2 F1| (geodesic distances, eq:supp-sp-EqSys-1)."""
    L = pat.layout
    K = float(pat.K)
    rk = math.sqrt(abs(K))
    G = pat.G
    dist = lambda i, j: geodesic_distance(FloatLib, G[i, 0], G[i, 1], G[j, 0], G[j, 1], K, rk)
    kb = np.zeros((pat.M - 1, pat.N - 1))
    kd = np.zeros_like(kb)
    for k, (p, q) in enumerate(L.nodes):
        lt = dist(L.f2[k], L.f1[k])
        kb[p - 1, q - 1] = dist(L.x1[k], L.f1[k]) / lt
        kd[p - 1, q - 1] = dist(L.x2[k], L.f2[k]) / lt
    return kb, kd


def great_circle_residual(pat):
    """max |(F2 x X) . F1| over division vertices (eq:supp-sp-EqSys-2), unit sphere."""
    L = pat.layout
    P = to_point(pat.G[:, 0], pat.G[:, 1], float(pat.K))
    if float(pat.K) != 0:
        P = P * math.sqrt(abs(float(pat.K)))
    else:
        P = np.concatenate([P[:, :2], np.ones((len(P), 1))], axis=1)
    out = 0.0
    for X in (L.x1, L.x2):
        out = max(out, float(np.max(np.abs(np.einsum("ij,ij->i", np.cross(P[L.f2], P[X]),
                                                           P[L.f1])))))
    return out

def sm_residuals(pat):
    """The SM's equations evaluated literally with its indices, float64.

    Returns ``(f_tilde, f_hat)``: max |f~^m_{i,j}| of eq:supp-sp-EqSys-1 (scaled
    geodesic distances ``d_g = arccos(v1.v2/(|v1||v2|))`` on the unit sphere, plane
    distances for K = 0) and max |f^^m_{i,j}| of eq:supp-sp-EqSys-2 (triple products of
    unit vectors; for K = 0 of the lifted points (x, y, 1)), with the boundary
    eq:supp-sp-EqSysBC (x = x' at boundary nodes).  An independent check of the
    convention of :mod:`numeric.patterns.layout` against the printed system.
    """
    K = float(pat.K)
    P = to_point(pat.G[:, 0], pat.G[:, 1], K)
    if K != 0:
        P = P * math.sqrt(abs(K))
    else:
        P = np.concatenate([P[:, :2], np.ones((len(P), 1))], axis=1)
    vid = pat.layout.vid

    def x(i, j):
        return P[vid[(i, j, 0)]]

    def xp(i, j):
        return P[vid[(i, j, 1)]]

    def dg(u, v):
        if K == 0:
            return float(np.linalg.norm(u[:2] - v[:2]))
        if K < 0:                 # Minkowski unit vectors: cosh d = x x' - y y' - z z'
            return math.acosh(max(1.0, float(u[0] * v[0] - u[1] * v[1] - u[2] * v[2])))
        return math.acos(max(-1.0, min(1.0, float(u @ v / np.linalg.norm(u) /
                                                  np.linalg.norm(v)))))

    ft = fh = 0.0
    for (i, j) in pat.layout.nodes:
        kb, kd = pat.kb[i - 1, j - 1], pat.kd[i - 1, j - 1]
        if (i + j) % 2 == 0:
            f1 = dg(x(i, j), xp(i + 1, j)) - kb * dg(x(i - 1, j), xp(i + 1, j))
            f2 = dg(xp(i, j), x(i - 1, j)) - kd * dg(xp(i + 1, j), x(i - 1, j))
            h1 = np.cross(xp(i + 1, j), x(i, j)) @ x(i - 1, j)
            h2 = np.cross(x(i - 1, j), xp(i, j)) @ xp(i + 1, j)
        else:
            f1 = dg(x(i, j), x(i, j + 1)) - kb * dg(xp(i, j - 1), x(i, j + 1))
            f2 = dg(xp(i, j), xp(i, j - 1)) - kd * dg(x(i, j + 1), xp(i, j - 1))
            h1 = np.cross(x(i, j + 1), x(i, j)) @ xp(i, j - 1)
            h2 = np.cross(xp(i, j - 1), xp(i, j)) @ x(i, j + 1)
        ft = max(ft, abs(f1), abs(f2))
        fh = max(fh, abs(float(h1)), abs(float(h2)))
    return ft, fh
