"""Exact checks that the convexity lemma's steps call: that the forms of the bracket of
eq:supp-sp-ddg used by the reductions are the form that step ``slit.ddg`` proves."""
from __future__ import annotations

import sympy as sp

__all__ = ["bracket_forms_agree"]


def bracket_forms_agree():
    """The proof run's own check that the two forms of the bracket are the one of slit.ddg:
    ddg_bracket (S, C of eq:sss / eq:ssc) equals the printed bracket of eq:supp-sp-ddg in the
    angles, and ddg_bracket_cleared (used by the reductions here) equals ddg_bracket."""
    from sqk_symbolic.void import PRINTED, ddg_bracket, ddg_bracket_cleared

    A, B, C, D, al, be, ga, de = sp.symbols("A B C D alpha beta gamma delta", positive=True)
    S = {"a": sp.sin(A) * sp.sin(D), "b": sp.sin(A) * sp.sin(B), "g": sp.sin(B) * sp.sin(C),
         "d": sp.sin(C) * sp.sin(D)}
    ang = {"a": al, "b": be, "g": ga, "d": de}
    args = [S[k] * sp.sin(ang[k]) for k in "abgd"] + [S[k] * sp.cos(ang[k]) for k in "abgd"]
    printed = PRINTED["eq:supp-sp-ddg-bracket"].subs(
        {sp.Symbol(n, positive=True): v for n, v in zip("A B C D alpha beta gamma delta".split(),
                                                        (A, B, C, D, al, be, ga, de))})
    d1 = sp.simplify((ddg_bracket(*args) - printed).rewrite(sp.cos))
    Ps = sp.symbols("Pa Pb Pg Pd Qa Qb Qg Qd")
    sigma, den = ddg_bracket_cleared(*Ps)
    d2 = sp.cancel(-sigma / den - ddg_bracket(*Ps))
    return d1 == 0 and d2 == 0, [
        f"ddg_bracket(sss, ssc) - printed bracket of eq:supp-sp-ddg (slit.ddg) = {d1}",
        f"-Sigma/(Pa Pb Pg Pd) - ddg_bracket(P, Q) = {d2}  (ddg_bracket_cleared, used below)"]
