"""Audit of a deployed shell, written without the solver's conventions (SM Sec. VII).

:func:`audit` sees only plain arrays: the undeployed and deployed panel corners ``(P, 4, 3)``,
the hinge list (pairs of ``(panel, corner)``), K and the circle ``x = lam``.  It uses no
gnomonic chart, no rotation, no angle and no slit: only 3D distances, dot and triple
products.  It checks

* *congruence*: all six corner distances of every panel are those of its undeployed self;
* *hinges*: the two corners of every hinge coincide (deployed) and did coincide (undeployed);
* *sphere*: every deployed corner is on the sphere of radius ``1/sqrt(K)``;
* *circle*: every rim corner is on the circle; the rim is found from the undeployed corners
  alone: the square's four corners are the points held by exactly one panel corner, the rim
  are the corners on the great-circle arcs between consecutive ones;
* *overlap*: no two deployed panels interpenetrate (separating-axis test of the two convex
  panels in the central projection onto the plane tangent at their common midpoint; the
  depth is the smallest overlap of the projections on the edge normals).
"""
from __future__ import annotations

import itertools
import math

import numpy as np

__all__ = ["audit", "square_rim", "penetration", "corners_arg"]


def corners_arg(value, name="corners", shape=(None, 4, 3)):
    """``value`` as a finite float array of the given shape (None: any length), else
    ValueError naming ``name``."""
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        arr = None
    ok = arr is not None and arr.ndim == len(shape) and all(
        want is None or got == want for got, want in zip(arr.shape, shape)) and \
        arr.size > 0 and bool(np.all(np.isfinite(arr)))
    if not ok:
        dims = ", ".join("n" if d is None else str(d) for d in shape)
        raise ValueError(f"{name} must be a finite array of shape ({dims}), got "
                         f"{type(value).__name__}"
                         + (f" of shape {arr.shape}" if arr is not None else ""))
    return arr


def square_rim(rest, tol=1e-9):
    """Indices ``(panel, corner)`` of the undeployed corners on the square's boundary."""
    C = corners_arg(rest, "rest").reshape(-1, 3)
    n = len(C)
    scale = float(np.max(np.linalg.norm(C, axis=1)))
    same = np.linalg.norm(C[:, None, :] - C[None, :, :], axis=2) < tol * scale
    lonely = np.where(same.sum(axis=1) == 1)[0]
    if len(lonely) != 4:
        raise ValueError(f"expected the square's 4 corners (points of one panel), found "
                         f"{len(lonely)}")
    P = C[lonely]
    cen = P.mean(axis=0)
    e1 = P[0] - cen
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(cen / np.linalg.norm(cen), e1)
    order = np.argsort(np.arctan2((P - cen) @ e2, (P - cen) @ e1))
    P = P[order]
    out = []
    for i in range(n):
        x = C[i] / np.linalg.norm(C[i])
        for a in range(4):
            A, B = P[a] / np.linalg.norm(P[a]), P[(a + 1) % 4] / np.linalg.norm(P[(a + 1) % 4])
            if abs(float(np.cross(A, B) @ x)) < tol and x @ A >= A @ B - tol \
                    and x @ B >= A @ B - tol:
                out.append(divmod(i, 4))
                break
    return out


def penetration(p, q):
    """Depth by which the convex spherical quadrilaterals ``p`` and ``q`` (4, 3) overlap
    (0.0 when they are disjoint or touch); central projection about their midpoint."""
    p, q = corners_arg(p, "p", (4, 3)), corners_arg(q, "q", (4, 3))
    c = p.mean(axis=0) + q.mean(axis=0)
    c /= np.linalg.norm(c)
    e1 = np.cross(c, [1.0, 0.0, 0.0] if abs(c[0]) < 0.9 else [0.0, 1.0, 0.0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(c, e1)

    def chart(P):
        d = P @ c
        if np.any(d <= 0):
            return None
        Q = P / d[:, None]
        return np.stack([Q @ e1, Q @ e2], axis=1)

    a, b = chart(p), chart(q)
    if a is None or b is None:
        return 0.0                           # not in one hemisphere: far apart
    depth = math.inf
    for poly in (a, b):
        for i in range(len(poly)):
            e = poly[(i + 1) % len(poly)] - poly[i]
            nrm = np.array([-e[1], e[0]]) / np.hypot(*e)
            pa, pb = a @ nrm, b @ nrm
            ov = min(pa.max(), pb.max()) - max(pa.min(), pb.min())
            if ov <= 0:
                return 0.0
            depth = min(depth, ov)
    return float(depth)


def audit(rest, deployed, hinges, K, lam, tol=1e-10, circle_tol=1e-8, overlap_tol=1e-9):
    """Check a deployed shell against its undeployed panels (module docstring).

    Returns a dict of the measured figures (``congruence``, ``hinge_gap``, ``hinge_rest``,
    ``sphere``, ``circle``, ``overlap`` and the panel pair of the deepest overlap) and their
    verdicts ``*_ok`` and ``passed`` (all of them)."""
    rest = corners_arg(rest, "rest")
    Y = corners_arg(deployed, "deployed")
    if Y.shape != rest.shape:
        raise ValueError(f"deployed must have the shape of rest {rest.shape}, got {Y.shape}")
    K = float(K)
    if not (math.isfinite(K) and K > 0):
        raise ValueError(f"K must be a finite number > 0, got {K!r}")
    cong = 0.0
    for i, j in itertools.combinations(range(4), 2):
        d0 = np.linalg.norm(rest[:, i] - rest[:, j], axis=1)
        d1 = np.linalg.norm(Y[:, i] - Y[:, j], axis=1)
        cong = max(cong, float(np.max(np.abs(d1 - d0))))
    gap = max((float(np.linalg.norm(Y[a][ca] - Y[b][cb])) for (a, ca), (b, cb) in hinges),
              default=0.0)
    gap0 = max((float(np.linalg.norm(rest[a][ca] - rest[b][cb]))
                for (a, ca), (b, cb) in hinges), default=0.0)
    R = 1 / math.sqrt(K)
    sphere = float(np.max(np.abs(np.linalg.norm(Y.reshape(-1, 3), axis=1) - R)))
    rim = square_rim(rest)
    rho0 = math.sqrt(max(R * R - lam * lam, 0.0))
    pts = np.array([Y[p][c] for p, c in rim])
    circ = float(np.max(np.hypot(pts[:, 0] - lam, np.hypot(pts[:, 1], pts[:, 2]) - rho0)))
    deepest, pair = 0.0, None
    for a, b in itertools.combinations(range(len(Y)), 2):
        d = penetration(Y[a] / R, Y[b] / R) * R
        if d > deepest:
            deepest, pair = d, (a, b)
    out = {"congruence": cong, "hinge_gap": gap, "hinge_rest": gap0, "sphere": sphere,
           "circle": circ, "rim_corners": len(rim), "overlap": deepest,
           "overlap_pair": pair}
    out["congruence_ok"] = cong <= tol
    out["hinge_ok"] = gap <= tol and gap0 <= tol
    out["sphere_ok"] = sphere <= tol
    out["circle_ok"] = circ <= circle_tol
    out["overlap_ok"] = deepest <= overlap_tol
    out["passed"] = all(out[k] for k in ("congruence_ok", "hinge_ok", "sphere_ok",
                                         "circle_ok", "overlap_ok"))
    return out
