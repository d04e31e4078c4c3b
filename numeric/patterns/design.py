"""Design of patterns compatible at a prescribed deployed state (SM eq:supp-sp-opt-loop).

Problem (eq:supp-sp-opt-loop): among the patterns with the given boundary (kept fixed,
eq:supp-sp-EqSysBC) whose slits are geodesic (the great-circle constraints
eq:supp-sp-EqSys-2 are kept exactly), find the one closest to the reference cut ratios
``kbar`` in ``sum (k^b - kbar)^2 + (k^d - kbar)^2`` that is compatible at ``cos(omega*)``.

Parametrisation: with the boundary fixed and every vertex of a slit on its great circle, a
pattern has exactly two degrees of freedom per slit, its cut ratios ``(k^b, k^d)``; the
vertices follow from the pattern's own class (``tess.with_ratios``, Newton solve of
eq:supp-sp-EqSys-1/2).  So the SM's optimisation over vertex coordinates with the
constraints ``f^hat = 0`` is the same problem in the variables ``(k^b, k^d)``.  The
compatibility constraints ``h^tilde = 0`` (eq:supp-sp-comp) are imposed in the equivalent
smooth signed form :func:`numeric.patterns.kinematics.relation_mismatches` (one per independent
loop, zero iff every disconnected hinge closes); the reported ``constraint_residual`` is
the largest hinge gap of the relaxed tessellation at ``cos(omega*)`` (a length).

Solvers (constraint Jacobian by forward finite differences, each evaluation a warm-started
pattern solve):

* ``method="sqp"`` (default): sequential quadratic programming with the exact Hessian of the
  objective (2I) and linearised constraints, i.e. the minimum-distance projection
  ``z+ = kbar + J^T (J J^T)^{-1} (J (z - kbar) - c(z))``.  Its fixed points are exactly the
  KKT points of eq:supp-sp-opt-loop (``z - kbar = J^T mu``, ``c = 0``); convergence is
  linear with a rate of the order of (multiplier x constraint curvature), ~10 steps here.
* ``method="SLSQP"``: scipy's SLSQP on the same problem (slower, same optimum).

The compact end ``cos(omega*) = 1``: there every void angle is 0 or pi and the feasible
domain of a pattern ends (``c_r <= 1``); perturbing the cut ratios of a pattern compatible at
1 moves ``c_r`` below 1 (``k^d = k^b + 1e-9`` gives ``c_r = 1 - 1e-9``), so the finite
differences of the constraints leave the domain and the iteration above cannot be used.
By Corollary 1 of the main text (co:sp-para) a tessellation is compatible at the two compact
states ``cos(omega) = -1, 1`` if and only if every slit has equal opposite sides, i.e.
``k^b = k^d`` (the SM starts its design from such patterns, "i.e., compatible at
cos(omega*) = 1").  So at ``cos(omega*) = 1`` eq:supp-sp-opt-loop is solved in closed form:
minimising ``(k - kbar^b)^2 + (k - kbar^d)^2`` slit by slit gives ``k^b = k^d = (kbar^b +
kbar^d)/2`` (clipped to ``bounds``).  :func:`design` returns the given pattern itself when it
is that optimum, else the pattern with these ratios; both are checked on the deployed hinges.
"""
from __future__ import annotations

import numpy as np

from numeric.patterns.errors import DeploymentDomainError, DesignError, PatternError
from numeric.patterns.inputs import (int_option, pattern_arg, progress_arg, ratio_grid,
                                     real_arg, real_option)
from numeric.patterns.placement import deploy
from numeric.patterns.progress import Progress
from numeric.patterns.propagation import relation_mismatches

__all__ = ["design", "DesignError", "DesignResult"]


class DesignResult:
    """Outcome of :func:`design`: ``tess`` (the designed pattern), ``cos_omega_star``,
    ``kb``, ``kd``, ``objective``, ``constraint_residual`` (max hinge gap at cos(omega*)),
    ``mismatch`` (max |signed loop residual|), ``iterations``, ``success``, ``message``."""

    def __init__(self, **kw):
        self.__dict__.update(kw)

    def __repr__(self):
        return (f"DesignResult(cos_omega_star={self.cos_omega_star}, objective="
                f"{self.objective:.3e}, constraint_residual={self.constraint_residual:.2e}, "
                f"success={self.success})")


def _options(maxiter, ftol, bounds, fd_step, constraint_tol, method, step_tol, progress):
    maxiter = int_option(maxiter, "maxiter", 1, 100000, DesignError)
    ftol = real_option(ftol, "ftol", 1e-16, 1.0, DesignError, open_lo=False)
    fd_step = real_option(fd_step, "fd_step", 1e-12, 1e-2, DesignError, open_lo=False)
    constraint_tol = real_option(constraint_tol, "constraint_tol", 1e-15, 1.0, DesignError,
                                 open_lo=False)
    step_tol = real_option(step_tol, "step_tol", 1e-15, 1.0, DesignError, open_lo=False)
    if isinstance(bounds, (str, bytes)) or not hasattr(bounds, "__len__") or len(bounds) != 2:
        raise DesignError(f"bounds must be a pair (lo, hi) with 0 < lo < hi < 1, got "
                          f"{bounds!r}"[:200])
    lo = real_arg(bounds[0], "bounds[0]", "(0, 1)", DesignError)
    hi = real_arg(bounds[1], "bounds[1]", "(0, 1)", DesignError)
    if not 0 < lo < hi < 1:
        raise DesignError(f"bounds must be a pair (lo, hi) with 0 < lo < hi < 1, got "
                          f"({lo!r}, {hi!r})")
    if not isinstance(method, str) or method not in ("sqp", "SLSQP"):
        raise DesignError(f"method must be 'sqp' or 'SLSQP', got {method!r}"[:200])
    progress = progress_arg(progress, error=DesignError)
    return maxiter, ftol, (lo, hi), fd_step, constraint_tol, method, step_tol, progress


def design(tess, cos_omega_star, kbar=None, maxiter=200, ftol=1e-12, bounds=(0.05, 0.95),
           fd_step=1e-7, constraint_tol=1e-9, method="sqp", step_tol=1e-9, progress=False):
    """Pattern near ``kbar`` (default: the cut ratios of ``tess``) compatible at
    ``cos_omega_star`` in (-1, 1] (eq:supp-sp-opt-loop).  Returns a :class:`DesignResult`;
    ``result.tess`` is the designed pattern (same class and boundary as ``tess``, built by
    ``tess.with_ratios``).

    ``kbar``: scalar or ``(M-1, N-1)`` array in (0, 1); ``maxiter`` 1..100000; ``bounds``
    ``(lo, hi)`` with ``0 < lo < hi < 1`` for the cut ratios; ``fd_step`` in [1e-12, 0.01]
    (the finite-difference step of the constraint Jacobian); ``ftol`` in [1e-16, 1],
    ``constraint_tol`` and ``step_tol`` in [1e-15, 1]; ``method`` "sqp" or "SLSQP";
    ``progress=True`` shows the iterations with the step length and an ETA on stderr.
    Raises :class:`DesignError` (a ValueError) for bad arguments, if the constraint residual
    stays above ``constraint_tol`` (scaled by the side length) or the target state is outside
    the feasible domain.  ``cos_omega_star = 1``: see the module docstring.
    """
    pattern_arg(tess, error=DesignError)
    x_star = real_arg(cos_omega_star, "cos(omega*)", "(-1, 1]", DesignError)
    if not -1 < x_star <= 1:
        raise DesignError(f"cos(omega*) must lie in (-1, 1], got {x_star!r}")
    maxiter, ftol, bounds, fd_step, constraint_tol, method, step_tol, progress = _options(
        maxiter, ftol, bounds, fd_step, constraint_tol, method, step_tol, progress)
    if tess.M < 3 or tess.N < 3:
        raise DesignError("strips (M or N = 2) are compatible at every state; nothing to design")
    M, N = tess.M, tess.N
    shape = (M - 1, N - 1)
    n = (M - 1) * (N - 1)
    kb0, kd0 = tess.cut_ratios()
    if kbar is None:
        kbar_b, kbar_d = kb0.copy(), kd0.copy()
    else:
        kbar_b = ratio_grid(kbar, M, N, "kbar", DesignError)
        kbar_d = kbar_b.copy()
    ref = np.concatenate([kbar_b.ravel(), kbar_d.ravel()])
    z0 = np.concatenate([kb0.ravel(), kd0.ravel()])
    tol = constraint_tol * float(tess.side)
    if x_star == 1:
        return _design_at_one(tess, ref, z0, shape, tol, bounds)
    state = {"tess": tess, "z": z0.copy()}

    def build(z):
        if np.array_equal(z, state["z"]):
            return state["tess"]
        t = state["tess"].with_ratios(z[:n].reshape(shape), z[n:].reshape(shape))
        state["tess"], state["z"] = t, z.copy()
        return t

    def cons(z):
        try:
            t = build(z)
            return relation_mismatches(t, x_star)
        except (PatternError, DeploymentDomainError) as exc:
            raise _Infeasible(str(exc)) from None

    def cons_jac(z, bar=None):
        c0 = cons(z)
        J = np.zeros((len(c0), len(z)))
        for i in range(len(z)):
            if bar is not None and i % 8 == 0:
                bar.postfix(f"{bar.label}, Jacobian column {i}/{len(z)}")
            zp = z.copy()
            zp[i] += fd_step
            J[:, i] = (cons(zp) - c0) / fd_step
        build(z)
        return J

    def fun(z):
        r = z - ref
        return float(r @ r)

    def grad(z):
        return 2 * (z - ref)

    try:
        cons(z0)
    except _Infeasible as exc:
        raise DesignError(f"cos(omega*) = {x_star} is outside the feasible domain of the "
                          f"initial pattern: {exc}") from None
    with Progress(progress, f"design {M}x{N}") as bar:
        if method == "sqp":
            z, nit, msg, ok = _sqp(z0, ref, cons, cons_jac, bounds, maxiter, step_tol, bar)
        else:
            z, nit, msg, ok = _slsqp(fun, grad, z0, cons, cons_jac, bounds, maxiter, ftol, bar)
    out = tess.with_ratios(z[:n].reshape(shape), z[n:].reshape(shape))
    mism = relation_mismatches(out, x_star)
    gap = float(deploy(out, x_star).max_residual)
    if not gap <= tol:
        raise DesignError(f"design did not reach compatibility at cos(omega*) = {x_star}: "
                          f"largest hinge gap {gap:.3e} > {tol:.1e} ({msg})")
    return DesignResult(tess=out, cos_omega_star=x_star, kb=z[:n].reshape(shape),
                        kd=z[n:].reshape(shape), objective=fun(z), constraint_residual=gap,
                        mismatch=float(np.max(np.abs(mism))) if len(mism) else 0.0,
                        iterations=int(nit), success=bool(ok), message=str(msg))


def _design_at_one(tess, ref, z0, shape, tol, bounds):
    """cos(omega*) = 1 (module docstring): the closed-form optimum k^b = k^d = mean of the
    reference (Corollary 1); the pattern itself when it is already that pattern."""
    n = len(ref) // 2
    k = np.clip(0.5 * (ref[:n] + ref[n:]), bounds[0], bounds[1])
    z = np.concatenate([k, k])
    if np.array_equal(z, z0):
        out = tess
        message = ("cos(omega*) = 1: the pattern has k^b = k^d, so it is already compatible "
                   "there (Corollary 1, main text) and is the optimum; returned unchanged")
    else:
        try:
            out = tess.with_ratios(k.reshape(shape), k.reshape(shape))
        except PatternError as exc:
            raise DesignError(f"the pattern with k^b = k^d nearest the reference is "
                              f"infeasible: {exc}") from None
        message = ("cos(omega*) = 1: compatible iff k^b = k^d (Corollary 1, main text); the "
                   "optimum is k^b = k^d = (kbar^b + kbar^d)/2")
    try:
        cfg = deploy(out, 1.0)
    except DeploymentDomainError as exc:
        raise DesignError(f"cos(omega*) = 1 is not reached by the designed pattern: {exc}") \
            from None
    gap = float(cfg.max_residual)
    if not gap <= tol:
        raise DesignError(f"design did not reach compatibility at cos(omega*) = 1: largest "
                          f"hinge gap {gap:.3e} > {tol:.1e}")
    mism = relation_mismatches(out, 1.0)
    r = z - ref
    return DesignResult(tess=out, cos_omega_star=1.0, kb=z[:n].reshape(shape).copy(),
                        kd=z[n:].reshape(shape).copy(), objective=float(r @ r),
                        constraint_residual=gap,
                        mismatch=float(np.max(np.abs(mism))) if len(mism) else 0.0,
                        iterations=0, success=True, message=message)


class _Infeasible(Exception):
    pass


def _sqp(z0, ref, cons, cons_jac, bounds, maxiter, step_tol, bar):
    """Projection SQP (module docstring) with step halving on infeasible iterates."""
    z = z0.copy()
    lo, hi = bounds
    first = None
    for it in range(1, maxiter + 1):
        bar.label = f"iteration {it}"
        try:
            c = cons(z)
            J = cons_jac(z, bar)
        except _Infeasible as exc:
            raise DesignError(f"design left the feasible domain: {exc}") from None
        try:
            mu = np.linalg.solve(J @ J.T, J @ (z - ref) - c)
        except np.linalg.LinAlgError:
            raise DesignError("compatibility constraints are degenerate (rank-deficient "
                              "Jacobian)") from None
        step = ref + J.T @ mu - z
        if not np.all(np.isfinite(step)):
            raise DesignError("compatibility constraints are degenerate (non-finite step)")
        lam = 1.0
        while True:
            zn = np.clip(z + lam * step, lo, hi)
            try:
                cons(zn)
                break
            except _Infeasible:
                lam /= 2
                if lam < 1e-4:
                    raise DesignError("design step left the feasible domain") from None
        z = zn
        size = float(np.max(np.abs(lam * step)))
        first = max(size, 10 * step_tol) if first is None else first
        bar.towards(first, max(size, step_tol), step_tol)
        bar.postfix(f"iteration {it}, step {size:.1e}, |c| {float(np.max(np.abs(c))):.1e}")
        if size < step_tol:
            return z, it, "converged (step below tolerance)", True
    return z, maxiter, "maximum number of iterations reached", False


def _slsqp(fun, grad, z0, cons, cons_jac, bounds, maxiter, ftol, bar):
    """scipy's SLSQP on the same problem."""
    from scipy.optimize import minimize

    count = [0]

    def callback(zk):
        count[0] += 1
        bar.label = f"iteration {count[0]}"
        bar.fraction(count[0] / maxiter)
        bar.postfix(f"iteration {count[0]}, objective {fun(zk):.3e}")

    bar.label = "iteration 0"
    try:
        res = minimize(fun, z0, jac=grad, method="SLSQP",
                       constraints=[{"type": "eq", "fun": cons, "jac": cons_jac}],
                       bounds=[bounds] * len(z0), callback=callback,
                       options={"maxiter": maxiter, "ftol": ftol})
    except _Infeasible as exc:
        raise DesignError(f"design left the feasible domain: {exc}") from None
    return res.x, res.nit, res.message, res.success
