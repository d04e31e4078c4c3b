"""gbar, its derivatives and the slit functions g_i (sp-cos-1, eq:supp-sp-dg, eq:supp-sp-gi,
eq:supp-sp-dgi, eq:sp-dfi, eq:supp-sp-ddg, eq:kgbar, eq:supp-sp-ddgi).

gbar(x) = cos(beta) from the diagonal construction (:func:`gbar_form`), its value at the
compact state (:func:`compact_state`), gbar' by the chain rule (:func:`gbar_prime_form`),
gbar'' by differentiation along the motion (:func:`ddg`) and the composition rules of
g_i(y) = gbar(-y).  Re-exported by :mod:`sqk_symbolic.slit`.
"""
from __future__ import annotations

from functools import lru_cache

import sympy as sp

from .algebra import reduce_to_zero
from .slit_forms import (closed_forms, X_RELS, LEN_RELS, _x_rels, _X_GENS, _dx)
from .void_area import dbeta
from .void import (Derivation, PRINTED, _ok, _alg, _LEN_RELS, _LEN_GENS, A, B, C, D, alpha, beta,
                   gamma, delta, cA, sA, cB, sB, cC, sC, cD, sD, cb, x, r, W)

__all__ = [
    "gbar_form", "compact_state", "gbar_prime_form", "gi", "dgi", "ddg", "kgbar", "ddgi",
    "void_hypotheses",
]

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
    expr = (num - PRINTED["eq:cb"] * den).xreplace({cD: Dsub[0], sD: Dsub[1]})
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
    ok = red.is_zero and kite.is_zero and g2fac.is_zero and at1 == PRINTED["eq:cb"]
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


_VOID_SYMBOLS = (alpha, beta, gamma, delta, A, B, C, D)
#: the same names without SymPy assumptions (the hypotheses below are the only facts used)
_PLAIN = {v: sp.Symbol(v.name) for v in _VOID_SYMBOLS}


def void_hypotheses():
    """The hypotheses of a deployed convex void, as strict linear inequalities: the four angles
    in (0, pi) (open deployment range) and the scaled lengths A, B, C, D in (0, pi)."""
    from .signs import Hypotheses

    return Hypotheses([h for v in _PLAIN.values() for h in (0 < v, v < sp.pi)])


def _sign_lines(expr, want):
    from .signs import sign

    sg, trace = sign(expr.xreplace(_PLAIN), void_hypotheses())
    return sg == want, [f"sign calculus, hypotheses {', '.join(s_ + ' in (0, pi)' for s_ in ('alpha', 'beta', 'gamma', 'delta', 'A', 'B', 'C', 'D'))}:",
                        *("  " + t_ for t_ in trace)]


@lru_cache(maxsize=None)
def gi():
    """eq:supp-sp-gi: g_i(y) = gbar(-y) from cos(alpha_i) = -cos(beta_{i+1})."""
    y = sp.Symbol("y")
    G = sp.Function("gbar")
    b_next = sp.Symbol("beta_next")
    # eq:supp-cosalphai: alpha_i = pi - beta_{i+1} at the shared hinge (panel angles sum to pi)
    cos_alpha_i = sp.cos(PRINTED["eq:supp-cosalphai"])
    step1 = sp.simplify(cos_alpha_i + sp.cos(b_next))
    # eq:cb for slit i, cos(beta_i) = gbar(cos(alpha_i)), as a function of y = cos(beta_{i+1})
    composed = G(cos_alpha_i).subs(sp.cos(b_next), y)
    step2 = sp.simplify(composed - G(-y))
    lines = (
        "cos(beta_i) = gbar(cos(alpha_i)) (eq:cb) and alpha_i = pi - beta_{i+1} (eq:supp-cosalphai).",
        f"cos(pi - beta_{{i+1}}) + cos(beta_{{i+1}}) = {step1}  (SymPy)",
        f"gbar(cos(alpha_i)) - gbar(-y) with y = cos(beta_{{i+1}}) = {step2}  (SymPy, gbar undefined)",
        "so cos(beta_i) = gbar(-cos(beta_{i+1})) =: g_i(cos(beta_{i+1})).",
    )
    return Derivation(_ok(step1 == 0 and step2 == 0),
                      "exact substitution with gbar an undefined function (SymPy)", lines)


@lru_cache(maxsize=None)
def dgi():
    """eq:supp-sp-dgi and main-text eq:sp-dfi (sign), g_i' > 0."""
    y, t = sp.Symbol("y"), sp.Symbol("t")
    G = sp.Function("gbar")
    d1 = sp.diff(G(-y), y)
    chain = sp.simplify(d1 + sp.Subs(sp.Derivative(G(t), t), t, -y))
    # main text: g_i' = -gbar'(-y) = +s_D sin beta sin delta / (s_B sin alpha sin gamma)
    sign = sp.cancel(-PRINTED["eq:supp-sp-dg"] - PRINTED["eq:sp-dfi"])
    positive, sl = _sign_lines(PRINTED["eq:sp-dfi"], "positive")
    lines = (
        f"d/dy gbar(-y) + gbar'(-y) = {chain}  (SymPy, gbar an undefined function)"
        "  => g_i'(y) = -gbar'(-y)  (eq:supp-sp-dgi).",
        f"-[eq:supp-sp-dg] - [main text eq:sp-dfi] = {sign}: the main text's positive sign is the minus of",
        "eq:supp-sp-dgi applied to the negative gbar'; consistent.",
        "g_i' = [eq:sp-dfi] > 0:", *sl,
    )
    return Derivation(_ok(chain == 0 and sign == 0 and positive),
                      "chain rule (SymPy, undefined function) + computed sign argument", lines)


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
    """eq:kgbar: kbar_g > 0 (computed sign argument on the open deployment range)."""
    positive, sl = _sign_lines(PRINTED["eq:kgbar"], "positive")
    lines = (
        f"kbar_g = {sp.sstr(PRINTED['eq:kgbar'])}.",
        *sl,
        "(At alpha, gamma -> 0 or pi, i.e. the ends of the range, kbar_g is not defined.)",
    )
    return Derivation(_ok(positive), "computed sign argument (sqk_symbolic.signs)", lines)


@lru_cache(maxsize=None)
def ddgi():
    """eq:supp-sp-ddgi: g_i''(y) = gbar''(-y)."""
    y, t = sp.Symbol("y"), sp.Symbol("t")
    G = sp.Function("gbar")
    d2 = sp.diff(G(-y), y, 2)
    diff = sp.simplify(d2 - PRINTED["eq:supp-sp-ddgi"] * sp.Subs(sp.Derivative(G(t), (t, 2)), t, -y))
    lines = (
        "g_i(y) = gbar(-y) => g_i''(y) = (-1)^2 gbar''(-y) = gbar''(-y)   (chain rule twice).",
        f"d^2/dy^2 gbar(-y) - gbar''(-y) = {diff}  (SymPy, gbar an undefined function)",
    )
    return Derivation(_ok(diff == 0), "chain rule (SymPy, undefined function)", lines)
