"""The one input rule of the package: what a public function accepts as a number.

Every public function (numeric and symbolic) takes its real arguments through this module:

* Python ``int``/``float``, NumPy integer and floating scalars (and arrays, for the float64
  evaluations), :class:`fractions.Fraction`, mpmath ``mpf`` of any context, SymPy numbers
  (``sympy.pi/7``, ``sqrt(2)``, Rationals);
* text only through the safe grammar of :mod:`numeric.input.parse` (``"pi/7"``, ``"0.2"``),
  never through ``eval`` or ``sympify``;
* anything else (None, bools, complex numbers, NaN, +-inf, other objects) raises a
  ``ValueError`` that names the argument and the allowed range.
"""
from __future__ import annotations

import math
from fractions import Fraction

import mpmath
import numpy as np
from mpmath import libmp

from numeric.input.precision import to_ctx

__all__ = ["exact_number", "eval_exact", "show_number", "real_input_float", "real_input_mp"]

def exact_number(value, name="value"):
    """Exact representation of a user number: ``(exact, inexact)``.

    ``exact`` is a :class:`fractions.Fraction` (ints, floats, mpmath numbers, Fractions,
    decimal strings) or a SymPy expression (pi/7, sqrt(2), strings such as ``"pi/7"``);
    ``inexact`` is True for binary floating-point input (float, numpy float, mpf).
    """
    if value is None or isinstance(value, (bool, np.bool_)):
        raise ValueError(f"{name} must be a real number, got {value!r}")
    if isinstance(value, Fraction):
        return value, False
    if isinstance(value, int) or (isinstance(value, np.integer)):
        return Fraction(int(value)), False
    if isinstance(value, (float, np.floating)):
        v = float(value)
        if not math.isfinite(v):
            raise ValueError(f"{name} must be finite, got {value!r}")
        return Fraction(v), True
    if hasattr(value, "_mpf_") and not hasattr(value, "is_Float"):
        return _raw_fraction(value._mpf_, name, value), True
    if isinstance(value, str):
        from numeric.input.parse import ExpressionError, parse_exact

        try:
            return exact_number(parse_exact(value), name)
        except ExpressionError as exc:
            raise ValueError(f"{name} must be a real number: {exc}") from None
    try:
        import sympy as sp
    except ImportError:  # pragma: no cover
        sp = None
    if sp is not None and isinstance(value, sp.Basic):
        if not (value.is_real and value.is_finite):
            if value.is_real is False or value.is_finite is False:
                raise ValueError(f"{name} must be a finite real number, got {value!r}")
            # undecidable symbolically: decide numerically
            val = value.evalf(30)
            if not val.is_real:
                raise ValueError(f"{name} must be a finite real number, got {value!r}")
        if value.is_Rational:
            return Fraction(int(value.p), int(value.q)), False
        if value.is_Float:
            return _raw_fraction(value._mpf_, name, value), True
        if value.free_symbols:
            raise ValueError(f"{name} must be a number, got the expression {value!r}")
        return value, False
    raise ValueError(f"{name} must be a real number (int, float, str, mpmath or SymPy), "
                     f"got {type(value).__name__}")


def _raw_fraction(raw, name, value):
    """Exact rational value of a raw mpmath tuple (sign, man, exp, bc)."""
    if raw in (libmp.finf, libmp.fninf, libmp.fnan):
        raise ValueError(f"{name} must be finite, got {value!r}")
    sign, man, exp, _bc = raw
    man = -int(man) if sign else int(man)
    return Fraction(man * 2 ** exp) if exp >= 0 else Fraction(man, 2 ** (-exp))


def eval_exact(ctx, value):
    """Evaluate an exact number (Fraction or SymPy) in the mpmath context ``ctx``."""
    if isinstance(value, Fraction):
        if value.denominator == 1:
            return ctx.mpf(value.numerator)
        return ctx.mpf(value.numerator) / value.denominator
    return to_ctx(ctx, value)


def show_number(v) -> str:
    """A number as a user reads it in an error message (no ``np.float64(...)`` reprs)."""
    if hasattr(v, "_mpf_"):
        return mpmath.nstr(v, 12)
    if isinstance(v, (float, np.floating)):
        return repr(float(v))
    if isinstance(v, (int, np.integer)) and not isinstance(v, bool):
        text = str(int(v))
        return text if len(text) <= 30 else f"an integer of {len(text)} digits"
    text = repr(v)
    return text if len(text) <= 80 else text[:77] + "..."


def _not_real(name, value, allowed):
    if value is None or isinstance(value, (bool, np.bool_)):
        shown = repr(value)
    elif isinstance(value, str):
        shown = f"the text {value!r}"
    elif hasattr(value, "_mpf_") or isinstance(value, (int, float, np.number)) \
            and not isinstance(value, (complex, np.complexfloating)):
        shown = show_number(value)
    else:
        shown = f"{value!r} (a {type(value).__name__})"
    return ValueError(f"{name} must be a finite real number in {allowed}, got {shown}")


def _parsed(text, name, allowed, mode):
    """Text through the safe grammar: a float (mode None) or an exact number ("exact")."""
    from numeric.input.parse import ExpressionError, parse_exact, parse_number

    try:
        if mode is None:
            return parse_number(text)
        value = parse_exact(text)
    except ExpressionError as exc:
        raise ValueError(f"{name} must be a finite real number in {allowed}: {exc}") from None
    return Fraction(int(value.p), int(value.q)) if value.is_Rational else value


def _texts_parsed(seq, name, allowed):
    """A nested list with its text entries through the grammar (numpy would parse them itself)."""
    out = []
    for v in seq:
        if isinstance(v, str):
            out.append(_parsed(v, name, allowed, None))
        elif isinstance(v, (bytes, bytearray)):
            raise _not_real(name, v, allowed)
        elif isinstance(v, (list, tuple)):
            out.append(_texts_parsed(v, name, allowed))
        else:
            out.append(v)
    return out


def real_input_float(x, name, allowed):
    """``x`` as a float64 numpy array, or ValueError naming ``name`` and the ``allowed`` range.

    Accepts numbers, NumPy scalars and arrays, mpmath and SymPy numbers, and text through the
    safe grammar (``"pi/10"``).  Rejects None, bools, text that is not a number, complex
    numbers, numbers beyond the float64 range and NaN/inf (never a silent NaN).
    """
    if type(x) is float:  # fast path of the scalar float evaluations
        if math.isfinite(x):
            return np.float64(x)
        raise ValueError(f"{name} must be a finite real number in {allowed}, got {x!r}")
    if x is None or isinstance(x, (bool, np.bool_, complex)):
        raise _not_real(name, x, allowed)
    if isinstance(x, str):
        x = _parsed(x, name, allowed, None)
    elif isinstance(x, (bytes, bytearray)):
        raise _not_real(name, x, allowed)
    elif isinstance(x, (list, tuple)):
        x = _texts_parsed(x, name, allowed)
    if np.iscomplexobj(x):
        raise _not_real(name, x, allowed)
    try:
        xa = np.asarray(x, dtype=float)
    except (TypeError, ValueError, OverflowError):
        raise _not_real(name, x, allowed) from None
    if xa.dtype == object or xa.size == 0 and np.ndim(x) > 0 and not isinstance(x, np.ndarray):
        raise _not_real(name, x, allowed)
    if not np.all(np.isfinite(xa)):
        bad = xa[~np.isfinite(xa)].ravel()[0]
        raise ValueError(f"{name} must be a finite real number in {allowed}, "
                         f"got {show_number(bad)}")
    return xa


def real_input_mp(ctx, x, name, allowed):
    """``x`` converted to the mpmath context ``ctx`` (exact input keeps all its digits), or
    ValueError naming ``name`` and the ``allowed`` range (None, bools, text that is not a
    number, complex numbers, NaN/inf)."""
    if isinstance(x, Fraction):
        return eval_exact(ctx, x)
    if x is None or isinstance(x, (bool, np.bool_, complex)) or hasattr(x, "_mpc_"):
        raise _not_real(name, x, allowed)
    if isinstance(x, str):
        x = _parsed(x, name, allowed, "exact")
        if isinstance(x, Fraction):
            return eval_exact(ctx, x)
    if isinstance(x, np.integer):
        x = int(x)
    elif isinstance(x, np.floating):
        x = float(x)
    try:
        xv = to_ctx(ctx, x)
    except (TypeError, ValueError, OverflowError):
        raise _not_real(name, x, allowed) from None
    if not hasattr(xv, "_mpf_") or not ctx.isfinite(xv):
        raise _not_real(name, x, allowed)
    return xv
