"""The hyperbolic slit chain (sqk_symbolic.hyperbolic, lemma ``hyperbolic``).

Symbolic: each derivation comes out proved, and its zero tests fail on perturbed formulas
(negative controls).  Numeric: the closed forms are compared with two independent references,
the hyperboloid construction of numeric.slits.reference_hyperbolic (points placed in
Minkowski space, the angle measured; its certified arb_series balls for gbar', gbar'') and the
analytically continued coefficients of numeric.slits (Slit with K < 0).
"""
import random
from fractions import Fraction as Fr

import mpmath
import pytest
import sympy as sp

from numeric.input.precision import working
from numeric.slits.reference_hyperbolic import (HyperbolicDomainError, convex_voids,
                                                enclose_hyperbolic_gbar, hyperbolic_gbar)
from sqk_symbolic import hyperbolic as H
from sqk_symbolic.slit_forms import closed_forms


@pytest.mark.parametrize("name", ["minkowski_lemma", "laws", "chain", "substitution",
                                  "mobius_case"])
def test_derivation_proved(name):
    d = getattr(H, name)()
    assert d.status == "proved", d.lines


def _voids(n, K, seed, top=1):
    gen = convex_voids(random.Random(seed), K, top)
    return [next(gen) for _ in range(n)]


@pytest.mark.parametrize("K", [Fr(-1), Fr(-1, 4), Fr(-3)])
def test_closed_forms_match_the_hyperboloid(K):
    for a, b, c, d, x in _voids(4, K, 11):
        balls = enclose_hyperbolic_gbar(a, b, c, d, K, x, digits=35)
        ref = hyperbolic_gbar(a, b, c, d, K, x, dps=40)
        with working(70) as ctx:
            vals = H.numeric_values(*(ctx.mpf(v.numerator) / v.denominator
                                      for v in (a, b, c, d, K, x)), ctx)
            assert abs(vals[0] - ctx.mpf(ref)) < ctx.mpf(10) ** -38
            for v, ball in zip(vals, balls):
                mid = ctx.mpf(ball.mid().str(50, radius=False))
                rad = ctx.mpf(ball.rad().str(5, radius=False))
                assert abs(v - mid) <= rad + ctx.mpf(10) ** -45 * max(1, abs(mid))


def test_closed_forms_hold_without_a_plus_b_equal_c_plus_d():
    # the chain never uses a + b = c + d: a generic convex void
    pt = (Fr(1, 4), Fr(1, 2), Fr(1, 3), Fr(2, 5), Fr(-2), Fr(3, 5))
    balls = enclose_hyperbolic_gbar(*pt, digits=30)
    with working(60) as ctx:
        vals = H.numeric_values(*(ctx.mpf(v.numerator) / v.denominator for v in pt), ctx)
        for v, ball in zip(vals, balls):
            assert abs(v - ctx.mpf(ball.mid().str(40, radius=False))) < ctx.mpf(10) ** -28


def test_closed_forms_match_the_continued_slit():
    # numeric.slits continues the spherical coefficients to K < 0 (sin -> sinh); independent code
    from numeric import Slit

    for a, b, c, d, x in _voids(3, -1, 5):
        s = Slit(a, b, c, d, K=-1)
        with working(50) as ctx:
            vals = H.numeric_values(*(ctx.mpf(v.numerator) / v.denominator
                                      for v in (a, b, c, d, -1, x)), ctx)
            for name, v in zip(("gbar", "gbar_prime", "gbar_second"), vals):
                got = ctx.mpf(getattr(s, name)(x, dps=30))
                assert abs(got - v) < ctx.mpf(10) ** -25 * max(1, abs(v)), name


def test_exact_values_agree_with_the_walker():
    pt = (Fr(1, 2), Fr(3, 5), Fr(7, 10), Fr(2, 5), Fr(-1), Fr(1, 5))
    exact = H.values(*(sp.Rational(v.numerator, v.denominator) for v in pt))
    with working(30) as ctx:
        num = H.numeric_values(*(ctx.mpf(v.numerator) / v.denominator for v in pt), ctx)
        assert abs(ctx.mpf(str(exact[0].evalf(30))) - num[0]) < ctx.mpf(10) ** -25
    # the witness of hyperbolic.not_convex: gbar'' < 0
    assert num[2] < 0


def test_mobius_voids_are_concave():
    # a = c, b = d: gbar'' < 0 (hyperbolic.mobius), checked against the hyperboloid
    for a, b, x in ((Fr(1, 5), Fr(3, 10), Fr(0)), (Fr(1), Fr(1, 2), Fr(1, 2)),
                    (Fr(2, 5), Fr(2, 5), Fr(-1, 2))):
        g2 = enclose_hyperbolic_gbar(a, b, a, b, -1, x, digits=5)[2]
        assert g2 < 0
        A, B, xm = (mpmath.mpf(v.numerator) / v.denominator for v in (a, b, x))
        p, q = 1 + mpmath.cosh(A) * mpmath.cosh(B), mpmath.sinh(A) * mpmath.sinh(B)
        closed = -2 * q * (mpmath.cosh(A) + mpmath.cosh(B)) ** 2 / (p - q * xm) ** 3
        assert abs(closed - mpmath.mpf(g2.mid().str(20, radius=False))) < 1e-12


def test_sigma_is_exact_and_branch_sensitive():
    f, h = closed_forms(), H.hyperbolic_forms()
    assert H._zero(H.sigma(f["gbar"]) - h["gbar"])
    # negative control: the other branch W -> +W_h does not give the hyperbolic gbar
    wrong = f["gbar"].xreplace({H.W: H.Wh})
    assert not H._zero(H.sigma(wrong) - h["gbar"])
    # the relation c^2 + s^2 - 1 goes to C^2 - S^2 - 1, not C^2 + S^2 - 1
    assert H._zero(H.sigma(H.cA**2 + H.sA**2 - 1) - (H.CA**2 - H.SA**2 - 1))


def test_zero_test_fails_on_a_perturbed_law():
    ta, tb, tc, al, be, ga, s = sp.symbols("t_a t_b t_c alpha beta gamma s", positive=True)
    side, _, _ = H.laws_printed(ta, tb, tc, al, be, ga, s)
    sK = sp.Symbol("k", positive=True)
    sph = sp.cos(tc * sK) - (sp.cos(ta * sK) * sp.cos(tb * sK)
                             + sp.sin(ta * sK) * sp.sin(tb * sK) * sp.cos(ga))
    assert H._zero(sph.xreplace({sK: sp.I * s}) - side)
    flipped = sph + 2 * sp.sin(ta * sK) * sp.sin(tb * sK) * sp.cos(ga)
    assert not H._zero(flipped.xreplace({sK: sp.I * s}) - side)


def test_evaluate_rejects_functions_and_values_check_input():
    with pytest.raises(ValueError):
        H.evaluate(sp.sin(H.x), {H.x: mpmath.mpf(1)})
    with pytest.raises(ValueError):
        H.values(1, 1, 1, 1, 1, 0)          # K must be negative
    with pytest.raises(ValueError):
        H.values(1, 1, 1, 1, -1, 2)         # x outside (-1, 1)


def test_domain_error_is_reported_by_the_reference():
    # a degenerate void (c + b < |a - d| is impossible to close): the reference refuses it
    with pytest.raises(HyperbolicDomainError):
        hyperbolic_gbar(3, Fr(1, 10), Fr(1, 10), Fr(1, 10), -1, Fr(1, 2))


def test_regular_forms_are_exact_and_give_the_sign_of_gbar_second():
    # the scale-free forms of hyperbolic.sufficient_box: Sigma/lam^10 < 0 exactly where
    # gbar'' > 0 (at a convex void), compared with the hyperboloid's certified gbar''
    from sqk_symbolic.void import ddg_bracket_cleared

    reg = H.regular_forms()
    assert reg["ok"]
    u = sp.symbols("u1:9")
    sigma = ddg_bracket_cleared(*u)[0]
    for a, b, c, d, x in _voids(4, -1, 3):
        lam = a + b
        with working(60) as ctx:
            shape = [ctx.mpf(v.numerator) / v.denominator / (ctx.mpf(lam.numerator) / lam.denominator)
                     for v in (a, b, c, d)]
            L = ctx.mpf(lam.numerator) / lam.denominator
            xv = ctx.mpf(x.numerator) / x.denominator
            env = {H.LAM: L, H.x: xv, H.r: ctx.sqrt(1 - xv * xv)}
            for m, s_, k_ in zip(shape, H.SIGMAS, H.KAPPAS):
                env[s_], env[k_] = ctx.sinh(m * L) / L, (ctx.cosh(m * L) - 1) / L**2
            g = H.evaluate(reg["G2"], env)
            assert g > 0
            env[H.W_REG] = ctx.sqrt(g)
            q = [H.evaluate(n, env) / H.evaluate(dd, env) for n, dd in reg["q"]]
            s = H.evaluate(sigma, dict(zip(u, q)))
        g2 = enclose_hyperbolic_gbar(a, b, c, d, -1, x, digits=5)[2]
        assert (s < 0) == bool(g2 > 0)


def test_box_certificate_and_its_negative_control(monkeypatch):
    import proofs.hyperbolic as PH

    assert PH._sufficient_box().status == "proved"
    # the Moebius shape a = c: gbar'' < 0 for lam > 0, the certificate cannot close
    monkeypatch.setattr(PH, "BOX_SHAPE", (Fr(1, 4), Fr(3, 4), Fr(1, 4), Fr(3, 4)))
    monkeypatch.setattr(PH, "BOX_BUDGET", 200)
    assert PH._sufficient_box().status == "failed"
