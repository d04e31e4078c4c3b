"""The slit derivation chain (sqk_symbolic.slit, proofs/slit.py) and the algebra tools.

Symbolic: every step must come out proved, and the zero test must *fail* on perturbed
formulas (negative controls).  Numeric: the printed formulas are evaluated on voids built
from 3D vectors (numeric/reference.py) with areas from the Van Oosterom-Strackee solid-angle
formula tan(E/2) = |det(P,Q,R)|/(1 + P.Q + Q.R + R.P) (independent of the paper), and the
derivatives are compared with mpmath.diff of the reference angles.
"""
import mpmath
import pytest
import sympy as sp
from hypothesis import given, settings

from numeric.slits.reference import reference_angles, slit_points as ref_points
from sqk_symbolic import algebra as alg
from sqk_symbolic import slit as S
from tests.strategies import slit_points, x_range

RAN = []
RAN_PRINTED = []
KINDS = ("tiny", "small", "moderate", "near_max")
STEPS = ["cosine_rule_lemma", "cos1", "cos2", "dgamma", "ddelta", "area", "A_form", "B_form",
         "anglesum", "dbeta0", "dbeta", "id2", "gbar_form", "compact_state", "gbar_prime_form",
         "gi", "dgi", "ddg", "kgbar", "ddgi", "planar_check"]


@pytest.mark.parametrize("name", STEPS)
def test_derivation_proved(name):
    d = getattr(S, name)()
    assert d.status == "proved", d.lines
    assert d.lines


def test_lemma_runs_and_all_proved():
    from proofs.slit import LEMMA
    recs = list(LEMMA.run())
    assert [r.id for r in recs][:4] == ["slit.cos1", "slit.cos2", "slit.dgamma", "slit.ddelta"]
    assert all(r.status == "proved" for r in recs), [(r.id, r.status, r.method) for r in recs]


# ------------------------------------------------------------------ negative controls
def test_reduction_rejects_wrong_A_form():
    """A printed-looking but wrong A(alpha) (cos A - cos D) must leave a nonzero remainder."""
    c0, s0 = sp.symbols("c_0 s_0")
    cA, sA, cD, sD = S.cA, S.sA, S.cD, S.sD
    good = (cA + cD) / (sA * sD * c0 + cA * cD + 1)
    bad = (cA - cD) / (sA * sD * c0 + cA * cD + 1)
    rels = (s0**2 + c0**2 - 1, sA**2 + cA**2 - 1, sD**2 + cD**2 - 1)
    red = alg.reduce_to_zero(good - bad, rels, (s0, sA, sD, c0, cA, cD))
    assert not red.is_zero and red.groebner


def test_reduction_rejects_wrong_dbeta_sign():
    f = S.closed_forms()
    rels = S._x_rels()
    red = alg.reduce_to_zero(S._dx(f["gbar"]) + f["gbar_prime"], rels, S._X_GENS)
    assert not red.is_zero


def test_reduce_uses_groebner_when_needed():
    x, y = sp.symbols("x y")
    # x*y - 1 and y - 1 imply x - 1, but plain division by [x*y - 1, y - 1] in lex x > y
    # leaves x - 1 (x is divisible by neither x*y nor y); the Groebner fallback must decide
    red = alg.reduce_to_zero(x - 1, [x * y - 1, y - 1], (x, y))
    assert red.is_zero
    assert not alg.reduce_to_zero(x - 2, [x * y - 1, y - 1], (x, y)).is_zero


def test_algebra_helpers():
    th, ph = sp.symbols("theta phi")
    a1 = alg.trig_to_algebraic(sp.sin(2 * th) - 2 * sp.sin(th) * sp.cos(th) + sp.cot(ph) * sp.sin(ph),
                               [th, ph])
    assert a1.relations and set(a1.symbols) == {th, ph}
    assert sp.expand(a1.expr) == sp.Symbol("c_phi", real=True)
    h = alg.half_angle(sp.sin(th) / (1 + sp.cos(th)), [th])
    assert sp.simplify(h.expr - h.symbols[th]) == 0          # tan(theta/2) = t
    x = sp.Symbol("x")
    q = alg.sqrt_as_variable(1 / sp.sqrt(1 - x**2) + sp.sqrt(1 - x**2), 1 - x**2, "r")
    r = sp.Symbol("r", real=True)
    assert q.expr == 1 / r + r
    assert alg.reduce_to_zero(q.expr * r - 2 + x**2, q.relations, (r, x)).is_zero
    assert "reduces to 0" in alg.reduce_to_zero(r**2 + x**2 - 1, q.relations, (r, x)).describe()


def test_ddg_bracket_matches_printed():
    f = S.closed_forms()
    printed = S._alg(S.PRINTED["eq:supp-sp-ddg-bracket"])
    sub = {S.sa: f["sin_alpha"], S.ca: f["cos_alpha"], S.sb: f["sin_beta"], S.cb: f["cos_beta"],
           S.sg: f["sin_gamma"], S.cg: f["cos_gamma"], S.sd: f["sin_delta"], S.cd: f["cos_delta"]}
    assert sp.cancel(printed.xreplace(sub) - f["bracket"]) == 0


# ------------------------------------------------------------------ numeric, independent
def _exact(p):
    return [sp.Rational(v) for v in p.slit.args], sp.Rational(p.x)


def _solid(P, Q, R):
    """Van Oosterom-Strackee: tan(E/2) = |det[P,Q,R]| / (1 + P.Q + Q.R + R.P) (unit vectors)."""
    det = abs(mpmath.det(mpmath.matrix([P, Q, R])))
    dot = lambda u, v: sum(ui * vi for ui, vi in zip(u, v))
    return 2 * mpmath.atan2(det, 1 + dot(P, Q) + dot(Q, R) + dot(R, P))


def _unit(p, K):
    r = mpmath.sqrt(K)
    return [x * r for x in p]


def _printed_num(label, vals):
    expr = S.PRINTED[label]
    return mpmath.mpf(str(sp.N(expr.subs(vals), 40)))


@settings(max_examples=15, deadline=None)
@given(slit_points(kinds=("small", "moderate", "near_max"), x_kinds=("interior", "near_lower")))
def test_printed_formulas_on_reference_void(p):
    args, x = _exact(p)
    if x == 1:
        return                      # compact state: degenerate void, nothing to measure
    RAN_PRINTED.append(p.tag)
    a, b, c, d, K = args
    with mpmath.workdps(60):
        alpha = mpmath.acos(mpmath.mpf(x.p) / x.q)
        al, be, ga, de = reference_angles(a, b, c, d, K, alpha, dps=70)
        F2, X1, F1, X2 = (_unit(v, mpmath.mpf(K.p) / K.q) for v in ref_points(a, b, c, d, K, alpha, dps=70))
        rk = sp.sqrt(K)
        vals = {S.A: a * rk, S.B: b * rk, S.C: c * rk, S.D: d * rk,
                S.alpha: sp.Float(mpmath.nstr(al, 45), 45), S.beta: sp.Float(mpmath.nstr(be, 45), 45),
                S.gamma: sp.Float(mpmath.nstr(ga, 45), 45), S.delta: sp.Float(mpmath.nstr(de, 45), 45)}
        tol = mpmath.mpf(10) ** -28
        for lab in ("eq:supp-sp-cos-1", "eq:supp-sp-cos-2"):
            lhs, rhs = S.PRINTED[lab]
            assert abs(sp.N((lhs - rhs).subs(vals), 40)) < 1e-30
        KSa, KSg = _solid(F2, X1, X2), _solid(F1, X1, X2)
        # eq:supp-sp-id (Girard + split) on the constructed void
        assert abs(al + be + ga + de - 2 * mpmath.pi - KSa - KSg) < tol
        # eq:supp-tanSalpha2 against the solid angle of F2 X1 X2
        assert abs(mpmath.tan(KSa / 2) - _printed_num("eq:supp-tanSalpha2", vals)) < tol * (1 + abs(mpmath.tan(KSa / 2)))
        # eq:supp-sp-id-2 with A, B from the printed forms
        sA, sB, sC, sD = (mpmath.sin(mpmath.mpf(sp.N(v * rk, 45).__str__())) for v in (a, b, c, d))
        Aval = _printed_num("eq:supp-sp-dS_alpha", vals)
        Bval = _printed_num("eq:supp-sp-dS_gamma", vals)
        num = sC * sD * mpmath.sin(de) + sA * sB * mpmath.sin(be)
        den = Bval * sA * sD * mpmath.sin(al) + Aval * sB * sC * mpmath.sin(ga)
        assert abs(num / den - 1) < tol


@settings(max_examples=10, deadline=None)
@given(slit_points(kinds=("small", "moderate", "near_max"), x_kinds=("interior",)))
def test_angle_rates_against_mpmath_diff(p):
    lo, hi = x_range(p.slit)
    if not float(lo) + 1e-4 < p.x < float(hi) - 1e-4:
        return
    RAN.append(p.tag)
    args, x = _exact(p)
    a, b, c, d, K = args
    with mpmath.workdps(30):
        alpha0 = mpmath.acos(mpmath.mpf(x.p) / x.q)
        ang = lambda t, k: reference_angles(a, b, c, d, K, t, dps=100)[k]
        al, be, ga, de = reference_angles(a, b, c, d, K, alpha0, dps=40)
        rk = sp.sqrt(K)
        vals = {S.A: a * rk, S.B: b * rk, S.C: c * rk, S.D: d * rk, S.alpha: sp.Float(mpmath.nstr(al, 40), 40),
                S.beta: sp.Float(mpmath.nstr(be, 40), 40), S.gamma: sp.Float(mpmath.nstr(ga, 40), 40),
                S.delta: sp.Float(mpmath.nstr(de, 40), 40)}
        tol = mpmath.mpf(10) ** -20
        dbe = mpmath.diff(lambda t: ang(t, 1), alpha0)
        dga = mpmath.diff(lambda t: ang(t, 2), alpha0)
        dde = mpmath.diff(lambda t: ang(t, 3), alpha0)
        assert abs(dbe - _printed_num("eq:supp-sp-dBeta-dAlpha", vals)) < tol * (1 + abs(dbe))
        assert abs(dga - _printed_num("eq:supp-sp-dAlpha-dGamma", vals)) < tol * (1 + abs(dga))
        assert abs(dde / dbe - _printed_num("eq:supp-sp-dBeta-dDelta", vals)) < tol * (1 + abs(dde / dbe))
        # A(alpha) = 1 - d(K S_alpha)/d alpha with the solid-angle area
        Kf = mpmath.mpf(K.p) / K.q

        def KSa(t):
            F2, X1, F1, X2 = (_unit(v, Kf) for v in ref_points(a, b, c, d, K, t, dps=100))
            return _solid(F2, X1, X2)
        assert abs(1 - mpmath.diff(KSa, alpha0) - _printed_num("eq:supp-sp-dS_alpha", vals)) < tol


def test_angle_rates_ran_on_enough_points():
    """Guard against the interior filter above silently skipping every example."""
    if not RAN or not RAN_PRINTED:         # run alone (-k, xdist): draw the examples now
        test_angle_rates_against_mpmath_diff()
        test_printed_formulas_on_reference_void()
    assert len(RAN) >= 3, RAN
    assert len(RAN_PRINTED) >= 5, RAN_PRINTED


def test_planar_limit_discriminates():
    """Negative control for slit.planar_limit: the K -> 0 limit of the spherical cos(beta) is
    the plane cos(beta), not the plane cos(delta) (the series comparison is not vacuous)."""
    kn, kd, lim = S.eps_limit("cos_beta")
    assert kn == kd == 4
    g = S.planar_forms()
    assert sp.cancel(lim - g["cos_beta"]) == 0
    assert sp.cancel(lim - g["cos_delta"]) != 0


def test_cleared_bracket_is_the_bracket():
    # the polynomial form used by the t^f reductions (eq:supp-sp-ddgp, eq:supp-pl-ddgp) is the
    # bracket of eq:supp-sp-ddg times -S_alpha S_beta S_gamma S_delta, identically
    import sympy as sp

    from sqk_symbolic.slit import ddg_bracket, ddg_bracket_cleared

    Ss = sp.symbols("Sa Sb Sg Sd", positive=True)
    Cs = sp.symbols("Ca Cb Cg Cd", real=True)
    sigma, den = ddg_bracket_cleared(*Ss, *Cs)
    assert sp.cancel(ddg_bracket(*Ss, *Cs) + sigma / den) == 0
    wrong = sigma + Ss[0] ** 2 * Cs[2] * Ss[1] * Ss[3]  # a dropped term must be detected
    assert sp.cancel(ddg_bracket(*Ss, *Cs) + wrong / den) != 0
