"""Moebius loop (a_i = c_i, b_i = d_i): sqk_symbolic.mobius against 3D-vector slits."""
import mpmath
import pytest
import sympy as sp
from hypothesis import given, settings

from numeric.slits.reference import reference_gbar
from sqk_symbolic.mobius import (derive_composition, derive_cosbeta_from_area, derive_half_turn,
                                 derive_loop, mobius_PQ, mobius_loop, mobius_map)
from tests.strategies import mobius_loops

X = sp.Symbol("x")


def _chain(pairs, K, x, dps):
    """g_1 o g_2 o g_3 o g_4 (x) measured on 3D-vector slits (numeric/reference.py)."""
    y = x
    for a, b in reversed(pairs):
        y = reference_gbar(a, b, a, b, K, -y, dps=dps)
    return y


def _num(expr, dps):
    with mpmath.workdps(dps):
        return +mpmath.mpf(str(sp.N(expr, dps)))


@pytest.mark.parametrize("pairs, K", [
    ([("0.3", "0.5"), ("0.4", "0.35"), ("0.25", "0.6"), ("0.5", "0.45")], "1"),
    ([("1.1", "0.9"), ("0.7", "1.2"), ("1", "1"), ("0.2", "1.5")], "0.7"),
    ([("0.02", "0.03"), ("0.04", "0.01"), ("0.03", "0.03"), ("0.05", "0.02")], "1e-6"),
])
@pytest.mark.parametrize("x", ["-0.99", "-0.3", "0.5", "0.999"])
def test_loop_matches_3d_slits_to_40_digits(pairs, K, x):
    exact = [(sp.Rational(a), sp.Rational(b)) for a, b in pairs]
    val = _num(mobius_loop(exact, sp.Rational(K), sp.Rational(x)), 60)
    with mpmath.workdps(60):
        ref = _chain([(mpmath.mpf(a), mpmath.mpf(b)) for a, b in pairs], mpmath.mpf(K),
                     mpmath.mpf(x), 50)
        assert abs(val - ref) < mpmath.mpf(10) ** -40


def test_single_slit_map_matches_gbar_of_minus_x():
    # g^e_i(x) = gbar(-x) (eq:supp-sp-gi convention): compare with the 3D slit at cos(alpha) = -x
    a, b, K, x = sp.Rational(7, 10), sp.Rational(2, 5), sp.Integer(2), sp.Rational(-1, 3)
    val = _num(mobius_map(a, b, K, x), 60)
    with mpmath.workdps(60):
        ref = reference_gbar(mpmath.mpf(a), mpmath.mpf(b), mpmath.mpf(a), mpmath.mpf(b), 2,
                             mpmath.mpf(1) / 3, dps=50)
    assert abs(val - ref) < mpmath.mpf(10) ** -40


@settings(max_examples=8, deadline=None)
@given(mobius_loops(kinds=("zero", "tiny", "small", "moderate", "near_max")))
def test_loop_hypothesis_vs_3d(loop):
    pairs = [(s.a, s.b) for s in loop.slits]
    for x in (-0.75, 0.0, 0.9):
        val = _num(mobius_loop([(sp.Float(a, 30), sp.Float(b, 30)) for a, b in pairs],
                               sp.Float(loop.K, 30), sp.Float(x, 30)), 30)
        with mpmath.workdps(30):
            ref = _chain(pairs, loop.K, x, 30)
            assert abs(val - ref) < mpmath.mpf(10) ** -20


def test_compact_states_are_fixed_points_and_only_those():
    pairs = [(sp.Rational(3, 10), sp.Rational(1, 2)), (sp.Rational(2, 5), sp.Rational(7, 20)),
             (sp.Rational(1, 4), sp.Rational(3, 5)), (sp.Rational(1, 2), sp.Rational(9, 20))]
    g = mobius_loop(pairs, 1, X)
    assert sp.simplify(g.subs(X, 1) - 1) == 0
    assert sp.simplify(g.subs(X, -1) + 1) == 0
    # P < Q for K > 0, so g^e(x) < x strictly inside (-1, 1); checked against the 3D chain
    with mpmath.workdps(30):
        for xv in ("-0.9", "-0.2", "0.4", "0.95"):
            ref = _chain([(mpmath.mpf(a.p) / a.q, mpmath.mpf(b.p) / b.q) for a, b in pairs], 1,
                         mpmath.mpf(xv), 30)
            assert ref < mpmath.mpf(xv) - mpmath.mpf(10) ** -6


def test_planar_loop_is_identity():
    assert sp.simplify(mobius_loop([(1, 2), (3, 1), (2, 2), (5, 1)], 0, X) - X) == 0


def test_PQ_ratio_matches_3d_slit():
    """Only P/Q is observable in the map: at x = 0, g^e_i(0) = (P - Q)/(P + Q), so
    (1 + g)/(1 - g) = P/Q with g measured on the 3D-vector slit at cos(alpha) = 0."""
    for (a, b), K in (((sp.Rational(1, 3), sp.Rational(1, 6)), 1),
                      ((sp.Rational(7, 10), sp.Rational(2, 5)), 2)):
        P, Q = mobius_PQ(a, b, K)
        with mpmath.workdps(60):
            g = reference_gbar(mpmath.mpf(a.p) / a.q, mpmath.mpf(b.p) / b.q,
                               mpmath.mpf(a.p) / a.q, mpmath.mpf(b.p) / b.q, K, 0, dps=50)
            assert abs((1 + g) / (1 - g) - _num(P / Q, 60)) < mpmath.mpf(10) ** -40
    assert mobius_PQ(1, 2, 0) == (1, 1)        # K = 0: parallelogram, identity map


def test_derivation_certificates():
    assert derive_half_turn()["reduction"].is_zero
    assert derive_half_turn()["far_side"].is_zero
    r = derive_cosbeta_from_area()
    assert r["area"].is_zero and r["para"].is_zero and r["cot2"].is_zero
    assert derive_composition()["reduction"].is_zero
    assert derive_loop()["reduction"].is_zero


def test_certificate_detects_a_wrong_sign():
    # the reduction machinery must reject a wrong formula: flip the sign of sin(K S) in
    # eq:supp-sp-cosBeta_i and the half-turn cos(beta) no longer matches
    from sqk_symbolic import mobius as M
    from sqk_symbolic.algebra import reduce_to_zero
    wrong = (-M.ca * (1 + M.cA * M.cB) + M.sA * M.sB) / ((1 + M.cA * M.cB) + M.ca * M.sA * M.sB)
    h = derive_half_turn()
    assert not reduce_to_zero(h["gei"] - wrong, M.TRIG + (M.ca**2 + M.sa**2 - 1,),
                              (M.sA, M.sB, M.sa, M.cA, M.cB, M.ca)).is_zero


@pytest.mark.parametrize("pairs, K, x, msg", [
    ([], 1, 0, "at least one"),
    ([(1, 1), (1, 1), (1, 1), (-1, 1)], 1, 0, "a_4"),
    ([(1, 1), (1, 0), (1, 1), (1, 1)], 1, 0, "b_2"),
    ([(1, 1)] * 4, sp.I, 0, "K"),                     # any real K (cosh for K < 0), not complex
    ([(1, 1)] * 4, 1, 2, "x = cos"),
    ([(2, 2)] * 4, 1, 0, "pi"),
    ([(1, 1, 1)] * 4, 1, 0, "pair"),
    (5, 1, 0, "sequence"),
])
def test_bad_input(pairs, K, x, msg):
    with pytest.raises(ValueError, match=msg):
        mobius_loop(pairs, K, x)


def test_any_number_of_pairs_composes():
    # two slits: the composition of the two one-slit maps, each checked against 3D slits
    pairs = [(sp.Rational(1, 2), sp.Rational(1, 3)), (sp.Rational(2, 3), sp.Rational(1, 5))]
    val = _num(mobius_loop(pairs, 1, sp.Rational(1, 7)), 50)
    with mpmath.workdps(50):
        ref = _chain([(mpmath.mpf(1) / 2, mpmath.mpf(1) / 3), (mpmath.mpf(2) / 3, mpmath.mpf(1) / 5)],
                     1, mpmath.mpf(1) / 7, 45)
        assert abs(val - ref) < mpmath.mpf(10) ** -40


def test_loop_matches_general_closed_form():
    # eq:sp-para-loop against the general loop function g = g1 o g2 o g3 o g4 built from
    # gbar (sp-cos-1, sqk_symbolic.loop) with c_i = a_i, d_i = b_i
    from sqk_symbolic.loop import loop_function
    pairs = [("0.3", "0.5"), ("0.4", "0.35"), ("0.25", "0.6"), ("0.5", "0.45")]
    fl = [(sp.Float(a, 60), sp.Float(b, 60)) for a, b in pairs]
    for xv in ("-0.8", "0.1", "0.7"):
        x = sp.Float(xv, 60)
        gen = loop_function([(a, b, a, b) for a, b in fl], sp.Float(1, 60), x)
        mob = mobius_loop([(sp.Rational(a), sp.Rational(b)) for a, b in pairs], 1, sp.Rational(xv))
        assert abs(sp.N(gen - mob, 50)) < sp.Float("1e-40")


@pytest.mark.parametrize("x, shown", [(None, "got None"), ("abc", "got the text 'abc'"),
                                      (float("nan"), "got nan")])
def test_non_numbers_are_rejected_not_sympified(x, shown):
    """Text goes through numeric.input.parse (never sympify): 'abc' used to become a Symbol;
    NaN and None gave AttributeError/garbage."""
    with pytest.raises(ValueError, match=r"x = cos\(beta\) must be a (finite )?real number "
                                         r"in \[-1, 1\]") as err:
        mobius_loop([(1, 1)] * 4, 1, x)
    assert shown in str(err.value)
    assert mobius_loop([(1, 1)] * 4, 1, "-1") == -1     # safe grammar still accepted
