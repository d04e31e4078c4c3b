"""Solvers of the inverse shape design (SM Sec. VII, eq:sp-opt-shape) on the constraint
system :class:`numeric.patterns.shape_system.ShapeSystem`.

Problem.  Among the patterns on the given spherical square (corners fixed, eq:supp-sp-BVC;
boundary vertices on its sides, eq:supp-sp-BV) that are compatible at ``omega*`` and whose
slits are geodesic, find one whose deployed rim lies on the circle ``x = lam``.  The SM
minimises ``(lam - lam0)^2`` subject to the rim lying on ``x = lam``; its minimum is 0 exactly
when the circle ``lam0`` is reachable.  Here the equality constraints of
:class:`ShapeSystem` (great circle, sphere, rigid panels, ``omega*``, every hinge) are kept
exactly at every iterate and the rim is brought to the circle by minimising the least-squares
objective of :meth:`ShapeSystem.objective_rows`,

    F(z) = 1/2 sum_rim (y_x - lam0)^2     (+ 1/2 |gap|^2 at open hinges, if any)

(zero iff every rim point is on the circle), subject to inequalities held by an active set:

* the boundary parameters stay ordered, ``t_{k+1} - t_k >= min_spacing / N``;
* the cut ratios stay in ``kbounds`` (measured on the vertices, exact Jacobian);
* every deployed void stays convex with its angles in (0, pi): at each void vertex
  ``det[y_prev, y_v, y_next] >= void_min`` (:meth:`ShapeSystem.void_jacobian`, exact
  Jacobian; zero when the void angle there reaches 0 or pi).

Method (``method="lm"``, :func:`solve_shape`): a Levenberg-Marquardt-regularised SQP.  Each
step solves the sparse KKT system of ``min 1/2 d^T (A^T A + mu W) d + g^T d`` subject to the
linearised equalities and active inequalities (``W`` a diagonal metric: 1 on the pattern,
``1e-4`` on the deployed points); a step that would cross an inequality is shortened to it and
the inequality is then held (active).  The step is put back on the constraints by a
minimum-norm Newton iteration and accepted when F decreases and the optional ``accept(z)``
holds (the caller checks the package's kinematic deployment); otherwise ``mu`` grows.
``method="trust-constr"`` (:func:`solve_shape_scipy`): scipy's solver on the same problem.
"""
from __future__ import annotations

import time

import numpy as np
import scipy.sparse as sps
import scipy.sparse.linalg as spla

__all__ = ["solve_shape", "solve_shape_scipy", "newton_constraints", "Inequalities",
           "ratio_objective"]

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


def newton_constraints(system, z, lam=None, free=None, tol=1e-14, maxit=30, ineq=None,
                       active=None):
    """Minimum-norm Newton iteration onto ``c(z) = 0`` (``lam``: with the circle rows;
    ``ineq``/``active``: :class:`Inequalities` held at their values as extra equations);
    returns ``(z, max|c|, iterations)``."""
    w = _metric(system)
    free = np.ones(system.n, bool) if free is None else free

    def full(zz, jac):
        if jac:
            c, J = system.jacobian(zz, lam)
        else:
            c, J = system.residual(zz, lam), None
        if active:
            ce, Je = ineq.held(zz, active, jac)
            c = np.concatenate([c, ce])
            J = sps.vstack([J, Je]).tocsr() if jac else None
        return c, J

    r = np.abs(full(z, False)[0]).max()
    for it in range(1, maxit + 1):
        if r <= tol:
            return z, r, it - 1
        c, J = full(z, True)
        d = _kkt_step(J, w, np.zeros(system.n), c, free)
        if d is None:
            break
        a = 1.0
        while a >= 1e-3:
            zn = z + a * d
            rn = np.abs(full(zn, False)[0]).max()
            if rn < r:
                break
            a /= 2
        if not rn < r:
            break
        z, r = zn, rn
    return z, r, maxit


class Inequalities:
    """The inequalities of the design held by an active set: ``"ratio"`` (cut ratios in
    ``kbounds``) and ``"void"`` (``det[y_prev, y_v, y_next] >= void_min`` at every void
    vertex, the sign of a convex void).  Keys of an active set: ``(name, index)`` -> value."""

    def __init__(self, system, kbounds=(0.05, 0.95), void_min=None):
        self.system = system
        self.kbounds = kbounds
        self.void_min = void_min

    def values(self, z):
        out = {"ratio": np.concatenate(self.system.ratios(z))}
        if self.void_min is not None:
            out["void"] = self.system.void_jacobian(z)[0]
        return out

    def bounds(self, name):
        return self.kbounds if name == "ratio" else (self.void_min, np.inf)

    def held(self, z, active, jac):
        """Residuals (value - held value) and their Jacobian rows for the active set."""
        cs, Js = [], []
        for name, fn in (("ratio", self.system.ratio_jacobian),
                         ("void", self.system.void_jacobian)):
            keys = sorted(i for n, i in active if n == name)
            if not keys:
                continue
            idx = np.array(keys)
            if jac:
                v, J = fn(z)
                Js.append(J[idx])
            else:
                v = self.values(z)[name]
            cs.append(v[idx] - np.array([active[(name, i)] for i in keys]))
        c = np.concatenate(cs) if cs else np.zeros(0)
        J = sps.vstack(Js).tocsr() if jac and Js else (
            sps.csr_matrix((0, self.system.n)) if jac else None)
        return c, J

    def violated(self, z, slack=1e-9):
        """True when some inequality is violated by more than ``slack``."""
        for name, v in self.values(z).items():
            lo, hi = self.bounds(name)
            if np.any(v < lo - slack) or np.any(v > hi + slack):
                return True
        return False

    def crossing(self, z0, z1, active):
        """``(shrink, hits)``: the fraction of the step ``z0 -> z1`` at which the first
        inactive inequality is met (linear estimate) and the ones met, ``{key: bound}``."""
        v0, v1 = self.values(z0), self.values(z1)
        shrink, hits = 1.0, {}
        for name in v0:
            lo, hi = self.bounds(name)
            a, b = v0[name], v1[name]
            for i in np.where((b < lo) | (b > hi))[0]:
                key = (name, int(i))
                if key in active:
                    continue
                edge = lo if b[i] < lo else hi
                if (a[i] - edge) * (b[i] - edge) < 0:
                    shrink = min(shrink, float((a[i] - edge) / (a[i] - b[i])))
                hits[key] = float(edge)
        return shrink, hits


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


def _convex_panels(system, z):
    return system.convexity(z) > 0


def ratio_objective(system, reference):
    """The objective rows of eq:supp-sp-opt-loop: ``k(z) - reference`` for the cut ratios
    (``reference`` a number or an array of length 2 (M-1)(N-1)), with their Jacobian."""
    def rows(z):
        k, J = system.ratio_jacobian(z)
        return k - reference, J
    return rows


def solve_shape(system, z0, lam0, min_spacing=0.3, maxiter=300, tol=1e-12, bar=None,
                fixed_boundary=False, kbounds=(0.05, 0.95), accept=None, void_min=None,
                objective=None):
    """Levenberg-Marquardt SQP of the module docstring from ``z0`` (a point with ``c = 0``);
    the objective is :meth:`ShapeSystem.objective_rows` (rim to the circle ``lam0`` and the
    gaps of the open hinges).  ``fixed_boundary``: the boundary parameters are not varied;
    ``void_min``: hold every deployed void convex (None: not imposed); steps for which
    ``accept(z)`` (optional) is false are refused; ``objective``: a callable ``z -> (r, J)``
    of nonlinear least-squares rows used instead (e.g. :func:`ratio_objective`).

    Returns a dict: ``z``, ``F`` (final objective), ``distance`` (max |A z - b|, the largest
    rim distance in x or gap component), ``constraint`` (max |c|), ``iterations``,
    ``seconds``, ``message``, ``converged``, ``active`` (the inequalities held at the end)."""
    start = time.perf_counter()
    bound = min_spacing / max(system.M, system.N)
    rows = _spacing_rows(system)
    if objective is None:
        Aobj, bobj = system.objective_rows(lam0)

        def objective(zz):
            return Aobj @ zz - bobj, Aobj
    W = sps.diags(_metric(system)).tocsr()
    ineq = Inequalities(system, kbounds, void_min)
    z = z0.copy()
    free = np.ones(system.n, bool)
    if fixed_boundary:
        free[2 * system.nf:system.n_pattern] = False

    def resid(zz):
        return objective(zz)[0]

    def F(zz):
        d = resid(zz)
        return 0.5 * float(d @ d)

    mu = 1e-3
    msg = "maximum number of iterations reached"
    it = 0
    active = {}
    shrink, d = 1.0, np.zeros(system.n)
    for it in range(1, maxiter + 1):
        c, J = system.jacobian(z, None)
        if active:
            ce, Je = ineq.held(z, active, True)
            c = np.concatenate([c, ce])
            J = sps.vstack([J, Je]).tocsr()
        rz, Jr = objective(z)
        g = Jr.T @ rz
        AtA = (Jr.T @ Jr).tocsr()
        accepted = False
        while mu < 1e8:
            d = _kkt_step(J, (AtA + mu * W).tocsr(), g, c, free)
            if d is None:
                mu *= 10
                continue
            # boundary order and inequalities: shorten the step to the first one it meets
            shrink, hits = ineq.crossing(z, z + d, active)
            hit_t = []
            sp0, sp1 = _spacing(system, z, rows), _spacing(system, z + d, rows)
            for kk, (s0, s1) in enumerate(zip(sp0, sp1)):
                if s1 < bound <= s0 + 1e-15 and s0 > s1:
                    shrink = min(shrink, (s0 - bound) / (s0 - s1))
                    hit_t.append(kk)
            trial = z + shrink * d
            held = dict(active)
            now = ineq.values(trial)
            for key, edge in hits.items():
                if abs(now[key[0]][key[1]] - edge) <= 1e-6 * max(1.0, abs(edge)):
                    held[key] = edge
            zn, rn, _ = newton_constraints(system, trial, None, free, tol=1e-14, maxit=8,
                                           ineq=ineq, active=held)
            if rn <= 1e-12 and F(zn) < F(z) and not ineq.violated(zn) and \
                    _convex_panels(system, zn) and (accept is None or accept(zn)):
                z, active, accepted = zn, held, True
                mu = max(mu / 3, 1e-9)
                for kk in hit_t:
                    if _spacing(system, z, rows)[kk] <= bound * (1 + 1e-9):
                        for slot in rows[kk]:
                            if slot is not None:
                                free[2 * system.nf + slot] = False
                break
            mu *= 4
        if not accepted:
            msg = "no descent step (the regularisation grew without bound)"
            break
        r = float(np.max(np.abs(system.residual(z, None))))
        rz = resid(z)
        dist = float(np.max(np.abs(rz))) if len(rz) else 0.0
        if bar is not None:
            bar.postfix(f"iteration {it}, distance {dist:.2e}, constraints {r:.1e}, "
                        f"{len(active)} inequalities held")
            bar.towards(1.0, max(dist, tol), tol)
        if dist <= tol:
            msg = "objective reached zero"
            break
        if np.max(np.abs(shrink * d)) < 1e-15:
            msg = "stationary (step below 1e-15)"
            break
    c = system.residual(z, None)
    rz = resid(z)
    dist = float(np.max(np.abs(rz))) if len(rz) else 0.0
    return {"z": z, "F": F(z), "distance": dist, "constraint": float(np.max(np.abs(c))),
            "iterations": it, "seconds": time.perf_counter() - start, "message": msg,
            "converged": dist <= tol, "active": sorted(active)}


def solve_shape_scipy(system, z0, lam0, min_spacing=0.3, maxiter=3000, tol=1e-12, bar=None,
                      fixed_boundary=False, kbounds=(0.05, 0.95), ratio_weight=0.0):
    """scipy's ``trust-constr`` on the problem of :func:`solve_shape`, all derivatives exact:
    objective ``1/2 |A z - b|^2 + ratio_weight/2 |k - 1/2|^2`` (Hessian ``A^T A`` plus the
    Gauss-Newton term of the cut ratios), equality constraints ``c(z) = 0`` with their sparse
    Jacobian (constraint curvature by BFGS), cut ratios ``k`` in ``kbounds`` (a nonlinear
    inequality with its sparse Jacobian), the boundary spacing as a linear inequality.  The
    start may violate ``c``.  The end point is put back on ``c = 0`` by
    :func:`newton_constraints`.  Returns the dict of :func:`solve_shape`."""
    from scipy.optimize import BFGS, Bounds, LinearConstraint, NonlinearConstraint, minimize

    start = time.perf_counter()
    Aobj, bobj = system.objective_rows(lam0)
    AtA = (Aobj.T @ Aobj).tocsr()
    rw = float(ratio_weight)

    def f(z):
        d = Aobj @ z - bobj
        val = 0.5 * float(d @ d)
        if rw:
            k = system.ratios(z)
            k = np.concatenate(k) - 0.5
            val += 0.5 * rw * float(k @ k)
        return val

    def grad(z):
        g = Aobj.T @ (Aobj @ z - bobj)
        if rw:
            k, J = system.ratio_jacobian(z)
            g = g + rw * (J.T @ (k - 0.5))
        return g

    def hess(z):
        if not rw:
            return AtA
        _, J = system.ratio_jacobian(z)
        return (AtA + rw * (J.T @ J)).tocsr()

    cons = [NonlinearConstraint(lambda z: system.residual(z, None), 0.0, 0.0,
                                jac=lambda z: system.jacobian(z, None)[1], hess=BFGS()),
            NonlinearConstraint(lambda z: system.ratio_jacobian(z)[0], kbounds[0], kbounds[1],
                                jac=lambda z: system.ratio_jacobian(z)[1], hess=BFGS())]
    bounds = None
    if fixed_boundary:
        lo = np.full(system.n, -np.inf)
        hi = np.full(system.n, np.inf)
        sl = slice(2 * system.nf, system.n_pattern)
        lo[sl] = hi[sl] = z0[sl]
        bounds = Bounds(lo, hi)
    else:
        rows = _spacing_rows(system)
        L = sps.lil_matrix((len(rows), system.n))
        lb = np.full(len(rows), min_spacing / max(system.M, system.N))
        for r, (a, b) in enumerate(rows):
            if b is not None:
                L[r, 2 * system.nf + b] = 1.0
            else:
                lb[r] -= 1.0
            if a is not None:
                L[r, 2 * system.nf + a] = -1.0
        cons.append(LinearConstraint(L.tocsr(), lb, np.inf))
    count = [0]

    def callback(zk, state=None):
        count[0] += 1
        if bar is not None and count[0] % 20 == 0:
            d = float(np.max(np.abs(Aobj @ zk - bobj))) if len(bobj) else 0.0
            bar.fraction(min(count[0] / maxiter, 1.0))
            bar.postfix(f"iteration {count[0]}, distance {d:.2e}")
        return False

    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        res = minimize(f, z0, jac=grad, hess=hess, method="trust-constr", constraints=cons,
                       bounds=bounds, callback=callback,
                       options={"maxiter": maxiter, "gtol": 1e-14, "xtol": 1e-15})
    free = np.ones(system.n, bool)
    if fixed_boundary:
        free[2 * system.nf:system.n_pattern] = False
    z, r, _ = newton_constraints(system, res.x, None, free, tol=1e-14, maxit=20)
    dist = float(np.max(np.abs(Aobj @ z - bobj))) if len(bobj) else 0.0
    return {"z": z, "F": f(z), "distance": dist, "constraint": float(r),
            "iterations": int(res.nit), "seconds": time.perf_counter() - start,
            "message": str(res.message), "converged": dist <= tol}
