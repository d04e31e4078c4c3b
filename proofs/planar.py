"""SM Sec. V and main-text Corollary 2: planar tessellations as the K -> 0 limit.

Run: ``python -m proofs planar``.  The limits are derived from the spherical objects of
:mod:`sqk_symbolic.ellipse` by scaling all lengths by eps on the unit sphere (the same as
K = eps^2 at fixed lengths) and expanding in eps (:mod:`sqk_symbolic.planar`); the planar
formulas are then re-proved exactly in the planar ellipse coordinates.
"""
from __future__ import annotations

from functools import lru_cache

import sympy as sp

from proofs import convexity as C
from proofs.core import Lemma, checked, failed, proved

LEMMA = Lemma(
    "planar", "Planar tessellations (SM Sec. V, Corollary 2)",
    "Scale every length by eps on the unit sphere (F = eps f, L = eps l; equivalently K = eps^2) and "
    "expand the spherical expressions of SM Sec. III in eps.  All building blocks (sin, cos, sec, "
    "tan of eps f, eps l and the square roots k^f_j, w) are analytic at eps = 0, so products of their "
    "truncated Taylor polynomials give the exact low-order coefficients.  Planar ellipse: "
    "F1 = (-f, 0), F2 = (f, 0), X_j = (l c_j, m s_j), m = sqrt(l^2 - f^2) (relation m^2 = l^2 - f^2).",
)

_STATUS = {}


def _Pl():
    from sqk_symbolic import planar
    return planar


_line = C.red_line
_step, _run_one = C.step_registry(LEMMA, _STATUS)


@_step("planar.ellipse", equation="eq:fandx",
       claim="As eps -> 0 the eps-scaled spherical ellipse, blown up by 1/eps in the tangent plane at (0,0,1), "
             "tends to the planar ellipse F1,2 = (-+f, 0), X_j = (l cos th_j, sqrt(l^2 - f^2) sin th_j); there "
             "|F2X_j| = l - f cos th_j, |F1X_j| = l + f cos th_j, so a = l - f c1, b = l + f c1, c = l + f c2, d = l - f c2.")
def _ellipse():
    Pl = _Pl()
    lv = Pl.limit_vertices()
    P = Pl.P
    expect = {"F1": (-P.f, 0), "F2": (P.f, 0), "X1": (P.l * P.c1, P.m * P.s1), "X2": (P.l * P.c2, P.m * P.s2)}
    ok = True
    lines = ["x, y coordinates of the eps-scaled unit-sphere vertices: [eps^0, eps^1, eps^2] coefficients:"]
    for n, (xs, ys, zs) in lv.items():
        good = (xs[0] == 0 and ys[0] == 0 and xs[2] == 0 and ys[2] == 0 and zs[0] == 1 and zs[1] == 0
                and Pl.preduce(xs[1] - expect[n][0])[1].is_zero and Pl.preduce(ys[1] - expect[n][1])[1].is_zero)
        ok &= good
        lines.append(f"  {n}: x = {sp.sstr(xs)}, y = {sp.sstr(ys)}, z = [{zs[0]}, {zs[1]}, ...]")
    lines.append("z = 1 + O(eps^2) for all four, so the rescaled picture tends to the planar ellipse above.")
    F1, F2, X1, X2 = Pl.planar_vertices_sym()
    checks = {}
    for j, (X, c) in enumerate(((X1, P.c1), (X2, P.c2)), 1):
        checks[f"|F2X{j}|^2 - (l - f c{j})^2"] = Pl.preduce((X - F2).dot(X - F2) - (P.l - P.f * c)**2)
        checks[f"|F1X{j}|^2 - (l + f c{j})^2"] = Pl.preduce((X - F1).dot(X - F1) - (P.l + P.f * c)**2)
    ok &= all(r[1].is_zero for r in checks.values())
    lines += [_line(k, v) for k, v in checks.items()]
    lines.append("l -+ f c_j > 0 (f < l), so the distances are l -+ f c_j; sum 2l.  This is also the eps -> 0")
    lines.append("limit of the spherical sides L -+ sigma_j, sin sigma_j = sin(eps f) c_j => sigma_j = eps f c_j + O(eps^3).")
    return (proved if ok else failed)("truncated Taylor series (exact coefficients) + polynomial reduction", *lines)


@_step("planar.angles", equation="eq:sss",
       claim="The spherical P's and Q's (eq:sss, eq:ssc) are eps^2 times the planar cross / dot products "
             "(ad sin(alpha), ad cos(alpha), ...) + O(eps^3), so all four angles converge to the planar angles.")
def _angles():
    Pl = _Pl()
    res = Pl.limit_triple_products()
    ok = all(all(lead) and red[1].is_zero for lead, red in res.values())
    lines = ["planar P = cross, Q = dot of the two edges at the vertex (F2: X1 - F2, X2 - F2; X1: F1 - X1, F2 - X1; ...)."]
    for k, (lead, red) in res.items():
        lines.append(f"  {k}: eps^0, eps^1 coefficients vanish: {lead[0] and lead[1]};"
                     + _line(" eps^2 coefficient - planar", red)[1:])
    lines.append("Hence (P, Q)(eps)/eps^2 -> (P~, Q~) with P~ > 0 on convex planar voids, and")
    lines.append("alpha(eps) = atan2(P, Q) -> atan2(P~, Q~) = planar alpha, likewise beta, gamma, delta.")
    return (proved if ok else failed)("truncated Taylor series + polynomial reduction", *lines)


@_step("planar.dg", equation="eq:supp-pl-dg",
       claim="K -> 0 in eq:supp-sp-dg gives g~' = -d sin(beta) sin(delta)/(b sin(alpha) sin(gamma)) < 0.")
def _dg():
    eps = _Pl().EPS
    b, d = sp.symbols("b d", positive=True)
    ratio = sp.series(sp.sin(eps * d) / sp.sin(eps * b), eps, 0, 3).removeO()
    lead = sp.simplify(ratio.subs(eps, 0))
    ok = sp.simplify(lead - d / b) == 0
    st_dg, _ = C._cite("gbar_prime_form")
    ok = ok and st_dg == "proved"
    lines = [
        f"Cited eq:supp-sp-dg (sqk_symbolic.slit.gbar_prime_form): {st_dg}.",
        "eq:supp-sp-dg: gbar' = -sin(d sqrt K) sin(beta) sin(delta)/(sin(b sqrt K) sin(alpha) sin(gamma)).",
        f"sin(eps d)/sin(eps b) = {sp.sstr(sp.expand(ratio))} + O(eps^3) -> {sp.sstr(lead)}; the angles converge",
        "(planar.angles), so the limit is -d sin(beta) sin(delta)/(b sin(alpha) sin(gamma)) = eq:supp-pl-dg,",
        "as printed.  All factors positive: g~' < 0, g~_i' = -g~'(-y) > 0.",
    ]
    return (proved if ok else failed)("series (SymPy) + limit of the angles", *lines)


@_step("planar.tfi", equation="eq:supp-pl-tfi",
       claim="Series of eq:supp-sp-tfi: N = eps^2 (t~1 + t~2 l^2) + O(eps^3), D = eps^2 (t~3 + t~4 l^2) + O(eps^3) "
             "with t~_i exactly as printed in eq:supp-pl-tfi.")
def _tfi():
    Pl = _Pl()
    lim = Pl.limit_tf()
    (d1, d2, d3, d4), (N2, D2) = Pl.planar_tf_derived()
    printed = Pl.planar_tf_printed()
    reds = [Pl.preduce(a - b) for a, b in zip((d1, d2, d3, d4), printed)]
    # t~2, t~4 must also be the eps^0 limits of t2, t4 (not just the l^2-parts)
    reds.append(Pl.preduce(lim["t2"][0] - printed[1]))
    reds.append(Pl.preduce(lim["t4"][0] - printed[3]))
    low = all(c == 0 for c in (lim["N"][0], lim["N"][1], lim["D"][0], lim["D"][1]))
    ok = low and all(r[1].is_zero for r in reds)
    fmt = lambda v: "[" + ", ".join(sp.sstr(sp.factor(c)) for c in v) + "]"
    lines = [
        "F = eps f: k^f_j = sqrt(1 + s_j^2 tan^2(eps f)) = 1 + O(eps^2); sin^2(eps f) tan^2(eps f) = O(eps^4).",
        f"  t1 = {fmt(lim['t1'])} (eps^0..eps^2),   t3 = {fmt(lim['t3'])}",
        f"  t2 -> {sp.sstr(sp.factor(lim['t2'][0]))},   t4 -> {sp.sstr(sp.factor(lim['t4'][0]))}",
        f"  N: eps^0, eps^1 coefficients {sp.sstr(lim['N'][:2])}; eps^2 coefficient = t~1 + t~2 l^2 with",
        f"     t~1 = {sp.sstr(sp.factor(d1))},  t~2 = {sp.sstr(sp.factor(d2))}",
        f"  D: eps^0, eps^1 coefficients {sp.sstr(lim['D'][:2])}; eps^2 coefficient = t~3 + t~4 l^2 with",
        f"     t~3 = {sp.sstr(sp.factor(d3))},  t~4 = {sp.sstr(sp.factor(d4))}",
        "Derived minus printed eq:supp-pl-tfi (t~1, t~2, t~3, t~4, and lim t2 - t~2, lim t4 - t~4):",
    ]
    lines += [_line(n, r) for n, r in zip(("t~1", "t~2", "t~3", "t~4", "lim t2", "lim t4"), reds)]
    lines.append("t~3 = f^2 (sin th1 - sin th2)^2: the k-factors of t^f_3 tend to 1, as printed (no erratum).")
    return (proved if ok else failed)("truncated Taylor series + polynomial reduction", *lines)


@lru_cache(maxsize=None)
def _analytic_limit():
    """Series of the diagonal and of the arccos argument of sp-cos-1 at lengths eps a, ..."""
    eps = _Pl().EPS
    a, b, c, d = sp.symbols("a b c d", positive=True)
    x = sp.Symbol("x", real=True)
    ce = sp.cos(eps * a) * sp.cos(eps * d) + sp.sin(eps * a) * sp.sin(eps * d) * x
    half_e2 = sp.series((1 - ce) / eps**2, eps, 0, 2).removeO()
    ok = sp.expand(half_e2 - (a**2 + d**2 - 2 * a * d * x) / 2) == 0
    return ok, half_e2


@_step("planar.ddgp", equation="eq:supp-pl-ddgp",
       claim="g~'' = lim_{K->0} gbar'' = k~_g (f^2 - l^2)/(sin th1 sin th2) (t~1 + t~2 l^2)/(t~3 + t~4 l^2), "
             "k~_g = d sin(beta) sin(delta)/(b^2 c sin^2(alpha) sin^2(gamma)); confirmed exactly in planar coordinates.")
def _ddgp():
    Pl = _Pl()
    lim = Pl.limit_tf()
    eps = Pl.EPS
    b, c, d = sp.symbols("b c d", positive=True)
    kfac = sp.series(eps**2 * sp.sin(eps * d) / (sp.sin(eps * b)**2 * sp.sin(eps * c)), eps, 0, 2).removeO()
    okk = sp.simplify(kfac.subs(eps, 0) - d / (b**2 * c)) == 0
    pre2 = lim["prefactor"]
    okp = pre2[0] == 0 and pre2[1] == 0 and sp.simplify(pre2[2] - (Pl.P.f**2 - Pl.P.l**2) / (Pl.P.s1 * Pl.P.s2)) == 0
    red = Pl.check_planar_ddgp()
    okr = red[1].is_zero
    oka, half_e2 = _analytic_limit()
    st_tfi = _run_one("planar.tfi")
    st_ang = _run_one("planar.angles")
    st_sph = C._run_one("convexity.ddgp")
    st_ddg, _ = C._cite("ddg")
    ok = (okk and okp and okr and oka and st_tfi == "proved" and st_ang == "proved"
          and st_sph == "proved" and st_ddg == "proved")
    lines = [
        "gbar'' = kbar_g * prefactor * N / D at every eps > 0: eq:supp-sp-ddg (cited sqk_symbolic.slit.ddg:",
        f"{st_ddg}) with the t^f form of the bracket (convexity.ddgp: {st_sph}).",
        f"  eps^2 sin(eps d)/(sin^2(eps b) sin(eps c)) -> d/(b^2 c): {okk} (series), angles converge",
        "  (planar.angles): eps^2 kbar_g -> k~_g, as printed.",
        f"  prefactor = eps^2 (f^2 - l^2)/(s1 s2) + O(eps^3): {okp};  N/D -> (t~1 + t~2 l^2)/(t~3 + t~4 l^2) (planar.tfi).",
        "  Product: kbar_g * prefactor * N/D -> k~_g (f^2 - l^2)/(s1 s2) (t~1 + t~2 l^2)/(t~3 + t~4 l^2) = eq:supp-pl-ddgp.",
        "Limit and derivative commute: at fixed planar data (a, b, c, d, x = cos alpha) the slit with lengths",
        "eps a, ... on the unit sphere has cos(eps e) = cos(eps a) cos(eps d) + sin(eps a) sin(eps d) x with",
        f"  (1 - cos(eps e))/eps^2 = {sp.sstr(half_e2)} + O(eps^2) (= e^2/2 planar): {oka};",
        "so every argument of the arccos in sp-cos-1 is an analytic function of (x, eps) near eps = 0 whose",
        "eps = 0 value is the planar cosine law; gbar(x; eps) is real-analytic in (x, eps) on the open",
        "range, and d^2/dx^2 commutes with eps -> 0: g~'' = lim gbar''.  The ellipse parameters of that",
        "slit converge too (sqk_symbolic.ellipse.ellipse_from_slit: closed forms continuous in eps).",
        "Independent exact check in planar coordinates: planar bracket -(ad sin(alpha) cot(gamma) + ...)",
        "= (f^2 - l^2)/(s1 s2) * (t~1 + t~2 l^2)/(t~3 + t~4 l^2) with the printed t~:",
        _line("difference over the common denominator", red),
        "(the planar bracket is eps^-2 times the limit of the spherical one, planar.angles).",
    ]
    return (proved if ok else failed)("series + analytic limit + polynomial reduction", *lines)


_TH1, _TH2 = sp.symbols("theta1 theta2", real=True)
_FOCAL = sp.Symbol("f", positive=True)
#: a - c = -f (cos th1 + cos th2) in product form (sum-to-product)
A_MINUS_C = -2 * _FOCAL * sp.cos((_TH1 + _TH2) / 2) * sp.cos((_TH1 - _TH2) / 2)


@_step("planar.parallelogram_iff", equation="eq:supp-pl-ddgp",
       claim="The planar void is a parallelogram iff th1 - th2 = pi iff a = c (and then b = d).")
def _piff():
    th1, th2, f = _TH1, _TH2, _FOCAL
    lhs = -f * (sp.cos(th1) + sp.cos(th2))
    rhs = A_MINUS_C
    ok = sp.simplify(sp.expand_trig(sp.expand(sp.expand_trig(lhs - rhs)))) == 0 or \
        sp.simplify(sp.trigsimp(lhs - rhs)) == 0
    lines = [
        f"a - c = (l - f c1) - (l + f c2) = -f (c1 + c2) = -2 f cos((th1 + th2)/2) cos((th1 - th2)/2)  [identity: {ok}].",
        "(th1 + th2)/2 in (-pi/2, pi/2): first cosine > 0; (th1 - th2)/2 in (0, pi): second cosine = 0 iff",
        "th1 - th2 = pi.  So a = c iff th1 - th2 = pi, and then b = 2l - a = 2l - c = d.",
        "th2 = th1 - pi iff X2 = (l c2, m s2) = -(l c1, m s1) = -X1: the diagonals F1F2 and X1X2 bisect each",
        "other at O, i.e. F2 X1 F1 X2 is a parallelogram; conversely a parallelogram has a = c, b = d.",
    ]
    return (proved if ok else failed)("trigonometric identity (SymPy) + exact argument", *lines)


@_step("planar.numerator", equation="eq:supp-pl-ddgp",
       claim="Non-parallelogram: t~2 > 0 and t~1 + t~2 l^2 > t~1 + t~2 f^2 = 4 f^2 sin^2 th1 sin^2(th1 - th2) sin^2 th2 > 0.")
def _numerator():
    Pl = _Pl()
    P = Pl.P
    t1, t2, t3, t4 = Pl.planar_tf_printed()
    Sd = P.s1 * P.c2 - P.c1 * P.s2
    red = Pl.preduce(t1 + t2 * P.f**2 - 4 * P.f**2 * P.s1**2 * Sd**2 * P.s2**2)
    rew = Pl.preduce(t2 - (2 * P.s1**2 * P.s2**2 + (P.s1 + P.s2)**2 + 2 * (P.c1 * P.c2 - 1) * P.s1 * P.s2) * Sd**2)
    ok = red[1].is_zero and rew[1].is_zero
    lines = [
        _line("t~1 + t~2 f^2 - 4 f^2 s1^2 S12^2 s2^2", red),
        _line("t~2 - [2 s1^2 s2^2 + (s1 + s2)^2 + 2 (c1 c2 - 1) s1 s2] S12^2", rew),
        "The bracket is > 0 (as in convexity.t2); S12 = sin(th1 - th2) != 0 for a non-parallelogram",
        "(planar.parallelogram_iff), so t~2 > 0.  l > f gives t~2 l^2 > t~2 f^2, hence",
        "t~1 + t~2 l^2 > 4 f^2 s1^2 S12^2 s2^2 > 0 (s1, s2, S12 != 0): the printed chain holds.",
    ]
    return (proved if ok else failed)("polynomial reduction + exact sign argument", *lines)


@_step("planar.denominator", equation="eq:supp-pl-ddgp",
       claim="t~3 + t~4 l^2 = a b c d sin(alpha) sin(gamma)/(l^2 - f^2) > 0.")
def _denominator():
    Pl = _Pl()
    P = Pl.P
    tp = Pl.planar_triple_products()
    t1, t2, t3, t4 = Pl.planar_tf_printed()
    red = Pl.preduce((t3 + t4 * P.l**2) * (P.l**2 - P.f**2) - tp["P_alpha"] * tp["P_gamma"])
    ok = red[1].is_zero
    lines = [
        "a d sin(alpha) = P~_alpha = (X1 - F2) x (X2 - F2), b c sin(gamma) = P~_gamma = (X2 - F1) x (X1 - F1):",
        _line("(t~3 + t~4 l^2)(l^2 - f^2) - P~_alpha P~_gamma", red),
        "Convex void: alpha, gamma in (0, pi) so P~_alpha, P~_gamma > 0; l^2 - f^2 > 0: the quotient is > 0.",
        "(Convex iff f (s1 - s2) > l |sin(th1 - th2)|.)",
    ]
    return (proved if ok else failed)("polynomial reduction + exact sign argument", *lines)


@_step("planar.positive", equation="eq:supp-pl-ddgp",
       claim="g~'' > 0 for every convex non-parallelogram planar void with a + b = c + d.")
def _positive():
    deps = ["planar.ddgp", "planar.numerator", "planar.denominator", "planar.parallelogram_iff"]
    st = {d: _run_one(d) for d in deps}
    lines = [
        "k~_g = d sin(beta) sin(delta)/(b^2 c sin^2(alpha) sin^2(gamma)) > 0 (positive lengths, angles in (0, pi));",
        "(f^2 - l^2)/(sin th1 sin th2) > 0 (f < l, sin th1 > 0 > sin th2); numerator > 0 (planar.numerator);",
        "denominator > 0 (planar.denominator); eq:supp-pl-ddgp (planar.ddgp).  Product: g~'' > 0.",
        "Every convex planar void with a + b = c + d is on an ellipse (f = |F1F2|/2 < l; the argument of",
        "convexity.domain with distances in the plane).  Cited: " + ", ".join(f"{k} {v}" for k, v in st.items()) + ".",
    ]
    ok = all(v == "proved" for v in st.values())
    return (proved if ok else failed)("exact sign argument", *lines)


@_step("planar.parallelogram", equation="eq:supp-pl-ddgp",
       claim="Parallelogram (th1 - th2 = pi): t~1 = t~2 = t~4 = 0, t~3 = 4 f^2 s1^2 > 0, so g~'' = 0; consistent "
             "with the Moebius loop at K = 0, g^e(x) = x (mobius.loop).")
def _parallelogram():
    Pl = _Pl()
    P = Pl.P
    sub = {P.s2: -P.s1, P.c2: -P.c1}
    t = [sp.expand(ti.subs(sub)) for ti in Pl.planar_tf_printed()]
    ok = t[0] == 0 and t[1] == 0 and t[3] == 0 and sp.expand(t[2] - 4 * P.f**2 * P.s1**2) == 0
    try:
        from sqk_symbolic import mobius as M
        st_loop = "proved" if M.derive_loop()["reduction"].is_zero else "failed"
    except Exception as exc:
        st_loop = f"unavailable ({type(exc).__name__})"
    x = sp.Symbol("x")
    Pm, Qm = sp.Integer(1), sp.Integer(1)     # P_i = cos^2(0) = 1 = Q_i at K = 0
    ge = ((Pm + Qm) * x + (Pm - Qm)) / ((Pm + Qm) + (Pm - Qm) * x)
    lines = [
        "s2 = -s1, c2 = -c1 (th2 = th1 - pi):  t~ = " + sp.sstr(t) + ".",
        "Numerator t~1 + t~2 l^2 = 0, denominator t~3 + t~4 l^2 = 4 f^2 s1^2 > 0, so g~'' = 0 (exact).",
        f"Moebius check: at K = 0, P_i = Q_i = 1, eq:sp-gei-para gives g^e_i(x) = {sp.sstr(sp.simplify(ge))}: linear, g''_i = 0;",
        f"cited mobius.loop (fourfold composition, sqk_symbolic.mobius.derive_loop): {st_loop}; g^e(x) = x.",
    ]
    good = ok and sp.simplify(ge - x) == 0
    if good and st_loop == "proved":
        return proved("substitution + cited Moebius loop", *lines)
    return failed("substitution; the cited Moebius loop is not proved", *lines)


@_step("convexity.planar", equation="eq:supp-pl-ddgp",
       claim="Corollary 2: a 3x3 PQK tessellation with at least one non-parallelogram slit has a strictly convex "
             "loop function, hence at most two compatible configurations; with all four slits parallelograms "
             "g = id and every state is compatible (floppy).")
def _planar():
    deps = ["planar.ellipse", "planar.angles", "planar.dg", "planar.tfi", "planar.ddgp",
            "planar.parallelogram_iff", "planar.numerator", "planar.denominator", "planar.positive",
            "planar.parallelogram"]
    st = {d: _run_one(d) for d in deps}
    comp = C._run_one("convexity.composition")
    roots = C._run_one("convexity.roots")
    lines = [
        "g_i' = -g~'(-y) > 0 for every slit (planar.dg); g_i'' = g~''(-y) >= 0, and > 0 for non-parallelograms",
        "(planar.positive), = 0 for parallelograms (planar.parallelogram).",
        "g'' = sum_i g_i''(u_i) prod_{j>i} g_j'(u_j)^2 prod_{j<i} g_j'(u_j) (convexity.composition, proved for any",
        "four C^2 functions): every term >= 0, and the term of a non-parallelogram slit is > 0, so g'' > 0",
        "as soon as one slit is not a parallelogram; then g(x) = x has at most two roots (convexity.roots:",
        "Rolle), x = -1 being one.  All four parallelograms: g^e = id (mobius.loop at K = 0), every x is a root.",
        "M x N: every slit lies in a 3x3 part, so a pattern with one non-parallelogram slit has at most two",
        "compatible states, and one with all slits parallelograms is floppy (rigidly deployable between the",
        "two compact states): Corollary 2.",
        "Links: " + ", ".join(f"{k} {v}" for k, v in st.items()) + f", convexity.composition {comp}, convexity.roots {roots}.",
    ]
    allst = list(st.values()) + [comp, roots]
    if all(s in ("proved", "erratum") for s in allst):
        return proved("every link proved", *lines)
    if any(s == "failed" for s in allst):
        return failed("a link failed", *lines)
    return checked("some link only checked", *lines)


# The proof graph: the steps whose results each step uses (see proofs.graph).  A step's status
# is the weakest of its own check and of every step it cites.
for _sid, _cites in {
    "planar.ellipse": ["convexity.ellipse"],
    "planar.angles": ["planar.ellipse", "convexity.sss", "convexity.ssc"],
    "planar.dg": ["slit.gbar_prime", "planar.angles"],
    "planar.tfi": ["planar.ellipse", "convexity.ddgp"],
    "planar.ddgp": ["planar.tfi", "planar.angles", "convexity.ddgp", "slit.ddg"],
    "planar.parallelogram_iff": ["planar.ellipse"],
    "planar.numerator": ["planar.tfi", "planar.parallelogram_iff"],
    "planar.denominator": ["planar.tfi", "planar.angles"],
    "planar.positive": ["planar.ddgp", "planar.numerator", "planar.denominator"],
    "planar.parallelogram": ["planar.tfi", "planar.parallelogram_iff", "mobius.loop"],
    "convexity.planar": ["planar.dg", "planar.positive", "planar.parallelogram",
                         "convexity.composition", "convexity.roots"],
}.items():
    LEMMA.cite(_sid, _cites)
