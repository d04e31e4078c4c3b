"""What the symbolic layer accepts as a number: the package's one input rule, for SymPy.

Every public function of :mod:`sqk_symbolic` converts each argument with :func:`as_exact`
before any SymPy function sees it (SymPy functions convert unknown arguments themselves, and
text would then be *evaluated*).  Accepted:

* SymPy expressions: numbers (``sympy.pi/7``, ``sqrt(2)``, ``Rational(1, 3)``, ``Float``) and,
  where the function is meant to be symbolic, expressions in Symbols the caller created
  (``sympy.Symbol("x")``); they are returned unchanged;
* Python ``int`` and NumPy integer scalars -> ``sympy.Integer`` (exact);
* :class:`fractions.Fraction` -> ``sympy.Rational`` (exact);
* Python ``float`` and NumPy floating scalars -> ``sympy.Float`` of 53 bits holding the exact
  binary value of the float (``0.1`` is 0.1000000000000000055...; not rounded to a
  decimal).  Results computed from Floats are Floats: inexact input stays marked inexact,
  and a closure such as a + b = c + d is then checked to a few ulps instead of exactly;
* mpmath ``mpf`` (any context) -> ``sympy.Float`` with the exact binary value and the
  precision of the mpf's context;
* text only through the safe grammar :func:`numeric.input.parse.parse_exact` (``"pi/7"``,
  ``"0.2"`` = 1/5 exactly): text is never evaluated as code.

Everything else -- None, bools, complex numbers (Python, NumPy, mpmath, SymPy), NaN,
infinities, lists and arrays, SymPy objects that are not expressions (booleans, relations,
matrices), arbitrary objects (whose ``_sympy_`` hooks are never called) -- raises
``ValueError`` naming the argument and its allowed range.

>>> as_exact("pi/7", "a", "(0, pi)")
pi/7
>>> as_exact(0.5, "x", "[-1, 1]")
0.500000000000000
>>> as_exact(None, "x", "[-1, 1]")
Traceback (most recent call last):
...
ValueError: x must be a finite real number in [-1, 1], got None
"""
from __future__ import annotations

import math
from fractions import Fraction

import mpmath
import numpy as np
import sympy as sp
from mpmath import libmp

from numeric.input.numbers import real_input_mp
from numeric.input.parse import parse_exact
from numeric.input.precision import check_dps, result

__all__ = ["as_exact", "as_expr", "check_term", "is_inexact", "mp_reals", "numeric_result",
           "SNAP_ULPS"]

#: closure a + b - c - d of float input within this many ulps of a + b counts as exact
#: (the rule of the numeric layer, numeric.slits.slit.SNAP_ULPS)
SNAP_ULPS = 8

_BAD_VALUES = (sp.nan, sp.zoo, sp.oo, -sp.oo)


def has_non_finite(expr):
    """True if the SymPy object contains NaN or an infinity (nan, zoo, oo, -oo)."""
    return expr.has(*_BAD_VALUES)


def _fail(name, allowed, shown, why=""):
    return ValueError(f"{name} must be a finite real number in {allowed}, got {shown}{why}")


def _shown(value):
    if value is None or isinstance(value, (bool, np.bool_)):
        return repr(value)
    if isinstance(value, str):
        return f"the text {value!r}"
    if isinstance(value, (complex, np.complexfloating)):
        return f"the complex number {complex(value)!r}"
    if hasattr(value, "_mpc_"):
        return f"the complex number {mpmath.nstr(value, 12)}"
    if hasattr(value, "_mpf_") and not isinstance(value, sp.Basic):
        return mpmath.nstr(value, 12)
    if isinstance(value, (float, np.floating)):
        return repr(float(value))
    if isinstance(value, sp.Basic):
        text = sp.sstr(value)
        return text if len(text) <= 80 else text[:60] + f" ... [{len(text)} chars]"
    text = repr(value)
    text = text if len(text) <= 60 else text[:50] + " ..."
    return f"{text} (a {type(value).__name__})"


def _from_mpf(value, name, allowed):
    raw = value._mpf_
    if raw in (libmp.finf, libmp.fninf, libmp.fnan):
        raise _fail(name, allowed, _shown(value))
    ctx = getattr(value, "context", None)
    prec = max(53, int(getattr(ctx, "prec", 53)), int(raw[3]))
    return sp.Float._new(raw, prec)


def _check_sympy(value, name, allowed, symbolic):
    if not isinstance(value, sp.Expr):
        raise _fail(name, allowed, _shown(value), f" (a SymPy {type(value).__name__}, not an expression)")
    if value.has(*_BAD_VALUES):
        raise _fail(name, allowed, _shown(value))
    if value.free_symbols:
        if not symbolic:
            raise ValueError(f"{name} must be a number in {allowed}, got the expression "
                             f"{_shown(value)} (symbols are not accepted here)")
        if value.is_extended_real is False:
            raise _fail(name, allowed, _shown(value), " (not real)")
        return value
    if value.is_extended_real is False:
        raise _fail(name, allowed, _shown(value), " (not real)")
    if value.is_extended_real is None:
        # undecided by the assumptions (e.g. sqrt(2 - sqrt(3))): decide numerically
        try:
            re, im = value.evalf(30).as_real_imag()
        except (TypeError, ValueError, ArithmeticError):
            raise _fail(name, allowed, _shown(value), " (cannot be evaluated)") from None
        if not (re.is_number and im.is_number) or im.has(*_BAD_VALUES) or re.has(*_BAD_VALUES):
            raise _fail(name, allowed, _shown(value))
        if im != 0 and abs(im) > sp.Float(10, 30) ** -25 * (1 + abs(re)):
            raise _fail(name, allowed, _shown(value), " (not real)")
    return value


def as_exact(value, name, allowed, *, symbolic=True):
    """``value`` as a SymPy expression per the input rule of the module docstring.

    ``name`` and ``allowed`` (the allowed range, as text) go into the ``ValueError`` message;
    ``symbolic=False`` rejects expressions that contain Symbols.  Range checks (> 0, <= 1, ...)
    are the caller's.
    """
    if value is None or isinstance(value, (bool, np.bool_)):
        raise _fail(name, allowed, _shown(value))
    if isinstance(value, sp.Basic):
        return _check_sympy(value, name, allowed, symbolic)
    if isinstance(value, str):
        try:
            return parse_exact(value)
        except ValueError as exc:
            raise _fail(name, allowed, _shown(value), f" ({exc})") from None
    if isinstance(value, (int, np.integer)):
        return sp.Integer(int(value))
    if isinstance(value, Fraction):
        return sp.Rational(value.numerator, value.denominator)
    if isinstance(value, (float, np.floating)):
        v = float(value)
        if not math.isfinite(v):
            raise _fail(name, allowed, _shown(value))
        return sp.Float(v)
    if hasattr(value, "_mpf_") and type(value).__module__.startswith("mpmath"):
        return _from_mpf(value, name, allowed)
    if isinstance(value, np.ndarray) and value.ndim == 0:
        return as_exact(value[()], name, allowed, symbolic=symbolic)
    raise _fail(name, allowed, _shown(value))


def as_expr(value, name="expr"):
    """A SymPy expression argument of the algebraic tools (:mod:`sqk_symbolic.algebra`,
    the reductions of :mod:`sqk_symbolic.ellipse_coords`): a SymPy expression is returned
    as it is (no assumption queries: these tools prove identities of any expression, complex
    ones included, as in the substitution sqrt(K) -> i sqrt(-K)) unless it contains NaN or an
    infinity; anything else goes through :func:`as_exact`."""
    if isinstance(value, sp.Expr):
        if has_non_finite(value):
            raise ValueError(f"{name} must be a SymPy expression without NaN or infinities "
                             f"(symbols and complex numbers allowed), got {_shown(value)}")
        return value
    return as_exact(value, name, "SymPy expressions (symbols allowed)", symbolic=True)


def check_term(value, name, allowed, extra_types=()):
    """``value`` unchanged if it is a real term of a formula template (templates that only
    add, multiply and divide, and are also used with mpmath or series values): a SymPy
    expression without NaN/infinities, a finite int/float/Fraction/NumPy real scalar, a
    finite mpmath mpf, or an instance of ``extra_types``; else ValueError."""
    if isinstance(value, extra_types) and extra_types:
        return value
    if isinstance(value, (bool, np.bool_)) or value is None:
        raise _fail(name, allowed, _shown(value))
    if isinstance(value, sp.Basic):
        return _check_sympy(value, name, allowed, True) if not isinstance(value, sp.Expr) \
            or value.has(*_BAD_VALUES) else value
    if isinstance(value, (int, Fraction, np.integer)):
        return value
    if isinstance(value, (float, np.floating)) and math.isfinite(float(value)):
        return value
    if hasattr(value, "_mpf_") and type(value).__module__.startswith("mpmath") \
            and value._mpf_ not in (libmp.finf, libmp.fninf, libmp.fnan):
        return value
    raise _fail(name, allowed, _shown(value))


def is_inexact(*values):
    """True when any of the SymPy values contains a Float (binary floating-point input)."""
    return any(isinstance(v, sp.Basic) and v.has(sp.Float) for v in values)


def mp_reals(ctx, triples):
    """``(name, value, allowed)`` triples converted to the mpmath context ``ctx`` for the
    numeric evaluations (:mod:`sqk_symbolic.ellipse_numeric`, :mod:`sqk_symbolic.planar`):
    :func:`numeric.input.numbers.real_input_mp`, with text first through the safe grammar.
    A value that is not a finite real number raises ValueError naming it -- never a NaN."""
    out = []
    for name, v, allowed in triples:
        if isinstance(v, str):
            v = as_exact(v, name, allowed, symbolic=False)
        out.append(real_input_mp(ctx, v, name, allowed))
    return out


def numeric_result(x, dps):
    """float (``dps`` None; element-wise for lists and tuples) or the mpf rounded once to
    ``dps`` digits (:func:`numeric.input.precision.result`)."""
    if dps is None:
        if isinstance(x, (list, tuple)):
            return type(x)(numeric_result(v, None) for v in x)
        return float(x)
    return result(x, check_dps(dps))
