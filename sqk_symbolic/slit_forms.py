"""Closed forms of a slit in x = cos(alpha): gbar, gbar', gbar'' (sp-cos-1, eq:supp-sp-dg,
eq:supp-sp-ddg, eq:kgbar) as templates in c_X, s_X, x, r = sin(alpha), W = sqrt(G2),
their plane (K = 0) forms, and the exact K -> 0 limit between the two.

    ce = cos(e sqrt K) = c_A c_D + s_A s_D x                      (diagonal X1X2)
    G2 = 1 - c_B**2 - c_C**2 - ce**2 + 2 c_B c_C ce = (s_B s_C sin gamma)**2.

The library :mod:`sqk_symbolic.loop` substitutes numbers into these templates; the proof
steps of :mod:`sqk_symbolic.slit` reduce them.  Re-exported by :mod:`sqk_symbolic.slit`.
"""
from __future__ import annotations

from functools import lru_cache

import sympy as sp

from .algebra import reduce_to_zero
from .void import (Derivation, ddg_bracket, _ok, _LEN_RELS, _LEN_GENS, A, B, C, D, alpha, beta,
                   gamma, delta, cA, sA, cB, sB, cC, sC, cD, sD, cb, sb, cg, sg, cd, sd, x, r, W,
                   pa, pb, pc, pd)

__all__ = [
    "closed_forms", "planar_forms", "eps_limit", "planar_limit", "planar_check", "X_RELS",
    "LEN_RELS",
]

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
    forms = closed_forms()
    if not isinstance(name, str) or name not in forms:
        raise ValueError(f"name must be one of the closed_forms() keys {sorted(forms)}, got {name!r:.60}")
    eps, w, sub = _EPS, _W_SCALED, _eps_sub()
    num, den = sp.fraction(sp.together(forms[name]))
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
