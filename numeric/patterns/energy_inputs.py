"""Argument checks of the energy-path entry points (:func:`numeric.patterns.energy.energy_path`,
:func:`numeric.patterns.energy.hessian_spectrum`).

Numbers follow the package's input rule (:mod:`numeric.input.numbers`): Python and NumPy
integers and floats, Fractions, mpmath and SymPy numbers, and text only through the safe
grammar of :mod:`numeric.input.parse`.  Every bad argument raises ``ValueError`` naming the
argument and the allowed range.
"""
from __future__ import annotations

import itertools
import math
from fractions import Fraction

import numpy as np

from numeric.input.numbers import exact_number, real_input_float, show_number
from numeric.input.precision import check_dps, to_ctx, working

__all__ = ["MODELS", "MAX_STATES", "cos_values", "cos_value", "check_model", "dps_arg",
           "polish_indices", "flag", "count", "number_as_float", "check_tessellation_like",
           "check_state"]

#: the energy models of :func:`numeric.patterns.energy.energy_path`
MODELS = ("multispring", "single-spring")
#: most states one path may request (a bound on the work of one call)
MAX_STATES = 100_000

_COS_RANGE = "[-1, 1]"


def _one_cos(value, name):
    """``(float, exact)`` of one cos(omega) in [-1, 1]; ``exact`` is the float itself for
    binary floating-point input, else a Fraction or SymPy number with all its digits."""
    if isinstance(value, (float, np.floating)):
        v = float(value)
        if not (math.isfinite(v) and -1.0 <= v <= 1.0):
            raise ValueError(f"{name} must be a finite number in {_COS_RANGE}, "
                             f"got {show_number(value)}")
        return v, v
    try:
        ex, inexact = exact_number(value, name)
    except ValueError as exc:
        if name in str(exc):
            raise
        raise ValueError(f"{name} must be a finite number in {_COS_RANGE}: {exc}") from None
    if isinstance(ex, Fraction):
        if not (-1 <= ex <= 1):
            raise ValueError(f"{name} must be a finite number in {_COS_RANGE}, "
                             f"got {show_number(value) if not isinstance(value, str) else value}")
        return float(ex), (float(ex) if inexact else ex)
    # a SymPy number (pi/7, sqrt(2)/2, text through the grammar): decide the range in mpmath
    with working(30) as ctx:
        try:
            v = to_ctx(ctx, ex)
        except (TypeError, ValueError, ArithmeticError):
            raise ValueError(f"{name} must be a finite real number in {_COS_RANGE}, "
                             f"got {value!r}") from None
        if not (hasattr(v, "_mpf_") and ctx.isfinite(v)):
            raise ValueError(f"{name} must be a finite real number in {_COS_RANGE}, got {value!r}")
        if not (-1 <= v <= 1):
            raise ValueError(f"{name} must be a finite number in {_COS_RANGE}, got {value!r} "
                             f"= {ctx.nstr(v, 12)}")
        return float(v), ex


def cos_value(value, name="cos_omega"):
    """One cos(omega) in [-1, 1] as ``(float, exact)`` (see :func:`cos_values`)."""
    if isinstance(value, (list, tuple, set, dict, np.ndarray)) or value is None:
        raise ValueError(f"{name} must be one number in {_COS_RANGE}, got {value!r}")
    return _one_cos(value, name)


def cos_values(cos_omegas, name="cos_omegas"):
    """The requested states: ``(floats, exacts)``, non-decreasing values in [-1, 1].

    ``cos_omegas`` is an int ``n`` (``1 <= n < MAX_STATES``: ``n + 1`` equally spaced values
    from -1 to 1), a sequence of numbers (at most ``MAX_STATES``), or text: a comma-separated
    list in the safe grammar (``"-1, -1/2, cos(pi/3)"``).  ``exacts`` keeps exact input
    (Fractions, SymPy numbers, text) for the mpmath polish.
    """
    if isinstance(cos_omegas, (int, np.integer)) and not isinstance(cos_omegas, (bool, np.bool_)):
        n = int(cos_omegas)
        if not 1 <= n < MAX_STATES:
            raise ValueError(f"{name} as a number of steps must be in [1, {MAX_STATES - 1}], "
                             f"got {n}")
        vals = list(np.linspace(-1.0, 1.0, n + 1))
        return vals, vals
    if isinstance(cos_omegas, bytes):
        raise ValueError(f"{name} must be numbers in {_COS_RANGE} or text, got bytes")
    if isinstance(cos_omegas, str):
        items = [p for p in cos_omegas.split(",") if p.strip()]
    elif cos_omegas is None or isinstance(cos_omegas, (bool, np.bool_, dict)):
        raise ValueError(f"{name} must be an int number of steps or a sequence of numbers "
                         f"in {_COS_RANGE}, got {cos_omegas!r}")
    else:
        if isinstance(cos_omegas, np.ndarray) and cos_omegas.ndim != 1:
            raise ValueError(f"{name} must be one-dimensional, got an array of shape "
                             f"{cos_omegas.shape}")
        try:
            items = list(itertools.islice(iter(cos_omegas), MAX_STATES + 1))
        except TypeError:
            raise ValueError(f"{name} must be an int number of steps or a sequence of numbers "
                             f"in {_COS_RANGE}, got {cos_omegas!r}") from None
    if not items:
        raise ValueError(f"{name} is empty: give at least one cos(omega) in {_COS_RANGE}")
    if len(items) > MAX_STATES:
        raise ValueError(f"{name} may list at most {MAX_STATES} states")
    pairs = [_one_cos(v, f"{name}[{i}]") for i, v in enumerate(items)]
    vals = [p[0] for p in pairs]
    if any(b < a for a, b in zip(vals, vals[1:])):
        raise ValueError(f"{name} must be non-decreasing (the path starts at cos(omega) = -1)")
    return vals, [p[1] for p in pairs]


def check_model(model):
    """``model`` must be one of :data:`MODELS`."""
    if not (isinstance(model, str) and model in MODELS):
        raise ValueError(f"model must be one of {', '.join(map(repr, MODELS))}, got {model!r}")
    return model


def dps_arg(dps):
    """``dps``: None (float64) or an integer (Python or NumPy) in [1, 100000]."""
    if isinstance(dps, np.integer):
        dps = int(dps)
    return check_dps(dps)


def count(value, name, lo, hi=None):
    """An integer (Python or NumPy, not bool) in ``[lo, hi]`` (``hi=None``: no upper bound)."""
    rng = f"[{lo}, inf)" if hi is None else f"[{lo}, {hi}]"
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise ValueError(f"{name} must be an integer in {rng}, got {value!r}")
    v = int(value)
    if v < lo or (hi is not None and v > hi):
        raise ValueError(f"{name} must be an integer in {rng}, got {v}")
    return v


def flag(value, name):
    """A bool (Python or NumPy)."""
    if not isinstance(value, (bool, np.bool_)):
        raise ValueError(f"{name} must be True or False, got {value!r}")
    return bool(value)


def polish_indices(polish, n):
    """``polish``: None (all states) or indices into the ``n`` requested states."""
    if polish is None:
        return None
    if isinstance(polish, (int, np.integer)) and not isinstance(polish, (bool, np.bool_)):
        polish = [polish]
    if isinstance(polish, (str, bytes, dict)) or not hasattr(polish, "__iter__"):
        raise ValueError(f"polish must list indices into cos_omegas (0 .. {n - 1}), "
                         f"got {polish!r}")
    items = list(itertools.islice(iter(polish), 10 * MAX_STATES + 1))
    if len(items) > 10 * MAX_STATES or not all(
            isinstance(i, (int, np.integer)) and not isinstance(i, (bool, np.bool_))
            and 0 <= i < n for i in items):
        shown = items[:20]
        raise ValueError(f"polish must list indices into cos_omegas (0 .. {n - 1}), "
                         f"got {shown!r}")
    return {int(i) for i in items}


def number_as_float(value, name, allowed="(-inf, inf)"):
    """A real number by the input rule as a float (for the tessellation's K and side)."""
    ex, _ = exact_number(value, name)
    try:
        v = float(ex)
    except (TypeError, ValueError, OverflowError):
        raise ValueError(f"{name} must be a finite real number in {allowed}, got {value!r}") \
            from None
    if not math.isfinite(v):
        raise ValueError(f"{name} must be a finite real number in {allowed}, got {value!r}")
    return v


def check_tessellation_like(tess):
    """``tess`` must follow the Tessellation data contract (numeric.patterns.pattern):
    callables ``corners, hinges, omega_triple`` and attributes ``K, M, N, side, panel_ids``."""
    ok = all(callable(getattr(tess, a, None)) for a in ("corners", "hinges", "omega_triple")) \
        and all(hasattr(tess, a) for a in ("K", "M", "N", "side", "panel_ids"))
    if not ok:
        raise ValueError(f"tess must be a Tessellation (numeric.patterns.pattern) or a "
                         f"SpringModel, got {type(tess).__name__}")


def check_state(state, V):
    """``state = (Y, lam)``: vertices (V, 3) and a multiplier, finite floats."""
    try:
        Y, lam = state
    except (TypeError, ValueError):
        raise ValueError("state must be None or a pair (Y, lam): vertices (V, 3) and the "
                         "multiplier") from None
    if np.iscomplexobj(Y) or np.iscomplexobj(lam):
        raise ValueError("state = (Y, lam) must be real: vertices (V, 3) and the multiplier")
    Y = real_input_float(Y, "state[0] (vertices Y)", f"arrays of shape ({V}, 3)")
    if Y.shape != (V, 3):
        raise ValueError(f"state[0] (vertices Y) must have shape ({V}, 3), got {Y.shape}")
    lam = real_input_float(lam, "state[1] (multiplier lam)", "(-inf, inf)")
    if np.ndim(lam) != 0:
        raise ValueError("state[1] (multiplier lam) must be one real number")
    return Y, float(lam)
