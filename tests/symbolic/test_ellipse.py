"""The spherical ellipse of SM Sec. III (sqk_symbolic.ellipse) against independent computations.

* gbar'' from the t^f form (eq:supp-sp-ddgp) vs a 50-digit finite-difference second derivative
  of cos(beta) measured on the 3D-vector slit of numeric/reference.py;
* the ellipse sides and angles vs the 3D-vector construction from (a, b, c, d, alpha);
* the map (a, b, c, d, K, cos alpha) -> (f, l, th1, th2) as an inverse of the parametrisation;
* the exact reductions can fail: a perturbed t^f_2 does not reduce to zero.
"""
import math

import mpmath
import pytest
import sympy as sp
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from numeric.slits.reference import reference_angles, reference_gbar
from sqk_symbolic import ellipse as E
from tests.strategies import slit_points, x_range


def _fd_second(sides, K, x0, lo, hi):
    """d^2 cos(beta)/d cos(alpha)^2 by central differences at 50 digits (reference at 90).

    The step is 1e-5 of the distance to the nearest end of the feasible range, so the
    truncation error is ~1e-10 relative; the reference values carry 90 digits."""
    with mpmath.workdps(50):
        x0 = mpmath.mpf(x0)
        h = mpmath.mpf("1e-5") * min(x0 - lo, hi - x0)
        g = lambda x: reference_gbar(*sides, K, x, dps=90)
        return mpmath.diff(g, x0, 2, h=h)


def focal_ratio(draw, corner):
    """f/l for a hypothesis draw: thin slits (f -> l), nearly coincident foci (f -> 0), generic."""
    if corner == "thin":
        return 1 - 10 ** -draw(st.floats(2, 9))
    if corner == "foci":
        return 10 ** -draw(st.floats(2, 6))
    return draw(st.floats(0.05, 0.95))


@st.composite
def ellipses(draw):
    """(F, L, th1, th2, K) of a convex void, reaching: thin slits (f -> l), nearly coincident foci
    (f -> 0), l sqrt(K) near pi/2, tiny K, and th1 - th2 near / at pi (Moebius slits)."""
    K = draw(st.sampled_from([1.0, 2.5, 1e-6, 1e-12, 0.3]))
    corner = draw(st.sampled_from(["generic", "thin", "foci", "near_half_pi", "mobius"]))
    u = draw(st.floats(0.02, 0.98))
    if corner == "near_half_pi":
        L = math.pi / 2 * (1 - 10 ** -draw(st.floats(2, 8)))
    else:
        L = draw(st.floats(0.05, 1.4))
    r = focal_ratio(draw, corner)
    F = r * L
    th1 = draw(st.floats(0.05, math.pi - 0.05))
    # convexity band around th2 = th1 - pi: |sin(th1 - th2)| < tan F cot L (k2 s1 - k1 s2)
    k1 = math.sqrt(math.cos(th1) ** 2 + math.sin(th1) ** 2 / math.cos(F) ** 2)
    bound = math.tan(F) / math.tan(L) * 2 * k1 * math.sin(th1)
    width = math.asin(min(1.0, 0.9 * bound))
    delta = 0.0 if corner == "mobius" else (2 * u - 1) * width
    th2 = th1 - math.pi + delta
    assume(-math.pi < th2 < 0)
    rk = math.sqrt(K)
    f, l = F / rk, L / rk
    try:
        E.ellipse_angles(f, l, th1, th2, K, dps=30)
    except ValueError:
        assume(False)
    return f, l, th1, th2, K


@settings(max_examples=25, deadline=None)
@given(ellipses())
def test_tf_form_matches_finite_differences(p):
    f, l, th1, th2, K = p
    sides = E.ellipse_sides(f, l, th1, th2, K, dps=40)
    alpha = E.ellipse_angles(f, l, th1, th2, K, dps=40)[0]
    with mpmath.workdps(40):
        x0 = mpmath.cos(alpha)
    lo, hi = x_range((*sides, K), dps=40)
    assume(lo < x0 < hi)
    fd = _fd_second(sides, K, x0, lo, hi)
    tf = E.gbar_second_tf(f, l, th1, th2, K, dps=30)
    assert tf > 0
    assert abs(tf - fd) <= mpmath.mpf("1e-7") * abs(fd)


@settings(max_examples=20, deadline=None)
@given(slit_points(kinds=("tiny", "small", "moderate", "near_max"),
                   x_kinds=("interior", "near_compact", "near_lower")))
def test_map_from_slit_and_tf_form(pt):
    """Shared slit corners (rhombi: f -> 0, near-compact: thin, near_pi, tiny K) through the map."""
    a, b, c, d, K = pt.slit.args
    lo, hi = x_range(pt.slit, dps=40)
    assume(lo < pt.x < 1)
    try:
        f, l, th1, th2 = E.ellipse_from_slit(a, b, c, d, K, pt.x, dps=40)
    except ValueError:
        assume(False)
    # round trip: the ellipse point has the given sides and opening angle
    sides = E.ellipse_sides(f, l, th1, th2, K, dps=40)
    for s, t in zip(sides, (a, b, c, d)):
        assert abs(s - t) <= mpmath.mpf("1e-25") * max(a + b, 1)
    alpha = E.ellipse_angles(f, l, th1, th2, K, dps=40)[0]
    with mpmath.workdps(40):
        assert abs(mpmath.cos(alpha) - pt.x) <= mpmath.mpf("1e-20")
    fd = _fd_second((a, b, c, d), K, pt.x, lo, hi)
    tf = E.gbar_second_tf(f, l, th1, th2, K, dps=30)
    assert tf > 0
    assert abs(tf - fd) <= mpmath.mpf("1e-6") * abs(fd)


@settings(max_examples=15, deadline=None)
@given(ellipses())
def test_sides_and_angles_match_reference(p):
    f, l, th1, th2, K = p
    a, b, c, d = E.ellipse_sides(f, l, th1, th2, K, dps=40)
    assert abs((a + b) - 2 * mpmath.mpf(l)) <= mpmath.mpf("1e-30") * l
    assert abs((c + d) - 2 * mpmath.mpf(l)) <= mpmath.mpf("1e-30") * l
    ours = E.ellipse_angles(f, l, th1, th2, K, dps=40)
    ref = reference_angles(a, b, c, d, K, ours[0], dps=40)
    for x, y in zip(ours, ref):
        assert abs(x - y) <= mpmath.mpf("1e-22")


def test_vertices_on_sphere_and_ellipse():
    f, l, th1, th2, K = 0.3, 0.8, 1.0, -2.2, 2.0
    F1, F2, X1, X2 = E.ellipse_vertices(f, l, th1, th2, K, dps=40)
    with mpmath.workdps(40):
        R = 1 / mpmath.sqrt(K)
        for P in (F1, F2, X1, X2):
            assert abs(mpmath.sqrt(sum(x * x for x in P)) - R) < mpmath.mpf("1e-35")
        arc = lambda p, q: R * mpmath.acos(sum(x * y for x, y in zip(p, q)) / R**2)
        for X in (X1, X2):
            assert abs(arc(F1, X) + arc(F2, X) - 2 * l) < mpmath.mpf("1e-30")
        assert X1[1] > 0 > X2[1]
        # the side assignment of the notation: a = |F2 X1|, b = |X1 F1|, c = |F1 X2|, d = |X2 F2|
        a, b, c, d = E.ellipse_sides(f, l, th1, th2, K, dps=40)
        assert abs(arc(F2, X1) - a) < 1e-30 and abs(arc(X1, F1) - b) < 1e-30
        assert abs(arc(F1, X2) - c) < 1e-30 and abs(arc(X2, F2) - d) < 1e-30


def test_tf_values_match_symbolic_templates():
    """Numeric t^f vs the printed SymPy templates (both transcriptions of eq:supp-sp-tfi) and
    the symbolic t^f form vs the symbolic bracket, evaluated at one point (50 digits)."""
    F, L, th1, th2 = sp.Rational(1, 3), sp.Rational(9, 10), sp.Rational(11, 10), -2
    vals = {E.S.sf: sp.sin(F), E.S.cf: sp.cos(F), E.S.sl: sp.sin(L), E.S.cl: sp.cos(L),
            E.S.s1: sp.sin(th1), E.S.c1: sp.cos(th1), E.S.s2: sp.sin(th2), E.S.c2: sp.cos(th2)}
    vals[E.S.kap1] = sp.sqrt(1 - vals[E.S.sf]**2 * vals[E.S.c1]**2)
    vals[E.S.kap2] = sp.sqrt(1 - vals[E.S.sf]**2 * vals[E.S.c2]**2)
    vals[E.S.w] = sp.sqrt(vals[E.S.sl]**2 - vals[E.S.sf]**2)
    num = E.tf_values(F, L, th1, th2, 1, dps=40)
    for t_sym, t_num in zip(E.tf_printed(), num):
        assert abs(sp.N(t_sym.subs(vals), 45) - sp.Float(mpmath.nstr(t_num, 40), 45)) < 1e-35
    br = sp.N(E.bracket().subs(vals), 40)
    tf = sp.N(E.tf_form().subs(vals), 40)
    assert abs(br - tf) < 1e-30 * abs(br)


def test_reduction_detects_a_wrong_coefficient():
    """The exact check is not vacuous: t^f_2 with a flipped sign inside does not reduce to 0."""
    t1, t2, t3, t4 = E.tf_printed()
    Sd = E.S.s1 * E.S.c2 - E.S.c1 * E.S.s2
    wrong_t2 = E.S.cf**2 * (2 * E.S.s1**2 + Sd**2 + 2 * E.S.s2**2) * Sd**2
    assert not E.reduce_expr(t2 - wrong_t2)[1].is_zero
    assert E.reduce_expr(E.check_t2_rewrite()[0] - t2)[1].is_zero


def test_exact_identities_reduce_to_zero():
    assert E.check_ddgp()[1].is_zero
    assert E.check_denominator()[1].is_zero
    assert all(r[1].is_zero for r in E.check_id2().values())
    assert E.check_endpoint()[1][1].is_zero


def test_float_default_and_thin_slit_stability():
    # dps=None returns float64; a thin slit (l - f = 1e-10 l) still gives a finite positive value
    v = E.gbar_second_tf(0.5, 0.5 * (1 + 1e-10), 1.3, -1.9, 1.0)
    assert isinstance(v, float) and v > 0 and math.isfinite(v)
    hi = E.gbar_second_tf(0.5, 0.5 * (1 + 1e-10), 1.3, -1.9, 1.0, dps=40)
    assert abs(v - float(hi)) <= 1e-12 * abs(v)


@pytest.mark.parametrize("args, msg", [
    ((0.5, 0.4, 1.0, -2.0, 1.0), "0 < f < l"),
    ((0.3, 1.7, 1.0, -2.0, 1.0), "pi/2"),
    ((0.3, 0.8, 3.5, -2.0, 1.0), "theta1"),
    ((0.3, 0.8, 1.0, 0.5, 1.0), "theta2"),
    ((0.3, 0.8, 1.0, -0.2, 1.0), "convex"),
    ((0.3, 0.8, 1.0, -2.0, -1.0), "K must be"),
])
def test_bad_input_raises(args, msg):
    with pytest.raises(ValueError, match=msg):
        E.gbar_second_tf(*args, dps=20)


def test_map_rejects_unequal_sums():
    with pytest.raises(ValueError, match="a \\+ b = c \\+ d"):
        E.ellipse_from_slit(0.3, 0.4, 0.5, 0.3, 1.0, 0.2, dps=20)


@pytest.mark.parametrize("pos, bad, shown", [(4, float("nan"), "K must be a finite real number"),
                                             (0, None, "f must be a finite real number"),
                                             (1, "abc", "l must be a finite real number"),
                                             (2, float("inf"), "theta1 must be a finite real")])
def test_non_numbers_raise_value_error_not_nan(pos, bad, shown):
    """K = NaN used to give NaN silently; None a TypeError; text 'could not convert ...'."""
    args = [0.3, 0.8, 1.0, -2.0, 1.0]
    args[pos] = bad
    for fn in (E.gbar_second_tf, E.ellipse_angles, E.ellipse_sides, E.tf_values):
        with pytest.raises(ValueError, match=shown):
            fn(*args)
    with pytest.raises(ValueError, match="K must be a finite real number"):
        E.ellipse_from_slit(0.3, 0.4, 0.5, 0.2, float("nan"), 0.2)
    with pytest.raises(ValueError, match=r"cos\(alpha\) must be a finite real number"):
        E.ellipse_from_slit(0.3, 0.4, 0.5, 0.2, 1, None)
