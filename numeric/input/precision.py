"""Explicit working precision for every numeric entry point.

Every public numeric function takes ``dps``: ``None`` means IEEE float64 (numpy), an integer
means mpmath with that many correct significant digits.  mpmath work is done in a *private*
context per thread (``mpmath.MPContext``), never by assigning the global ``mpmath.mp.dps``,
so that

* the caller's ``mpmath.mp`` precision is never changed, and
* two threads evaluating at 15 and at 100 digits at the same time do not interfere
  (the global ``mp`` context is shared by all threads, so ``mp.workdps`` is not thread safe).

Results are returned as ordinary ``mpmath.mpf`` values of the global context that carry the
full requested precision: they are rounded once, to ``dps`` digits (plus nothing), and then
wrapped without a second rounding to the caller's current precision.  Print them with
``mpmath.nstr(x, dps)``.

>>> import mpmath
>>> before = mpmath.mp.dps
>>> with working(50) as ctx:
...     y = ctx.sqrt(2)
>>> r = result(y, 50)
>>> mpmath.nstr(r, 50)
'1.4142135623730950488016887242096980785696718753769'
>>> before == mpmath.mp.dps
True
"""
from __future__ import annotations

import contextlib
import math
import threading
from fractions import Fraction

import mpmath
import numpy as np
from mpmath import libmp

__all__ = [
    "GUARD_DIGITS",
    "MAX_DPS",
    "check_dps",
    "working",
    "result",
    "to_ctx",
    "bits",
    "is_mp",
]

#: Guard digits added inside every mpmath evaluation; results are rounded once on return.
GUARD_DIGITS = 15

_local = threading.local()


#: The largest number of digits a user may ask for; internal guard digits may go beyond it.
MAX_DPS = 100000


def check_dps(dps, name="dps"):
    """Validate a user's ``dps`` argument: ``None`` (float64) or an integer in [1, MAX_DPS].

    NumPy integers are integers; bools, floats, strings and everything else are rejected with a
    ``ValueError`` naming ``name``.  Returns the value as a Python ``int`` (or None).
    """
    if dps is None:
        return None
    if isinstance(dps, (bool, np.bool_)) or not isinstance(dps, (int, np.integer)):
        raise ValueError(f"{name} must be None (float64) or an integer from 1 to {MAX_DPS} "
                         f"(digits), got {dps!r}")
    dps = int(dps)
    if not 1 <= dps <= MAX_DPS:
        raise ValueError(f"{name} must be between 1 and {MAX_DPS} digits, got {dps}")
    return dps


def _check_internal(dps):
    """Digits of an internal working context: the user's request plus guard digits."""
    if isinstance(dps, (bool, np.bool_)) or not isinstance(dps, (int, np.integer)) \
            or not 1 <= int(dps) <= 2 * MAX_DPS:
        raise ValueError(f"working precision must be an integer from 1 to {2 * MAX_DPS} digits, "
                         f"got {dps!r}")
    return int(dps)


def bits(dps: int) -> int:
    """Binary precision that holds ``dps`` decimal digits."""
    return int(math.ceil(dps * 3.3219280948873626)) + 1


def _pool():
    pool = getattr(_local, "contexts", None)
    if pool is None:
        pool = _local.contexts = []
    return pool


@contextlib.contextmanager
def working(dps: int, guard: int = GUARD_DIGITS):
    """A private, thread-local mpmath context at ``dps + guard`` digits.

    Re-entrant: nested calls get their own context, so an inner evaluation at another
    precision never changes the outer one.
    """
    dps = _check_internal(dps)
    pool = _pool()
    ctx = pool.pop() if pool else mpmath.MPContext()
    ctx.prec = bits(dps + guard)
    try:
        yield ctx
    finally:
        pool.append(ctx)


def to_ctx(ctx, x):
    """Convert a number (float, int, str, Fraction, mpf of any context, SymPy number) to ``ctx``.

    SymPy numbers are evaluated at the context's precision, so exact input such as
    ``sympy.pi/7`` keeps all its digits.
    """
    if hasattr(x, "_mpf_"):
        return ctx.make_mpf(libmp.mpf_pos(x._mpf_, ctx.prec, "n"))
    if hasattr(x, "evalf") and not isinstance(x, (int, float)):
        digits = int(ctx.prec / 3.3219280948873626) + 2
        val = x.evalf(digits)
        if not val.is_real:
            raise ValueError(f"expected a real number, got {x!r}")
        return ctx.mpf(str(val))
    if isinstance(x, Fraction):
        return ctx.mpf(x.numerator) / x.denominator
    return ctx.mpf(x)


def result(x, dps: int):
    """Round ``x`` once to ``dps`` digits and return it as a global-context ``mpmath.mpf``.

    The global precision is not consulted, so no digits are lost when the caller works at a
    lower ``mpmath.mp.dps``.  Tuples and lists are converted element-wise.
    """
    if isinstance(x, (tuple, list)):
        return type(x)(result(v, dps) for v in x)
    if hasattr(x, "_mpc_"):
        raise ValueError("internal error: complex intermediate result (point outside the domain?)")
    raw = x._mpf_ if hasattr(x, "_mpf_") else mpmath.mpf(x)._mpf_
    return mpmath.mp.make_mpf(libmp.mpf_pos(raw, bits(dps), "n"))


def is_mp(x) -> bool:
    """True for mpmath reals of any context."""
    return hasattr(x, "_mpf_")
