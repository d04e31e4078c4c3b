"""Lemma ``spring``: the single-spring model (SM Sec. VI.A, main eq:esSeries, supl58).

Steps: the model geometry and the angle alpha_hat_1 reached through the loop (erratum in
eq:cosc1hatsk: cos(alpha_hat_1) = -g_2 o g_3 o g_4(cos beta_1)); the spring elongation
Delta_S = |c_1 - c_hat_1| (typo c-bar in the SM text); the triangle relations for beta_1^L;
eq:cosc1hatsk; the numeric energy against a 3D-vector construction; the zeros of E_S; the
exact Taylor coefficients of eq:hatc1b1, eq:gcosbeta1, eq:es (= main eq:esSeries), supl58;
and the remainder orders by fitted slopes (final step ``spring.taylor``).
"""
from __future__ import annotations

import mpmath
import sympy as sp

from numeric.slits import spring as NS
from numeric.slits.reference import reference_gbar
from proofs.core import Lemma, checked, erratum, failed, proved
from sqk_symbolic import spring as S

LEMMA = Lemma(
    "spring",
    "Single-spring model (SM Sec. VI.A)",
    "3x3 tessellation: central panel Z, slits C_1..C_4 around it; the hinge at the far end of "
    "side c_1 is cut and replaced by a zero-length spring. x = cos(beta_1); "
    "g_i(y) = gbar(-y; a_i, b_i, c_i, d_i, K) (eq:supp-sp-gi); t = sqrt(K).",
)

#: a general (non-Moebius) loop, lengths with a + b = c + d exactly in binary
GENERAL = [(0.375, 0.5, 0.4375, 0.4375), (0.4375, 0.375, 0.3125, 0.5),
           (0.5, 0.3125, 0.375, 0.4375), (0.3125, 0.5, 0.4375, 0.375)]
#: a Moebius loop (c_i = a_i, d_i = b_i)
MOBIUS = [(0.3, 0.5), (0.4, 0.35), (0.25, 0.6), (0.5, 0.45)]


def _mob(pairs):
    return [(p, q, p, q) for p, q in pairs]


def vector_elongation(slits, K, xv, dps=50):
    """c_hat_1 - c_1 measured on the single-spring configuration built from rigid panels in 3D
    (:func:`numeric.slits.reference_spring.single_spring_3d`: no formula for alpha_hat_1, g_i or
    c_hat_1 is used; each slit's closure is solved from vectors)."""
    from numeric.slits.reference_spring import single_spring_3d

    return single_spring_3d(slits, K, xv, dps=dps)["elongation"]


def _printed_c1hat(slit1, K, alpha_hat, beta1, dps=40):
    """c_hat_1 from the printed arccos{...} of eq:cosc1hatsk (mpmath)."""
    with mpmath.workdps(dps):
        a, b, c, d = (mpmath.mpf(v) for v in slit1)
        r = mpmath.sqrt(mpmath.mpf(K))
        val = S.c1hat_closed_form(mpmath.cos(a * r), mpmath.sin(a * r), mpmath.cos(b * r),
                                  mpmath.sin(b * r), mpmath.cos(d * r), mpmath.sin(d * r),
                                  mpmath.cos(alpha_hat), mpmath.sin(alpha_hat),
                                  mpmath.cos(beta1), mpmath.sin(beta1))
        return mpmath.acos(val) / r


def _fmt(v, n=3):
    return mpmath.nstr(v, n, min_fixed=-4, max_fixed=4) if v != 0 else "0"


@LEMMA.step("spring.alpha_hat", equation="eq:cosc1hatsk",
            claim="the angle of slit C_1 at F2 reached through C_4, C_3, C_2 is "
                  "cos(alpha_hat_1) = -g_2 o g_3 o g_4(cos beta_1) (printed: alpha_hat_1 = "
                  "arccos[g_2 o g_3 o g_4(cos beta_1)])")
def _alpha_hat():
    # printed rule at the undeployed state x = -1: alpha_hat = arccos(-1) = pi
    sl = _mob(MOBIUS)
    K = 1
    x = -1
    printed_c = _printed_c1hat(sl[0], K, mpmath.pi, mpmath.pi)
    a1, b1, c1, d1 = sl[0]
    E_printed = (printed_c - c1) ** 2 / 2
    E_correct = NS.single_spring_energy([s + (K,) for s in sl], x, dps=30)
    xg = mpmath.mpf("0.3")
    st = NS.spring_state([s + (K,) for s in sl], xg, dps=30)
    printed_c2 = _printed_c1hat(sl[0], K, st["beta2"], st["beta1"])   # alpha_hat = beta_2
    # the erratum stands only if the numbers separate the two rules as the text says
    tiny = mpmath.mpf(10) ** -25
    separated = (abs(E_correct) < tiny and abs(E_printed - 2 * mpmath.mpf(d1) ** 2) < tiny
                 and abs(st["c1hat"] - printed_c2) > mpmath.mpf(10) ** -6)
    from numeric.slits.reference_spring import separation_evidence

    geo = dict(separation_evidence(dps=40, n=6, seed=0), n=6)
    separated = separated and bool(geo["separates"])
    return (erratum if separated else failed)(
        "geometric argument + exact evaluation at the compact state (30 digits) + independent 3D "
        "construction from the panels (40 digits) that agrees with the corrected rule only",
        "Geometry (SM Fig. S5): slit C_i has hinges F2_i = X1_{i+1} (shared with C_{i+1}, where the",
        "central panel Z and panel P_i meet), X1_i, and F1_i, X2_i on the panel Q_i of side c_i.",
        "Cutting the hinge at the end of c_1 frees only Q_1; Z, P_1..P_4, Q_2..Q_4 with C_2, C_3,",
        "C_4 intact keep one degree of freedom beta_1.  At every intact shared hinge the panel",
        "angles of Z and P_i sum to pi, so alpha_i = pi - beta_{i+1} (eq:supp-cosalphai).  Hence",
        "  cos(beta_4) = g_4(x), cos(beta_3) = g_3(cos beta_4), cos(beta_2) = g_2(cos beta_3),",
        "  alpha_hat_1 = pi - beta_2,   cos(alpha_hat_1) = -g_2 o g_3 o g_4(cos beta_1).",
        "The printed alpha_hat_1 = arccos[g_2 o g_3 o g_4(cos beta_1)] is beta_2 = pi - alpha_hat_1.",
        "Separating evidence, undeployed state x = -1 (all beta_i = pi):",
        "  correct: alpha_hat_1 = 0, q_1 = |a_1 - d_1|, c_hat_1 = c_1, E_S = 0 "
        f"(numeric: E_S/k_S = {_fmt(E_correct)});",
        "  printed: alpha_hat_1 = pi, q_1 = a_1 + d_1, beta_1^L = 0, c_hat_1 = a_1 + b_1 + d_1, so",
        "  E_S = (k_S/2)(a_1 + b_1 + d_1 - c_1)^2 = 2 k_S d_1^2 != 0, contradicting the zero-energy",
        f"  undeployed state (Moebius loop {MOBIUS}, K = 1: printed E_S/k_S = {_fmt(E_printed, 6)}"
        f" = 2 d_1^2 = {_fmt(2 * mpmath.mpf(d1) ** 2, 6)}).",
        f"  At x = 0.3: c_hat_1 correct {_fmt(st['c1hat'], 10)}, printed rule {_fmt(printed_c2, 10)}"
        f" (c_1 = {c1}).",
        "Corrected: cos(alpha_hat_1) = -g_2 o g_3 o g_4(cos beta_1), i.e.",
        "alpha_hat_1 = pi - arccos[g_2 o g_3 o g_4(cos beta_1)]; used in numeric.slits.spring.",
        "From geometry, independently (numeric.slits.reference_spring.single_spring_3d): rigid",
        "panels placed on the sphere by rotations about their hinges, the closures of C_4, C_3, C_2",
        "solved from 3D vectors, alpha_hat_1 measured at F2 of C_1 on the chain-placed panel;",
        f"{geo['n']} seeded loops (K = 1 and 1/10, Moebius included), 40 digits:",
        f"  |measured - corrected rule| <= {_fmt(geo['max_err_corrected'])},"
        f"  |measured - printed rule| >= {_fmt(geo['min_sep_printed'])},",
        f"  measured c_hat_1 vs numeric.slits.spring: relative {_fmt(geo['max_rel_err_c_hat'])};"
        f" at x = -1, c_hat_1 - c_1 = {_fmt(geo['max_undeployed_err'])}.",
    )


def spring_elongation_rule(c1, c_hat):
    """The corrected rule of SM Sec. VI.A: the spring length Delta_S = |c_1 - c_hat_1|."""
    return abs(c1 - c_hat)


@LEMMA.step("spring.delta", equation=None,
            claim="the spring elongation is Delta_S = |c_1 - c_hat_1| (SM text prints "
                  "|c_1 - c-bar_1| and then defines c_hat_1: typo)")
def _delta():
    from numeric.slits.reference_spring import single_spring_3d

    # the spring measured on the configuration built from rigid panels in 3D: Y at arc c_1
    # from the remaining hinge of Q_1 towards the other half of the cut hinge
    worst, n = mpmath.mpf(0), 0
    for sl, K in ((GENERAL, 1), (_mob(MOBIUS), "0.1")):
        for xv in ("-0.9", "-0.4", "-0.1"):
            g = single_spring_3d(sl, mpmath.mpf(K), mpmath.mpf(xv), dps=40)
            rule = spring_elongation_rule(mpmath.mpf(sl[0][2]), g["c_hat"])
            worst = max(worst, abs(g["spring_length"] - rule) / max(rule, mpmath.mpf(10) ** -30))
            n += 1
    ok = worst < mpmath.mpf(10) ** -14   # the measured spring length carries ~16 digits
    return (erratum if ok else failed)(
        "spherical triangle inequality; the rule checked on the 3D panel configuration "
        f"({n} points, 40 digits)",
        "The free panel Q_1 turns about its remaining hinge P (X2 or F1); its other end runs on the",
        "circle of geodesic radius c_1 about P. The other half of the cut hinge is at distance",
        "c_hat_1 from P. For a point Y on that circle, the triangle inequality gives",
        "|Y - hinge| >= |c_hat_1 - c_1|, with equality on the great circle through both points",
        "(the spring collinear with the panel edge, as the SM states). Hence the shortest spring",
        "is Delta_S = |c_1 - c_hat_1| and E_S = (k_S/2)(c_1 - c_hat_1)^2 (printed E_S agrees).",
        f"Measured spring length on the 3D configuration vs |c_1 - c_hat_1|: relative {_fmt(worst)}.",
        "Printed text: 'Delta_S = |c_1 - \\bar c_1|, where \\hat c_1 is the top side length': the",
        "bar is a typo for the hat (no quantity c-bar_1 is defined).",
    )


@LEMMA.step("spring.betaL", equation="eq:cosbeta1L",
            claim="sin(beta_1^L) = sin(alpha_hat_1) sin(d_1 t)/sin(q_1 t), cos(beta_1^L) = "
                  "[cos(d_1 t) - cos(a_1 t) cos(q_1 t)]/[sin(a_1 t) sin(q_1 t)], with eq:cosq1sk")
def _betaL():
    r = S.derive_betaL()
    if not (r["r_cos"].is_zero and r["r_sin"].is_zero):
        return failed("reduction", r["r_cos"].describe(), r["r_sin"].describe())
    return proved(
        "exact: 3D vectors, polynomial identity",
        "F2 = (0,0,1), X1 = (s_a, 0, c_a), X2 = (s_d c_ah, s_d s_ah, c_d) (unit sphere, scaled).",
        f"  cos(q_1 t) = X1.X2 = {r['cos_q']}  (eq:cosq1sk)",
        "  angle at X1 between arcs X1F2, X1X2: |X1 x F2| |X1 x X2| cos(beta^L) = F2.X2 - (X1.F2)(X1.X2),",
        f"  F2.X2 - (X1.F2)(X1.X2) - (c_d - c_a cos q) : {r['r_cos'].describe()}",
        f"  |X1 x F2| |X1 x X2| sin(beta^L) = |det(X1, F2, X2)|, det = {r['det']}:",
        f"  |det| - s_a s_d s_ah : {r['r_sin'].describe()}",
        "With |X1 x F2| = s_a and |X1 x X2| = sin(q t) both printed relations follow.",
    )


@LEMMA.step("spring.c1hat", equation="eq:cosc1hatsk",
            claim="substituting eq:cosq1sk--eq:cosbeta1L into eq:cosc1hat with cos(beta^R) = "
                  "cos(beta_1 - beta_1^L) gives the printed arccos{...} for c_hat_1")
def _c1hat():
    r = S.derive_c1hat()
    if not (r["reduction"].is_zero and r["intermediate"].is_zero):
        return failed("reduction", r["reduction"].describe())
    return proved(
        "exact: polynomial reduction modulo c^2 + s^2 = 1",
        "sin q cos(beta^L) = (c_d - c_a cos q)/s_a = s_a c_d - c_a s_d c_ah "
        f"[{r['intermediate'].describe()}]",
        "sin q sin(beta^L) = s_ah s_d, so sin q disappears:",
        "  cos(c_hat t) = cos q c_b + s_b [c_be sin q cos(beta^L) + s_be sin q sin(beta^L)]",
        f"  minus printed eq:cosc1hatsk : {r['reduction'].describe()}",
        "The arccos{...} expression of eq:cosc1hatsk is correct (its alpha_hat_1 line is not:",
        "see spring.alpha_hat). Note beta^R = beta_1 - beta^L may be negative (F1 on the near side",
        "of X1X2, a non-convex closure); the distance formula holds for either sign.",
    )


@LEMMA.step("spring.energy", equation="eq:cosc1hatsk",
            claim="numeric.slits.spring.single_spring_energy (haversine form, any four slits) "
                  "agrees with the printed closed form (corrected alpha_hat_1) and with the "
                  "configuration built from rigid panels in 3D")
def _energy():
    cases = [(GENERAL, 1), (GENERAL, "0.01"), (_mob(MOBIUS), 2), (_mob(MOBIUS), "1e-6")]
    xs = ["-0.9", "-0.4", "-0.1"]
    worst_vec = mpmath.mpf(0)
    worst_pr = mpmath.mpf(0)
    n = 0
    for sl, K in cases:
        for xv in xs:
            st = NS.spring_state([s + (mpmath.mpf(K),) for s in sl], mpmath.mpf(xv), dps=50)
            ev = vector_elongation(sl, mpmath.mpf(K), mpmath.mpf(xv), dps=50)
            pc = _printed_c1hat(sl[0], mpmath.mpf(K), st["alpha_hat"], st["beta1"], dps=70)
            scale = abs(ev) if ev != 0 else 1
            worst_vec = max(worst_vec, abs(st["elongation"] - ev) / scale)
            worst_pr = max(worst_pr, abs(st["c1hat"] - pc) / st["c1hat"])
            n += 1
    # 50-digit evaluations: agreement to 1e-45 leaves room for the conditioning of acos
    good = worst_vec < mpmath.mpf(10) ** -45 and worst_pr < mpmath.mpf(10) ** -45
    return (checked if good else failed)(
        f"numeric: {n} points (two loops: general and Moebius; K = 1, 0.01, 2, 1e-6; three x), "
        "50 digits; agreement required to 1e-45",
        "E_S(x) = (k_S/2)(c_1 - c_hat_1)^2 with c_hat_1 from eq:cosc1hatsk and",
        "cos(alpha_hat_1) = -g_2 o g_3 o g_4(x): an explicit function of x for any four slits.",
        f"  max relative difference of c_hat_1 - c_1, numeric.slits.spring vs 3D panels: "
        f"{_fmt(worst_vec)}",
        f"  max relative difference of c_hat_1, numeric.slits.spring vs printed arccos{{...}}: "
        f"{_fmt(worst_pr)}",
    )


def _loop_residual(slits, K, xv, dps=30):
    y = mpmath.mpf(xv)
    for s in reversed(slits):
        y = reference_gbar(*s, K, -y, dps=dps)
    return y - mpmath.mpf(xv)


def _compatible_states(slits, K):
    """Roots of g(x) = x in (-1, c_r): numeric.loop.Loop if available, else bisection on the
    loop residual of 3D-reference slits."""
    try:
        from numeric.slits.loop import Loop
        from numeric.slits.slit import Slit
        roots = Loop([Slit(*s, K) for s in slits]).compatible_states(dps=30)
        return [mpmath.mpf(r) for r in roots], "numeric.loop.Loop.compatible_states"
    except Exception:
        pass
    grid = [mpmath.mpf(-1) + mpmath.mpf(2) * k / 200 for k in range(1, 200)]
    vals = []
    for xv in grid:
        try:
            vals.append((xv, _loop_residual(slits, K, xv)))
        except Exception:
            break
    roots = [mpmath.mpf(-1)]
    for (x0, r0), (x1, r1) in zip(vals, vals[1:]):
        if r0 == 0 or r0 * r1 < 0:
            lo, hi = x0, x1
            for _ in range(90):
                mid = (lo + hi) / 2
                if _loop_residual(slits, K, mid) * r0 > 0:
                    lo = mid
                else:
                    hi = mid
            roots.append((lo + hi) / 2)
    return roots, "bisection on g(x) - x of 3D reference slits (numeric.slits.loop not available)"


@LEMMA.step("spring.zeros", equation="eq:sp-comp",
            claim="E_S vanishes at the compatible states and nowhere else on the domain")
def _zeros():
    loops = [(GENERAL, mpmath.mpf(1)), (_mob(MOBIUS), mpmath.mpf(1)),
             ([(0.625, 0.5, 0.5625, 0.5625), (0.5, 0.625, 0.6875, 0.4375),
               (0.6875, 0.4375, 0.5, 0.625), (0.5625, 0.5625, 0.5, 0.625)], mpmath.mpf(1))]
    lines = []
    ok = True
    how = None
    for sl, K in loops:
        roots, how = _compatible_states(sl, K)
        Es = [NS.single_spring_energy([s + (K,) for s in sl], r, dps=30) for r in roots]
        # zeros and sign changes of c_hat_1 - c_1 on a grid of the spring's feasible domain
        # [-1, top]; top (where an angle of C_4, C_3 or C_2 reaches pi) by bisection
        def feasible(xv):
            try:
                NS.alpha1_hat([s + (K,) for s in sl], xv, dps=20)
                return True
            except ValueError:
                return False
        if feasible(mpmath.mpf(1)):
            top = mpmath.mpf(1)
        else:
            lo, hi = mpmath.mpf(-1), mpmath.mpf(1)
            for _ in range(60):
                mid = (lo + hi) / 2
                lo, hi = (mid, hi) if feasible(mid) else (lo, mid)
            top = lo
        grid = [mpmath.mpf(-1) + (top + 1) * k / 400 for k in range(0, 401)]
        els = [(xv, NS.spring_elongation([s + (K,) for s in sl], xv, dps=20)) for xv in grid]
        tiny = mpmath.mpf(10) ** -15
        zeros = [xv for xv, e in els if abs(e) < tiny]
        for (x0, e0), (x1, e1) in zip(els, els[1:]):
            if abs(e0) >= tiny and abs(e1) >= tiny and e0 * e1 < 0:
                zeros.append((x0 + x1) / 2)
        zeros.sort()
        match = len(zeros) == len([r for r in roots if r <= top]) and all(
            min(abs(z - r) for r in roots) <= (top + 1) / 400 for z in zeros)
        ok &= match and all(E < mpmath.mpf(10) ** -25 for E in Es)
        lines.append(f"loop {sl}, K = {K}: compatible states {[mpmath.nstr(r, 12) for r in roots]};")
        lines.append(f"  E_S/k_S < 1e-25 at each: {all(E < mpmath.mpf(10) ** -25 for E in Es)}; zeros (|.| < 1e-15) and sign changes of c_hat_1 - c_1 on a"
                     f" 400-cell grid of [-1, {mpmath.nstr(top, 6)}]: near {[mpmath.nstr(z, 4) for z in zeros]}")
    if not ok:
        return failed("zero sets differ", *lines)
    return checked(f"numeric: {len(loops)} loops (K = 1); compatible states by {how} and E_S "
                   "there at 30 digits; c_hat_1 - c_1 at 401 grid points per loop at 20 digits",
                   *lines,
                   "E_S >= 0 vanishes exactly where c_hat_1 = c_1; every zero found is a compatible",
                   "state and every compatible state is a zero (no mirror-image closures seen).")


@LEMMA.step("spring.hatc1b1", equation="eq:hatc1b1",
            claim="for c_i = a_i, d_i = b_i: c_hat_1/b_1 = c_1/b_1 - (1/2) sum a_i b_i K sin^2(beta_1) "
                  "+ O(L^4 K^2)")
def _hatc1b1():
    r = S.derive_series()
    if not (r["c2_diff"] == 0 and r["odd_zero"] and r["c0"] == S.A[0]):
        return failed("series", str(r["c2"]))
    return proved(
        "exact: power series in t = sqrt(K) with exact coefficients (truncated series arithmetic)",
        "Moebius chain: cot(beta_i/2) = r_i cot(beta_{i+1}/2), r_i = (1 - lam_i)/(1 + lam_i),",
        "lam_i = tan(a_i t/2) tan(b_i t/2) (eq:sp-gei-para); with tau = tan(beta_1/2):",
        "tan(beta_2/2) = tau/R, R = r_2 r_3 r_4 = exp(u), u = -2 sum_{i=2..4} atanh(lam_i),",
        f"  u = ({sp.sstr(r['u234'][2])}) t^2 + O(t^4)",
        "alpha_hat_1 = pi - beta_2 (spring.alpha_hat); insert into eq:cosc1hatsk with c_1 = a_1, d_1 = b_1.",
        "cos(c_hat_1 t) = 1 + Phi_2 t^2 + Phi_4 t^4 + O(t^6) (odd coefficients vanish: all terms even in t),",
        f"  Phi_2 = {r['Phi_coeff'][2]}",
        "Matching cos((c0 + c2 t^2) t) = Phi: c0^2 = a_1^2 -> c0 = a_1 = c_1, and",
        f"  c2 = {r['c2']}",
        "     = -(1/2) (sum_i a_i b_i) b_1 sin^2(beta_1)   [sin(beta_1) = 2 tau/(1 + tau^2)],",
        f"  c2 - printed coefficient (times b_1): {r['c2_diff']}",
        "so c_hat_1/b_1 = c_1/b_1 - (1/2) sum_i a_i b_i K sin^2(beta_1) + O(t^4): the printed",
        "coefficient is right (dimensionless: sum a_i b_i K; c_1 = a_1; the factor b_1 of the",
        "elongation is divided out). c_hat_1 is even and analytic in t and every length enters as",
        "(length) * t, so the remainder is O(L^4 K^2) (L^5 K^2 / b_1).",
    )


@LEMMA.step("spring.gcosbeta1", equation="eq:gcosbeta1",
            claim="g^e(cos beta_1) = cos beta_1 - (1/2) sum a_i b_i K sin^2(beta_1) + O(L^4 K^2)")
def _gcosbeta1():
    r = S.derive_series()
    if not (r["ge_c0_diff"] == 0 and r["ge_c2_diff"] == 0):
        return failed("series", str(r["ge_coeff"][:3]))
    return proved(
        "exact: power series in t of eq:sp-para-loop in the form tan(beta'/2) = tau/(r_1 r_2 r_3 r_4)",
        f"  g^e = {r['ge_coeff'][0]} + ({r['ge_coeff'][2]}) t^2 + O(t^4)",
        f"  t^0: minus cos(beta_1) = {r['ge_c0_diff']};  t^2: minus [-(1/2) sum a_i b_i sin^2(beta_1)] "
        f"= {r['ge_c2_diff']}",
        "Printed coefficient confirmed; remainder O((L^2 K)^2) by evenness and homogeneity.",
    )


@LEMMA.step("spring.es", equation="eq:es",
            claim="E_S/(k_S b_1^2) = (1/8)[sum a_i b_i]^2 K^2 sin^4(beta_1) + O(L^6 K^3) (also main "
                  "eq:esSeries)")
def _es():
    r = S.derive_series()
    if r["E4_diff"] != 0:
        return failed("series", str(r["E4"]))
    return proved(
        "exact: square of the c_hat_1 series",
        "E_S/(k_S b_1^2) = (1/2)((c_hat_1 - c_1)/b_1)^2 = (1/2)(c2/b_1)^2 t^4 + O(t^6), with",
        f"  (1/2)(c2/b_1)^2 = {r['E4']}",
        f"  minus (1/8)(sum a_i b_i)^2 sin^4(beta_1): {r['E4_diff']}",
        "The main-text eq:esSeries is the same formula: confirmed. Remainder: (c2 t^2)(O(t^4)) =",
        "O(L^6 K^3) relative to b_1^2 (next step checks the slope).",
    )


@LEMMA.step("spring.supl58", equation="supl58",
            claim="Delta_S/b_1 = |g^e(cos beta_1) - cos beta_1| + O(L^4 K^2) and E_S/(k_S b_1^2) = "
                  "(1/2)[g^e(cos beta_1) - cos beta_1]^2 + O(L^6 K^3)")
def _supl58():
    r = S.derive_series()
    if not (r["supl_diff4"] == 0 and r["ge_c2_diff"] == 0 and r["c2_diff"] == 0):
        return failed("series", str(r["supl_diff4"]))
    return proved(
        "exact: comparison of the two series",
        "(c_hat_1 - c_1)/b_1 and g^e - x have the same t^2 coefficient -(1/2) sum a_i b_i sin^2(beta_1),",
        "so Delta_S/b_1 - |g^e - x| = O(t^4) (for sin(beta_1) != 0 and sum a_i b_i > 0, where the",
        "leading term fixes the sign; both vanish at sin(beta_1) = 0).",
        f"  t^4 coefficient of E_S/(k_S b_1^2) minus that of (1/2)(g^e - x)^2: {r['supl_diff4']}",
        "Both printed relations hold; the remainder of supl58 is O(L^6 K^3).",
    )


def _slope(Ks, errs):
    """Least-squares slope of log10|err| against log10 K."""
    X = [mpmath.log10(k) for k in Ks]
    Y = [mpmath.log10(abs(e)) for e in errs]
    n = len(X)
    mx, my = sum(X) / n, sum(Y) / n
    return sum((x - mx) * (y - my) for x, y in zip(X, Y)) / sum((x - mx) ** 2 for x in X)


def taylor_errors(pairs=MOBIUS, xv="0.3", Ks=None, dps=40):
    """Errors of the four truncated expansions at a decade-spaced sequence of K (mpmath)."""
    Ks = Ks or [mpmath.mpf(10) ** -k for k in range(1, 6)]
    out = {"hatc1b1": [], "gcosbeta1": [], "es": [], "supl58": []}
    sl = _mob(pairs)
    with mpmath.workdps(dps):
        xm = mpmath.mpf(xv)
        s2 = 1 - xm**2
        Sab = sum(mpmath.mpf(p) * mpmath.mpf(q) for p, q in pairs)
        b1 = mpmath.mpf(pairs[0][1])
        c1 = mpmath.mpf(pairs[0][0])
        for K in Ks:
            st = NS.spring_state([s + (K,) for s in sl], xm, dps=dps)
            E = st["elongation"] ** 2 / 2 / b1**2
            r = mpmath.sqrt(K)
            P = mpmath.fprod(mpmath.cos((mpmath.mpf(p) + mpmath.mpf(q)) * r / 2) ** 2 for p, q in pairs)
            Q = mpmath.fprod(mpmath.cos((mpmath.mpf(p) - mpmath.mpf(q)) * r / 2) ** 2 for p, q in pairs)
            ge = ((P + Q) * xm + (P - Q)) / ((P + Q) + (P - Q) * xm)
            out["hatc1b1"].append(st["c1hat"] / b1 - (c1 / b1 - Sab * K * s2 / 2))
            out["gcosbeta1"].append(ge - (xm - Sab * K * s2 / 2))
            out["es"].append(E - Sab**2 * K**2 * s2**2 / 8)
            out["supl58"].append(E - (ge - xm) ** 2 / 2)
    return Ks, out


@LEMMA.step("spring.slopes", equation="eq:esSeries",
            claim="the remainders of eq:hatc1b1, eq:gcosbeta1 (O(L^4 K^2)) and of eq:es / eq:esSeries, "
                  "supl58 (O(L^6 K^3)) fall at the claimed order in K")
def _slopes():
    expected = {"hatc1b1": 2, "gcosbeta1": 2, "es": 3, "supl58": 3}
    lines = []
    ok = True
    for xv in ("0.3", "-0.6"):
        Ks, errs = taylor_errors(xv=xv)
        for key, vals in errs.items():
            sl = _slope(Ks, vals)
            good = abs(sl - expected[key]) < 0.05
            ok &= good
            lines.append(f"x = {xv:>4}  {key:9s}: errors {[mpmath.nstr(v, 3) for v in vals]}  slope "
                         f"{mpmath.nstr(sl, 5)} (claimed {expected[key]})")
    if not ok:
        return failed("slope differs from the claimed order", *lines)
    return checked(
        f"numeric: K = 1e-1 .. 1e-5 (5 decades), Moebius loop {MOBIUS}, two x, 40 digits; "
        "least-squares slope of log10|error| vs log10 K within 0.05 of the claimed order",
        *lines)


_SERIES_STEPS = ("spring.hatc1b1", "spring.gcosbeta1", "spring.es", "spring.supl58")


@LEMMA.step("spring.taylor", equation="eq:esSeries",
            claim="small-K expansion of the single-spring energy: E_S/(k_S b_1^2) = (1/8)[sum a_i b_i]^2 "
                  "K^2 sin^4(beta_1) + O(L^6 K^3) = (1/2)[g^e(cos beta_1) - cos beta_1]^2 + O(L^6 K^3) "
                  "(main eq:esSeries, supl58)")
def _taylor_conclusion():
    # The conclusion rests only on the exact series steps; the numeric steps (energy, zeros,
    # slopes) are printed after it as supporting evidence and do not enter its status.
    results = {sid: _rerun(sid) for sid in _SERIES_STEPS}
    lines = [f"{sid}: {st}" for sid, st in results.items()]
    if all(st in ("proved", "erratum") for st in results.values()):
        return proved(
            "exact: the four power series in t = sqrt(K) above (exact coefficients, even and analytic in t)",
            *lines,
            "c_hat_1/b_1 and g^e(cos beta_1) - cos beta_1 share the K coefficient -(1/2) sum a_i b_i sin^2(beta_1);",
            "squaring gives the K^2 coefficient (1/8)(sum a_i b_i)^2 sin^4(beta_1) of E_S/(k_S b_1^2), and the",
            "remainders are the next even powers of t (O(L^4 K^2) and O(L^6 K^3) by homogeneity in the lengths).",
            "The alpha_hat sign erratum (spring.alpha_hat) is used in its corrected form.",
            "Numeric evidence for the remainder orders follows in spring.slopes (checked).")
    return failed("a series step did not prove", *lines)


def _rerun(step_id):
    step = next(st for st in LEMMA.steps if st.id == step_id)
    try:
        return step.func().status
    except Exception as exc:  # reported, not hidden
        return f"failed ({type(exc).__name__})"


# Print order: the exact chain up to the conclusion spring.taylor, then numeric evidence.
_ORDER = ["spring.alpha_hat", "spring.delta", "spring.betaL", "spring.c1hat", "spring.hatc1b1",
          "spring.gcosbeta1", "spring.es", "spring.supl58", "spring.taylor", "spring.energy",
          "spring.zeros", "spring.slopes"]
assert sorted(_ORDER) == sorted(st.id for st in LEMMA.steps), "step order list out of date"
LEMMA.steps.sort(key=lambda st: _ORDER.index(st.id))


# The proof graph: the steps whose results each step uses (see proofs.graph).  A step's status
# is the weakest of its own check and of every step it cites.
for _sid, _cites in {
    "spring.alpha_hat": ["slit.gi"],
    "spring.betaL": ["spring.alpha_hat", "slit.cos1"],
    "spring.c1hat": ["spring.alpha_hat", "spring.betaL"],
    "spring.hatc1b1": ["spring.c1hat", "mobius.gei_para"],
    "spring.gcosbeta1": ["mobius.loop"],
    "spring.es": ["spring.hatc1b1", "spring.delta"],
    "spring.supl58": ["spring.hatc1b1", "spring.gcosbeta1", "spring.es"],
    "spring.taylor": ["spring.hatc1b1", "spring.gcosbeta1", "spring.es", "spring.supl58"],
    "spring.energy": ["spring.alpha_hat", "spring.c1hat"],
    "spring.zeros": ["spring.energy"],
    "spring.slopes": ["spring.hatc1b1", "spring.gcosbeta1", "spring.es", "spring.supl58"],
}.items():
    LEMMA.cite(_sid, _cites)
