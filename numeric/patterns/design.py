"""Design of patterns compatible at a prescribed deployed state (SM eq:supp-sp-opt-loop).

Problem (eq:supp-sp-opt-loop): among the patterns with the given boundary (kept fixed,
eq:supp-sp-EqSysBC) whose slits are geodesic (the great-circle constraints
eq:supp-sp-EqSys-2 are kept exactly), find the one closest to the reference cut ratios
``kbar`` in ``sum (k^b - kbar)^2 + (k^d - kbar)^2`` that is compatible at ``cos(omega*)``.

Parametrisation: with the boundary fixed and every vertex of a slit on its great circle, a
pattern has exactly two degrees of freedom per slit, its cut ratios ``(k^b, k^d)``; the
vertices follow from :class:`numeric.pattern.Tessellation` (Newton solve of
eq:supp-sp-EqSys-1/2).  So the SM's optimisation over vertex coordinates with the
constraints ``f^hat = 0`` is the same problem in the variables ``(k^b, k^d)``.  The
compatibility constraints ``h^tilde = 0`` (eq:supp-sp-comp) are imposed in the equivalent
smooth signed form :func:`numeric.kinematics.relation_mismatches` (one per independent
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
"""
from __future__ import annotations

import math

import numpy as np

from numeric.patterns.kinematics import DeploymentDomainError, deploy, relation_mismatches
from numeric.patterns.pattern import PatternError, Tessellation

__all__ = ["design", "DesignError", "DesignResult"]


class DesignError(ValueError):
    """The design problem failed (infeasible target state or no convergence)."""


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


def design(tess, cos_omega_star, kbar=None, maxiter=200, ftol=1e-12, bounds=(0.05, 0.95),
           fd_step=1e-7, constraint_tol=1e-9, method="sqp", step_tol=1e-9):
    """Pattern near ``kbar`` (default: the cut ratios of ``tess``) compatible at
    ``cos_omega_star`` in (-1, 1] (eq:supp-sp-opt-loop).  Returns a :class:`DesignResult`;
    ``result.tess`` is the designed :class:`Tessellation` (same boundary).

    Raises :class:`DesignError` if the constraint residual stays above ``constraint_tol``
    (scaled by the side length) or the target state is outside the feasible domain.
    """
    from scipy.optimize import minimize

    from numeric.input.numbers import real_input_float

    try:
        x_star = float(real_input_float(cos_omega_star, "cos(omega*)", "(-1, 1]"))
    except ValueError as exc:
        raise DesignError(str(exc)) from None
    if not (math.isfinite(x_star) and -1 < x_star <= 1):
        raise DesignError(f"cos(omega*) must lie in (-1, 1], got {cos_omega_star!r}")
    for name, v in (("maxiter", maxiter),):
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 1:
            raise DesignError(f"{name} must be a positive integer, got {v!r}")
    if tess.M < 3 or tess.N < 3:
        raise DesignError("strips (M or N = 2) are compatible at every state; nothing to design")
    M, N = tess.M, tess.N
    shape = (M - 1, N - 1)
    n = (M - 1) * (N - 1)
    kb0, kd0 = tess.cut_ratios()
    if kbar is None:
        kbar_b, kbar_d = kb0.copy(), kd0.copy()
    else:
        try:
            kbar = real_input_float(kbar, "kbar", "(0, 1) (scalar or (M-1, N-1) array)")
        except ValueError as exc:
            raise DesignError(str(exc)) from None
        if kbar.ndim not in (0, 2) or (kbar.ndim == 2 and kbar.shape != shape):
            raise DesignError(f"kbar must be a scalar or an array of shape (M-1, N-1) = {shape}, "
                              f"got shape {kbar.shape}")
        kbar_b = np.broadcast_to(kbar, shape).copy()
        if np.any(kbar_b <= 0) or np.any(kbar_b >= 1):
            raise DesignError("kbar (the reference cut ratios) must lie in (0, 1)")
        kbar_d = kbar_b.copy()
    ref = np.concatenate([kbar_b.ravel(), kbar_d.ravel()])
    z0 = np.concatenate([kb0.ravel(), kd0.ravel()])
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

    def cons_jac(z):
        c0 = cons(z)
        J = np.zeros((len(c0), len(z)))
        for i in range(len(z)):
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
    if method == "sqp":
        z, nit, msg, ok = _sqp(z0, ref, cons, cons_jac, bounds, maxiter, step_tol)
    elif method == "SLSQP":
        try:
            res = minimize(fun, z0, jac=grad, method="SLSQP",
                           constraints=[{"type": "eq", "fun": cons, "jac": cons_jac}],
                           bounds=[bounds] * len(z0),
                           options={"maxiter": maxiter, "ftol": ftol})
        except _Infeasible as exc:
            raise DesignError(f"design left the feasible domain: {exc}") from None
        z, nit, msg, ok = res.x, res.nit, res.message, res.success
    else:
        raise ValueError(f"method must be 'sqp' or 'SLSQP', got {method!r}")

    class res:  # noqa: N801 - small record
        pass

    res.nit, res.message, res.success = nit, msg, ok
    out = tess.with_ratios(z[:n].reshape(shape), z[n:].reshape(shape))
    mism = relation_mismatches(out, x_star)
    gap = deploy(out, x_star).max_residual
    tol = constraint_tol * float(tess.side)
    result = DesignResult(tess=out, cos_omega_star=x_star, kb=z[:n].reshape(shape),
                          kd=z[n:].reshape(shape), objective=fun(z),
                          constraint_residual=float(gap),
                          mismatch=float(np.max(np.abs(mism))) if len(mism) else 0.0,
                          iterations=int(res.nit), success=bool(res.success) and gap <= tol,
                          message=str(res.message))
    if gap > tol:
        raise DesignError(f"design did not reach compatibility at cos(omega*) = {x_star}: "
                          f"largest hinge gap {gap:.3e} > {tol:.1e} ({res.message})")
    return result


class _Infeasible(Exception):
    pass


def _sqp(z0, ref, cons, cons_jac, bounds, maxiter, step_tol):
    """Projection SQP (module docstring) with step halving on infeasible iterates."""
    z = z0.copy()
    lo, hi = bounds
    for it in range(1, maxiter + 1):
        try:
            c = cons(z)
            J = cons_jac(z)
        except _Infeasible as exc:
            raise DesignError(f"design left the feasible domain: {exc}") from None
        try:
            mu = np.linalg.solve(J @ J.T, J @ (z - ref) - c)
        except np.linalg.LinAlgError:
            raise DesignError("compatibility constraints are degenerate (rank-deficient "
                              "Jacobian)") from None
        step = ref + J.T @ mu - z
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
        if np.max(np.abs(lam * step)) < step_tol:
            return z, it, "converged (step below tolerance)", True
    return z, maxiter, "maximum number of iterations reached", False
