"""Independent reference: a slit built from 3D vectors on the sphere (plane vectors for K = 0).

Nothing here uses the paper's closed forms.  The void F2 X1 F1 X2 (SM Fig. S2) is *placed*
in space and its angles are *measured*:

* F2 is the north pole of the unit sphere (lengths are scaled, A = a*sqrt(K));
* X1 lies at arc length a from F2 along the meridian of longitude 0;
* X2 lies at arc length d from F2 along the meridian of longitude alpha;
* F1 is the point at arc length b from X1 and c from X2 on the far side of the diagonal X1X2
  (the convex void); it is found by solving the Gram system of X1, X2, X1 x X2.

Angles at a vertex P between arcs PQ and PR are measured as
``atan2(|det[P, Q, R]|, Q.R - (P.Q)(P.R))``, which keeps full relative accuracy near 0 and pi.

Side notation (used throughout the package): a = |F2 X1|, b = |X1 F1|, c = |F1 X2|,
d = |X2 F2|; alpha at F2, beta at X1, gamma at F1, delta at X2 (eq:supp-sp-cos-1,
eq:supp-sp-cos-2).

All evaluation is in a private mpmath context (see :mod:`numeric.input.precision`); the global
precision is read, never assigned.  ``dps=None`` means "the caller's current
``mpmath.mp.dps``": use that under ``mpmath.diff``, which raises the working precision and
takes tiny steps -- a fixed ``dps`` would round the function values coarser than the step
and destroy the difference quotient.
"""
from __future__ import annotations

import mpmath

from numeric.input.numbers import real_input_mp
from numeric.input.precision import result, to_ctx, working

__all__ = ["slit_points", "reference_angles", "reference_gbar"]


_NAMES = ("side a", "side b", "side c", "side d", "curvature K", "alpha")


def _args(ctx, values):
    """The arguments in ``ctx`` by the one input rule (text only through the safe grammar)."""
    return [real_input_mp(ctx, v, n, "the real numbers") for v, n in zip(values, _NAMES)]


def _digits(dps):
    """``None`` follows the caller's current precision (read, never assigned)."""
    return mpmath.mp.dps if dps is None else dps


def _extra_digits(ctx, K, lengths):
    """Digits lost to cancellation in cos(a sqrt K) ~ 1 when a sqrt K is tiny."""
    if K == 0:
        return 0
    smallest = min(abs(x) for x in lengths) * ctx.sqrt(K)
    if smallest == 0:
        return 0
    return max(0, int(-2 * ctx.log10(smallest)) + 5)


def _dot(p, q):
    return p[0] * q[0] + p[1] * q[1] + p[2] * q[2]


def _cross(p, q):
    return (p[1] * q[2] - p[2] * q[1], p[2] * q[0] - p[0] * q[2], p[0] * q[1] - p[1] * q[0])


def _angle(ctx, P, Q, R):
    """Interior angle at P of the spherical triangle P, Q, R (unit vectors)."""
    det = abs(_dot(P, _cross(Q, R)))
    cos_part = _dot(Q, R) - _dot(P, Q) * _dot(P, R)
    return ctx.atan2(det, cos_part)


def _angle_plane(ctx, P, Q, R):
    u = (Q[0] - P[0], Q[1] - P[1])
    v = (R[0] - P[0], R[1] - P[1])
    return ctx.atan2(abs(u[0] * v[1] - u[1] * v[0]), u[0] * v[0] + u[1] * v[1])


def _points(ctx, a, b, c, d, K, alpha):
    """F2, X1, F1, X2 as unit vectors (K > 0, scaled lengths) or plane points (K = 0)."""
    if K == 0:
        F2 = (ctx.zero, ctx.zero)
        X1 = (a, ctx.zero)
        X2 = (d * ctx.cos(alpha), d * ctx.sin(alpha))
        ex, ey = X2[0] - X1[0], X2[1] - X1[1]
        e2 = ex * ex + ey * ey
        e = ctx.sqrt(e2)
        # F1 = X1 + s*(X2-X1)/e + t*normal; |F1-X1| = b, |F1-X2| = c
        s = (b * b - c * c + e2) / (2 * e)
        t2 = b * b - s * s
        if t2 < 0:
            raise ValueError("no convex void with these sides at this alpha (outside the domain)")
        nx, ny = -ey / e, ex / e
        side = nx * (F2[0] - X1[0]) + ny * (F2[1] - X1[1])
        t = -ctx.sqrt(t2) if side > 0 else ctx.sqrt(t2)
        F1 = (X1[0] + s * ex / e + t * nx, X1[1] + s * ey / e + t * ny)
        return F2, X1, F1, X2
    r = ctx.sqrt(K)
    A, B, C, D = a * r, b * r, c * r, d * r
    F2 = (ctx.zero, ctx.zero, ctx.one)
    X1 = (ctx.sin(A), ctx.zero, ctx.cos(A))
    X2 = (ctx.sin(D) * ctx.cos(alpha), ctx.sin(D) * ctx.sin(alpha), ctx.cos(D))
    cosE = _dot(X1, X2)
    n = _cross(X1, X2)
    sin2E = _dot(n, n)
    if sin2E == 0:
        raise ValueError("degenerate diagonal X1X2 (alpha = 0 with a = d)")
    cB, cC = ctx.cos(B), ctx.cos(C)
    u = (cB - cC * cosE) / sin2E
    v = (cC - cB * cosE) / sin2E
    w2 = (1 - (u * u + v * v + 2 * u * v * cosE)) / sin2E
    if w2 < 0:
        raise ValueError("no convex void with these sides at this alpha (outside the domain)")
    w = ctx.sqrt(w2)
    if _dot(F2, n) > 0:  # F1 on the far side of the plane O X1 X2
        w = -w
    F1 = tuple(u * X1[k] + v * X2[k] + w * n[k] for k in range(3))
    return F2, X1, F1, X2


def slit_points(a, b, c, d, K, alpha, dps=None):
    """The vertices (F2, X1, F1, X2) of the void at opening angle ``alpha``, at ``dps`` digits.

    For K > 0 the points are on the sphere of radius 1/sqrt(K); for K = 0 in the plane z = 0.
    Raises ``ValueError`` when no convex void exists at that angle.
    """
    dps = _digits(dps)
    with working(dps) as ctx:
        vals = _args(ctx, (a, b, c, d, K, alpha))
        ctx.prec += int(3.33 * _extra_digits(ctx, vals[4], vals[:4]))
        pts = _points(ctx, *vals)
        if vals[4] == 0:
            pts = [(p[0], p[1], ctx.zero) for p in pts]
        else:
            R = 1 / ctx.sqrt(vals[4])
            pts = [tuple(R * x for x in p) for p in pts]
        return [result(list(p), dps) for p in pts]


def reference_angles(a, b, c, d, K, alpha, dps=None):
    """(alpha, beta, gamma, delta) measured on the constructed void, at ``dps`` digits."""
    dps = _digits(dps)
    with working(dps) as ctx:
        vals = _args(ctx, (a, b, c, d, K, alpha))
        ctx.prec += int(3.33 * _extra_digits(ctx, vals[4], vals[:4]))
        F2, X1, F1, X2 = _points(ctx, *vals)
        ang = _angle_plane if vals[4] == 0 else _angle
        out = (ang(ctx, F2, X2, X1), ang(ctx, X1, F2, F1), ang(ctx, F1, X1, X2), ang(ctx, X2, F1, F2))
        return result(list(out), dps)


def reference_gbar(a, b, c, d, K, x, dps=None):
    """cos(beta) as a function of x = cos(alpha), measured on the constructed void."""
    dps = _digits(dps)
    with working(dps) as ctx:
        xv = real_input_mp(ctx, x, "x = cos(alpha)", "[-1, 1]")
        if not -1 <= xv <= 1:
            raise ValueError(f"x = cos(alpha) must lie in [-1, 1], got {x}")
        alpha = ctx.acos(xv)
    angles = reference_angles(a, b, c, d, K, alpha, dps + 10)
    with working(dps) as ctx:
        return result(ctx.cos(to_ctx(ctx, angles[1])), dps)
