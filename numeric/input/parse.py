"""A safe grammar for numbers typed on the command line.

The CLI never calls ``eval`` or ``sympify`` on user text.  Instead this module parses an
arithmetic expression with Python's ``ast`` module and accepts only

* numeric literals (``0.4``, ``1e-8``, ``3``),
* the constants ``pi`` and ``e``,
* ``+ - * / **`` and unary minus, parentheses,
* the functions ``sqrt, sin, cos, tan, acos, asin, atan, exp, log``.

Everything else (names, attributes, subscripts, calls to other functions, lambda, ...)
raises :class:`ExpressionError`, a ``ValueError``.

Size is bounded so that no text can make the parser work for long: at most 200 characters,
and every intermediate value must stay inside the float64 range (|v| < 1.8e308).  Exact
parsing evaluates the expression in float64 first and rejects it at once when an
intermediate overflows (``10**10**10``), before any exact integer is built; the exponent of
an exact power is limited to |p| <= 10000 (``(1+10**-20)**(10**20)`` is harmless in float64
but would be a rational of 10**21 digits).

>>> parse_number("pi/3")
1.0471975511965976
>>> parse_exact("1/sqrt(2)")
sqrt(2)/2
>>> parse_number("open('f')")  # doctest: +ELLIPSIS
Traceback (most recent call last):
...
numeric.input.parse.ExpressionError: unsupported syntax in "open('f')": only numbers, ...
"""
from __future__ import annotations

import ast
import math
from fractions import Fraction

__all__ = ["ExpressionError", "parse_number", "parse_exact", "parse_list"]

_FUNCS = ("sqrt", "sin", "cos", "tan", "acos", "asin", "atan", "exp", "log")
_CONSTS = ("pi", "e")
_MAX_LEN = 200
#: largest |numerator| of the exponent of an exact power (see :func:`parse_exact`)
MAX_EXACT_EXPONENT = 10000


class ExpressionError(ValueError):
    """Raised for text that is not a number in the safe grammar."""


def _fail(text, what="unsupported syntax"):
    raise ExpressionError(
        f"{what} in {text!r}: only numbers, pi, e, + - * / **, parentheses and "
        f"{', '.join(_FUNCS)} are allowed"
    )


def _walk(node, text, lib):
    """Evaluate a whitelisted AST node with the number library ``lib``."""
    if isinstance(node, ast.Expression):
        return _walk(node.body, text, lib)
    if isinstance(node, ast.Constant) and type(node.value) in (int, float):
        if type(node.value) is float and not math.isfinite(node.value):
            raise ExpressionError(f"{text!r}: the literal is outside the float64 range")
        return lib["num"](node.value, ast.get_source_segment(text, node) or repr(node.value))
    if isinstance(node, ast.Name) and node.id in _CONSTS:
        return lib[node.id]
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
        v = _walk(node.operand, text, lib)
        return -v if isinstance(node.op, ast.USub) else v
    if isinstance(node, ast.BinOp):
        ops = {ast.Add: lambda p, q: p + q, ast.Sub: lambda p, q: p - q,
               ast.Mult: lambda p, q: p * q, ast.Div: lambda p, q: p / q,
               ast.Pow: lib.get("pow", lambda p, q: p ** q)}
        op = ops.get(type(node.op))
        if op is None:
            _fail(text)
        left, right = _walk(node.left, text, lib), _walk(node.right, text, lib)
        try:
            return op(left, right)
        except OverflowError:
            raise ExpressionError(f"cannot evaluate {text!r}: an intermediate value leaves the "
                                  f"float64 range (|v| < 1.8e308)") from None
        except (ZeroDivisionError, ValueError) as exc:
            raise ExpressionError(f"cannot evaluate {text!r}: {exc}") from None
    if (isinstance(node, ast.Call) and isinstance(node.func, ast.Name)
            and node.func.id in _FUNCS and len(node.args) == 1 and not node.keywords):
        arg = _walk(node.args[0], text, lib)
        try:
            return lib[node.func.id](arg)
        except OverflowError:
            raise ExpressionError(f"cannot evaluate {text!r}: an intermediate value leaves the "
                                  f"float64 range (|v| < 1.8e308)") from None
        except ValueError as exc:
            raise ExpressionError(f"cannot evaluate {text!r}: {exc}") from None
    _fail(text)


def _tree(text):
    if not isinstance(text, str):
        raise ExpressionError(f"expected text, got {type(text).__name__}")
    text = text.strip()
    if not text or len(text) > _MAX_LEN:
        raise ExpressionError(f"expression must have 1 to {_MAX_LEN} characters, got {len(text)}")
    if "_" in text:   # no names of the grammar have one; "1_0" would be Python's 10
        _fail(text, "underscore")
    try:
        return ast.parse(text, mode="eval"), text
    except SyntaxError:
        _fail(text, "syntax error")


def _float_value(tree, text):
    lib = {"num": lambda v, _t: float(v), "pi": math.pi, "e": math.e}
    lib.update({f: getattr(math, f) for f in _FUNCS})
    value = _walk(tree, text, lib)
    if isinstance(value, complex) or not math.isfinite(value):
        raise ExpressionError(f"{text!r} is not a finite real number")
    return float(value)


def parse_exact(text):
    """Parse ``text`` into an exact SymPy number (decimal literals become Rationals, with
    every digit written).

    The expression is first evaluated in float64, so text whose intermediate values leave
    the float64 range is rejected at once (no huge exact integer is ever built).
    """
    import sympy as sp

    tree, text = _tree(text)
    _float_value(tree, text)

    def num(v, literal):
        # the literal as written: "0.1234567890123456789" keeps all its digits (the float
        # value v has 17 of them)
        if isinstance(v, int):
            return sp.Integer(v)
        q = Fraction(literal)
        return sp.Rational(q.numerator, q.denominator)

    def power(base, exponent):
        # an exact power with a huge exponent (``(1+10**-20)**(10**20)``) would build a huge
        # rational although its float value is harmless: bound the exponent's numerator
        if exponent.is_Rational and abs(exponent.p) > MAX_EXACT_EXPONENT \
                and base not in (0, 1, -1):
            raise ExpressionError(f"{text!r}: exponents of exact powers are limited to "
                                  f"|p| <= {MAX_EXACT_EXPONENT} (got {exponent})")
        return base ** exponent

    lib = {"num": num, "pi": sp.pi, "e": sp.E, "sqrt": sp.sqrt, "sin": sp.sin, "cos": sp.cos,
           "tan": sp.tan, "acos": sp.acos, "asin": sp.asin, "atan": sp.atan, "exp": sp.exp,
           "log": sp.log, "pow": power}
    value = _walk(tree, text, lib)
    if not (value.is_real and value.is_finite):
        raise ExpressionError(f"{text!r} is not a finite real number")
    return value


def parse_number(text, dps=None):
    """Parse ``text`` to a float (``dps=None``) or to an mpmath number with ``dps`` digits.

    With ``dps`` the expression is evaluated exactly first and then rounded once, so
    ``parse_number("pi/3", 50)`` has 50 correct digits.
    """
    if dps is None:
        tree, text = _tree(text)
        return _float_value(tree, text)
    from numeric.input.precision import result, to_ctx, working

    exact = parse_exact(text)
    with working(dps) as ctx:
        return result(to_ctx(ctx, exact), dps)


def parse_list(text, dps=None):
    """Parse a comma-separated list of safe expressions, e.g. ``"-1, -0.5, pi/4"``."""
    parts = [p for p in str(text).split(",") if p.strip()]
    if not parts:
        raise ExpressionError("expected at least one number")
    return [parse_number(p, dps) for p in parts]
