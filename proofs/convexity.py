"""SM Sec. III: convexity of the loop function (gbar'' > 0 via the spherical ellipse).

Run: ``python -m proofs convexity``.  The algebra lives in :mod:`sqk_symbolic.ellipse`;
this module prints it as a derivation.  The final step ``convexity.spherical`` is proved only
if every step it rests on (here and the cited Sec. II steps of :mod:`sqk_symbolic.slit`) is
proved or erratum-corrected.
"""
from __future__ import annotations


import sympy as sp

from proofs.convexity_evidence import numeric_ddg_evidence as _numeric_ddg_evidence
from proofs.convexity_evidence import t1_eq_t2_example as _t1_eq_t2_example
from proofs.convexity_evidence import t2_zero_example as _t2_zero_example
from proofs.convexity_forms import bracket_forms_agree as _bracket_forms_agree
from proofs.core import Lemma, checked, erratum, failed, proved

LEMMA = Lemma(
    "convexity", "Convexity of the loop function (SM Sec. III)",
    "Slits with a + b = c + d are two points X1, X2 on a spherical ellipse with foci F1, F2. "
    "Everything is computed on the unit sphere with scaled lengths F = f sqrt(K), L = l sqrt(K); "
    "sin/cos of F, L, th1, th2 are variables sf, cf, sl, cl, s_j, c_j with c^2 + s^2 = 1, and the "
    "square roots kap_j = cf k^f_j = sqrt(1 - sf^2 c_j^2), w = sqrt(sl^2 - sf^2) are variables with "
    "their squares as relations.  Identities are decided by polynomial reduction modulo these "
    "relations (a Groebner basis: pairwise coprime leading monomials), never by simplify.",
)

_STATUS = {}   # step id -> status, filled as steps run (used by convexity.spherical)


def _E():
    from sqk_symbolic import ellipse
    return ellipse


def red_line(label, red):
    """One printed line for a reduction result ``(terms, remainder, denominator)``."""
    nterms, rem, den = red
    if nterms == 0:
        return f"  {label}: expands to 0 directly (no relation needed)"
    return f"  {label}: numerator ({nterms} terms, denominator {sp.sstr(den)}) reduces to {rem.as_expr()}"


def step_registry(lemma, statuses):
    """``(step, run_one)`` for ``lemma``: ``step`` registers a step that records its status in
    ``statuses``; ``run_one(id)`` returns a step's status, running it first if needed (steps
    that cite other steps use it, so the citation is the step's real outcome)."""
    def step(step_id, *, equation, claim):
        def deco(func):
            def run():
                out = func()
                statuses[step_id] = out.status
                return out
            run.__name__ = func.__name__
            lemma.step(step_id, equation=equation, claim=claim)(run)
            return run
        return deco

    def run_one(step_id):
        if step_id not in statuses:
            for s in lemma.steps:
                if s.id == step_id:
                    try:
                        s.func()
                    except Exception:
                        statuses[step_id] = "failed"
        return statuses.get(step_id, "failed")

    return step, run_one


_step, _run_one = step_registry(LEMMA, _STATUS)


# ---------------------------------------------------------------- geometry of the ellipse

def fandx_printed(f, l, K, th):
    """The point X(th) of eq:fandx as printed (sphere of radius 1/sqrt(K))."""
    rk = sp.sqrt(K)
    return sp.Matrix([
        sp.sin(l * rk) * sp.cos(th) / rk,
        sp.sqrt((sp.sin(l * rk)**2 - sp.sin(f * rk)**2) / sp.cos(f * rk)**2) * sp.sin(th) / rk,
        sp.sqrt(sp.cos(th)**2 + sp.sin(th)**2 / sp.cos(f * rk)**2) * sp.cos(l * rk) / rk])


@_step("convexity.scaling", equation="eq:fandx",
       claim="K only sets the scale: sqrt(K) times the points of eq:fandx are unit vectors given by the same "
             "formulas with F = f sqrt(K), L = l sqrt(K); arc lengths scale by 1/sqrt(K), angles are unchanged.")
def _scaling():
    f, l, K = sp.symbols("f l K", positive=True)
    th = sp.Symbol("theta", real=True)
    Fs, Ls = sp.Symbol("F", positive=True), sp.Symbol("L", positive=True)
    rk = sp.sqrt(K)
    printed = fandx_printed(f, l, K, th)
    unit = sp.Matrix([
        sp.sin(Ls) * sp.cos(th),
        sp.sqrt((sp.sin(Ls)**2 - sp.sin(Fs)**2) / sp.cos(Fs)**2) * sp.sin(th),
        sp.sqrt(sp.cos(th)**2 + sp.sin(th)**2 / sp.cos(Fs)**2) * sp.cos(Ls)])
    diff = (rk * printed).subs({f: Fs / rk, l: Ls / rk}) - unit
    ok = all(sp.expand(sp.powsimp(d)) == 0 for d in diff)
    focus = sp.Matrix([sp.sin(f * rk) / rk, 0, sp.cos(f * rk) / rk])
    okF = all(sp.expand(e) == 0 for e in (rk * focus).subs(f, Fs / rk) - sp.Matrix([sp.sin(Fs), 0, sp.cos(Fs)]))
    lines = [
        "sqrt(K) * X_j(f, l, K) with f = F/sqrt(K), l = L/sqrt(K)  -  X_j^unit(F, L)  = "
        f"{'0 (all three coordinates)' if ok else 'nonzero'}",
        f"sqrt(K) * F_2(f, K) - (sin F, 0, cos F) = {'0' if okF else 'nonzero'} (F_1 likewise, x -> -x).",
        "On the sphere of radius R = 1/sqrt(K) the arc between R p and R q (|p| = |q| = 1) has length",
        "R * angle(p, q); hence a = A/sqrt(K) etc., every sin(a sqrt(K)) is sin A of the unit picture, and",
        "the angles between arcs (angles between tangent planes) do not depend on R.  From here on: the",
        "unit sphere, scaled lengths F, L, A = a sqrt(K), ... .",
    ]
    return (proved if ok and okF else failed)("exact substitution (SymPy expand)", *lines)


@_step("convexity.ellipse", equation="eq:fandx",
       claim="|X_j| = 1/sqrt(K), and with sin(sigma_j) = sin F cos(th_j), cos(sigma_j) = cos F k^f_j: "
             "|F2 X_j| = L - sigma_j, |F1 X_j| = L + sigma_j (scaled), so X_j is on the ellipse with foci "
             "F1, F2 and distance sum 2L; a = |F2X1| = L - sigma1, b = |X1F1| = L + sigma1, "
             "c = |F1X2| = L + sigma2, d = |X2F2| = L - sigma2, a + b = c + d = 2L.")
def _ellipse():
    E = _E()
    res = E.check_unit_and_foci()
    ok = all(r[1].is_zero for r in res.values())
    lines = [
        "Unit-sphere vertices: F1 = (-sf, 0, cf), F2 = (sf, 0, cf), X_j = (sl c_j, w s_j/cf, kap_j cl/cf).",
        "Square rules: " + E.rules_text() + ".",
    ]
    lines += [red_line(k, v) for k, v in res.items()]
    lines += [
        "Here cos(L -+ sigma) = cl kap_j +- sl sf c_j, i.e. F2.X_j = cos(L - sigma_j), F1.X_j = cos(L + sigma_j).",
        "Range: |sin sigma_j| = sf |c_j| <= sf and cos sigma_j = kap_j > 0, so |sigma_j| <= F < L < pi/2;",
        "then L - sigma_j and L + sigma_j lie in (0, pi), where cos is injective, so the arc lengths are",
        "exactly |F2 X_j| = L - sigma_j, |F1 X_j| = L + sigma_j, and |F1 X_j| + |F2 X_j| = 2L.",
        "Sides (SM Fig. S2 notation): a = |F2X1| = L - sigma1, b = |X1F1| = L + sigma1,",
        "c = |F1X2| = L + sigma2, d = |X2F2| = L - sigma2; a + b = c + d = 2L.  th_j -> 0 puts X_j at the",
        "F2 end (short a, d); y_1 = w s_1/cf > 0 > y_2 (opposite sides of the plane O F1 F2).",
    ]
    return (proved if ok else failed)("polynomial reduction + exact range argument", *lines)


@_step("convexity.domain", equation="eq:fandx",
       claim="Every convex void with a + b = c + d = 2l, 0 < f sqrt(K) < l sqrt(K) < pi/2, arises from exactly one "
             "(th1, th2) in (0, pi) x (-pi, 0); the void is convex iff tan F cos L (k2 s1 - k1 s2) > sin L |sin(th1 - th2)|.")
def _domain():
    E = _E()
    closed, reds = E.simplified_triple_products()
    ok = all(r[1].is_zero for r in reds.values())
    lines = [
        "Onto: put F1, F2 (|F1F2| = 2F < a + b = 2L by the triangle inequality) symmetric about the z-axis in",
        "the xz-plane, X1 on the side y > 0.  X1 is on the ellipse |F1X| + |F2X| = 2L.  Let sigma = (b - a)/2;",
        "|sigma| < F (strict triangle inequality, X1 off the great circle F1F2), so cos th1 = sin(sigma)/sf",
        "defines th1 in (0, pi), and X(th1) has the same distances to F1, F2 and the same sign of y.  Two",
        "points with equal distances to F1 and F2 are mirror images in the plane O F1 F2, so X(th1) = X1.",
        "Likewise X2 = X(th2), th2 in (-pi, 0).  (The paper's standing assumption l sqrt(K) < pi/2 is needed:",
        "the lemma covers a + b = c + d < pi/sqrt(K).)",
        "Closed forms of the angle determinants (eq:sss, proved in convexity.sss), with S12 = sin(th1 - th2),",
        "k_j = kap_j/cf, M = tan F cos L (k2 s1 - k1 s2):",
        "  P_alpha = w (M - sl S12),  P_gamma = w (M + sl S12),  P_beta = 2 sf w s1,  P_delta = -2 sf w s2:",
    ]
    lines += [red_line(f"{k} - closed form", v) for k, v in reds.items()]
    lines += [
        "w > 0, s1 > 0 > s2, sf > 0, so P_beta > 0 and P_delta > 0 always (beta, delta in (0, pi)).",
        "The angle alpha (gamma) is in (0, pi) iff P_alpha > 0 (P_gamma > 0); both hold iff M > sl |S12|.",
        "Since k2 s1 - k1 s2 > 0, M > 0; the convex domain is M > sl |S12| (it contains th1 - th2 = pi).",
    ]
    return (proved if ok else failed)("exact geometric argument + polynomial reduction", *lines)


@_step("convexity.sss", equation="eq:sss",
       claim="sin A sin D sin(alpha) = K^{5/2} [(F2 x X1) x (F2 x X2)] . F2 and cyclically (power 5/2 correct; "
             "the sign is + for the convex void).")
def _sss():
    E = _E()
    okv = E.check_vector_identities()
    reds = E.check_sss_ssc()
    okr = all(reds[k][1].is_zero for k in reds if k.startswith("P_"))
    u = sp.Matrix(sp.symbols("u1:4", real=True))
    v = sp.Matrix(sp.symbols("v1:4", real=True))
    w = sp.Matrix(sp.symbols("w1:4", real=True))
    R = sp.Symbol("R", positive=True)
    trip = lambda p, q, r: (p.cross(q)).cross(p.cross(r)).dot(p)
    deg5 = sp.expand(trip(R * u, R * v, R * w) - R**5 * trip(u, v, w)) == 0
    lines = [
        "Vector identity (generic symbols, expands to 0): (u x v) x (u x w) = det(u, v, w) u, and",
        "(u x v).(u x w) = (u.u)(v.w) - (u.v)(u.w): " + ("both hold" if okv else "FAILED"),
        "Homogeneity: [(Ru x Rv) x (Ru x Rw)] . Ru - R^5 [(u x v) x (u x w)] . u = "
        f"{'0' if deg5 else 'nonzero'}; with R = 1/sqrt(K) the factor K^(5/2) makes the right side the",
        "unit-sphere value: the printed power 5/2 is dimensionally consistent.",
        "For unit u, v, w: |u x v| = sin(uv), and u x v, u x w are tangent at u along the arcs uv, uw with",
        "(u x v).(u x w) = sin(uv) sin(uw) cos(angle), |(u x v) x (u x w)| = sin(uv) sin(uw) sin(angle)",
        "(Lagrange: |p x q|^2 = |p|^2|q|^2 - (p.q)^2).  The vector is det(u,v,w) u, so the triple product",
        "is +- sin sin sin(angle) with the sign of det(u, v, w).",
        "On the ellipse the literal triple products equal these determinants:",
    ]
    lines += [red_line(f"{k} literal - det", reds[k]) for k in reds if k.startswith("P_")]
    lines.append("and by convexity.domain all four determinants are > 0 on convex voids: the printed signs are right.")
    return (proved if okv and okr and deg5 else failed)("vector identities + polynomial reduction", *lines)


@_step("convexity.ssc", equation="eq:ssc",
       claim="sin A sin D cos(alpha) = K^2 (F2 x X1).(F2 x X2) and cyclically (power 2 correct).")
def _ssc():
    E = _E()
    reds = E.check_sss_ssc()
    okr = all(reds[k][1].is_zero for k in reds if k.startswith("Q_"))
    u = sp.Matrix(sp.symbols("u1:4", real=True))
    v = sp.Matrix(sp.symbols("v1:4", real=True))
    w = sp.Matrix(sp.symbols("w1:4", real=True))
    R = sp.Symbol("R", positive=True)
    q = lambda p, s, r: p.cross(s).dot(p.cross(r))
    deg4 = sp.expand(q(R * u, R * v, R * w) - R**4 * q(u, v, w)) == 0
    lines = [
        f"Homogeneity: (Ru x Rv).(Ru x Rw) - R^4 (u x v).(u x w) = {'0' if deg4 else 'nonzero'}; K^2 = R^-4: consistent.",
        "Lagrange identity (convexity.sss): for unit vectors (u x v).(u x w) = v.w - (u.v)(u.w)",
        "= cos(vw) - cos(uv) cos(uw) = sin(uv) sin(uw) cos(angle at u)  (spherical cosine rule).",
        "On the ellipse the literal products equal v.w - (u.v)(u.w):",
    ]
    lines += [red_line(f"{k} literal - Lagrange form", reds[k]) for k in reds if k.startswith("Q_")]
    return (proved if okr and deg4 else failed)("vector identities + polynomial reduction", *lines)


@_step("convexity.id2", equation="eq:supp-sp-id-2",
       claim="Numerator and denominator of eq:supp-sp-id-2 both equal (y1 - y2) sqrt(K) sin(2 f sqrt(K)) > 0, "
             "so the ratio is 1.")
def _id2():
    E = _E()
    res = E.check_id2()
    ok = all(r[1].is_zero for r in res.values())
    lines = [
        "On the unit sphere y_j sqrt(K) -> y_j = w s_j / cf and sin(2F) = 2 sf cf.",
        "Numerator sin C sin D sin(delta) + sin A sin B sin(beta) = P_delta + P_beta (eq:sss).",
        "Denominator: A(alpha) = (cos A + cos D)/(sin A sin D cos(alpha) + cos A cos D + 1) with",
        "cos A = F2.X1, cos D = F2.X2 and, by eq:ssc and the cosine rule, sin A sin D cos(alpha) + cos A cos D",
        "= X1.X2; likewise B(gamma) with F1.  Denominator = B P_alpha + A P_gamma.",
    ]
    lines += [red_line(k, v) for k, v in res.items()]
    lines.append("The cleared denominator is cf^2 (1 + X1.X2) > 0 (X1, X2 both have z = kap_j cl/cf > 0, so X1 != -X2).")
    lines.append("(y1 - y2) sin 2F = 2 sf w (s1 - s2) > 0 (s1 > 0 > s2), so both sides are equal and nonzero: ratio = 1.")
    return (proved if ok else failed)("polynomial reduction", *lines)


@_step("convexity.ddgp", equation="eq:supp-sp-ddgp",
       claim="The bracket of eq:supp-sp-ddg equals (sin^2F - sin^2L)/(sin th1 sin th2) * (t1 cos^2L + t2 sin^2L)/"
             "(t3 cos^2L + t4 sin^2L) with t^f_i exactly as printed in eq:supp-sp-tfi.")
def _ddgp():
    E = _E()
    red = E.check_ddgp()
    same, same_lines = _bracket_forms_agree()
    ok = red[1].is_zero and same
    lines = [*same_lines,
        "bracket = -[sin A sin D sin(alpha) cot(gamma) + sin B sin C sin(gamma) cot(alpha) + sin A sin B sin(beta)",
        "cot(delta) + sin C sin D sin(delta) cot(beta)] (eq:supp-sp-ddg); with cot(gamma) = Q_gamma/P_gamma",
        "(sin B sin C cancels):  bracket = -(Pa Qg/Pg + Pg Qa/Pa + Pb Qd/Pd + Pd Qb/Pb).",
        "Printed eq:supp-sp-tfi with k^f_j = kap_j/cf, tan F = sf/cf, sin(th1 - th2) = s1 c2 - c1 s2:",
        "  t1 = 4 sf^2 tan^2F (k2 s1 - k1 s2)^2 s1^2 s2^2 - sf^2 (s1^2 - s2^2)^2,",
        "  t2 = cf^2 [2 s1^2 - S12^2 + 2 s2^2] S12^2,  t3 = sf^2 (k2 s1 - k1 s2)^2,  t4 = -cf^2 S12^2.",
        "Claim times Pa Pb Pg Pd s1 s2 D:  -Sigma s1 s2 D - (sf^2 - sl^2) N Pa Pb Pg Pd = 0 with",
        "Sigma = (Pa^2 Qg + Pg^2 Qa) Pb Pd + (Pb^2 Qd + Pd^2 Qb) Pa Pg, N = t1 cl^2 + t2 sl^2, D = t3 cl^2 + t4 sl^2:",
        red_line("difference", red),
        "All four t^f_i are confirmed as printed (no erratum); Pa Pb Pg Pd != 0, s1 s2 != 0 and D != 0",
        "(convexity.denominator) on convex voids, so the division is legitimate.",
    ]
    return (proved if ok else failed)("polynomial reduction", *lines)


# ---------------------------------------------------------------- sign steps

#: the hypotheses of the lemma, declared once: 0 < F < L < pi/2, th1 in (0, pi), th2 in (-pi, 0)
_F, _L, _TH1, _TH2 = sp.symbols("F L th1 th2", real=True)
HYPOTHESES = [0 < _F, _F < _L, _L < sp.pi / 2, 0 < _TH1, _TH1 < sp.pi, -sp.pi < _TH2, _TH2 < 0]
#: the prefactor of eq:supp-sp-ddgp and its factored form (sin^2 F - sin^2 L = sin(F-L) sin(F+L))
PREFACTOR = (sp.sin(_F) ** 2 - sp.sin(_L) ** 2) / (sp.sin(_TH1) * sp.sin(_TH2))
PREFACTOR_FACTORED = sp.sin(_F - _L) * sp.sin(_F + _L) / (sp.sin(_TH1) * sp.sin(_TH2))


@_step("convexity.prefactor", equation="eq:supp-sp-ddgp",
       claim="(sin^2 F - sin^2 L)/(sin th1 sin th2) > 0.")
def _prefactor():
    from sqk_symbolic.signs import Hypotheses, rewrite, sign

    ok, lines = rewrite(PREFACTOR, PREFACTOR_FACTORED)
    sg, trace = sign(PREFACTOR_FACTORED, Hypotheses(HYPOTHESES))
    lines += ["hypotheses: " + ", ".join(sp.sstr(h) for h in HYPOTHESES),
              "sign calculus (python -m proofs --facts lists the facts):", *trace]
    if ok and sg == "positive":
        return proved("exact identity (SymPy) + computed sign argument", *lines)
    return failed(f"identity {'holds' if ok else 'fails'}; sign {sg or 'not decided'}", *lines)


@_step("convexity.denominator", equation="eq:supp-sp-ddgp",
       claim="t3 cos^2L + t4 sin^2L = sin A sin B sin C sin D cos^2F sin(alpha) sin(gamma)/(sin^2L - sin^2F) > 0.")
def _denominator():
    E = _E()
    red = E.check_denominator()
    ok = red[1].is_zero
    lines = [
        "sin A sin D sin(alpha) = P_alpha, sin B sin C sin(gamma) = P_gamma (eq:sss), so the claim reads",
        "D (sl^2 - sf^2) = cf^2 P_alpha P_gamma:",
        red_line("D (sl^2 - sf^2) - cf^2 P_alpha P_gamma", red),
        "Sign of the right-hand side, with sl^2 - sf^2 = sin(L - F) sin(L + F) (identity below) and",
        "alpha, gamma in (0, pi) exactly for the convex void (convexity.domain; without convexity D",
        "may be < 0: the hypothesis 'convex void' of SM Fig. S2 is used here and only here):",
    ]
    sign_ok, sign_lines = _denominator_sign()
    lines += sign_lines
    return (proved if ok and sign_ok else failed)(
        "polynomial reduction + computed sign argument", *lines)


#: the right-hand side of convexity.denominator and its factored form
_A, _B, _C, _D, _AL, _GA = sp.symbols("A B C D alpha gamma", real=True)
DENOMINATOR = (sp.sin(_A) * sp.sin(_B) * sp.sin(_C) * sp.sin(_D) * sp.cos(_F) ** 2
               * sp.sin(_AL) * sp.sin(_GA) / (sp.sin(_L) ** 2 - sp.sin(_F) ** 2))
DENOMINATOR_FACTORED = (sp.sin(_A) * sp.sin(_B) * sp.sin(_C) * sp.sin(_D) * sp.cos(_F) ** 2
                        * sp.sin(_AL) * sp.sin(_GA) / (sp.sin(_L - _F) * sp.sin(_L + _F)))


def _denominator_sign():
    from sqk_symbolic.signs import Hypotheses, rewrite, sign

    ok, lines = rewrite(DENOMINATOR, DENOMINATOR_FACTORED)
    hyp = HYPOTHESES + [h for v in (_A, _B, _C, _D, _AL, _GA) for h in (0 < v, v < sp.pi)]
    sg, trace = sign(DENOMINATOR_FACTORED, Hypotheses(hyp))
    lines += ["hypotheses: the lemma's, and A, B, C, D, alpha, gamma in (0, pi)", *trace]
    return ok and sg == "positive", lines


@_step("convexity.t2", equation="eq:supp-sp-tfi",
       claim="t^f_2 = cos^2F [2 s1^2 s2^2 + (s1 + s2)^2 + 2 (c1 c2 - 1) s1 s2] sin^2(th1 - th2) (printed rewriting) "
             "and t^f_2 > 0 (printed).")
def _t2():
    E = _E()
    rew, red = E.check_t2_rewrite()
    ok = red[1].is_zero
    ex = _t2_zero_example()
    lines = [
        red_line("t2 - printed rewriting", red),
        "Sign of the bracket: s1 > 0 > s2 gives s1 s2 < 0, and c1 c2 - 1 <= 0, so 2 (c1 c2 - 1) s1 s2 >= 0;",
        "(s1 + s2)^2 >= 0; 2 s1^2 s2^2 > 0.  Bracket > 0 (a sum of two nonnegative terms and a positive one).",
        "Hence t2 = cf^2 * (bracket > 0) * sin^2(th1 - th2) >= 0, with t2 = 0 exactly when th1 - th2 = pi.",
        "Printed: 't2 > 0'.  Corrected: t2 >= 0, = 0 iff th1 - th2 = pi (X2 = X1 rotated by pi about the",
        "axis: the Moebius slit a = c, b = d, which is a convex void: D = 4 sf^2 k1^2 s1^2 cl^2 > 0).",
        "Separating numbers: F = 0.6, L = 0.7, th1 = 1.2, th2 = 1.2 - pi: t2 = %s exactly, convex void: %s." % ex,
        "The conclusion gbar'' > 0 survives (convexity.interpolation uses only t2 >= 0).",
    ]
    if not (ok and ex[0] == 0 and ex[1]):
        return failed("polynomial reduction / separating example", *lines)
    return erratum("polynomial reduction + exact sign argument (printed strict inequality fails on th1 - th2 = pi)",
                   *lines)


@_step("convexity.endpoint", equation="eq:supp-sp-tfi",
       claim="N(L = F) = t1 cos^2F + t2 sin^2F = 4 sin^2F s1^2 s2^2 [cos^2F sin^2(th1 - th2) + sin^2F (k2 s1 - k1 s2)^2] > 0.")
def _endpoint():
    E = _E()
    rhs, red = E.check_endpoint()
    ok = red[1].is_zero
    lines = [
        "N = t1 cos^2 L + t2 sin^2 L at L = F (the thin-slit end l -> f) is t1 cos^2F + t2 sin^2F, as printed.",
        red_line("t1 cf^2 + t2 sf^2 - printed right side", red),
        "Sign: sf^2 s1^2 s2^2 > 0 and k2 s1 - k1 s2 > 0 (k_j > 0, s1 > 0 > s2), so the bracket is",
        ">= sf^2 (k2 s1 - k1 s2)^2 > 0.  Hence N(F) > 0.",
    ]
    return (proved if ok else failed)("polynomial reduction + exact sign argument", *lines)


@_step("convexity.interpolation", equation="eq:supp-sp-ddgp",
       claim="t1 cos^2L + t2 sin^2L > 0 for F < L < pi/2 (printed: > min{t1 cos^2F + t2 sin^2F, t2} > 0).")
def _interpolation():
    E = _E()
    ok, den = E.check_interpolation()
    ex = _t1_eq_t2_example()
    lines = [
        "t1, t2 depend on F, th1, th2 only (not on L).  With u = sin^2 L (cos^2 L = 1 - u),",
        "N(u) = t1 (1 - u) + t2 u is affine in u; u runs over (sf^2, 1) as L runs over (F, pi/2).",
        "Identity: N(u) = (1 - lam) N(sf^2) + lam N(1), lam = (u - sf^2)/(1 - sf^2), N(1) = t2:",
        f"  numerator of the difference expands to {'0' if ok else 'nonzero'} (denominator {sp.sstr(den)}).",
        "lam in (0, 1), N(sf^2) > 0 (convexity.endpoint), N(1) = t2 >= 0 (convexity.t2), hence",
        "N(u) >= (1 - lam) N(sf^2) > 0.  The pair of endpoint values in the paper's min is the right pair",
        "(L = F and L = pi/2).",
        "Printed: N > min{N(F), t2}.  This strict inequality is false when N(F) = t2 (then N is constant):",
        "e.g. F = 0.6, th1 = 1.2, th2 = %s (root of t1 - t2 at 30 digits): t1 = %s, t2 = %s;" % ex[:3],
        "convex void at L = 0.7 and L = 1.0, where N = %s, %s, and N(F) = %s: N = min, not > min." % (*ex[3], ex[4]),
        "Correct: N >= min{N(F), t2}",
        "and N > 0 (the paper's '> min > 0' also needs t2 > 0, which fails at th1 - th2 = pi; the convex",
        "combination argument above needs only t2 >= 0).  Conclusion unaffected.",
    ]
    if not (ok and ex[5]):
        return failed("exact affine identity / separating example", *lines)
    return erratum("exact affine identity + sign argument (printed strict '> min' corrected to '>= min', "
                   "conclusion N > 0 proved)", *lines)


# ---------------------------------------------------------------- conclusions

def _cite(name):
    """Status and method of a cited Sec. II derivation of :mod:`sqk_symbolic.slit`."""
    try:
        from sqk_symbolic import slit
        der = getattr(slit, name)()
        return der.status, der.method
    except Exception as exc:  # missing module or failing derivation: the citation is not proved
        return "failed", f"unavailable ({type(exc).__name__}: {exc})"


@_step("convexity.gbar", equation="eq:supp-sp-ddg",
       claim="gbar'' > 0 for every convex void with a + b = c + d, (a + b) sqrt(K) < pi.")
def _gbar():
    st_ddg, m_ddg = _cite("ddg")
    st_kg, _ = _cite("kgbar")
    lines = [
        f"gbar'' = kbar_g * bracket (eq:supp-sp-ddg): cited sqk_symbolic.slit.ddg (proof lemma slit): {st_ddg}.",
        f"kbar_g > 0 (eq:kgbar): cited sqk_symbolic.slit.kgbar: {st_kg}.",
        "bracket = prefactor * N / D (convexity.ddgp) with prefactor > 0 (convexity.prefactor), N > 0",
        "(convexity.interpolation), D > 0 (convexity.denominator).  Every convex void with a + b = c + d",
        "< pi/sqrt(K) is on an ellipse (convexity.domain).  Product of positive factors: gbar'' > 0.",
    ]
    own = [_STATUS.get(s) for s in ("convexity.domain", "convexity.ddgp", "convexity.prefactor",
                                    "convexity.interpolation", "convexity.denominator")]
    own_ok = all(s in ("proved", "erratum") for s in own) and None not in own
    if not own_ok:
        own = [_run_one(s) for s in ("convexity.domain", "convexity.ddgp", "convexity.prefactor",
                                     "convexity.interpolation", "convexity.denominator")]
        own_ok = all(s in ("proved", "erratum") for s in own)
    if st_ddg == "proved" and st_kg == "proved" and own_ok:
        return proved("exact sign argument from the proved factors", *lines)
    if own_ok:
        n, agree = _numeric_ddg_evidence()
        lines.append(f"eq:supp-sp-ddg itself only checked here: {n} slits, 50-digit finite differences of "
                     f"numeric.slits.reference agree with kbar_g * bracket to 15 digits: {agree}.")
        if not agree:
            return failed(f"cited eq:supp-sp-ddg not proved ({m_ddg}) and the numbers disagree", *lines)
        return checked(f"cited eq:supp-sp-ddg not proved ({m_ddg}); numeric evidence only: {n} slits, "
                       "50-digit finite differences", *lines)
    return failed("a factor's sign step did not pass", *lines)


@_step("convexity.gi", equation="eq:supp-sp-ddgi",
       claim="g_i''(y) = gbar''(-y) > 0 and g_i'(y) = -gbar'(-y) > 0 on the open feasible range.")
def _gi():
    y = sp.Symbol("y")
    G = sp.Function("gbar")
    t = sp.Symbol("t")
    test = sp.Lambda(t, t**3 + 2 * t**2 + 5 * t)
    d1 = sp.diff(G(-y), y).subs(G, test).doit()
    d2 = sp.diff(G(-y), y, 2).subs(G, test).doit()
    ok = sp.expand(d1 + sp.diff(test(t), t).subs(t, -y)) == 0 and sp.expand(d2 - sp.diff(test(t), t, 2).subs(t, -y)) == 0
    st_dgi, _ = _cite("dgi")
    st_ddgi, _ = _cite("ddgi")
    lines = [
        "Chain rule: d/dy gbar(-y) = -gbar'(-y), d^2/dy^2 gbar(-y) = (+1) gbar''(-y)  (SymPy, undefined gbar;",
        f"spot-checked on a cubic: {'ok' if ok else 'FAILED'}); cited slit.dgi: {st_dgi}, slit.ddgi: {st_ddgi}.",
        "gbar' = -sin D sin(beta) sin(delta)/(sin B sin(alpha) sin(gamma)) < 0 (eq:supp-sp-dg: all sines > 0),",
        "so g_i' > 0; gbar'' > 0 (convexity.gbar) at every point, in particular at -y: g_i'' > 0.",
    ]
    # as strong as the weakest citation: numeric ("checked") citations give a checked step
    cited = (st_dgi, st_ddgi)
    status = (proved if ok and all(c == "proved" for c in cited) else
              checked if ok and all(c in ("proved", "checked") for c in cited) else failed)
    return status("chain rule (SymPy) + sign argument", *lines)


#: exponents of prod_{j>i} g_j' and prod_{j<i} g_j' in the chain rule of eq:sp-comp
COMPOSITION_POWERS = (2, 1)


@_step("convexity.composition", equation="eq:sp-comp",
       claim="For g = g1 o g2 o g3 o g4: g'' = sum_i g_i''(.) (prod_{j>i} g_j'(.))^2 prod_{j<i} g_j'(.) > 0.")
def _composition():
    x = sp.Symbol("x")
    g = [sp.Function(f"g{i}") for i in range(1, 5)]
    inner = {4: x}
    inner[3] = g[3](x)
    inner[2] = g[2](inner[3])
    inner[1] = g[1](inner[2])
    comp = g[0](inner[1])
    # the formula, with u_i the argument of g_i
    arg = {1: inner[1], 2: inner[2], 3: inner[3], 4: x}
    gp = {i: sp.Subs(sp.Derivative(g[i - 1](sp.Symbol("_t")), sp.Symbol("_t")), sp.Symbol("_t"), arg[i])
          for i in range(1, 5)}
    gpp = {i: sp.Subs(sp.Derivative(g[i - 1](sp.Symbol("_t")), sp.Symbol("_t"), 2), sp.Symbol("_t"), arg[i])
           for i in range(1, 5)}
    formula = 0
    for i in range(1, 5):
        term = gpp[i]
        for j in range(i + 1, 5):
            term *= gp[j]**COMPOSITION_POWERS[0]
        for j in range(1, i):
            term *= gp[j]**COMPOSITION_POWERS[1]
        formula += term
    lhs = sp.diff(comp, x, 2).doit()
    diff = sp.expand(lhs - formula.doit())
    ok = diff == 0
    # second, independent confirmation with concrete polynomials
    t = sp.Symbol("t")
    polys = [t**2 + 3 * t, 2 * t**3 + t, t**2 - t + 5, 3 * t**2 + 2 * t]
    e = x
    for p in reversed(polys):
        e = p.subs(t, e)
    vals = {4: x}
    vals[3] = polys[3].subs(t, x)
    vals[2] = polys[2].subs(t, vals[3])
    vals[1] = polys[1].subs(t, vals[2])
    form = 0
    for i in range(1, 5):
        term = sp.diff(polys[i - 1], t, 2).subs(t, vals[i])
        for j in range(i + 1, 5):
            term *= sp.diff(polys[j - 1], t).subs(t, vals[j])**COMPOSITION_POWERS[0]
        for j in range(1, i):
            term *= sp.diff(polys[j - 1], t).subs(t, vals[j])**COMPOSITION_POWERS[1]
        form += term
    ok2 = sp.expand(sp.diff(e, x, 2) - form) == 0
    lines = [
        "SymPy, four undefined functions: d^2/dx^2 g1(g2(g3(g4(x)))) - sum_i g_i''(u_i) prod_{j>i} g_j'(u_j)^2",
        f"prod_{{j<i}} g_j'(u_j) = {diff}  (u_4 = x, u_3 = g4(x), u_2 = g3(u_3), u_1 = g2(u_2)).",
        f"Confirmation on four concrete polynomials: difference expands to {'0' if ok2 else 'nonzero'}.",
        "Each term: g_i'' > 0, g_j' > 0 (convexity.gi), so every term is > 0 and g'' > 0 on the open",
        "feasible domain (-1, c_r), where all four arguments are in the open ranges of their slits.",
        "Also g' = prod_i g_i'(u_i) > 0 (first-derivative chain rule, the i = 4 ... 1 products above).",
    ]
    return (proved if ok and ok2 else failed)("chain rule (SymPy) + exact sign argument", *lines)


@_step("convexity.roots", equation="eq:sp-comp",
       claim="g(x) - x has at most two zeros on [-1, c_r] (strict convexity + Rolle).")
def _roots():
    lines = [
        "phi(x) = g(x) - x is continuous on [-1, c_r] and twice differentiable on (-1, c_r) with",
        "phi'' = g'' > 0 (convexity.composition).  So phi' is strictly increasing on (-1, c_r) and has at",
        "most one zero there.  Suppose phi had three zeros x1 < x2 < x3 in [-1, c_r].  Rolle's theorem on",
        "[x1, x2] and [x2, x3] gives zeros of phi' in (x1, x2) and in (x2, x3), two distinct zeros in",
        "(-1, c_r): contradiction.  Hence at most two roots; x = -1 (compact state, beta_i = pi) is one of",
        "them (slit.compact_state: gbar(1) = -1, so g_i(-1) = -1 and g(-1) = -1).",
    ]
    st, _ = _cite("compact_state")
    lines.append(f"cited slit.compact_state (x = -1 is a root): {st}.")
    # the step is only as strong as the citation that x = -1 is a root
    status = proved if st == "proved" else checked if st == "checked" else failed
    return status("exact argument (Rolle's theorem)", *lines)


@_step("convexity.spherical", equation="eq:supp-sp-ddgi",
       claim="Lemma (SM Sec. III): g_i'' > 0, the loop function g is strictly convex on [-1, c_r], and a 3x3 SQK "
             "tessellation (a_i + b_i = c_i + d_i) has at most two compatible configurations.")
def _spherical():
    ids = [s.id for s in LEMMA.steps if s.id != "convexity.spherical"]
    statuses = {i: _run_one(i) for i in ids}
    bad = [i for i, s in statuses.items() if s not in ("proved", "erratum")]
    errs = [i for i, s in statuses.items() if s == "erratum"]
    lines = ["Links: " + ", ".join(f"{i} {s}" for i, s in statuses.items()) + "."]
    if errs:
        lines.append("Erratum-corrected links (printed form wrong, corrected form proved): " + ", ".join(errs) + ".")
    if bad:
        lines.append("Not proved: " + ", ".join(bad) + ".")
        worst = "failed" if any(statuses[i] == "failed" for i in bad) else "checked"
        return (failed if worst == "failed" else checked)("chain of steps, not all proved", *lines)
    lines.append("Chain: ellipse parametrisation -> t^f form of the bracket -> sign of every factor -> gbar'' > 0")
    lines.append("-> g_i'' > 0, g_i' > 0 -> g'' > 0 -> at most two roots of g(x) = x.")
    return proved("every link proved or erratum-corrected", *lines)


# The proof graph: the steps whose results each step uses (see proofs.graph).  A step's status
# is the weakest of its own check and of every step it cites.
for _sid, _cites in {
    "convexity.ellipse": ["convexity.scaling"],
    "convexity.domain": ["convexity.ellipse"],
    "convexity.sss": ["convexity.ellipse"],
    "convexity.ssc": ["convexity.ellipse"],
    "convexity.id2": ["convexity.sss", "convexity.ssc", "slit.id2"],
    "convexity.ddgp": ["slit.ddg", "convexity.sss", "convexity.ssc", "convexity.id2"],
    "convexity.prefactor": ["convexity.ddgp", "convexity.domain"],
    "convexity.denominator": ["convexity.ddgp", "convexity.domain", "convexity.sss"],
    "convexity.t2": ["convexity.ddgp"],
    "convexity.endpoint": ["convexity.ddgp"],
    "convexity.interpolation": ["convexity.endpoint", "convexity.t2"],
    "convexity.gbar": ["slit.ddg", "slit.kgbar", "convexity.ddgp", "convexity.domain",
                       "convexity.prefactor", "convexity.denominator",
                       "convexity.interpolation"],
    "convexity.gi": ["convexity.gbar", "slit.dgi", "slit.ddgi"],
    "convexity.composition": ["convexity.gi"],
    "convexity.roots": ["convexity.composition", "slit.compact"],
    "convexity.spherical": ["convexity.gbar", "convexity.gi", "convexity.composition",
                            "convexity.roots"],
}.items():
    LEMMA.cite(_sid, _cites)
