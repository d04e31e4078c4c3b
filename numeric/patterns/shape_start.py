"""The start of the shape design: a pattern compatible at omega* (SM Sec. VII: "the initial
tessellation is set to be compatible at omega*, obtained from eq:supp-sp-opt-loop with
constant cut ratios k^b = k^d = 0.5 and uniformly distributed boundary vertices").

:func:`compatible_start`:

1. ``tess`` itself when its largest hinge gap at cos(omega*) is at most 1e-10 times the side;
2. else :func:`numeric.patterns.design.design` (eq:supp-sp-opt-loop, boundary fixed);
3. when that fails (on large squares the relaxed tessellation, whose gaps grow with the side,
   leaves the feasible domain before it closes), a continuation in the side: ``design`` on
   the square of side ``f s`` for the largest ``f`` in 0.9, 0.8, ..., 0.5 where it succeeds,
   then the side is increased to ``s`` in adaptive steps, each solved on the exact system of
   :class:`numeric.patterns.shape_system.ShapeSystem` (every hinge closed, rigid panels, the
   state omega*, boundary fixed) by minimum-norm Newton steps from the last solution, with
   every deployed void held convex (``det[y_prev, y_v, y_next] >= void_min``, an active set:
   on large squares the nearest compatible patterns put a void at the end of its feasible
   domain) and the cut ratios in [0.05, 0.95].  Each step is accepted only when the
   package's kinematic deployment of the new pattern closes every hinge (the same branch);
4. from the end of the continuation, eq:supp-sp-opt-loop itself on the exact system: the
   cut ratios are brought towards those of ``tess`` (Levenberg-Marquardt, every hinge closed,
   voids convex, each step checked on the kinematic deployment).
"""
from __future__ import annotations

import math

import numpy as np

from numeric.patterns.errors import DeploymentDomainError, DesignError, PatternError
from numeric.patterns.placement import deploy
from numeric.patterns.shape_solve import (Inequalities, newton_constraints, ratio_objective,
                                          solve_shape)
from numeric.patterns.shape_system import ShapeSystem

__all__ = ["compatible_start", "VOID_MIN_START"]

#: the convexity margin of the voids in the side continuation (det of every void corner)
VOID_MIN_START = 1e-3


def _gap(tess, cs):
    try:
        return float(deploy(tess, cs).max_residual), None
    except DeploymentDomainError as exc:
        return math.inf, str(exc)


def compatible_start(tess, cs, bar=None, void_min=VOID_MIN_START):
    """A pattern on the square of ``tess`` (same boundary) compatible at ``cs`` = cos(omega*)
    (module docstring); raises :class:`DesignError` when none is found."""
    from numeric.patterns.design import design

    tol = 1e-10 * float(tess.side)
    gap, reason = _gap(tess, cs)
    if gap <= tol:
        return tess
    try:
        return design(tess, cs).tess
    except DesignError as exc:
        first = str(exc)
    kb, kd = tess.cut_ratios()
    ref = kb if np.array_equal(kb, kd) else None
    side = float(tess.side)
    for frac in (0.9, 0.8, 0.7, 0.6, 0.5):
        if bar is not None:
            bar.postfix(f"start: design on the square of side {frac:g} s")
        try:
            small = type(tess).square(tess.M, tess.N, frac * side, tess.K, kb=kb, kd=kd,
                                      boundary=tess.t_boundary)
            base = design(small, cs, kbar=ref).tess
            break
        except (DesignError, PatternError):
            continue
    else:
        raise DesignError(f"the start pattern is not compatible at cos(omega*) = {cs!r} "
                          f"({reason or f'hinge gap {gap:.2e}'}) and design() could not make "
                          f"it so, on this square ({first}) nor on smaller ones")
    out, system, z = _continue_side(tess, base, frac * side, side, cs, bar, void_min)
    return _nearest(tess, out, system, z, cs, kb, kd, bar, void_min)


def _nearest(tess, out, system, z, cs, kb, kd, bar, void_min, maxiter=150):
    """eq:supp-sp-opt-loop from the end of the continuation: the cut ratios brought towards
    the reference ``(kb, kd)`` of ``tess`` (least squares) with every hinge closed, the voids
    convex and each accepted step checked on the kinematic deployment."""
    ref = np.concatenate([np.asarray(kb, float)[tuple(np.array(tess.layout.nodes).T - 1)],
                          np.asarray(kd, float)[tuple(np.array(tess.layout.nodes).T - 1)]])
    side = float(tess.side)

    def pattern(zz):
        X = system.undeployed(zz)[0]
        G = X[:, 1:] / X[:, :1] / system.rk
        try:
            pat = type(tess).from_vertices(tess.M, tess.N, tess.side, tess.K, G,
                                           tess.t_boundary)
        except PatternError:
            return None
        return pat if _gap(pat, cs)[0] <= 1e-9 * side else None

    if bar is not None:
        bar.postfix("start: cut ratios towards the reference (eq:supp-sp-opt-loop)")
    res = solve_shape(system, z, None, maxiter=maxiter, fixed_boundary=True, void_min=void_min,
                      objective=ratio_objective(system, ref), accept=lambda zz:
                      pattern(zz) is not None)
    best = pattern(res["z"])
    return best if best is not None else out


def _continue_side(tess, base, s0, s1, cs, bar, void_min):
    """Continuation of the compatible pattern ``base`` (side ``s0``) to the side ``s1``."""
    system = ShapeSystem(base, cs)
    Y = np.zeros((system.npts, 3))
    Y[system.slot_point] = deploy(base, cs).corners.reshape(-1, 3) * system.rk
    z = np.concatenate([system.pattern_vector(base.G, base.t_boundary), Y.reshape(-1)])
    free = np.ones(system.n, bool)
    free[2 * system.nf:system.n_pattern] = False
    s, ds, ds_min = s0, (s1 - s0) / 8, (s1 - s0) / 2000
    active, out = {}, base
    while s < s1 * (1 - 1e-15):
        sn = min(s1, s + ds)
        if bar is not None:
            bar.postfix(f"start: side continued to {sn / s1:.4f} s")
        step = _side_step(tess, sn, z, free, cs, active, void_min)
        if step is not None:
            z, active, out, system = step
            s, ds = sn, min(1.5 * ds, (s1 - s0) / 4)
            continue
        ds /= 2
        if ds < ds_min:
            raise DesignError(f"the start pattern could not be made compatible at cos(omega*) "
                              f"= {cs!r}: the continuation in the side stopped at "
                              f"{s / s1:.4f} s (design() works up to {s0 / s1:.2f} s)")
    return out, system, z


def _side_step(tess, sn, z, free, cs, active, void_min):
    """One continuation step to side ``sn``: ``(z, active, pattern)`` or None."""
    try:
        shape = type(tess).square(tess.M, tess.N, sn, tess.K, kb=0.5,
                                  boundary=tess.t_boundary)
    except PatternError:
        return None
    system = ShapeSystem(shape, cs)
    ineq = Inequalities(system, (0.05, 0.95), void_min)
    held = dict(active)
    for _ in range(6):
        zn, r, _ = newton_constraints(system, z.copy(), None, free, tol=1e-13, maxit=30,
                                      ineq=ineq, active=held)
        new = False
        for name, v in ineq.values(zn).items():
            lo, hi = ineq.bounds(name)
            for i in np.where((v < lo - 1e-12) | (v > hi + 1e-12))[0]:
                if (name, int(i)) not in held:
                    held[(name, int(i))] = lo if v[i] < lo else hi
                    new = True
        if not new:
            break
    if not r <= 1e-12 or ineq.violated(zn) or system.convexity(zn) <= 0:
        return None
    X = system.undeployed(zn)[0]
    G = X[:, 1:] / X[:, :1] / system.rk
    try:
        pat = type(tess).from_vertices(tess.M, tess.N, sn, tess.K, G, tess.t_boundary)
    except PatternError:
        return None
    gap, _ = _gap(pat, cs)
    if not gap <= 1e-9 * sn:
        return None
    if sn == float(tess.side) and pat.side != tess.side:
        pat = type(tess).from_vertices(tess.M, tess.N, tess.side, tess.K, G, tess.t_boundary)
    return zn, held, pat, system
