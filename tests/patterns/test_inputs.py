"""Bad input to the pattern layer: every argument of Tessellation.square, deploy, design,
compatible_states and loop, drawn by hypothesis from wrong types, NaN, +-inf, huge and
negative numbers, empty values and text with code in it.  Each call must raise a ValueError
(or a documented subclass) or return a valid result (finite, real), must not take more than
10 s (a bound on hangs, not a benchmark) and must not create a file.

Text goes through the package's safe grammar, so "pi/3" is the same number as math.pi/3; the
equality of the resulting patterns is checked against the float input."""
import math
import os
import time
from fractions import Fraction

import mpmath
import numpy as np
import pytest
import sympy
from hypothesis import example, given, settings
from hypothesis import strategies as st

from numeric import Tessellation
from numeric.patterns.design import design
from numeric.patterns.kinematics import Configuration, deploy
from numeric.patterns.inputs import MAX_PANELS, MAX_SIZE

HANG_BOUND = 10.0  # seconds; a hang detector only
CODE = ["__import__('os').system('touch X')", "open('X', 'w')", "exec('1')", "lambda: 0",
        "().__class__", "eval('1')", "x", "1; 2", "[1]", "{}", "1 if 1 else 0", "os.system",
        "(1+10**-20)**(10**20)", "10**10**10", "exp(exp(exp(10)))"]

bad_numbers = st.one_of(
    st.none(), st.booleans(), st.just(""), st.just("   "), st.sampled_from(CODE),
    st.text(max_size=12),
    st.sampled_from([math.nan, math.inf, -math.inf, np.nan, np.float64("inf"), 1e308, -1e308,
                     10 ** 9, -10 ** 9, 10 ** 400, -1, -0.5, 0, 2.5, 1e-320, "1e309", "nan",
                     "inf", "-inf", "1/0", "sqrt(-1)", "pi/3", "0.5", "-1/2", "2", "3",
                     1j, complex(1, 0), mpmath.mpf("inf"), mpmath.mpf("nan"), mpmath.mpc(1, 1),
                     sympy.oo, sympy.nan, sympy.I, sympy.Symbol("x"), sympy.pi,
                     Fraction(1, 3), np.int64(3), np.float32(0.25), np.array(0.5),
                     [], [1.0], [[0.4]], (0.4, 0.4), {}, {"a": 1}, object(), b"0.5",
                     np.array([np.nan]), "__import__('os').system('touch X')"]),
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(min_value=-10 ** 30, max_value=10 ** 30),
    st.lists(st.floats(allow_nan=True), max_size=5),
)


def _finite(x):
    if isinstance(x, complex) or hasattr(x, "_mpc_"):
        return False
    v = float(x)
    return math.isfinite(v)


def _check_tess(t):
    assert np.all(np.isfinite(t.G)) and _finite(t.residual) and float(t.residual) >= 0
    assert np.all(np.isfinite(t.corners()))


def _check_config(c):
    assert isinstance(c, Configuration)
    assert np.all(np.isfinite(c.corners))
    assert all(_finite(r) for r in c.residuals) and _finite(c.cos_omega)


def _run(fn, *args, **kw):
    """Call ``fn``; return its result, or None for a ValueError.  Anything else fails, as
    does a call over :data:`HANG_BOUND` seconds or a file created in the working directory."""
    before = set(os.listdir("."))
    t0 = time.perf_counter()
    try:
        out = fn(*args, **kw)
    except ValueError as exc:
        assert str(exc), "a ValueError must say what is wrong"
        out = None
    finally:
        elapsed = time.perf_counter() - t0
        assert set(os.listdir(".")) == before, "a file was created"
        assert not os.path.exists("X")
    assert elapsed < HANG_BOUND, f"{fn.__name__} took {elapsed:.1f} s"
    return out


@pytest.fixture(autouse=True)
def _empty_cwd(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)


@pytest.fixture(scope="module")
def tess():
    return Tessellation.square(3, 3, math.pi / 3, 1, kb=0.4, kd=0.37)


SQUARE_ARGS = ["M", "N", "side", "K", "kb", "kd", "boundary", "dps", "progress"]


@settings(max_examples=150, deadline=None)
@given(st.sampled_from(SQUARE_ARGS), bad_numbers)
@example("M", None).via("discovered")
@example("M", math.inf).via("discovered")
@example("M", 10 ** 9).via("discovered")
@example("K", "1e309").via("discovered")
@example("kb", [[0.4, 0.4], [0.4]]).via("discovered")
@example("kb", [[0.4, 1.2], [0.4, 0.4]]).via("discovered")
@example("dps", np.int64(20)).via("discovered")
def test_square_bad_argument(name, value):
    kw = dict(M=3, N=3, side=1.0, K=1, kb=0.4, kd=None, boundary=None, dps=None,
              progress=False)
    if name == "boundary":
        value = {"B": value} if not isinstance(value, dict) else value
    kw[name] = value
    t = _run(Tessellation.square, **kw)
    if t is not None:
        _check_tess(t)


@settings(max_examples=60, deadline=None)
@given(st.sampled_from(["cos_omega", "dps"]), bad_numbers)
@example("cos_omega", "0.5").via("discovered")
@example("cos_omega", "__import__('os').system('touch X')").via("discovered")
def test_deploy_bad_argument(tess, name, value):
    kw = dict(cos_omega=-0.5, dps=None)
    kw[name] = value
    c = _run(deploy, tess, kw["cos_omega"], dps=kw["dps"])
    if c is not None:
        _check_config(c)


DESIGN_ARGS = ["cos_omega_star", "kbar", "maxiter", "ftol", "bounds", "fd_step",
               "constraint_tol", "method", "step_tol", "progress"]


@settings(max_examples=60, deadline=None)
@given(st.sampled_from(DESIGN_ARGS), bad_numbers)
@example("cos_omega_star", 1.0).via("discovered")
@example("cos_omega_star", "0.5").via("discovered")
def test_design_bad_argument(tess, name, value):
    kw = dict(cos_omega_star=0.5)
    kw[name] = value
    star = kw.pop("cos_omega_star")
    res = _run(design, tess, star, **kw)
    if res is not None:
        _check_tess(res.tess)
        assert _finite(res.constraint_residual) and _finite(res.objective)
        assert np.all(np.isfinite(res.kb)) and np.all(np.isfinite(res.kd))


@settings(max_examples=40, deadline=None)
@given(st.sampled_from(["dps", "n_grid", "tol"]), bad_numbers)
def test_compatible_states_bad_argument(tess, name, value):
    kw = {name: value}
    out = _run(tess.compatible_states, **kw)
    if out is not None:
        assert 1 <= len(out) <= 2 and all(_finite(x) and -1 <= float(x) <= 1 for x in out)


@settings(max_examples=30, deadline=None)
@given(bad_numbers)
def test_loop_bad_dps(tess, value):
    lp = _run(tess.loop, dps=value)
    if lp is not None:
        assert _finite(lp(-0.5))


def test_sizes_are_bounded_before_anything_is_allocated():
    for M, N in ((MAX_SIZE + 1, 3), (10 ** 9, 3), (3, 10 ** 18), (600, 600)):
        t0 = time.perf_counter()
        with pytest.raises(ValueError, match="at most|from 2 to"):
            Tessellation.square(M, N, 1.0, 1)
        assert time.perf_counter() - t0 < HANG_BOUND
    assert MAX_SIZE * 250 <= MAX_PANELS


def test_text_is_the_same_number():
    # "pi/3" through the grammar is math.pi/3 (correctly rounded by both routes)
    a = Tessellation.square(3, 4, "pi/3", "1", kb="2/5", kd=[["0.37", "3/8", "0.4"],
                                                            ["0.41", "pi/8", "0.36"]])
    b = Tessellation.square(3, 4, math.pi / 3, 1.0, kb=0.4, kd=[[0.37, 3 / 8, 0.4],
                                                               [0.41, math.pi / 8, 0.36]])
    assert np.max(np.abs(a.G - b.G)) <= 1e-15
    assert a.side == pytest.approx(math.pi / 3, abs=1e-15)
    c1, c2 = a.deploy("-1/2"), b.deploy(-0.5)
    assert np.max(np.abs(c1.corners - c2.corners)) <= 1e-15
    assert c1.cos_omega == -0.5
    # numpy scalars and Fractions are numbers as well
    d = Tessellation.square(np.int64(3), np.int32(4), np.float64(math.pi / 3), Fraction(1),
                            kb=np.float64(0.4), kd=b.kd)
    assert np.max(np.abs(d.G - b.G)) <= 1e-15


def test_text_keeps_its_digits_with_dps():
    # exact text gives 30 correct digits: compare with the SymPy numbers of the same values
    a = Tessellation.square(3, 3, "pi/3", 1, kb="2/5", kd="3/10", dps=np.int64(30))
    b = Tessellation.square(3, 3, sympy.pi / 3, 1, kb=sympy.Rational(2, 5),
                            kd=sympy.Rational(3, 10), dps=30)
    assert max(abs(x - y) for x, y in zip(a.Gmp.ravel(), b.Gmp.ravel())) < mpmath.mpf("1e-29")
    c = a.deploy("-1/3", dps=np.int64(30))
    ref = b.deploy(sympy.Rational(-1, 3), dps=30)
    assert max(abs(x - y) for x, y in zip(c.residuals, ref.residuals)) < mpmath.mpf("1e-29")


def test_dps_range_for_patterns():
    with pytest.raises(ValueError, match="dps"):
        Tessellation.square(3, 3, 1.0, 1, dps=1001)
    with pytest.raises(ValueError, match="dps"):
        Tessellation.square(3, 3, 1.0, 1, dps=2.0)
    t = Tessellation.square(3, 3, 1.0, 1, kb=0.4)
    with pytest.raises(ValueError, match="dps"):
        t.deploy(0.0, dps=20)          # pattern built in float64


@pytest.mark.parametrize("obj", [None, 0.5, "tess", object(), [1, 2], {"M": 3}])
def test_not_a_pattern(obj):
    from numeric.patterns.kinematics import compatible_states, feasible_interval, loop_of

    for fn, args in ((deploy, (0.0,)), (design, (0.0,)), (compatible_states, ()),
                     (feasible_interval, ()), (loop_of, ())):
        with pytest.raises(ValueError, match="pattern built by"):
            fn(obj, *args)
