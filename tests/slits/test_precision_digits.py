"""Float64 and mpmath results of the numeric layer against the independent reference.

The reference is :mod:`numeric.slits.reference` (the void built from 3D vectors, its angle
measured) at 60 digits, with derivatives by ``mpmath.diff`` (``numeric.check.ref_slit`` /
``ref_loop``, which add the guard digits the degenerate corners need).  Nothing here
compares a closed form with itself.

Accuracy model asserted (float64), from the docstrings of numeric/slit.py and
numeric/loop.py:

* gbar (|cos beta| <= 1, absolute): 1e-12, growing like eps/sqrt(gap) at the branch point
  where alpha or gamma reaches pi (gap = relative distance of x to that end), plus the
  conditioning eps/(pi - (a+b) sqrt K) of P = cos^2((a+b) sqrt(K)/2) near the K bound;
* gbar', gbar'' (relative; gbar'' relative to |gbar''| + |gbar'|/width, because near
  parallelograms gbar'' ~ 0 is a difference of O(|gbar'|) terms): 1e-12 + C eps/gap;
* loop g (absolute): 1e-12 + C eps/sqrt(c_r - x) (numeric/loop.py: "error grows like
  1e-16/sqrt(c_r - x)").
"""
import math

import mpmath
import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

import tests.strategies as S
from numeric.tools.check import ref_loop, ref_slit
from numeric.slits.loop import Loop
from numeric.slits.mobius import mobius_loop
from numeric.slits.slit import Slit

EPS = 2.0 ** -52
C = 100 * EPS  # constant of the branch-point growth terms
REF_DPS = 60


def _slit(p):
    return Slit(*p.sides, K=p.K)


def _rel_gap(p):
    lo, hi = S.x_range(p.slit)
    width = hi - lo
    return float((mpmath.mpf(p.x) - lo) / width) if width > 0 else 1.0, float(width)


def _bound_gap(slit):
    """pi - (a + b) sqrt(K) (inf at K = 0): P = cos^2((a+b) sqrt(K)/2) ~ gap^2/4."""
    if slit.K == 0:
        return math.inf
    with mpmath.workdps(30):
        return float(mpmath.pi - (mpmath.mpf(slit.a) + slit.b) * mpmath.sqrt(slit.K))


def _bound_term(p):
    """Conditioning of P = cos^2((a+b) sqrt(K)/2) ~ (pi - (a+b) sqrt K)^2/4 w.r.t. the
    rounding of the scaled perimeter: eps/(pi - (a+b) sqrt K)."""
    return 10 * EPS / _bound_gap(p.slit)


def _err(v, r):
    with mpmath.workdps(REF_DPS):
        return float(abs(mpmath.mpf(v) - r))


# ---------------------------------------------------------------------------- one slit
@settings(max_examples=60, deadline=None)
@given(S.slit_points())
def test_float64_gbar_matches_reference(p):
    gap, _ = _rel_gap(p)
    r = ref_slit(p.slit, p.x, 0, REF_DPS)
    v = _slit(p.slit).gbar(p.x)
    assert isinstance(v, float)
    tol = 1e-12 + C / math.sqrt(max(gap, 1e-300)) + _bound_term(p)
    assert _err(v, r) <= tol, (p, v, r)


@settings(max_examples=40, deadline=None)
@given(S.slit_points(), st.sampled_from([1, 2]))
def test_float64_gbar_derivatives_match_reference(p, n):
    gap, width = _rel_gap(p)
    s = _slit(p.slit)
    r = ref_slit(p.slit, p.x, n, REF_DPS)
    v = s.gbar_prime(p.x) if n == 1 else s.gbar_second(p.x)
    if n == 1:
        scale = abs(r)
    else:
        scale = abs(r) + abs(ref_slit(p.slit, p.x, 1, 30)) / width
    tol = 1e-12 + C / max(gap, 1e-300) + _bound_term(p)
    assert _err(v, r) <= tol * float(scale), (p, v, r)


@settings(max_examples=25, deadline=None)
@given(S.slit_points(x_kinds=("interior", "near_compact", "near_lower")))
def test_float64_angles_match_measured_angles(p):
    if p.x == 1:
        return  # the measured void is degenerate; compact angles: test_compact_state_is_exact
    gap, _ = _rel_gap(p)
    with mpmath.workdps(REF_DPS + 20):
        alpha = mpmath.acos(p.x)
    ref = S_reference_angles(p, alpha)
    got = _slit(p.slit).angles(p.x)
    tol = 1e-12 + C / math.sqrt(max(gap, 1e-300)) + _bound_term(p)
    for g, r, name in zip(got, ref, "abgd"):
        assert _err(g, r) <= tol * max(1.0, float(abs(r))), (name, p, g, r)


def test_float64_compact_slope_of_extreme_kite():
    """Found by hypothesis (profile explore; was 3.4e-12 relative, fixed in numeric/slit.py).
    The limit is
    gbar'(1) = -(d/b) (a+b)^2/(sqrt(ac) + sqrt(bd))^2 = -(a+b)^2/(4 b^2) for a kite, K = 0
    (numeric/slit.py docstring); compared here with the one-sided mpmath.diff of the
    3D-vector reference."""
    a, b = 0.99999999999, 1.000000082740371e-11
    sl = S.SlitParams(a, b, b, a, 0.0)
    r = ref_slit(sl, 1.0, 1, REF_DPS)
    v = Slit(a, b, b, a, K=0).gbar_prime(1.0)
    assert _err(v, r) <= 1e-12 * float(abs(r))


def S_reference_angles(p, alpha):
    from numeric.slits.reference import reference_angles
    return reference_angles(*p.slit.args, alpha, REF_DPS)


@settings(max_examples=15, deadline=None)
@given(S.slit_points())
def test_mpmath_gbar_has_the_requested_digits(p):
    dps = 40
    s = _slit(p.slit)
    for n, m in ((0, "gbar"), (1, "gbar_prime"), (2, "gbar_second")):
        r = ref_slit(p.slit, p.x, n, dps + 15)
        v = getattr(s, m)(p.x, dps=dps)
        with mpmath.workdps(dps + 15):
            scale = max(abs(r), 1) if n == 0 else abs(r)
            assert abs(v - r) <= mpmath.mpf(10) ** (2 - dps) * scale, (m, p)


@settings(max_examples=20, deadline=None)
@given(S.slit_points(x_kinds=("interior", "near_compact", "compact")))
def test_gbar_inverse_inverts_the_reference(p):
    """x = gbar^{-1}(y) for y = cos(beta) measured on the reference void at x (60 digits)."""
    y = ref_slit(p.slit, p.x, 0, REF_DPS)
    s = _slit(p.slit)
    x = s.gbar_inverse(y, dps=40)
    slope = ref_slit(p.slit, p.x, 1, 30)
    with mpmath.workdps(40):
        # error in x times |gbar'| is the error in y: relative to |y| + 1
        assert abs(x - p.x) * min(abs(slope), 1) <= mpmath.mpf(10) ** -35, p


def test_vectorised_equals_scalar_float64():
    pts = S.random_slit_points(10, seed=3, x_kinds=("interior", "near_compact"))
    for p in pts:
        s = _slit(p.slit)
        lo, _ = s.domain()
        xs = np.linspace(max(lo, -1.0), 1.0, 7)
        vec = s.gbar(xs)
        assert vec.shape == xs.shape
        for x, v in zip(xs, vec):
            assert v == s.gbar(float(x))


def test_mobius_near_bound_opened_to_pi():
    """Moebius slit, (a+b) sqrt(K) = pi (1 - 1e-5), at x = cos(alpha) = -1 + 1e-9.

    The value is well defined by the exact binary inputs; float64 error must stay at the
    conditioning eps/(pi - (a+b) sqrt(K)) of the scaled perimeter, not eps/P.
    """
    a, b = 0.5, 0.5
    K = (math.pi * (1 - 1e-5)) ** 2
    sl = S.SlitParams(a, b, a, b, K)
    x = -1 + 1e-9
    r = ref_slit(sl, x, 0, REF_DPS)
    v = Slit(a, b, a, b, K=K).gbar(x)
    assert _err(v, r) <= 1e-12 + 1e-15 / _bound_gap(sl)


# ---------------------------------------------------------------------------- loops
def _loop(lc):
    return Loop([Slit(*s.sides, K=s.K) for s in lc.slits])


@settings(max_examples=25, deadline=None)
@given(S.loop_points())
def test_float64_loop_matches_reference(lp):
    loop = _loop(lp.loop)
    cr = float(S.loop_cr(lp.loop.slits))
    v = loop(lp.x)
    r = ref_loop(lp.loop.slits, lp.x, 0, REF_DPS)
    dist = max(cr - lp.x, 1e-300)
    assert _err(v, r) <= 1e-12 + C / math.sqrt(dist / max(cr + 1, 1e-300)), (lp, v, r)


@settings(max_examples=20, deadline=None)
@given(S.loop_points(x_kinds=("interior", "compact", "near_compact")), st.sampled_from([1, 2]))
def test_float64_loop_derivatives_match_reference(lp, n):
    loop = _loop(lp.loop)
    cr = float(S.loop_cr(lp.loop.slits))
    width = cr + 1
    gap = max((cr - lp.x) / width, 1e-300)
    v = loop.derivative(lp.x, n)
    r = ref_loop(lp.loop.slits, lp.x, n, REF_DPS)
    scale = abs(r) if n == 1 else abs(r) + abs(ref_loop(lp.loop.slits, lp.x, 1, 30)) / width
    assert _err(v, r) <= (1e-12 + C / gap) * float(scale), (lp, n, v, r)


def test_loop_domain_matches_independent_bisection():
    for lc in S.random_loops(6, seed=2):
        lo, cr = _loop(lc).domain(dps=30)
        ref = S.loop_cr(lc.slits, dps=30)
        with mpmath.workdps(30):
            assert lo == -1
            assert abs(cr - ref) <= mpmath.mpf(10) ** -25, lc


@settings(max_examples=20, deadline=None)
@given(S.loop_points(mobius=True))
def test_float64_mobius_loop_matches_reference(lp):
    pairs = [(s.a, s.b) for s in lp.loop.slits]
    v = mobius_loop(pairs, lp.loop.K, lp.x)
    r = ref_loop(lp.loop.slits, lp.x, 0, REF_DPS)
    bound = min(_bound_gap(s) for s in lp.loop.slits)
    assert _err(v, r) <= 1e-12 + 1e-15 / bound, (lp, v, r)


@settings(max_examples=10, deadline=None)
@given(S.loop_points(mobius=True))
def test_mpmath_mobius_loop_has_the_requested_digits(lp):
    pairs = [(s.a, s.b) for s in lp.loop.slits]
    v = mobius_loop(pairs, lp.loop.K, lp.x, dps=50)
    r = ref_loop(lp.loop.slits, lp.x, 0, 65)
    with mpmath.workdps(65):
        assert abs(v - r) <= mpmath.mpf(10) ** -48
