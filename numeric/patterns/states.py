"""Compatible states of an M x N tessellation (Theorem 1, eq:supp-sp-comp): the feasible
domain ``[-1, c_r]`` of cos(omega) and every cos(omega*) where all hinge gaps vanish.
Conventions: :mod:`numeric.patterns.kinematics`.
"""
from __future__ import annotations

import numpy as np

from numeric.input.precision import result, to_ctx, working
from numeric.patterns.errors import (DeploymentDomainError, FloppyTessellationError,
                                     IncompatibleCountError)
from numeric.patterns.inputs import dps_arg, int_option, pattern_arg, real_option
from numeric.patterns.placement import deploy, feasible_end, feasible_top
from numeric.patterns.propagation import _mpf, loop_mismatch, loop_of, loop_slits
from numeric.slits.loop import FloppyLoopError

__all__ = ["feasible_interval", "feasible_range", "compatible_states"]


def feasible_range(tess, tol=1e-15):
    """The feasible range ``(-1.0, c_r)`` of cos(omega) of the whole relaxed tessellation
    (Theorem 1, eq:supp-sp-comp): every slit has a convex void for ``-1 <= cos(omega) <=
    c_r``; the tightest slit decides (bisection to ``tol`` in (0, 0.1], see
    :func:`feasible_interval`).  ``deploy`` beyond it raises :class:`DeploymentDomainError`."""
    return -1.0, feasible_interval(tess, tol=tol)[1]


def _chain_feasible(tess, x):
    try:
        loop_mismatch(tess, x)
        return True
    except ValueError:
        return False


def feasible_interval(tess, tol=1e-15, full=True):
    """Upper end c_r of the feasible domain [-1, c_r] of the 3 x 3 loop around P[2,2]
    and of the whole relaxed tessellation: ``(c_loop, c_all)`` (bisection on feasibility to
    ``tol`` in (0, 0.1]); ``full=False`` returns ``c_loop`` only."""
    pattern_arg(tess)
    tol = real_option(tol, "tol", 0.0, 0.1)
    if not isinstance(full, (bool, np.bool_)):
        raise ValueError(f"full must be True or False, got {full!r}")
    cache = tess.__dict__.setdefault("_feasible", {})
    if tol in cache:
        return cache[tol] if full else cache[tol][0]

    c_loop = feasible_end(lambda x: _chain_feasible(tess, x), tol) \
        if tess.M >= 3 and tess.N >= 3 else 1.0
    if not full:
        return c_loop

    c_all = feasible_top(tess, tol)
    cache[tol] = (c_loop, c_all)
    return c_loop, c_all


def _refine_root(tess, x0, lo, hi, dps):
    """mpmath Newton refinement (fixed-step difference quotient) of a simple root of
    :func:`loop_mismatch` from the float root ``x0``; stays within 1e-6 of ``x0``."""
    with working(dps) as ctx:
        f = lambda t: to_ctx(ctx, loop_mismatch(tess, result(t, dps), dps))
        x = ctx.mpf(x0)
        h = ctx.mpf(10) ** (-(dps // 2 + 2))
        for _ in range(dps // 3 + 30):
            fx = f(x)
            d = (f(x + h) - fx) / h if x + h <= hi else (fx - f(x - h)) / h
            if d == 0:
                break
            step = fx / d
            x = x - step
            if abs(x - x0) > 1e-6:
                raise IncompatibleCountError(f"mpmath refinement of the root {x0} diverged")
            if abs(step) < ctx.mpf(10) ** (-dps - 3):
                break
        return result(x, dps)


def compatible_states(tess, dps=None, n_grid=64, tol=None, certify=False, digits=30):
    """Every cos(omega*) in the feasible domain where all residuals vanish, ascending.

    ``certify=True`` (3 x 3 tessellations): the certified states of the loop around P[2,2]
    (:meth:`numeric.slits.loop.Loop.compatible_states` with ``certify=True``: ``arb`` balls
    each containing exactly one root of g(x) = x on [-1, c_r], the rest proved root-free,
    radius <= 10^-digits (1 + |x|), ``.certificate``).  For 3 x 3 the four loop slits are
    all the slits, so these are the compatible states of the tessellation (of the loop of
    its slit sides as stored in float64).  For larger M x N the states must close every
    loop of the relaxed tessellation at once, which is not certified: ``ValueError``.

    Search: by Theorem 1 the compatible states of the tessellation are among the roots of
    the convex loop mismatch h (:func:`loop_mismatch`) of the 3 x 3 part around ``P[2,2]``:
    -1 and at most one more (sign change of h on a grid of ``n_grid`` points; if ``h'(-1)
    < 0`` the interval next to -1 is bracketed too; brentq, then mpmath at ``dps``).  A root
    is kept when the whole relaxed tessellation closes there (max residual below ``tol`` in
    ``(0, 0.01 side]``, default ``1e-7 * side`` for float, ``10**(3 - dps//2) * side`` with
    ``dps``: angles from cosines near the compact states carry half the digits).  Raises
    :class:`FloppyTessellationError` when h vanishes identically (strips, K = 0
    parallelograms) and :class:`IncompatibleCountError` for a count other than 1 or 2 with
    the default ``tol`` (a ``ValueError`` naming ``tol`` for a given one).  On the hyperbolic
    plane (K < 0) Theorem 1 has no proof (lemma ``hyperbolic``) and every sign change of h
    on the grid is solved: any number of states >= 1 is returned.  ``n_grid``: an
    integer from 2 to 10000; ``dps`` at most the pattern's.
    """
    from scipy.optimize import brentq

    pattern_arg(tess)
    if not isinstance(certify, (bool, np.bool_)):
        raise ValueError(f"certify must be True or False, got {certify!r}")
    if certify:
        return _certified(tess, digits)
    dps = dps_arg(dps)
    n_grid = int_option(n_grid, "n_grid", 2, 10000)
    side = float(tess.side)
    user_tol = tol is not None
    if user_tol:
        tol = real_option(tol, "tol", 0.0, 1e-2 * side)
    if dps is not None and (tess.dps is None or tess.dps < dps):
        raise ValueError(f"dps must be at most the pattern's dps ({tess.dps}): compatible "
                         f"states at dps={dps} need a pattern built with dps >= {dps}")
    if tol is None:
        tol = 1e-7 * side if dps is None else 10.0 ** (3 - dps // 2) * side
    if tess.M < 3 or tess.N < 3:
        raise FloppyTessellationError(
            "a strip (M or N = 2) is rigidly deployable: every cos(omega) is compatible")
    c_loop = feasible_interval(tess, full=False)
    xs = np.linspace(-1.0, c_loop, n_grid + 1)
    hs = np.array([float(loop_mismatch(tess, float(x))) for x in xs])
    scale = max(1.0, float(np.max(np.abs(hs))))
    if np.max(np.abs(hs)) < 1e-13:
        cfg = [deploy(tess, float(x)).max_residual for x in xs[1::max(1, n_grid // 8)]]
        if max(cfg) < tol:
            raise FloppyTessellationError(
                "floppy tessellation: compatible for every cos(omega) in "
                f"[-1, {feasible_interval(tess)[1]}] (all residuals vanish)")
    S = loop_slits(tess)
    slope = 1.0
    for s in S:
        slope *= -float(s.gbar_prime(1.0))
    dh = slope - 1.0
    cands = [-1.0]
    brackets = []
    for k in range(1, n_grid + 1):
        a, b = hs[k - 1], hs[k]
        if k == 1:
            if dh < -1e-12 and b > 0:
                brackets.append((xs[0], xs[1]))
            continue
        if a < 0 < b or a > 0 > b:
            brackets.append((xs[k - 1], xs[k]))
        elif b == 0 and k < n_grid:
            cands.append(float(xs[k]))
    if abs(hs[-1]) <= 1e-12 * scale and hs[-2] < 0 < 1:
        cands.append(float(c_loop))
    f = lambda t: float(loop_mismatch(tess, t))
    for a, b in brackets:
        if a <= -1:
            # root in (-1, xs[1]): h < 0 just right of -1 because h'(-1) < 0
            w = b + 1
            for _ in range(60):
                w *= 0.25
                if f(-1 + w) < 0:
                    break
            else:
                continue
            a = -1 + w
        cands.append(brentq(f, a, b, xtol=1e-17, rtol=1e-15, maxiter=200))
    cands = sorted(set(cands))
    # dps refinement
    out = []
    for x in cands:
        if x == -1.0:
            xv = -1.0 if dps is None else result(_mpf(-1), dps)
        elif dps is None or x == c_loop:
            xv = x if dps is None else _refine_endpoint(tess, x, dps)
        else:
            xv = _refine_root(tess, x, -1, c_loop, dps)
        try:
            cfg = deploy(tess, xv, dps=dps) if dps is not None else deploy(tess, xv)
        except DeploymentDomainError:
            continue
        if float(cfg.max_residual) <= tol:
            out.append(xv)
    top = 2 if float(tess.K) >= 0 else len(out)   # K < 0: no Theorem 1 (lemma hyperbolic)
    if not 1 <= len(out) <= top and user_tol:
        raise ValueError(
            f"tol = {tol:g}: found {len(out)} compatible states; tol must lie between the "
            f"accuracy of the hinge gaps (about 1e-15 * side in float64) and the gaps away "
            f"from the compatible states")
    if not 1 <= len(out) <= top:
        raise IncompatibleCountError(
            f"found {len(out)} compatible states {[float(x) for x in out]} (candidates "
            f"{cands}); Theorem 1 allows 1 or 2")
    return out


def _refine_endpoint(tess, x, dps):
    with working(dps) as ctx:
        return result(ctx.mpf(x), dps)


def _certified(tess, digits):
    """Certified states of a 3 x 3 tessellation (see :func:`compatible_states`)."""
    if tess.M < 3 or tess.N < 3:
        raise FloppyTessellationError(
            "a strip (M or N = 2) is rigidly deployable: every cos(omega) is compatible")
    if (tess.M, tess.N) != (3, 3):
        raise ValueError(
            f"certify=True is implemented for 3 x 3 tessellations only, got {tess.M} x "
            f"{tess.N}: the compatible states of a larger relaxed tessellation must close "
            "every loop at once, and only the single-loop case is certified (use "
            "certify=False)")
    try:
        return loop_of(tess).compatible_states(certify=True, digits=digits)
    except FloppyLoopError:
        raise FloppyTessellationError(
            "floppy tessellation: the loop around P[2,2] is the identity (planar "
            "parallelograms), every cos(omega) is compatible") from None
