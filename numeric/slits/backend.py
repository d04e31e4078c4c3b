r"""Arithmetic backends for the slit and loop kernels (:mod:`numeric.slits.kernel`).

Each closed form of :mod:`numeric.slits` is written once, as a function of a backend ``bk``
and coefficient objects whose fields are numbers of that backend.  In the spirit of mpmath's
contexts (``fp``/``mp``/``iv``) a backend provides

* constants ``zero, one, two, half, inf, pi``, the unit roundoff ``eps`` and the working
  ``precision`` in bits;
* ``convert(x)`` (alias ``mpf``): a number in the backend's representation;
* elementary functions ``sqrt, sin, cos, atan2`` and the tests ``isfinite``, ``isnan``;
* branch selection that is valid for a whole array: ``where(cond, a, b)`` (both branches are
  computed by the caller, so a kernel guards every denominator instead of relying on a
  short-circuit), ``max0(x) = max(x, 0)``, ``minimum(a, b)``, ``maximum(a, b)``,
  ``logical_or(a, b)`` and ``any(cond)``;
* compensated sums for numbers kept as an unevaluated pair ``hi + lo`` (a double-double in
  float64): ``split(x, offset=0)`` rounds a high-precision ``x - offset`` to ``(hi, lo)``,
  ``dd_add(hi, lo, x) = (hi + x) + lo`` and ``dd_sub(hi, lo, x) = (hi - x) + lo``.  Backends
  that carry enough digits in one number (mpmath) keep ``lo = 0`` and add it never;
* ``eq_zero(x)``: the test ``x == 0`` of a branch (the far-end test of the derivatives);
* ``errstate()``: a context in which IEEE division by zero and invalid operations do not warn
  (the kernels select the right value afterwards with ``where``).

Backends here: :class:`Float64Backend` (numpy, vectorised; ``scalar=True`` uses the ``math``
module on Python floats, for single-point calls), :class:`MpBackend` (a private mpmath
context from :func:`numeric.input.precision.working`); the ball-arithmetic backend
:class:`numeric.slits.backend_arb.ArbBackend` (python-flint ``arb``) implements the same
interface (``eq_zero`` and ``where`` then decide on balls or raise, ``split`` returns
``(x, 0)``).
"""
from __future__ import annotations

import contextlib
import math

import mpmath
import numpy as np
from mpmath import libmp

__all__ = ["Backend", "ExactSumsBackend", "Float64Backend", "MpBackend", "FLOAT64", "FLOAT64_SCALAR",
           "mp_backend"]


class Backend:
    """Interface of a kernel backend (see the module doc); concrete classes below."""

    name = "abstract"
    precision = 0
    eps = 0.0

    def convert(self, x):  # pragma: no cover - interface
        raise NotImplementedError

    def mpf(self, x):
        """Alias of :meth:`convert` (mpmath spelling)."""
        return self.convert(x)

    @staticmethod
    def eq_zero(x):
        """The test x == 0 (elementwise for arrays); a ball backend decides it or raises."""
        return x == 0


class Float64Backend(Backend):
    """IEEE float64: numpy ufuncs on arrays (``scalar=False``) or ``math`` on floats."""

    precision = 53
    eps = 2.0 ** -52
    zero, one, two, half = 0.0, 1.0, 2.0, 0.5
    inf = math.inf
    pi = math.pi

    def __init__(self, scalar=False):
        self.scalar = scalar
        self.name = "float64-scalar" if scalar else "float64"
        if scalar:
            self.sqrt, self.sin, self.cos = math.sqrt, math.sin, math.cos
            self.atan2, self.isfinite, self.isnan = math.atan2, math.isfinite, math.isnan
        else:
            self.sqrt, self.sin, self.cos = np.sqrt, np.sin, np.cos
            self.atan2, self.isfinite, self.isnan = np.arctan2, np.isfinite, np.isnan
            self.minimum, self.maximum, self.where = np.minimum, np.maximum, np.where
            self.any, self.logical_or = np.any, np.logical_or

    # scalar versions (the array versions are the numpy functions bound in __init__)
    @staticmethod
    def where(cond, a, b):
        return a if cond else b

    @staticmethod
    def minimum(a, b):
        return a if a < b else b

    @staticmethod
    def maximum(a, b):
        return a if a > b else b

    @staticmethod
    def any(cond):
        return bool(cond)

    @staticmethod
    def logical_or(a, b):
        return bool(a or b)

    def max0(self, x):
        if self.scalar:
            return x if x > 0.0 else 0.0
        return np.maximum(x, 0.0)

    @staticmethod
    def convert(x):
        return float(x)

    @staticmethod
    def split(x, offset=0):
        """(hi, lo) floats with hi + lo = x - offset to about 106 bits (x: an mpf of >= 106
        bits; ``offset`` an exact small integer): hi = fl(x - offset), and lo is formed from x
        itself, lo = fl(x - (offset + hi)) with offset + hi exact, so it keeps full relative
        accuracy even when x - offset is tiny."""
        hi = float(x - offset)
        return hi, float(x - mpmath.fadd(offset, hi, exact=True))

    @staticmethod
    def dd_add(hi, lo, x):
        return (hi + x) + lo if lo else hi + x

    @staticmethod
    def dd_sub(hi, lo, x):
        return (hi - x) + lo if lo else hi - x

    def errstate(self):
        if self.scalar:
            return contextlib.nullcontext()
        return np.errstate(divide="ignore", invalid="ignore", over="ignore")


_mpf_lt = libmp.mpf_lt

#: the shared float64 backends (stateless)
FLOAT64 = Float64Backend()
FLOAT64_SCALAR = Float64Backend(scalar=True)


class ExactSumsBackend(Backend):
    """Methods shared by the backends whose numbers carry their own precision (mpmath, arb):
    a double-double sum is a plain sum there, and there are no floating-point flags."""

    @staticmethod
    def dd_add(hi, lo, x):
        return hi + x

    @staticmethod
    def dd_sub(hi, lo, x):
        return hi - x

    @staticmethod
    def errstate():
        return contextlib.nullcontext()


class MpBackend(ExactSumsBackend):
    """mpmath numbers of one private context ``ctx`` (``numeric.input.precision.working``).

    Branches are Python conditionals (one point at a time); ``sqrt`` works on the raw mpf
    value at the context precision (the kernels only take roots of numbers made >= 0 by
    ``max0``); ``lo`` parts are zero.
    """

    name = "mpmath"

    def __init__(self, ctx):
        self.ctx = ctx
        self.precision = prec = ctx.prec
        self.eps = ctx.eps
        self.zero, self.one = ctx.zero, ctx.one
        self.two, self.half = ctx.mpf(2), ctx.mpf(0.5)
        self.inf = ctx.inf
        self.pi = ctx.pi
        self.sin, self.cos, self.atan2 = ctx.sin, ctx.cos, ctx.atan2
        self.isfinite, self.isnan = ctx.isfinite, ctx.isnan
        mk, msqrt = ctx.make_mpf, libmp.mpf_sqrt

        def sqrt(x):
            return mk(msqrt(x._mpf_, prec, "n"))
        self.sqrt = sqrt

    def convert(self, x):
        return self.ctx.convert(x)

    @staticmethod
    def where(cond, a, b):
        return a if cond else b

    # comparisons on the raw values (the kernels' hot branches)
    @staticmethod
    def minimum(a, b):
        return a if _mpf_lt(a._mpf_, b._mpf_) else b

    @staticmethod
    def maximum(a, b):
        return b if _mpf_lt(a._mpf_, b._mpf_) else a

    @staticmethod
    def any(cond):
        return bool(cond)

    @staticmethod
    def logical_or(a, b):
        return bool(a or b)

    def max0(self, x):
        return self.zero if x._mpf_[0] else x  # sign bit set: x < 0 (or -inf)

    def split(self, x, offset=0):
        """(x - offset, 0) with the difference exact (more bits than the context carries
        where x is near offset: Uq - 1 for a slit with tiny Uq keeps all digits of Uq)."""
        if not offset:
            return x, self.zero
        return self.ctx.fsub(x, offset, exact=True), self.zero

_MP_BACKENDS = {}


def mp_backend(ctx):
    """The :class:`MpBackend` of ``ctx`` at its current precision (cached per context)."""
    hit = _MP_BACKENDS.get(id(ctx))
    if hit is not None and hit[0] is ctx and hit[1] == ctx.prec:
        return hit[2]
    bk = MpBackend(ctx)
    if len(_MP_BACKENDS) > 64:
        _MP_BACKENDS.clear()
    _MP_BACKENDS[id(ctx)] = (ctx, ctx.prec, bk)
    return bk
