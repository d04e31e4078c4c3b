"""Helpers shared by the modules of :mod:`numeric.slits`: argument checks in the one input
rule (:mod:`numeric.input.numbers`, :func:`numeric.input.precision.check_dps`) and the
bracketed Newton solver used for domain ends, inverses and compatible states.
"""
from __future__ import annotations

import math

import mpmath

from numeric.input.numbers import eval_exact, exact_number
from numeric.input.precision import check_dps, working

__all__ = ["solve_increasing"]


def _dps(dps):
    """check_dps, returning a Python int (NumPy integers accepted) or None."""
    dps = check_dps(dps)
    return None if dps is None else int(dps)


def _exact_arg(value, name, allowed):
    """exact_number with the allowed range in the message."""
    try:
        return exact_number(value, name)
    except ValueError as err:
        raise ValueError(f"{err}; allowed: {allowed}") from None


def solve_increasing(fun, lo, hi, tol, ctx=None, x0=None, maxit=400):
    """Root of an increasing function on [lo, hi] (fun(lo) < 0 <= fun(hi)) by Newton with
    bisection safeguard; fun returns (value, derivative)."""
    x = hi if x0 is None else x0
    for _ in range(maxit):
        fx, dfx = fun(x)
        if fx == 0:
            return x
        if fx > 0:
            hi = x
        else:
            lo = x
        newton_ok = False
        if dfx != 0 and (ctx is None and math.isfinite(dfx) or ctx is not None
                         and ctx.isfinite(dfx)):
            step = fx / dfx
            if abs(step) <= tol * (abs(x) + tol):
                return x - step  # converged (x - step may round to x itself)
            xn = x - step
            if lo < xn < hi:
                newton_ok = True
        if not newton_ok:
            xn = (lo + hi) / 2
        if abs(xn - x) <= tol * (abs(xn) + tol) or hi - lo <= tol * (abs(hi) + tol):
            return xn
        x = xn
    return x


#: largest scaled half perimeter (a + b) sqrt(-K) of a hyperbolic slit (cosh(50) ~ 2.6e21)
HYPERBOLIC_MAX = 50


def check_scale(a, b, K, hyperbolic, sides_text, k_text):
    """The size bound of a slit with exact sides a, b (a + b = c + d) on curvature K != 0:
    a + b < pi/sqrt(K) on the sphere (a convex spherical quadrilateral has perimeter
    2(a+b) < 2 pi/sqrt(K)); (a + b) sqrt(-K) <= HYPERBOLIC_MAX on a hyperbolic sheet (cosh
    of it stays in float64 range).  Raises ValueError naming the bound."""
    with working(40) as ctx:
        Kv = eval_exact(ctx, K)
        per = eval_exact(ctx, a) + eval_exact(ctx, b)
        if hyperbolic:
            scaled = per * ctx.sqrt(-Kv)
            if not scaled <= HYPERBOLIC_MAX:
                raise ValueError(
                    f"for K < 0 the scaled half perimeter (a + b) sqrt(-K) = "
                    f"{mpmath.nstr(scaled, 8)} must be at most {HYPERBOLIC_MAX} (cosh of it "
                    f"must stay in float64 range); curvature K allowed: {k_text}")
            return
        lim = ctx.pi / ctx.sqrt(Kv)
        if not per < lim * (1 - ctx.mpf("1e-35")):
            raise ValueError(
                f"a + b = {mpmath.nstr(per, 8)} must be < pi/sqrt(K) = "
                f"{mpmath.nstr(lim, 8)} (a convex spherical quadrilateral has perimeter "
                f"2(a+b) < 2 pi/sqrt(K)); allowed side lengths: {sides_text}")
