r"""Ball-arithmetic backend of the slit and loop kernels: python-flint ``arb``.

:class:`ArbBackend` implements the interface of :mod:`numeric.slits.backend` with Arb balls
(a midpoint and a radius; every operation returns a ball that contains the exact result of
the operation applied to every point of its input balls).  So the one transcription of the
formulas in :mod:`numeric.slits.kernel`, evaluated by this backend on balls that contain the
exact inputs and coefficients, returns balls that contain the exact values: this is the
rigorous path of :mod:`numeric.slits.enclose`.

How the kernel's branches behave on balls:

* ``max0(x) = max(x, 0)``: ``arb.nonnegative_part`` (the ball of max(x', 0) over x' in x;
  continuous, no branch);
* ``minimum``/``maximum``: ``arb.min``/``arb.max`` (the ball of the min/max over the inputs);
* ``eq_zero(x)`` (the far-end test q = 0 of the slit derivatives): True for the exact ball 0,
  False for a ball that excludes 0, and :class:`UndecidableBranch` otherwise;
* ``where(cond, a, b)`` takes a decided condition (a Python bool); anything else raises
  :class:`UndecidableBranch`;
* the kernel's remaining Python comparisons (``e1 >= 0``: which of two algebraically equal
  forms of D' to use) are True for a ball only when certain; the other branch is then the
  general form, valid for every sign, so no comparison can select a wrong formula.

The caller (:mod:`numeric.slits.enclose`) catches :class:`UndecidableBranch`, raises the
precision and, when the branch stays undecidable, reports a ``ValueError``.

Precision: python-flint keeps one global working precision ``flint.ctx.prec`` (bits).  Every
use goes through :func:`arb_precision`, which sets it and restores the caller's value in a
``finally`` clause; the backend's constants (pi) belong to the precision at construction.
The global precision is shared by all threads of the process: certified evaluations are
not thread safe.
"""
from __future__ import annotations

import contextlib

from flint import arb, ctx

from numeric.slits.backend import ExactSumsBackend

__all__ = ["ArbBackend", "UndecidableBranch", "arb_precision", "arb_backend"]


class UndecidableBranch(ValueError):
    """A branch of the kernel cannot be decided for a ball at the current precision."""


@contextlib.contextmanager
def arb_precision(prec):
    """Context in which ``flint.ctx.prec = prec`` (bits); the caller's value is restored."""
    old = ctx.prec
    try:
        ctx.prec = int(prec)
        yield int(prec)
    finally:
        ctx.prec = old


_ZERO = arb(0)


class ArbBackend(ExactSumsBackend):
    """Arb balls at ``prec`` bits (use inside :func:`arb_precision`; the constants are made
    at ``prec`` whatever the current precision)."""

    name = "arb"

    def __init__(self, prec):
        self.precision = int(prec)
        with arb_precision(self.precision):
            self.eps = arb(2) ** (-self.precision)
            self.zero, self.one, self.two, self.half = arb(0), arb(1), arb(2), arb(1) / 2
            self.inf = arb.pos_inf()
            self.pi = arb.pi()
        # the hot operations as the C methods themselves (no Python frame per call)
        self.sqrt, self.sin, self.cos = arb.sqrt, arb.sin, arb.cos
        self.sinh, self.cosh = arb.sinh, arb.cosh
        self.isfinite, self.isnan = arb.is_finite, arb.is_nan
        self.minimum, self.maximum, self.max0 = arb.min, arb.max, arb.nonnegative_part

    @staticmethod
    def convert(x):
        """A number as a ball: ints and floats exactly; arb balls as given."""
        return x if isinstance(x, arb) else arb(x)

    #: the face of an mpmath context that :func:`numeric.slits.coefficients.mp_coefficients`
    #: uses (with ``one``, ``zero``, ``sqrt``, ``sin``, ``cos``, ``sinh``, ``cosh`` set in
    #: ``__init__``)
    mpf = staticmethod(arb)

    @staticmethod
    def atan2(y, x):
        return arb.atan2(y, x)

    @staticmethod
    def isfinite(x):
        return x.is_finite()

    @staticmethod
    def isnan(x):
        return x.is_nan()

    @staticmethod
    def where(cond, a, b):
        if cond is True or cond is False:
            return a if cond else b
        raise UndecidableBranch(f"branch condition {cond!r} is not decided")

    @staticmethod
    def eq_zero(x):
        if x.is_zero():
            return True
        if not x.contains(_ZERO):
            return False
        raise UndecidableBranch("cannot decide whether a ball that contains 0 is zero")

    @staticmethod
    def minimum(a, b):
        return a.min(b)

    @staticmethod
    def maximum(a, b):
        return a.max(b)

    @staticmethod
    def any(cond):
        return bool(cond)

    @staticmethod
    def logical_or(a, b):
        return bool(a or b)

    @staticmethod
    def max0(x):
        return x.nonnegative_part()

    def split(self, x, offset=0):
        return (x - offset if offset else x), self.zero



_BACKENDS = {}


def arb_backend(prec):
    """The cached :class:`ArbBackend` of ``prec`` bits (call inside :func:`arb_precision`)."""
    bk = _BACKENDS.get(prec)
    if bk is None:
        if len(_BACKENDS) > 64:
            _BACKENDS.clear()
        bk = _BACKENDS[prec] = ArbBackend(prec)
    return bk
