"""``sqk check``, source (i): the SymPy closed forms of :mod:`sqk_symbolic`, evaluated in mpmath.

The closed forms (sp-cos-1 and its derivatives eq:supp-sp-dg, eq:supp-sp-ddg from
:mod:`sqk_symbolic.loop`; the loop function eq:supp-sp-gi/eq:sp-comp; the Moebius forms
eq:sp-gei-para, eq:sp-para-loop of :mod:`sqk_symbolic.mobius`; the t^f form eq:supp-sp-ddgp of
:mod:`sqk_symbolic.ellipse`) are compiled once by :func:`numeric.tools.check_expr.compile_expr`
and evaluated in a private mpmath context with guard digits for the cancellation they incur at
small scaled lengths ``a sqrt(K)``, in narrow domains and near the compact state.  At the
compact state itself (``x = 1`` for a slit) the printed forms are 0/0; there :func:`sym_exact`
returns the exact limit of :mod:`sqk_symbolic.loop` at exact rational input by SymPy
``evalf``.  The modules are imported when first used (``importlib``), so a missing one is a
"not available" row, and a test can substitute a module.
"""
from __future__ import annotations

import functools
import importlib
import math

import mpmath
import sympy as sp

from numeric.input.precision import result, to_ctx, working
from numeric.tools import samples
from numeric.tools.check_expr import compile_expr

__all__ = ["real_part", "sym_slit", "sym_mobius", "sym_loop", "sym_mobius_map", "sym_ellipse",
           "sym_exact", "sym_value", "chain_sym", "slit_width", "loop_width"]


def real_part(ctx, v, tol_digits):
    """Drop a rounding-level imaginary part (acos of 1 + 1e-60 at a compact state)."""
    if hasattr(v, "imag") and v.imag != 0:
        if abs(v.imag) > ctx.mpf(10) ** (-tol_digits) * max(1, abs(v.real)):
            raise ValueError(f"closed form is complex here: {v}")
        return v.real
    return v


@functools.lru_cache(maxsize=None)
def sym_slit(name):
    """Compiled ``sqk_symbolic.loop.<name>(a, b, c, d, K, x)``."""
    mod = importlib.import_module("sqk_symbolic.loop")
    a, b, c, d, K = sp.symbols("a b c d K", positive=True)
    x = sp.Symbol("x", real=True)
    expr = getattr(mod, name)(a, b, c, d, K, x)
    return compile_expr(expr, (a, b, c, d, K, x))


@functools.lru_cache(maxsize=None)
def sym_mobius():
    """Compiled ``sqk_symbolic.mobius.mobius_loop`` of four Moebius slits (eq:sp-para-loop),
    arguments ``(a1..a4, b1..b4, K, x)``."""
    mod = importlib.import_module("sqk_symbolic.mobius")
    ab = sp.symbols("a1:5", positive=True), sp.symbols("b1:5", positive=True)
    K = sp.Symbol("K", positive=True)
    x = sp.Symbol("x", real=True)
    pairs = list(zip(*ab))
    expr = mod.mobius_loop(pairs, K, x)
    return compile_expr(expr, (*ab[0], *ab[1], K, x))


@functools.lru_cache(maxsize=None)
def sym_loop():
    """Compiled ``sqk_symbolic.loop.loop_function`` of four slits (eq:supp-sp-gi/eq:sp-comp),
    arguments ``(a1, b1, c1, d1, ..., a4, b4, c4, d4, K, x)``."""
    mod = importlib.import_module("sqk_symbolic.loop")
    syms = [sp.symbols(f"a{i} b{i} c{i} d{i}", positive=True) for i in range(1, 5)]
    K = sp.Symbol("K", positive=True)
    x = sp.Symbol("x", real=True)
    expr = mod.loop_function([tuple(s) for s in syms], K, x)
    flat = [v for s in syms for v in s]
    return compile_expr(expr, (*flat, K, x))


def sym_ellipse(slit, x, dps):
    """gbar'' by the t^f form (eq:supp-sp-ddgp) of sqk_symbolic.ellipse: the slit is put on
    its ellipse (f, l, theta1, theta2) and eq:supp-sp-ddgp evaluated there."""
    mod = importlib.import_module("sqk_symbolic.ellipse")
    f, l, t1, t2 = mod.ellipse_from_slit(*slit[:5], x, dps=dps + 20)
    return mod.gbar_second_tf(f, l, t1, t2, slit[4], dps=dps + 10)


@functools.lru_cache(maxsize=1024)
def sym_exact(name, slit_args, x, dps):
    """``sqk_symbolic.loop.<name>`` at exact rational input (the binary floats), by SymPy
    ``evalf``; used at the compact state, where the module returns its exact limit."""
    mod = importlib.import_module("sqk_symbolic.loop")
    args = [sp.Rational(v) for v in slit_args]
    expr = getattr(mod, name)(*args, sp.Rational(x))
    val = sp.N(expr, dps + 10, maxn=10 * (dps + 100))
    if not val.is_real:
        return None
    return mpmath.mp.make_mpf(sp.Float(val, dps + 10)._mpf_)  # no rounding to mp.prec


def _sym_digits(dps, K, sides, x, compact_end, width):
    """Working digits for a closed form: cancellation at tiny scaled lengths, in a narrow
    domain (``width`` = length of the feasible x-interval) and near the compact end (where
    sines vanish like sqrt(1 - |x|))."""
    w = dps + 25
    if K:
        small = min(sides) * math.sqrt(K)
        if small < 1e-2:
            w += int(-2 * math.log10(small)) + 5
    if width < 1e-2:
        w += int(-2 * math.log10(width)) + 5
    gap = abs(compact_end - x)
    if gap == 0:
        w += 2 * (dps + 12) + 10
    elif gap < 1e-3:
        w += int(-math.log10(gap)) + 5
    return w


def sym_value(fn, dps, values, x, K, sides, compact_end, width=1.0):
    """Evaluate a compiled closed form; at the compact end, at ``width * 10**-(dps+12)``
    inside (the forms are analytic there, so this is the 0/0 limit to dps + 12 digits)."""
    w = _sym_digits(dps, K, sides, float(x), compact_end, float(width))
    with working(w) as ctx:
        vals = [to_ctx(ctx, v) for v in values]
        xv = to_ctx(ctx, x)
        if xv == compact_end:
            step = to_ctx(ctx, width) * ctx.mpf(10) ** (-(dps + 12))
            xv = xv - step if compact_end > 0 else xv + step
        v = real_part(ctx, fn(ctx, *vals, xv), w - 10)
        return result(v, dps + 10)


@functools.lru_cache(maxsize=4096)
def slit_width(slit):
    """Length ``1 - x_lo`` of a slit's feasible cos(alpha) (numeric.tools.samples.x_range)."""
    lo, hi = samples.x_range(slit)
    return hi - lo


def loop_width(slits):
    """Length ``c_r + 1`` of a loop's feasible domain [-1, c_r] (main text after eq:sp-comp)."""
    return samples.loop_cr(slits) + 1  # cached there


def chain_sym(slits, x, n, dps):
    """g, g' or g'' of the loop from the symbolic gbar, gbar', gbar'' by the chain rule with
    g_i(y) = gbar_i(-y), g_i' = -gbar_i'(-y) (eq:supp-sp-dgi), g_i'' = gbar_i''(-y)
    (eq:supp-sp-ddgi); at the compact end x = -1 evaluated 10**-(dps+12) inside."""
    if x == -1 and n == 1:
        # compact state: every y_i = -1, so g'(-1) = prod(-gbar_i'(1)), exact limits
        out = mpmath.mpf(1)
        for s in slits:
            v = sym_exact("gbar_prime", s.args, 1, dps)
            with working(dps + 10) as ctx:
                out = result(-to_ctx(ctx, out) * to_ctx(ctx, v), dps + 10)
        return out
    f0, f1, f2 = sym_slit("gbar"), sym_slit("gbar_prime"), sym_slit("gbar_second")
    sides = [v for s in slits for v in s.sides]
    K = slits[0].K
    width = loop_width(slits)
    w = _sym_digits(dps, K, sides, float(x), -1, float(width)) + 10
    with working(w) as ctx:
        y = to_ctx(ctx, x)
        if y == -1:
            y = y + to_ctx(ctx, width) * ctx.mpf(10) ** (-(dps + 12))
        d1, d2 = ctx.one, ctx.zero
        for s in reversed(slits):
            args = [to_ctx(ctx, v) for v in s.args]
            u = -y
            g = real_part(ctx, f0(ctx, *args, u), w - 10)
            if n:
                gp = -real_part(ctx, f1(ctx, *args, u), w - 10)
                gpp = real_part(ctx, f2(ctx, *args, u), w - 10) if n > 1 else 0
                d1, d2 = gp * d1, gpp * d1 * d1 + gp * d2
            y = g
        return result([y, d1, d2][n], dps + 10)


@functools.lru_cache(maxsize=None)
def sym_mobius_map():
    """Compiled ``sqk_symbolic.mobius.mobius_map(a, b, K, x)`` (eq:sp-gei-para)."""
    mod = importlib.import_module("sqk_symbolic.mobius")
    a, b, K = sp.symbols("a b K", positive=True)
    x = sp.Symbol("x", real=True)
    return compile_expr(mod.mobius_map(a, b, K, x), (a, b, K, x))
