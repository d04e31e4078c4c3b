"""Input hardening of numeric.slits: every argument of Slit, its methods, Loop and its methods,
mobius_loop and single_spring_energy, fed hypothesis-drawn bad values, either raises
ValueError or returns a valid real result -- never another exception, a NaN or a complex
number.  NumPy scalars and strings through the safe grammar (numeric.input.parse) are
accepted per the one input rule (numeric.input.numbers); the accepted values are compared
with the same number given as a float/Fraction.
"""
import math
from fractions import Fraction

import mpmath
import numpy as np
import pytest
import sympy
from hypothesis import given, settings
from hypothesis import strategies as st

from numeric.slits.loop import Loop
from numeric.slits.mobius import mobius_loop, mobius_pq
from numeric.slits.slit import Slit
from numeric.slits.spring import single_spring_energy

GOOD = (0.5, 0.375, 0.4375, 0.4375)      # a + b = c + d exactly in binary
PAIRS = [(0.5, 0.375)] * 4
CODE = ["__import__('os').system('true')", "open('x')", "lambda: 0", "().__class__",
        "[1]", "x", "1 if 1 else 0", "exec('1')"]
TEXT = ["abc", "", " ", "1e309", "-1e309", "10**10**10", "nan", "inf", "-inf", "1/0", "sqrt(-1)",
        "pi/0", "0x10", "1_0", "1e-400", "2**2000"] + CODE
OBJECTS = [None, True, False, 1j, complex(1, 0), np.complex128(1j), np.nan, np.inf, -np.inf,
           np.float32("nan"), np.float64("inf"), mpmath.mpc(1, 1), mpmath.inf, mpmath.nan,
           sympy.I, sympy.oo, -sympy.oo, sympy.nan, sympy.zoo, sympy.Symbol("t"),
           sympy.sqrt(-2), object(), [], {}, (1, 2), b"0.5", [0.1, "a"], np.array([]),
           Fraction(-1, 3), -1, 0, 10 ** 400, -10 ** 400, "0.3", "pi/10", np.int64(0),
           np.float32(0.1), np.int8(-1)]
BAD = st.one_of(
    st.sampled_from(OBJECTS),
    st.sampled_from(TEXT),
    st.text(max_size=10),
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(min_value=-10 ** 30, max_value=10 ** 30),
    st.complex_numbers(allow_nan=True, allow_infinity=True),
)
DPS_BAD = st.one_of(BAD, st.sampled_from([0, -1, 1.5, 30.0, "30", True, 10 ** 7, np.int64(0),
                                          np.float64(30), np.int64(25)]))


def _is_real(v, allow_inf=False):
    """A real result: float/numpy float/mpf (or a tuple/array of them), never NaN/complex."""
    if isinstance(v, (tuple, list)):
        return all(_is_real(t, allow_inf) for t in v)
    if isinstance(v, np.ndarray):
        return v.dtype.kind == "f" and not np.any(np.isnan(v)) and (
            allow_inf or bool(np.all(np.isfinite(v))))
    if hasattr(v, "_mpc_") or isinstance(v, complex):
        return False
    if hasattr(v, "_mpf_"):
        return not mpmath.isnan(v) and (allow_inf or mpmath.isfinite(v))
    if isinstance(v, (float, np.floating)):
        return not math.isnan(v) and (allow_inf or math.isfinite(v))
    return False


def _value_error_or_real(call, allow_inf=False):
    """Run ``call``: ValueError is fine (returns None); any other exception, a NaN or a
    complex value fails the test."""
    try:
        v = call()
    except ValueError as err:
        assert str(err), "empty ValueError message"
        return None
    assert _is_real(v, allow_inf), (v, type(v))
    return v


def _slit():
    return Slit(*GOOD, K=1)


def _loop():
    return Loop([Slit(*GOOD, K=1)] * 4)


# ---------------------------------------------------------------------------- Slit
@settings(max_examples=80, deadline=None)
@given(pos=st.integers(0, 4), bad=BAD)
def test_slit_constructor_rejects_or_builds_a_valid_slit(pos, bad):
    args = list(GOOD) + [1]
    args[pos] = bad
    try:
        s = Slit(*args[:4], K=args[4])
    except ValueError:
        return
    lo, hi = s.domain(dps=30)
    with mpmath.workdps(30):
        mid = (lo + hi) / 2
    _value_error_or_real(lambda: s.gbar(float(mid)))  # (float64 may be out of range)
    assert _is_real(s.gbar(mid, dps=30))


@pytest.mark.parametrize("K", [None, "1e309", float("nan"), float("inf"), -float("inf"), 1j,
                               "abc", "__import__('os')", -1e6, sympy.I, sympy.oo])
def test_slit_bad_curvature_names_K_and_its_range(K):
    with pytest.raises(ValueError, match="K") as err:
        Slit(*GOOD, K=K)
    msg = str(err.value)
    assert ">= 0" in msg or "pi/sqrt(K)" in msg or "finite" in msg or "real" in msg \
        or "sqrt(-K)" in msg, msg


@pytest.mark.parametrize("side", [None, float("nan"), float("inf"), 1j, "abc", "open('f')",
                                  sympy.Symbol("t"), object()])
@pytest.mark.parametrize("pos", range(4))
def test_slit_bad_side_names_the_side(side, pos):
    args = list(GOOD)
    args[pos] = side
    with pytest.raises(ValueError, match=f"side {'abcd'[pos]}"):
        Slit(*args, K=1)


METHODS = ("gbar", "gbar_prime", "gbar_second", "angles", "gbar_inverse")


@settings(max_examples=60, deadline=None)
@given(method=st.sampled_from(METHODS), x=BAD, dps=st.sampled_from([None, 30]))
def test_slit_methods_reject_bad_x_or_return_real(method, x, dps):
    s = _slit()
    # derivatives are -inf/+inf exactly at the far end x_lo (documented)
    _value_error_or_real(lambda: getattr(s, method)(x, dps=dps),
                         allow_inf=method in ("gbar_prime", "gbar_second"))


@settings(max_examples=60, deadline=None)
@given(method=st.sampled_from(METHODS + ("domain", "slope_at_compact", "values")),
       dps=DPS_BAD)
def test_slit_methods_reject_bad_dps(method, dps):
    s = _slit()
    args = () if method in ("domain", "slope_at_compact", "values") else (
        (-0.5,) if method == "gbar_inverse" else (0.25,))
    _value_error_or_real(lambda: getattr(s, method)(*args, dps=dps))


def test_slit_accepts_numpy_scalars_and_grammar_strings():
    s = _slit()
    ref = s.gbar(Fraction(0), dps=30)
    assert s.gbar(np.int64(0), dps=np.int64(30)) == ref          # np.int64 as x and as dps
    assert s.gbar(np.int64(0)) == s.gbar(0.0)
    assert s.gbar(np.float32(0.1)) == s.gbar(float(np.float32(0.1)))
    # 'pi/10' through the grammar equals sympy.pi/10 (exact) at 30 digits
    assert s.gbar("pi/10", dps=30) == s.gbar(sympy.pi / 10, dps=30)
    assert s.gbar("pi/10") == pytest.approx(s.gbar(math.pi / 10), abs=1e-15)
    assert Slit("1/2", "3/8", "7/16", "7/16", K="1").gbar(0.25) == s.gbar(0.25)
    assert Slit(*(np.float64(v) for v in GOOD), K=np.int64(1)).gbar(0.25) == s.gbar(0.25)
    for m in ("gbar_prime", "gbar_second", "angles"):
        assert getattr(s, m)(np.float32(0.5)) == getattr(s, m)(float(np.float32(0.5)))
    assert s.gbar_inverse("-1/2", dps=np.int64(20)) == s.gbar_inverse(Fraction(-1, 2), dps=20)


def test_x_outside_the_domain_names_the_domain():
    s = Slit(0.5, 0.125, 0.125, 0.5, K=1)     # kite: feasible cos(alpha) only near 1
    lo, _ = s.domain()
    for dps in (None, 30):
        with pytest.raises(ValueError, match=r"x = cos\(alpha\).*feasible domain \[") as err:
            s.gbar(-0.9, dps=dps)
        assert "Slit(" in str(err.value)


# ---------------------------------------------------------------------------- Loop
@pytest.mark.parametrize("slits", [None, [], ["abc"] * 4, [object()] * 4, [1, 2, 3, 4], "abcd",
                                   12, [GOOD] * 3, [GOOD[:3]] * 4, [None] * 4, [(None,) * 4] * 4])
def test_loop_rejects_bad_slit_lists(slits):
    with pytest.raises(ValueError, match="slit"):
        Loop(slits, K=1)


@settings(max_examples=50, deadline=None)
@given(K=BAD)
def test_loop_of_tuples_with_bad_K(K):
    try:
        loop = Loop([GOOD] * 4, K=K)
    except ValueError:
        return
    assert _is_real(loop(-1.0)) and _is_real(loop.slope_at_compact())


@settings(max_examples=60, deadline=None)
@given(method=st.sampled_from(["__call__", "derivative1", "derivative2"]), x=BAD,
       dps=st.sampled_from([None, 30]))
def test_loop_methods_reject_bad_x_or_return_real(method, x, dps):
    loop = _loop()
    if method == "__call__":
        call = lambda: loop(x, dps=dps)  # noqa: E731
    else:
        call = lambda: loop.derivative(x, int(method[-1]), dps=dps)  # noqa: E731
    _value_error_or_real(call, allow_inf=method != "__call__")  # +inf at c_r (documented)


@settings(max_examples=60, deadline=None)
@given(method=st.sampled_from(["__call__", "derivative", "domain", "compatible_states",
                               "slope_at_compact"]), dps=DPS_BAD)
def test_loop_methods_reject_bad_dps(method, dps):
    loop = _loop()
    if method == "__call__":
        call = lambda: loop(0.0, dps=dps)  # noqa: E731
    elif method == "derivative":
        call = lambda: loop.derivative(0.0, 1, dps=dps)  # noqa: E731
    else:
        call = lambda: getattr(loop, method)(dps=dps)  # noqa: E731
    _value_error_or_real(call)


@settings(max_examples=40, deadline=None)
@given(order=BAD)
def test_loop_derivative_rejects_bad_order(order):
    _value_error_or_real(lambda: _loop().derivative(0.0, order))


def test_loop_accepts_numpy_scalars_and_grammar_strings():
    loop = _loop()
    assert loop(np.int64(0), dps=np.int64(30)) == loop(Fraction(0), dps=30)
    assert loop(np.float32(0.1)) == loop(float(np.float32(0.1)))
    assert loop("-1/2", dps=30) == loop(Fraction(-1, 2), dps=30)
    assert loop.derivative(np.int64(-1), np.int64(2)) == loop.derivative(-1.0, 2)
    assert loop.domain(np.int64(20)) == loop.domain(20)


# ---------------------------------------------------------------------------- mobius_loop
@settings(max_examples=60, deadline=None)
@given(pos=st.sampled_from(["pairs", "pair", "side", "K", "x", "dps"]), bad=BAD)
def test_mobius_loop_rejects_bad_arguments(pos, bad):
    pairs, K, x, dps = list(PAIRS), 1, 0.25, None
    if pos == "pairs":
        pairs = bad
    elif pos == "pair":
        pairs[1] = bad
    elif pos == "side":
        pairs[2] = (bad, 0.375)
    elif pos == "K":
        K = bad
    elif pos == "x":
        x = bad
    else:
        dps = bad
    _value_error_or_real(lambda: mobius_loop(pairs, K, x, dps=dps))
    if pos != "x":
        _value_error_or_real(lambda: mobius_pq(pairs, K, dps=dps))


def test_mobius_loop_accepts_numpy_scalars_and_strings():
    assert mobius_loop(PAIRS, np.int64(1), np.int64(0), dps=np.int64(30)) == \
        mobius_loop(PAIRS, 1, Fraction(0), dps=30)
    assert mobius_loop(PAIRS, "1", "pi/10", dps=30) == mobius_loop(PAIRS, 1, sympy.pi / 10,
                                                                    dps=30)
    assert mobius_loop(PAIRS, 1, np.float32(0.1)) == mobius_loop(PAIRS, 1,
                                                                 float(np.float32(0.1)))


# ---------------------------------------------------------------------------- spring
SPRING_SLITS = [GOOD] * 4


@settings(max_examples=60, deadline=None)
@given(pos=st.sampled_from(["slits", "slit", "side", "K", "x", "dps", "k_s"]), bad=BAD)
def test_single_spring_energy_rejects_bad_arguments(pos, bad):
    slits, K, x, dps, k_s = list(SPRING_SLITS), 1, -0.5, None, 1
    if pos == "slits":
        slits = bad
    elif pos == "slit":
        slits[0] = bad
    elif pos == "side":
        slits[3] = (0.5, bad, 0.4375, 0.4375)
    elif pos == "K":
        K = bad
    elif pos == "x":
        x = bad
    elif pos == "dps":
        dps = bad
    else:
        k_s = bad
    v = _value_error_or_real(lambda: single_spring_energy(slits, x, dps=dps, k_s=k_s, K=K))
    if v is not None:
        assert v >= 0  # (k_S/2) Delta_S^2


def test_single_spring_energy_accepts_numpy_scalars_and_strings():
    ref = single_spring_energy(SPRING_SLITS, Fraction(-1, 2), dps=30, K=1)
    assert single_spring_energy(SPRING_SLITS, "-1/2", dps=np.int64(30), K="1") == ref
    assert single_spring_energy(SPRING_SLITS, np.float64(-0.5), dps=30, K=np.int64(1),
                                k_s=np.int64(1)) == ref
    assert single_spring_energy(SPRING_SLITS, np.float32(-0.5), K=1) == \
        single_spring_energy(SPRING_SLITS, -0.5, K=1)
    with pytest.raises(ValueError, match="k_s"):
        single_spring_energy(SPRING_SLITS, -0.5, K=1, k_s="abc")
    with pytest.raises(ValueError, match="K"):
        single_spring_energy(SPRING_SLITS, -0.5, K=None)
