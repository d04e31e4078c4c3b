"""Solvers of the inverse shape design (SM Sec. VII, eq:sp-opt-shape) on the constraint
system :class:`numeric.patterns.shape_system.ShapeSystem`.

Problem.  Among the patterns on the given spherical square (corners fixed, eq:supp-sp-BVC;
boundary vertices on its sides, eq:supp-sp-BV) that are compatible at ``omega*`` and whose
slits are geodesic, find one whose deployed rim lies on the circle ``x = lam``.  The SM
minimises ``(lam - lam0)^2`` subject to the rim lying on ``x = lam``; its minimum is 0 exactly
when the circle ``lam0`` is reachable.  Here the equality constraints of
:class:`ShapeSystem` (great circle, sphere, rigid panels, ``omega*``) are kept exactly at
every iterate and the rim is brought to the circle by minimising

    F(z) = 1/2 sum_rim (y_x - lam0)^2

(zero iff every rim point is on the circle) with the ordering of the boundary parameters
kept as bounds ``t_{k+1} - t_k >= min_spacing / N``.

Method (``method="sqp"``): a Levenberg-Marquardt-regularised SQP.  Each step solves the
sparse KKT system of ``min 1/2 d^T (A + mu W) d + g^T d`` subject to ``J d = -c`` (``A`` the
Gauss-Newton Hessian of F: 1 on the rim x components; ``W`` a diagonal metric: 1 on the
pattern, ``1e-4`` on the deployed points; ``J`` the exact sparse Jacobian), accepts it when
the merit ``F + rho |c|_1`` decreases (then ``mu`` shrinks) and otherwise raises ``mu``.
Boundary parameters that reach their bound are frozen (an active set).  Quadratic
convergence of the constraints, linear-to-superlinear of F.  ``method="SLSQP"``: scipy's
SLSQP on the same objective, constraints and bounds (dense; for comparison).
"""
from __future__ import annotations

import time

import numpy as np
import scipy.sparse as sps
import scipy.sparse.linalg as spla

__all__ = ["solve_shape", "newton_constraints"]

_W_DEPLOYED = 1e-4


def _metric(system):
    w = np.ones(system.n)
    w[2 * system.nf:system.n_pattern] = system.s ** 2
    w[system.n_pattern:] = _W_DEPLOYED
    return w


def _kkt_step(J, H, g, c, free):
    """Solve ``min 1/2 d^T H d + g^T d`` s.t. ``J d = -c`` on the ``free`` variables
    (``H``: a vector (diagonal) or a sparse matrix)."""
    Jf = J[:, free]
    Hf = sps.diags(H[free]) if isinstance(H, np.ndarray) else H[free][:, free]
    K = sps.bmat([[Hf, Jf.T], [Jf, None]], format="csc")
    rhs = np.concatenate([-g[free], -c])
    try:
        sol = spla.splu(K).solve(rhs)
    except RuntimeError:
        return None
    d = np.zeros(H.shape[0])
    d[free] = sol[:free.sum()]
    return d if np.all(np.isfinite(d)) else None


def newton_constraints(system, z, lam=None, free=None, tol=1e-14, maxit=30):
    """Minimum-norm Newton iteration onto ``c(z) = 0`` (``lam``: with the circle rows);
    returns ``(z, max|c|, iterations)``."""
    w = _metric(system)
    free = np.ones(system.n, bool) if free is None else free
    r = np.abs(system.residual(z, lam)).max()
    for it in range(1, maxit + 1):
        if r <= tol:
            return z, r, it - 1
        c, J = system.jacobian(z, lam)
        d = _kkt_step(J, w, np.zeros(system.n), c, free)
        if d is None:
            break
        a = 1.0
        while a >= 1e-3:
            zn = z + a * d
            rn = np.abs(system.residual(zn, lam)).max()
            if rn < r:
                break
            a /= 2
        if not rn < r:
            break
        z, r = zn, rn
    return z, r, maxit


def _spacing_rows(system):
    """Pairs (a, b) of t-slots (None = fixed end 0 or 1) of consecutive boundary parameters."""
    rows = []
    for key in "BULR":
        idx = [k for k, (kk, _) in enumerate(system.t_slots) if kk == key]
        chain = [None] + idx + [None]
        rows += list(zip(chain[:-1], chain[1:]))
    return rows


def _spacing(system, z, rows):
    t = z[2 * system.nf:system.n_pattern]
    out = []
    for k, (a, b) in enumerate(rows):
        lo = 0.0 if a is None else t[a]
        hi = 1.0 if b is None else t[b]
        out.append(hi - lo)
    return np.array(out)


def _admissible(system, z, kbounds):
    kb, kd = system.ratios(z)
    lo, hi = kbounds
    return bool(np.all((kb >= lo) & (kb <= hi) & (kd >= lo) & (kd <= hi))
                and system.convexity(z) > 0)


def solve_shape(system, z0, lam0, min_spacing=0.3, maxiter=300, tol=1e-12, bar=None,
                fixed_boundary=False, kbounds=(0.05, 0.95), accept=None):
    """Levenberg-Marquardt SQP of the module docstring from ``z0`` (a point with ``c = 0``);
    the objective is :meth:`ShapeSystem.objective_rows` (rim to the circle ``lam0`` and the
    gaps of the open hinges).  ``fixed_boundary``: the boundary parameters are not varied.

    Returns a dict: ``z``, ``F`` (final objective), ``distance`` (max |A z - b|, the largest
    rim distance in x or gap component), ``constraint`` (max |c|), ``iterations``,
    ``seconds``, ``message``, ``converged``."""
    start = time.perf_counter()
    n_side = max(system.M, system.N)
    bound = min_spacing / n_side
    rows = _spacing_rows(system)
    Aobj, bobj = system.objective_rows(lam0)
    AtA = (Aobj.T @ Aobj).tocsr()
    w = _metric(system)
    W = sps.diags(w).tocsr()
    z = z0.copy()
    free = np.ones(system.n, bool)
    if fixed_boundary:
        free[2 * system.nf:system.n_pattern] = False

    def resid(zz):
        return Aobj @ zz - bobj

    def F(zz):
        d = resid(zz)
        return 0.5 * float(d @ d)

    mu = 1e-3
    msg = "maximum number of iterations reached"
    it = 0
    for it in range(1, maxiter + 1):
        c, J = system.jacobian(z, None)
        g = Aobj.T @ resid(z)
        accepted = False
        while mu < 1e8:
            d = _kkt_step(J, (AtA + mu * W).tocsr(), g, c, free)
            if d is None:
                mu *= 10
                continue
            # keep the boundary parameters ordered: shorten the step, freeze what hits
            sp0 = _spacing(system, z, rows)
            sp1 = _spacing(system, z + d, rows)
            shrink = 1.0
            hit = []
            for k, (s0, s1) in enumerate(zip(sp0, sp1)):
                if s1 < bound <= s0 + 1e-15 and s0 > s1:
                    frac = (s0 - bound) / (s0 - s1)
                    if frac < shrink:
                        shrink = frac
                    hit.append(k)
            zn, rn, _ = newton_constraints(system, z + shrink * d, None, free, tol=1e-14,
                                           maxit=8)
            if rn <= 1e-12 and F(zn) < F(z) and _admissible(system, zn, kbounds) and \
                    (accept is None or accept(zn)):
                z = zn
                accepted = True
                mu = max(mu / 3, 1e-9)
                for k in hit:
                    if _spacing(system, z, rows)[k] <= bound * (1 + 1e-9):
                        for slot in rows[k]:
                            if slot is not None:
                                free[2 * system.nf + slot] = False
                break
            mu *= 4
        if not accepted:
            msg = "no descent step (the regularisation grew without bound)"
            break
        r = float(np.max(np.abs(system.residual(z, None))))
        dist = float(np.max(np.abs(resid(z)))) if len(bobj) else 0.0
        if bar is not None:
            bar.postfix(f"iteration {it}, rim distance {dist:.2e}, constraints {r:.1e}")
            bar.towards(1.0, max(dist, tol), tol)
        if dist <= tol:
            msg = "rim on the circle"
            break
        if np.max(np.abs(shrink * d)) < 1e-15:
            msg = "stationary (step below 1e-15)"
            break
    c = system.residual(z, None)
    dist = float(np.max(np.abs(resid(z)))) if len(bobj) else 0.0
    return {"z": z, "F": F(z), "distance": dist, "constraint": float(np.max(np.abs(c))),
            "iterations": it, "seconds": time.perf_counter() - start, "message": msg,
            "converged": dist <= tol}
