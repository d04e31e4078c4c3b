"""The slit on a sheet of constant curvature K < 0: gbar, gbar', gbar'' derived from the
hyperbolic laws of cosines, and the substitution sqrt(K) -> i sqrt(-K) proved step by step.

Beyond the paper (its SM Sec. II is for K > 0).  Scaled lengths A_h = a sqrt(-K), ...,
D_h = d sqrt(-K) > 0; angles alpha at F2, beta at X1, gamma at F1, delta at X2 of the void
F2 X1 F1 X2 as for K > 0.  Algebraic variables ``C_X = cosh X_h``, ``S_X = sinh X_h``
(relation ``C_X**2 - S_X**2 - 1``), ``x = cos(alpha)``, ``r = sin(alpha)`` and
``W_h = S_B S_C sin(gamma) = sqrt(G2h)`` with

    ce = cosh(e sqrt(-K)) = C_A C_D - S_A S_D x                  (diagonal X1X2)
    G2h = 1 - C_B**2 - C_C**2 - ce**2 + 2 C_B C_C ce = (S_B S_C sin gamma)**2.

The chain is the spherical one (:mod:`sqk_symbolic.cosine_rules`,
:mod:`sqk_symbolic.slit_forms`, :mod:`sqk_symbolic.gbar_chain`) with the hyperbolic laws:

* :func:`minkowski_lemma` -- the law of cosines from hyperboloid vectors (Minkowski space);
* :func:`laws` -- the side law, the sine rule and the angle law, and the spherical laws with
  sqrt(K) = i sqrt(-K) (sin(t sqrt K) = i sinh(t sqrt(-K)), cos(t sqrt K) = cosh(t sqrt(-K)));
* :func:`hyperbolic_forms` -- the templates (the analogue of
  :func:`sqk_symbolic.slit_forms.closed_forms`);
* :func:`chain` -- gbar by the arccos addition on the diagonal (hyperbolic eq. sp-cos-1),
  gbar' (eq:supp-sp-dg), gbar'' = kbar_g [bracket] (eq:supp-sp-ddg, eq:kgbar), each reduced
  exactly;
* :func:`substitution` -- the map sigma: c_X -> C_X, s_X -> i S_X, W -> -W_h (a ring
  homomorphism that sends every spherical relation onto a hyperbolic one) applied to every
  spherical template and printed rate gives the hyperbolic one, exactly;
* :func:`mobius_case` -- a = c, b = d: gbar is a Moebius map and gbar'' < 0 (eq:gei, sigma);
* :func:`regular_forms` -- scale-free forms (C_X = 1 + lam^2 kappa_X, S_X = lam sigma_X) of the
  sign data of gbar'', regular at lam = (a + b) sqrt(-K) -> 0, for ball enclosures;
* :func:`values`, :func:`numeric_values`, :func:`evaluate` -- gbar, gbar', gbar'' at exact
  numbers (SymPy numbers) or in an mpmath context, and a template at given numbers.

Every derivation is cached (``functools.lru_cache``) and returns a
:class:`sqk_symbolic.void.Derivation`.
"""
from __future__ import annotations

from functools import lru_cache

import sympy as sp

from .algebra import reduce_to_zero, short
from .slit_forms import closed_forms
from .void import (Derivation, PRINTED, _ok, ddg_bracket, A, B, C, D, alpha, beta, gamma, delta,
                   cA, sA, cB, sB, cC, sC, cD, sD, x, r, W)

__all__ = ["SYMBOLS_H", "minkowski_lemma", "laws", "hyperbolic_forms", "chain", "substitution",
           "mobius_case", "mobius_printed", "laws_printed", "evaluate", "numeric_values", "regular_forms",
           "sigma", "printed_h", "values", "H_RELS"]

# ---------------------------------------------------------------- symbols
Ah, Bh, Ch, Dh = sp.symbols("A_h B_h C_h D_h", positive=True)     # X sqrt(-K)
CA, SA, CB, SB, CC, SC, CD, SD = sp.symbols("C_A S_A C_B S_B C_C S_C C_D S_D", real=True)
Wh = sp.Symbol("W_h", real=True)
#: name -> symbol of the hyperbolic templates
SYMBOLS_H = dict(A_h=Ah, B_h=Bh, C_h=Ch, D_h=Dh, C_A=CA, S_A=SA, C_B=CB, S_B=SB, C_C=CC,
                 S_C=SC, C_D=CD, S_D=SD, W_h=Wh, x=x, r=r)

_H_RELS = (CA**2 - SA**2 - 1, CB**2 - SB**2 - 1, CC**2 - SC**2 - 1, CD**2 - SD**2 - 1)
_H_GENS = (SA, SB, SC, SD, CA, CB, CC, CD)
#: how the relations of the hyperbolic x-templates are printed in proof lines
H_RELS = "W_h^2 - G2h(x), r^2 + x^2 - 1, C_X^2 - S_X^2 - 1 (X = A, B, C, D)"
_TRIG_H = {sp.cosh(Ah): CA, sp.sinh(Ah): SA, sp.cosh(Bh): CB, sp.sinh(Bh): SB,
           sp.cosh(Ch): CC, sp.sinh(Ch): SC, sp.cosh(Dh): CD, sp.sinh(Dh): SD,
           sp.cos(alpha): x, sp.sin(alpha): r}
#: the spherical scaled length X = x sqrt(K) with sqrt(K) = i sqrt(-K): X = i X_h
_TO_H = {A: sp.I * Ah, B: sp.I * Bh, C: sp.I * Ch, D: sp.I * Dh}


def _zero(expr):
    """Exact test: the numerator of ``together(expr)``, expanded (``I**2 = -1`` is applied by
    the arithmetic), is the zero polynomial."""
    return sp.expand(sp.numer(sp.together(sp.expand(expr)))) == 0


def sigma(expr):
    """The substitution sqrt(K) -> i sqrt(-K) on a spherical algebraic template:
    ``c_X -> C_X``, ``s_X -> i S_X`` (X = A, B, C, D) and ``W -> -W_h``.  (W = s_B s_C sin(gamma)
    goes to (i S_B)(i S_C) sin(gamma) = -W_h; r and x are unchanged.)"""
    return expr.xreplace({cA: CA, cB: CB, cC: CC, cD: CD, sA: sp.I * SA, sB: sp.I * SB,
                          sC: sp.I * SC, sD: sp.I * SD, W: -Wh})


def _dx_h(f, G2):
    """d/dx of a hyperbolic template, with r' = -x/r and W_h' = G2h'(x)/(2 W_h)."""
    return sp.diff(f, x) + sp.diff(f, r) * (-x / r) + sp.diff(f, Wh) * sp.diff(G2, x) / (2 * Wh)


# ---------------------------------------------------------------- the laws
@lru_cache(maxsize=None)
def minkowski_lemma():
    """Hyperbolic law of cosines from hyperboloid vectors: <p, q> = p1 q1 + p2 q2 - p3 q3,
    points with <P, P> = -1 (the model of :mod:`numeric.slits.reference_hyperbolic`)."""
    p, q, w = (sp.symbols(f"{n}1:4", real=True) for n in ("p", "q", "r"))
    dot = lambda u, v: u[0] * v[0] + u[1] * v[1] - u[2] * v[2]
    pq, pr, qr = dot(p, q), dot(p, w), dot(q, w)
    tq = [qi + pq * pi for qi, pi in zip(q, p)]           # tangent parts at P
    tr = [ri + pr * pi for ri, pi in zip(w, p)]
    rels, gens = (dot(p, p) + 1, dot(q, q) + 1, dot(w, w) + 1), p + q + w
    red1 = reduce_to_zero(dot(tq, tr) - (qr + pq * pr), rels, gens)
    red2 = reduce_to_zero(dot(tq, tq) - (pq**2 - 1), rels, gens)
    gram = 1 - pq**2 - pr**2 - qr**2 - 2 * pq * pr * qr
    red3 = reduce_to_zero(sp.Matrix([p, q, w]).det()**2 - gram, rels, gens)
    red4 = reduce_to_zero(dot(tq, tq) * dot(tr, tr) - dot(tq, tr)**2 - gram, rels, gens)
    F2, X1, X2 = (0, 0, 1), (SA, 0, CA), (SD * x, SD * r, CD)
    place = (sp.expand(dot(X1, X2)), sp.expand(sp.Matrix([F2, X1, X2]).det()))
    ok = all(bool(z) for z in (red1, red2, red3, red4)) and place == (
        sp.expand(SA * SD * x - CA * CD), sp.expand(SA * SD * r))
    lines = (
        "Hyperboloid points P, Q, R (<P,P> = <Q,Q> = <R,R> = -1, <u,v> = u1 v1 + u2 v2 - u3 v3);"
        " q = |PQ|, r = |PR|: <P,Q> = -cosh q, <P,R> = -cosh r.",
        "Tangent parts at P: t_Q = Q + <P,Q> P, t_R = R + <P,R> P; the angle theta at P has "
        "cos(theta) = <t_Q,t_R>/(|t_Q| |t_R|).",
        "(i)   <t_Q,t_R> - (<Q,R> + <P,Q><P,R>): " + red1.describe(),
        "(ii)  <t_Q,t_Q> - (<P,Q>^2 - 1):        " + red2.describe(),
        "      so |t_Q| = sinh q and (i) reads cosh|QR| = cosh q cosh r - sinh q sinh r cos(theta).",
        "(iii) det[P,Q,R]^2 - G, G = 1 - <P,Q>^2 - <P,R>^2 - <Q,R>^2 - 2 <P,Q><P,R><Q,R>: "
        + red3.describe(),
        "(iv)  |t_Q|^2 |t_R|^2 - <t_Q,t_R>^2 - G: " + red4.describe(),
        "      so (sinh q sinh r sin theta)^2 = G = 1 - cosh^2 q - cosh^2 r - cosh^2|QR| "
        "+ 2 cosh q cosh r cosh|QR| (the spherical polynomial G2 with cos -> cosh).",
        "Placement F2 = (0,0,1), X1 = (S_A, 0, C_A), X2 = (S_D x, S_D r, C_D):",
        f"  <X1,X2> = {short(place[0])} = -ce,  det[F2,X1,X2] = {short(place[1])}.",
    )
    return Derivation(_ok(ok), "polynomial reduction modulo <P,P>+1, <Q,Q>+1, <R,R>+1", lines)


def _euler():
    """sin(i z) = i sinh z and cos(i z) = cosh z from the exponential forms (exact)."""
    z = sp.Symbol("z")
    e = lambda t: sp.exp(t, evaluate=False)
    s_iz = (e(sp.I * sp.I * z) - e(-sp.I * sp.I * z)) / (2 * sp.I)   # sin(w) = (e^{iw}-e^{-iw})/2i
    c_iz = (e(sp.I * sp.I * z) + e(-sp.I * sp.I * z)) / 2
    return _zero(s_iz - sp.I * (sp.exp(z) - sp.exp(-z)) / 2) and \
        _zero(c_iz - (sp.exp(z) + sp.exp(-z)) / 2) and \
        sp.sin(sp.I * z) == sp.I * sp.sinh(z) and sp.cos(sp.I * z) == sp.cosh(z)


def laws_printed(ta, tb, tc, al, be, ga, s):
    """The hyperbolic laws of a triangle with sides ta, tb, tc (opposite angles al, be, ga) on
    a sheet of curvature -s^2, each as ``lhs - rhs``: the side law cosh(tc s) = cosh(ta s)
    cosh(tb s) - sinh(ta s) sinh(tb s) cos(ga), the sine rule sin(al)/(sinh(ta s)/s) =
    sin(be)/(sinh(tb s)/s), the angle law cos(ga) = -cos(al) cos(be) + sin(al) sin(be) cosh(tc s)."""
    side = sp.cosh(tc * s) - (sp.cosh(ta * s) * sp.cosh(tb * s)
                              - sp.sinh(ta * s) * sp.sinh(tb * s) * sp.cos(ga))
    sine = sp.sin(al) / (sp.sinh(ta * s) / s) - sp.sin(be) / (sp.sinh(tb * s) / s)
    angle = sp.cos(ga) - (-sp.cos(al) * sp.cos(be) + sp.sin(al) * sp.sin(be) * sp.cosh(tc * s))
    return side, sine, angle


@lru_cache(maxsize=None)
def laws():
    """The hyperbolic side law, sine rule and angle law of a triangle, derived, and each the
    spherical law with sqrt(K) = i sqrt(-K)."""
    lem = minkowski_lemma()
    ta, tb, tc = sp.symbols("t_a t_b t_c", positive=True)         # side lengths
    al, be, ga = sp.symbols("alpha_t beta_t gamma_t", positive=True)  # opposite angles
    sK, s = sp.Symbol("sqrtK", positive=True), sp.Symbol("s", positive=True)
    # spherical laws in t sqrt(K); then sqrt(K) = i s (s = sqrt(-K))
    side_s = sp.cos(tc * sK) - (sp.cos(ta * sK) * sp.cos(tb * sK)
                                + sp.sin(ta * sK) * sp.sin(tb * sK) * sp.cos(ga))
    side_h, sine_h, angle_h = laws_printed(ta, tb, tc, al, be, ga, s)
    sine_s = sp.sin(al) / (sp.sin(ta * sK) / sK) - sp.sin(be) / (sp.sin(tb * sK) / sK)
    angle_s = sp.cos(ga) - (-sp.cos(al) * sp.cos(be) + sp.sin(al) * sp.sin(be) * sp.cos(tc * sK))
    subs = {sK: sp.I * s}
    transfer = [_zero(u.xreplace(subs) - v) for u, v in
                ((side_s, side_h), (sine_s, sine_h), (angle_s, angle_h))]
    # direct derivation in C_t = cosh, S_t = sinh: the three angles from the side law
    Ca, Sa_, Cb, Sb_, Cc, Sc_ = sp.symbols("C_a S_a C_b S_b C_c S_c", real=True)
    G = 1 - Ca**2 - Cb**2 - Cc**2 + 2 * Ca * Cb * Cc
    cos_al, cos_be, cos_ga = ((Cb * Cc - Ca) / (Sb_ * Sc_), (Ca * Cc - Cb) / (Sa_ * Sc_),
                              (Ca * Cb - Cc) / (Sa_ * Sb_))
    rels = (Ca**2 - Sa_**2 - 1, Cb**2 - Sb_**2 - 1, Cc**2 - Sc_**2 - 1)
    gens = (Sa_, Sb_, Sc_, Ca, Cb, Cc)
    gram = reduce_to_zero((Sb_ * Sc_)**2 - (Cb * Cc - Ca)**2 - G, rels, gens)
    # sin(alpha) = sqrt(G)/(S_b S_c), sin(beta) = sqrt(G)/(S_a S_c): sine rule, angle law
    sine = _zero(sp.sqrt(G) / (Sb_ * Sc_) / Sa_ - sp.sqrt(G) / (Sa_ * Sc_) / Sb_)
    angle = reduce_to_zero(cos_ga + cos_al * cos_be - G / (Sb_ * Sc_ * Sa_ * Sc_) * Cc, rels, gens)
    ok = lem.status == "proved" and _euler() and all(transfer) and gram.is_zero and sine and \
        angle.is_zero
    lines = lem.lines + (
        "Triangle with sides a, b, c (scaled by sqrt(-K)) and opposite angles alpha, beta, gamma:",
        "  side law  cosh c = cosh a cosh b - sinh a sinh b cos(gamma)   (lemma above);",
        "  cos(alpha) = (C_b C_c - C_a)/(S_b S_c) etc.; (S_b S_c)^2 - (C_b C_c - C_a)^2 - G: "
        + gram.describe("C_t^2 - S_t^2 - 1") + ",",
        "  G = 1 - C_a^2 - C_b^2 - C_c^2 + 2 C_a C_b C_c is symmetric, so sin(alpha) = sqrt(G)/(S_b S_c),"
        " sin(beta) = sqrt(G)/(S_a S_c):",
        f"  sine rule sin(alpha)/sinh a = sin(beta)/sinh b = sqrt(G)/(S_a S_b S_c): {sine};",
        "  angle law cos(gamma) + cos(alpha) cos(beta) - sin(alpha) sin(beta) cosh c: "
        + angle.describe("C_t^2 - S_t^2 - 1") + ".",
        "Substitution sqrt(K) = i s, s = sqrt(-K): sin(i z) = i sinh z, cos(i z) = cosh z "
        f"(exponential forms, expanded exactly: {_euler()}).",
        "  spherical side law cos(c sqrt K) = cos cos + sin sin cos(gamma) -> hyperbolic side law: "
        f"{transfer[0]}",
        "  spherical sine rule sin(alpha)/(sin(a sqrt K)/sqrt K) = ... -> hyperbolic sine rule: "
        f"{transfer[1]}",
        "  spherical angle law cos(gamma) = -cos cos + sin sin cos(c sqrt K) -> hyperbolic angle law: "
        f"{transfer[2]}",
    )
    return Derivation(_ok(ok), "polynomial reduction (Minkowski vectors, C^2 - S^2 = 1); exact "
                      "expansion of the substitution sqrt(K) = i sqrt(-K)", lines)


# ---------------------------------------------------------------- templates
@lru_cache(maxsize=None)
def hyperbolic_forms():
    """Templates in C_X, S_X, x, r, W_h: the diagonal construction of the spherical
    ``closed_forms`` with the hyperbolic laws.  Triangle F2 X1 X2 (sides a, d, e, angle alpha):
    cos(beta1) = (C_A ce - C_D)/(S_A S_e), sin(beta1) = S_D r/S_e; triangle X1 F1 X2 (sides b,
    c, e, angle gamma): cos(beta2) = (C_B ce - C_C)/(S_B S_e), sin(beta2) = W_h/(S_B S_e);
    S_e^2 = ce^2 - 1; beta = beta1 + beta2, delta = delta1 + delta2.  Keys as closed_forms."""
    ce = CA * CD - SA * SD * x
    se2 = ce**2 - 1
    G2 = 1 - CB**2 - CC**2 - ce**2 + 2 * CB * CC * ce
    cos_b = ((CA * ce - CD) * (CB * ce - CC) - SA * SD * r * Wh) / (SA * SB * se2)
    sin_b = (SA * SD * r * (CB * ce - CC) + (CA * ce - CD) * Wh) / (SA * SB * se2)
    cos_d = ((CD * ce - CA) * (CC * ce - CB) - SA * SD * r * Wh) / (SC * SD * se2)
    sin_d = (SA * SD * r * (CC * ce - CB) + (CD * ce - CA) * Wh) / (SC * SD * se2)
    cos_g = (CB * CC - ce) / (SB * SC)
    sin_g = Wh / (SB * SC)
    gp = -SD * sin_b * sin_d / (SB * r * sin_g)
    kg = sin_b * sin_d * SD / (r**2 * sin_g**2 * SB**2 * SC)
    br = ddg_bracket(SA * SD * r, SA * SB * sin_b, SB * SC * sin_g, SC * SD * sin_d,
                     SA * SD * x, SA * SB * cos_b, SB * SC * cos_g, SC * SD * cos_d)
    return dict(ce=ce, se2=se2, G1=SA**2 * SD**2 * (1 - x**2), G2=G2, cos_alpha=x, sin_alpha=r,
                cos_beta=cos_b, sin_beta=sin_b, cos_gamma=cos_g, sin_gamma=sin_g,
                cos_delta=cos_d, sin_delta=sin_d, gbar=cos_b, gbar_prime=gp, kgbar=kg,
                bracket=br, gbar_second=kg * br)


def _x_rels_h():
    return (Wh**2 - sp.expand(hyperbolic_forms()["G2"]), r**2 + x**2 - 1) + _H_RELS


_X_GENS_H = (Wh, r) + _H_GENS + (x,)


def printed_h():
    """The hyperbolic counterparts of the printed rates, in sinh/cosh of A_h..D_h: the laws
    across the diagonals (eq:supp-sp-cos-1, eq:supp-sp-cos-2), d gamma/d alpha, d delta/d beta,
    d beta/d alpha, gbar', kbar_g and the bracket of eq:supp-sp-ddg (keys as PRINTED)."""
    ch, sh, sn, cs = sp.cosh, sp.sinh, sp.sin, sp.cos
    return {
        "eq:supp-sp-cos-1": (ch(Ah) * ch(Dh) - sh(Ah) * sh(Dh) * cs(alpha),
                             ch(Bh) * ch(Ch) - sh(Bh) * sh(Ch) * cs(gamma)),
        "eq:supp-sp-cos-2": (ch(Ah) * ch(Bh) - sh(Ah) * sh(Bh) * cs(beta),
                             ch(Ch) * ch(Dh) - sh(Ch) * sh(Dh) * cs(delta)),
        "eq:supp-sp-dAlpha-dGamma": sh(Ah) * sh(Dh) * sn(alpha) / (sh(Bh) * sh(Ch) * sn(gamma)),
        "eq:supp-sp-dBeta-dDelta": sh(Ah) * sh(Bh) * sn(beta) / (sh(Ch) * sh(Dh) * sn(delta)),
        "eq:supp-sp-dBeta-dAlpha": -sh(Dh) * sn(delta) / (sh(Bh) * sn(gamma)),
        "eq:supp-sp-dg": -sh(Dh) * sn(beta) * sn(delta) / (sh(Bh) * sn(alpha) * sn(gamma)),
        "eq:kgbar": sn(beta) * sn(delta) * sh(Dh) / (sn(alpha)**2 * sn(gamma)**2 * sh(Bh)**2 * sh(Ch)),
        "eq:supp-sp-ddg-bracket": (-sh(Ah) * sh(Dh) * sn(alpha) * sp.cot(gamma)
                                   - sh(Bh) * sh(Ch) * sn(gamma) * sp.cot(alpha)
                                   - sh(Ah) * sh(Bh) * sn(beta) * sp.cot(delta)
                                   - sh(Ch) * sh(Dh) * sn(delta) * sp.cot(beta)),
    }


def _sss_ssc(f, sides):
    """The arguments of :func:`ddg_bracket` in a template dict: S_alpha, S_beta, S_gamma,
    S_delta, C_alpha, ..., C_delta (eq:sss, eq:ssc) with the side sines (or sinh) ``sides``."""
    s1, s2, s3, s4 = sides
    return (s1 * s4 * f["sin_alpha"], s1 * s2 * f["sin_beta"], s2 * s3 * f["sin_gamma"],
            s3 * s4 * f["sin_delta"], s1 * s4 * f["cos_alpha"], s1 * s2 * f["cos_beta"],
            s2 * s3 * f["cos_gamma"], s3 * s4 * f["cos_delta"])


def _implicit_h(rel_pair, var, dep):
    """d dep/d var from the relation lhs = rhs (sides fixed), solved for the derivative."""
    fn = sp.Function("h")(var)
    rel = (rel_pair[0] - rel_pair[1]).subs(dep, fn)
    return sp.solve(sp.diff(rel, var), sp.Derivative(fn, var))[0].subs(fn, dep)


# ---------------------------------------------------------------- the chain
@lru_cache(maxsize=None)
def chain():
    """Hyperbolic sp-cos-1, eq:supp-sp-dAlpha-dGamma, eq:supp-sp-dBeta-dDelta,
    eq:supp-sp-dBeta-dAlpha, eq:supp-sp-dg and eq:supp-sp-ddg = eq:kgbar * bracket, derived
    from :func:`laws` by the spherical chain and reduced exactly."""
    f, P = hyperbolic_forms(), printed_h()
    ce, se2, G2 = f["ce"], f["se2"], f["G2"]
    L, XR, XG = _H_RELS, _x_rels_h(), _X_GENS_H
    lgens = _H_GENS + (x,)
    G1 = reduce_to_zero(SA**2 * se2 - (CA * ce - CD)**2 - f["G1"], L, lgens)
    G2r = reduce_to_zero(SB**2 * se2 - (CB * ce - CC)**2 - G2, L, lgens)
    # cos(arccos u + arccos v) on the diagonal, from the two triangles
    se = sp.Symbol("S_e", positive=True)
    cb1, sb1 = (CA * ce - CD) / (SA * se), SD * r / se
    cb2, sb2 = (CB * ce - CC) / (SB * se), Wh / (SB * se)
    cd1, sd1 = (CD * ce - CA) / (SD * se), SA * r / se
    cd2, sd2 = (CC * ce - CB) / (SC * se), Wh / (SC * se)
    on_e = lambda u: sp.together(u).xreplace({se: sp.sqrt(se2)})     # S_e^2 = ce^2 - 1
    add = [_zero(on_e(u) - v) for u, v in (
        (cb1 * cb2 - sb1 * sb2, f["cos_beta"]), (sb1 * cb2 + cb1 * sb2, f["sin_beta"]),
        (cd1 * cd2 - sd1 * sd2, f["cos_delta"]), (sd1 * cd2 + cd1 * sd2, f["sin_delta"]))]
    units = [reduce_to_zero(f[f"sin_{n}"]**2 + f[f"cos_{n}"]**2 - 1, XR, XG)
             for n in ("beta", "gamma", "delta")]
    sines = reduce_to_zero(sb1**2 + cb1**2 - 1, (se**2 - se2,) + L + (r**2 + x**2 - 1,),
                           (se, r) + lgens)
    focal = reduce_to_zero(CA * CB - SA * SB * f["cos_beta"] - (CC * CD - SC * SD * f["cos_delta"]),
                           XR, XG)
    # rates by implicit differentiation of the laws across the diagonals
    dg = sp.cancel(_implicit_h(P["eq:supp-sp-cos-1"], alpha, gamma) - P["eq:supp-sp-dAlpha-dGamma"])
    dd = sp.cancel(_implicit_h(P["eq:supp-sp-cos-2"], beta, delta) - P["eq:supp-sp-dBeta-dDelta"])
    d1 = reduce_to_zero(_dx_h(f["gbar"], G2) - f["gbar_prime"], XR, XG)
    d2 = reduce_to_zero(_dx_h(f["gbar_prime"], G2) - f["gbar_second"], XR, XG)
    # gbar'' by differentiation along the motion (trig form), as slit.ddg
    b_, g_, d_ = (sp.Function(n)(alpha) for n in ("beta", "gamma", "delta"))
    back = {b_: beta, g_: gamma, d_: delta}
    fwd = {beta: b_, gamma: g_, delta: d_}
    db_da = P["eq:supp-sp-dBeta-dAlpha"]
    rates = {sp.Derivative(b_, alpha): db_da.subs(fwd),
             sp.Derivative(g_, alpha): P["eq:supp-sp-dAlpha-dGamma"].subs(fwd),
             sp.Derivative(d_, alpha): (P["eq:supp-sp-dBeta-dDelta"] * db_da).subs(fwd)}
    second = sp.diff(P["eq:supp-sp-dg"].subs(fwd), alpha).subs(rates).subs(back) / (-sp.sin(alpha))
    motion = _zero(sp.expand_trig(sp.expand(second - P["eq:kgbar"] * P["eq:supp-sp-ddg-bracket"]))
                   .subs({sp.cot(v): sp.cos(v) / sp.sin(v) for v in (alpha, beta, gamma, delta)}))
    ok = (laws().status == "proved" and G1.is_zero and G2r.is_zero and all(add) and sines.is_zero
          and all(u.is_zero for u in units) and focal.is_zero and dg == 0 and dd == 0
          and d1.is_zero and d2.is_zero and motion)
    lines = (
        "Diagonal X1X2 (e): side law in F2 X1 X2 at F2: ce = cosh(e sqrt(-K)) = C_A C_D - S_A S_D x; "
        "S_e = sinh(e sqrt(-K)) > 0, S_e^2 = ce^2 - 1.",
        "Base angles (side law at X1, X2; sine rule): cos(beta1) = (C_A ce - C_D)/(S_A S_e), "
        "sin(beta1) = S_D r/S_e, cos(beta2) = (C_B ce - C_C)/(S_B S_e), sin(beta2) = W_h/(S_B S_e);",
        "  sin^2 + cos^2 - 1 of beta1: " + sines.describe("S_e^2 - (ce^2 - 1), C^2 - S^2 - 1"),
        "  Gram determinants: (S_A S_e)^2 - (C_A ce - C_D)^2 - S_A^2 S_D^2 (1 - x^2): "
        + G1.describe("C_X^2 - S_X^2 - 1"),
        "  (S_B S_e)^2 - (C_B ce - C_C)^2 - G2h: " + G2r.describe("C_X^2 - S_X^2 - 1"),
        "  so W_h = sqrt(G2h) = S_B S_C sin(gamma) >= 0.",
        "beta = beta1 + beta2, delta = delta1 + delta2 (convex void): addition formulas equal the "
        f"templates cos/sin(beta), cos/sin(delta): {add}",
        f"  gbar(x) = cos(beta) = {short(f['gbar'], 200)}",
        "  sin^2 + cos^2 - 1 for beta, gamma, delta: " + "; ".join(u.describe(H_RELS) for u in units),
        "  the diagonal F1F2 from X1 and from X2 (hyperbolic eq:supp-sp-cos-2): " + focal.describe(H_RELS),
        "Rates (implicit differentiation of the laws across the diagonals, sides fixed):",
        f"  d gamma/d alpha - sinh A sinh D sin(alpha)/(sinh B sinh C sin(gamma)) = {dg}",
        f"  d delta/d beta - sinh A sinh B sin(beta)/(sinh C sinh D sin(delta)) = {dd}",
        "gbar' = d gbar/dx (r' = -x/r, W_h' = G2h'/(2 W_h)) - [-S_D sin(beta) sin(delta)/(S_B r sin(gamma))]: "
        + d1.describe(H_RELS),
        "  (so d beta/d alpha = -sinh D sin(delta)/(sinh B sin(gamma)), the spherical form with sin -> sinh)",
        "gbar'' = d gbar'/dx - kbar_g [bracket], kbar_g = sin(beta) sin(delta) S_D/(r^2 sin^2(gamma) "
        "S_B^2 S_C), bracket = -S_alpha cot(gamma) - S_gamma cot(alpha) - S_beta cot(delta) - "
        "S_delta cot(beta) (S_alpha = S_A S_D sin(alpha), ...): " + d2.describe(H_RELS),
        "  and along the motion (beta, gamma, delta functions of alpha with the rates above): "
        f"d gbar'/d alpha / (-sin alpha) - kbar_g [bracket] = 0: {motion}",
        "So eq:supp-sp-ddg holds for K < 0 with every sin of a scaled length replaced by sinh; "
        "kbar_g > 0 still, the sign of gbar'' is that of the bracket.",
    )
    return Derivation(_ok(ok), "hyperbolic laws + arccos addition + polynomial reduction modulo "
                      "W_h^2 - G2h, r^2 + x^2 - 1, C^2 - S^2 - 1; implicit and formal "
                      "differentiation", lines)


@lru_cache(maxsize=None)
def substitution():
    """The spherical chain with sqrt(K) = i sqrt(-K) is the hyperbolic chain, term by term."""
    f, h, P, Ph = closed_forms(), hyperbolic_forms(), PRINTED, printed_h()
    # (1) sigma maps the spherical relations onto the hyperbolic ones
    rel_s = (cA**2 + sA**2 - 1, cB**2 + sB**2 - 1, cC**2 + sC**2 - 1, cD**2 + sD**2 - 1,
             W**2 - f["G2"], r**2 + x**2 - 1)
    rel_h = _H_RELS + (Wh**2 - h["G2"], r**2 + x**2 - 1)
    rels = [_zero(sigma(u) - v) for u, v in zip(rel_s, rel_h)]
    # (2) the templates: sigma(spherical) = sign * hyperbolic
    signs = dict(ce=1, se2=-1, G1=1, G2=1, cos_beta=1, sin_beta=1, cos_gamma=1, sin_gamma=1,
                 cos_delta=1, sin_delta=1, gbar=1, gbar_prime=1, kgbar=-1)
    rows = {k: _zero(sigma(f[k]) - s * h[k]) for k, s in signs.items()}
    # the bracket is ddg_bracket of the sss/ssc quantities; sigma of each is minus the
    # hyperbolic one, and ddg_bracket is odd (homogeneous of degree 1); gbar'' = kbar_g * bracket
    args_s, args_h = _sss_ssc(f, (sA, sB, sC, sD)), _sss_ssc(h, (SA, SB, SC, SD))
    u = sp.symbols("u1:9")
    odd = _zero(ddg_bracket(*(-v for v in u)) + ddg_bracket(*u))
    built = (f["bracket"] == ddg_bracket(*args_s) and h["bracket"] == ddg_bracket(*args_h)
             and f["gbar_second"] == f["kgbar"] * f["bracket"]
             and h["gbar_second"] == h["kgbar"] * h["bracket"])
    rows["sss/ssc"] = all(_zero(sigma(a) + b) for a, b in zip(args_s, args_h))
    rows["bracket"] = rows["sss/ssc"] and odd and built
    rows["gbar_second"] = rows["bracket"] and rows["kgbar"]
    # (3) d/dx commutes with sigma (W' = G2'/(2W) -> -W_h')
    from .slit_forms import _dx
    comm = [_zero(sigma(_dx(f[k])) - _dx_h(sigma(f[k]), h["G2"])) for k in ("gbar", "gbar_prime")]
    # (4) the printed trig rates with X = i X_h (sin(i z) = i sinh z, cos(i z) = cosh z)
    trig = {}
    for k, v in Ph.items():
        sv = P[k]
        if isinstance(v, tuple):
            trig[k] = all(_zero(sp.expand_trig(a.xreplace(_TO_H)) - b) for a, b in zip(sv, v))
        else:
            trig[k] = _zero(sv.xreplace(_TO_H) - (-v if k in ("eq:kgbar", "eq:supp-sp-ddg-bracket")
                                                  else v))
    ok = _euler() and all(rels) and all(rows.values()) and all(comm) and all(trig.values())
    lines = (
        "sqrt(K) = i s, s = sqrt(-K) > 0: a spherical scaled length X = x sqrt(K) is i X_h, "
        "X_h = x s; sin(X) = i sinh(X_h), cos(X) = cosh(X_h) (exponential forms, exact: "
        f"{_euler()}).",
        "On the algebraic templates this is sigma: c_X -> C_X, s_X -> i S_X, W -> -W_h, "
        "(r, x fixed), a ring homomorphism Q[c, s, W, r, x] -> Q(i)[C, S, W_h, r, x].",
        "(1) sigma of each spherical relation is a hyperbolic relation (c^2 + s^2 - 1 -> C^2 - S^2 - 1, "
        f"W^2 - G2 -> W_h^2 - G2h, r^2 + x^2 - 1 fixed): {rels};",
        "    so a numerator in the ideal of the spherical relations maps into the ideal of the "
        "hyperbolic ones: every spherical reduction to 0 (slit.gbar, slit.dbeta, slit.ddg) transfers.",
        "(2) branches: s_X = +sqrt(1 - c_X^2) -> i S_X with S_X = sinh X_h > 0; s_e -> i S_e; "
        "W = s_B s_C sin(gamma) >= 0 -> (i S_B)(i S_C) sin(gamma) = -W_h, W_h = S_B S_C sin(gamma) >= 0;",
        "    r = sin(alpha) >= 0 unchanged: each root lands on the branch the hyperboloid "
        "construction uses (none is chosen).",
        "(3) templates: sigma(spherical) - sign * hyperbolic, expanded exactly (sign -1 for s_e^2 "
        "and kbar_g); the bracket: sigma of each sss/ssc quantity (eq:sss, eq:ssc) is minus the "
        "hyperbolic one and the bracket is odd in them, so sign -1; gbar'' = kbar_g * bracket: +1:",
        "    " + ", ".join(f"{k}: {v}" for k, v in rows.items()),
        f"(4) sigma(d/dx T) = d/dx sigma(T) for T = gbar, gbar': {comm}",
        "(5) printed rates with X = i X_h (SymPy's sin(i z) = i sinh z, cos(i z) = cosh z), equal to "
        "the hyperbolic rates of hyperbolic.chain (kbar_g and the bracket with sign -1):",
        "    " + ", ".join(f"{k}: {v}" for k, v in trig.items()),
        "So the continuation sqrt(K) -> i sqrt(-K) of numeric.slits.coefficients is the hyperbolic "
        "geometry, step by step, not an assumption.",
    )
    return Derivation(_ok(ok), "exact expansion of sigma(spherical) - hyperbolic for every "
                      "relation, template and rate (Gaussian rationals, no simplify)", lines)


def values(a, b, c, d, K, x_value):
    """``(gbar, gbar', gbar'')`` of the hyperbolic templates at exact sides a..d > 0,
    K < 0 and x = cos(alpha) in (-1, 1), as SymPy numbers (``sinh``, ``cosh``, ``sqrt`` of
    rationals; evaluate with ``evalf``).  W_h = +sqrt(G2h) (a convex void: G2h >= 0)."""
    from .inputs import as_exact

    vals = [as_exact(v, n, "(0, inf)") for v, n in zip((a, b, c, d), ("a", "b", "c", "d"))]
    Kv = as_exact(K, "K", "(-inf, 0)")
    xv = as_exact(x_value, "x", "(-1, 1)")
    if not (Kv < 0 and all(v > 0 for v in vals) and -1 < xv < 1):
        raise ValueError("values needs sides > 0, K < 0 and x in (-1, 1)")
    s = sp.sqrt(-Kv)
    sub = {}
    for v, cs, sn in zip(vals, (CA, CB, CC, CD), (SA, SB, SC, SD)):
        sub.update({cs: sp.cosh(v * s), sn: sp.sinh(v * s)})
    sub.update({x: xv, r: sp.sqrt(1 - xv**2)})
    f = hyperbolic_forms()
    G2 = f["G2"].xreplace(sub)
    sub[Wh] = sp.sqrt(G2)
    return tuple(f[k].xreplace(sub) for k in ("gbar", "gbar_prime", "gbar_second"))


def mobius_printed(x_, CA_, SA_, CB_, SB_):
    """gbar(x) = (S_A S_B - x (1 + C_A C_B)) / ((1 + C_A C_B) - x S_A S_B) for a = c, b = d on a
    hyperbolic sheet: g^e(-x) of eq:gei (g_i(y) = gbar(-y), eq:supp-sp-gi) with c_X -> C_X,
    s_X -> i S_X."""
    return (SA_ * SB_ - x_ * (1 + CA_ * CB_)) / ((1 + CA_ * CB_) - x_ * SA_ * SB_)


@lru_cache(maxsize=None)
def mobius_case():
    """a = c, b = d, K < 0: gbar is the Moebius map :func:`mobius_printed` and
    gbar'' = -2 S_A S_B (C_A + C_B)^2 / (1 + C_A C_B - S_A S_B x)^3 < 0 on (-1, 1)."""
    f = hyperbolic_forms()
    sub = {CC: CA, SC: SA, CD: CB, SD: SB}
    G2 = sp.expand(f["G2"].xreplace(sub))
    w_ok = reduce_to_zero((SA * SB * r)**2 - G2, (r**2 + x**2 - 1,) + _H_RELS, (r,) + _H_GENS + (x,))
    g = f["gbar"].xreplace(sub).xreplace({Wh: SA * SB * r})
    ge = mobius_printed(x, CA, SA, CB, SB)
    red = reduce_to_zero(g - ge, (r**2 + x**2 - 1,) + _H_RELS, (r,) + _H_GENS + (x,))
    p_, q_ = 1 + CA * CB, SA * SB
    second = sp.diff(ge, x, 2)
    closed = -2 * q_ * (CA + CB)**2 / (p_ - q_ * x)**3
    red2 = reduce_to_zero(second - closed, _H_RELS, _H_GENS + (x,))
    # p - q x >= p - q = 1 + cosh(A - B) > 0 for x <= 1
    low = reduce_to_zero(p_ - q_ - (1 + (CA * CB - SA * SB)), (), _H_GENS)
    # the spherical counterpart: sigma maps +2 s_A s_B (c_A + c_B)^2/(..)^3 onto the closed form
    sph = 2 * sA * sB * (cA + cB)**2 / ((1 + cA * cB) + x * sA * sB)**3
    transfer = _zero(sigma(sph) - closed)
    ok = w_ok.is_zero and red.is_zero and red2.is_zero and low.is_zero and transfer
    lines = (
        "a = c, b = d (so a + b = c + d): the triangles X1 F1 X2 and X2 F2 X1 are congruent, gamma = alpha,",
        "  W_h = S_B S_C sin(gamma) = S_A S_B r:  (S_A S_B r)^2 - G2h: " + w_ok.describe(
            "r^2 + x^2 - 1, C^2 - S^2 - 1"),
        "  gbar template - (S_A S_B - x (1 + C_A C_B))/((1 + C_A C_B) - x S_A S_B): "
        + red.describe("r^2 + x^2 - 1, C^2 - S^2 - 1"),
        "  (g^e(-x), the Moebius map of eq:gei with s_X -> i S_X).  Its second derivative:",
        "  gbar'' + 2 S_A S_B (C_A + C_B)^2/(1 + C_A C_B - S_A S_B x)^3: "
        + red2.describe("C_X^2 - S_X^2 - 1") + "  (p^2 - q^2 = (C_A + C_B)^2, p = 1 + C_A C_B, q = S_A S_B);",
        "  p - q x >= p - q = 1 + cosh(A_h - B_h) >= 2 for x <= 1: " + low.describe() + ";",
        "  S_A, S_B > 0, so gbar'' < 0 at every x in (-1, 1), for every a, b > 0 and K < 0.",
        "Spherical counterpart: gbar'' = +2 s_A s_B (c_A + c_B)^2/((1 + c_A c_B) + s_A s_B x)^3 > 0; sigma of it "
        f"is the hyperbolic form: {transfer}.",
    )
    return Derivation(_ok(ok), "polynomial reduction modulo r^2 + x^2 - 1, C^2 - S^2 - 1 "
                      "(exact); sign of a product of positive factors", lines)


def evaluate(expr, env):
    """The value of a template (sums, products, integer powers of symbols and rationals) with
    the numbers ``env[symbol]`` (any numbers closed under + - * /, e.g. mpmath or arb balls).
    The tree is walked node by node; nothing is converted to text."""
    if expr.is_Symbol:
        return env[expr]
    if expr.is_Rational:
        one = next(iter(env.values())) * 0 + 1
        return one * int(expr.p) / int(expr.q)
    if expr.is_Add or expr.is_Mul:
        vals = [evaluate(t, env) for t in expr.args]
        out = vals[0]
        for v in vals[1:]:
            out = out + v if expr.is_Add else out * v
        return out
    if expr.is_Pow and expr.exp.is_Integer:
        b, n = evaluate(expr.base, env), int(expr.exp)
        out = b
        for _ in range(abs(n) - 1):
            out = out * b
        return out if n > 0 else (out * 0 + 1) / out
    raise ValueError(f"evaluate: unsupported node {expr.func.__name__} (templates only)")


def numeric_values(a, b, c, d, K, x_value, ctx):
    """``(gbar, gbar', gbar'')`` of the hyperbolic templates at sides a..d > 0, K < 0 and
    x = cos(alpha), as numbers of the mpmath context ``ctx`` (its precision); W_h =
    +sqrt(G2h) and r = +sqrt(1 - x^2).  The same templates as :func:`values`."""
    s = ctx.sqrt(-ctx.mpf(K))
    env = {}
    for v, cs, sn in zip((a, b, c, d), (CA, CB, CC, CD), (SA, SB, SC, SD)):
        t = ctx.mpf(v) * s
        env.update({cs: ctx.cosh(t), sn: ctx.sinh(t)})
    xv = ctx.mpf(x_value)
    env.update({x: xv, r: ctx.sqrt(1 - xv * xv)})
    f = hyperbolic_forms()
    env[Wh] = ctx.sqrt(evaluate(f["G2"], env))
    return tuple(evaluate(f[k], env) for k in ("gbar", "gbar_prime", "gbar_second"))


#: the scale lam = (a + b) sqrt(-K) and the scale-free side functions of :func:`regular_forms`
LAM = sp.Symbol("lambda", nonnegative=True)
SIGMAS = sp.symbols("sigma_A sigma_B sigma_C sigma_D", positive=True)
KAPPAS = sp.symbols("kappa_A kappa_B kappa_C kappa_D", positive=True)
W_REG = sp.Symbol("w", nonnegative=True)


@lru_cache(maxsize=None)
def regular_forms():
    """The sign data of gbar'' without the powers of the scale: with X_h = m_X lam,
    C_X = 1 + lam^2 kappa_X, S_X = lam sigma_X (sigma = sinh(m lam)/lam, kappa = (cosh(m lam) -
    1)/lam^2, both -> m, m^2/2 as lam -> 0) and W_h = lam^2 w:  G2h = lam^4 G (``"G2"``), and each
    sss/ssc quantity (S_alpha .. C_delta, eq:sss, eq:ssc) is lam^2 times a ratio ``"q"`` of two
    polynomials (n, d); the identities are checked exactly (``"ok"``)."""
    h = hyperbolic_forms()
    sub = {Wh: LAM**2 * W_REG}
    for cs, sn, s_, k_ in zip((CA, CB, CC, CD), (SA, SB, SC, SD), SIGMAS, KAPPAS):
        sub.update({cs: 1 + LAM**2 * k_, sn: LAM * s_})
    G2 = sp.expand(h["G2"].xreplace(sub))
    G = sp.expand(sp.cancel(G2 / LAM**4))
    ok = sp.expand(G2 - LAM**4 * G) == 0 and G.is_polynomial(LAM)
    qs = []
    for q in _sss_ssc(h, (SA, SB, SC, SD)):
        n, d = (sp.expand(v) for v in sp.fraction(sp.together(q.xreplace(sub))))
        kn, kd = (min(m[0] for m in sp.Poly(v, LAM).monoms()) for v in (n, d))
        n, d = sp.expand(sp.cancel(n / LAM**kn)), sp.expand(sp.cancel(d / LAM**kd))
        ok = ok and kn - kd == 2 and n.is_polynomial(LAM) and d.is_polynomial(LAM) and \
            _zero(q.xreplace(sub) - LAM**2 * n / d)
        qs.append((n, d))
    return {"G2": G, "q": tuple(qs), "ok": ok}
