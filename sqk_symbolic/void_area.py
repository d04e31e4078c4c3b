"""Triangle areas of the void and the identities they give (SM Sec. II: eq:supp-tanSalpha2,
eq:supp-sp-dS_alpha, eq:supp-sp-dS_gamma, eq:supp-sp-id, eq:supp-sp-dBeta-dAlpha-0,
eq:supp-sp-dBeta-dAlpha, eq:supp-sp-id-2).

The triangles F2 X1 X2 and X1 F1 X2 on the diagonal X1X2 have areas S_alpha, S_gamma with
K S = angle excess (Girard); their derivatives A, B, the angle sum of the void and the
derivative d beta / d alpha follow.  Re-exported by :mod:`sqk_symbolic.slit`.
"""
from __future__ import annotations

from functools import lru_cache

import sympy as sp

from .algebra import reduce_to_zero, short
from .slit_forms import (closed_forms, X_RELS, _x_rels, _X_GENS, _dx)
from .void import (Derivation, PRINTED, _ok, _alg, _LEN_TRIG, A, B, C, D, alpha, beta, gamma,
                   delta, cA, sA, cB, sB, cC, sC, cD, sD, ca, sa, x, r, W)

__all__ = [
    "area", "A_form", "B_form", "anglesum", "dbeta0", "dbeta", "id2",
]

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
    lhs, rhs = (side.subs(where) for side, where in zip(PRINTED["eq:supp-sp-id"], (split, girard)))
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
    printed = PRINTED["eq:supp-sp-dBeta-dAlpha-0"]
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
    Aexpr = _alg(PRINTED["eq:supp-sp-dS_alpha"]).xreplace({ca: x})   # denominator = 1 + ce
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
