"""The hyperboloid slit (numeric.slits.reference_hyperbolic) against independent references.

References: the hyperbolic laws of cosines (cosh e = cosh a cosh d - sinh a sinh d cos(alpha) for
the diagonal X1 X2, then the two angles at X1 of the triangles F2 X1 X2 and X2 X1 F1), written
here from the textbook formulas and not from the module; mpmath.diff of that closed form for
the derivatives; the planar and spherical references (numeric.slits.reference) as K -> 0.
"""
from __future__ import annotations

import math
from fractions import Fraction as Fr

import mpmath
import pytest

from numeric.slits.reference import reference_gbar
from numeric.slits.reference_hyperbolic import (HyperbolicDomainError, convex_voids,
                                                enclose_hyperbolic_gbar, hyperbolic_gbar,
                                                hyperbolic_points)


def _q(ctx, v):
    v = Fr(v)
    return ctx.mpf(v.numerator) / v.denominator


def _cosine_rule_gbar(ctx, a, b, c, d, K, x):
    """cos(beta) by the hyperbolic laws of cosines (scaled sides), in ``ctx``."""
    r = ctx.sqrt(-_q(ctx, K))
    A, B, C, D = (_q(ctx, v) * r for v in (a, b, c, d))
    ce = ctx.cosh(A) * ctx.cosh(D) - ctx.sinh(A) * ctx.sinh(D) * x
    e = ctx.acosh(ce)
    cb1 = (ctx.cosh(A) * ce - ctx.cosh(D)) / (ctx.sinh(A) * ctx.sinh(e))
    cb2 = (ctx.cosh(B) * ce - ctx.cosh(C)) / (ctx.sinh(B) * ctx.sinh(e))
    return cb1 * cb2 - ctx.sqrt(1 - cb1**2) * ctx.sqrt(1 - cb2**2)


def _voids(n, seed, top=Fr(3, 2), K=-1):
    gen = convex_voids(seed, K, top, side_grid=(5, 100), x_max=Fr(4, 5))
    return [next(gen) for _ in range(n)]


@pytest.mark.parametrize("K", [-1, Fr(-1, 3), -4])
def test_gbar_matches_the_laws_of_cosines_to_40_digits(K):
    ctx = mpmath.MPContext()
    ctx.dps = 60
    for a, b, c, d, x in _voids(15, 1, K=K):
        ref = _cosine_rule_gbar(ctx, a, b, c, d, K, _q(ctx, x))
        got = hyperbolic_gbar(a, b, c, d, K, x, dps=45)
        assert abs(ctx.mpf(got) - ref) <= ctx.mpf(10) ** -40 * max(1, abs(ref))


def test_points_lie_on_the_hyperboloid_with_the_given_sides():
    ctx = mpmath.MPContext()
    ctx.dps = 50
    K = Fr(-1, 2)
    for a, b, c, d, x in _voids(8, 2, K=K):
        pts = [[ctx.mpf(v) for v in p] for p in hyperbolic_points(a, b, c, d, K, x, dps=45)]

        def m(p, q):
            return p[0] * q[0] + p[1] * q[1] - p[2] * q[2]

        for p in pts:
            assert abs(m(p, p) - 1 / _q(ctx, K)) < ctx.mpf(10) ** -40
        F2, X1, F1, X2 = pts
        r = ctx.sqrt(-_q(ctx, K))
        for (p, q), side in (((F2, X1), a), ((X1, F1), b), ((F1, X2), c), ((X2, F2), d)):
            # on <p, p> = 1/K: cosh(sqrt(-K) dist) = K <p, q>
            dist = ctx.acosh(_q(ctx, K) * m(p, q)) / r
            assert abs(dist - _q(ctx, side)) < ctx.mpf(10) ** -38


def test_certified_derivatives_contain_the_closed_form_values():
    from flint import arb

    ctx = mpmath.MPContext()
    ctx.dps = 60
    for a, b, c, d, x in _voids(6, 3):
        f = lambda t: _cosine_rule_gbar(ctx, a, b, c, d, -1, t)  # noqa: E731
        x0 = _q(ctx, x)
        want = (f(x0), ctx.diff(f, x0, 1), ctx.diff(f, x0, 2))
        got = enclose_hyperbolic_gbar(a, b, c, d, -1, x, digits=25)
        for ball, w in zip(got, want):
            assert ball.rad() < 1e-24 * max(1, abs(float(w)))
            assert ball.overlaps(arb(ctx.nstr(w, 45), "1e-35"))


def test_the_witness_changes_sign_with_the_curvature():
    w = ("1/2", "3/5", "7/10", "2/5")
    assert enclose_hyperbolic_gbar(*w, -1, "1/5")[2] < 0
    assert enclose_hyperbolic_gbar(*w, Fr(-1, 10), "1/5")[2] > 0
    # the spherical side, from the 3D-vector reference (central second difference at 40 digits)
    ctx = mpmath.MPContext()
    ctx.dps = 40
    h = ctx.mpf(10) ** -10
    f = lambda t: ctx.mpf(reference_gbar(*w, 1, t, dps=40))  # noqa: E731
    x0 = ctx.mpf(1) / 5
    assert (f(x0 + h) - 2 * f(x0) + f(x0 - h)) / h**2 > 0.1


@pytest.mark.parametrize("eps", [1e-8, 1e-12])
def test_continuous_through_zero_curvature(eps):
    a, b, c, d, x = 0.5, 0.6, 0.7, 0.4, 0.2
    h = float(hyperbolic_gbar(a, b, c, d, -eps, x, dps=30))
    p = float(reference_gbar(a, b, c, d, 0, x, dps=30))
    s = float(reference_gbar(a, b, c, d, eps, x, dps=30))
    assert abs(h - p) < 10 * eps and abs(s - p) < 10 * eps
    assert abs((h + s) / 2 - p) < 1e-15


def test_bad_input_is_a_clear_value_error():
    w = (0.5, 0.6, 0.7, 0.4)
    with pytest.raises(ValueError, match="curvature K must be negative"):
        hyperbolic_gbar(*w, 1, 0.2)
    with pytest.raises(ValueError, match="side a"):
        hyperbolic_gbar(-0.5, 0.6, 0.7, 0.4, -1, 0.2)
    with pytest.raises(ValueError, match="x = cos"):
        hyperbolic_gbar(*w, -1, 1.5)
    with pytest.raises(ValueError, match="rational"):
        enclose_hyperbolic_gbar(*w, -1, "sqrt(2)/2")
    with pytest.raises(ValueError, match="digits"):
        enclose_hyperbolic_gbar(*w, -1, 0.2, digits=0)
    with pytest.raises(ValueError):
        hyperbolic_gbar(*w, -1, "__import__('os')")
    # no void: a side longer than the other three together
    with pytest.raises(HyperbolicDomainError):
        hyperbolic_gbar(3.0, 0.1, 0.1, 3.0, -1, -0.99)
    assert math.isfinite(float(hyperbolic_gbar(*w, -1, 0.2, dps=15)))
