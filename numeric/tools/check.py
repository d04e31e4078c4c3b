"""``sqk check``: every closed form, computed three independent ways, at ``--dps`` digits.

For each formula of the paper the command evaluates, at ``--samples`` random slits or loops
(corners included: K = 0 and K -> 0, K near its bound (a+b) sqrt(K) -> pi, thin and
nearly compact voids, nearly coincident foci, very short and long sides, kites, Moebius
slits; see :mod:`numeric.tools.samples`),

(i)   ``sym``: the SymPy closed form of :mod:`sqk_symbolic` compiled to mpmath and evaluated
      in a private context with generous guard digits (plus the cancellation it incurs at
      small scaled lengths and near the compact state);
(ii)  ``ref``: the independent reference :mod:`numeric.slits.reference` (3D vectors on the
      sphere, angles measured), with derivatives by ``mpmath.diff`` at high precision
      (one-sided at the compact end of the domain);
(iii) ``num``: the numeric layer (:class:`numeric.slit.Slit`, :class:`numeric.loop.Loop`,
      :func:`numeric.mobius.mobius_loop`) at ``dps`` digits.

It prints, per formula label, the number of samples, the worst relative error of each pair
and the digits agreeing (``-log10`` of the worst error; quantities that are cosines are
compared with the scale ``max(|value|, 1)``), and exits non-zero when any row agrees to fewer
than ``dps - 5`` digits (``--min-digits``).  Formulas whose module is not present print a
"not available" row.

Closed-form limits at the compact states (``x = 1`` for one slit, ``x = -1`` for a loop)
are 0/0 in the printed formulas; there ``sym`` is the exact limit returned by
:mod:`sqk_symbolic.loop` for exact input (the binary floats as rationals), evaluated by SymPy
``evalf``; the loop slope uses ``g'(-1) = prod(-gbar_i'(1))``.

A second group of rows evaluates the paper's *printed* formulas in the angles (the
transcription ``sqk_symbolic.slit.PRINTED``: eq:supp-sp-dAlpha-dGamma, eq:supp-sp-dBeta-dDelta,
eq:supp-sp-dBeta-dAlpha, eq:supp-sp-dg, eq:sp-dfi, eq:kgbar with eq:supp-sp-ddg,
eq:supp-sp-id with eq:supp-tanSalpha2, eq:supp-sp-id-2 with eq:supp-sp-dS_alpha/-gamma) at the
angles *measured* on the reference void, against ``mpmath.diff`` of the measured angles.

At K = 0 the spherical closed forms (scaled lengths) are 0/0: those samples are counted in
the ``skip`` column (the numeric layer and the reference are still compared there).

Usage: ``sqk check [--dps N] [--samples M] [--seed S] [--json FILE] [--min-digits D]``.
"""
from __future__ import annotations

import argparse
import functools
import importlib
import json
import math
import sys
import time
from dataclasses import dataclass, field

import mpmath

from numeric.input.precision import check_dps, result, to_ctx, working
from numeric.slits import reference as _ref

__all__ = ["main", "run_checks", "Row", "compile_expr", "FORMULAS"]


# ----------------------------------------------------------------------------------------
# Samples (numeric.tools.samples: the same corner coverage as the hypothesis tests)
# ----------------------------------------------------------------------------------------

def _strategies():
    """The seeded sample generators of :mod:`numeric.tools.samples` (no hypothesis needed)."""
    return importlib.import_module("numeric.tools.samples")


# ----------------------------------------------------------------------------------------
# (i) symbolic closed forms compiled to a private mpmath context
# ----------------------------------------------------------------------------------------

def compile_expr(expr, args):
    """Compile a SymPy expression to ``f(ctx, *values)`` evaluated with the functions of
    ``ctx`` (a private ``mpmath.MPContext``): common subexpressions are shared and the
    printed code never touches the global ``mpmath.mp``.
    """
    import sympy as sp
    from sympy.printing.pycode import MpmathPrinter

    printer = MpmathPrinter({"fully_qualified_modules": True, "inline": True})
    names = [f"_v{i}" for i in range(len(args))]
    expr = expr.xreplace({s: sp.Symbol(n) for s, n in zip(args, names)})
    repl, reduced = sp.cse(expr, symbols=sp.numbered_symbols("_t"), optimizations=None)
    body = [f"    {s} = {printer.doprint(e)}" for s, e in repl]
    body.append(f"    return {printer.doprint(reduced[0])}")
    src = f"def _compiled(mpmath, {', '.join(names)}):\n" + "\n".join(body) + "\n"
    namespace = {}
    exec(compile(src, "<sqk check: compiled closed form>", "exec"), namespace)  # noqa: S102 (our own printed SymPy, not user text)
    return namespace["_compiled"]


def _real(ctx, v, tol_digits):
    """Drop a rounding-level imaginary part (acos of 1 + 1e-60 at a compact state)."""
    if hasattr(v, "imag") and v.imag != 0:
        if abs(v.imag) > ctx.mpf(10) ** (-tol_digits) * max(1, abs(v.real)):
            raise ValueError(f"closed form is complex here: {v}")
        return v.real
    return v


@functools.lru_cache(maxsize=None)
def _sym_slit(name):
    """Compiled ``sqk_symbolic.loop.<name>(a, b, c, d, K, x)``."""
    import sympy as sp
    mod = importlib.import_module("sqk_symbolic.loop")
    a, b, c, d, K = sp.symbols("a b c d K", positive=True)
    x = sp.Symbol("x", real=True)
    expr = getattr(mod, name)(a, b, c, d, K, x)
    return compile_expr(expr, (a, b, c, d, K, x))


@functools.lru_cache(maxsize=None)
def _sym_mobius():
    import sympy as sp
    mod = importlib.import_module("sqk_symbolic.mobius")
    ab = sp.symbols("a1:5", positive=True), sp.symbols("b1:5", positive=True)
    K = sp.Symbol("K", positive=True)
    x = sp.Symbol("x", real=True)
    pairs = list(zip(*ab))
    expr = mod.mobius_loop(pairs, K, x)
    return compile_expr(expr, (*ab[0], *ab[1], K, x))


@functools.lru_cache(maxsize=None)
def _sym_loop():
    import sympy as sp
    mod = importlib.import_module("sqk_symbolic.loop")
    syms = [sp.symbols(f"a{i} b{i} c{i} d{i}", positive=True) for i in range(1, 5)]
    K = sp.Symbol("K", positive=True)
    x = sp.Symbol("x", real=True)
    expr = mod.loop_function([tuple(s) for s in syms], K, x)
    flat = [v for s in syms for v in s]
    return compile_expr(expr, (*flat, K, x))


def _sym_ellipse(slit, x, dps):
    """gbar'' by the t^f form (eq:supp-sp-ddgp) of sqk_symbolic.ellipse: the slit is put on
    its ellipse (f, l, theta1, theta2) and eq:supp-sp-ddgp evaluated there."""
    mod = importlib.import_module("sqk_symbolic.ellipse")
    f, l, t1, t2 = mod.ellipse_from_slit(*slit[:5], x, dps=dps + 20)
    return mod.gbar_second_tf(f, l, t1, t2, slit[4], dps=dps + 10)


@functools.lru_cache(maxsize=1024)
def _sym_exact(name, slit_args, x, dps):
    """``sqk_symbolic.loop.<name>`` at exact rational input (the binary floats), by SymPy
    ``evalf``; used at the compact state, where the module returns its exact limit."""
    import sympy as sp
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


def _eval_sym(fn, dps, values, x, K, sides, compact_end, width=1.0):
    """Evaluate a compiled closed form; at the compact end, at ``width * 10**-(dps+12)``
    inside (the forms are analytic there, so this is the 0/0 limit to dps + 12 digits)."""
    w = _sym_digits(dps, K, sides, float(x), compact_end, float(width))
    with working(w) as ctx:
        vals = [to_ctx(ctx, v) for v in values]
        xv = to_ctx(ctx, x)
        if xv == compact_end:
            step = to_ctx(ctx, width) * ctx.mpf(10) ** (-(dps + 12))
            xv = xv - step if compact_end > 0 else xv + step
        v = _real(ctx, fn(ctx, *vals, xv), w - 10)
        return result(v, dps + 10)


@functools.lru_cache(maxsize=4096)
def _slit_width(slit):
    lo, hi = _strategies().x_range(slit)
    return hi - lo


def _loop_width(slits):
    return _strategies().loop_cr(slits) + 1  # cached there


# ----------------------------------------------------------------------------------------
# (ii) reference: measured angles; derivatives by mpmath.diff
# ----------------------------------------------------------------------------------------

@functools.lru_cache(maxsize=4096)
def _x_lo(slit):
    """Lower end of the slit's feasible cos(alpha) (numeric.samples.x_range, 40 digits)."""
    return _strategies().x_range(slit, dps=60)[0]


@functools.lru_cache(maxsize=4096)
def _near_pi_digits(slit):
    """(a + b) sqrt(K) -> pi: the void nearly fills a lune and beta, delta -> pi."""
    if slit[4] == 0:
        return 0
    with working(30) as ctx:
        gap = ctx.pi - (to_ctx(ctx, slit[0]) + to_ctx(ctx, slit[1])) * ctx.sqrt(to_ctx(ctx, slit[4]))
        return max(0, int(-2 * ctx.log10(gap)) + 2)


def _ref_digits(ctx, slit, t):
    """Digits for the reference at cos(alpha) = t: the measured void degenerates at both
    ends of the domain (a triangle of the diagonal flattens), where sqrt of a quantity
    ~ gap costs -log10(gap) digits."""
    d = int(ctx.prec / 3.33) + 10 + _near_pi_digits(slit)
    lo = _x_lo(slit)
    for gap in (1 - t, t - lo):
        if gap > 0:
            d += max(0, int(-mpmath.log10(gap)) + 2)
    return d


def _ref_gbar_ctx(ctx, slit, t):
    """cos(beta) from the 3D reference at the context's current precision."""
    if t == 1:  # compact state: beta = pi exactly (the measured void is degenerate)
        return -ctx.one
    return to_ctx(ctx, _ref.reference_gbar(*slit[:5], t, dps=_ref_digits(ctx, slit, t)))


def _ref_loop_ctx(ctx, slits, t):
    y = t
    for s in reversed(slits):  # x -> g4 -> g3 -> g2 -> g1, g_i(y) = gbar_i(-y)
        y = _ref_gbar_ctx(ctx, s, -y)
    return y


def _diff(ctx, f, x0, n, lo, hi):
    """n-th derivative by mpmath.diff in ``ctx``; one-sided at the ends of [lo, hi]."""
    opts = {}
    if x0 >= hi:
        opts = {"direction": -1, "singular": True}
    elif x0 <= lo:
        opts = {"direction": 1, "singular": True}
    return ctx.diff(f, x0, n, **opts)


def ref_slit(slit, x, n, dps):
    """n-th derivative (n = 0, 1, 2) of cos(beta) in x = cos(alpha), from the reference."""
    with working(dps + 10) as ctx:
        xv = to_ctx(ctx, x)
        if n == 0:
            if xv == 1:  # compact state: beta = pi exactly (the measured void is degenerate)
                return mpmath.mpf(-1)
            return result(_ref_gbar_ctx(ctx, slit, xv), dps + 10)
        f = lambda t: _ref_gbar_ctx(ctx, slit, t)
        return result(_diff(ctx, f, xv, n, -ctx.one, ctx.one), dps + 10)


def ref_loop(slits, x, n, dps):
    """n-th derivative of the loop function g = g1 o g2 o g3 o g4 from the reference."""
    with working(dps + 10) as ctx:
        xv = to_ctx(ctx, x)
        if n == 0:
            if xv == -1:  # compact state: every g_i maps -1 to -1 (beta_i = pi)
                return mpmath.mpf(-1)
            return result(_ref_loop_ctx(ctx, slits, xv), dps + 10)
        f = lambda t: _ref_loop_ctx(ctx, slits, t)
        return result(_diff(ctx, f, xv, n, -ctx.one, ctx.one), dps + 10)


# ----------------------------------------------------------------------------------------
# (iii) numeric layer
# ----------------------------------------------------------------------------------------

def _num_slit(slit):
    from numeric.slits.slit import Slit
    return Slit(*slit[:4], K=slit[4])


def _num_loop(slits):
    from numeric.slits.loop import Loop
    return Loop([_num_slit(s) for s in slits])


# ----------------------------------------------------------------------------------------
# Comparison bookkeeping
# ----------------------------------------------------------------------------------------

PAIRS = ("sym~ref", "num~ref", "sym~num")


@dataclass
class Row:
    """One formula's outcome."""

    label: str
    what: str
    samples: int = 0
    skipped: int = 0
    worst: dict = field(default_factory=dict)    # pair -> worst relative error (mpf)
    worst_tag: dict = field(default_factory=dict)
    notes: list = field(default_factory=list)
    available: bool = True
    unavailable_reason: str = ""
    failures: list = field(default_factory=list)  # exceptions while evaluating

    def record(self, pair, err, tag):
        if pair not in self.worst or err > self.worst[pair]:
            self.worst[pair] = err
            self.worst_tag[pair] = tag

    def digits(self, pair=None, cap=None):
        errs = [self.worst[p] for p in (self.worst if pair is None else [pair]) if p in self.worst]
        if not errs:
            return None
        e = max(errs)
        if e == 0:
            return cap if cap is not None else math.inf
        d = -float(mpmath.log10(e))
        return min(d, cap) if cap is not None else d

    def worst_error(self):
        return max(self.worst.values()) if self.worst else None

    def status(self, min_digits, dps):
        if not self.available:
            return "n/a"
        if self.failures:
            return "FAIL"
        d = self.digits(cap=dps)
        if d is None:
            return "n/a"
        return "ok" if d >= min_digits else "FAIL"


def _digits_of(*vals):
    """Decimal digits carried by mpf values (their mantissa length)."""
    bc = [v._mpf_[3] for v in vals if hasattr(v, "_mpf_")]
    return max(30, int(max(bc, default=100) / 3.32) + 10)


def _rel(u, v, scale_floor, ref):
    with working(_digits_of(u, v, ref)) as ctx:
        u, v, r = to_ctx(ctx, u), to_ctx(ctx, v), to_ctx(ctx, ref)
        den = max(abs(r), ctx.mpf(scale_floor)) if scale_floor else abs(r)
        if den == 0:
            den = ctx.one
        return result(abs(u - v) / den, 20)


def _compare(row, vals, floor, tag):
    """Record the pairwise errors among the available values ``{"sym", "ref", "num"}``."""
    ref = vals.get("ref")
    base = ref if ref is not None else next(iter(v for v in vals.values() if v is not None))
    for pair in PAIRS:
        p, q = pair.split("~")
        if vals.get(p) is not None and vals.get(q) is not None:
            row.record(pair, _rel(vals[p], vals[q], floor, base), tag)


def _attempt(row, fn, tag, what):
    """Run one evaluation; an exception marks the row as failed (with the reason)."""
    try:
        return fn()
    except ImportError:
        raise
    except Exception as exc:  # noqa: BLE001 -- reported in the table, never swallowed
        row.failures.append(f"{what} at {tag}: {type(exc).__name__}: {exc}")
        return None


def _sym_attempt(row, fn, tag, K):
    """Symbolic evaluation; at K = 0 the spherical closed forms are 0/0 in the scaled
    lengths, so a failure there is a skip (counted), not an error."""
    if K != 0:
        return _attempt(row, fn, tag, "sym")
    try:
        v = fn()
    except Exception:  # noqa: BLE001 -- 0/0 at K = 0, counted as skipped
        v = None
    if v is None or mpmath.isnan(v) or mpmath.isinf(v):
        row.skipped += 1
        return None
    return v


def _available(module, attr=None):
    try:
        mod = importlib.import_module(module)
    except ImportError as exc:
        return False, f"{module} not importable ({exc})"
    if attr and not hasattr(mod, attr):
        return False, f"{module}.{attr} missing"
    return True, ""


def _sym_num_row(label, what, sym, num):
    """A :class:`Row` and whether its symbolic and numeric sides are importable; ``sym`` and
    ``num`` are ``(module, attribute)``.  A missing side is noted; both missing: unavailable."""
    row = Row(label, what)
    sym_ok, sym_why = _available(*sym)
    num_ok, num_why = _available(*num)
    if not (sym_ok or num_ok):
        row.available, row.unavailable_reason = False, f"{sym_why}; {num_why}"
    else:
        if not sym_ok:
            row.notes.append(f"sym: {sym_why}")
        if not num_ok:
            row.notes.append(f"num: {num_why}")
    return row, sym_ok, num_ok


# ----------------------------------------------------------------------------------------
# The formulas
# ----------------------------------------------------------------------------------------

_SLIT_METHODS = {0: "gbar", 1: "gbar_prime", 2: "gbar_second"}


def _slit_row(label, what, n, points, dps, compact):
    """gbar and its derivatives: sym (sqk_symbolic.loop), ref, num (Slit)."""
    row, sym_ok, num_ok = _sym_num_row(label, what, ("sqk_symbolic.loop", _SLIT_METHODS[n]),
                                       ("numeric.slits.slit", "Slit"))
    if not row.available:
        return row
    floor = 1 if n == 0 else 0
    for p in points:
        s, x, tag = p.slit, p.x, p.tag
        at_compact = x == 1
        if compact != at_compact:
            continue
        if n and tag.endswith("x-lower"):
            continue  # gbar' is infinite where alpha or gamma = pi
        vals = {"ref": _attempt(row, lambda: ref_slit(s, x, n, dps), tag, "ref")}
        if sym_ok and at_compact:
            vals["sym"] = _sym_attempt(row, lambda: _sym_exact(_SLIT_METHODS[n], s.args, 1, dps),
                                       tag, s.K)
        elif sym_ok:
            fn = _attempt(row, lambda: _sym_slit(_SLIT_METHODS[n]), tag, "sym compile")
            if fn is not None:
                vals["sym"] = _sym_attempt(row, lambda: _eval_sym(
                    fn, dps, s.args[:5], x, s.K, s.sides, 1, _slit_width(s)), tag, s.K)
        if num_ok:
            sl = _num_slit(s)
            vals["num"] = _attempt(row, lambda: getattr(sl, _SLIT_METHODS[n])(x, dps=dps),
                                   tag, "num")
        row.samples += 1
        _compare(row, vals, floor, tag)
    if sym_ok and compact:
        row.notes.append("sym: exact limit of sqk_symbolic.loop at x = 1 (SymPy evalf)")
    return row


def _angles_row(points, dps):
    """alpha..delta from eq:supp-sp-cos-1/-2 (Slit.angles) against measured angles."""
    row = Row("eq:supp-sp-cos-2", "Slit.angles (alpha, beta, gamma, delta)")
    ok, why = _available("numeric.slits.slit", "Slit")
    if not ok:
        row.available, row.unavailable_reason = False, why
        return row
    for p in points:
        s, x, tag = p.slit, p.x, p.tag
        def refa():
            with working(dps + 10) as ctx:
                dd = _ref_digits(ctx, s, to_ctx(ctx, x))
            with working(dd) as ctx:
                alpha = result(ctx.acos(to_ctx(ctx, x)), dd + 10)
            return _ref.reference_angles(*s.args, alpha, dd)
        ra = _attempt(row, refa, tag, "ref") if x != 1 else None
        na = _attempt(row, lambda: _num_slit(s).angles(x, dps=dps), tag, "num")
        if x == 1 and na is not None:
            # compact state: (0, pi, 0, pi) exactly (SM Sec. II, undeployed slit)
            with working(dps + 10) as ctx:
                ra = [0, result(ctx.pi, dps + 10), 0, result(ctx.pi, dps + 10)]
        if ra is None or na is None:
            continue
        row.samples += 1
        for k in range(4):
            _compare(row, {"ref": ra[k], "num": na[k]}, 1, f"{tag}[{'abgd'[k]}]")
    return row


def _tf_row(points, dps):
    """eq:supp-sp-ddgp (t^f form of gbar'') against the reference gbar'' and Slit.gbar_second."""
    row = Row("eq:supp-sp-ddgp", "gbar'' in the ellipse (t^f) form")
    ok, why = _available("sqk_symbolic.ellipse", "gbar_second_tf")
    if not ok:
        row.available, row.unavailable_reason = False, why
        return row
    num_ok, _ = _available("numeric.slits.slit", "Slit")
    for p in points:
        s, x, tag = p.slit, p.x, p.tag
        if x == 1 or tag.endswith("x-lower"):
            continue
        vals = {"ref": _attempt(row, lambda: ref_slit(s, x, 2, dps), tag, "ref"),
                "sym": _attempt(row, lambda: _sym_ellipse(s, x, dps), tag, "sym")}
        if num_ok:
            vals["num"] = _attempt(row, lambda: _num_slit(s).gbar_second(x, dps=dps), tag, "num")
        row.samples += 1
        _compare(row, vals, 0, tag)
    return row


def _chain_sym(slits, x, n, dps):
    """g, g' or g'' of the loop from the symbolic gbar, gbar', gbar'' by the chain rule with
    g_i(y) = gbar_i(-y), g_i' = -gbar_i'(-y) (eq:supp-sp-dgi), g_i'' = gbar_i''(-y)
    (eq:supp-sp-ddgi); at the compact end x = -1 evaluated 10**-(dps+12) inside."""
    if x == -1 and n == 1:
        # compact state: every y_i = -1, so g'(-1) = prod(-gbar_i'(1)), exact limits
        out = mpmath.mpf(1)
        for s in slits:
            v = _sym_exact("gbar_prime", s.args, 1, dps)
            with working(dps + 10) as ctx:
                out = result(-to_ctx(ctx, out) * to_ctx(ctx, v), dps + 10)
        return out
    f0, f1, f2 = _sym_slit("gbar"), _sym_slit("gbar_prime"), _sym_slit("gbar_second")
    sides = [v for s in slits for v in s.sides]
    K = slits[0].K
    width = _loop_width(slits)
    w = _sym_digits(dps, K, sides, float(x), -1, float(width)) + 10
    with working(w) as ctx:
        y = to_ctx(ctx, x)
        if y == -1:
            y = y + to_ctx(ctx, width) * ctx.mpf(10) ** (-(dps + 12))
        d1, d2 = ctx.one, ctx.zero
        for s in reversed(slits):
            args = [to_ctx(ctx, v) for v in s.args]
            u = -y
            g = _real(ctx, f0(ctx, *args, u), w - 10)
            if n:
                gp = -_real(ctx, f1(ctx, *args, u), w - 10)
                gpp = _real(ctx, f2(ctx, *args, u), w - 10) if n > 1 else 0
                d1, d2 = gp * d1, gpp * d1 * d1 + gp * d2
            y = g
        return result([y, d1, d2][n], dps + 10)


def _loop_row(label, what, n, lpoints, dps, compact):
    row, sym_ok, num_ok = _sym_num_row(
        label, what, ("sqk_symbolic.loop", "loop_function" if n == 0 else "gbar_prime"),
        ("numeric.slits.loop", "Loop"))
    if not row.available:
        return row
    floor = 1 if n == 0 else 0
    for p in lpoints:
        slits, x, tag = p.loop.slits, p.x, p.tag
        if (x == -1) != compact:
            continue
        if n and tag.endswith("x-lower"):
            continue
        vals = {"ref": _attempt(row, lambda: ref_loop(slits, x, n, dps), tag, "ref")}
        if sym_ok:
            if n == 0:
                def sym0():
                    fn = _sym_loop()
                    flat = [v for s in slits for v in s.sides]
                    return _eval_sym(fn, dps, (*flat, p.loop.K), x, p.loop.K, flat, -1,
                                     _loop_width(slits))
                vals["sym"] = _sym_attempt(row, sym0, tag, p.loop.K)
            else:
                vals["sym"] = _sym_attempt(row, lambda: _chain_sym(slits, x, n, dps), tag,
                                           p.loop.K)
        if num_ok:
            def num():
                lp = _num_loop(slits)
                return lp(x, dps=dps) if n == 0 else lp.derivative(x, n, dps=dps)
            vals["num"] = _attempt(row, num, tag, "num")
        row.samples += 1
        _compare(row, vals, floor, tag)
    if n and sym_ok:
        row.notes.append("sym: exact limits prod(-gbar_i'(1))" if compact else
                         "sym: chain rule of sqk_symbolic gbar', gbar'' (eq:supp-sp-dgi, -ddgi)")
    return row


def _mobius_row(mpoints, dps):
    row, sym_ok, num_ok = _sym_num_row("eq:sp-para-loop", "Moebius loop g^e (a=c, b=d)",
                                       ("sqk_symbolic.mobius", "mobius_loop"),
                                       ("numeric.slits.mobius", "mobius_loop"))
    if not row.available:
        return row
    for p in mpoints:
        slits, x, tag, K = p.loop.slits, p.x, p.tag, p.loop.K
        pairs = [(s.a, s.b) for s in slits]
        vals = {"ref": _attempt(row, lambda: ref_loop(slits, x, 0, dps), tag, "ref")}
        if sym_ok:
            def sym():
                fn = _sym_mobius()
                vals_ = [s.a for s in slits] + [s.b for s in slits] + [K]
                return _eval_sym(fn, dps, vals_, x, K, [v for s in slits for v in s.sides], 2)
            vals["sym"] = _sym_attempt(row, sym, tag, K)
        if num_ok:
            from numeric.slits.mobius import mobius_loop
            vals["num"] = _attempt(row, lambda: mobius_loop(pairs, K, x, dps=dps), tag, "num")
        row.samples += 1
        _compare(row, vals, 1, tag)
    return row


@functools.lru_cache(maxsize=None)
def _sym_mobius_map():
    import sympy as sp
    mod = importlib.import_module("sqk_symbolic.mobius")
    a, b, K = sp.symbols("a b K", positive=True)
    x = sp.Symbol("x", real=True)
    return compile_expr(mod.mobius_map(a, b, K, x), (a, b, K, x))


def _mobius_slit_row(mpoints, dps):
    """eq:gei / eq:sp-gei-para: one Moebius slit maps cos(beta_{i+1}) = y to
    g^e_i(y) = gbar(-y) (eq:supp-sp-gi) -- sym: sqk_symbolic.mobius.mobius_map."""
    row, sym_ok, num_ok = _sym_num_row("eq:sp-gei-para",
                                       "one Moebius slit g^e_i(y) = gbar(-y; a, b, a, b)",
                                       ("sqk_symbolic.mobius", "mobius_map"),
                                       ("numeric.slits.slit", "Slit"))
    if not row.available:
        return row
    for p in mpoints:
        for i, s in enumerate(p.loop.slits):
            y = p.x if i == 0 else -p.x * 0.5  # two feasible inputs per loop (|y| <= 1)
            tag = f"{p.tag}/slit{i + 1}/y={y:.3g}"
            vals = {"ref": _attempt(row, lambda: ref_slit(s, -y, 0, dps), tag, "ref")}
            if sym_ok:
                vals["sym"] = _sym_attempt(row, lambda: _eval_sym(
                    _sym_mobius_map(), dps, (s.a, s.b, s.K), y, s.K, s.sides, 2), tag, s.K)
            if num_ok:
                vals["num"] = _attempt(row, lambda: _num_slit(s).gbar(-y, dps=dps), tag, "num")
            row.samples += 1
            _compare(row, vals, 1, tag)
            if i == 1:
                break
    return row


def _roots_row(loops, dps):
    """Compatible states (roots of eq:sp-comp) from Loop.compatible_states: -1 is a root,
    at most two roots (Theorem 1), a second root exactly when the independent criterion
    (g'(-1) < 1 and g(c_r) >= c_r, cosine-rule chain of numeric.tools.samples) says so, and the
    reference loop function maps each root to itself."""
    row = Row("eq:sp-comp", "Loop.compatible_states: g(x*) = x*")
    ok, why = _available("numeric.slits.loop", "Loop")
    if not ok:
        row.available, row.unavailable_reason = False, why
        return row
    S = _strategies()
    with working(dps) as ctx:
        one = result(ctx.mpf(10) ** (-dps + 2), dps)
    for lc in loops:
        tag = lc.tag
        try:
            roots = _num_loop(lc.slits).compatible_states(dps=dps)
        except ValueError as exc:
            if type(exc).__name__ == "FloppyLoopError":
                row.skipped += 1  # planar parallelograms: g = identity, every x compatible
                continue
            row.failures.append(f"num at {tag}: {exc}")
            continue
        roots = list(roots)  # global mpf carrying dps digits: no re-rounding
        row.samples += 1
        if len(roots) > 2:
            row.failures.append(f"{tag}: {len(roots)} roots > 2 (Theorem 1)")
        with working(dps + 10) as ctx:
            is_m1 = [abs(to_ctx(ctx, r) + 1) < to_ctx(ctx, one) for r in roots]
        if not any(is_m1):
            row.failures.append(f"{tag}: -1 is not among the roots {roots}")
        second = [r for r, m1 in zip(roots, is_m1) if not m1]
        expect = S.has_second_state(lc.slits, dps=max(40, dps + 10))
        if bool(second) != expect:
            row.failures.append(f"{tag}: roots {[mpmath.nstr(r, 10) for r in roots]} but the "
                                f"convexity criterion says second state = {expect}")
        for r in second:
            if r >= 1 and all(sl.a == sl.c and sl.b == sl.d for sl in lc.slits):
                continue  # Moebius: x = 1, the second compact state (checked in eq:sp-para-loop)
            gr = _attempt(row, lambda: ref_loop(lc.slits, r, 0, dps), tag, "ref")
            if gr is None:
                continue
            try:
                slope = ref_loop(lc.slits, r, 1, dps)
            except (ValueError, ZeroDivisionError):  # root at c_r: infinite slope
                slope = mpmath.mpf(2)
            with working(dps + 10) as ctx:
                res = abs(to_ctx(ctx, gr) - to_ctx(ctx, r))
                den = max(abs(to_ctx(ctx, slope) - 1), ctx.mpf(10) ** -5)
                row.record("num~ref", result(res / den, 20), f"{tag}/root={mpmath.nstr(r, 8)}")
    row.notes.append("num~ref error = |g_ref(x*) - x*| / |g_ref'(x*) - 1| (error of the root x*)")
    return row


# ----------------------------------------------------------------------------------------
# The paper's printed formulas in the angles (transcribed in sqk_symbolic.slit.PRINTED),
# evaluated on the *measured* void
# ----------------------------------------------------------------------------------------

@functools.lru_cache(maxsize=None)
def _printed(label, swap=False):
    """Compiled ``PRINTED[label]`` as f(ctx, A, B, C, D, alpha, beta, gamma, delta).
    ``swap``: the same formula for the other triangle (A, D, alpha) -> (B, C, gamma)."""
    mod = importlib.import_module("sqk_symbolic.slit")
    S = mod.SYMBOLS
    expr = mod.PRINTED[label]
    if swap:
        expr = expr.xreplace({S["A"]: S["B"], S["D"]: S["C"], S["alpha"]: S["gamma"]})
    args = tuple(S[k] for k in ("A", "B", "C", "D", "alpha", "beta", "gamma", "delta"))
    return compile_expr(expr, args)


class _Measured:
    """Measured angles of the reference void at cos(alpha) = x and their alpha-derivatives
    (mpmath.diff of the measured angles), all at ``dps + 10`` digits."""

    def __init__(self, slit, x, dps):
        self.slit, self.x, self.dps = slit, x, dps
        with working(dps + 10) as ctx:
            self.alpha = result(ctx.acos(to_ctx(ctx, x)), dps + 40)
        self.angles = self._angles_at(self.alpha, dps + 25)
        self._d = {}

    def _angles_at(self, alpha, dps):
        with working(dps) as ctx:
            d = _ref_digits(ctx, self.slit, ctx.cos(to_ctx(ctx, alpha)))
        return _ref.reference_angles(*self.slit[:5], alpha, d)

    def d_dalpha(self, k):
        """d(angle k)/d alpha (k = 1 beta, 2 gamma, 3 delta)."""
        if k not in self._d:
            with working(self.dps + 10) as ctx:
                f = lambda t: to_ctx(ctx, self._angles_at(t, int(ctx.prec / 3.33) + 5)[k])
                self._d[k] = result(ctx.diff(f, to_ctx(ctx, self.alpha)), self.dps + 10)
        return self._d[k]

    def printed(self, label, swap=False):
        # generous digits: the bracket of eq:supp-sp-ddg cancels near parallelograms
        with working(self.dps + 40) as ctx:
            r = ctx.sqrt(to_ctx(ctx, self.slit[4]))
            sides = [to_ctx(ctx, v) * r for v in self.slit[:4]]
            ang = [to_ctx(ctx, v) for v in self.angles]
            return _printed(label, swap)(ctx, *sides, *ang), ctx


def _printed_rows(points, dps):
    """Rows for the printed derivative and area formulas of SM Sec. II on measured voids."""
    specs = [
        ("eq:supp-sp-dAlpha-dGamma", "d gamma/d alpha (printed, measured void)"),
        ("eq:supp-sp-dBeta-dDelta", "d delta/d beta (printed, measured void)"),
        ("eq:supp-sp-dBeta-dAlpha", "d beta/d alpha (printed, measured void)"),
        ("eq:supp-sp-dg (angles)", "gbar' in the angles (printed, measured void)"),
        ("eq:sp-dfi", "g_i' = +sin d sin beta sin delta/(...) (printed)"),
        ("eq:kgbar*eq:supp-sp-ddg", "gbar'' = kbar_g [bracket] (printed, measured void)"),
        ("eq:supp-sp-id", "alpha+beta+gamma+delta = 2pi + K S_alpha + K S_gamma (tanSalpha2)"),
        ("eq:supp-sp-id-2", "the ratio of eq:supp-sp-id-2 equals 1 (A(alpha,K), B(gamma,K))"),
    ]
    rows = {lab: Row(lab, what) for lab, what in specs}
    ok, why = _available("sqk_symbolic.slit", "PRINTED")
    if not ok:
        for r in rows.values():
            r.available, r.unavailable_reason = False, why
        return list(rows.values())
    num_ok, _ = _available("numeric.slits.slit", "Slit")
    for p in points:
        s, x, tag = p.slit, p.x, p.tag
        if x == 1 or tag.endswith("x-lower"):
            continue
        if s.K == 0:
            for r in rows.values():
                r.skipped += 1  # spherical forms in scaled lengths: 0/0 at K = 0
            continue
        m = _attempt(rows["eq:supp-sp-dg (angles)"], lambda: _Measured(s, x, dps), tag, "ref")
        if m is None:
            continue
        sl = _num_slit(s) if num_ok else None

        def add(label, sym, ref, num=None, floor=0):
            row = rows[label]
            try:
                vals = {"sym": sym(), "ref": ref()}
                if num is not None and sl is not None:
                    vals["num"] = num()
            except Exception as exc:  # noqa: BLE001 -- reported in the table
                row.failures.append(f"at {tag}: {type(exc).__name__}: {exc}")
                return
            row.samples += 1
            _compare(row, vals, floor, tag)

        def sym_of(label, f=lambda v, ctx: v):
            def run():
                v, ctx = m.printed(label)
                return result(f(v, ctx), dps + 10)
            return run

        def ratio(k1, k2):
            with working(dps + 10) as ctx:
                return result(to_ctx(ctx, m.d_dalpha(k1)) / to_ctx(ctx, m.d_dalpha(k2)), dps + 10)

        add("eq:supp-sp-dAlpha-dGamma", sym_of("eq:supp-sp-dAlpha-dGamma"), lambda: m.d_dalpha(2))
        add("eq:supp-sp-dBeta-dDelta", sym_of("eq:supp-sp-dBeta-dDelta"), lambda: ratio(3, 1))

        def num_dbda():
            # d beta/d alpha = gbar' sin(alpha)/sin(beta); beta -> pi near the compact state,
            # so the angles are taken with twice the digits (sin of a rounded beta)
            d2 = 2 * dps + 20
            a_, b_, _, _ = sl.angles(x, dps=d2)
            with working(d2) as ctx:
                v = to_ctx(ctx, sl.gbar_prime(x, dps=dps + 5)) * ctx.sin(to_ctx(ctx, a_)) \
                    / ctx.sin(to_ctx(ctx, b_))
                return result(v, dps)
        add("eq:supp-sp-dBeta-dAlpha", sym_of("eq:supp-sp-dBeta-dAlpha"), lambda: m.d_dalpha(1),
            num_dbda)
        ref1 = {}

        def ref_gp():
            if "v" not in ref1:
                ref1["v"] = ref_slit(s, x, 1, dps)
            return ref1["v"]
        add("eq:supp-sp-dg (angles)", sym_of("eq:supp-sp-dg"), ref_gp,
            lambda: sl.gbar_prime(x, dps=dps))
        def neg(v):
            with working(dps + 10) as ctx:
                return result(-to_ctx(ctx, v), dps + 10)
        add("eq:sp-dfi", sym_of("eq:sp-dfi"), lambda: neg(ref_gp()),
            lambda: neg(sl.gbar_prime(x, dps=dps)))

        def sym_ddg():
            k, ctx = m.printed("eq:kgbar")
            br, _ = m.printed("eq:supp-sp-ddg-bracket")
            return result(k * br, dps + 10)
        add("eq:kgbar*eq:supp-sp-ddg", sym_ddg, lambda: ref_slit(s, x, 2, dps),
            lambda: sl.gbar_second(x, dps=dps))

        def sym_sum():
            ta, ctx = m.printed("eq:supp-tanSalpha2")
            tg, _ = m.printed("eq:supp-tanSalpha2", swap=True)
            # tan(K S/2) = num/den with K S/2 in (0, pi): K S/2 is the angle of (den, num)
            r = ctx.sqrt(to_ctx(ctx, s.K))
            A, B, C, D = (to_ctx(ctx, v) * r for v in s.sides)
            al, ga = to_ctx(ctx, m.angles[0]), to_ctx(ctx, m.angles[2])
            KSa = 2 * ctx.atan2(ctx.tan(A / 2) * ctx.tan(D / 2) * ctx.sin(al),
                                1 + ctx.tan(A / 2) * ctx.tan(D / 2) * ctx.cos(al))
            KSg = 2 * ctx.atan2(ctx.tan(B / 2) * ctx.tan(C / 2) * ctx.sin(ga),
                                1 + ctx.tan(B / 2) * ctx.tan(C / 2) * ctx.cos(ga))
            # the printed tan(K S/2) (PRINTED transcription) must be the tangent of these
            for t, KS in ((ta, KSa), (tg, KSg)):
                if abs(t - ctx.tan(KS / 2)) > ctx.mpf(10) ** (-dps) * (1 + abs(t)):
                    raise ValueError("printed eq:supp-tanSalpha2 differs from tan(K S/2)")
            return result(2 * ctx.pi + KSa + KSg, dps + 10)

        def ref_sum():
            with working(dps + 10) as ctx:
                return result(sum(to_ctx(ctx, v) for v in m.angles), dps + 10)
        add("eq:supp-sp-id", sym_sum, ref_sum, floor=1)

        def sym_id2():
            Aa, ctx = m.printed("eq:supp-sp-dS_alpha")
            Bg, _ = m.printed("eq:supp-sp-dS_gamma")
            r = ctx.sqrt(to_ctx(ctx, s.K))
            A, B, C, D = (ctx.sin(to_ctx(ctx, v) * r) for v in s.sides)
            al, be, ga, de = (ctx.sin(to_ctx(ctx, v)) for v in m.angles)
            return result((C * D * de + A * B * be) / (Bg * A * D * al + Aa * B * C * ga), dps + 10)
        add("eq:supp-sp-id-2", sym_id2, lambda: mpmath.mpf(1), floor=1)
    for r in rows.values():
        r.notes.append("sym = paper's printed formula (sqk_symbolic.slit.PRINTED) at the measured "
                       "angles; ref = mpmath.diff of measured angles / gbar")
        break
    return list(rows.values())


#: (label, description) of every row, in the printed order.
FORMULAS = [
    ("sp-cos-1", "gbar(x) = cos(beta)"),
    ("eq:supp-sp-cos-2", "Slit.angles (alpha, beta, gamma, delta)"),
    ("eq:supp-sp-dg", "gbar'(x)"),
    ("eq:supp-sp-ddg", "gbar''(x)"),
    ("eq:supp-sp-ddgp", "gbar'' in the ellipse (t^f) form"),
    ("limit gbar'(1)", "compact state x = 1: gbar'"),
    ("limit gbar''(1)", "compact state x = 1: gbar''"),
    ("eq:supp-sp-gi/eq:sp-comp", "loop function g = g1 o g2 o g3 o g4"),
    ("eq:supp-sp-dgi", "loop derivative g' = prod g_i'"),
    ("eq:supp-sp-ddgi", "loop second derivative g''"),
    ("limit g'(-1)", "compact state x = -1: loop g'"),
    ("eq:sp-gei-para", "one Moebius slit g^e_i(y) = gbar(-y; a, b, a, b)"),
    ("eq:sp-para-loop", "Moebius loop g^e (a=c, b=d)"),
    ("eq:sp-comp", "Loop.compatible_states: g(x*) = x*"),
    ("eq:supp-sp-dAlpha-dGamma", "d gamma/d alpha (printed, measured void)"),
    ("eq:supp-sp-dBeta-dDelta", "d delta/d beta (printed, measured void)"),
    ("eq:supp-sp-dBeta-dAlpha", "d beta/d alpha (printed, measured void)"),
    ("eq:supp-sp-dg (angles)", "gbar' in the angles (printed, measured void)"),
    ("eq:sp-dfi", "g_i' = +sin d sin beta sin delta/(...) (printed)"),
    ("eq:kgbar*eq:supp-sp-ddg", "gbar'' = kbar_g [bracket] (printed, measured void)"),
    ("eq:supp-sp-id", "alpha+beta+gamma+delta = 2pi + K S_alpha + K S_gamma (tanSalpha2)"),
    ("eq:supp-sp-id-2", "the ratio of eq:supp-sp-id-2 equals 1 (A(alpha,K), B(gamma,K))"),
]


def _samples(n, seed):
    S = _strategies()
    # exact ends x_lo / c_r excluded: gbar' is infinite there and the measured void degenerate
    xk = [k for k in S.X_KINDS if k != "lower"]
    pts = S.random_slit_points(n, seed, x_kinds=xk)
    # every slit also at its compact state (the limits) -- cheap and a real corner
    compact = [S.SlitPoint(p.slit, 1.0, p.slit.tag + "/x-compact") for p in pts if p.x != 1]
    nl = max(3, n // 2)
    lpts = S.random_loop_points(nl, seed, x_kinds=xk)
    lcompact = [S.LoopPoint(p.loop, -1.0, p.loop.tag + "/x-compact") for p in lpts if p.x != -1]
    mpts = S.random_loop_points(max(3, n // 2), seed + 1, mobius=True, x_kinds=xk)
    # exact limits cost ~1 s of SymPy each: a few compact samples suffice
    loops = [p.loop for p in lpts] + S.random_compatible_loops(max(1, n // 5), seed)
    return pts + compact[: max(1, n // 8)], lpts + lcompact[: 1 if n < 10 else 2], mpts, loops


def run_checks(dps=30, samples=20, seed=0, progress=None):
    """Evaluate every row; returns the list of :class:`Row`."""
    check_dps(dps)
    pts, lpts, mpts, loops = _samples(samples, seed)
    makers = [
        lambda: _slit_row("sp-cos-1", "gbar(x) = cos(beta)", 0, pts, dps, compact=False),
        lambda: _angles_row(pts, dps),
        lambda: _slit_row("eq:supp-sp-dg", "gbar'(x)", 1, pts, dps, compact=False),
        lambda: _slit_row("eq:supp-sp-ddg", "gbar''(x)", 2, pts, dps, compact=False),
        lambda: _tf_row(pts, dps),
        lambda: _slit_row("limit gbar'(1)", "compact state x = 1: gbar'", 1, pts, dps, True),
        lambda: _slit_row("limit gbar''(1)", "compact state x = 1: gbar''", 2, pts, dps, True),
        lambda: _loop_row("eq:supp-sp-gi/eq:sp-comp", "loop function g = g1 o g2 o g3 o g4",
                          0, lpts, dps, False),
        lambda: _loop_row("eq:supp-sp-dgi", "loop derivative g' = prod g_i'", 1, lpts, dps, False),
        lambda: _loop_row("eq:supp-sp-ddgi", "loop second derivative g''", 2, lpts, dps, False),
        lambda: _loop_row("limit g'(-1)", "compact state x = -1: loop g'", 1, lpts, dps, True),
        lambda: _mobius_slit_row(mpts, dps),
        lambda: _mobius_row(mpts, dps),
        lambda: _roots_row(loops, dps),
        lambda: _printed_rows(pts, dps),
    ]
    rows = []
    for i, make in enumerate(makers):
        t0 = time.perf_counter()
        made = make()
        made = made if isinstance(made, list) else [made]
        for row in made:
            row.seconds = (time.perf_counter() - t0) / len(made)
            rows.append(row)
            if progress:
                progress(i + 1, len(makers), row)
    return rows


def _fmt_err(e):
    return "-" if e is None else mpmath.nstr(e, 2)


def _fmt_digits(d):
    if d is None:
        return "-"
    return "inf" if d == math.inf else f"{d:.1f}"


def format_table(rows, dps, min_digits):
    head = (f"{'formula':26s} {'samples':>7s} {'skip':>4s} "
            + " ".join(f"{p:>8s}" for p in PAIRS)
            + f" {'worst err':>9s} {'digits':>6s}  status")
    lines = [head, "-" * len(head)]
    for r in rows:
        if not r.available:
            lines.append(f"{r.label:26s} {'-':>7s} {'-':>4s} " + " ".join(f"{'-':>8s}" for _ in PAIRS)
                         + f" {'-':>9s} {'-':>6s}  not available: {r.unavailable_reason}")
            continue
        per = " ".join(f"{_fmt_digits(r.digits(p, cap=dps)):>8s}" for p in PAIRS)
        lines.append(f"{r.label:26s} {r.samples:7d} {r.skipped:4d} {per} "
                     f"{_fmt_err(r.worst_error()):>9s} {_fmt_digits(r.digits(cap=dps)):>6s}  "
                     f"{r.status(min_digits, dps)}")
    lines.append("")
    lines.append(f"pair columns: digits agreeing (capped at dps = {dps}); pass: >= {min_digits}.")
    lines.append("sym = sqk_symbolic closed form, ref = numeric.slits.reference (3D vectors, mpmath.diff),"
                 " num = numeric layer at dps.")
    for r in rows:
        for note in r.notes:
            lines.append(f"  {r.label}: {note}")
        for f in r.failures[:5]:
            lines.append(f"  {r.label}: ERROR {f}")
        if len(r.failures) > 5:
            lines.append(f"  {r.label}: ... {len(r.failures) - 5} more errors")
        if r.available and r.status(min_digits, dps) == "FAIL" and r.worst:
            pair = max(r.worst, key=lambda p: r.worst[p])
            lines.append(f"  {r.label}: worst {pair} at {r.worst_tag[pair]}")
    return "\n".join(lines)


def rows_json(rows, dps, min_digits):
    out = []
    for r in rows:
        out.append({
            "label": r.label, "what": r.what, "available": r.available,
            "unavailable_reason": r.unavailable_reason, "samples": r.samples,
            "skipped": r.skipped,
            "worst_relative_error": None if r.worst_error() is None else float(r.worst_error()),
            "digits": r.digits(cap=dps),
            "pairs": {p: {"digits": r.digits(p, cap=dps), "worst_at": r.worst_tag.get(p)}
                      for p in r.worst},
            "status": r.status(min_digits, dps), "errors": r.failures, "notes": r.notes,
            "seconds": round(getattr(r, "seconds", 0.0), 3),
        })
    return out


def _parser():
    p = argparse.ArgumentParser(prog="sqk check", description=__doc__.split("\n\n")[0])
    p.add_argument("--dps", type=int, default=30, help="digits of the comparison (default 30)")
    p.add_argument("--samples", type=int, default=20, help="random slits (default 20)")
    p.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    p.add_argument("--json", metavar="FILE", help="also write the table as JSON")
    p.add_argument("--min-digits", type=float, default=None,
                   help="digits required per formula (default dps - 5)")
    p.add_argument("--quiet", action="store_true", help="no progress lines")
    return p


def main(argv=None):
    args = _parser().parse_args(argv)
    try:
        check_dps(args.dps)
    except ValueError as exc:
        print(f"sqk check: {exc}", file=sys.stderr)
        return 2
    if args.samples < 1:
        print("sqk check: --samples must be at least 1", file=sys.stderr)
        return 2
    min_digits = args.dps - 5 if args.min_digits is None else args.min_digits
    try:
        _strategies()
    except ImportError as exc:
        print(f"sqk check: {exc}", file=sys.stderr)
        return 2
    t0 = time.perf_counter()

    def progress(i, n, row):
        if not args.quiet:
            print(f"[{i}/{n}] {row.label}: {row.samples} samples, {row.seconds:.1f} s",
                  file=sys.stderr, flush=True)

    rows = run_checks(args.dps, args.samples, args.seed, progress=progress)
    print(f"sqk check: dps = {args.dps}, samples = {args.samples}, seed = {args.seed}")
    print(format_table(rows, args.dps, min_digits))
    elapsed = time.perf_counter() - t0
    bad = [r.label for r in rows if r.status(min_digits, args.dps) == "FAIL"]
    missing = [r.label for r in rows if r.status(min_digits, args.dps) == "n/a"]
    print(f"\n{len(rows) - len(bad) - len(missing)} ok, {len(bad)} failed, "
          f"{len(missing)} not available ({elapsed:.1f} s)")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump({"dps": args.dps, "samples": args.samples, "seed": args.seed,
                       "min_digits": min_digits, "passed": not bad,
                       "rows": rows_json(rows, args.dps, min_digits)}, fh, indent=2)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
