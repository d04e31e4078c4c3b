"""The t^f reduction of gbar'' on the ellipse (SM Sec. III, eq:supp-sp-tfi, eq:supp-sp-ddgp).

In the ellipse coordinates of :mod:`sqk_symbolic.ellipse_coords`, the bracket of
eq:supp-sp-ddg in eq:sss / eq:ssc form (:func:`bracket`) equals
(sin^2 F - sin^2 L)/(sin th1 sin th2) * (t1 cos^2 L + t2 sin^2 L)/(t3 cos^2 L + t4 sin^2 L)
with the printed t^f_1..t^f_4 (:func:`tf_printed`, trigonometric form :func:`tf_trig`);
:func:`check_ddgp` reduces the difference to 0, and the remaining ``check_*`` functions the
displays after eq:supp-sp-tfi (denominator, rewriting of t^f_2, value at L = F, linear
interpolation in sin^2 L).  Re-exported by :mod:`sqk_symbolic.ellipse`.
"""
from __future__ import annotations

from functools import lru_cache

import sympy as sp

from .ellipse_coords import S, T, pq_of, reduce_expr, reduced_products
from .void import ddg_bracket, ddg_bracket_cleared

__all__ = [
    "tf_printed", "tf_trig", "bracket", "tf_parts", "tf_form", "check_ddgp", "check_denominator",
    "check_t2_rewrite", "check_endpoint", "check_interpolation", "U", "LAMBDA",
]


@lru_cache(maxsize=None)
def tf_printed():
    """t^f_1..t^f_4 exactly as printed in eq:supp-sp-tfi, in the algebraic variables.

    k^f_j = kap_j / cf,  tan F = sf / cf,  sin(th1 - th2) = s1 c2 - c1 s2.
    """
    k1, k2 = S.kap1 / S.cf, S.kap2 / S.cf
    s1, s2, sf, cf = S.s1, S.s2, S.sf, S.cf
    Sd = s1 * S.c2 - S.c1 * s2
    t1 = (4 * sf**2 * (sf / cf)**2 * (k2 * s1 - k1 * s2)**2 * s1**2 * s2**2
          - sf**2 * (s1**2 - s2**2)**2)
    t2 = cf**2 * (2 * s1**2 - Sd**2 + 2 * s2**2) * Sd**2
    t3 = sf**2 * (k2 * s1 - k1 * s2)**2
    t4 = -cf**2 * Sd**2
    return t1, t2, t3, t4


@lru_cache(maxsize=None)
def tf_trig():
    """t^f_1..t^f_4 of eq:supp-sp-tfi in trigonometric form, in T.F (= f sqrt K), T.th1, T.th2."""
    F, a1, a2 = T.F, T.th1, T.th2
    k1 = sp.sqrt(sp.cos(a1)**2 + sp.sin(a1)**2 / sp.cos(F)**2)
    k2 = sp.sqrt(sp.cos(a2)**2 + sp.sin(a2)**2 / sp.cos(F)**2)
    s1, s2, Sd = sp.sin(a1), sp.sin(a2), sp.sin(a1 - a2)
    t1 = (4 * sp.sin(F)**2 * sp.tan(F)**2 * (k2 * s1 - k1 * s2)**2 * s1**2 * s2**2
          - sp.sin(F)**2 * (s1**2 - s2**2)**2)
    t2 = sp.cos(F)**2 * (2 * s1**2 - Sd**2 + 2 * s2**2) * Sd**2
    t3 = sp.sin(F)**2 * (k2 * s1 - k1 * s2)**2
    t4 = -sp.cos(F)**2 * Sd**2
    return t1, t2, t3, t4



@lru_cache(maxsize=None)
def bracket():
    """The bracket of eq:supp-sp-ddg in eq:sss / eq:ssc form.

    sin A sin D sin(alpha) cot(gamma) = P_alpha Q_gamma / P_gamma (the factor sin B sin C of
    cot(gamma) = Q_gamma/P_gamma cancels), and so on:
    bracket = -(Pa Qg/Pg + Pg Qa/Pa + Pb Qd/Pd + Pd Qb/Pb).
    """
    tp = reduced_products()
    Pa, Pb, Pg, Pd, Qa, Qb, Qg, Qd = pq_of(tp)
    return ddg_bracket(Pa, Pb, Pg, Pd, Qa, Qb, Qg, Qd)


@lru_cache(maxsize=None)
def tf_parts():
    """(prefactor, numerator N, denominator D) of eq:supp-sp-ddgp with the printed t^f."""
    t1, t2, t3, t4 = tf_printed()
    pre = (S.sf**2 - S.sl**2) / (S.s1 * S.s2)
    return pre, t1 * S.cl**2 + t2 * S.sl**2, t3 * S.cl**2 + t4 * S.sl**2


@lru_cache(maxsize=None)
def tf_form():
    """The right-hand side of eq:supp-sp-ddgp divided by kbar_g: prefactor * N / D."""
    pre, N, D = tf_parts()
    return pre * N / D


@lru_cache(maxsize=None)
def check_ddgp():
    """bracket * (s1 s2) * D - (sf^2 - sl^2) * N, over the common denominator of the P's."""
    tp = reduced_products()
    Pa, Pb, Pg, Pd, Qa, Qb, Qg, Qd = pq_of(tp)
    pre, N, D = tf_parts()
    # bracket * Pa Pb Pg Pd = -Sigma (a polynomial); the claim bracket = pre N / D becomes
    # -Sigma * s1 s2 D = (sf^2 - sl^2) N Pa Pb Pg Pd.
    Sigma, _ = ddg_bracket_cleared(Pa, Pb, Pg, Pd, Qa, Qb, Qg, Qd)
    expr = -Sigma * S.s1 * S.s2 * D - (S.sf**2 - S.sl**2) * N * Pa * Pb * Pg * Pd
    return reduce_expr(expr)


@lru_cache(maxsize=None)
def check_denominator():
    """D (sl^2 - sf^2) - cf^2 P_alpha P_gamma  (eq. after eq:supp-sp-tfi)."""
    tp = reduced_products()
    _, _, D = tf_parts()
    return reduce_expr(D * (S.sl**2 - S.sf**2) - S.cf**2 * tp["P_alpha"] * tp["P_gamma"])


def _sin_diff():
    return S.s1 * S.c2 - S.c1 * S.s2


@lru_cache(maxsize=None)
def check_t2_rewrite():
    """t^f_2 minus its printed rewriting (second display after eq:supp-sp-tfi)."""
    t2 = tf_printed()[1]
    s1, s2, c1, c2 = S.s1, S.s2, S.c1, S.c2
    rew = S.cf**2 * (2 * s1**2 * s2**2 + (s1 + s2)**2 + 2 * (c1 * c2 - 1) * s1 * s2) * _sin_diff()**2
    return rew, reduce_expr(t2 - rew)


@lru_cache(maxsize=None)
def check_endpoint():
    """t1 cf^2 + t2 sf^2 minus the printed right-hand side (value of N at L = F)."""
    t1, t2, _, _ = tf_printed()
    k1, k2 = S.kap1 / S.cf, S.kap2 / S.cf
    rhs = 4 * S.sf**2 * S.s1**2 * S.s2**2 * (S.cf**2 * _sin_diff()**2
                                            + S.sf**2 * (k2 * S.s1 - k1 * S.s2)**2)
    return rhs, reduce_expr(t1 * S.cf**2 + t2 * S.sf**2 - rhs)


#: u = sin^2 L and the weight lam(u) of N(u) = (1 - lam) N(sf^2) + lam N(1) (check_interpolation)
U = sp.Symbol("u", real=True)
LAMBDA = (U - S.sf**2) / (1 - S.sf**2)


@lru_cache(maxsize=None)
def check_interpolation():
    """N(u) - [(1 - lam) N(sf^2) + lam N(1)], lam = (u - sf^2)/(1 - sf^2), u = sl^2 (cl^2 = 1 - u)."""
    t1, t2, _, _ = tf_printed()
    u = U
    Nu = t1 * (1 - u) + t2 * u
    lam = LAMBDA
    N0 = t1 * (1 - S.sf**2) + t2 * S.sf**2
    N1 = t2
    diff = sp.together(Nu - ((1 - lam) * N0 + lam * N1))
    num, den = sp.fraction(diff)
    return sp.expand(num) == 0, den
