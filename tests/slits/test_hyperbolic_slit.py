"""``Slit`` and ``Loop`` on a hyperbolic sheet (K < 0) against the hyperboloid construction.

The closed forms of numeric.slits (continued analytically in K: sinh/cosh for K < 0) are
compared with numeric.slits.reference_hyperbolic, which places the void on the hyperboloid
and measures its angle (no closed form): values to 40 digits, derivatives inside the certified
balls of its arb_series run, the loop against the chain of the reference (cos(beta_i) =
gbar_i(-cos(beta_{i+1})), the rule of tests/slits/test_loop.py), and float64 near K = 0-.
"""
from __future__ import annotations

from fractions import Fraction as Fr

import mpmath
import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from numeric import Loop, Slit
from numeric.input.precision import working
from numeric.slits.reference import reference_gbar
from numeric.slits.reference_hyperbolic import (convex_voids, enclose_hyperbolic_gbar,
                                                hyperbolic_gbar)


def _convex_voids(n, seed, K, top=Fr(3, 2)):
    gen = convex_voids(seed, K, top, side_grid=(5, 100), x_max=Fr(4, 5))
    return [next(gen) for _ in range(n)]


@pytest.mark.parametrize("K", [-1, Fr(-1, 4), -3])
def test_gbar_matches_the_hyperboloid_to_40_digits(K):
    for a, b, c, d, x in _convex_voids(12, 11, K):
        got = Slit(a, b, c, d, K=K).gbar(x, dps=45)
        ref = hyperbolic_gbar(a, b, c, d, K, x, dps=45)
        with working(50) as ctx:
            assert abs(ctx.mpf(got) - ctx.mpf(ref)) <= ctx.mpf(10) ** -40


def test_mobius_slits_match_too():
    for a, b in ((Fr(1, 2), Fr(3, 5)), (Fr(6, 5), Fr(1, 3))):
        s = Slit(a, b, a, b, K=-1)
        assert s.is_mobius
        for x in (Fr(-1, 2), Fr(1, 5), Fr(9, 10)):
            with working(50) as ctx:
                assert abs(ctx.mpf(s.gbar(x, dps=45))
                           - ctx.mpf(hyperbolic_gbar(a, b, a, b, -1, x, dps=45))) < 1e-40


@pytest.mark.parametrize("K", [-1, Fr(-1, 4), -3])
def test_mobius_loop_closed_form_matches_the_hyperboloid_chain(K):
    """eq:sp-para-loop continued to K < 0 (cosh^2, P_i - Q_i = sinh sinh) against four
    hyperboloid voids chained, cos(beta_i) = gbar_i(-cos(beta_{i+1})), at 45 digits."""
    from numeric.slits.mobius import mobius_loop, mobius_pq

    pairs = [(Fr(1, 2), Fr(3, 10)), (Fr(2, 5), Fr(9, 20)), (Fr(3, 5), Fr(1, 5)),
             (Fr(7, 20), Fr(1, 2))]
    for x in (Fr(-99, 100), Fr(-2, 5), Fr(1, 10), Fr(7, 10), Fr(9999, 10000)):
        with working(60) as ctx:
            y = ctx.mpf(x.numerator) / x.denominator
            for a, b in pairs[::-1]:
                y = ctx.mpf(hyperbolic_gbar(a, b, a, b, K, -y, dps=50))
            assert abs(ctx.mpf(mobius_loop(pairs, K, x, dps=45)) - y) < ctx.mpf(10) ** -40
    # the states stay the compact ones, +-1, and -1 is now repelling: g'(-1) = P/Q > 1
    P, Q, D = mobius_pq(pairs, K, dps=40)
    assert D > 0 and P > Q
    loop = Loop([Slit(a, b, a, b, K=K) for a, b in pairs])
    assert loop.compatible_states() == [-1.0, 1.0]
    with working(40) as ctx:
        P, Q, D = ctx.mpf(P), ctx.mpf(Q), ctx.mpf(D)
        assert abs(ctx.mpf(loop.slope_at_compact(30)) - P / Q) < ctx.mpf(10) ** -28
        assert abs(P - Q - D) < ctx.mpf(10) ** -38
    xs = np.linspace(-1, 1, 9)
    assert np.max(np.abs(mobius_loop([(float(a), float(b)) for a, b in pairs], float(K), xs)
                         - loop(xs))) < 1e-14


@settings(max_examples=30, deadline=None)
@given(st.floats(-30, -3), st.floats(-1.0, 1.0))
@example(-3.0, 0.0)
def test_mobius_loop_is_continuous_through_k_zero(log_eps, x):
    """float64 on either side of the plane: g^e(x) - x = O(K) with the same coefficient
    -(1/2) sum a_i b_i (1 - x^2) (eq:gcosbeta1) from above and below."""
    from numeric.slits.mobius import mobius_loop

    eps = 10.0 ** log_eps
    pairs = [(0.5, 0.3), (0.4, 0.45), (0.6, 0.2), (0.35, 0.5)]
    lead = -0.5 * sum(a * b for a, b in pairs) * (1 - x * x)
    for K in (eps, -eps):
        got = mobius_loop(pairs, K, x) - x
        assert abs(got - lead * K) <= 4e-16 + 2 * abs(K) ** 2 + abs(lead * K) * 1e-12


def test_derivatives_lie_in_the_certified_balls():
    from flint import arb

    for a, b, c, d, x in _convex_voids(8, 12, -1):
        s = Slit(a, b, c, d, K=-1)
        _, g1, g2 = enclose_hyperbolic_gbar(a, b, c, d, -1, x, digits=30)
        for ball, val in ((g1, s.gbar_prime(x, dps=35)), (g2, s.gbar_second(x, dps=35))):
            assert ball.overlaps(arb(mpmath.nstr(val, 35), "1e-32"))
        # the package's own certified path (Slit.enclose) on the same slit
        assert s.enclose("gbar_second", x, digits=20).overlaps(g2)


def test_loop_matches_the_reference_chain():
    sides = [(0.3, 0.5, 0.4, 0.4), (0.4, 0.35, 0.3, 0.45), (0.25, 0.6, 0.35, 0.5),
             (0.5, 0.45, 0.5, 0.45)]
    loop = Loop([Slit(*s, K=-1) for s in sides])
    lo, hi = loop.domain()
    for x in np.linspace(lo, hi, 7)[1:-1]:
        y = float(x)
        with working(60) as ctx:
            y = ctx.mpf(y)
            for s in loop.slits[::-1]:            # the sides as stored (d snapped exactly)
                y = ctx.mpf(hyperbolic_gbar(*s.values(60)[:4], -1, -y, dps=45))
            assert abs(ctx.mpf(loop(float(x), dps=45)) - y) < 1e-38


@settings(max_examples=40, deadline=None)
@given(st.floats(1e-30, 1e-3), st.floats(-0.99, 0.99))
def test_float64_keeps_its_digits_as_k_goes_to_zero_from_below(eps, x):
    a, b, c, d = 0.5, 0.6, 0.7, 0.4
    neg = Slit(a, b, c, d, K=-eps)
    f = float(neg.gbar(x))
    m = neg.gbar(x, dps=30)
    assert abs(f - float(m)) <= 4e-16 * max(1, abs(f))
    # and the limit from both sides is the plane's value, with slopes of opposite sign
    p = float(Slit(a, b, c, d, K=0).gbar(x))
    s = float(Slit(a, b, c, d, K=eps).gbar(x))
    assert abs(f - p) <= 10 * eps + 4e-16 and abs(s - p) <= 10 * eps + 4e-16
    assert abs((f + s) / 2 - p) <= 10 * eps * eps + 1e-15          # the odd part cancels


def test_continuous_with_the_sphere_and_the_plane_at_60_digits():
    a, b, c, d, x = Fr(1, 2), Fr(3, 5), Fr(7, 10), Fr(2, 5), Fr(1, 5)
    eps = Fr(1, 10**20)
    h = Slit(a, b, c, d, K=-eps).gbar(x, dps=60)
    p = reference_gbar(a, b, c, d, 0, x, dps=60)
    s = reference_gbar(a, b, c, d, eps, x, dps=60)
    with working(60) as ctx:
        h, p, s = ctx.mpf(h), ctx.mpf(p), ctx.mpf(s)
        assert abs((h + s) / 2 - p) < ctx.mpf(10) ** -38        # O(K^2)
        assert 0 < abs(h - p) * 10**20 < 1                       # O(K), nonzero


def test_negative_k_is_accepted_and_named_in_errors():
    with pytest.raises(ValueError, match="closure"):
        Slit(0.5, 0.6, 0.7, 0.5, K=-1)
    with pytest.raises(ValueError, match="side a"):
        Slit(-0.5, 0.6, 0.7, 0.4, K=-1)
    assert Slit(0.5, 0.6, 0.7, 0.4, K=-1).hyperbolic
    assert not Slit(0.5, 0.6, 0.7, 0.4, K=1).hyperbolic


#: a loop of four K = -1/2 slits with three compatible states, from a random search of loops
#: (sides (a, b, c), d = a + b - c); its states are checked against the hyperboloid chain
THREE_STATE_SIDES = [(0.72384, 0.55975, 0.72421), (0.55458, 0.99900, 1.14859),
                     (0.92838, 0.94726, 0.56240), (0.20968, 1.03355, 0.62035)]


def _reference_mismatch(loop, x, dps=40):
    """g(x) - x from the hyperboloid construction, slit after slit (no closed form)."""
    with working(dps + 10) as ctx:
        y = ctx.mpf(x)
        for s in loop.slits[::-1]:
            y = ctx.mpf(hyperbolic_gbar(*s.values(dps + 10)[:4], s.K, -y, dps=dps + 5))
        return y - ctx.mpf(x)


def test_hyperbolic_loop_has_three_states_found_and_certified():
    """K < 0: no convexity shortcut.  The grid search finds three states, the mpmath polish
    and the certified balls (every other box excluded, no lemma) agree with it, and at each
    state the hyperboloid chain gives g(x) = x (40 digits) with a sign change across it."""
    loop = Loop([Slit(a, b, c, a + b - c, K=-0.5) for a, b, c in THREE_STATE_SIDES])
    fl = loop.compatible_states()
    mp30 = loop.compatible_states(dps=30)
    cert = loop.compatible_states(certify=True, digits=25)
    assert len(fl) == len(mp30) == len(cert) == 3
    assert cert.certificate["lemma"] is None and cert.certificate["boxes"]
    for f, m, c in zip(fl, mp30, cert):
        assert abs(f - float(m)) < 1e-13
        assert c.contains(mpmath.mpf(m)) or abs(float(c.mid()) - float(m)) < 1e-28
    for m in mp30[1:]:
        assert abs(_reference_mismatch(loop, m)) < 1e-27
        d = mpmath.mpf("1e-6")
        assert _reference_mismatch(loop, m - d) * _reference_mismatch(loop, m + d) < 0
