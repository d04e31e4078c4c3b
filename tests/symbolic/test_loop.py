"""sqk_symbolic.loop (exact closed forms) against the 3D-vector reference and mpmath.diff.

The reference (numeric/reference.py) places the void on the sphere and measures its angles;
derivatives are high-precision finite differences of that reference (mpmath.diff), never
the closed forms themselves.
"""
import doctest

import mpmath
import pytest
import sympy as sp
from hypothesis import given, settings

import sqk_symbolic.loop as L
from numeric.slits.reference import reference_angles, reference_gbar
from tests.strategies import loop_points, slit_points, x_range

KINDS = ("zero", "tiny", "small", "moderate", "near_max")
R = sp.Rational


def exact(p):
    """Exact SymPy input from the strategy's binary floats (a + b = c + d holds exactly)."""
    return [R(v) for v in p.slit.args], R(p.x)


def mp(v, dps):
    return mpmath.mpf(sp.N(v, dps + 10).__str__()) if not isinstance(v, mpmath.mpf) else v


def close(u, v, tol):
    return abs(u - v) <= tol * (1 + abs(v))


def ref_gbar_alpha(args, x, dps):
    """cos(beta) of the reference, fed with alpha = acos(x) computed at extra precision
    (near x = +-1 the reference should get alpha, not x)."""
    with mpmath.workdps(dps + 30):
        alpha = mpmath.acos(mpmath.mpf(x.p) / x.q)
    ang = reference_angles(*args, alpha, dps + 10)
    with mpmath.workdps(dps + 10):
        return mpmath.cos(ang[1])


@settings(max_examples=25, deadline=None)
@given(slit_points(kinds=KINDS))
def test_gbar_matches_reference(p):
    args, x = exact(p)
    val = L.gbar(*args, x)
    if x == 1:
        assert val == -1                          # compact state, exact
        return
    with mpmath.workdps(45):
        ref = ref_gbar_alpha(args, x, 45)
        got = mpmath.mpf(str(sp.N(val, 50)))
        assert close(got, ref, mpmath.mpf(10) ** -38), (p, got, ref)


def _interior(p, margin=1e-6):
    lo, hi = x_range(p.slit)
    return float(lo) + margin < p.x < float(hi) - margin


@settings(max_examples=12, deadline=None)
@given(slit_points(kinds=KINDS, x_kinds=("interior",)))
def test_gbar_prime_matches_diff(p):
    if not _interior(p):
        return
    args, x = exact(p)
    with mpmath.workdps(40):
        f = lambda y: reference_gbar(*args, y, dps=130)
        fd = mpmath.diff(f, mpmath.mpf(x.p) / x.q)
        got = mpmath.mpf(str(sp.N(L.gbar_prime(*args, x), 45)))
        assert close(got, fd, mpmath.mpf(10) ** -25), (p, got, fd)
        assert got < 0                            # gbar' < 0 (eq:supp-sp-dg, all sines > 0)


@settings(max_examples=6, deadline=None)
@given(slit_points(kinds=KINDS, x_kinds=("interior",)))
def test_gbar_second_matches_diff_and_is_positive(p):
    if not _interior(p, 1e-4):
        return
    args, x = exact(p)
    with mpmath.workdps(30):
        f = lambda y: reference_gbar(*args, y, dps=150)
        fd2 = mpmath.diff(f, mpmath.mpf(x.p) / x.q, 2)
        got = mpmath.mpf(str(sp.N(L.gbar_second(*args, x), 40)))
        assert close(got, fd2, mpmath.mpf(10) ** -18), (p, got, fd2)
        # SM Sec. III claims g_i'' = gbar''(-x) > 0 (K > 0); numeric evidence at this point.
        # In the plane a parallelogram (a = c, b = d) has gbar(x) = -x, so only >= 0 there.
        if p.slit.K > 0:
            assert got > 0
        else:
            assert got > -mpmath.mpf(10) ** -18


@pytest.mark.parametrize("sides", [
    (R(1, 2), R(3, 2), R(6, 5), R(4, 5)),          # generic
    (R(7, 10), R(1, 5), R(7, 10), R(1, 5)),         # Moebius a = c, b = d
    (1, 1, 1, 1),                                  # rhombus: a = d (kite branch)
    (R(3, 10), R(9, 10), R(9, 10), R(3, 10)),       # kite a = d, b = c
])
@pytest.mark.parametrize("K", [1, R(1, 10**6)])
def test_compact_state_derivatives(sides, K):
    """At x = 1 the closed forms are 0/0; the library's exact limits vs one-sided mpmath.diff."""
    assert L.gbar(*sides, K, 1) == -1
    d1 = L.gbar_prime(*sides, K, 1)
    d2 = L.gbar_second(*sides, K, 1)
    with mpmath.workdps(60):
        # one-sided differences from the left of x = 1, evaluated via alpha (stable near 0)
        def f(y):
            if y >= 1:
                return mpmath.mpf(-1)
            return ref_gbar_alpha(list(sides) + [K], sp.Rational(str(mpmath.nstr(y, 200))), 120)
        h = mpmath.mpf(10) ** -12
        # Taylor fit through 1, 1-h, 1-2h, 1-3h: enough for 20 digits of g'(1), g''(1)
        ys = [f(1 - k * h) for k in range(4)]
        fd1 = (11 * ys[0] - 18 * ys[1] + 9 * ys[2] - 2 * ys[3]) / (6 * h)
        fd2 = (2 * ys[0] - 5 * ys[1] + 4 * ys[2] - ys[3]) / h**2
        assert close(mpmath.mpf(str(sp.N(d1, 30))), fd1, mpmath.mpf(10) ** -20)
        assert close(mpmath.mpf(str(sp.N(d2, 30))), fd2, mpmath.mpf(10) ** -15)


@settings(max_examples=8, deadline=None)
@given(loop_points(kinds=KINDS))
def test_loop_function_matches_reference_composition(lp):
    slits = [[R(v) for v in s.sides] for s in lp.loop.slits]
    K, x = R(lp.loop.K), R(lp.x)
    val = L.loop_function(slits, K, x)
    if x == -1:
        assert val == -1                          # undeployed state is always a root
        return
    with mpmath.workdps(45):
        y = mpmath.mpf(x.p) / x.q
        for s in reversed(slits):
            y = reference_gbar(*s, K, max(-y, mpmath.mpf(-1)), dps=60)
        got = mpmath.mpf(str(sp.N(val, 50)))
        assert close(got, y, mpmath.mpf(10) ** -35), (lp, got, y)


def test_loop_exact_digits():
    """Exact input: evalf(n) gives any number of digits (consistent at 60 and 150)."""
    s = [(1, 2, 2, 1), (R(1, 2), R(3, 2), R(6, 5), R(4, 5)), (1, 1, 1, 1), (sp.pi / 7, 1, 1, sp.pi / 7)]
    v = L.loop_function(s, R(1, 3), R(-1, 2))
    v60, v150 = v.evalf(60), v.evalf(150)
    assert abs(v60 - v150) < sp.Float(10) ** -58
    with mpmath.workdps(70):
        y = mpmath.mpf(-1) / 2
        for sl in reversed(s):
            y = reference_gbar(*sl, R(1, 3), -y, dps=80)
        assert abs(mpmath.mpf(str(v60)) - y) < mpmath.mpf(10) ** -55
    assert L.loop_function(s, R(1, 3), -1) == -1


def test_symbolic_arguments():
    a, x = sp.symbols("a x", positive=True)
    e = L.gbar(a, 1, 1, a, 1, x)
    assert e.free_symbols == {a, x}
    val = e.subs({a: R(1, 2), x: R(1, 3)}).evalf(30)
    with mpmath.workdps(30):
        assert close(mpmath.mpf(str(val)), reference_gbar(R(1, 2), 1, 1, R(1, 2), 1, R(1, 3), dps=30),
                     mpmath.mpf(10) ** -25)


@pytest.mark.parametrize("call, match", [
    (lambda: L.gbar(1, 2, 2, R(11, 10), 1, 0), "a \\+ b = c \\+ d"),
    (lambda: L.gbar(1, 2, 2, 1, -1, 0), "K must be >= 0"),
    (lambda: L.gbar(1, 2, 2, 1, R(-1, 10**60), 0), "K must be >= 0|too close to 0"),
    (lambda: L.gbar(1, 2, 2, 1, 4, 0), "pi/sqrt\\(K\\)"),
    (lambda: L.gbar(-1, 2, 2, -1, 1, 0), "must be > 0"),
    (lambda: L.gbar(1, 2, 2, 1, R(1, 4), R(11, 10)), "\\[-1, 1\\]"),
    (lambda: L.gbar(1, 2, 2, 1, R(1, 4), -1 - R(1, 10**50)), "\\[-1, 1\\]"),
    (lambda: L.gbar(R(3, 2), R(1, 2), R(1, 2), R(3, 2), 1, -1), "no convex void"),
    # symbolic sides: whether x = -1 is the divergent end cannot be decided
    (lambda: L.gbar_prime(sp.Symbol("a", positive=True), 2, 2, sp.Symbol("a", positive=True),
                          R(1, 4), -1), "unbounded"),
    (lambda: L.gbar(2, 2, 2, 2, 1, R(1, 3)), "a \\+ b must be < pi/sqrt\\(K\\)"),
    (lambda: L.gbar(2, 1, 1, 2, 0, R(1, 4)), "outside the feasible domain \\[1/2, 1\\]"),
    (lambda: L.loop_function([(1, 2, 2, 1)] * 3 + [(1, 2)], R(1, 4), 0), "tuple"),
    (lambda: L.loop_function([], R(1, 4), 0), "at least one"),
    (lambda: L.gbar(1, 2, 2, 1, 1, float("nan")), "finite"),
    (lambda: L.gbar_prime(1, 2, 2, 1, float("nan"), 0), "finite"),
    (lambda: L.gbar_second(1, 2, 2, sp.oo, 1, 0), "finite"),
])
def test_value_errors(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def test_float_input_tolerance():
    assert abs(float(L.gbar(0.1, 0.2, 0.15, 0.15, 1.0, 0.3)) - float(
        reference_gbar(0.1, 0.2, 0.15, 0.15, 1.0, 0.3, dps=30))) < 1e-12


def test_doctests():
    import sqk_symbolic.algebra as A
    for mod in (L, A):
        res = doctest.testmod(mod)
        assert res.failed == 0 and res.attempted > 0


@pytest.mark.slow
@settings(max_examples=200, deadline=None)
@given(slit_points(kinds=KINDS))
def test_gbar_matches_reference_sweep(p):
    test_gbar_matches_reference.hypothesis.inner_test(p)


@pytest.mark.slow
@settings(max_examples=80, deadline=None)
@given(slit_points(kinds=KINDS, x_kinds=("interior", "near_compact", "near_lower")))
def test_gbar_prime_sweep(p):
    test_gbar_prime_matches_diff.hypothesis.inner_test(p)


@pytest.mark.slow
@settings(max_examples=60, deadline=None)
@given(loop_points(kinds=KINDS))
def test_loop_sweep(lp):
    test_loop_function_matches_reference_composition.hypothesis.inner_test(lp)


@pytest.mark.slow
@settings(max_examples=40, deadline=None)
@given(slit_points(kinds=KINDS, x_kinds=("interior",)))
def test_gbar_second_sweep(p):
    test_gbar_second_matches_diff_and_is_positive.hypothesis.inner_test(p)


def test_gbarvalue_doit_is_the_explicit_form():
    s = [(1, 2, 2, 1), (R(1, 2), R(3, 2), R(6, 5), R(4, 5))]
    v = L.loop_function(s, R(1, 3), R(1, 5))
    assert isinstance(v, L.GbarValue)
    explicit = v.doit()
    assert not explicit.has(L.GbarValue)
    assert abs(explicit.evalf(40) - v.evalf(40)) < sp.Float(10) ** -38


@pytest.mark.parametrize("sides", [(R(1, 2), R(3, 2), R(6, 5), R(4, 5)), (1, 1, 1, 1), (R(3, 10), R(9, 10), R(9, 10), R(3, 10))])
@pytest.mark.parametrize("x", [R(-1, 3), R(1, 2), R(99, 100), 1])
def test_planar_limit_is_continuous(sides, x):
    """K = 0 (plane forms) against K = 1e-30 (spherical forms): continuous to ~1e-30."""
    for fn in (L.gbar, L.gbar_prime, L.gbar_second):
        flat = fn(*sides, 0, x).evalf(40)
        curved = fn(*sides, R(1, 10**30), x).evalf(60)
        assert abs(flat - curved) < sp.Float(10) ** -25 * (1 + abs(flat)), (fn.__name__, flat, curved)


def test_planar_mp_evaluation_matches_reference():
    """The cancellation-free K = 0 evaluation of GbarValue (used inside loops) vs reference."""
    s = [(R(1, 2), R(3, 2), R(6, 5), R(4, 5)), (R(3, 10), R(9, 10), R(9, 10), R(3, 10))] * 2
    v = L.loop_function(s, 0, R(-9, 10))
    with mpmath.workdps(50):
        y = mpmath.mpf(-9) / 10
        for sl in reversed(s):
            y = reference_gbar(*sl, 0, -y, dps=60)
        assert abs(mpmath.mpf(str(v.evalf(50))) - y) < mpmath.mpf(10) ** -40


@pytest.mark.parametrize("k", [8, 14, 25, 60])
def test_tiny_scaled_lengths_evaluate_reliably(k):
    """All scaled lengths ~ 10^-k (K l^2 -> 0): SymPy's evalf of the explicit radicals
    cancels catastrophically there (at 10^-14 already wrong at evalf(5)), so the library
    returns adaptive unevaluated values.  They must agree with the independent plane forms
    (K = 0) to the O(K l^2) = 10^-2k difference at every requested precision, and doit()
    must give the explicit form."""
    e = R(1, 10**k)
    sides = (e, 2 * e, 2 * e, e)
    for fn in (L.gbar, L.gbar_prime, L.gbar_second):
        v = fn(*sides, 1, R(1, 3))
        plane = fn(1, 2, 2, 1, 0, R(1, 3)).evalf(40)
        for n in (5, 15, 30):
            tol = sp.Float(10) ** (-n + 1) + sp.Float(10) ** (-2 * k + 2)
            assert abs(v.evalf(n) - plane) < tol * abs(plane), (fn.__name__, n, v.evalf(n), plane)
        assert abs(float(v) - float(plane)) < 1e-14
    assert isinstance(L.gbar_prime(*sides, 1, R(1, 3)).doit(), sp.Expr)
    # same scaled lengths through a tiny K instead of tiny sides
    v = L.gbar(1, 2, 2, 1, e**2, R(1, 3))
    assert abs(v.evalf(20) - L.gbar(1, 2, 2, 1, 0, R(1, 3)).evalf(30)) < (
        sp.Float(10) ** -18 + sp.Float(10) ** (-2 * k + 1))
