"""Planar slits (SM Sec. V, sqk_symbolic.planar) against independent computations.

* g~'' from eq:supp-pl-ddgp vs 50-digit finite differences of cos(beta) measured on the planar
  vector construction of numeric/reference.py (K = 0);
* continuity K -> 0: the spherical t^f form at tiny K approaches the planar form;
* parallelograms: g~'' = 0 and the reference's finite differences vanish too;
* the derived (series) t~_i equal the printed ones, and a wrong printed form would be detected.
"""
import math

import mpmath
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from numeric.slits.reference import reference_angles
from sqk_symbolic import ellipse as E
from sqk_symbolic import planar as Pl
from tests.strategies import SHAPE_KINDS, slit_points, x_range
from tests.symbolic.test_ellipse import _fd_second as _fd_second_spherical
from tests.symbolic.test_ellipse import focal_ratio


def _x_range0(sides):
    """Feasible cos(alpha) of a planar slit: gamma = pi where the diagonal equals b + c."""
    a, b, c, d = (mpmath.mpf(v) for v in sides)
    with mpmath.workdps(40):
        return max(mpmath.mpf(-1), (a * a + d * d - (b + c) ** 2) / (2 * a * d)), mpmath.mpf(1)


def _fd_second(sides, x0, lo, hi, K=0):
    """The 50-digit central difference of tests/test_symbolic_ellipse.py (planar: K = 0)."""
    return _fd_second_spherical(sides, K, x0, lo, hi)


@st.composite
def planar_ellipses(draw):
    """(f, l, th1, th2) of a convex planar void: thin slits, nearly coincident foci, near-
    parallelograms (th1 - th2 -> pi), generic."""
    corner = draw(st.sampled_from(["generic", "thin", "foci", "near_parallelogram"]))
    l = draw(st.floats(0.1, 10.0))
    r = focal_ratio(draw, corner)
    f = r * l
    th1 = draw(st.floats(0.05, math.pi - 0.05))
    bound = r * 2 * math.sin(th1)            # convex iff f (s1 - s2) > l |sin(th1 - th2)|
    width = math.asin(min(1.0, 0.9 * bound))
    u = draw(st.floats(0.02, 0.98))
    delta = (2 * u - 1) * width
    if corner == "near_parallelogram":
        delta = math.copysign(10 ** -draw(st.floats(3, 9)), delta or 1.0) * width
    th2 = th1 - math.pi + delta
    assume(-math.pi < th2 < 0 and delta != 0)
    try:
        Pl.planar_angles(f, l, th1, th2, dps=30)
    except ValueError:
        assume(False)
    return f, l, th1, th2


@settings(max_examples=25, deadline=None)
@given(planar_ellipses())
def test_planar_tf_form_matches_finite_differences(p):
    f, l, th1, th2 = p
    sides = E.ellipse_sides(f, l, th1, th2, 0, dps=40)
    alpha = Pl.planar_angles(f, l, th1, th2, dps=40)[0]
    with mpmath.workdps(40):
        x0 = mpmath.cos(alpha)
    lo, hi = _x_range0(sides)
    assume(lo < x0 < hi)
    fd = _fd_second(sides, x0, lo, hi)
    tf = Pl.planar_gbar_second_tf(f, l, th1, th2, dps=30)
    assert tf > 0
    assert abs(tf - fd) <= mpmath.mpf("1e-7") * abs(fd)
    # gbar_second_tf(K = 0) dispatches to the planar form
    assert E.gbar_second_tf(f, l, th1, th2, 0, dps=30) == tf


@settings(max_examples=15, deadline=None)
@given(slit_points(shapes=tuple(s for s in SHAPE_KINDS if s != "near_pi"), kinds=("zero",), x_kinds=("interior", "near_compact", "near_lower")))
def test_planar_map_from_shared_slits(pt):
    a, b, c, d, K = pt.slit.args
    lo, hi = x_range(pt.slit, dps=40)
    assume(lo < pt.x < 1)
    try:
        f, l, th1, th2 = E.ellipse_from_slit(a, b, c, d, 0, pt.x, dps=40)
    except ValueError:
        assume(False)
    for s, t in zip(E.ellipse_sides(f, l, th1, th2, 0, dps=40), (a, b, c, d)):
        assert abs(s - t) <= mpmath.mpf("1e-25") * (a + b)
    fd = _fd_second((a, b, c, d), pt.x, lo, hi)
    if abs(th1 - th2 - mpmath.pi) < mpmath.mpf("1e-25"):   # parallelogram (a = c): g~'' = 0
        assert abs(fd) < mpmath.mpf("1e-12")
        return
    tf = Pl.planar_gbar_second_tf(f, l, th1, th2, dps=30)
    assert tf > 0
    assert abs(tf - fd) <= mpmath.mpf("1e-6") * abs(fd)


@settings(max_examples=15, deadline=None)
@given(planar_ellipses())
def test_planar_angles_match_reference(p):
    f, l, th1, th2 = p
    a, b, c, d = E.ellipse_sides(f, l, th1, th2, 0, dps=40)
    ours = Pl.planar_angles(f, l, th1, th2, dps=40)
    ref = reference_angles(a, b, c, d, 0, ours[0], dps=40)
    for x, y in zip(ours, ref):
        assert abs(x - y) <= mpmath.mpf("1e-22")


@pytest.mark.parametrize("K", ["1e-10", "1e-20"])
def test_spherical_form_tends_to_planar(K):
    """At fixed lengths, the spherical t^f form at curvature K differs from the planar one by
    O(K * length^2) (K enters only through the scaled lengths, analytically in K)."""
    f, l, th1, th2 = 0.4, 1.0, 1.3, -1.7
    sph = E.gbar_second_tf(f, l, th1, th2, mpmath.mpf(K), dps=40)
    pla = Pl.planar_gbar_second_tf(f, l, th1, th2, dps=40)
    assert abs(sph - pla) <= 100 * mpmath.mpf(K) * abs(pla)
    assert abs(sph - pla) > 0     # the curvature correction is really there


def test_parallelogram_second_derivative_vanishes():
    f, l, th1 = 0.3, 1.0, 1.1
    with mpmath.workdps(60):
        th2 = th1 - mpmath.pi
    assert abs(Pl.planar_gbar_second_tf(f, l, th1, th2, dps=40)) < mpmath.mpf("1e-40")
    a, b, c, d = E.ellipse_sides(f, l, th1, th2, 0, dps=40)
    assert abs(a - c) < 1e-35 and abs(b - d) < 1e-35
    alpha = Pl.planar_angles(f, l, th1, th2, dps=40)[0]
    with mpmath.workdps(40):
        x0 = mpmath.cos(alpha)
    lo, hi = _x_range0((a, b, c, d))
    assert abs(_fd_second((a, b, c, d), x0, lo, hi)) < mpmath.mpf("1e-12")


def test_derived_planar_tf_equal_printed():
    derived, _ = Pl.planar_tf_derived()
    for dv, pv in zip(derived, Pl.planar_tf_printed()):
        assert Pl.preduce(dv - pv)[1].is_zero
    assert Pl.check_planar_ddgp()[1].is_zero


def test_wrong_planar_form_is_detected():
    """The series comparison can fail: t~3 with the spherical k-factors' next order kept wrong
    (here simply f^2 (s1 + s2)^2) does not match the derived coefficient."""
    derived, _ = Pl.planar_tf_derived()
    wrong = Pl.P.f**2 * (Pl.P.s1 + Pl.P.s2)**2
    assert not Pl.preduce(derived[2] - wrong)[1].is_zero


@pytest.mark.parametrize("args, msg", [
    ((0.5, 0.4, 1.0, -2.0), "0 < f < l"),
    ((0.3, 0.8, -0.1, -2.0), "theta1"),
    ((0.3, 0.8, 1.0, 0.3), "theta2"),
    ((0.3, 0.8, 1.0, -0.2), "convex"),
])
def test_planar_bad_input(args, msg):
    with pytest.raises(ValueError, match=msg):
        Pl.planar_gbar_second_tf(*args, dps=20)


def test_planar_tf_values_match_printed_templates():
    """planar_tf_values (mpmath transcription of eq:supp-pl-tfi) vs the SymPy template
    planar_tf_printed evaluated at the same point: the two transcriptions are tied."""
    import sympy as sp
    f, l, th1, th2 = sp.Rational(3, 10), sp.Rational(4, 5), sp.Rational(11, 10), sp.Rational(-21, 10)
    vals = {Pl.P.f: f, Pl.P.s1: sp.sin(th1), Pl.P.c1: sp.cos(th1),
            Pl.P.s2: sp.sin(th2), Pl.P.c2: sp.cos(th2)}
    num = Pl.planar_tf_values(f, l, th1, th2, dps=40)
    for t_sym, t_num in zip(Pl.planar_tf_printed(), num):
        assert abs(sp.N(t_sym.subs(vals), 45) - sp.Float(mpmath.nstr(t_num, 40), 45)) < 1e-35
