"""The spherical cosine rules of a slit and their differentials (SM Sec. II:
eq:supp-sp-cos-1, eq:supp-sp-cos-2, eq:supp-sp-dAlpha-dGamma, eq:supp-sp-dBeta-dDelta).

The cosine rule is derived from 3D unit vectors (:func:`cosine_rule_lemma`), applied to the
two triangles on each diagonal (:func:`cos1`, :func:`cos2`), and differentiated implicitly
(:func:`dgamma`, :func:`ddelta`).  Re-exported by :mod:`sqk_symbolic.slit`.
"""
from __future__ import annotations

from functools import lru_cache

import sympy as sp

from .algebra import reduce_to_zero, short
from .void import (Derivation, PRINTED, _ok, A, B, C, D, alpha, beta, gamma, delta, cA, sA, cD,
                   sD, ca, sa, r)

__all__ = [
    "cosine_rule_lemma", "cos1", "cos2", "dgamma", "ddelta",
]

# ---------------------------------------------------------------- eq:supp-sp-cos-1 / -2
@lru_cache(maxsize=None)
def cosine_rule_lemma():
    """Spherical cosine rule from 3D unit vectors (coordinate free)."""
    p = sp.symbols("p1:4", real=True)
    q = sp.symbols("q1:4", real=True)
    w = sp.symbols("r1:4", real=True)
    dot = lambda u, v: sum(ui * vi for ui, vi in zip(u, v))
    pq, pr, qr = dot(p, q), dot(p, w), dot(q, w)
    tq = [qi - pq * pi for qi, pi in zip(q, p)]
    tr = [ri - pr * pi for ri, pi in zip(w, p)]
    rels = (dot(p, p) - 1, dot(q, q) - 1, dot(w, w) - 1)
    gens = p + q + w
    red1 = reduce_to_zero(qr - pq * pr - dot(tq, tr), rels, gens)
    red2 = reduce_to_zero(dot(tq, tq) - (1 - pq**2), rels, gens)
    det = sp.Matrix([p, q, w]).det()
    gram = 1 - pq**2 - pr**2 - qr**2 + 2 * pq * pr * qr
    red3 = reduce_to_zero(det**2 - gram, rels, gens)
    red4 = reduce_to_zero(gram - (dot(tq, tq) * dot(tr, tr) - dot(tq, tr)**2), rels, gens)
    # the pole placement used in numeric/reference.py
    F2 = (0, 0, 1)
    X1 = (sA, 0, cA)
    X2 = (sD * ca, sD * sa, cD)
    place = [sp.expand(dot(X1, X2)), sp.expand(dot(X1, X2) - dot(F2, X1) * dot(F2, X2)),
             sp.expand(sp.Matrix([F2, X1, X2]).det())]
    ok = all(bool(z) for z in (red1, red2, red3, red4))
    lines = (
        "Unit vectors P, Q, R (|P|=|Q|=|R|=1); q = arc PQ, r = arc PR, so P.Q = cos q, P.R = cos r.",
        "Tangent vectors at P: t_Q = Q - (P.Q) P, t_R = R - (P.R) P; the angle theta at P is",
        "  cos(theta) = t_Q.t_R / (|t_Q| |t_R|).",
        "(i)   Q.R - (P.Q)(P.R) - t_Q.t_R: " + red1.describe(),
        "(ii)  |t_Q|^2 - (1 - (P.Q)^2):     " + red2.describe(),
        "      so |t_Q| = sin q (q in (0, pi)), and (i) reads Q.R = cos q cos r + sin q sin r cos(theta).",
        "(iii) det[P,Q,R]^2 - Gram(P,Q,R): " + red3.describe(),
        "(iv)  Gram - (|t_Q|^2|t_R|^2 - (t_Q.t_R)^2): " + red4.describe(),
        "      so atan2(|det[P,Q,R]|, Q.R - (P.Q)(P.R)) (numeric/reference.py) is exactly theta.",
        "Placement F2 = (0,0,1), X1 = (s_A, 0, c_A), X2 = (s_D c_alpha, s_D s_alpha, c_D):",
        f"  X1.X2 = {short(place[0])},  X1.X2 - (F2.X1)(F2.X2) = {short(place[1])},"
        f"  det[F2,X1,X2] = {short(place[2])}.",
    )
    return Derivation(_ok(ok), "polynomial reduction modulo |P|^2-1, |Q|^2-1, |R|^2-1", lines)


def _cos_rule_step(label, diag, tri1, tri2):
    lem = cosine_rule_lemma()
    lhs, rhs = PRINTED[label]
    (v1, p1, q1, ang1), (v2, p2, q2, ang2) = tri1, tri2
    side1 = sp.cos(p1) * sp.cos(q1) + sp.sin(p1) * sp.sin(q1) * sp.cos(ang1)
    side2 = sp.cos(p2) * sp.cos(q2) + sp.sin(p2) * sp.sin(q2) * sp.cos(ang2)
    d1 = sp.expand(side1 - lhs)
    d2 = sp.expand(side2 - rhs)
    ok = lem.status == "proved" and d1 == 0 and d2 == 0
    lines = (
        f"Cosine rule (lemma above) at apex {v1}: cos({diag}) = {sp.sstr(side1)}",
        f"Cosine rule at apex {v2}:            cos({diag}) = {sp.sstr(side2)}",
        f"Both equal the same dot product of the ends of {diag}; printed LHS - first: {d1}, "
        f"printed RHS - second: {d2}.",
    )
    return Derivation(_ok(ok), "cosine-rule lemma (3D unit vectors) applied to the two triangles on the diagonal",
                      lem.lines + lines if label == "eq:supp-sp-cos-1" else lines)


@lru_cache(maxsize=None)
def cos1():
    """eq:supp-sp-cos-1: the diagonal X1X2 seen from F2 (sides a, d, angle alpha) and F1."""
    return _cos_rule_step("eq:supp-sp-cos-1", "e sqrt K = |X1X2| sqrt K",
                          ("F2", A, D, alpha), ("F1", B, C, gamma))


@lru_cache(maxsize=None)
def cos2():
    """eq:supp-sp-cos-2: the diagonal F1F2 seen from X1 (sides a, b, angle beta) and X2."""
    return _cos_rule_step("eq:supp-sp-cos-2", "|F1F2| sqrt K = 2 f sqrt K",
                          ("X1", A, B, beta), ("X2", D, C, delta))


# ---------------------------------------------------------------- differential forms
def _implicit(label, eq_label, var, dep):
    lhs, rhs = PRINTED[eq_label]
    fn = sp.Function("h")(var)
    rel = (lhs - rhs).subs(dep, fn)
    drel = sp.diff(rel, var)
    slope = sp.solve(drel, sp.Derivative(fn, var))[0].subs(fn, dep)
    diff = sp.cancel(slope - PRINTED[label])
    ok = diff == 0
    lines = (
        f"Differentiate {eq_label} in {var} with {dep} = {dep}({var}) (sides fixed):",
        f"  {sp.sstr(drel.subs(fn, dep)).replace('Derivative(h(' + str(var) + '), ' + str(var) + ')', 'd' + str(dep) + '/d' + str(var))} = 0",
        f"  => d{dep}/d{var} = {sp.sstr(slope)}",
        f"derived - printed = {diff}",
    )
    return Derivation(_ok(ok), "implicit differentiation (SymPy), difference cancels to 0", lines,
                      {"slope": slope})


@lru_cache(maxsize=None)
def dgamma():
    """eq:supp-sp-dAlpha-dGamma from eq:supp-sp-cos-1."""
    return _implicit("eq:supp-sp-dAlpha-dGamma", "eq:supp-sp-cos-1", alpha, gamma)


@lru_cache(maxsize=None)
def ddelta():
    """eq:supp-sp-dBeta-dDelta from eq:supp-sp-cos-2."""
    return _implicit("eq:supp-sp-dBeta-dDelta", "eq:supp-sp-cos-2", beta, delta)
