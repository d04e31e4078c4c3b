"""numeric.slits.slit: the stable closed forms of one slit against the 3D-vector reference
(numeric.slits.reference), mpmath.diff, the Moebius form and the K -> 0 limit."""
import math
from fractions import Fraction

import mpmath
import numpy as np
import pytest
import sympy

from numeric.slits.reference import reference_angles, reference_gbar
from numeric.slits.slit import Slit

PI = math.pi


def _near_pi():
    tot = PI * (1 - 1e-3)
    a, d = 0.4 * tot, 0.7 * tot
    return Slit(a, tot - a, tot - d, d, K=1)


CASES = {
    "general": lambda: Slit(0.45, 0.4, 0.5, 0.35, K=1),
    "exact-decimal": lambda: Slit("0.45", "0.4", "0.5", "0.35", K="1"),
    "kite": lambda: Slit(0.5, 0.3, 0.3, 0.5, K=1),            # a = d: E -> 0 at alpha = 0
    "thin": lambda: Slit("0.6", "0.3", "0.3 - 1e-7", "0.6 + 1e-7", K=1),
    "gamma-end": lambda: Slit(0.9, 0.2, 0.3, 0.8, K=1),       # gamma reaches pi first
    "planar": lambda: Slit(1.0, 0.8, 0.9, 0.9, K=0),
    "small-K": lambda: Slit(0.45, 0.4, 0.5, 0.35, K=1e-8),
    "big-K": lambda: Slit(0.2, 0.3, 0.15, 0.35, K=9),
    "sympy": lambda: Slit(sympy.pi / 7, sympy.pi / 9, sympy.pi / 8,
                          sympy.pi / 7 + sympy.pi / 9 - sympy.pi / 8, K=1),
    "near-pi": _near_pi,
}


def _ref(s, x, dps=50):
    a, b, c, d, K = s.values(dps + 20)
    return reference_gbar(a, b, c, d, K, x, dps=dps)


def _points(s, dps=50):
    """Interior points, points near the compact end and near the far end (in mpmath)."""
    with mpmath.workdps(dps + 10):
        lo = s.domain(dps + 10)[0]
        span = 1 - lo
        fr = [mpmath.mpf(v) for v in ("1e-25", "1e-8", "0.3", "0.7", "0.999999", "0.99999999999")]
        return [1 - f * span for f in fr]


@pytest.mark.parametrize("name", sorted(CASES))
def test_gbar_matches_3d_reference_40_digits(name):
    s = CASES[name]()
    for x in _points(s):
        got = s.gbar(x, dps=50)
        ref = _ref(s, x)
        assert abs(got - ref) < mpmath.mpf(10) ** -40, (name, x, got, ref)


@pytest.mark.parametrize("name", ["general", "kite", "gamma-end", "planar", "small-K"])
def test_angles_match_reference(name):
    s = CASES[name]()
    for x in _points(s)[1:5]:
        with mpmath.workdps(70):
            alpha = mpmath.acos(x)
        ref = reference_angles(*s.values(70), alpha, dps=50)
        got = s.angles(x, dps=50)
        for g, r in zip(got, ref):
            assert abs(g - r) < mpmath.mpf(10) ** -40, (name, x, got, ref)
        xf = float(x)
        with mpmath.workdps(70):
            ref_f = reference_angles(*s.values(70), mpmath.acos(xf), dps=30)
        for g, r in zip(s.angles(xf), ref_f):
            assert abs(g - float(r)) < 1e-12


@pytest.mark.parametrize("name", ["general", "kite", "gamma-end", "planar", "big-K"])
def test_derivatives_match_mpmath_diff_of_reference(name):
    s = CASES[name]()
    a, b, c, d, K = s.values(80)
    for x in _points(s, 30)[2:4]:
        with mpmath.workdps(30):
            f = lambda y: reference_gbar(a, b, c, d, K, y, dps=mpmath.mp.dps)  # noqa: E731
            d1 = mpmath.diff(f, x, 1)
            d2 = mpmath.diff(f, x, 2)
        assert abs(s.gbar_prime(x, 30) - d1) < 1e-22 * (1 + abs(d1))
        assert abs(s.gbar_second(x, 30) - d2) < 1e-20 * (1 + abs(d2))


@pytest.mark.parametrize("name", ["general", "kite", "planar", "thin"])
def test_compact_limit_slope(name):
    """gbar'(1) (0/0 in eq:supp-sp-dg) vs a one-sided mpmath.diff of the reference."""
    s = CASES[name]()
    a, b, c, d, K = s.values(80)
    with mpmath.workdps(30):
        # the reference has no compact point for kites (alpha = 0 is degenerate), so
        # differentiate at a point 1e-12 away and compare with the closed form there,
        # and check that the closed form's value at 1 is its own limit
        x0 = 1 - mpmath.mpf("1e-12")
        f = lambda y: reference_gbar(a, b, c, d, K, y, dps=mpmath.mp.dps)  # noqa: E731
        d_ref = mpmath.diff(f, x0, 1, direction=-1)
    assert abs(s.gbar_prime(x0, 30) - d_ref) < 1e-20
    limit = s.slope_at_compact(30)
    assert abs(limit - s.gbar_prime(x0, 30)) < 1e-9  # O(1e-12) slope change
    # closed form of the limit (module doc) at K = 0: -(d/b) (a+b)^2/(sqrt(ac)+sqrt(bd))^2
    if s.planar:
        with mpmath.workdps(40):
            pl = -(d / b) * (a + b) ** 2 / (mpmath.sqrt(a * c) + mpmath.sqrt(b * d)) ** 2
        assert abs(limit - pl) < 1e-28


def test_gbar_second_positive_and_float_prime_negative():
    """eq:supp-sp-ddgp: gbar'' > 0; eq:supp-sp-dg: gbar' < 0 (sign checks)."""
    for name in ("general", "kite", "gamma-end", "planar", "big-K", "thin"):
        s = CASES[name]()
        lo = s.domain()[0]
        xs = np.linspace(lo, 1.0, 41)[1:-1]
        assert np.all(s.gbar_second(xs) > 0), name
        assert np.all(s.gbar_prime(xs) < 0), name


@pytest.mark.parametrize("lengths", [(0.5, 0.3, 0.5, 0.3), (1.1, 0.4, 1.1, 0.4),
                                     ("pi/5", "pi/7", "pi/5", "pi/7")])
@pytest.mark.parametrize("K", [1, "0.25", 0])
def test_mobius_form_equals_general_form(lengths, K):
    s = Slit(*lengths, K=K)
    assert s.is_mobius
    g = Slit(*lengths, K=K)
    g._force_general = True
    lo = g.domain()[0]
    assert lo == -1.0
    for x in ("-0.9", "-0.3", "0.2", "0.8", "0.999"):
        xv = mpmath.mpf(x)
        for meth in ("gbar", "gbar_prime", "gbar_second"):
            m = getattr(s, meth)(xv, dps=40)
            q = getattr(g, meth)(xv, dps=40)
            assert abs(m - q) < mpmath.mpf(10) ** -35 * (1 + abs(m)), (meth, x)
    # eq:gei directly: g_i(y) = (y(1 + cA cB) - sA sB)/((1 + cA cB) - y sA sB), gbar(x) = g_i(-x)
    with mpmath.workdps(40):
        a, b, _c, _d, Kv = s.values(60)
        r = mpmath.sqrt(Kv)
        if Kv == 0:
            ca = cb = 1
            sa = sb = 0
        else:
            ca, cb = mpmath.cos(a * r), mpmath.cos(b * r)
            sa, sb = mpmath.sin(a * r), mpmath.sin(b * r)
        y = mpmath.mpf("0.3")
        gei = (y * (1 + ca * cb) - sa * sb) / ((1 + ca * cb) - y * sa * sb)
        assert abs(s.gbar(-y, 40) - gei) < mpmath.mpf(10) ** -35


def test_small_K_tends_to_planar_at_rate_K():
    """|gbar_K - gbar_0| = O(K): fitted log-log slope about 1."""
    lengths = (0.45, 0.4, 0.5, 0.35)
    planar = Slit(*lengths, K=0)
    x = mpmath.mpf("0.2")
    g0 = planar.gbar(x, 60)
    Ks = ["1e-12", "1e-8", "1e-4"]
    errs = [abs(Slit(*lengths, K=k).gbar(x, 60) - g0) for k in Ks]
    logs = [float(mpmath.log10(e)) for e in errs]
    slope = np.polyfit([-12, -8, -4], logs, 1)[0]
    assert 0.95 < slope < 1.05, (errs, slope)
    # K = 1e-30 in float64 and at 50 digits: continuous with K = 0
    tiny = Slit(*lengths, K=1e-30)
    assert abs(tiny.gbar(0.2) - planar.gbar(0.2)) < 1e-15
    assert abs(tiny.gbar(x, 50) - g0) < 1e-28
    assert abs(tiny.gbar_second(x, 50) - planar.gbar_second(x, 60)) < 1e-27


def test_float64_digits_vs_60_digit_reference():
    """>= 12 significant digits (absolute for cos values, relative for derivatives) on the
    domain away from the branch point; points 1e-6 (relative) from the far end included."""
    for name in ("general", "kite", "thin", "gamma-end", "planar", "small-K", "big-K"):
        s = CASES[name]()
        lo = s.domain()[0]
        xs = [1.0, 1 - 1e-13, 1 - 1e-5, 0.5 * (lo + 1), lo + 1e-6 * (1 - lo), lo + 1e-3]
        for x in xs:
            r = [s.gbar(x, 60), s.gbar_prime(x, 60), s.gbar_second(x, 60)]
            f = [s.gbar(x), s.gbar_prime(x), s.gbar_second(x)]
            assert abs(f[0] - float(r[0])) < 1e-13, (name, x)
            assert abs(f[1] - float(r[1])) < 1e-12 * abs(float(r[1])), (name, x)
            assert abs(f[2] - float(r[2])) < 1e-12 * abs(float(r[2])), (name, x)


def test_vectorised_float_matches_scalar():
    s = CASES["general"]()
    lo = s.domain()[0]
    xs = np.linspace(lo, 1, 12).reshape(3, 4)
    vals = s.gbar(xs)
    assert vals.shape == (3, 4)
    for x, v in zip(xs.ravel(), vals.ravel()):
        assert v == s.gbar(float(x))


def test_domain_ends():
    s = CASES["gamma-end"]()
    lo, hi = s.domain(40)
    assert hi == 1
    # gamma = pi exactly at the far end (reference: F1 on the diagonal X1X2)
    with mpmath.workdps(60):
        alpha = mpmath.acos(lo + mpmath.mpf("1e-30"))
    ang = reference_angles(*s.values(60), alpha, dps=40)
    assert abs(ang[2] - mpmath.pi) < 1e-13  # square-root branch: 1e-30 in x ~ 1e-15 in gamma
    with pytest.raises(ValueError):  # and just beyond, no void exists
        reference_angles(*s.values(60), mpmath.acos(lo - mpmath.mpf("1e-30")), dps=40)
    assert s.gbar_prime(lo, 40) == -mpmath.inf
    assert math.isinf(s.gbar_prime(s.domain()[0]))
    general = CASES["general"]()
    assert general.domain() == (-1.0, 1.0)  # alpha reaches pi first


# ----------------------------------------------------------------------------- bad input
@pytest.mark.parametrize("args, match", [
    ((0.0, 0.4, 0.2, 0.2, 1), "side a must be a positive"),
    ((0.5, -0.4, 0.45, -0.35, 1), "side b must be a positive"),
    ((0.5, 0.4, 0.45, 0.5, 1), "closure a \\+ b = c \\+ d"),
    ((2.0, 1.2, 1.6, 1.6, 1), "must be < pi/sqrt\\(K\\)"),
    ((0.5, 0.4, 0.45, 0.45, 16), "must be < pi/sqrt\\(K\\)"),
    ((float("nan"), 0.4, 0.45, 0.45, 1), "finite"),
    ((True, 0.4, 0.45, 0.45, 1), "real number"),
    (("__import__('os')", 0.4, 0.45, 0.45, 1), "only numbers"),  # the safe grammar
    ((sympy.Symbol("t"), 0.4, 0.45, 0.45, 1), "number"),
    (("1/3", "1/3", "1/3", "1/3 + 1/10**30", 1), "closure"),  # exact input is never snapped
])
def test_bad_slit_input(args, match):
    with pytest.raises(ValueError, match=match):
        Slit(*args[:4], K=args[4])


def test_snapping_of_float_closure():
    # 0.1 + 0.2 - 0.05 - 0.25 != 0 in exact binary values (a few ulps): snapped
    s = Slit(0.1, 0.2, 0.05, 0.25, K=1)
    assert s.snapped
    assert s.d == Fraction(0.1) + Fraction(0.2) - Fraction(0.05)
    assert s.a + s.b == s.c + s.d
    exact = Slit(Fraction(1, 10), Fraction(1, 5), Fraction(1, 20), Fraction(1, 4))
    assert not exact.snapped
    # the snapped slit is exactly closed at 100 digits: agrees with the reference there
    x = mpmath.mpf("0.3")
    assert abs(s.gbar(x, 100) - _ref(s, x, 100)) < mpmath.mpf(10) ** -95


def test_points_outside_domain_raise():
    s = CASES["gamma-end"]()
    lo = s.domain()[0]
    for bad in (1.0000001, lo - 1e-6, float("nan")):
        with pytest.raises(ValueError, match="domain|finite"):
            s.gbar(bad)
    with pytest.raises(ValueError, match="domain"):
        s.gbar_prime(np.array([0.0, lo - 0.01]))
    with pytest.raises(ValueError, match="domain"):
        s.gbar(mpmath.mpf(lo) - mpmath.mpf("1e-20"), dps=30)
    with pytest.raises(ValueError, match="dps"):
        s.gbar(0.5, dps=0)


@pytest.mark.parametrize("name", ["general", "kite", "gamma-end", "big-K", "near-pi"])
def test_paper_forms_of_the_derivatives(name):
    """The printed eq:supp-sp-dg and eq:supp-sp-ddg (with eq:kgbar), evaluated on the
    *measured* angles of the 3D reference, agree with the stable closed forms."""
    s = CASES[name]()
    a, b, c, d, K = s.values(70)
    for x in _points(s, 40)[2:5]:
        with mpmath.workdps(60):
            al, be, ga, de = reference_angles(a, b, c, d, K, mpmath.acos(x), dps=50)
            r = mpmath.sqrt(K)
            sA, sB, sC, sD = (mpmath.sin(t * r) for t in (a, b, c, d))
            sin, cot = mpmath.sin, mpmath.cot
            dg = -sD * sin(be) * sin(de) / (sB * sin(al) * sin(ga))
            kg = sin(be) * sin(de) * sD / (sin(al) ** 2 * sin(ga) ** 2 * sB ** 2 * sC)
            ddg = kg * (-sA * sD * sin(al) * cot(ga) - sB * sC * sin(ga) * cot(al)
                        - sA * sB * sin(be) * cot(de) - sC * sD * sin(de) * cot(be))
            assert abs(s.gbar_prime(x, 45) - dg) < 1e-38 * abs(dg)
            assert abs(s.gbar_second(x, 45) - ddg) < 1e-38 * abs(ddg)


@pytest.mark.parametrize("name", ["general", "kite", "gamma-end", "big-K", "thin"])
def test_paper_arccos_form_sp_cos_1(name):
    """The printed eq. sp-cos-1 (arccos of the two triangle cosines, e from the cosine rule),
    evaluated directly with generous guard digits, equals the stable closed form away from
    its 0/0 points."""
    s = CASES[name]()
    a, b, c, d, K = s.values(90)
    for x in _points(s, 40)[2:5]:
        with mpmath.workdps(80):
            r = mpmath.sqrt(K)
            A, B, C, D = (t * r for t in (a, b, c, d))
            cos, sin, acos = mpmath.cos, mpmath.sin, mpmath.acos
            E = acos(cos(A) * cos(D) + sin(A) * sin(D) * x)
            printed = cos(acos((cos(C) - cos(B) * cos(E)) / (sin(B) * sin(E)))
                          + acos((cos(D) - cos(A) * cos(E)) / (sin(A) * sin(E))))
        assert abs(s.gbar(x, 45) - printed) < 1e-40


@pytest.mark.parametrize("args, K", [
    ((0.5, 0.3, "0.5 + 1e-7", "0.3 - 1e-7"), 1),   # near-Moebius, alpha-end: beta, delta -> 0
    ((0.5, 0.3, "0.499999", "0.300001"), 0),       # near-parallelogram, gamma-end
    ((0.5, 0.3, 0.5, 0.3), 1),                     # Moebius: beta = delta -> 0 at x = -1
    ((0.5, 0.3, 0.3, 0.5), 1),                     # kite, gamma-end
    ((1.2, 0.5, "1.19999", "0.50001"), "0.5"),
])
def test_angles_full_relative_accuracy_near_zero_and_pi(args, K):
    """Float64 angles keep ~15 relative digits also where beta, delta -> 0 (second compact
    state approached) and gamma -> pi; the 50-digit angles agree with the reference."""
    s = Slit(*args, K=K)
    lo = s.domain()[0]
    for x in (lo, lo + 1e-12, lo + 1e-6, 0.5 * (lo + 1), 1 - 1e-9):
        m = s.angles(x, 50)
        f = s.angles(x)
        for fi, mi in zip(f, m):
            assert abs(fi - float(mi)) <= 1e-14 * float(mi), (x, f, m)
        if x > lo:
            with mpmath.workdps(70):
                ref = reference_angles(*s.values(70), mpmath.acos(x), dps=45)
            for mi, ri in zip(m, ref):
                assert abs(mi - ri) < 1e-35 * (1 + abs(ri)), (x, m, ref)


@pytest.mark.parametrize("name", ["general", "kite", "gamma-end", "planar", "big-K", "near-pi",
                                  "thin"])
def test_gbar_inverse_round_trip(name):
    """gbar_inverse (closed-form quadratic start + bracketed Newton) inverts gbar: at 40
    digits x is recovered to its rounding (u = 1 - x to ~1e-38 relative on top); in float64
    gbar(x') = y to 4e-16."""
    s = CASES[name]()
    lo = s.domain()[0]
    with mpmath.workdps(60):
        for x in _points(s, 60)[1:]:
            y = s.gbar(x, 60)
            xi = s.gbar_inverse(y, 40)
            # x is returned rounded to 40 digits: 1e-40 |x| on top of ~1e-38 in u
            assert abs(xi - x) <= 1e-39 * abs(x) + 1e-37 * (1 - x), (name, x, xi)
    for x in (1.0, 0.5 * (1 + lo), lo + 1e-6 * (1 - lo)):
        y = s.gbar(x)
        assert abs(s.gbar(s.gbar_inverse(y)) - y) <= 4e-16
    assert s.gbar_inverse(-1.0) == 1.0


def test_gbar_inverse_mobius_and_bad_input():
    s = Slit(0.5, 0.3, 0.5, 0.3, K=1)
    x = mpmath.mpf("-0.3")
    with mpmath.workdps(40):
        assert abs(s.gbar_inverse(s.gbar(x, 40), 40) - x) < 1e-38
    g = CASES["gamma-end"]()
    y_top = g.gbar(g.domain()[0])
    with pytest.raises(ValueError, match="outside the range"):
        g.gbar_inverse(y_top + 1e-6)
    with pytest.raises(ValueError, match="outside the range"):
        g.gbar_inverse(-1.0 - 1e-6)
