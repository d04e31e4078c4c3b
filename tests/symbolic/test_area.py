"""Spherical square area and dome ratio: closed forms against a 3D triangulation."""
import mpmath
import pytest
import sympy as sp
from hypothesis import given, settings, strategies as st

from sqk_symbolic.area import (derive_angle, derive_sides, dome_area, dome_ratio, square_area,
                               square_corners)


def _corners_mp(s):
    t0, p0 = s / 2, mpmath.asin(mpmath.tan(s / 2))
    X, Y, Z = mpmath.cos(t0) * mpmath.cos(p0), mpmath.cos(t0) * mpmath.sin(p0), mpmath.sin(t0)
    return [X, -Y, -Z], [X, Y, -Z], [X, Y, Z], [X, -Y, Z]


def _dot(u, v):
    return sum(u[i] * v[i] for i in range(3))


def _cross(u, v):
    return [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]


def _triangulated_area(s):
    """Two spherical triangles LB-RB-RU, LB-RU-LU; each by l'Huilier's theorem from its sides."""
    LB, RB, RU, LU = _corners_mp(s)

    def side(P, Q):
        return mpmath.atan2(mpmath.sqrt(_dot(_cross(P, Q), _cross(P, Q))), _dot(P, Q))

    def tri(P, Q, R):
        a, b, c = side(Q, R), side(P, R), side(P, Q)
        h = (a + b + c) / 2
        t = mpmath.tan(h / 2) * mpmath.tan((h - a) / 2) * mpmath.tan((h - b) / 2) * mpmath.tan((h - c) / 2)
        return 4 * mpmath.atan(mpmath.sqrt(t))
    return tri(LB, RB, RU) + tri(LB, RU, LU)


@pytest.mark.parametrize("frac", ["1/10", "1/3", "93/200", "49/100"])
def test_area_formula_vs_lhuilier_40_digits(frac):
    s_exact = sp.Rational(frac) * sp.pi
    with mpmath.workdps(50):
        s = mpmath.mpf(sp.Rational(frac).p) / sp.Rational(frac).q * mpmath.pi
        ref = _triangulated_area(s)
        val = mpmath.mpf(str(sp.N(square_area(s_exact), 50)))
        assert abs(val - ref) < mpmath.mpf(10) ** -40


@settings(max_examples=15, deadline=None)
@given(st.floats(min_value=1e-4, max_value=1.57, allow_nan=False))
def test_area_formula_hypothesis(s):
    with mpmath.workdps(30):
        ref = _triangulated_area(mpmath.mpf(s))
        val = 4 * mpmath.atan(mpmath.sin(mpmath.mpf(s) / 2) ** 2 * mpmath.sqrt(mpmath.sec(mpmath.mpf(s))))
        assert abs(val - ref) <= mpmath.mpf(10) ** -20 * max(1, ref)


def test_corners_have_side_s():
    s = sp.Rational(2, 5) * sp.pi
    LB, RB, RU, LU = square_corners(s)
    for P, Q in ((LB, RB), (RB, RU), (RU, LU), (LU, LB)):
        assert abs(sp.N(sp.acos(P.dot(Q)) - s, 40)) < 1e-35


def test_dome_ratio_near_two():
    # the paper states S_dome/S_squa ~ 2.0 (main text); S_dome from 2 pi r h, S_squa triangulated
    with mpmath.workdps(30):
        ref = 2 * mpmath.pi * mpmath.mpf("1.2") / _triangulated_area(mpmath.mpf("0.465") * mpmath.pi)
        val = mpmath.mpf(str(sp.N(dome_ratio(sp.Rational(93, 200) * sp.pi, sp.Rational(6, 5)), 30)))
        assert abs(val - ref) < mpmath.mpf(10) ** -25
    assert abs(float(val) - 2.0) < 0.05


def test_certificates():
    d = derive_sides()
    assert d["r_vert"].is_zero and d["r_horiz"].is_zero
    a = derive_angle()
    assert a["r_theta"].is_zero and a["r_area"].is_zero


@pytest.mark.parametrize("s", [0, -1, sp.pi / 2, 2])
def test_bad_side(s):
    with pytest.raises(ValueError, match="side s"):
        square_area(s)


@pytest.mark.parametrize("r, h", [(0, 1), (1, 0), (1, 3)])
def test_bad_dome(r, h):
    with pytest.raises(ValueError, match="0 < h"):
        dome_area(r, h)


@pytest.mark.parametrize("bad", [None, "abc", float("nan")])
def test_non_numbers_are_rejected(bad):
    # used to be AttributeError (None), a Symbol 'abc', or TypeError (NaN comparison)
    with pytest.raises(ValueError, match="side s must be a (finite )?real number"):
        square_area(bad)
    with pytest.raises(ValueError, match="h must be a (finite )?real number"):
        dome_area(1, bad)
