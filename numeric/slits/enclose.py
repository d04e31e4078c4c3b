r"""Certified enclosures of the slit and loop functions in Arb ball arithmetic.

:meth:`numeric.slits.slit.Slit.enclose` and :meth:`numeric.slits.loop.Loop.enclose` call
:func:`enclose_slit` and :func:`enclose_loop`: they return a python-flint ``arb`` ball that
contains the exact value of gbar, gbar', gbar'' (SM eq. sp-cos-1, eq:supp-sp-dg,
eq:supp-sp-ddg) or of g, g', g'' (eq:sp-comp, eq:sp-dfi, eq:supp-sp-ddgi) at the exact
input.

What is rigorous, and how
-------------------------
* Inputs are exact numbers (:func:`numeric.input.numbers.exact_number`: a float is its exact
  binary value, strings go through the safe grammar, Fractions and SymPy numbers are exact)
  enclosed by :func:`arb_exact` (SymPy trees are evaluated node by node in Arb: ``pi/7`` is
  ``arb.pi()/7``, ``sqrt(2)`` is ``arb(2).sqrt()``); an ``arb`` input is the set of reals in
  the ball (interval input).
* The slit coefficients are enclosed from the exact sides and K by the one transcription
  :func:`numeric.slits.coefficients.mp_coefficients` run on an Arb context; the branch
  m >= p (which end bounds the domain) is decided exactly from the sign of a - c
  (m - p = -s_{a+b} s_{a-c}); Moebius slits use h1/N0 = P/(2P) = 1/2 exactly.
* The values are the formulas of :mod:`numeric.slits.kernel` evaluated by
  :class:`numeric.slits.backend_arb.ArbBackend`.  Those formulas are exact closed forms with
  no 0/0 anywhere on the closed domain: at the compact states (slit x = 1, loop x = -1) the
  limit forms are built in (w = u/D(u) with D(0) > 0, rho = prod 1/D_i), so evaluating them
  in ball arithmetic at those points is rigorous; at the far end x_lo the root sqrt(q) is
  taken of max(q, 0) (q >= 0 on the domain) and the derivatives are +-inf exactly when q is
  the exact ball 0 (alpha = pi with exact input), otherwise the ball decides q > 0 or the
  evaluation is reported undecidable.
* The loop domain end c_r is enclosed by an interval Newton test on u_j(t) = U_j for the
  slit that ends first (every other slit certified inside its domain on the ball of c_r).
* Chain clamps min(u, U) and max(q, 0) are the identity on the domain, so the ball results
  also enclose the exact values for interval input.

Adaptive precision: the first attempt works at ``digits * 3.33 + 20`` bits and doubles the
precision (at most ``MAX_DOUBLINGS`` times) until the radius meets ``digits``: relative
radius <= 10^-digits, or absolute radius <= 10^-(2 digits) for a value that is (nearly) zero.
Otherwise (or for a point outside the domain, an interval that straddles a domain end, a
branch that stays undecidable) a ``ValueError`` names the point and the precision reached.
Interval input returns the first finite enclosure of the range over X: for gbar, gbar', g,
g' the hull of the values at the two ends of X, which is rigorous because these functions
are monotone on the domain (gbar' = -w' < 0 and g' = prod w_i' > 0 since
w' = G/D^2 with G a sum of positive terms, eq:supp-sp-dg; gbar'' = w'' >= 0 and g'' >= 0
by the positive terms of eq:supp-sp-ddg, SM Sec. III); for gbar'' and g'' the natural
interval extension, on bisected halves of X where X is too wide.  (The certified states use
the centred form h(m) + h'(B)(B - m), :mod:`numeric.slits.certify_states`.)

Not thread safe: python-flint's working precision is global to the process.
"""
from __future__ import annotations

import math
from fractions import Fraction

from flint import arb, ctx

from numeric.input.numbers import exact_number, show_number
from numeric.input.precision import MAX_DPS, check_dps
from numeric.slits import kernel as _k
from numeric.slits.backend import FLOAT64_SCALAR
from numeric.slits.backend_arb import UndecidableBranch, arb_backend, arb_precision
from numeric.slits.common import solve_increasing
from numeric.slits.coefficients import for_backend, mp_coefficients

__all__ = ["enclose_slit", "enclose_loop", "arb_exact", "slit_arb_coefficients",
           "loop_arb_data", "start_bits", "accurate", "OutsideDomain", "MAX_DOUBLINGS",
           "SLIT_NAMES"]

#: the precision is doubled at most this many times
MAX_DOUBLINGS = 5
#: functions of one slit that :func:`enclose_slit` evaluates
SLIT_NAMES = ("gbar", "gbar_prime", "gbar_second")
_LOG2_10 = math.log2(10)
_MINUS_ONE = arb(-1)


class OutsideDomain(ValueError):
    """The input lies (certainly, or partly for an interval) outside the feasible domain."""


def start_bits(digits):
    """First working precision in bits for ``digits`` digits: digits * 3.33 + 20."""
    return int(digits * 3.33 + 20)


def _digits(digits):
    """``digits`` checked: an integer from 1 to MAX_DPS (NumPy integers accepted)."""
    try:
        d = check_dps(digits, "digits")
    except ValueError:
        d = None
    if d is None:
        raise ValueError(f"digits must be an integer from 1 to {MAX_DPS} (certified digits), "
                         f"got {digits!r}")
    return d


# ------------------------------------------------------------------ exact numbers -> balls
def arb_exact(value):
    """An ``arb`` ball containing the exact number ``value`` (Fraction, int, float, SymPy
    number) at the current ``flint.ctx.prec``; ``ValueError`` for a SymPy node that has no
    rigorous Arb evaluation here."""
    if isinstance(value, arb):
        return value
    if isinstance(value, float):
        return arb(value)
    if isinstance(value, int):
        return arb(value)
    if isinstance(value, Fraction):
        if value.denominator == 1:
            return arb(value.numerator)
        return arb(value.numerator) / value.denominator
    return _arb_sympy(value)


def _arb_sympy(e):
    import sympy as sp

    if e.is_Rational:
        return arb(int(e.p)) if e.q == 1 else arb(int(e.p)) / int(e.q)
    if e.is_Float:
        sign, man, exp, _bc = e._mpf_
        m = -int(man) if sign else int(man)
        return arb(Fraction(m) * Fraction(2) ** exp) if exp < 0 else arb(m * 2 ** exp)
    if e is sp.pi:
        return arb.pi()
    if e is sp.E:
        return arb.const_e()
    if e is sp.EulerGamma:
        return arb.const_euler()
    if e is sp.Catalan:
        return arb.const_catalan()
    if e is sp.GoldenRatio:
        return (1 + arb(5).sqrt()) / 2
    if e.is_Add:
        out = arb(0)
        for t in e.args:
            out = out + _arb_sympy(t)
        return out
    if e.is_Mul:
        out = arb(1)
        for t in e.args:
            out = out * _arb_sympy(t)
        return out
    if e.is_Pow:
        base, ex = e.args
        b = _arb_sympy(base)
        if ex.is_Integer:
            return b ** int(ex)
        if ex.is_Rational:
            if ex.q == 2:
                r = b.sqrt()
                return r ** int(ex.p)
            return b.root(int(ex.q)) ** int(ex.p)
        return (b.log() * _arb_sympy(ex)).exp()
    funcs = {sp.sin: "sin", sp.cos: "cos", sp.tan: "tan", sp.asin: "asin", sp.acos: "acos",
             sp.atan: "atan", sp.exp: "exp", sp.log: "log"}
    name = funcs.get(e.func)
    if name is not None and len(e.args) == 1:
        return getattr(_arb_sympy(e.args[0]), name)()
    if e.func is sp.Abs:
        return abs(_arb_sympy(e.args[0]))
    raise ValueError(f"cannot enclose the exact number {e} rigorously (unsupported SymPy "
                     f"node {e.func.__name__}); give it as a float, Fraction or via sqrt, "
                     "sin, cos, tan, asin, acos, atan, exp, log, pi, e")


def _x_source(x, name):
    """A function of no arguments returning the ball of ``x`` at the current precision, and
    whether ``x`` is an interval (an arb ball of positive radius)."""
    if isinstance(x, arb):
        if not x.is_finite():
            raise ValueError(f"{name} must be a finite ball, got {x}")
        return (lambda: x), not x.is_exact()
    if type(x) is float:
        if not math.isfinite(x):
            raise ValueError(f"{name} must be a finite real number, got {x!r}")
        return (lambda: arb(x)), False
    ex, _inexact = exact_number(x, name)
    if isinstance(ex, Fraction):
        return (lambda: arb_exact(ex)), False
    return (lambda: _arb_sympy(ex)), False


def _exact_sign(v):
    """Sign of an exact number (Fraction or SymPy), decided exactly or in Arb."""
    if isinstance(v, Fraction):
        return (v > 0) - (v < 0)
    if v.is_zero:
        return 0
    if v.is_positive:
        return 1
    if v.is_negative:
        return -1
    for prec in (64, 256, 1024, 4096):
        with arb_precision(prec):
            b = _arb_sympy(v)
            if b > 0:
                return 1
            if b < 0:
                return -1
    raise ValueError(f"cannot decide the sign of a - c = {v}")


def _ev(ctx, v):
    return arb_exact(v)


def slit_arb_coefficients(slit, bk):
    """:class:`numeric.slits.coefficients.SlitCoefficients` of ``slit`` as balls of ``bk``
    (cached per precision on the slit)."""
    key = ("arb", bk.precision, slit._force_general)
    cf = slit._cache.get(key)
    if cf is None:
        mobius = slit.is_mobius and not slit._force_general
        m_ge_p = None if mobius else _exact_sign(slit._a_minus_c) <= 0
        raw = mp_coefficients(bk, slit.lengths, slit.K, slit.planar, mobius,
                              slit._a_minus_c, slit._a_minus_d, ev=_ev, m_ge_p=m_ge_p)
        cf = for_backend(bk, raw)
        if mobius:
            cf.h1n = arb(1) / 2  # h1/N0 = P/(2P) exactly (eq:sp-gei-para)
        if len(slit._cache) > 256:
            slit._cache.clear()
        slit._cache[key] = cf
    return cf


# ------------------------------------------------------------------ accuracy, driver
def accurate(r, digits):
    """Radius of ``r`` meets ``digits``: relative <= 10^-digits, or absolute <= 10^-2digits."""
    if not r.is_finite():
        return False
    if r.rel_accuracy_bits() >= digits * _LOG2_10:
        return True
    return r.rad() <= arb(10) ** (-2 * digits)


def _adaptive(evaluate, digits, interval, what):
    """Run ``evaluate(prec)`` at doubling precisions until the ball is accurate (points) or
    finite (intervals); ``what()`` describes the call for the error message.  The global
    ``flint.ctx.prec`` is set here and restored in a ``finally`` clause."""
    prec = start_bits(digits)
    reason = ""
    last = prec
    for _ in range(MAX_DOUBLINGS + 1):
        old = ctx.prec
        try:
            ctx.prec = prec
            r = evaluate(prec)
        except UndecidableBranch as err:
            reason = f" ({err})"
        else:
            if (r.is_finite() if interval else accurate(r, digits)):
                return r
            reason = f" (ball {r.str(5, radius=True)})" if r.is_finite() else \
                " (the enclosure is not finite)"
        finally:
            ctx.prec = old
        last = prec
        prec *= 2
    raise ValueError(f"{what()}: no enclosure to {digits} digits up to {last} bits of "
                     f"working precision{reason}")


def _range(f, X, monotone, depth=6):
    """Range enclosure of f over the ball X.

    ``monotone`` (f is monotone on the domain, a lemma of the caller): the hull of f at the
    two end points of X, which is the exact range up to rounding.  Otherwise the natural
    interval extension f(X), on halves of X (down to ``depth`` bisections) where the ball of
    X is too wide for a branch or a finite result."""
    lo, hi = arb(X.lower()), arb(X.upper())
    if monotone:
        return f(lo).union(f(hi))
    try:
        r = f(X)
        if r.is_finite():
            return r
    except UndecidableBranch:
        if depth <= 0:
            raise
    if depth <= 0:
        return r
    mid = arb(X.mid())
    return _range(f, lo.union(mid), False, depth - 1).union(
        _range(f, mid.union(hi), False, depth - 1))


# ------------------------------------------------------------------ slit
def _slit_eval(bk, cf, X, order):
    """gbar (order 0), gbar' (1), gbar'' (2) at the ball X (inside the domain)."""
    u, v, dU = _k.slit_inputs(bk, cf, X)
    if order == 0:
        return _k.w(bk, cf, u, v, dU) - 1
    r = _k.jet(bk, cf, u, v, dU, order)[order]
    return -r if order == 1 else r


def _check_in(X, lo, hi, x):
    """X inside [lo, hi] for certain; OutsideDomain if certainly (partly) outside."""
    if X >= lo and X <= hi:
        return
    what = f"x = {_show(x)}"
    if X < lo or X > hi:
        raise OutsideDomain(f"{what} outside the feasible domain")
    xl, xh = arb(X.lower()), arb(X.upper())
    if not X.is_exact() and (xl < lo or xh > hi):
        raise OutsideDomain(f"{what}: the interval extends beyond the feasible domain "
                            "(it straddles a domain end)")
    raise UndecidableBranch("cannot decide whether the point lies in the feasible domain")


def enclose_slit(slit, name, x, digits=30):
    """Ball containing ``name`` (gbar, gbar_prime, gbar_second) of ``slit`` at the exact x
    (or its range over an ``arb`` interval x); see the module doc."""
    if name not in SLIT_NAMES:
        raise ValueError(f"name must be one of {', '.join(SLIT_NAMES)}, got {name!r}")
    digits = _digits(digits)
    order = SLIT_NAMES.index(name)
    src, interval = _x_source(x, "x = cos(alpha)")
    what = lambda: f"{name} of {slit!r} at x = {_show(x)}"  # noqa: E731

    def evaluate(prec):
        bk = arb_backend(prec)
        cf = slit_arb_coefficients(slit, bk)
        X = src()
        lo = 1 - cf.U  # far end x_lo of the slit domain
        try:
            _check_in(X, lo, bk.one, x)
        except OutsideDomain as err:
            raise OutsideDomain(f"{err}: [{lo.str(12, radius=False)}, 1] of {slit!r}") \
                from None
        if not interval:
            r = _slit_eval(bk, cf, X, order)
            if order and not r.is_finite() and _at_exact_end(bk, cf, X):
                raise OutsideDomain(f"{name} diverges at the far domain end x = {_show(x)} "
                                    "(alpha or gamma = pi)")
            return r
        # gbar is decreasing (gbar' = -w' < 0) and gbar' increasing (gbar'' = w'' >= 0)
        return _range(lambda z: _slit_eval(bk, cf, z, order), X, order < 2)
    return _adaptive(evaluate, digits, interval, what)


def _at_exact_end(bk, cf, X):
    u, v, dU = _k.slit_inputs(bk, cf, X)
    q = bk.max0(v * cf.qbn * dU)
    return q.is_zero()


def _show(x):
    if isinstance(x, arb):
        return x.str(12, radius=True)
    return show_number(x)


# ------------------------------------------------------------------ loop
def loop_arb_data(loop, bk):
    """(coefficients C4 first, ball of t_r = c_r + 1, ball of c_r) of ``loop`` at ``bk``
    (cached per precision on the loop)."""
    key = ("arb", bk.precision)
    hit = loop._cache.get(key)
    if hit is None:
        cfs = [slit_arb_coefficients(s, bk) for s in loop.slits[::-1]]
        tr = _arb_tr(bk, cfs, loop._cf_float)
        hit = loop._cache[key] = (cfs, tr, tr - 1)
    return hit


def _float_root(cfs_f, j, hi):
    """Float64 root of u_j(t) = U_j in [0, hi] (start of the certified Newton)."""
    bk = FLOAT64_SCALAR
    Uj = cfs_f[j].U

    def fun(t):
        u, du = _k.chain_u_at(bk, cfs_f, t, j)
        return u - Uj, du
    try:
        return float(solve_increasing(fun, 0.0, hi, 4e-16))
    except (ValueError, ZeroDivisionError, OverflowError):
        return hi


def _arb_tr(bk, cfs, cfs_f):
    """Ball of t_r: the smallest t at which some u_j(t) = U_j (or t = U_4), certified."""
    T = cfs[0].U
    hi_f = float(cfs_f[0].U)
    for j in range(1, 4):
        Uj = cfs[j].U
        uj = T
        for cf in cfs[:j]:  # values only: no derivative at the end of C4
            uj = _k.w(bk, cf, uj)
        if uj <= Uj:
            continue
        if not uj > Uj:
            raise UndecidableBranch("two slits of the loop reach their domain ends at the "
                                    "same state (or too close to tell)")
        guess = _float_root(cfs_f, j, hi_f)
        T = _increasing_root(bk, lambda t, j=j: _k.chain_u_at(bk, cfs, t, j), Uj, T, guess)
        hi_f = guess
    return T


def _increasing_root(bk, fun, target, T, guess):
    """Certified ball of the root of the convex increasing fun(t)[0] = target in [0, T]
    (fun returns (value, derivative)): Newton on midpoints from the right, then the interval
    Newton test N(X) = m - (f(m) - target)/f'(X) within X."""
    t = bk.convert(guess)
    if not (0 < t < T):
        t = (T.lower() + T.upper()) / 2 if not T.is_exact() else T
        t = t.mid()
    for _ in range(200):
        f0, f1 = fun(t)
        step = ((f0 - target) / f1).mid()
        tn = (t - step).mid()
        if abs(step) <= abs(tn) * bk.eps * 16 or tn == t:
            t = tn
            break
        t = tn
    rad = abs(t) * bk.eps * 1024 + bk.eps
    for _ in range(8):
        X = arb(t, rad.upper())
        f0 = fun(t)[0] - target
        d = fun(X)[1]
        if d.is_finite() and d > 0:
            N = t - f0 / d
            if X.contains(N):
                return N
        rad = rad * 256
    raise UndecidableBranch("the end c_r of the loop domain could not be certified")


def _loop_eval(bk, cfs, X, order):
    t, v0, dU0 = _k.chain_inputs(bk, cfs[0], X)
    if order == 0:
        return _k.chain_value(bk, cfs, t, v0, dU0) - 1
    return _k.chain_jet(bk, cfs, t, v0, dU0, order=order)[order]


def enclose_loop(loop, x, digits=30, order=0):
    """Ball containing g (order 0), g' (1) or g'' (2) of ``loop`` at the exact x (or the
    range over an ``arb`` interval x); see the module doc."""
    if isinstance(order, bool) or order not in (0, 1, 2):
        raise ValueError(f"order must be 0, 1 or 2, got {order!r}")
    order = int(order)
    digits = _digits(digits)
    src, interval = _x_source(x, "x = cos(beta_1)")
    what = lambda: f"order-{order} loop value of {loop!r} at x = {_show(x)}"  # noqa: E731

    def evaluate(prec):
        bk = arb_backend(prec)
        cfs, tr, cr = loop_arb_data(loop, bk)
        X = src()
        try:
            _check_in(X, _MINUS_ONE, cr, x)
        except OutsideDomain as err:
            raise OutsideDomain(f"{err}: [-1, c_r = {cr.str(12, radius=False)}] of the "
                                "loop") from None
        if not interval:
            return _loop_eval(bk, cfs, X, order)
        # g is increasing (g' = prod w_i' > 0) and g' increasing (g'' >= 0, convexity)
        return _range(lambda z: _loop_eval(bk, cfs, z, order), X, order < 2)
    return _adaptive(evaluate, digits, interval, what)
