"""The one input rule (numeric.input.numbers) and the bounded grammar: numbers in every form a
caller has them are accepted, everything else is a ValueError that names the argument."""
import math
import time
from fractions import Fraction

import mpmath
import numpy as np
import pytest
import sympy as sp
from hypothesis import given, strategies as st

from numeric.input.numbers import exact_number, real_input_float, real_input_mp
from numeric.input.parse import ExpressionError, parse_exact, parse_number
from numeric.input.precision import MAX_DPS, check_dps, working

GOOD = [  # (value, float it denotes) -- the floats are typed independently of the input form
    (0.25, 0.25), (np.float32(0.25), 0.25), (np.float64(0.25), 0.25), (np.int64(0), 0.0),
    (Fraction(1, 4), 0.25), (mpmath.mpf("0.25"), 0.25), (sp.Rational(1, 4), 0.25),
    (sp.pi / 10, 0.3141592653589793), ("pi/10", 0.3141592653589793), ("0.25", 0.25),
    ("1/sqrt(2)", 0.7071067811865476),
]
BAD = [None, True, "abc", "__import__('os').system('true')", "", 1j, float("nan"), float("inf"),
       -math.inf, "1e309", [], {}, object(), sp.Symbol("x"), sp.I, sp.oo,
       "10**10**10", "(10**300)**300"]


@pytest.mark.parametrize("value, expected", GOOD)
def test_accepted_forms(value, expected):
    assert float(real_input_float(value, "x", "[-1, 1]")) == pytest.approx(expected, rel=1e-15)
    with working(30) as ctx:
        v = real_input_mp(ctx, value, "x", "[-1, 1]")
        assert float(v) == pytest.approx(expected, rel=1e-7)  # float32 input is exact binary


def test_huge_integers():
    # exact: a valid number (range checks of the caller reject it); float64: out of range
    assert exact_number(10 ** 400, "a") == (Fraction(10 ** 400), False)
    with pytest.raises(ValueError, match="an integer of 401 digits"):
        real_input_float(10 ** 400, "a", "(0, pi)")


@pytest.mark.parametrize("value", BAD, ids=lambda v: repr(v)[:30])
def test_rejected_forms(value):
    for call in (lambda: real_input_float(value, "xarg", "[-1, 1]"),
                 lambda: exact_number(value, "xarg")):
        t0 = time.perf_counter()
        with pytest.raises(ValueError, match="xarg"):
            call()
        assert time.perf_counter() - t0 < 5  # a bound on hangs, not a benchmark


def test_mp_keeps_exact_digits_of_text():
    with working(50) as ctx:
        v = real_input_mp(ctx, "pi/7", "a", "(0, pi)")
        assert abs(v - ctx.pi / 7) < ctx.mpf(10) ** -60


def test_huge_exact_numbers_are_rejected_at_once():
    # each would build an integer of billions of digits if evaluated exactly
    for text in ("10**10**10", "9**9**9**9", "(2**1000)**1000", "exp(10**10)"):
        t0 = time.perf_counter()
        with pytest.raises(ExpressionError):
            parse_exact(text)
        assert time.perf_counter() - t0 < 1
    assert parse_exact("2**1000/2**999") == 2      # exact arithmetic inside the float range
    assert parse_number("1e-8") == 1e-8


def test_check_dps():
    assert check_dps(np.int64(30)) == 30 and type(check_dps(np.int64(30))) is int
    assert check_dps(MAX_DPS) == MAX_DPS
    for bad in (0, -1, MAX_DPS + 1, 2.0, "30", True, np.float64(3)):
        with pytest.raises(ValueError, match="dps"):
            check_dps(bad)
    with working(MAX_DPS) as ctx:   # guard digits beyond the user's cap are fine inside
        assert ctx.prec > MAX_DPS * 3.3


@given(st.floats(allow_nan=True, allow_infinity=True))
def test_floats_never_pass_silently_as_nan(x):
    if math.isfinite(x):
        assert float(real_input_float(x, "x", "R")) == x
        assert exact_number(x, "x")[0] == Fraction(x)
    else:
        with pytest.raises(ValueError):
            real_input_float(x, "x", "R")


def test_huge_exact_exponents_and_text_in_lists():
    t0 = time.perf_counter()
    with pytest.raises(ExpressionError, match="exponents"):
        parse_exact("(1+10**-20)**(10**20)")   # float64 sees 1.0; exact would never finish
    assert time.perf_counter() - t0 < 1
    assert parse_exact("1**(10**20)") == 1
    # text inside lists goes through the grammar, not numpy's own parser ("1_0" would be 10)
    assert list(real_input_float(["pi/4", 0.5], "x", "R")) == [math.pi / 4, 0.5]
    for bad in (["1_0"], [b"0.5"], b"0.5"):
        with pytest.raises(ValueError, match="x"):
            real_input_float(bad, "x", "R")
