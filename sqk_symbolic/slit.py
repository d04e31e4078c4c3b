"""Derivation chain of a single slit (SM Sec. II and the start of Sec. III).

Every formula is *derived* here (from 3D vectors, the triangle excess, implicit
differentiation, or the explicit diagonal construction) and then compared with the printed
equation of the paper, transcribed separately in :data:`PRINTED`.  Each public function
below returns a :class:`Derivation` (status, method, readable lines, and the expressions
obtained); they are cached, so the proof script :mod:`proofs.slit` and the library
:mod:`sqk_symbolic.loop` share the work.

Notation (package-wide): scaled lengths A = a sqrt(K), B = b sqrt(K), C, D in (0, pi);
angles alpha at F2, beta at X1, gamma at F1, delta at X2 of the void F2 X1 F1 X2.  In the
algebraic forms ``c_A = cos A``, ``s_A = sin A`` (relation ``c_A**2 + s_A**2 - 1``),
``x = cos(alpha)``, ``r = sin(alpha) = sqrt(1 - x**2)`` and ``W = sqrt(G2)`` where

    ce = cos(e sqrt K) = c_A c_D + s_A s_D x                      (diagonal X1X2)
    G2 = 1 - c_B**2 - c_C**2 - ce**2 + 2 c_B c_C ce = (s_B s_C sin gamma)**2.

Symbols are exported so other modules can substitute into the templates of
:func:`closed_forms`.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache

import sympy as sp

from .algebra import reduce_to_zero, short

__all__ = [
    "Derivation", "PRINTED", "SYMBOLS", "closed_forms", "ddg_bracket",
    "cosine_rule_lemma", "cos1", "cos2", "dgamma", "ddelta", "area", "A_form", "B_form",
    "anglesum", "dbeta0", "dbeta", "id2", "gbar_form", "compact_state", "gbar_prime_form",
    "gi", "dgi", "ddg", "kgbar", "ddgi", "planar_forms", "eps_limit", "planar_limit",
    "planar_check",
]

# ---------------------------------------------------------------- symbols
A, B, C, D = sp.symbols("A B C D", positive=True)          # scaled side lengths
alpha, beta, gamma, delta = sp.symbols("alpha beta gamma delta", positive=True)
cA, sA, cB, sB, cC, sC, cD, sD = sp.symbols("c_A s_A c_B s_B c_C s_C c_D s_D", real=True)
ca, sa, cb, sb, cg, sg, cd, sd = sp.symbols(
    "c_alpha s_alpha c_beta s_beta c_gamma s_gamma c_delta s_delta", real=True)
x, r, W = sp.symbols("x r W", real=True)

SYMBOLS = dict(A=A, B=B, C=C, D=D, alpha=alpha, beta=beta, gamma=gamma, delta=delta,
               cA=cA, sA=sA, cB=cB, sB=sB, cC=cC, sC=sC, cD=cD, sD=sD, x=x, r=r, W=W)

_LEN_TRIG = {sp.cos(A): cA, sp.sin(A): sA, sp.cos(B): cB, sp.sin(B): sB,
             sp.cos(C): cC, sp.sin(C): sC, sp.cos(D): cD, sp.sin(D): sD}
_ANG_TRIG = {sp.cos(alpha): ca, sp.sin(alpha): sa, sp.cos(beta): cb, sp.sin(beta): sb,
             sp.cos(gamma): cg, sp.sin(gamma): sg, sp.cos(delta): cd, sp.sin(delta): sd}
_LEN_RELS = (cA**2 + sA**2 - 1, cB**2 + sB**2 - 1, cC**2 + sC**2 - 1, cD**2 + sD**2 - 1)
_LEN_GENS = (sA, sB, sC, sD, cA, cB, cC, cD)


def _alg(expr):
    """sin/cos (and tan, cot) of lengths and angles -> algebraic variables."""
    expr = sp.sympify(expr)
    for v in (A, B, C, D, alpha, beta, gamma, delta):
        expr = expr.subs({sp.cot(v): sp.cos(v) / sp.sin(v), sp.tan(v): sp.sin(v) / sp.cos(v)})
    return expr.xreplace(_LEN_TRIG).xreplace(_ANG_TRIG)


@dataclass(frozen=True)
class Derivation:
    """Outcome of one derivation: ``status`` in proved/checked/erratum/failed."""

    status: str
    method: str
    lines: tuple
    data: dict = field(default_factory=dict, compare=False, hash=False)


def _ok(flag):
    return "proved" if flag else "failed"


# ---------------------------------------------------------------- printed equations
def _printed():
    cosA, sinA, cosB, sinB = sp.cos(A), sp.sin(A), sp.cos(B), sp.sin(B)
    cosC, sinC, cosD, sinD = sp.cos(C), sp.sin(C), sp.cos(D), sp.sin(D)
    tA, tD = sp.tan(A / 2), sp.tan(D / 2)
    P = {}
    P["eq:supp-sp-cos-1"] = (cosA * cosD + sinA * sinD * sp.cos(alpha),
                             cosB * cosC + sinB * sinC * sp.cos(gamma))
    P["eq:supp-sp-cos-2"] = (cosA * cosB + sinA * sinB * sp.cos(beta),
                             cosC * cosD + sinC * sinD * sp.cos(delta))
    P["eq:supp-sp-dAlpha-dGamma"] = sinA * sinD * sp.sin(alpha) / (sinB * sinC * sp.sin(gamma))
    P["eq:supp-sp-dBeta-dDelta"] = sinA * sinB * sp.sin(beta) / (sinC * sinD * sp.sin(delta))
    P["eq:supp-tanSalpha2"] = tA * tD * sp.sin(alpha) / (1 + tA * tD * sp.cos(alpha))
    P["eq:supp-sp-dS_alpha"] = (cosA + cosD) / (sinA * sinD * sp.cos(alpha) + cosA * cosD + 1)
    P["eq:supp-sp-dS_gamma"] = (cosB + cosC) / (sinB * sinC * sp.cos(gamma) + cosB * cosC + 1)
    E = sp.Symbol("E", positive=True)          # e sqrt K, the diagonal X1X2
    P["sp-cos-1-args"] = (E, (cosC - cosB * sp.cos(E)) / (sinB * sp.sin(E)),
                          (cosD - cosA * sp.cos(E)) / (sinA * sp.sin(E)))
    P["eq:supp-sp-dBeta-dAlpha"] = -sinD * sp.sin(delta) / (sinB * sp.sin(gamma))
    P["eq:supp-sp-dg"] = -sinD * sp.sin(beta) * sp.sin(delta) / (sinB * sp.sin(alpha) * sp.sin(gamma))
    P["eq:sp-dfi"] = sinD * sp.sin(beta) * sp.sin(delta) / (sinB * sp.sin(alpha) * sp.sin(gamma))
    P["eq:kgbar"] = (sp.sin(beta) * sp.sin(delta) * sinD
                     / (sp.sin(alpha)**2 * sp.sin(gamma)**2 * sinB**2 * sinC))
    P["eq:supp-sp-ddg-bracket"] = (-sinA * sinD * sp.sin(alpha) * sp.cot(gamma)
                                   - sinB * sinC * sp.sin(gamma) * sp.cot(alpha)
                                   - sinA * sinB * sp.sin(beta) * sp.cot(delta)
                                   - sinC * sinD * sp.sin(delta) * sp.cot(beta))
    return P


#: The paper's printed formulas, transcribed (compared against the derivations below).
PRINTED = _printed()


def ddg_bracket(S_alpha, S_beta, S_gamma, S_delta, C_alpha, C_beta, C_gamma, C_delta):
    """The bracket of eq:supp-sp-ddg written with the sss / ssc quantities (eq:sss, eq:ssc):

    ``S_alpha = sin A sin D sin(alpha)``, ``C_alpha = sin A sin D cos(alpha)``,
    ``S_beta = sin A sin B sin(beta)``, ``S_gamma = sin B sin C sin(gamma)``,
    ``S_delta = sin C sin D sin(delta)`` (and the C's likewise with cos).  Since
    ``cot(gamma) = C_gamma / S_gamma`` etc., the bracket is

        -S_alpha C_gamma/S_gamma - S_gamma C_alpha/S_alpha - S_beta C_delta/S_delta - S_delta C_beta/S_beta.
    """
    return (-S_alpha * C_gamma / S_gamma - S_gamma * C_alpha / S_alpha
            - S_beta * C_delta / S_delta - S_delta * C_beta / S_beta)


def ddg_bracket_cleared(S_alpha, S_beta, S_gamma, S_delta, C_alpha, C_beta, C_gamma, C_delta):
    """:func:`ddg_bracket` over the common denominator: ``(Sigma, S_alpha S_beta S_gamma S_delta)``
    with ``bracket = -Sigma / (S_alpha S_beta S_gamma S_delta)``.

    The polynomial form lets exact reductions (eq:supp-sp-ddgp, eq:supp-pl-ddgp) avoid
    rational functions.  ``tests/test_symbolic_slit.py`` checks it against :func:`ddg_bracket`.
    """
    Sa, Sb, Sg, Sd = S_alpha, S_beta, S_gamma, S_delta
    sigma = (Sa**2 * C_gamma + Sg**2 * C_alpha) * Sb * Sd + (Sb**2 * C_delta + Sd**2 * C_beta) * Sa * Sg
    return sigma, Sa * Sb * Sg * Sd


# ---------------------------------------------------------------- closed forms in x
@lru_cache(maxsize=None)
def closed_forms():
    """Templates (in c_X, s_X, x, r = sin(alpha), W = sqrt(G2)) of every slit quantity.

    Built from the diagonal construction of :func:`gbar_form`: beta = beta1 + beta2,
    delta = delta1 + delta2 with the triangles F2 X1 X2 (sides a, d, e) and X1 F1 X2
    (sides b, c, e).  Keys: ce, se2, G1, G2, cos_/sin_ alpha..delta, gbar, gbar_prime,
    gbar_second, kgbar, bracket.
    """
    ce = cA * cD + sA * sD * x
    se2 = 1 - ce**2
    G1 = sA**2 * sD**2 * (1 - x**2)
    G2 = 1 - cB**2 - cC**2 - ce**2 + 2 * cB * cC * ce
    cos_b = ((cC - cB * ce) * (cD - cA * ce) - sA * sD * r * W) / (sA * sB * se2)
    sin_b = (sA * sD * r * (cC - cB * ce) + (cD - cA * ce) * W) / (sA * sB * se2)
    cos_d = ((cA - cD * ce) * (cB - cC * ce) - sA * sD * r * W) / (sC * sD * se2)
    sin_d = (sA * sD * r * (cB - cC * ce) + (cA - cD * ce) * W) / (sC * sD * se2)
    cos_g = (ce - cB * cC) / (sB * sC)
    sin_g = W / (sB * sC)
    return dict(ce=ce, se2=se2, G1=G1, G2=G2,
                **_angle_forms((sA, sB, sC, sD), cos_b, sin_b, cos_g, sin_g, cos_d, sin_d))


def _angle_forms(sides, cos_b, sin_b, cos_g, sin_g, cos_d, sin_d):
    """gbar, gbar' (eq:supp-sp-dg), kbar_g (eq:kgbar), the bracket and gbar''
    (eq:supp-sp-ddg) from the angles; ``sides`` = the sines (s_A, s_B, s_C, s_D) of the
    scaled lengths, or in the plane the lengths (a, b, c, d) (their K -> 0 limit after
    division by sqrt K; every formula is homogeneous of degree 0 or -2 in them)."""
    sA, sB, sC, sD = sides
    gp = -sD * sin_b * sin_d / (sB * r * sin_g)
    kg = sin_b * sin_d * sD / (r**2 * sin_g**2 * sB**2 * sC)
    br = ddg_bracket(sA * sD * r, sA * sB * sin_b, sB * sC * sin_g, sC * sD * sin_d,
                     sA * sD * x, sA * sB * cos_b, sB * sC * cos_g, sC * sD * cos_d)
    return dict(cos_alpha=x, sin_alpha=r, cos_beta=cos_b, sin_beta=sin_b, cos_gamma=cos_g,
                sin_gamma=sin_g, cos_delta=cos_d, sin_delta=sin_d, gbar=cos_b, gbar_prime=gp,
                kgbar=kg, bracket=br, gbar_second=kg * br)


#: how the relations of the x-templates are printed in proof lines
X_RELS = "W^2 - G2(x), r^2 + x^2 - 1, c_X^2 + s_X^2 - 1 (X = A, B, C, D)"
LEN_RELS = "c_X^2 + s_X^2 - 1 (X = A, B, C, D)"


pa, pb, pc, pd = sp.symbols("a b c d", positive=True)     # planar (K = 0) side lengths
SYMBOLS.update(pa=pa, pb=pb, pc=pc, pd=pd)


@lru_cache(maxsize=None)
def planar_forms():
    """K = 0 templates (in a, b, c, d, x, r = sin(alpha), W = 4 * area(X1 F1 X2)).

    Plane cosine rules in the triangles F2 X1 X2 and X1 F1 X2 on the diagonal e:
    e^2 = a^2 + d^2 - 2 a d x, W^2 = 4 b^2 e^2 - (b^2 + e^2 - c^2)^2.  gbar', gbar'' are the
    K -> 0 forms of eq:supp-sp-dg, eq:supp-sp-ddg (sin(length sqrt K)/sqrt K -> length).
    """
    e2 = pa**2 + pd**2 - 2 * pa * pd * x
    G2 = 4 * pb**2 * e2 - (pb**2 + e2 - pc**2)**2
    cos_b = ((pa**2 + e2 - pd**2) * (pb**2 + e2 - pc**2) - 2 * pa * pd * r * W) / (4 * pa * pb * e2)
    sin_b = (2 * pa * pd * r * (pb**2 + e2 - pc**2) + (pa**2 + e2 - pd**2) * W) / (4 * pa * pb * e2)
    cos_d = ((pd**2 + e2 - pa**2) * (pc**2 + e2 - pb**2) - 2 * pa * pd * r * W) / (4 * pc * pd * e2)
    sin_d = (2 * pa * pd * r * (pc**2 + e2 - pb**2) + (pd**2 + e2 - pa**2) * W) / (4 * pc * pd * e2)
    cos_g = (pb**2 + pc**2 - e2) / (2 * pb * pc)
    sin_g = W / (2 * pb * pc)
    return dict(e2=e2, G2=G2,
                **_angle_forms((pa, pb, pc, pd), cos_b, sin_b, cos_g, sin_g, cos_d, sin_d))


def _leading(expr, eps, order):
    """(k, c): the lowest power eps**k of the series of ``expr`` to O(eps**order) and its
    coefficient."""
    ser = sp.Poly(sp.expand(sp.series(expr, eps, 0, order).removeO()), eps)
    k = min(m[0] for m in ser.monoms())
    return k, sp.factor(ser.coeff_monomial(eps**k))


_EPS, _W_SCALED = sp.symbols("epsilon w", positive=True)


def _eps_sub():
    """A = a eps, ...: c_X -> cos(X eps), s_X -> sin(X eps) with the plane lengths a..d."""
    sub = {}
    for L, cL, sL in ((pa, cA, sA), (pb, cB, sB), (pc, cC, sC), (pd, cD, sD)):
        sub.update({cL: sp.cos(L * _EPS), sL: sp.sin(L * _EPS)})
    return sub


def eps_limit(name):
    """(k_num, k_den, limit) of the spherical template ``name`` as eps = sqrt K -> 0, with
    W = eps^2 w and w -> W_plane/2 (limit is None when the two orders differ)."""
    eps, w, sub = _EPS, _W_SCALED, _eps_sub()
    num, den = sp.fraction(sp.together(closed_forms()[name]))
    kn, lead_n = _leading(num.xreplace(sub).xreplace({W: eps**2 * w}), eps, 8)
    kd, lead_d = _leading(den.xreplace(sub).xreplace({W: eps**2 * w}), eps, 8)
    return kn, kd, ((lead_n / lead_d).subs(w, W / 2) if kn == kd else None)


@lru_cache(maxsize=None)
def planar_limit():
    """The plane templates are the K -> 0 limit of the spherical ones (exact series)."""
    f, g = closed_forms(), planar_forms()
    kG, cG = _leading(f["G2"].xreplace(_eps_sub()), _EPS, 6)
    g2_ok = kG == 4 and sp.expand(cG - g["G2"] / 4) == 0
    rows, ok = [], g2_ok
    for name in ("cos_gamma", "sin_gamma", "cos_beta", "sin_beta", "cos_delta", "sin_delta"):
        kn, kd, lim = eps_limit(name)
        diff = sp.cancel(lim - g[name]) if lim is not None else None
        ok = ok and diff == 0
        rows.append(f"{name}: numerator ~ eps^{kn}, denominator ~ eps^{kd}, limit - plane form = {diff}")
    # gbar', kbar_g * bracket are the same rational function (_angle_forms) of the sides and
    # angles; homogeneity in the sides lets s_X = sin(X eps) be replaced by s_X/eps -> X
    lam = sp.Symbol("lambda", positive=True)
    sides = (sA, sB, sC, sD)
    h = _angle_forms(tuple(lam * v for v in sides), cb, sb, cg, sg, cd, sd)
    h0 = _angle_forms(sides, cb, sb, cg, sg, cd, sd)
    homog = [sp.cancel(h[k] - h0[k]) for k in ("gbar_prime", "gbar_second")]
    ok = ok and all(v == 0 for v in homog)
    lines = (
        "K -> 0 limit: put A = a eps, ..., D = d eps (eps = sqrt K), c_X = cos(X eps), s_X = sin(X eps).",
        f"G2 = eps^{kG} [plane G2]/4 + O(eps^{kG + 2}): " + ("exact series, " if g2_ok else "FAILS, ")
        + "so W = eps^2 w with w = sqrt(G2/eps^4) -> W_plane/2 (W, W_plane >= 0).",
        "Each angle template with W = eps^2 w (w bounded; numerator and denominator series in eps,",
        "leading coefficients, then w -> W_plane/2):",
        *("  " + row for row in rows),
        "gbar' and gbar'' are one rational function of (s_A, s_B, s_C, s_D) and the angles in both",
        f"geometries (slit._angle_forms), homogeneous of degree 0 in the s_X: scaling them by lambda "
        f"changes gbar', gbar'' by {homog};",
        "so s_X may be replaced by s_X/eps -> X, and the plane forms are the limits (denominators",
        "r, sin(beta), sin(gamma), sin(delta) > 0 inside the feasible range).",
    )
    return ok, lines


@lru_cache(maxsize=None)
def planar_check():
    """The K = 0 templates used by the library: consistency and derivatives, exactly."""
    f = planar_forms()
    rels = (W**2 - sp.expand(f["G2"]), r**2 + x**2 - 1)
    gens = (W, r, pa, pb, pc, pd, x)

    def dx(g):
        return sp.diff(g, x) + sp.diff(g, r) * (-x / r) + sp.diff(g, W) * sp.diff(f["G2"], x) / (2 * W)
    unit_b = reduce_to_zero(f["sin_beta"]**2 + f["cos_beta"]**2 - 1, rels, gens)
    unit_d = reduce_to_zero(f["sin_delta"]**2 + f["cos_delta"]**2 - 1, rels, gens)
    focal = reduce_to_zero(pa**2 + pb**2 - 2 * pa * pb * f["cos_beta"]
                           - (pc**2 + pd**2 - 2 * pc * pd * f["cos_delta"]), rels, gens)
    d1 = reduce_to_zero(dx(f["gbar"]) - f["gbar_prime"], rels, gens)
    d2 = reduce_to_zero(dx(f["gbar_prime"]) - f["gbar_second"], rels, gens)
    lab = "W^2 - G2(x), r^2 + x^2 - 1"
    lim_ok, lim_lines = planar_limit()
    lines = (
        "K = 0 (plane): e^2 = a^2 + d^2 - 2 a d x, cos(beta1) = (a^2 + e^2 - d^2)/(2 a e), "
        "sin(beta1) = d r/e,",
        "cos(beta2) = (b^2 + e^2 - c^2)/(2 b e), sin(beta2) = W/(2 b e), W^2 = 4 b^2 e^2 - (b^2 + e^2 - c^2)^2;",
        "beta = beta1 + beta2, delta = delta1 + delta2 as in slit.gbar.",
        "sin^2 + cos^2 - 1 for beta: " + unit_b.describe(lab),
        "sin^2 + cos^2 - 1 for delta: " + unit_d.describe(lab),
        "|F1F2|^2 from X1 and from X2 (plane eq:supp-sp-cos-2): " + focal.describe(lab),
        "d gbar/dx - [K -> 0 form of eq:supp-sp-dg]: " + d1.describe(lab),
        "d gbar'/dx - [K -> 0 form of kbar_g * bracket, eq:supp-sp-ddg]: " + d2.describe(lab),
    ) + lim_lines
    ok = lim_ok and all(z.is_zero for z in (unit_b, unit_d, focal, d1, d2))
    return Derivation(_ok(ok), "polynomial reduction modulo W^2 - G2, r^2 + x^2 - 1; exact eps-series "
                      "for the K -> 0 limit", lines)


def _x_rels():
    f = closed_forms()
    return (W**2 - sp.expand(f["G2"]), r**2 + x**2 - 1) + _LEN_RELS


_X_GENS = (W, r) + _LEN_GENS + (x,)


def _dx(f):
    """d/dx of a template, with r' = -x/r and W' = G2'(x)/(2W)."""
    G2 = closed_forms()["G2"]
    return sp.diff(f, x) + sp.diff(f, r) * (-x / r) + sp.diff(f, W) * sp.diff(G2, x) / (2 * W)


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


# ---------------------------------------------------------------- areas
def _triangle(cP, sP, cQ, sQ, c0, s0, se):
    """Angles at the two base vertices of the triangle with sides p, q and included angle 0.

    Cosine rule for the base angles, sine rule for their (positive) sines; se = sin(e)."""
    ce = cP * cQ + sP * sQ * c0
    cb1, sb1 = (cQ - cP * ce) / (sP * se), sQ * s0 / se      # at the end of side p
    cd1, sd1 = (cP - cQ * ce) / (sQ * se), sP * s0 / se      # at the end of side q
    return ce, (cb1, sb1), (cd1, sd1)


@lru_cache(maxsize=None)
def area():
    """eq:supp-tanSalpha2 from the excess E = alpha + beta1 + delta1 - pi of F2 X1 X2."""
    se = sp.Symbol("s_e", positive=True)
    ce, (cb1, sb1), (cd1, sd1) = _triangle(cA, sA, cD, sD, ca, sa, se)
    rels = (se**2 - (1 - ce**2), sa**2 + ca**2 - 1, sA**2 + cA**2 - 1, sD**2 + cD**2 - 1)
    gens = (se, sa, sA, sD, ca, cA, cD)
    sine1 = reduce_to_zero(sb1**2 + cb1**2 - 1, rels, gens)
    sine2 = reduce_to_zero(sd1**2 + cd1**2 - 1, rels, gens)
    c12, s12 = ca * cb1 - sa * sb1, sa * cb1 + ca * sb1
    csum, ssum = c12 * cd1 - s12 * sd1, s12 * cd1 + c12 * sd1
    cE, sE = -csum, -ssum                                    # E = (alpha+beta1+delta1) - pi
    printed = _alg(PRINTED["eq:supp-tanSalpha2"].subs({sp.tan(A / 2): sp.sin(A) / (1 + sp.cos(A)),
                                                      sp.tan(D / 2): sp.sin(D) / (1 + sp.cos(D))}))
    red = reduce_to_zero(sE / (1 + cE) - printed, rels, gens)
    # the three half-angle identities eq:supp-sp-sinSAlpha, -cosSAlpha, -tanSAlpha
    u = sp.Symbol("u")
    half = [sp.simplify(sp.expand_trig(lhs.subs(u, 2 * u)) - rhs)
            for lhs, rhs in ((sp.sin(u), 2 * sp.tan(u) / (1 + sp.tan(u)**2)),
                             (sp.cos(u), (1 - sp.tan(u)**2) / (1 + sp.tan(u)**2)),
                             (sp.tan(u), 2 * sp.tan(u) / (1 - sp.tan(u)**2)))]
    ok = sine1.is_zero and sine2.is_zero and red.is_zero and all(h == 0 for h in half)
    lines = (
        "Assumed (classical): Girard's theorem, K S = angle excess for a geodesic triangle.",
        "Triangle F2 X1 X2: sides a = |F2X1|, d = |F2X2|, included angle alpha at F2, diagonal e:",
        f"  cos(e sqrt K) = ce = {sp.sstr(ce)} (eq:supp-sp-cos-1), s_e = sin(e sqrt K) > 0, s_e^2 = 1 - ce^2.",
        "  base angles (cosine rule): cos(beta1) = (c_D - c_A ce)/(s_A s_e) at X1, "
        "cos(delta1) = (c_A - c_D ce)/(s_D s_e) at X2;",
        "  sine rule: sin(beta1) = s_D s_alpha/s_e, sin(delta1) = s_A s_alpha/s_e (both > 0): "
        "sin^2+cos^2-1 " + ("reduces to 0 for both" if sine1.is_zero and sine2.is_zero else "FAILS"),
        "E = K S_alpha = alpha + beta1 + delta1 - pi; cos E, sin E by the addition formulas;",
        "tan(E/2) = sin E/(1 + cos E), and tan(A/2) = s_A/(1 + c_A):",
        "  sin E/(1+cos E) - [printed RHS]: " + red.describe(),
        "Half-angle identities eq:supp-sp-sinSAlpha, -cosSAlpha, -tanSAlpha (with u = K S_alpha/2): "
        f"differences {half}.",
    )
    return Derivation(_ok(ok), "Girard's theorem (assumed) + cosine/sine rules + polynomial reduction",
                      lines, {"cE": cE, "sE": sE})


def _area_derivative(label, P, Q, ang, cP, sP, cQ, sQ):
    """1 - d(K S)/d(angle) for the triangle with sides P, Q and included angle ``ang``."""
    tP, tQ = sp.sin(P) / (1 + sp.cos(P)), sp.sin(Q) / (1 + sp.cos(Q))
    T = tP * tQ * sp.sin(ang) / (1 + tP * tQ * sp.cos(ang))
    dKS = 2 * sp.diff(T, ang) / (1 + T**2)                    # K S = 2 arctan T
    c0, s0 = sp.symbols("c_0 s_0", real=True)
    derived = (1 - dKS).subs({sp.cos(ang): c0, sp.sin(ang): s0}).xreplace(_LEN_TRIG)
    printed = PRINTED[label].subs({sp.cos(ang): c0, sp.sin(ang): s0}).xreplace(_LEN_TRIG)
    rels = (s0**2 + c0**2 - 1, sP**2 + cP**2 - 1, sQ**2 + cQ**2 - 1)
    red = reduce_to_zero(derived - printed, rels, (s0, sP, sQ, c0, cP, cQ))
    # the paper's route, eq:supp-sp-dSAlpha: d(KS)/d ang = cos^2(KS) d tan(KS)/d ang
    u = sp.Function("u")(ang)
    chain = sp.simplify(sp.diff(u, ang) - sp.cos(u)**2 * sp.diff(sp.tan(u), ang))
    lines = (
        f"K S = 2 arctan T with T = eq:supp-tanSalpha2 for sides {P}, {Q} and angle {ang}.",
        f"d(K S)/d{ang} = 2 T'/(1 + T^2) (equivalently eq:supp-sp-dSAlpha: u' - cos^2(u) d tan(u)/d{ang} = {chain}).",
        f"1 - d(K S)/d{ang} - [printed {label}] with cos/sin({ang}) -> c_0, s_0: " + red.describe(),
        f"Note: sin{P} sin{Q} cos({ang}) + cos{P} cos{Q} = cos(e sqrt K), so the printed form is "
        f"(cos {P} + cos {Q})/(1 + cos(e sqrt K)).",
    )
    return Derivation(_ok(red.is_zero and chain == 0),
                      "differentiation of 2 arctan(T) + polynomial reduction", lines)


@lru_cache(maxsize=None)
def A_form():
    """eq:supp-sp-dS_alpha: A(alpha, K) = 1 - d(K S_alpha)/d alpha."""
    return _area_derivative("eq:supp-sp-dS_alpha", A, D, alpha, cA, sA, cD, sD)


@lru_cache(maxsize=None)
def B_form():
    """eq:supp-sp-dS_gamma: B(gamma, K) = 1 - d(K S_gamma)/d gamma (triangle X1 F1 X2)."""
    return _area_derivative("eq:supp-sp-dS_gamma", B, C, gamma, cB, sB, cC, sC)


@lru_cache(maxsize=None)
def anglesum():
    """eq:supp-sp-id (and its differential eq:supp-sp-d-id)."""
    b1, b2, d1, d2, KSa, KSg = sp.symbols("beta1 beta2 delta1 delta2 KS_alpha KS_gamma")
    girard = {KSa: alpha + b1 + d1 - sp.pi, KSg: gamma + b2 + d2 - sp.pi}
    split = {beta: b1 + b2, delta: d1 + d2}
    lhs = (alpha + beta + gamma + delta).subs(split)
    rhs = (2 * sp.pi + KSa + KSg).subs(girard)
    diff = sp.expand(lhs - rhs)
    lines = (
        "Assumed: (1) Girard's theorem for the geodesic triangles F2X1X2 and X1F1X2:",
        "      K S_alpha = alpha + beta1 + delta1 - pi,  K S_gamma = gamma + beta2 + delta2 - pi;",
        "  (2) convexity of the void: the diagonal X1X2 lies inside it, so beta = beta1 + beta2 and",
        "      delta = delta1 + delta2 (beta1, delta1 in F2X1X2; beta2, delta2 in X1F1X2).",
        f"alpha+beta+gamma+delta - (2 pi + K S_alpha + K S_gamma) = {diff}.",
        "Differentiating along the one-parameter motion (sides fixed) gives eq:supp-sp-d-id.",
    )
    return Derivation(_ok(diff == 0), "Girard's theorem (assumed) + angle split along the diagonal; exact sum",
                      lines)


# ---------------------------------------------------------------- d beta / d alpha
@lru_cache(maxsize=None)
def dbeta0():
    """eq:supp-sp-dBeta-dAlpha-0 from eq:supp-sp-d-id."""
    Ab, Bb, db = sp.symbols("A_ B_ beta_prime")   # A(alpha,K), B(gamma,K), d beta/d alpha
    g_p = PRINTED["eq:supp-sp-dAlpha-dGamma"]
    d_p = PRINTED["eq:supp-sp-dBeta-dDelta"] * db        # d delta/d alpha = (d delta/d beta) beta'
    # d(K S_alpha) = (1 - A) d alpha, d(K S_gamma) = (1 - B) d gamma  (definitions of A, B)
    did = (1 + db + g_p + d_p) - ((1 - Ab) + (1 - Bb) * g_p)
    printed = db + PRINTED["eq:supp-sp-dBeta-dDelta"] * db + Ab + Bb * g_p
    diff = sp.expand(did - printed)
    lines = (
        "eq:supp-sp-d-id divided by d alpha, with d(K S_alpha)/d alpha = 1 - A, "
        "d(K S_gamma)/d alpha = (1 - B) d gamma/d alpha,",
        "d gamma/d alpha from eq:supp-sp-dAlpha-dGamma, d delta/d alpha = (d delta/d beta)(d beta/d alpha):",
        f"  [1 + beta' + gamma' + delta'] - [(1-A) + (1-B) gamma'] - [printed LHS] = {diff}",
    )
    return Derivation(_ok(diff == 0), "linear substitution, exact", lines, {"expr": printed})


@lru_cache(maxsize=None)
def dbeta():
    """eq:supp-sp-dBeta-dAlpha, proved twice: from eq:supp-sp-id-2 (as in the paper) and
    independently by differentiating the explicit gbar (no use of eq:supp-sp-id-2)."""
    f = closed_forms()
    # (a) paper route: solve dbeta0 for beta', then use id-2
    Ab, Bb, db = sp.symbols("A_ B_ beta_prime")
    sol = sp.solve(dbeta0().data["expr"], db)[0]
    Sa_, Sb_, Sg_, Sd_ = sp.symbols("S_alpha S_beta S_gamma S_delta", positive=True)
    sss = {sp.sin(alpha): Sa_ / (sp.sin(A) * sp.sin(D)), sp.sin(beta): Sb_ / (sp.sin(A) * sp.sin(B)),
           sp.sin(gamma): Sg_ / (sp.sin(B) * sp.sin(C)), sp.sin(delta): Sd_ / (sp.sin(C) * sp.sin(D))}
    sol_s = sp.factor(sp.together(sol.subs(sss)))
    # id-2: S_delta + S_beta = B S_alpha + A S_gamma
    route_a = sp.cancel(sol_s.subs(Ab, (Sd_ + Sb_ - Bb * Sa_) / Sg_)
                        - PRINTED["eq:supp-sp-dBeta-dAlpha"].subs(sss))
    # (b) independent: d gbar/dx with the explicit diagonal construction
    red = reduce_to_zero(_dx(f["gbar"]) - f["gbar_prime"], _x_rels(), _X_GENS)
    lines = (
        "(a) Paper route.  Solving eq:supp-sp-dBeta-dAlpha-0 for beta' (S_* = sss quantities, eq:sss):",
        f"    beta' = {sp.sstr(sol_s)}",
        "    with eq:supp-sp-id-2 (S_delta + S_beta = B S_alpha + A S_gamma; proof: step slit.id2 below,",
        "    and convexity.id2 via ellipse coordinates) this becomes -S_delta/S_gamma = -s_D sin(delta)/(s_B sin(gamma)):",
        f"    beta' - [printed eq:supp-sp-dBeta-dAlpha] = {route_a}",
        "(b) Independent route (does not use eq:supp-sp-id-2).  With x = cos(alpha), r = sin(alpha),",
        "    W = s_B s_C sin(gamma) = sqrt(G2), gbar(x) of step slit.gbar and the sines of beta, delta",
        "    of the diagonal construction:",
        f"    sin(beta)  = {short(f['sin_beta'], 200)}",
        f"    sin(delta) = {short(f['sin_delta'], 200)}",
        "    d gbar/dx (r' = -x/r, W' = G2'/(2W)) + s_D sin(beta) sin(delta)/(s_B r sin(gamma)):",
        "    " + red.describe(X_RELS),
        "    Since d cos(beta)/d cos(alpha) = (sin beta/sin alpha) d beta/d alpha (sin alpha, sin beta > 0),",
        "    d beta/d alpha = -s_D sin(delta)/(s_B sin(gamma)).  The reduction never used a + b = c + d:",
        "    the formula holds for every convex quadrilateral.",
    )
    ok = route_a == 0 and red.is_zero
    return Derivation(_ok(ok), "linear algebra with eq:supp-sp-id-2, and independently: derivative of the "
                      "explicit gbar reduced to 0 modulo W^2 - G2, r^2 + x^2 - 1, c^2 + s^2 - 1", lines)


@lru_cache(maxsize=None)
def id2():
    """eq:supp-sp-id-2 in the algebraic forms of the diagonal construction (any convex void)."""
    f = closed_forms()
    ce = f["ce"]
    Aexpr = (cA + cD) / (1 + ce)          # eq:supp-sp-dS_alpha: denominator = 1 + cos(e)
    Bexpr = (cB + cC) / (1 + ce)          # eq:supp-sp-dS_gamma, since s_B s_C cos(gamma) + c_B c_C = ce
    num = sC * sD * f["sin_delta"] + sA * sB * f["sin_beta"]
    den = Bexpr * sA * sD * r + Aexpr * sB * sC * f["sin_gamma"]
    red = reduce_to_zero(num - den, _x_rels(), _X_GENS)
    lines = (
        "A = (c_A + c_D)/(1 + ce), B = (c_B + c_C)/(1 + ce) (printed eq:supp-sp-dS_alpha/-gamma, since both",
        "denominators equal 1 + cos(e sqrt K) by eq:supp-sp-cos-1).  With the sines of step slit.dbeta (b):",
        "numerator - denominator of eq:supp-sp-id-2: " + red.describe(X_RELS),
        "No use of a + b = c + d: eq:supp-sp-id-2 holds for every convex spherical quadrilateral.",
    )
    return Derivation(_ok(red.is_zero), "polynomial reduction modulo W^2 - G2, r^2 + x^2 - 1, c^2 + s^2 - 1",
                      lines)


# ---------------------------------------------------------------- gbar and its derivatives
@lru_cache(maxsize=None)
def gbar_form():
    """sp-cos-1: gbar(x) = cos(beta1 + beta2) as an algebraic function of x."""
    f = closed_forms()
    ce = f["ce"]
    se = sp.Symbol("s_e", positive=True)
    # cosine rules in the two triangles on the diagonal, at the vertex X1
    cb1 = (cD - cA * ce) / (sA * se)
    cb2 = (cC - cB * ce) / (sB * se)
    E, arg1, arg2 = PRINTED["sp-cos-1-args"]
    to_alg = lambda e_: _alg(e_).subs({sp.cos(E): ce, sp.sin(E): se})
    args_ok = sp.cancel(to_alg(arg1) - cb2) == 0 and sp.cancel(to_alg(arg2) - cb1) == 0
    # Gram determinants: (s_A s_e)^2 - (c_D - c_A ce)^2 and (s_B s_e)^2 - (c_C - c_B ce)^2
    G1_red = reduce_to_zero(sp.expand(sA**2 * (1 - ce**2) - (cD - cA * ce)**2) - f["G1"],
                            _LEN_RELS, _LEN_GENS + (x,))
    G2_red = reduce_to_zero(sp.expand(sB**2 * (1 - ce**2) - (cC - cB * ce)**2) - f["G2"],
                            _LEN_RELS, _LEN_GENS + (x,))
    # cos(arccos u + arccos v) = u v - sqrt(1-u^2) sqrt(1-v^2) (u, v in [-1, 1])
    prod = ((cC - cB * ce) * (cD - cA * ce) - sA * sD * r * W) / (sA * sB * (1 - ce**2))
    form_ok = sp.cancel(prod - f["gbar"]) == 0
    # factorisation of G2 and the constraint a + b = c + d
    cBC = cB * cC - sB * sC                                   # cos(B + C)
    fac = reduce_to_zero(f["G2"] + (ce - cBC) * (ce - (cB * cC + sB * sC)), _LEN_RELS, _LEN_GENS + (x,))
    lines = (
        "beta = beta1 + beta2 (the diagonal X1X2 splits the angle at X1; convex void).",
        "Cosine rule in F2X1X2 at X1 and in X1F1X2 at X1 (e = |X1X2|, ce = cos(e sqrt K) = "
        f"{sp.sstr(ce)}):",
        "  cos(beta1) = (c_D - c_A ce)/(s_A s_e),  cos(beta2) = (c_C - c_B ce)/(s_B s_e)"
        f"   -- the two arccos arguments printed in sp-cos-1 (transcription matches: {args_ok}).",
        "cos(arccos u + arccos v) = u v - sqrt(1-u^2) sqrt(1-v^2), and the Gram determinants",
        "  (s_A s_e)^2 - (c_D - c_A ce)^2 = s_A^2 s_D^2 (1 - x^2):  " + G1_red.describe(LEN_RELS),
        "  (s_B s_e)^2 - (c_C - c_B ce)^2 = G2 = 1 - c_B^2 - c_C^2 - ce^2 + 2 c_B c_C ce:  " + G2_red.describe(LEN_RELS),
        "give, with r = sqrt(1-x^2) and W = sqrt(G2) (both >= 0),",
        f"  gbar(x) = {sp.sstr(prod)}",
        f"  (equal to the closed_forms template: {form_ok}).",
        "Feasibility: G2 = -(ce - cos(B+C))(ce - cos(B-C)): " + fac.describe(LEN_RELS),
        "  and with a + b = c + d, cos(B - C) = cos(A - D) = c_A c_D + s_A s_D, so",
        "  G2 = s_A s_D (1 - x)(ce - cos(B + C)) >= 0  iff  ce >= cos(B + C)  (gamma <= pi).",
    )
    ok = G1_red.is_zero and G2_red.is_zero and form_ok and fac.is_zero and args_ok
    return Derivation(_ok(ok), "cosine rules + arccos addition + polynomial reduction (Gram determinants)",
                      lines, {"gbar": prod})


@lru_cache(maxsize=None)
def compact_state():
    """gbar(1) = -1 when a + b = c + d (the undeployed state alpha = 0, beta = pi)."""
    # at x = 1: ce = cos(A - D), W r = 0; impose a + b = c + d as D = A + B - C
    ce1 = cA * cD + sA * sD
    num = (cC - cB * ce1) * (cD - cA * ce1)
    den = sA * sB * (1 - ce1**2)
    Dsub = _alg(sp.expand_trig(sp.cos(A + B - C))), _alg(sp.expand_trig(sp.sin(A + B - C)))
    expr = (num + den).xreplace({cD: Dsub[0], sD: Dsub[1]})
    red = reduce_to_zero(expr, _LEN_RELS[:3], (sA, sB, sC, cA, cB, cC))
    # kite a = d, b = c: the 0/0 at x = 1 cancels
    q = sp.Symbol("q", positive=True)               # q = sqrt((1 + x)(ce - cos 2B))
    ceK = cA**2 + sA**2 * x
    c2B = cB**2 - sB**2
    prod = ((cB - cB * ceK) * (cA - cA * ceK) - sA**2 * (sA * (1 - x) * q)) / (sA * sB * (1 - ceK**2))
    cancelled = (cA * cB * sA * (1 - x) - q) / (sB * (1 + ceK))
    kite = reduce_to_zero(prod - cancelled, (cA**2 + sA**2 - 1,), (sA, cA, sB, cB, x, q))
    G2K = sp.expand(1 - 2 * cB**2 - ceK**2 + 2 * cB**2 * ceK)
    g2fac = reduce_to_zero(G2K - sA**2 * (1 - x) * (ceK - c2B), (cA**2 + sA**2 - 1, cB**2 + sB**2 - 1),
                           (sA, sB, cA, cB, x))
    # at x = 1: ce = c_A^2 + s_A^2 = 1 and q^2 = 2 (1 - cos 2B) = 4 s_B^2, q = 2 s_B (s_B > 0)
    q1sq = sp.expand(((1 + x) * (1 - c2B)).subs(x, 1).subs(cB**2, 1 - sB**2))
    q1 = 2 * sB if sp.expand(q1sq - 4 * sB**2) == 0 else sp.sqrt(q1sq)
    at1 = sp.cancel(cancelled.subs(x, 1).subs(cA**2, 1 - sA**2).subs(q, q1))
    lines = (
        "At x = 1 (alpha = 0): r = 0, ce = cos(A - D) and gbar(1) = (c_C - c_B ce)(c_D - c_A ce)/(s_A s_B (1 - ce^2)).",
        "With a + b = c + d, substitute D = A + B - C (c_D, s_D by the addition formulas):",
        "  numerator + denominator: " + red.describe("c_X^2 + s_X^2 - 1 (X = A, B, C)"),
        "so gbar(1) = -1 (beta = pi) whenever a != d (ce != 1).",
        "Kite a = d, b = c (ce = c_A^2 + s_A^2 x, 1 - ce = s_A^2 (1 - x)): G2 = s_A^2 (1 - x)(ce - cos 2B): "
        + g2fac.describe("c_A^2 + s_A^2 - 1, c_B^2 + s_B^2 - 1") + ";",
        "  so r W = s_A (1 - x) q with q = sqrt((1 + x)(ce - cos 2B)), and",
        "  gbar = (c_A c_B s_A (1 - x) - q)/(s_B (1 + ce)): " + kite.describe("c_A^2 + s_A^2 - 1") + ";",
        f"  at x = 1: q = {sp.sstr(q1)}, gbar(1) = {sp.sstr(at1)}.",
    )
    ok = red.is_zero and kite.is_zero and g2fac.is_zero and at1 == -1
    return Derivation(_ok(ok), "polynomial reduction modulo the constraint", lines)


@lru_cache(maxsize=None)
def gbar_prime_form():
    """eq:supp-sp-dg = (sin beta/sin alpha) * eq:supp-sp-dBeta-dAlpha."""
    chain = sp.cancel(sp.sin(beta) / sp.sin(alpha) * PRINTED["eq:supp-sp-dBeta-dAlpha"]
                      - PRINTED["eq:supp-sp-dg"])
    db = dbeta()
    lines = (
        "d cos(beta)/d cos(alpha) = (-sin beta d beta)/(-sin alpha d alpha) = (sin beta/sin alpha) d beta/d alpha;",
        f"with eq:supp-sp-dBeta-dAlpha (step slit.dbeta): derived - printed eq:supp-sp-dg = {chain}.",
        "The algebraic form in x (library gbar_prime) is the one reduced in slit.dbeta (b):",
        "  d gbar/dx = -s_D sin(beta) sin(delta)/(s_B r sin(gamma)) exactly.",
    )
    return Derivation(_ok(chain == 0 and db.status == "proved"), "chain rule + step slit.dbeta", lines)


@lru_cache(maxsize=None)
def gi():
    """eq:supp-sp-gi: g_i(y) = gbar(-y) from cos(alpha_i) = -cos(beta_{i+1})."""
    y = sp.Symbol("y")
    G = sp.Function("gbar")
    lines = (
        "cos(beta_i) = gbar(cos(alpha_i)) (eq:cb) and cos(alpha_i) = -cos(beta_{i+1}) (eq:supp-cosalphai,",
        "alpha_i = pi - beta_{i+1}), so cos(beta_i) = gbar(-cos(beta_{i+1})) =: g_i(cos(beta_{i+1})).",
        f"g_i(y) = {G(-y)}  (composition; nothing to simplify).",
    )
    return Derivation("proved", "composition of eq:cb with eq:supp-cosalphai", lines)


@lru_cache(maxsize=None)
def dgi():
    """eq:supp-sp-dgi and main-text eq:sp-dfi (sign), g_i' > 0."""
    y = sp.Symbol("y")
    G = sp.Function("gbar")
    d1 = sp.diff(G(-y), y)
    # main text: g_i' = -gbar'(-y) = +s_D sin beta sin delta / (s_B sin alpha sin gamma)
    sign = sp.cancel(-PRINTED["eq:supp-sp-dg"] - PRINTED["eq:sp-dfi"])
    lines = (
        f"d/dy gbar(-y) = {sp.sstr(d1).replace('Subs(Derivative(gbar(_xi_1), _xi_1), _xi_1, -y)', 'gbar′(-y)')}"
        "  => g_i'(y) = -gbar'(-y)  (eq:supp-sp-dgi).",
        f"-[eq:supp-sp-dg] - [main text eq:sp-dfi] = {sign}: the main text's positive sign is the minus of",
        "eq:supp-sp-dgi applied to the negative gbar'; consistent.",
        "g_i' > 0 (exact sign): sin of lengths in (0, pi) and of angles in (0, pi) are positive.",
    )
    return Derivation(_ok(sign == 0), "chain rule (SymPy) + sign comparison", lines)


@lru_cache(maxsize=None)
def ddg():
    """eq:supp-sp-ddg: gbar'' = kbar_g * bracket, by differentiating gbar' along the motion."""
    b_, g_, d_ = (sp.Function(n)(alpha) for n in ("beta", "gamma", "delta"))
    gp = PRINTED["eq:supp-sp-dg"].subs({beta: b_, gamma: g_, delta: d_})
    db_da = PRINTED["eq:supp-sp-dBeta-dAlpha"]
    rates = {sp.Derivative(b_, alpha): db_da,
             sp.Derivative(g_, alpha): PRINTED["eq:supp-sp-dAlpha-dGamma"],
             sp.Derivative(d_, alpha): PRINTED["eq:supp-sp-dBeta-dDelta"] * db_da}
    dgp = sp.diff(gp, alpha)
    dgp = dgp.subs({k: v.subs({beta: b_, gamma: g_, delta: d_}) for k, v in rates.items()})
    dgp = dgp.subs({b_: beta, g_: gamma, d_: delta})
    second = dgp / (-sp.sin(alpha))                        # d/d cos(alpha) = (d/d alpha)/(-sin alpha)
    printed = PRINTED["eq:kgbar"] * PRINTED["eq:supp-sp-ddg-bracket"]
    diff = sp.cancel(_alg(second) - _alg(printed))
    # independent check in x: derivative of the algebraic gbar' equals kbar_g * bracket
    f = closed_forms()
    red = reduce_to_zero(_dx(f["gbar_prime"]) - f["gbar_second"], _x_rels(), _X_GENS)
    lines = (
        "gbar'' = d gbar'/d cos(alpha) = (d gbar'/d alpha)/(-sin alpha), gbar' = eq:supp-sp-dg with",
        "beta, gamma, delta functions of alpha: beta' = eq:supp-sp-dBeta-dAlpha, gamma' = eq:supp-sp-dAlpha-dGamma,",
        "delta' = eq:supp-sp-dBeta-dDelta * beta'.",
        f"derived - kbar_g*[bracket] (sin/cos -> variables, no relation needed): {diff}",
        "Independent check in x (the library's gbar_second template vs. d/dx of the gbar' template):",
        "  " + red.describe(X_RELS),
    )
    return Derivation(_ok(diff == 0 and red.is_zero),
                      "formal differentiation along the motion + rational cancellation; and polynomial "
                      "reduction in x", lines)


@lru_cache(maxsize=None)
def kgbar():
    """eq:kgbar: kbar_g > 0 (exact sign argument)."""
    lines = (
        "kbar_g = sin(beta) sin(delta) sin(D) / (sin^2(alpha) sin^2(gamma) sin^2(B) sin(C)).",
        "On the open deployment range all angles are in (0, pi) and all scaled lengths in (0, pi):",
        "every sine is > 0, so numerator > 0 and denominator > 0: kbar_g > 0.",
        "(At alpha, gamma -> 0 or pi, i.e. the ends of the range, kbar_g is not defined.)",
    )
    return Derivation("proved", "exact sign argument (product of positive factors)", lines)


@lru_cache(maxsize=None)
def ddgi():
    """eq:supp-sp-ddgi: g_i''(y) = gbar''(-y)."""
    y = sp.Symbol("y")
    G = sp.Function("gbar")
    d2 = sp.diff(G(-y), y, 2)
    t = sp.Symbol("t")
    ok = sp.simplify(d2.doit().subs(G, sp.Lambda(t, t**3)) - 6 * (-y)) == 0
    lines = (
        "g_i(y) = gbar(-y) => g_i''(y) = (-1)^2 gbar''(-y) = gbar''(-y)   (chain rule twice; SymPy: "
        f"{sp.sstr(d2)}).",
    )
    return Derivation(_ok(ok), "chain rule (SymPy)", lines)
