"""The CLI's safe expression grammar: accepts arithmetic on numbers, rejects everything else."""
import math

import mpmath
import pytest
import sympy as sp

from numeric.input.parse import ExpressionError, parse_exact, parse_list, parse_number


@pytest.mark.parametrize("text, value", [
    ("pi/3", math.pi / 3),
    ("1e-8", 1e-8),
    ("-0.5", -0.5),
    ("1/sqrt(2)", 1 / math.sqrt(2)),
    ("2**-3", 0.125),
    ("0.465*pi", 0.465 * math.pi),
    ("cos(pi/4)**2", 0.5),
])
def test_numbers(text, value):
    assert parse_number(text) == pytest.approx(value, rel=1e-15)


def test_exact_and_high_precision():
    assert parse_exact("pi/7") == sp.pi / 7
    assert parse_exact("0.4") == sp.Rational(2, 5)  # decimal literal is exact, not binary
    v = parse_number("pi/7", dps=60)
    with mpmath.workdps(80):
        assert abs(v - mpmath.pi / 7) < mpmath.mpf(10) ** -59


@pytest.mark.parametrize("text", [
    "__import__('os').system('true')", "x", "pi.real", "[1]", "lambda: 1", "1 if 1 else 2",
    "open('f')", "sqrt(2, 3)", "1/0", "sqrt(-1)", "", "1" * 300, "1e999", "(1).__class__",
    "a=1", "1;2",
])
def test_rejects(text):
    with pytest.raises(ExpressionError):
        parse_number(text)


def test_list():
    assert parse_list("-1, -0.5, pi/4") == [-1.0, -0.5, pytest.approx(math.pi / 4)]
    with pytest.raises(ValueError):
        parse_list(" , ")


def test_long_decimals_keep_every_digit():
    """A decimal literal is the rational it writes (the float64 value has only 17 digits):
    the independent reference is the decimal string itself, as a Fraction."""
    from fractions import Fraction

    text = "0.111352108950473450845565427641"
    v = parse_exact(text)
    assert Fraction(int(v.p), int(v.q)) == Fraction(text)
    assert parse_exact("-3.25e-2") == sp.Rational(-13, 400)
    assert parse_exact("1/3 + 0.1") == sp.Rational(13, 30)
