r"""The Moebius loop on a hyperbolic sheet (K < 0): eq:sp-gei-para and eq:sp-para-loop continued.

For a = c, b = d on a hyperbolic sheet, :func:`sqk_symbolic.hyperbolic.mobius_case` proves
gbar(x) = (S_A S_B - x (1 + C_A C_B)) / ((1 + C_A C_B) - x S_A S_B) with C_X = cosh X_h,
S_X = sinh X_h and X_h = X sqrt(-K).  :func:`loop_case` shows, exactly, that

* g^e_i(x) = gbar(-x) (eq:supp-sp-gi) is the Moebius map of eq:sp-gei-para with
  P_i = cosh^2((A_h + B_h)/2) and Q_i = cosh^2((A_h - B_h)/2): P_i + Q_i = 1 + C_A C_B and
  P_i - Q_i = S_A S_B (the addition formulas of cosh and sinh, checked in exponentials, then a
  polynomial reduction modulo cosh^2 - sinh^2 = 1);
* the four-fold composition is eq:sp-para-loop with P = prod P_i and Q = prod Q_i: the K-free
  identity of :func:`sqk_symbolic.mobius.derive_loop`, whose hypotheses P_i, Q_i > 0 hold
  (cosh^2 >= 1);
* P_i - Q_i = sinh A_h sinh B_h > 0, so P > Q > 0 and g^e(x) = x has exactly the roots x = +-1,
  with g^e'(-1) = P/Q > 1.  On the sphere P < Q and g^e'(-1) < 1.

The numeric counterpart is :func:`numeric.slits.mobius.mobius_loop` for K < 0.
"""
from __future__ import annotations

from functools import lru_cache

import sympy as sp

from .algebra import reduce_to_zero
from .hyperbolic import CA, CB, SA, SB, Ah, Bh, mobius_printed
from .mobius import _apply, derive_loop
from .void import Derivation, _ok, x

__all__ = ["half_argument_pq", "loop_case"]

#: cosh and sinh of the half arguments u = (A_h + B_h)/2 and v = (A_h - B_h)/2
cu, su, cv, sv = sp.symbols("c_u s_u c_v s_v", real=True)
_HALF_RELS = (cu**2 - su**2 - 1, cv**2 - sv**2 - 1)
_HALF_GENS = (su, sv, cu, cv)


def half_argument_pq():
    """(P_i, Q_i) of a hyperbolic Moebius slit in the half-argument symbols: P_i = cosh^2 u =
    c_u^2 and Q_i = cosh^2 v = c_v^2, with u, v = (A_h +- B_h)/2 (eq:sp-gei-para, K < 0)."""
    return cu**2, cv**2


def _addition_formulas():
    """cosh and sinh of A_h = u + v and B_h = u - v in the half-argument symbols, each checked
    exactly in exponentials; returns the substitution and the list of checks."""
    u, v = sp.symbols("u v", real=True)
    ch, sh = sp.cosh, sp.sinh
    rows = ((CA, ch(u + v), ch(u) * ch(v) + sh(u) * sh(v), cu * cv + su * sv),
            (SA, sh(u + v), sh(u) * ch(v) + ch(u) * sh(v), su * cv + cu * sv),
            (CB, ch(u - v), ch(u) * ch(v) - sh(u) * sh(v), cu * cv - su * sv),
            (SB, sh(u - v), sh(u) * ch(v) - ch(u) * sh(v), su * cv - cu * sv))
    checks = [(str(lhs), sp.expand((lhs - rhs).rewrite(sp.exp)) == 0) for _s, lhs, rhs, _p in rows]
    return {s: poly for s, _l, _r, poly in rows}, checks


@lru_cache(maxsize=None)
def loop_case():
    """eq:sp-gei-para and eq:sp-para-loop for a_i = c_i, b_i = d_i and K < 0, exactly (see the
    module docstring); a :class:`sqk_symbolic.void.Derivation`."""
    add, checks = _addition_formulas()
    P_i, Q_i = half_argument_pq()
    p_, q_ = (1 + CA * CB).xreplace(add), (SA * SB).xreplace(add)
    red_sum = reduce_to_zero(P_i + Q_i - p_, _HALF_RELS, _HALF_GENS)
    red_diff = reduce_to_zero(P_i - Q_i - q_, _HALF_RELS, _HALF_GENS)
    gei = mobius_printed(-x, CA, SA, CB, SB).xreplace(add)
    red_map = reduce_to_zero(gei - _apply(P_i, Q_i, x), _HALF_RELS, _HALF_GENS + (x,))
    loop = derive_loop()
    P, Q = sp.symbols("P Q", positive=True)
    fixed_ok = sp.expand(loop["fixed_numerator"] - (-(P - Q) * (x - 1) * (x + 1))) == 0
    slope = sp.simplify(loop["derivative"].subs(x, -1) - P / Q)
    # the signs, from the hypotheses A_h, B_h > 0 alone
    diff_positive = bool((sp.sinh(Ah) * sp.sinh(Bh)).is_positive)
    q_positive = bool((sp.cosh((Ah - Bh) / 2) ** 2).is_positive)
    ok = (all(c for _n, c in checks) and red_sum.is_zero and red_diff.is_zero
          and red_map.is_zero and loop["reduction"].is_zero and fixed_ok and slope == 0
          and diff_positive and q_positive)
    lines = (
        "Addition formulas with A_h = u + v, B_h = u - v (each difference rewritten in exp, "
        "expanded): " + ", ".join(f"{n}: {'0' if c else 'NONZERO'}" for n, c in checks) + ";",
        "P_i = cosh^2((A_h + B_h)/2) = c_u^2, Q_i = cosh^2((A_h - B_h)/2) = c_v^2:",
        "  P_i + Q_i - (1 + C_A C_B): " + red_sum.describe("c_u^2 - s_u^2 - 1, c_v^2 - s_v^2 - 1"),
        "  P_i - Q_i - S_A S_B:       " + red_diff.describe("c_u^2 - s_u^2 - 1, c_v^2 - s_v^2 - 1"),
        "g^e_i(x) = gbar(-x) of hyperbolic.mobius against eq:sp-gei-para with these P_i, Q_i:",
        "  " + red_map.describe("c_u^2 - s_u^2 - 1, c_v^2 - s_v^2 - 1"),
        "  (denominator (P_i + Q_i) + (P_i - Q_i) x = P_i (1 + x) + Q_i (1 - x) > 0 on [-1, 1]).",
        "Four-fold composition (mobius.compose, mobius.loop; an identity in positive P_i, Q_i, "
        "and cosh^2 >= 1 > 0): g^e_1 o g^e_2 o g^e_3 o g^e_4 - eq:sp-para-loop: "
        + loop["reduction"].describe() + ",",
        "  P = prod P_i, Q = prod Q_i.",
        f"Roots (mobius.roots): numerator of g^e(x) - x = {loop['fixed_numerator']}: "
        f"{'(Q - P)(x - 1)(x + 1)' if fixed_ok else 'NOT (Q - P)(x - 1)(x + 1)'}.",
        f"  P_i - Q_i = sinh(A_h) sinh(B_h), positive for A_h, B_h > 0: {diff_positive}; "
        f"Q_i = cosh^2(..) > 0: {q_positive};",
        "  so P > Q > 0 and g^e(x) = x exactly at x = -1 (undeployed) and x = 1 (second compact "
        "state), as on the sphere.",
        f"Slope at the undeployed state: g^e'(-1) - P/Q = {slope}, so g^e'(-1) = P/Q > 1 "
        "(on the sphere P < Q and g^e'(-1) < 1).",
    )
    return Derivation(_ok(ok), "exact: addition formulas in exponentials, polynomial reduction "
                      "modulo cosh^2 - sinh^2 = 1, the K-free Moebius composition, signs of "
                      "products of positive factors", lines)
