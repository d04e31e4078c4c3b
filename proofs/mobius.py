"""Lemma ``mobius``: slits with equal opposite sides (SM Sec. III end, main Corollary 1).

Steps: the cosine rules force alpha = gamma, beta = delta; the convex void is the
half-turn-symmetric one; eq:supp-sp-cosBeta_i; eq:gei (two independent exact derivations);
eq:sp-gei-para; the composition rule eq:sp-ge-para (2x2 matrices); the roots of
g^e(x) = x; the converse of Corollary 1; the loop eq:sp-para-loop (final step ``mobius.loop``).
"""
from __future__ import annotations

import mpmath
import sympy as sp

from proofs.core import Lemma, argued, failed, proved
from sqk_symbolic import mobius as M
from sqk_symbolic.algebra import short

LEMMA = Lemma(
    "mobius",
    "Equal opposite sides: the Moebius loop (SM Sec. III end, Corollary 1)",
    "Slits with a_i = c_i and b_i = d_i. Scaled lengths A = a sqrt(K), B = b sqrt(K); "
    "c_A = cos A, s_A = sin A, etc. are algebraic variables with c^2 + s^2 = 1; "
    "x = cos(beta_{i+1}) = -cos(alpha_i) (eq:supp-sp-cosalphai).",
)

# Sample slits for the numeric corroboration lines (fixed, deterministic).
_SAMPLES = [((0.3, 0.5), 1.0, -0.6), ((0.7, 0.2), 2.0, 0.1), ((1.1, 0.9), 0.5, 0.85),
            ((0.05, 0.08), 1e-6, -0.3)]


def _gei_float(av, bv, K, xv, ctx):
    A, B = av * ctx.sqrt(K), bv * ctx.sqrt(K)
    P, Q = ctx.cos((A + B) / 2) ** 2, ctx.cos((A - B) / 2) ** 2
    return ((P + Q) * xv + (P - Q)) / ((P + Q) + (P - Q) * xv)


@LEMMA.step("mobius.symmetric", equation="eq:supp-sp-cos-1",
            claim="with c = a, d = b the cosine rules (eq:supp-sp-cos-1, eq:supp-sp-cos-2) "
                  "give alpha = gamma and beta = delta")
def _symmetric():
    d1, d2 = M.derive_symmetric_angles()
    ok = (sp.expand(d1 - M.sA * M.sB * (M.ca - M.cg)) == 0
          and sp.expand(d2 - M.sA * M.sB * (M.cbt - M.cdl)) == 0)
    if not ok:
        return failed("factorization", f"eq:supp-sp-cos-1 difference = {d1}")
    return proved(
        "exact: SymPy factorization of (left side - right side) of each cosine rule",
        "eq:supp-sp-cos-1 with C = A, D = B:  c_A c_B + s_A s_B cos(alpha) = c_B c_A + s_B s_A cos(gamma)",
        f"  left - right = {d1}",
        "eq:supp-sp-cos-2 with C = A, D = B:  c_A c_B + s_A s_B cos(beta) = c_A c_B + s_A s_B cos(delta)",
        f"  left - right = {d2}",
        "s_A s_B > 0 since 0 < A, B < pi, hence cos(alpha) = cos(gamma), cos(beta) = cos(delta);",
        "arccos is injective on (0, pi), so alpha = gamma and beta = delta exactly.",
        "(The cosine rules hold for either position of F1; which one is the void is decided by",
        " convexity in the next step.)",
    )


@LEMMA.step("mobius.convex", equation="eq:supp-sp-id",
            claim="the convex void with a = c, b = d is the half-turn image of F2 about the "
                  "midpoint of X1X2 (a spherical parallelogram), and it is unique")
def _convex():
    h = M.derive_half_turn()
    ok = all(h[k].is_zero for k in ("side_a", "side_b", "far_side", "diag_side"))
    lines = [
        "Place F2 = (0, 0, 1), X1 = (s_A, 0, c_A), X2 = (s_B cos(alpha), s_B sin(alpha), c_B)",
        "(|F2 X1| = a, |F2 X2| = d = b, angle alpha at F2). Let m = (X1 + X2)/|X1 + X2| and",
        "F1 = 2 (F2.m) m - F2 (the half-turn about m, which swaps X1 and X2).",
        f"  |X1 + X2|^2 = {short(h['m2'])}  (> 0: X1 != -X2)",
        f"  X1.F1 - c_B : {h['side_b'].describe()}  => |X1 F1| = b",
        f"  X2.F1 - c_A : {h['side_a'].describe()}  => |X2 F1| = a = c",
        f"  n = X1 x X2, n.F1 + n.F2 : {h['far_side'].describe()}",
        f"  n.F2 = {h['n_dot_F2']} > 0  => F1 is strictly on the far side of the great circle X1X2",
        f"  n' = F2 x F1, n'.X1 + n'.X2 : {h['diag_side'].describe()}",
        "  => X1, X2 lie on opposite sides of the great circle F2F1 as well.",
        "Both diagonals separate the opposite vertices, so F2 X1 F1 X2 is convex. Given the",
        "triangle F2 X1 X2, the point at distances (b, a) from (X1, X2) on the far side of X1X2",
        "is unique (the two solutions are mirror images in the plane O X1 X2), so this",
        "half-turn-symmetric quadrilateral IS the void; the other solution (mirror image, on",
        "the near side) is self-intersecting. The half-turn maps angles to angles: alpha <->",
        "gamma, beta <-> delta, and triangle F2X1X2 onto triangle F1X2X1, so S_gamma = S_alpha.",
    ]
    if not ok:
        return failed("polynomial reduction did not vanish", *lines)
    return proved("exact: vector construction, polynomial reduction modulo c^2 + s^2 = 1 "
                  "(sympy.reduced / Groebner basis) and a sign argument", *lines)


@LEMMA.step("mobius.cosbeta", equation="eq:supp-sp-cosBeta_i",
            claim="cos(beta_i) = -sin(K S_alpha_i) sin(alpha_i) - cos(K S_alpha_i) cos(alpha_i)")
def _cosbeta():
    r = M.derive_cosbeta_from_area()
    h = M.derive_half_turn()
    if not (r["area"].is_zero and h["reduction"].is_zero):
        return failed("reduction", r["area"].describe(), h["reduction"].describe())
    lines = [
        "eq:supp-sp-id with alpha = gamma, beta = delta, S_gamma = S_alpha (previous steps):",
        "  2 alpha + 2 beta = 2 pi + 2 K S_alpha   =>   beta = pi - (alpha - K S_alpha)",
        "  cos(beta) = -cos(alpha - K S_alpha) = -cos(K S_alpha) cos(alpha) - sin(K S_alpha) sin(alpha)",
        "which is eq:supp-sp-cosBeta_i as printed (sign checked).",
        "Independent exact check without areas: with the half-turn construction,",
        "  cos(beta) = (F2.F1 - c_A c_B)/(s_A s_B) (eq:supp-sp-cos-2 at X1, |X1F2| = a, |X1F1| = b)",
        "equals the Moebius form of eq:gei (next step):",
        f"  {h['reduction'].describe()}",
    ]
    return proved("exact: angle sum (eq:supp-sp-id) + trig addition; independently polynomial "
                  "reduction of the half-turn vector construction", *lines)


@LEMMA.step("mobius.gei", equation="eq:gei",
            claim="g^e_i(x) = [x (1 + c_A c_B) - s_A s_B] / [(1 + c_A c_B) - x s_A s_B], "
                  "x = cos(beta_{i+1}) = -cos(alpha_i)")
def _gei():
    r = M.derive_cosbeta_from_area()
    h = M.derive_half_turn()
    if not (r["area"].is_zero and h["reduction"].is_zero):
        return failed("reduction", r["area"].describe())
    lines = [
        "Route of the paper: tan(K S_alpha/2) = t_A t_B sin(alpha)/(1 + t_A t_B cos(alpha))",
        "(eq:supp-tanSalpha2 with d = b, t_A = tan(A/2), t_B = tan(B/2)), eq:supp-sp-sinSAlpha,",
        "eq:supp-sp-cosSAlpha, then eq:supp-sp-cosBeta_i with cos(alpha) = -x, sin(alpha) = sigma,",
        "sigma^2 = 1 - x^2; eq:gei written in t_A, t_B (c_A = (1 - t_A^2)/(1 + t_A^2), ...):",
        f"  printed eq:supp-sp-cosBeta_i o area  -  eq:gei : {r['area'].describe()}",
        "Second route (half-turn, no areas):",
        f"  cos(beta) - eq:gei : {h['reduction'].describe()}",
        "Convention: the argument is x = cos(beta_{i+1}) = -cos(alpha_i), i.e.",
        "g^e_i(x) = gbar(-x; a_i, b_i, a_i, b_i, K), the same as g_i(x) = gbar(-x) (eq:supp-sp-gi).",
        "Denominator (1 + c_A c_B) - x s_A s_B >= 1 + cos(A + B) > 0 for |x| <= 1, A + B < pi.",
    ]
    # numeric corroboration against the general 3D-vector slit (reference, a != c in general code)
    from numeric.slits.reference import reference_gbar
    worst = mpmath.mpf(0)
    with mpmath.workdps(40):
        for (av, bv), Kv, xv in _SAMPLES:
            ref = reference_gbar(av, bv, av, bv, Kv, -xv, dps=40)
            val = _gei_float(mpmath.mpf(av), mpmath.mpf(bv), mpmath.mpf(Kv), mpmath.mpf(xv), mpmath.mp)
            worst = max(worst, abs(ref - val))
    lines.append(f"numeric corroboration: |eq:gei - 3D-vector slit (numeric/reference.py)| <= "
                 f"{mpmath.nstr(worst, 3, min_fixed=0, max_fixed=0) if worst else '0'} at 40 digits "
                 f"({len(_SAMPLES)} points, K from 1e-6 to 2)")
    if worst > mpmath.mpf(10) ** -35:  # the exact identity and the numbers must agree
        return failed("exact reduction vanishes but the 3D-vector corroboration disagrees", *lines)
    return proved("exact: polynomial reduction (two independent derivations); numeric corroboration",
                  *lines)


@LEMMA.step("mobius.gei_para", equation="eq:sp-gei-para",
            claim="g^e_i(x) = ((P_i+Q_i)x + (P_i-Q_i))/((P_i+Q_i) + (P_i-Q_i)x), "
                  "P_i = cos^2((A_i+B_i)/2), Q_i = cos^2((A_i-B_i)/2)")
def _gei_para():
    r = M.derive_cosbeta_from_area()
    if not (r["para"].is_zero and r["P_half"] == 0 and r["Q_half"] == 0 and r["cot2"].is_zero):
        return failed("reduction", r["para"].describe())
    return proved(
        "exact: half-angle tangents, rational identity",
        "cos((A +- B)/2) = cos(A/2) cos(B/2) (1 -+ t_A t_B)  (expand_trig difference: "
        f"{r['P_half']}, {r['Q_half']})",
        "so P = (1 - t_A t_B)^2 / ((1 + t_A^2)(1 + t_B^2)), Q = (1 + t_A t_B)^2 / ((1 + t_A^2)(1 + t_B^2)),",
        "P + Q ~ 2(1 + t_A^2 t_B^2) ~ 1 + c_A c_B,  Q - P ~ 4 t_A t_B ~ s_A s_B (common factor).",
        f"  eq:gei - eq:sp-gei-para : {r['para'].describe()}",
        "Equivalent multiplicative form, with y = (1 + x)/(1 - x) = cot^2(beta/2):",
        f"  (1 + g^e_i)/(1 - g^e_i) - (P_i/Q_i) y : {r['cot2'].describe()}",
        f"  P_i/Q_i = {r['ratio']}  in (0, 1) for K > 0 (0 < t_A t_B < 1 as A + B < pi).",
        "Hence g^e_i is increasing and maps [-1, 1] onto [-1, 1] with g^e_i(+-1) = +-1: every",
        "alpha_i = gamma_i stays in [0, pi], so the feasible domain of the Moebius loop is c_r = 1.",
    )


@LEMMA.step("mobius.compose", equation="eq:sp-ge-para",
            claim="g^e_i o g^e_j has P_i P_j, Q_i Q_j in place of P_i, Q_i (Moebius maps compose "
                  "as 2x2 matrices)")
def _compose():
    c = M.derive_composition()
    if not (c["mat_diff"] == sp.zeros(2, 2) and c["reduction"].is_zero):
        return failed("matrix identity", str(c["mat_diff"]))
    prod = c["product"]
    return proved(
        "exact: SymPy matrix product and rational identity",
        "M(P, Q) = [[P+Q, P-Q], [P-Q, P+Q]] acts by x -> (M11 x + M12)/(M21 x + M22);",
        "composition of such maps is the matrix product (projectively), when denominators are",
        "nonzero: (P+Q) + (P-Q)x = P(1+x) + Q(1-x) > 0 on [-1, 1) (and = 2P > 0 at x = 1).",
        f"  M(P_i,Q_i) M(P_j,Q_j) = [[{prod[0, 0]}, {prod[0, 1]}], [{prod[1, 0]}, {prod[1, 1]}]]",
        "                        = 2 M(P_i P_j, Q_i Q_j)   (difference: zero matrix)",
        f"  g^e_i(g^e_j(x)) - eq:sp-ge-para : {c['reduction'].describe()}",
        f"  diagonal form: S^-1 M(P_i,Q_i) S = {c['diag'].tolist()}, S = [[1, 1], [1, -1]],",
        "  i.e. the eigenvalues 2P_i, 2Q_i multiply under composition.",
    )


@LEMMA.step("mobius.roots", equation="eq:sp-comp",
            claim="g^e(x) = x has exactly the roots x = +-1 when P != Q, and g^e = id when P = Q; "
                  "for K > 0, P < Q always; K = 0 gives P = Q = 1")
def _roots():
    l = M.derive_loop()
    P, Q = sp.symbols("P Q", positive=True)
    num = l["fixed_numerator"]
    ok = sp.expand(num - (-(P - Q) * (M.x - 1) * (M.x + 1))) == 0 and l["identity_when_equal"] == M.x
    if not ok:
        return failed("factorization", str(num))
    return proved(
        "exact: factorization of g^e(x) - x and a sign argument on P_i/Q_i",
        f"g^e(x) - x = [{num}] / [{l['fixed_denominator']}]",
        "The denominator P(1+x) + Q(1-x) > 0 on [-1, 1] (P, Q > 0); the numerator",
        "(Q - P)(x - 1)(x + 1) vanishes exactly at x = -1 (undeployed) and x = 1 (second compact",
        "state) when P != Q.",
        f"P = Q: g^e(x) = {l['identity_when_equal']} (identity): every x in [-1, 1] is compatible.",
        "K = 0: A_i = B_i = 0, P_i = Q_i = cos^2(0) = 1, so P = Q = 1: g^e = id (floppy parallelograms).",
        "K > 0: P_i/Q_i = ((1 - t_i)/(1 + t_i))^2 with t_i = tan(A_i/2) tan(B_i/2) in (0, 1), so",
        "0 < P_i < Q_i and P = prod P_i < Q = prod Q_i: exactly two compatible states, x = -1, 1.",
        f"g^e'(x) = {l['derivative']} > 0: increasing (consistent with g' > 0, eq:sp-dfi).",
    )


@LEMMA.step("mobius.converse", equation="eq:sp-comp",
            claim="(Corollary 1, converse) compatibility at both compact states forces a_i = c_i, "
                  "b_i = d_i")
def _converse():
    c = M.derive_converse()
    if c["main"] != [{sp.Symbol("C", positive=True): sp.Symbol("A", positive=True),
                      sp.Symbol("D", positive=True): sp.Symbol("B", positive=True)}]:
        return failed("linear solve", str(c["main"]))
    A, B, C, D = sp.symbols("A B C D", positive=True)
    br = c["branches"]
    pi_case = _beta_pi_case()
    lines = [
        "Definitions. A configuration is *compact* when every void has zero area. The undeployed",
        "state x = cos(beta_1) = -1 has every beta_i = pi, alpha_i = 0. 'Compatible at the compact",
        "state x = 1' means: the loop closes (g(1) = 1) with every void closed and beta_1 = 0.",
        "(i) Propagation. alpha_i = pi - beta_{i+1} at the shared hinge (eq:supp-cosalphai). If",
        "beta_{i+1} = 0 then alpha_i = pi, so X1, F2, X2 lie on one great circle with F2 between",
        "them. A closed void has all four vertices on that circle; beta_i is 0 or pi. beta_i = pi",
        "(X1 between F2 and F1) with alpha_i = pi puts F1 at angle -A - B, so C is the circle",
        "distance of A + B + D: C = A + B + D gives (with A + B = C + D) D = 0, and",
        "C = 2 pi - (A + B + D) gives A + B = pi; both excluded (D > 0; the slit is a minor arc,",
        "A + B < pi). Hence beta_i = 0; starting from beta_1 = 0 around the loop, all beta_i = 0,",
        "all alpha_i = pi.  Computed: each branch of beta_i = pi, solved with A + B = C + D, breaks",
        "a hypothesis (0 < A, B, C, D; A + B < pi):",
        *(f"  {name}: {text}" for name, text, _ok in pi_case),
        "(ii) One slit with alpha = pi, beta = 0. On the common great circle measure angles from",
        "F2: X1 at -A, X2 at +D (alpha = pi), F1 on the ray from X1 through F2 (beta = 0) at -A + B.",
        "The arc F1X2 = C is the circle distance of D + A - B in (-pi, 2 pi), i.e. one of:",
    ]
    for name, sol in br.items():
        if sol:
            lines.append(f"  {name}: with A + B = C + D -> {sol}")
        else:
            if name.startswith("C = -"):
                why = "C + D = B - A and C + D = A + B give A = 0"
            else:
                why = "C + D = 2 pi - A + B and C + D = A + B give A = pi"
            lines.append(f"  {name}: {why}; excluded as 0 < A < pi (SymPy: no solution)")
    lines += [
        "So the compact state x = 1 requires a_i + d_i = b_i + c_i (paper: 'a_i + d_i = b_i + c_i at",
        "cos(beta_i) = 1'); the undeployed state x = -1 requires a_i + b_i = c_i + d_i (slits are",
        "geodesic segments). Solving the linear system:",
        f"  {{a + b = c + d, a + d = b + c}}  =>  {c['main']}  (scaled lengths), i.e. a = c, b = d.",
        "Together with mobius.roots (which shows a_i = c_i, b_i = d_i gives both compact states",
        "for every K >= 0) this proves Corollary 1 for a 3x3 tessellation; for M x N the paper",
        "applies it to every 3x3 part (every slit belongs to one).",
    ]
    lines += [
        "Computed: the branch solutions of (i) and (ii) and the linear system.  Argued, not yet",
        "computed: that a closed void with alpha = pi lies on one great circle with beta in {0, pi}",
        "and the induction around the loop.",
    ]
    if not all(ok for _n, _t, ok in pi_case):
        return failed("a branch of beta_i = pi is not excluded by the hypotheses", *lines)
    return argued("case analysis on one great circle (branches solved by SymPy, the geometric "
                  "reduction to them argued) + linear algebra (SymPy solve)", *lines)


def _beta_pi_case():
    """The branches of (i), beta_i = pi with alpha_i = pi, each solved with A + B = C + D:
    ``[(branch, what the solution breaks, excluded?)]``."""
    A, B, C, D = sp.symbols("A B C D", real=True)
    hyps = [A > 0, B > 0, C > 0, D > 0, A + B < sp.pi]
    out = []
    for name, eq, unknowns in (("C = A + B + D", sp.Eq(C, A + B + D), (C, D)),
                               ("C = 2 pi - (A + B + D)", sp.Eq(C, 2 * sp.pi - (A + B + D)),
                                (C, A))):
        sols = sp.solve([eq, sp.Eq(A + B, C + D)], unknowns, dict=True)
        broken = [[h for h in hyps if h.subs(sol) == sp.false] for sol in sols]
        ok = all(broken)
        text = "; ".join(f"{sol} breaks {', '.join(sp.sstr(h) for h in b) or 'nothing'}"
                         for sol, b in zip(sols, broken)) or "no solution"
        out.append((name, text, ok))
    return out


@LEMMA.step("mobius.loop", equation="eq:sp-para-loop",
            claim="g^e = g^e_1 o g^e_2 o g^e_3 o g^e_4 = ((P+Q)x + (P-Q))/((P+Q) + (P-Q)x), "
                  "P, Q = prod_i cos^2[(a_i +- b_i) sqrt(K)/2] (SM and main-text copies)")
def _loop():
    l = M.derive_loop()
    if not l["reduction"].is_zero:
        return failed("reduction", l["reduction"].describe())
    # numeric corroboration: chain of the general 3D reference slits vs the closed form
    from numeric.slits.reference import reference_gbar
    loops = [([(0.3, 0.5), (0.4, 0.35), (0.25, 0.6), (0.5, 0.45)], 1.0),
             ([(0.02, 0.03), (0.04, 0.01), (0.03, 0.03), (0.05, 0.02)], 1e-4)]
    worst = mpmath.mpf(0)
    npts = 0
    with mpmath.workdps(40):
        for pairs, Kv in loops:
            for xv in (-0.9, -0.2, 0.4, 0.95):
                y = mpmath.mpf(xv)
                for av, bv in reversed(pairs):
                    y = reference_gbar(av, bv, av, bv, Kv, -y, dps=40)
                closed = M.mobius_loop([(sp.Float(p, 40), sp.Float(q, 40)) for p, q in pairs],
                                       sp.Float(Kv, 40), sp.Float(xv, 40))
                worst = max(worst, abs(y - mpmath.mpf(str(sp.N(closed, 40)))))
                npts += 1
    lines = [
        "Apply eq:sp-ge-para three times (g^e_4 acts first):",
        f"  g^e_1(g^e_2(g^e_3(g^e_4(x)))) - eq:sp-para-loop with P = P_1P_2P_3P_4, Q = Q_1Q_2Q_3Q_4 :",
        f"  {l['reduction'].describe()}",
        "The main-text copy of eq:sp-para-loop (P, Q = prod cos^2[(a_i +- b_i) sqrt(K)/2]) is the",
        "same formula as the SM copy: no discrepancy.",
        "Library: sqk_symbolic.mobius.mobius_loop(pairs, K, x).",
        f"numeric corroboration: chain of four 3D-vector slits (numeric/reference.py) vs eq:sp-para-loop:",
        f"  max difference {mpmath.nstr(worst, 3) if worst else '0'} at 40 digits ({npts} points, K = 1 and 1e-4)",
    ]
    if worst > mpmath.mpf(10) ** -35:  # the exact identity and the numbers must agree
        return failed("exact reduction vanishes but the 3D-vector corroboration disagrees", *lines)
    return proved("exact: rational identity of the fourfold composition; numeric corroboration",
                  *lines)


# The proof graph: the steps whose results each step uses (see proofs.graph).  A step's status
# is the weakest of its own check and of every step it cites.
for _sid, _cites in {
    "mobius.symmetric": ["slit.cos1", "slit.cos2"],
    "mobius.convex": ["mobius.symmetric", "slit.anglesum"],
    "mobius.cosbeta": ["mobius.convex", "slit.area"],
    "mobius.gei": ["mobius.cosbeta", "slit.gi"],
    "mobius.gei_para": ["mobius.gei"],
    "mobius.compose": ["mobius.gei_para"],
    "mobius.roots": ["mobius.compose"],
    "mobius.converse": ["mobius.roots", "slit.compact"],
    "mobius.loop": ["mobius.symmetric", "mobius.cosbeta", "mobius.gei", "mobius.gei_para",
                    "mobius.compose", "mobius.roots"],
}.items():
    LEMMA.cite(_sid, _cites)
