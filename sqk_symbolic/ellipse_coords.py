"""Ellipse coordinates of a slit with a + b = c + d (SM Sec. III, eq:fandx, eq:sss, eq:ssc).

A slit F2 X1 F1 X2 with a + b = c + d = 2l is two points X1, X2 on the spherical ellipse with
foci F1, F2 (focal distance 2f, major axis 2l).  Everything is done on the **unit sphere with
scaled lengths** F = f sqrt(K), L = l sqrt(K).

Algebraic variables (all real)::

    sf, cf = sin F, cos F          sl, cl = sin L, cos L
    s1, c1 = sin th1, cos th1      s2, c2 = sin th2, cos th2
    kap1, kap2 = cos(sigma_j) = sqrt(1 - sf**2 c_j**2) = cf * k^f_j      (k^f_j of eq:supp-sp-tfi)
    w = sqrt(sl**2 - sf**2)        (so that y_j = w s_j / cf)

with the *square rules* :data:`RULES` (``kap_j**2 -> 1 - sf**2 c_j**2``, ``w**2 -> sl**2 - sf**2``,
``c**2 -> 1 - s**2``).  Their leading monomials are pairwise coprime, so the rules form a
Groebner basis and the remainder computed by :func:`reduce_poly` is the unique normal form:
an expression whose numerator reduces to 0 vanishes at every point satisfying the relations.

Unit-sphere vertices (eq:fandx times sqrt(K)), :func:`vertices`::

    F1 = (-sf, 0, cf),  F2 = (sf, 0, cf),
    X_j = (sl c_j, w s_j / cf, kap_j cl / cf),

the triple products of eq:sss / eq:ssc (:func:`triple_products`, :func:`reduced_products`)
and the identity checks on them used by ``proofs/convexity.py`` (unit vectors and focal
distances, closed forms of the P's, eq:supp-sp-id-2).  The t^f reduction of
eq:supp-sp-ddgp is :mod:`sqk_symbolic.ellipse_tf`; everything is re-exported by
:mod:`sqk_symbolic.ellipse`.
"""
from __future__ import annotations

from functools import lru_cache
from types import SimpleNamespace

import sympy as sp

from .inputs import as_expr
from .void import PRINTED, A as _A, D as _D, alpha as _alpha

__all__ = [
    "S", "T", "RULES", "GENS", "rules_text", "reduce_poly", "reduce_expr", "is_zero",
    "vertices", "triple_products", "reduced_products", "check_vector_identities",
    "check_sss_ssc", "check_unit_and_foci", "simplified_triple_products", "check_id2", "pq_of",
    "closed_triple_products",
]

# --------------------------------------------------------------------------- symbols / rules

S = SimpleNamespace(**{n: sp.Symbol(n, real=True) for n in
                       "sf cf sl cl s1 c1 s2 c2 kap1 kap2 w".split()})
#: trigonometric symbols (scaled lengths F, L; angles theta_j) for the series of Sec. V
T = SimpleNamespace(F=sp.Symbol("F", positive=True), L=sp.Symbol("L", positive=True),
                    th1=sp.Symbol("theta1", real=True), th2=sp.Symbol("theta2", real=True))

#: square rules, in reduction order (a replacement only uses variables reduced later)
RULES = (
    (S.kap1, 1 - S.sf**2 * S.c1**2),
    (S.kap2, 1 - S.sf**2 * S.c2**2),
    (S.w, S.sl**2 - S.sf**2),
    (S.cf, 1 - S.sf**2),
    (S.cl, 1 - S.sl**2),
    (S.c1, 1 - S.s1**2),
    (S.c2, 1 - S.s2**2),
)
GENS = (S.kap1, S.kap2, S.w, S.cf, S.cl, S.c1, S.c2, S.sf, S.sl, S.s1, S.s2)


def rules_text():
    return ", ".join(f"{v}**2 = {sp.sstr(r, order='lex')}" for v, r in RULES)


def _rules(rules, gens):
    """Validated (rules, gens): rules are pairs (symbol, expression), gens symbols."""
    try:
        rules = tuple((v, as_expr(R, "rule")) for v, R in rules)
        gens = tuple(gens)
    except (TypeError, ValueError):
        raise ValueError("rules must be pairs (symbol, SymPy expression) and gens a sequence "
                         "of symbols") from None
    if not all(isinstance(g, sp.Symbol) for g in gens) or any(v not in gens for v, _ in rules):
        raise ValueError("gens must be sympy Symbols containing the variable of every rule")
    return rules, gens


def reduce_poly(expr, rules=RULES, gens=GENS):
    """Normal form of the polynomial ``expr`` modulo ``v**2 - R`` for each rule ``(v, R)``.

    Each variable is split as p = sum_k p_k v**k and rewritten sum_k p_k R**(k//2) v**(k%2).
    Returns a ``sympy.Poly`` in ``gens``.
    """
    rules, gens = _rules(rules, gens)
    p = sp.Poly(sp.expand(as_expr(expr)), *gens)
    for v, R in rules:
        i = gens.index(v)
        Rp = sp.Poly(R, *gens)
        groups = {}
        for mon, coeff in p.terms():
            mm = list(mon)
            q, mm[i] = divmod(mon[i], 2)
            groups.setdefault(q, {})[tuple(mm)] = coeff
        out = sp.Poly(0, *gens)
        for q, dct in groups.items():
            out += sp.Poly.from_dict(dct, *gens) * Rp**q
        p = out
    return p


def reduce_expr(expr, rules=RULES, gens=GENS):
    """(numerator terms, reduced numerator Poly, denominator) of ``together(expr)``."""
    rules, gens = _rules(rules, gens)
    num, den = sp.fraction(sp.together(sp.expand(as_expr(expr))))
    nterms = len(sp.Poly(sp.expand(num), *gens).terms()) if num != 0 else 0
    return nterms, reduce_poly(num, rules, gens), den


def is_zero(expr) -> bool:
    return reduce_expr(expr)[1].is_zero


# --------------------------------------------------------------------------- symbolic geometry

def _det(u, v, w):
    return sp.Matrix.hstack(u, v, w).det()


@lru_cache(maxsize=None)
def vertices():
    """(F1, F2, X1, X2) on the unit sphere (eq:fandx times sqrt(K)), as SymPy column vectors."""
    F1 = sp.Matrix([-S.sf, 0, S.cf])
    F2 = sp.Matrix([S.sf, 0, S.cf])
    X1 = sp.Matrix([S.sl * S.c1, S.w * S.s1 / S.cf, S.kap1 * S.cl / S.cf])
    X2 = sp.Matrix([S.sl * S.c2, S.w * S.s2 / S.cf, S.kap2 * S.cl / S.cf])
    return F1, F2, X1, X2


@lru_cache(maxsize=None)
def triple_products():
    """The unit-sphere values of eq:sss (P_*) and eq:ssc (Q_*).

    For unit vectors, [(u x v) x (u x w)] . u = det(u, v, w) and (u x v).(u x w) =
    v.w - (u.v)(u.w); so P_alpha = det(F2, X1, X2) = sin A sin D sin(alpha),
    Q_alpha = X1.X2 - (F2.X1)(F2.X2) = sin A sin D cos(alpha), etc.
    Returned as the literal triple products of eq:sss / eq:ssc (not the simplified forms).
    """
    F1, F2, X1, X2 = vertices()

    def P(u, v, w):
        return (u.cross(v)).cross(u.cross(w)).dot(u)

    def Q(u, v, w):
        return u.cross(v).dot(u.cross(w))

    return {
        "P_alpha": P(F2, X1, X2), "P_beta": P(X1, F1, F2),
        "P_gamma": P(F1, X2, X1), "P_delta": P(X2, F2, F1),
        "Q_alpha": Q(F2, X1, X2), "Q_beta": Q(X1, F1, F2),
        "Q_gamma": Q(F1, X2, X1), "Q_delta": Q(X2, F2, F1),
    }


@lru_cache(maxsize=None)
def reduced_products():
    """P = det(u, v, w), Q = v.w - (u.v)(u.w) for the same (u, v, w) as :func:`triple_products`.

    Equal to the literal triple products wherever |u| = 1 (:func:`check_sss_ssc`); the
    lower degree keeps the reduction of eq:supp-sp-ddgp fast."""
    F1, F2, X1, X2 = vertices()
    args = {"alpha": (F2, X1, X2), "beta": (X1, F1, F2), "gamma": (F1, X2, X1), "delta": (X2, F2, F1)}
    out = {}
    for n, (u, v, w) in args.items():
        out[f"P_{n}"] = _det(u, v, w)
        out[f"Q_{n}"] = v.dot(w) - u.dot(v) * u.dot(w)
    return out


@lru_cache(maxsize=None)
def check_vector_identities():
    """Generic 3-vectors: (u x v) x (u x w) - det(u, v, w) u  and
    (u x v).(u x w) - [(u.u)(v.w) - (u.v)(u.w)]  (both expand to 0)."""
    u = sp.Matrix(sp.symbols("u1:4", real=True))
    v = sp.Matrix(sp.symbols("v1:4", real=True))
    w = sp.Matrix(sp.symbols("w1:4", real=True))
    lhs = (u.cross(v)).cross(u.cross(w)) - _det(u, v, w) * u
    lag = u.cross(v).dot(u.cross(w)) - (u.dot(u) * v.dot(w) - u.dot(v) * u.dot(w))
    return all(sp.expand(x) == 0 for x in lhs) and sp.expand(lag) == 0


@lru_cache(maxsize=None)
def check_sss_ssc():
    """Literal triple products of eq:sss / eq:ssc minus :func:`reduced_products` (unit sphere)."""
    lit, red = triple_products(), reduced_products()
    return {k: reduce_expr(lit[k] - red[k]) for k in lit}



# --------------------------------------------------------------------------- identity checks

@lru_cache(maxsize=None)
def check_unit_and_foci():
    """|X_j|^2 - 1, F2.X_j - cos(L - sigma_j), F1.X_j - cos(L + sigma_j), cos^2+sin^2 of sigma_j."""
    F1, F2, X1, X2 = vertices()
    out = {}
    for j, (X, kap, c) in enumerate(((X1, S.kap1, S.c1), (X2, S.kap2, S.c2)), 1):
        sig_c, sig_s = kap, S.sf * c
        out[f"|X{j}|^2 - 1"] = reduce_expr(X.dot(X) - 1)
        out[f"F2.X{j} - cos(L - sigma{j})"] = reduce_expr(F2.dot(X) - (S.cl * sig_c + S.sl * sig_s))
        out[f"F1.X{j} - cos(L + sigma{j})"] = reduce_expr(F1.dot(X) - (S.cl * sig_c - S.sl * sig_s))
        out[f"cos^2 sigma{j} + sin^2 sigma{j} - 1"] = reduce_expr(sig_c**2 + sig_s**2 - 1)
    return out


@lru_cache(maxsize=None)
def simplified_triple_products():
    """Closed forms of the P's (checked by reduction): with Kd = tf cl (k2 s1 - k1 s2),
    P_alpha = w (Kd - sl S12), P_gamma = w (Kd + sl S12), P_beta = 2 sf w s1, P_delta = -2 sf w s2,
    where S12 = sin(th1 - th2) and w s_j = cf y_j."""
    tp = reduced_products()
    closed = closed_triple_products()
    return closed, {k: reduce_expr(tp[k] - v) for k, v in closed.items()}


def closed_triple_products():
    """The closed forms of the P's claimed in :func:`simplified_triple_products`."""
    Sd = S.s1 * S.c2 - S.c1 * S.s2
    Kd = S.sf * S.cl * (S.kap2 * S.s1 - S.kap1 * S.s2) / S.cf**2
    return {
        "P_alpha": S.w * (Kd - S.sl * Sd),
        "P_gamma": S.w * (Kd + S.sl * Sd),
        "P_beta": 2 * S.sf * S.w * S.s1,
        "P_delta": -2 * S.sf * S.w * S.s2,
    }


@lru_cache(maxsize=None)
def check_id2():
    """Numerator and denominator of eq:supp-sp-id-2 minus (y1 - y2) sin 2F (unit sphere)."""
    F1, F2, X1, X2 = vertices()
    tp = reduced_products()
    y1, y2 = X1[1], X2[1]
    target = (y1 - y2) * 2 * S.sf * S.cf
    num = tp["P_delta"] + tp["P_beta"]
    # A = (cos A + cos D)/(sin A sin D cos(alpha) + cos A cos D + 1); by eq:ssc and the cosine
    # rule the denominator is X1.X2 + 1, cos a = F2.X1, cos d = F2.X2; likewise for B.
    e = X1.dot(X2)
    A = PRINTED["eq:supp-sp-dS_alpha"].xreplace({sp.sin(_A) * sp.sin(_D) * sp.cos(_alpha): tp["Q_alpha"],
                                                 sp.cos(_A): F2.dot(X1), sp.cos(_D): F2.dot(X2)})
    B = (F1.dot(X1) + F1.dot(X2)) / (tp["Q_gamma"] + F1.dot(X2) * F1.dot(X1) + 1)
    den = B * tp["P_alpha"] + A * tp["P_gamma"]
    return {
        "numerator - (y1-y2) sin2F": reduce_expr(num - target),
        "denominator - (y1-y2) sin2F": reduce_expr(den - target),
        "cosine rule: Q_alpha + cos a cos d - X1.X2": reduce_expr(tp["Q_alpha"] + F2.dot(X1) * F2.dot(X2) - e),
    }


def pq_of(tp):
    """(P_alpha, P_beta, P_gamma, P_delta, Q_alpha, ..., Q_delta) of a triple-product dict."""
    names = ("alpha", "beta", "gamma", "delta")
    return tuple(tp[f"P_{n}"] for n in names) + tuple(tp[f"Q_{n}"] for n in names)
