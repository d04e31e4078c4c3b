"""Helpers shared by the modules of :mod:`numeric.slits`: argument checks in the one input
rule (:mod:`numeric.input.numbers`, :func:`numeric.input.precision.check_dps`) and the
bracketed Newton solver used for domain ends, inverses and compatible states.
"""
from __future__ import annotations

import math

from numeric.input.numbers import exact_number
from numeric.input.precision import check_dps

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
