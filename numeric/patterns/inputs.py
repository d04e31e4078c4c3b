"""Argument checks of the pattern layer, on top of the package's input rule
(:mod:`numeric.input.numbers`: numbers, NumPy scalars, Fraction, mpmath, SymPy, and text only
through the safe grammar of :mod:`numeric.input.parse`).

Every check raises the given ``ValueError`` subclass with a message that names the argument
and its allowed range.  Documented limits:

* ``M``, ``N``: integers from 2 to :data:`MAX_SIZE` (1000), at most :data:`MAX_PANELS`
  (250000) panels, checked before anything is allocated (a pattern at the panel limit, e.g.
  500 x 500, needs about 3.5 GB and 3 minutes, mostly the sparse LU factorisations);
* ``dps``: ``None`` (float64) or an integer from 1 to :data:`MAX_PATTERN_DPS` (1000): the
  mpmath polish of a pattern gains about 13 digits per step (1000 digits: about 3 s for a
  3 x 3 pattern), so the package-wide limit of 100000 digits would run for hours;
* ``side``: between :data:`MIN_SIDE` and :data:`MAX_SIDE` (1e-50 .. 1e50), where the
  products of the chart coordinates stay inside the float64 range.

Text is parsed by the grammar's float64 evaluation for float work; exact values (for
``dps``) are taken with :func:`numeric.input.numbers.exact_number` only when digits beyond
float64 are requested.
"""
from __future__ import annotations

import math
import numbers
from fractions import Fraction

import numpy as np

from numeric.input.numbers import exact_number, real_input_float, show_number
from numeric.input.parse import ExpressionError, parse_number
from numeric.input.precision import check_dps

__all__ = ["MAX_SIZE", "MAX_PANELS", "MAX_PATTERN_DPS", "MIN_SIDE", "MAX_SIDE", "size_arg",
           "real_arg", "exact_value", "ratio_grid", "exact_grid", "dps_arg", "int_option",
           "real_option", "progress_arg", "pattern_arg"]

MAX_SIZE = 1000
MAX_PANELS = 250_000
MAX_PATTERN_DPS = 1000
MIN_SIDE = 1e-50
MAX_SIDE = 1e50


def _shown(value):
    if isinstance(value, str):
        return f"the text {value[:60]!r}"
    if value is None or isinstance(value, (bool, np.bool_)):
        return repr(value)
    if isinstance(value, (numbers.Number, np.number)) or hasattr(value, "_mpf_"):
        return show_number(value)
    text = repr(value)
    return (text if len(text) <= 60 else text[:57] + "...") + f" (a {type(value).__name__})"


def real_arg(value, name, allowed, error=ValueError):
    """``value`` (one real number) as a Python float, or ``error`` naming ``name``."""
    if isinstance(value, (bytes, bytearray)):
        raise error(f"{name} must be a finite real number in {allowed} (text as str), got "
                    f"{_shown(value)}")
    if value is None or isinstance(value, (bool, np.bool_, str, numbers.Number, np.number)) \
            or hasattr(value, "_mpf_"):
        pass
    else:
        try:
            nd = np.ndim(value)
        except (TypeError, ValueError):
            nd = 1
        if nd != 0:
            raise error(f"{name} must be one finite real number in {allowed}, got "
                        f"{_shown(value)}")
    if isinstance(value, str):   # the grammar's float64 evaluation, as real_input_float
        try:
            out = parse_number(value)
        except ExpressionError as exc:
            raise error(f"{name} must be a finite real number in {allowed}, got "
                        f"{_shown(value)}: {exc}") from None
        value = out
    try:
        out = float(real_input_float(value, name, allowed))
    except ValueError as exc:
        raise error(str(exc)) from None
    except (TypeError, OverflowError, ArithmeticError):
        raise error(f"{name} must be a finite real number in {allowed}, got "
                    f"{_shown(value)}") from None
    if not math.isfinite(out):
        raise error(f"{name} must be a finite real number in {allowed}, got {_shown(value)}")
    return out


def exact_value(value, name, error=ValueError):
    """The number to carry into mpmath work (``dps``): text through the grammar's exact
    parse, NumPy scalars as Python numbers, every other accepted number as it is."""
    if isinstance(value, str):
        try:
            return exact_number(value, name)[0]
        except ValueError as exc:
            raise error(str(exc)) from None
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.floating):
        return Fraction(float(value)) if isinstance(value, np.float32) else float(value)
    return value


def size_arg(value, name, error=ValueError):
    """A grid size (``M`` or ``N``): an integer from 2 to :data:`MAX_SIZE`."""
    allowed = f"an integer from 2 to {MAX_SIZE}"
    if isinstance(value, (int, np.integer)) and not isinstance(value, (bool, np.bool_)):
        v = int(value)
    else:
        f = real_arg(value, name, f"[2, {MAX_SIZE}] (an integer)", error)
        if f != int(f):
            raise error(f"{name} must be {allowed}, got {_shown(value)}")
        v = int(f)
    if not 2 <= v <= MAX_SIZE:
        raise error(f"{name} must be {allowed} (2 is a strip), got {_shown(value)}")
    return v


def _grid_shape_error(name, shape, got, error):
    return error(f"{name} must be a scalar or an array of shape (M-1, N-1) = {shape}, "
                 f"got {got}")


def ratio_grid(k, M, N, name, error=ValueError):
    """A cut-ratio argument (scalar or ``(M-1, N-1)`` array-like, entries in (0, 1)) as a
    float array of shape ``(M-1, N-1)``."""
    shape = (M - 1, N - 1)
    allowed = "(0, 1)"
    try:
        nd = np.ndim(k)
    except (TypeError, ValueError):
        raise _grid_shape_error(name, shape, f"a ragged sequence {_shown(k)}", error) from None
    if nd == 0:
        arr = np.full(shape, real_arg(k, f"cut ratio {name}", allowed, error))
    else:
        if np.shape(k) != shape:
            raise _grid_shape_error(name, shape, f"shape {np.shape(k)}", error)
        arr = None
        obj = np.asarray(k, dtype=object).reshape(shape)
        if not any(isinstance(x, (str, bool, np.bool_)) or x is None for x in obj.flat):
            try:   # fast path: an array-like of plain numbers (text goes through the grammar)
                arr = real_input_float(k, f"cut ratios {name}", allowed)
            except (ValueError, TypeError, OverflowError):
                arr = None
        if arr is None:   # entry by entry: text through the grammar, a message per entry
            arr = np.array([[real_arg(obj[i, j], f"cut ratio {name}[{i}][{j}]", allowed, error)
                             for j in range(shape[1])] for i in range(shape[0])], dtype=float)
        arr = np.array(arr, dtype=float).reshape(shape)
    bad = ~((arr > 0) & (arr < 1))
    if np.any(bad):
        i, j = np.argwhere(bad)[0]
        raise error(f"cut ratios {name} must lie in (0, 1) (open interval), got "
                    f"{show_number(arr[i, j])} at [{i}][{j}]")
    return arr


def exact_grid(k, M, N, name, error=ValueError):
    """The entries of a (checked) cut-ratio argument as an object array of exact values."""
    shape = (M - 1, N - 1)
    out = np.empty(shape, dtype=object)
    if np.ndim(k) == 0:
        v = exact_value(k.item() if isinstance(k, np.ndarray) else k, name, error)
        for idx in np.ndindex(shape):
            out[idx] = v
        return out
    obj = np.asarray(k, dtype=object).reshape(shape)
    for i in range(shape[0]):
        for j in range(shape[1]):
            out[i, j] = exact_value(obj[i, j], f"{name}[{i}][{j}]", error)
    return out


def dps_arg(dps, error=ValueError):
    """``None`` (float64) or an integer number of digits from 1 to :data:`MAX_PATTERN_DPS`."""
    try:
        d = check_dps(dps)
    except ValueError as exc:
        raise error(str(exc)) from None
    if d is not None and d > MAX_PATTERN_DPS:
        raise error(f"dps must be None (float64) or an integer from 1 to {MAX_PATTERN_DPS} for "
                    f"patterns, got {d}")
    return d


def int_option(value, name, lo, hi, error=ValueError):
    """An integer option in ``[lo, hi]``."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise error(f"{name} must be an integer from {lo} to {hi}, got {_shown(value)}")
    if not lo <= int(value) <= hi:
        raise error(f"{name} must be an integer from {lo} to {hi}, got {_shown(value)}")
    return int(value)


def real_option(value, name, lo, hi, error=ValueError, open_lo=True):
    """A real option in ``(lo, hi]`` (``open_lo=False``: ``[lo, hi]``)."""
    left = "(" if open_lo else "["
    allowed = f"{left}{lo:g}, {hi:g}]"
    v = real_arg(value, name, allowed, error)
    if not ((v > lo if open_lo else v >= lo) and v <= hi):
        raise error(f"{name} must be a real number in {allowed}, got {_shown(value)}")
    return v


def progress_arg(value, name="progress", error=ValueError):
    """``True`` (a progress bar on stderr), ``False`` or ``None`` (silent)."""
    if value is None:
        return False
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    raise error(f"{name} must be True, False or None, got {_shown(value)}")


def pattern_arg(tess, name="tess", error=ValueError):
    """A solved pattern (an object built by ``Tessellation.square``), else ``error``."""
    if not all(hasattr(tess, a) for a in ("layout", "M", "N", "G", "K", "side", "slit_sides")):
        raise error(f"{name} must be a pattern built by Tessellation.square(...), got "
                    f"{_shown(tess)}")
    return tess
