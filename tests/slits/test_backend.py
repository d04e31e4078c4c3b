"""numeric.slits.backend / numeric.slits.kernel: one formula, several backends.

The float64 (numpy arrays and Python scalars) and mpmath backends of the same kernel are each
compared with the independent 3D-vector reference (numeric.slits.reference via
numeric.tools.check_refs: the void is placed in space and its angle measured; derivatives by
mpmath.diff of it at 50 digits), at hypothesis-drawn points covering the corners of
tests/strategies.py (K = 0, tiny K, K near its maximum; x at and near both ends; kites,
rhombi, thin and nearly-Moebius slits), plus explicit corners (K = 1e-30, thin slits, x = +-1,
near c_r of a loop).
"""
import math
from fractions import Fraction

import mpmath
import numpy as np
import pytest
from hypothesis import example, given, settings

import tests.strategies as S
from numeric.input.precision import working
from numeric.slits import kernel
from numeric.slits.backend import FLOAT64, FLOAT64_SCALAR, Float64Backend, MpBackend
from numeric.slits.loop import Loop
from numeric.slits.slit import Slit
from numeric.tools.check import ref_loop, ref_slit

METHODS = ("gbar", "gbar_prime", "gbar_second")
REF_DPS = 40


def _rel(value, ref, n):
    """Error of ``value`` against the reference: absolute for gbar (|gbar| <= 1), relative for
    the derivatives."""
    with mpmath.workdps(REF_DPS + 10):
        scale = max(1, abs(ref)) if n == 0 else max(abs(ref), mpmath.mpf(10) ** -300)
        return abs(mpmath.mpf(value) - ref) / scale


# ------------------------------------------------------------------------- slit, both backends
def _float_bound(s, x, n):
    """The documented float64 accuracy (numeric.slits.slit): 1e-14 inside the domain; near
    the branch point x_lo, where gbar ~ sqrt(x - x_lo), the value error grows like
    1e-16/sqrt(delta) and the n-th derivative's relative error like 1e-16/delta
    (delta = (x - x_lo)/(1 - x_lo))."""
    lo = s.domain()[0]
    delta = (x - lo) / (1 - lo) if x < 1 else 1.0
    if delta <= 0:
        return math.inf
    return max(1e-14, 4e-16 / math.sqrt(delta) if n == 0 else 4e-16 / delta)


THIN = S.SlitParams(a=0.99999999999999, b=9.992007221626409e-15, c=9.992007221626409e-15,
                    d=0.99999999999999, K=0.0, tag="long/K-zero")


@settings(max_examples=40, deadline=None)
@example(S.SlitPoint(slit=THIN, x=1.0, tag="long/K-zero/x-compact"))   # mp: once 28 digits
@example(S.SlitPoint(slit=S.SlitParams(a=0.99, b=0.010000000000000009, c=0.010000000000000009,
                                       d=0.99, K=0.0, tag="long/K-zero"),
                     x=0.9997959391898786, tag="long/K-zero/x-near_lower"))  # x == x_lo
@example(S.SlitPoint(slit=S.SlitParams(a=0.99, b=0.010000000000000009, c=9.992007221626409e-15,
                                       d=0.99999999999999, K=9.86960440106962,
                                       tag="near_pi/K-near_max"),
                     x=0.9802139832076053, tag="near_pi/K-near_max/x-near_lower"))
@given(S.slit_points())
def test_float64_and_mp_backends_match_the_3d_reference(p):
    """float64 keeps >= 14 digits inside the domain and the documented accuracy near the branch
    point x_lo (signed infinities for derivatives exactly at x_lo); mpmath at 40 digits keeps
    >= 35 everywhere, including the compact end (numeric.slits.slit)."""
    s = Slit(*p.slit.args)
    at_end = p.x == s.domain()[0] and p.x < 1
    for n, m in enumerate(METHODS):
        ref = ref_slit(p.slit, p.x, n, REF_DPS)
        f = getattr(s, m)(p.x)
        if at_end and n > 0:
            assert f == (-math.inf if n == 1 else math.inf), (m, p, f)
        else:
            assert isinstance(f, float) and math.isfinite(f), (m, p)
            assert _rel(f, ref, n) <= _float_bound(s, p.x, n), (m, p, f, ref)
        v = getattr(s, m)(p.x, dps=REF_DPS)
        if not (at_end and n > 0):
            assert _rel(v, ref, n) <= mpmath.mpf(10) ** -35, (m, p, v, ref)


@settings(max_examples=25, deadline=None)
@given(S.slit_points(x_kinds=S.X_KINDS))
def test_vector_and_scalar_float_backends_agree(p):
    """The numpy-array backend and the Python-float backend run the same kernel: values at
    the same points agree to a few ulps (both are checked against the reference above)."""
    s = Slit(*p.slit.args)
    lo, _ = s.domain()
    xs = np.array([p.x, lo, 1.0, 0.5 * (lo + 1.0)])
    for m in METHODS + ("angles",):
        vec = getattr(s, m)(xs)
        for i, x in enumerate(xs):
            sc = getattr(s, m)(float(x))
            got = [vec[k][i] for k in range(4)] if m == "angles" else [vec[i]]
            want = list(sc) if m == "angles" else [sc]
            for g, w in zip(got, want):
                if math.isinf(w):
                    assert g == w, (m, x)
                else:
                    assert abs(g - w) <= 8 * 2.0 ** -52 * max(1.0, abs(w)), (m, x, g, w)


@settings(max_examples=25, deadline=None)
@given(S.slits(shapes=[k for k in S.SHAPE_KINDS if k != "mobius"]))
def test_far_end_gives_signed_infinities_in_both_backends(sl):
    """At x_lo (alpha or gamma = pi: q = 0, a square-root branch point of gbar, so
    d gbar/dx = -inf there) gbar' = -inf and gbar'' = +inf, for x_lo as returned by domain()
    at the same precision; unless x_lo rounds to the compact end 1.0 in float64."""
    s = Slit(*sl.args)
    if s.is_mobius:  # (a generic draw can be a parallelogram) no branch point
        return
    lo_f, _ = s.domain()
    lo_m, _ = s.domain(dps=30)
    if lo_f < 1.0:
        assert s.gbar_prime(lo_f) == -math.inf and s.gbar_second(lo_f) == math.inf
        assert s.gbar_prime(np.array([lo_f]))[0] == -math.inf
        # mpmath evaluates the float as given: at or beyond the end -inf, else finite < 0
        g1 = s.gbar_prime(lo_f, dps=30)
        assert g1 < 0 and (g1 == -mpmath.inf) == (lo_f <= lo_m)
    assert s.gbar_prime(lo_m, dps=30) == -mpmath.inf
    assert s.gbar_second(lo_m, dps=30) == mpmath.inf
    # the value there is finite: gbar(x_lo) = cos(beta) in [-1, 1]
    assert -1 <= s.gbar(lo_m, dps=30) <= 1


# sides are binary fractions, so a + b = c + d holds exactly for the reference too
@pytest.mark.parametrize("sides, K", [
    ((0.4375, 0.40625, 0.5, 0.34375), 1e-30),               # K -> 0 (tiny K)
    ((0.4375, 0.40625, 0.5, 0.34375), 0.0),                 # plane
    ((0.625, 0.3125, 0.3125 - 2 ** -24, 0.625 + 2 ** -24), 1.0),   # thin (nearly kite)
    ((0.5, 0.3125, 0.5 + 2 ** -30, 0.3125 - 2 ** -30), 1.0),       # nearly Moebius
    ((0.5, 0.3125, 0.3125, 0.5), 1.0),                      # kite: E -> 0 at x = 1
    ((0.5, 0.3125, 0.34375, 0.46875), 9.0),                 # large K: (a + b) sqrt(K) = 2.44
])
def test_explicit_corners_match_reference(sides, K):
    s = Slit(*sides, K=K)
    params = S.SlitParams(*sides, K)
    lo = float(s.domain(dps=40)[0])
    for x in (1.0, 1 - 1e-9, 0.5 * (1 + lo), lo + 1e-6 * (1 - lo)):
        for n, m in enumerate(METHODS):
            ref = ref_slit(params, x, n, REF_DPS)
            assert _rel(getattr(s, m)(x), ref, n) <= 1e-14, (m, x)
            assert _rel(getattr(s, m)(x, dps=REF_DPS), ref, n) <= mpmath.mpf(10) ** -35, (m, x)
    # the corner x = -1 lies in the domain only for alpha-end slits
    if lo == -1.0:
        assert abs(s.gbar(-1.0) - float(ref_slit(params, -1.0, 0, REF_DPS))) <= 1e-14


# ------------------------------------------------------------------------- loop, both backends
@settings(max_examples=8, deadline=None)
@given(S.loop_points())
def test_loop_backends_match_the_3d_reference(lp):
    """g(x) and g'(x) from the float64 and mpmath chains against the reference loop.  Near c_r
    the loop has a square-root branch point: the float64 error bound of numeric.slits.loop,
    1e-16/sqrt(delta) (value) and 2e-16/delta (derivative), delta = (c_r - x)/(1 + c_r)."""
    loop = Loop([Slit(*s.args) for s in lp.loop.slits])
    _, cr = loop.domain(dps=40)
    with mpmath.workdps(50):
        delta = max((cr - lp.x) / (1 + cr), mpmath.mpf(10) ** -30)
    for n in (0, 1):
        ref = ref_loop(lp.loop.slits, lp.x, n, REF_DPS if n == 0 else REF_DPS + 20)  # diff needs more
        f = loop(lp.x) if n == 0 else loop.derivative(lp.x, 1)
        v = loop(lp.x, dps=REF_DPS) if n == 0 else loop.derivative(lp.x, 1, dps=REF_DPS)
        with mpmath.workdps(50):
            bound = 1e-14 + (4e-16 / mpmath.sqrt(delta) if n == 0 else 4e-16 / delta)
            assert _rel(f, ref, n) <= bound, (n, lp, f, ref)
            assert _rel(v, ref, n) <= mpmath.mpf(10) ** -30 / delta, (n, lp, v, ref)


def test_loop_vector_chunks_equal_scalar_chain():
    """The chunked numpy chain and the scalar chain are the same kernel (spans two chunks)."""
    loop = Loop([(0.34, 0.62, 0.32, 0.64), (0.47, 0.41, 0.4, 0.48),
                 (0.56, 0.59, 0.55, 0.6), (0.42, 0.3, 0.35, 0.37)], K=1)
    _, cr = loop.domain()
    xs = np.linspace(-1, cr, 20000)
    vec = loop(xs)
    for i in (0, 1, 8191, 8192, 8193, 15000, 19999):
        assert abs(vec[i] - loop(float(xs[i]))) <= 4 * 2.0 ** -52, i


# ------------------------------------------------------------------------- the backends alone
def test_float_split_is_an_exact_double_double():
    """split(x, offset): hi + lo = x - offset to ~106 bits even when x - offset is tiny
    (checked with exact Fractions)."""
    with working(40) as ctx:
        for x, off in ((ctx.mpf(2) / 3, 0), (1 + ctx.mpf(10) ** -20, 1), (ctx.mpf(2) ** -60, 1),
                       (ctx.pi, 3)):
            hi, lo = FLOAT64.split(x, off)
            sign, man, exp, _bc = x._mpf_
            exact = Fraction((-1) ** sign * int(man)) * Fraction(2) ** int(exp) - off
            err = abs(Fraction(hi) + Fraction(lo) - exact)
            assert err <= abs(exact) * Fraction(2) ** -100, (x, off)
            mhi, mlo = MpBackend(ctx).split(x, off)
            assert mlo == 0 and mhi == x - off


@pytest.mark.parametrize("bk", [FLOAT64, FLOAT64_SCALAR])
def test_float_backend_branch_helpers(bk):
    vals = (-2.0, 0.0, 3.0)
    arr = np.array(vals)
    for v in vals:
        if bk.scalar:
            assert bk.max0(v) == max(v, 0.0)
            assert bk.minimum(v, 1.0) == min(v, 1.0)
            assert bk.where(v > 0, "pos", "neg") == ("pos" if v > 0 else "neg")
    if not bk.scalar:
        assert list(bk.max0(arr)) == [0.0, 0.0, 3.0]
        assert list(bk.minimum(arr, 1.0)) == [-2.0, 0.0, 1.0]
        assert list(bk.where(arr > 0, 1.0, -1.0)) == [-1.0, -1.0, 1.0]
    assert bk.dd_add(1.0, 2.0 ** -60, 2.0) == 3.0 and bk.dd_sub(1.0, 0.0, 0.25) == 0.75


def test_mp_backend_matches_its_context():
    with working(50) as ctx:
        bk = MpBackend(ctx)
        x = ctx.mpf(2) / 7
        assert bk.sqrt(x) == ctx.sqrt(x) and bk.precision == ctx.prec
        assert bk.max0(-x) == 0 and bk.max0(x) == x
        assert bk.minimum(x, -x) == -x and bk.maximum(x, -x) == x
        assert bk.where(x > 0, 1, 2) == 1 and bk.logical_or(False, True)


def test_kernel_runs_unchanged_on_each_backend():
    """kernel.w with float64 coefficients (both float backends) and with mpmath coefficients
    agrees with reference gbar + 1 (the formula exists only in the kernel)."""
    s = Slit(0.5, 0.375, 0.4375, 0.4375, K=1)
    x = 0.3
    with mpmath.workdps(50):
        ref = ref_slit(S.SlitParams(0.5, 0.375, 0.4375, 0.4375, 1.0), x, 0, REF_DPS) + 1
    cf = s.coefficients()
    for bk in (FLOAT64_SCALAR, FLOAT64):
        xx = x if bk.scalar else np.array([x])
        u, v, dU = kernel.slit_inputs(bk, cf, xx)
        val = kernel.w(bk, cf, u, v, dU)
        assert abs(float(np.ravel(val)[0]) - ref) <= 1e-15
    with working(40) as ctx:
        bk, cm = MpBackend(ctx), s.coefficients(ctx=ctx)
        u, v, dU = kernel.slit_inputs(bk, cm, ctx.mpf(x))
        assert abs(kernel.w(bk, cm, u, v, dU) - ref) < mpmath.mpf(10) ** -38


def test_backend_interface_is_complete():
    names = ("sqrt", "sin", "cos", "atan2", "isfinite", "isnan", "where", "max0", "minimum", "maximum",
             "any", "logical_or", "split", "dd_add", "dd_sub", "errstate", "convert", "mpf",
             "zero", "one", "two", "half", "inf", "pi", "eps", "precision")
    with working(20) as ctx:
        for bk in (Float64Backend(), Float64Backend(scalar=True), MpBackend(ctx)):
            for n in names:
                assert hasattr(bk, n), (bk.name, n)
            assert float(bk.convert(0.5)) == 0.5 and float(bk.mpf(2)) == 2.0
