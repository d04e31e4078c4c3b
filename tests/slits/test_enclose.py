"""numeric.slits.enclose: certified Arb enclosures of gbar, gbar', gbar'' and g, g', g''.

Every ball is compared with a value computed another way: the independent 3D-vector reference
slit (numeric.slits.reference through numeric.tools.check_refs, derivatives by mpmath.diff)
at 60 digits, or the mpmath path of the loop at 70 digits.  A reference carries its own error
(about 10^-55 relative), so "contains" is checked as "overlaps the reference widened by that
error"; the radius requirement is checked on the ball itself.  Points come from the shared
strategies of tests/strategies.py (K = 0, tiny K, K near its maximum; x at and near both ends;
kites, rhombi, thin, near-pi and nearly-Moebius slits) plus explicit extremes.
"""
import math
from fractions import Fraction

import mpmath
import pytest
import sympy as sp
from flint import arb, ctx
from hypothesis import example, given, settings

import tests.strategies as S
from numeric.slits.loop import Loop
from numeric.slits.slit import Slit
from numeric.tools.check import ref_slit

NAMES = ("gbar", "gbar_prime", "gbar_second")
SLIT_REF_DPS = 60
LOOP_REF_DPS = 70
#: an unusual caller precision: every call must leave it unchanged
CALLER_PREC = 77


def _ball(ref, rel):
    """The reference value as a ball of its own error (``rel`` relative, absolute below 1)."""
    with mpmath.workdps(90):
        return arb(mpmath.nstr(ref, 85), float(rel * max(1, abs(ref))))


def _meets(r, digits):
    """Radius requirement of Slit.enclose / Loop.enclose: relative 10^-digits, or absolute
    10^-2digits for a value near zero."""
    with mpmath.workdps(60):
        rad = mpmath.mpf(r.rad().str(30, radius=False))
        mid = abs(mpmath.mpf(r.mid().str(40, radius=False)))
        return rad <= mpmath.mpf(10) ** -digits * mid or rad <= mpmath.mpf(10) ** (-2 * digits)


def _call(f, *a, **kw):
    """f(*a, **kw) with the caller's precision set to CALLER_PREC; checks it is restored."""
    old = ctx.prec
    ctx.prec = CALLER_PREC
    try:
        out = f(*a, **kw)
        assert ctx.prec == CALLER_PREC
        return out
    finally:
        assert ctx.prec == CALLER_PREC
        ctx.prec = old


THIN = S.SlitParams(a=0.99999999999999, b=9.992007221626409e-15, c=9.992007221626409e-15,
                    d=0.99999999999999, K=0.0, tag="long/K-zero")
NEAR_PI = S.SlitParams(a=0.99, b=0.010000000000000009, c=9.992007221626409e-15,
                       d=0.99999999999999, K=9.86960440106962, tag="near_pi/K-near_max")
TINY_K = S.SlitParams(a=0.5, b=0.4, c=0.45, d=0.45, K=1e-30, tag="generic/K-tiny")


@settings(max_examples=30, deadline=None)
@example(S.SlitPoint(slit=THIN, x=1.0, tag="thin, compact end"))
@example(S.SlitPoint(slit=NEAR_PI, x=0.9802139832076053, tag="a+b near pi/sqrt K, near x_lo"))
@example(S.SlitPoint(slit=TINY_K, x=1.0, tag="K = 1e-30, compact"))
@example(S.SlitPoint(slit=TINY_K, x=-0.5999999999, tag="K = 1e-30, near x_lo"))
@given(S.slit_points())
def test_slit_enclosures_contain_the_3d_reference(p):
    """gbar, gbar', gbar'' balls at 30 digits contain the 60-digit 3D reference and meet the
    radius; the caller's flint precision is unchanged."""
    s = Slit(*p.slit.args)
    for n, name in enumerate(NAMES):
        r = _call(s.enclose, name, p.x, digits=30)
        ref = ref_slit(p.slit, p.x, n, SLIT_REF_DPS)
        assert r.overlaps(_ball(ref, 1e-50)), (name, p, r, ref)
        assert _meets(r, 30), (name, p, r)


@settings(max_examples=10, deadline=None)
@given(S.loop_points())
def test_loop_enclosures_contain_the_mpmath_path(lp):
    """g, g', g'' balls at 30 digits contain the mpmath chain at 70 digits (which keeps 70 -
    log10(1/delta) digits near c_r, numeric.slits.loop) and meet the radius."""
    loop = Loop([Slit(*s.args) for s in lp.loop.slits])
    for order in (0, 1, 2):
        r = _call(loop.enclose, lp.x, digits=30, order=order)
        ref = loop(lp.x, dps=LOOP_REF_DPS) if order == 0 else \
            loop.derivative(lp.x, order, dps=LOOP_REF_DPS)
        assert r.overlaps(_ball(ref, 1e-45)), (order, lp, r, ref)
        assert _meets(r, 30), (order, lp, r)


LOOP = [(0.34, 0.62, 0.32, 0.64), (0.47, 0.41, 0.4, 0.48), (0.56, 0.59, 0.55, 0.6),
        (0.42, 0.3, 0.35, 0.37)]


def test_loop_extremes_and_digits():
    """x = -1 (exact: g(-1) = -1, the compact limit g'(-1) = rho(0)), x near c_r (branch
    point), and 15 / 100 digits, against the mpmath chain at 120 digits."""
    loop = Loop(LOOP, K=1)
    _lo, cr = loop.domain()
    r = _call(loop.enclose, -1.0)
    assert r.is_exact() and r == -1  # F(0) = 0 exactly
    for x, digits in ((-1.0, 100), (cr - 1e-12, 30), (0.0, 15), (0.1, 100)):
        for order in (0, 1, 2):
            r = _call(loop.enclose, x, digits=digits, order=order)
            ref = loop(x, dps=120) if order == 0 else loop.derivative(x, order, dps=120)
            assert r.overlaps(_ball(ref, 1e-100)), (x, order, r, ref)
            assert _meets(r, digits)


def test_exact_inputs_are_enclosed_exactly():
    """SymPy pi/7, the string "pi/7" and a Fraction: the ball contains the mpmath value at 80
    digits of the same exact input (an inexact pi/7 would miss it at this radius)."""
    s = Slit(0.5, 0.4, 0.45, 0.45, K=1)
    for x in (sp.pi / 7, "pi/7", Fraction(3, 7), sp.sqrt(2) / 3):
        for name in NAMES:
            r = s.enclose(name, x, digits=50)
            ref = getattr(s, name)(x, dps=80)
            assert r.overlaps(_ball(ref, 1e-75)), (x, name)
            assert _meets(r, 50)
    # sides given exactly (SymPy) are enclosed exactly too
    e = Slit(sp.pi / 6, sp.pi / 8, sp.pi / 7, sp.pi / 6 + sp.pi / 8 - sp.pi / 7, K=1)
    r = e.enclose("gbar", 0.25, digits=40)
    assert r.overlaps(_ball(e.gbar(0.25, dps=70), 1e-65))


def test_interval_input_encloses_sampled_values():
    """An arb X of positive radius gives a ball containing f at sampled points of X (mpmath
    at 40 digits), for slits and the loop."""
    s = Slit(0.5, 0.4, 0.45, 0.45, K=1)
    lo, _ = s.domain()
    for X in (arb(0.3, 0.05), arb(0.96, 0.03), arb(lo + 0.02, 0.01)):
        pts = [float((X.mid() + k * X.rad() / 4).mid()) for k in range(-4, 5)]
        for name in NAMES:
            r = _call(s.enclose, name, X)
            for x in pts:
                assert r.overlaps(_ball(getattr(s, name)(x, dps=40), 1e-35)), (X, name, x)
    loop = Loop(LOOP, K=1)
    for X in (arb(0.0, 0.1), arb(-0.9, 0.09), arb(0.2, 0.05)):
        pts = [float((X.mid() + k * X.rad() / 4).mid()) for k in range(-4, 5)]
        for order in (0, 1, 2):
            r = _call(loop.enclose, X, order=order)
            for x in pts:
                v = loop(x, dps=40) if order == 0 else loop.derivative(x, order, dps=40)
                assert r.overlaps(_ball(v, 1e-35)), (X, order, x)


def test_bad_input_raises_value_error_and_keeps_the_precision():
    s = Slit(0.5, 0.4, 0.45, 0.45, K=1)
    lo, _ = s.domain()
    loop = Loop(LOOP, K=1)
    _l, cr = loop.domain()
    bad = [
        (s.enclose, ("gbar", 1.5), {}),                       # outside [x_lo, 1]
        (s.enclose, ("gbar", lo - 1e-3), {}),
        (s.enclose, ("gbar", arb(1.0, 0.01)), {}),            # straddles the compact end
        (s.enclose, ("gbar", arb(lo, 0.01)), {}),             # straddles x_lo
        (s.enclose, ("angles", 0.3), {}),                     # not an enclosed function
        (s.enclose, ("gbar", 0.3), {"digits": 0}),
        (s.enclose, ("gbar", 0.3), {"digits": 2.5}),
        (s.enclose, ("gbar", "1/0"), {}),
        (s.enclose, ("gbar", None), {}),
        (s.enclose, ("gbar", math.nan), {}),
        (loop.enclose, (cr + 1e-6,), {}),
        (loop.enclose, (-1.0 - 1e-9,), {}),
        (loop.enclose, (arb(cr, 1e-3),), {}),
        (loop.enclose, (0.0,), {"order": 3}),
        (loop.enclose, (0.0,), {"order": True}),
    ]
    for f, a, kw in bad:
        with pytest.raises(ValueError):
            _call(f, *a, **kw)


def test_derivative_at_the_alpha_pi_end_is_reported():
    """At the exact end alpha = pi (x = -1 for a slit with m >= p) q = 0 exactly: gbar is
    finite (enclosed), gbar' = -inf is reported as a ValueError naming the end."""
    s = Slit(0.3, 0.5, 0.45, 0.35, K=1)   # a < c: m >= p, domain [-1, 1]
    assert s.domain()[0] == -1.0
    r = s.enclose("gbar", -1.0)
    assert r.overlaps(_ball(ref_slit(S.SlitParams(0.3, 0.5, 0.45, 0.35, 1), -1.0, 0, 60), 1e-50))
    with pytest.raises(ValueError, match="diverges"):
        _call(s.enclose, "gbar_prime", -1.0)
