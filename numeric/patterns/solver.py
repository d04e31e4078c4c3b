"""The equations of an undeployed square pattern and their Newton solve (SM Sec. IV).

* Boundary: the square's corners eq:supp-sp-BVC (``theta_0 = s/2``, ``sin(phi_0) =
  tan(theta_0)``) and the boundary vertices eq:supp-sp-BV at arc-length fractions ``t`` of
  the sides; boundary nodes have one vertex (eq:supp-sp-EqSysBC).
* Interior: every division vertex is the point at arc-length fraction ``1 - k^b`` (``X1``)
  or ``k^d`` (``X2``) along the geodesic from ``F2`` to ``F1`` of its slit: this is
  eq:supp-sp-EqSys-1 (ratio of geodesic distances) and eq:supp-sp-EqSys-2 (on the great
  circle) together, restricted to the arc between the ends.  The residual is
  ``X - slerp(F2, F1, t)`` in gnomonic coordinates (:mod:`numeric.patterns.geodesic`).

Newton's method uses the exact (forward-mode) sparse Jacobian (scipy.sparse, ``splu``),
started from the K = 0 solution; ``dps`` polishes with mpmath residuals (private context)
and the float Jacobian (iterative refinement, ~13 digits per step; the residual is scaled to
order one before each float solve, so digits below the float64 range are not lost).

The functions act on a pattern object ``pat`` that provides ``M, N, K, side, kb, kd``
(float ``(M-1, N-1)`` arrays), ``t_boundary`` (dict ``B, U, L, R`` of fractions),
``layout`` (:class:`numeric.patterns.layout.Layout`) and, for the polish, ``kb_exact`` and
``kd_exact`` (object arrays of exact entries).
"""
from __future__ import annotations

import math

import numpy as np
import scipy.sparse as sps
import scipy.sparse.linalg as spla

from numeric.input.precision import result, to_ctx, working
from numeric.patterns.errors import ConvergenceError
from numeric.patterns.geodesic import Dual, DualLib, FloatLib, MpLib, root_k, slerp

__all__ = ["corners_gnomonic", "boundary_point", "boundary_coordinates", "equations",
           "residual", "jacobian", "solve", "newton", "polish"]


# ----------------------------------------------------------------------------------------
# boundary (eq:supp-sp-BVC, eq:supp-sp-BV)
# ----------------------------------------------------------------------------------------
def corners_gnomonic(m, K, rk, s):
    """Corners LB, RB, RU, LU of eq:supp-sp-BVC in gnomonic coordinates (``m`` = math or an
    mpmath context, ``rk = sqrt(|K|)``).  theta_0 = s/2, sin(phi_0) = tan(theta_0):
    y/x = -+tan(phi_0), z/x = -+tan(theta_0)/cos(phi_0); both equal
    tan(theta_0)/sqrt(1 - tan^2 theta_0).  On the hyperboloid (K < 0) the same square, four
    geodesic sides of length ``s`` symmetric about both axes, has
    ``r u = tanh(r s/2) / sqrt(1 + tanh^2(r s/2))`` (the continuation tan -> tanh)."""
    if K == 0:
        h = s / 2
        return {"LB": (-h, -h), "RB": (h, -h), "RU": (h, h), "LU": (-h, h)}
    if K > 0:
        tan_th = m.tan(s * rk / 2)
        u = tan_th / m.sqrt(1 - tan_th * tan_th) / rk
    else:
        tanh_th = m.tanh(s * rk / 2)
        u = tanh_th / m.sqrt(1 + tanh_th * tanh_th) / rk
    return {"LB": (-u, -u), "RB": (u, -u), "RU": (u, u), "LU": (-u, u)}


def boundary_point(pat, lib, cor, p, q, K, rk):
    """Gnomonic coordinates of boundary node ``(p, q)`` (eq:supp-sp-BV): the point at
    fraction ``t`` of the side between its two corners."""
    M, N = pat.M, pat.N
    t = pat.t_boundary
    if q == 0:
        a, b, tt = cor["LB"], cor["RB"], t["B"][p]
    elif q == N:
        a, b, tt = cor["LU"], cor["RU"], t["U"][p]
    elif p == 0:
        a, b, tt = cor["LB"], cor["LU"], t["L"][q]
    else:
        a, b, tt = cor["RB"], cor["RU"], t["R"][q]
    if tt == 0:
        return a
    if tt == 1:
        return b
    if lib is FloatLib:
        u, v = slerp(lib, np.array([a[0]]), np.array([a[1]]), np.array([b[0]]),
                     np.array([b[1]]), np.array([float(tt)]), K, rk)
        return float(u[0]), float(v[0])
    arr = lambda x: np.array([x], dtype=object)
    u, v = slerp(lib, arr(a[0]), arr(a[1]), arr(b[0]), arr(b[1]), to_ctx(lib.ctx, tt), K, rk)
    return u[0], v[0]


def boundary_coordinates(pat):
    """Float gnomonic coordinates ``(nv, 2)`` with the boundary vertices set (interior 0)."""
    L = pat.layout
    K = float(pat.K)
    rk = root_k(math, K)
    cor = corners_gnomonic(math, K, rk, float(pat.side))
    G = np.zeros((L.nv, 2))
    for v, p, q in L.boundary:
        G[v] = boundary_point(pat, FloatLib, cor, p, q, K, rk)
    return G


# ----------------------------------------------------------------------------------------
# interior equations
# ----------------------------------------------------------------------------------------
def equations(pat):
    """``(target, F2, F1, t)``: equation ``e`` says vertex ``target[e]`` is the point at
    fraction ``t[e]`` from ``F2[e]`` to ``F1[e]`` (``1 - k^b`` for X1, ``k^d`` for X2)."""
    cache = pat.__dict__.get("_equations")
    if cache is not None:
        return cache
    L = pat.layout
    tgt = np.concatenate([L.x1, L.x2])
    e2 = np.concatenate([L.f2, L.f2])
    e1 = np.concatenate([L.f1, L.f1])
    P = np.array(L.nodes, dtype=int).reshape(-1, 2) - 1
    kb = pat.kb[P[:, 0], P[:, 1]]
    kd = pat.kd[P[:, 0], P[:, 1]]
    out = (tgt, e2, e1, np.concatenate([1 - kb, kd]))
    pat.__dict__["_equations"] = out
    return out


def residual(pat, G, K=None):
    """Residual ``X - slerp(F2, F1, t)`` of every equation, shape ``(n_eq, 2)``."""
    tgt, e2, e1, t = equations(pat)
    K = float(pat.K) if K is None else K
    rk = root_k(math, K)
    u, v = slerp(FloatLib, G[e2, 0], G[e2, 1], G[e1, 0], G[e1, 1], t, K, rk)
    return np.stack([G[tgt, 0] - u, G[tgt, 1] - v], axis=1)


def jacobian(pat, G, K=None):
    """Sparse Jacobian of the residual w.r.t. the free coordinates (exact, forward AD)."""
    L = pat.layout
    tgt, e2, e1, t = equations(pat)
    K = float(pat.K) if K is None else K
    rk = root_k(math, K)
    n = len(t)
    eye = np.eye(4)
    dv = [Dual(G[e2, 0], np.tile(eye[0], (n, 1))), Dual(G[e2, 1], np.tile(eye[1], (n, 1))),
          Dual(G[e1, 0], np.tile(eye[2], (n, 1))), Dual(G[e1, 1], np.tile(eye[3], (n, 1)))]
    u, v = slerp(DualLib, *dv, t, K, rk)
    nf = len(L.free)
    rows, cols, vals = [], [], []
    eq = np.arange(n)
    for c in range(2):                      # identity part (d X / d X)
        rows.append(2 * eq + c)
        cols.append(2 * L.unk[tgt] + c)
        vals.append(np.ones(n))
    for c, out in enumerate((u, v)):
        for m, (vert, coord) in enumerate(((e2, 0), (e2, 1), (e1, 0), (e1, 1))):
            ok = L.unk[vert] >= 0
            rows.append(2 * eq[ok] + c)
            cols.append(2 * L.unk[vert[ok]] + coord)
            vals.append(-out.d[ok, m])
    return sps.csc_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                          shape=(2 * n, 2 * nf))


# ----------------------------------------------------------------------------------------
# Newton
# ----------------------------------------------------------------------------------------
def solve(pat, G, guess=None, maxit=60, bar=None):
    """Solve the pattern equations from the boundary coordinates ``G``; returns
    ``(G, residual)``.  Start: ``guess`` (a solved pattern's coordinates) or the bilinear
    chart guess improved by the K = 0 (linear) solution."""
    L = pat.layout
    scale = float(pat.side)
    if guess is not None:
        G = np.array(guess, dtype=float)
    else:
        G = G.copy()
        M, N = pat.M, pat.N
        P = np.array(L.nodes, dtype=float).reshape(-1, 2)
        for w in (0, 1):
            ids = np.array([L.vid[(p, q, w)] for p, q in L.nodes], dtype=int)
            if len(ids):
                G[ids, 0] = (P[:, 0] / M - 0.5) * scale
                G[ids, 1] = (P[:, 1] / N - 0.5) * scale
        G, _ = newton(pat, G, maxit=3, K=0.0, bar=bar, stage="start (K = 0)")
    return newton(pat, G, maxit=maxit, bar=bar, stage="Newton", final=True)


def newton(pat, G, maxit, K=None, bar=None, stage="Newton", final=False):
    """Damped Newton iteration on :func:`residual`; returns ``(G, max |residual|)``.
    ``final=True`` raises :class:`ConvergenceError` when the tolerance is not reached."""
    free = pat.layout.free
    scale = float(pat.side)
    tol = 4e-16 * scale * max(1, pat.M, pat.N)
    with np.errstate(all="ignore"):
        R = residual(pat, G, K)
    r = float(np.max(np.abs(R))) if R.size and np.all(np.isfinite(R)) else \
        (0.0 if not R.size else math.inf)
    if not math.isfinite(r):
        raise ConvergenceError("pattern equations are not finite at the start; the cut ratios "
                               "or the side are probably infeasible")
    r0 = max(r, tol * 10)
    for it in range(maxit):
        if bar is not None:
            bar.postfix(f"{stage} {it}, residual {r:.1e}")
            if final:
                bar.towards(r0, max(r, tol), tol)
        if r <= tol:
            break
        with np.errstate(all="ignore"):
            J = jacobian(pat, G, K)
        if not np.all(np.isfinite(J.data)):
            raise ConvergenceError("pattern Jacobian is not finite; the cut ratios are "
                                   "probably infeasible")
        try:
            lu = spla.splu(J)
        except RuntimeError as exc:
            raise ConvergenceError(f"singular Jacobian of the pattern equations ({exc}); the "
                                   f"cut ratios are probably infeasible") from None
        step = lu.solve(R.reshape(-1))
        lam = 1.0
        while True:
            Gn = G.copy()
            Gn[free] -= lam * step.reshape(-1, 2)
            with np.errstate(all="ignore"):
                Rn = residual(pat, Gn, K)
            rn = float(np.max(np.abs(Rn))) if np.all(np.isfinite(Rn)) else math.inf
            if rn < r or lam < 1e-3 or rn <= tol:
                break
            lam /= 2
        if not math.isfinite(rn):
            raise ConvergenceError("pattern Newton iteration left the domain (non-finite "
                                   "residual); the cut ratios are probably infeasible")
        if rn >= r and r < 1e3 * tol:
            break
        G, R, r = Gn, Rn, rn
    if final and not r <= 1e3 * tol:
        raise ConvergenceError(
            f"pattern equations did not converge (residual {r:.3e} after {maxit} Newton "
            f"steps); the cut ratios are probably infeasible")
    return G, r


# ----------------------------------------------------------------------------------------
# mpmath polish
# ----------------------------------------------------------------------------------------
def polish(pat, dps, bar=None):
    """Iterative refinement of ``pat.G`` to ``dps`` digits: mpmath residuals, the float LU.

    Returns ``(Gmp, residual, G, Kmp)``: coordinates as global-context mpf rounded to
    ``dps`` digits, the max abs residual reached (mpf), the float coordinates, K (mpf).
    """
    L = pat.layout
    J = jacobian(pat, pat.G)
    try:
        lu = spla.splu(J)
    except RuntimeError as exc:
        raise ConvergenceError(f"singular Jacobian of the pattern equations ({exc})") from None
    tgt, e2, e1, _t = equations(pat)
    free = L.free
    with working(dps) as ctx:
        lib = MpLib(ctx)
        K = to_ctx(ctx, pat.K)
        rk = root_k(ctx, K)
        s = to_ctx(ctx, pat.side)
        cor = corners_gnomonic(ctx, K, rk, s)
        Gm = np.empty((L.nv, 2), dtype=object)
        for i in range(L.nv):
            Gm[i, 0] = ctx.mpf(float(pat.G[i, 0]))
            Gm[i, 1] = ctx.mpf(float(pat.G[i, 1]))
        for v, p, q in L.boundary:
            Gm[v, 0], Gm[v, 1] = boundary_point(pat, lib, cor, p, q, K, rk)
        P = np.array(L.nodes, dtype=int).reshape(-1, 2) - 1
        kbv = np.array([to_ctx(ctx, pat.kb_exact[p, q]) for p, q in P], dtype=object)
        kdv = np.array([to_ctx(ctx, pat.kd_exact[p, q]) for p, q in P], dtype=object)
        tm = np.concatenate([1 - kbv, kdv])
        target = ctx.mpf(10) ** (-(dps + 2)) * s
        start = None
        r = None
        for it in range(dps // 8 + 8):
            u, v = slerp(lib, Gm[e2, 0], Gm[e2, 1], Gm[e1, 0], Gm[e1, 1], tm, K, rk)
            R = np.stack([Gm[tgt, 0] - u, Gm[tgt, 1] - v], axis=1)
            r_new = max((abs(x) for x in R.reshape(-1)), default=ctx.zero)
            if r is not None and r_new >= r and r_new > target:
                raise ConvergenceError(f"mpmath polish stalled at residual "
                                       f"{ctx.nstr(r_new, 5)}")
            r = r_new
            start = r if start is None else start
            if bar is not None:
                bar.postfix(f"polish {it}, residual {ctx.nstr(r, 3)}")
            if r <= target:
                break
            # the float solve sees the residual scaled to order one; the step is scaled back
            # in mpmath, so corrections far below the float64 range keep their ~16 digits
            step = lu.solve(np.array([float(x / r) for x in R.reshape(-1)]))
            Gm[free] = Gm[free] - np.array([ctx.mpf(float(x)) * r for x in step],
                                           dtype=object).reshape(-1, 2)
        if r > target:
            raise ConvergenceError(f"mpmath polish did not reach {dps} digits (residual "
                                   f"{ctx.nstr(r, 5)})")
        Gmp = np.empty_like(Gm)
        for i in range(L.nv):
            for c in range(2):
                Gmp[i, c] = result(Gm[i, c], dps)
        G = np.array([[float(x) for x in row] for row in Gm])
        return Gmp, result(r, dps), G, result(K, dps)
