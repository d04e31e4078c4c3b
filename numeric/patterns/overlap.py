"""Admissibility of a configuration: interpenetration of its panels.

:func:`overlap` is the largest penetration depth between any two panels of a configuration
(0 when no two panels overlap).  Panels are geodesic quadrilaterals on the sphere of
curvature ``K > 0`` (radius ``R = 1/sqrt(K)``, centred at the origin), geodesic quadrilaterals
on the hyperboloid ``x^2 - y^2 - z^2 = 1/|K|`` (``K < 0``; :func:`_pair_depths_hyperbolic`) or
plane quadrilaterals (``K = 0``), given by their corners ``(P, 4, 3)`` in order around each
panel (the layout of ``Configuration.corners`` and of ``tess.corners()``).

Method
------
* *Candidate pairs.*  Two panels can only meet when their bounding spheres (centre: the
  mean of the corners, radius: the largest chord from it to a corner) intersect; these pairs
  come from a KD-tree of the centres (``scipy.spatial.cKDTree``), so the work grows like P.
* *Projection.*  Each pair is mapped by the gnomonic (central) projection to the tangent
  plane at the normalised mean of its eight corners (or, if some corner is farther from
  the rim of the hemisphere about it, the mean of one panel's corners or of all corners of
  the configuration, whichever keeps all eight corners farthest inside): great circles
  map to straight lines, so
  the two panels become plane quadrilaterals (valid while the pair lies in the open
  hemisphere around that point, which is geodesically convex; a pair reaching its rim raises
  ``ValueError``).  For ``K = 0`` the corners are written in an orthonormal frame of their
  common plane.
* *Depth.*  Separating-axis test of the two convex hulls in that plane: on every edge
  normal of both quadrilaterals the push distance is ``min(maxA - minB, maxB - minA)``; the
  minimum over the axes is the minimum translation distance ``d`` (0 or less: separated).
  On the sphere ``d`` is a gnomonic length; it is scaled back to a length on the sphere as
  ``R`` times the great-circle angle between the two points ``q -/+ (d/2) n`` of the
  gnomonic plane, ``n`` the minimising axis and ``q`` the point of the axis line through
  the pair's projected mean at the middle of the overlap interval (first-order exact: the
  gnomonic map is an isometry at the tangent point and its distortion over a panel of size
  ``s`` is ``O(K s^2)``).  For ``K = 0`` the depth is ``d`` itself.
* *Large panels.*  A pair that no such tangent point keeps inside one open hemisphere
  (panels of a pattern close to a hemisphere, deployed) is split into its 4 x 4 pairs of
  geodesic sub-quadrilaterals (edge midpoints joined to the panel's mean, up to three
  times); its depth is the largest depth of those sub-pairs: zero exactly when the panels
  do not overlap, and of the size of the true depth (the first-order scaling above is not
  exact for sub-panels of tens of degrees).
* *Tolerance.*  Panels sharing a hinge vertex touch at a point, and at the compact state
  panels across a closed slit share an edge; such contacts give ``d`` of the order of the
  rounding error.  Depths up to ``tol`` times the median panel edge length count as 0.

Units: a length (the units of the corners).
"""
from __future__ import annotations

import math

import numpy as np

from numeric.input.numbers import real_input_float

__all__ = ["InadmissibleError", "overlap", "deepest_overlap", "DEFAULT_TOL"]

#: depths up to DEFAULT_TOL x (median panel edge) are contacts, not overlaps
DEFAULT_TOL = 1e-9

#: smallest cosine between the tangent point of a pair and any of its corners: the pair
#: must lie in the open hemisphere about that point (gnomonic coordinates up to 1e6)
_MIN_COS = 1e-6


class InadmissibleError(ValueError):
    """A configuration whose panels interpenetrate (overlap beyond the tolerance)."""


def _corners_arg(corners, K, tol):
    K = float(real_input_float(K, "K", "(-inf, inf)"))
    if np.ndim(K) != 0 or not math.isfinite(K):
        raise ValueError(f"K must be a finite real number, got {K!r}")
    tol = float(real_input_float(tol, "tol", "[0, 1e-3]"))
    if not 0 <= tol <= 1e-3:
        raise ValueError(f"tol must be a real number in [0, 1e-3], got {tol!r}")
    C = real_input_float(corners, "corners", "arrays of shape (P, 4, 3)")
    if C.ndim != 3 or C.shape[1:] != (4, 3):
        raise ValueError(f"corners must have shape (P, 4, 3), got {C.shape}")
    return C, K, tol


def _plane_coordinates(C, scale):
    """2D coordinates (P, 4, 2) of plane corners in an orthonormal frame of their plane."""
    X = C.reshape(-1, 3)
    o = X.mean(axis=0)
    _, s, Vt = np.linalg.svd(X - o, full_matrices=False)
    dev = np.abs((X - o) @ Vt[2]).max() if len(X) > 2 else 0.0
    if dev > 1e-6 * scale:
        raise ValueError(f"corners must lie in one plane for K = 0 (largest distance from "
                         f"their plane {dev:.3g}, more than 1e-6 x the edge length)")
    return np.stack([(X - o) @ Vt[0], (X - o) @ Vt[1]], axis=1).reshape(-1, 4, 2)


def _hull_order(Q):
    """Corners (n, 4, 2) sorted by angle about their mean (the convex hull's order for a
    convex quadrilateral, a simple polygon otherwise)."""
    m = Q.mean(axis=1, keepdims=True)
    ang = np.arctan2(Q[..., 1] - m[..., 1], Q[..., 0] - m[..., 0])
    idx = np.argsort(ang, axis=1)
    return np.take_along_axis(Q, idx[..., None], axis=1)


def _sat(A, B):
    """Minimum translation distance of the convex hulls of A, B (n, 4, 2) over the edge
    normals of both: (depth (n,), axis (n, 2), middle of the overlap interval (n,))."""
    E = np.concatenate([np.roll(A, -1, axis=1) - A, np.roll(B, -1, axis=1) - B], axis=1)
    L = np.linalg.norm(E, axis=2)
    ok = L > 0
    Nrm = np.stack([-E[..., 1], E[..., 0]], axis=2) / np.where(ok, L, 1.0)[..., None]
    pa = np.einsum("nkd,nid->nki", Nrm, A)                          # (n, 8 axes, 4)
    pb = np.einsum("nkd,nid->nki", Nrm, B)
    amin, amax, bmin, bmax = pa.min(2), pa.max(2), pb.min(2), pb.max(2)
    push = np.minimum(amax - bmin, bmax - amin)
    push = np.where(ok, push, np.inf)
    k = np.argmin(push, axis=1)
    rows = np.arange(len(A))
    depth = push[rows, k]
    mid = 0.5 * (np.maximum(amin, bmin) + np.minimum(amax, bmax))[rows, k]
    return depth, Nrm[rows, k], mid


def _depth_ends(A, B, d, ax, mid):
    """The chart points ``q -/+ (d/2) n`` whose distance on the surface is the depth: ``n``
    the minimising axis of :func:`_sat`, ``q`` the point of the axis line through the pair's
    mean at the middle of the overlap interval."""
    m0 = 0.5 * (A.mean(axis=1) + B.mean(axis=1))
    q = m0 + (mid - np.einsum("nd,nd->n", m0, ax))[:, None] * ax
    half = 0.5 * d[:, None] * ax
    return q - half, q + half


def _split(Q):
    """The four geodesic sub-quadrilaterals (4n, 4, 3) of unit quadrilaterals Q (n, 4, 3):
    edge midpoints joined to the normalised mean (their union is the panel)."""
    unit = lambda X: X / np.linalg.norm(X, axis=-1, keepdims=True)
    m = unit(Q + np.roll(Q, -1, axis=1))                            # m[k]: mid of k, k+1
    o = unit(Q.sum(axis=1))
    subs = [np.stack([Q[:, k], m[:, k], o, m[:, k - 1]], axis=1) for k in range(4)]
    return np.stack(subs, axis=1).reshape(-1, 4, 3)


def _pair_depths(C, K, pairs, level=0):
    """Depth (a length) of every candidate pair (i, j) of rows of ``pairs``.  A pair that
    no tangent point keeps inside one open hemisphere is split into its 4 x 4 pairs of
    sub-quadrilaterals (:func:`_split`, up to three times); its depth is then the largest
    depth of the sub-pairs (zero exactly when the panels do not overlap)."""
    R = 1.0 / math.sqrt(K)
    U = C / np.linalg.norm(C, axis=2, keepdims=True)                # unit corners
    UA, UB = U[pairs[:, 0]], U[pairs[:, 1]]
    U8 = np.concatenate([UA, UB], axis=1)                           # (n, 8, 3)
    whole = U.reshape(-1, 3).sum(axis=0)
    cands = [U8.sum(axis=1), UA.sum(axis=1), UB.sum(axis=1), np.broadcast_to(whole, (len(UA), 3))]
    best, n = None, None
    for cand in cands:            # tangent point: the candidate farthest from the rim
        norm = np.linalg.norm(cand, axis=1, keepdims=True)
        cand = cand / np.where(norm > 0, norm, 1.0)
        low = np.einsum("nkd,nd->nk", U8, cand).min(axis=1)
        if best is None:
            best, n = low, cand
        else:
            take = low > best
            best, n = np.where(take, low, best), np.where(take[:, None], cand, n)
    ref = np.where(np.abs(n[:, :1]) < 0.9, np.array([[1.0, 0, 0]]), np.array([[0, 1.0, 0]]))
    e1 = np.cross(n, ref)
    e1 /= np.linalg.norm(e1, axis=1, keepdims=True)
    e2 = np.cross(n, e1)
    out = np.zeros(len(pairs))
    bad = best <= _MIN_COS
    if np.any(bad):
        if level >= 3:
            raise ValueError("corners: two neighbouring panels do not lie in one open "
                             "hemisphere, so the gnomonic projection of the pair is not valid "
                             "(panels too large for the sphere)")
        nb = int(bad.sum())
        sub = np.concatenate([_split(UA[bad]).reshape(nb, 4, 4, 3),
                              _split(UB[bad]).reshape(nb, 4, 4, 3)], axis=1)  # (nb, 8, 4, 3)
        ia, ib = np.meshgrid(np.arange(4), np.arange(4, 8), indexing="ij")
        base = 8 * np.arange(nb)[:, None]
        sp = np.stack([(base + ia.ravel()).ravel(), (base + ib.ravel()).ravel()], axis=1)
        flat = sub.reshape(-1, 4, 3)
        cen = flat.mean(axis=1)
        rad = np.linalg.norm(flat - cen[:, None, :], axis=2).max(axis=1)
        near = np.linalg.norm(cen[sp[:, 0]] - cen[sp[:, 1]], axis=1) \
            <= (rad[sp[:, 0]] + rad[sp[:, 1]]) * (1 + 1e-9) + 1e-12
        dsub = np.zeros(len(sp))
        if np.any(near):          # only sub-pairs whose bounding spheres meet
            dsub[near] = _pair_depths(R * flat, K, sp[near], level + 1)
        out[bad] = dsub.reshape(nb, 16).max(axis=1)
        good = ~bad
        if np.any(good):
            out[good] = _pair_depths(C, K, pairs[good], level)
        return out

    def chart(Uc):
        d = np.einsum("nkd,nd->nk", Uc, n)
        return np.stack([np.einsum("nkd,nd->nk", Uc, e1) / d,
                         np.einsum("nkd,nd->nk", Uc, e2) / d], axis=2)

    A, B = _hull_order(chart(UA)), _hull_order(chart(UB))
    d, ax, mid = _sat(A, B)
    hit = d > 0
    if np.any(hit):
        g1, g2 = _depth_ends(A[hit], B[hit], d[hit], ax[hit], mid[hit])

        def back(g):
            X = n[hit] + g[:, :1] * e1[hit] + g[:, 1:] * e2[hit]
            return X / np.linalg.norm(X, axis=1, keepdims=True)

        X1, X2 = back(g1), back(g2)
        ang = np.arctan2(np.linalg.norm(np.cross(X1, X2), axis=1),
                         np.einsum("nd,nd->n", X1, X2))
        out[hit] = R * ang
    return out


def _minkowski(A, B):
    """Minkowski products ``x x' - y y' - z z'`` of the rows of A and B (..., 3)."""
    return A[..., 0] * B[..., 0] - A[..., 1] * B[..., 1] - A[..., 2] * B[..., 2]


def _pair_depths_hyperbolic(C, K, pairs):
    """Depth (a length) of every candidate pair on the hyperboloid (K < 0).  Each pair is
    moved by the Lorentz boost taking the normalised Minkowski mean of its eight corners to
    ``(1, 0, 0)`` and drawn in the Beltrami-Klein chart ``(y/x, z/x)`` there: geodesics are
    straight lines and the whole plane is one chart, so no pair needs splitting.  The
    separating-axis depth ``d`` of the chart is scaled back to a length as the hyperbolic
    distance between the chart points ``q -/+ (d/2) n`` (as on the sphere)."""
    R = 1.0 / math.sqrt(-K)
    U = C / R                                                       # unit hyperboloid
    UA, UB = U[pairs[:, 0]], U[pairs[:, 1]]
    n = np.concatenate([UA, UB], axis=1).sum(axis=1)
    n = n / np.sqrt(_minkowski(n, n))[:, None]
    n0, nv = n[:, 0], n[:, 1:]
    w = (n0 - 1) / np.maximum(np.einsum("nd,nd->n", nv, nv), 1e-300)

    def boosted(X):               # B X with B n = (1, 0, 0), for X (n, k, 3)
        x0 = n0[:, None] * X[..., 0] - np.einsum("nd,nkd->nk", nv, X[..., 1:])
        dot = np.einsum("nd,nkd->nk", nv, X[..., 1:])
        xs = X[..., 1:] - nv[:, None, :] * X[..., :1] + (w[:, None] * dot)[..., None] \
            * nv[:, None, :]
        return np.concatenate([x0[..., None], xs], axis=-1)

    chart = lambda X: (lambda Y: Y[..., 1:] / Y[..., :1])(boosted(X))
    A, B = _hull_order(chart(UA)), _hull_order(chart(UB))
    d, ax, mid = _sat(A, B)
    out = np.zeros(len(pairs))
    hit = d > 0
    if np.any(hit):
        g1, g2 = _depth_ends(A[hit], B[hit], d[hit], ax[hit], mid[hit])

        def lift(g):              # chart point -> unit hyperboloid (boosted frame)
            Y = np.concatenate([np.ones((len(g), 1)), g], axis=1)
            return Y / np.sqrt(np.maximum(_minkowski(Y, Y), 1e-300))[:, None]

        D = lift(g1) - lift(g2)                       # Minkowski chord 2 sinh(dist/2)
        out[hit] = 2 * R * np.arcsinh(0.5 * np.sqrt(np.maximum(-_minkowski(D, D), 0.0)))
    return out


def _exclude_arg(exclude, P):
    if exclude is None:
        return set()
    try:
        out = {frozenset((int(a), int(b))) for a, b in exclude}
    except (TypeError, ValueError, OverflowError):
        raise ValueError("exclude must be None or pairs (i, j) of panel indices") from None
    if any(not 0 <= i < P for pr in out for i in pr):
        raise ValueError(f"exclude must list pairs of panel indices in 0 .. {P - 1}")
    return out


def deepest_overlap(corners, K, tol=DEFAULT_TOL, exclude=None):
    """``(depth, (i, j))``: the largest penetration depth between two panels and the panel
    indices of that pair (``(0.0, None)`` when no pair overlaps by more than ``tol`` times
    the median edge length).  Arguments as in :func:`overlap`."""
    from scipy.spatial import cKDTree

    C, K, tol = _corners_arg(corners, K, tol)
    skip = _exclude_arg(exclude, len(C))
    P = len(C)
    if P < 2:
        return 0.0, None
    edges = np.linalg.norm(np.roll(C, -1, axis=1) - C, axis=2)
    scale = float(np.median(edges))
    if not scale > 0:
        raise ValueError("corners: the panels are degenerate (median edge length 0)")
    if K > 0:
        R = 1.0 / math.sqrt(K)
        rdev = np.abs(np.linalg.norm(C, axis=2) - R).max()
        if rdev > 1e-6 * max(R, scale):
            raise ValueError(f"corners must lie on the sphere |x| = 1/sqrt(K) = {R:.6g} "
                             f"(largest deviation {rdev:.3g})")
    if K < 0:
        R = 1.0 / math.sqrt(-K)
        rdev = np.abs(_minkowski(C, C) * (-K) - 1).max()
        if rdev > 1e-6 or not np.all(C[..., 0] > 0):
            raise ValueError(f"corners must lie on the upper sheet of the hyperboloid "
                             f"x^2 - y^2 - z^2 = 1/|K| = {R * R:.6g}, x > 0 (largest relative "
                             f"deviation {rdev:.3g})")
    cen = C.mean(axis=1)
    rad = np.linalg.norm(C - cen[:, None, :], axis=2).max(axis=1)
    if K < 0:                     # a panel bends below the chords of its corners: add
        sag = (1 - 1 / np.sqrt(_minkowski(cen, cen) * (-K))) * np.linalg.norm(cen, axis=1)
        rad = rad + 2 * sag       # twice the sagitta at the mean to the bounding radius
    tree = cKDTree(cen)
    pairs = tree.query_pairs(2.0 * float(rad.max()) * (1 + 1e-9) + 1e-12 * scale,
                             output_type="ndarray")
    if len(pairs):
        gap = np.linalg.norm(cen[pairs[:, 0]] - cen[pairs[:, 1]], axis=1)
        pairs = pairs[gap <= (rad[pairs[:, 0]] + rad[pairs[:, 1]]) * (1 + 1e-9)
                      + 1e-12 * scale]
    if skip and len(pairs):
        pairs = pairs[np.array([frozenset((int(a), int(b))) not in skip for a, b in pairs],
                               dtype=bool)]
    if not len(pairs):
        return 0.0, None
    if K == 0:
        Q = _plane_coordinates(C, scale)
        d, _, _ = _sat(_hull_order(Q[pairs[:, 0]]), _hull_order(Q[pairs[:, 1]]))
    elif K < 0:
        d = _pair_depths_hyperbolic(C, K, pairs)
    else:
        d = _pair_depths(C, K, pairs)
    k = int(np.argmax(d))
    depth = float(d[k])
    if not depth > tol * scale:
        return 0.0, None
    return depth, (int(pairs[k, 0]), int(pairs[k, 1]))


def overlap(corners, K, tol=DEFAULT_TOL, exclude=None):
    """The largest penetration depth between any two panels of a configuration (a length;
    0.0 when no two panels overlap).

    ``corners``: ``(P, 4, 3)`` panel corners in order around each panel, on the sphere ``|x| =
    1/sqrt(K)`` centred at the origin (``K > 0``), on the upper sheet of the hyperboloid ``x^2 -
    y^2 - z^2 = 1/|K|`` (``K < 0``, Minkowski coordinates) or in one plane (``K = 0``); ``K``: a
    real number; ``tol`` in ``[0, 1e-3]``: depths up to ``tol`` times the median panel edge are
    contacts (shared hinge vertices, closed slits) and count as 0.
    Two panels overlapping in area or one crossing another's edge give a positive depth:
    the minimum translation distance separating them (method: module docstring).
    ``exclude``: None or pairs ``(i, j)`` of panel indices not to check.
    """
    return deepest_overlap(corners, K, tol, exclude)[0]
