"""The Moebius loop on a hyperbolic sheet (sqk_symbolic.hyperbolic_loop, proof step
hyperbolic.mobius_loop, and sqk_symbolic.mobius.mobius_loop for K < 0).

The exact loop is compared with four voids of the hyperboloid construction
(numeric.slits.reference_hyperbolic: points placed in Minkowski space, angles measured, no
closed form) chained as cos(beta_i) = gbar_i(-cos(beta_{i+1})) (eq:supp-sp-gi).
"""
from fractions import Fraction as Fr

import pytest
import sympy as sp

from numeric.input.precision import working
from numeric.slits.reference_hyperbolic import hyperbolic_gbar
from sqk_symbolic import hyperbolic_loop as HL
from sqk_symbolic.mobius import mobius_loop, mobius_PQ

PAIRS = [(Fr(1, 2), Fr(3, 10)), (Fr(2, 5), Fr(9, 20)), (Fr(3, 5), Fr(1, 5)), (Fr(7, 20), Fr(1, 2))]


def _exact(pairs):
    return [(sp.Rational(a.numerator, a.denominator), sp.Rational(b.numerator, b.denominator))
            for a, b in pairs]


def test_loop_case_is_proved():
    # its mutant (P_i and Q_i swapped) is in proofs.mutants, run by tests/proofs/test_mutants.py
    assert HL.loop_case().status == "proved", HL.loop_case().lines


@pytest.mark.parametrize("K", [Fr(-1), Fr(-1, 4), Fr(-3)])
def test_exact_loop_matches_the_hyperboloid_chain_to_40_digits(K):
    x = sp.Symbol("x")
    e = mobius_loop(_exact(PAIRS), sp.Rational(K.numerator, K.denominator), x)
    assert e.has(sp.cosh) and not e.has(sp.I)
    for xv in (Fr(-99, 100), Fr(-2, 5), Fr(1, 10), Fr(7, 10)):
        with working(60) as ctx:
            y = ctx.mpf(xv.numerator) / xv.denominator
            for a, b in PAIRS[::-1]:
                y = ctx.mpf(hyperbolic_gbar(a, b, a, b, K, -y, dps=50))
            got = ctx.mpf(str(e.subs(x, sp.Rational(xv.numerator, xv.denominator)).evalf(50)))
            assert abs(got - y) < ctx.mpf(10) ** -40


def test_p_exceeds_q_on_the_hyperbolic_sheet_and_not_on_the_sphere():
    # P_i - Q_i = sinh(a sqrt(-K)) sinh(b sqrt(-K)) > 0 for K < 0; on the sphere it is
    # -sin(a sqrt K) sin(b sqrt K) < 0 (an independent transcription of eq:sp-gei-para)
    a, b = sp.Rational(3, 5), sp.Rational(1, 5)
    for K in (-1, sp.Rational(-1, 4), -3):
        P, Q = mobius_PQ(a, b, K)
        r = sp.sqrt(-K)
        assert abs(sp.N(P - Q - sp.sinh(a * r) * sp.sinh(b * r), 50)) < 1e-45
    P, Q = mobius_PQ(a, b, 1)
    assert abs(sp.N(P - Q + sp.sin(a) * sp.sin(b), 50)) < 1e-45


def test_continuous_through_k_zero_from_both_sides():
    # g^e(x) - x = -(1/2) sum a_i b_i K (1 - x^2) + O(K^2) (eq:gcosbeta1) from both sides
    pairs, xv = _exact(PAIRS), sp.Rational(1, 3)
    lead = -sum(a * b for a, b in pairs) / 2 * (1 - xv**2)
    for eps in (sp.Rational(1, 10**8), sp.Rational(-1, 10**8)):
        d = sp.N((mobius_loop(pairs, eps, xv) - xv) / eps - lead, 40)
        assert abs(d) < 1e-6


def test_bad_curvature_names_the_range():
    with pytest.raises(ValueError, match=r"K must be .*hyperbolic sheet K < 0"):
        mobius_loop([(1, 1)], "abc", 0)
    with pytest.raises(ValueError, match=r"a \+ b must be < pi/sqrt\(K\)"):
        mobius_loop([(3, 1)], 1, 0)
