r"""A small sign calculus: the sign of an expression from stated hypotheses, or "cannot decide".

A sign argument of the paper ("sin th1 > 0 on (0, pi), sin^2 F < sin^2 L since 0 < F < L < pi/2,
so the quotient is positive") becomes a computation that can fail:

1. the expression is rewritten as products and sums of *factors* by an exact identity that SymPy
   verifies (:func:`rewrite`: the difference of the two forms must reduce to 0);
2. each factor's sign follows mechanically from the hypotheses by the rules of :data:`FACTS`
   (:func:`sign`): rational constants, squares, sin and cos of an argument whose range is known,
   products and quotients, sums of terms of one sign;
3. the argument of a sine or cosine is a linear function of the symbols; its range is taken over
   the polytope of the linear hypotheses (strict inequalities such as ``0 < F``, ``F < L``,
   ``L < pi/2``) by exact vertex enumeration, so the range is open when the polytope is.

:func:`sign` returns ``"positive"``, ``"negative"``, ``"nonnegative"``, ``"nonpositive"``,
``"zero"`` or ``None`` (cannot decide), with the lines of its derivation, each naming the fact it
uses.  A step built on it fails when the sign it needs does not follow.

>>> import sympy as sp
>>> F, L = sp.symbols("F L")
>>> hyp = Hypotheses([0 < F, F < L, L < sp.pi / 2])
>>> sign(sp.sin(F - L) * sp.sin(F + L), hyp)[0]
'negative'
>>> sign(sp.sin(F) - sp.sin(L), hyp)[0] is None      # a difference: not decided term-wise
True
"""
from __future__ import annotations

from itertools import combinations

import sympy as sp

__all__ = ["FACTS", "Hypotheses", "sign", "rewrite", "facts_table"]

#: The elementary facts the calculus may use, by name (printed with ``python -m proofs --facts``).
FACTS = {
    "const": "a nonzero rational number or a positive constant (pi, E) has its evident sign",
    "linear-range": "a linear function on a bounded polytope given by strict linear inequalities "
                    "takes values strictly between its least and greatest vertex values",
    "sin+": "sin t > 0 for t in (0, pi)",
    "sin-": "sin t < 0 for t in (-pi, 0)",
    "sin0+": "sin t >= 0 for t in [0, pi]",
    "cos+": "cos t > 0 for t in (-pi/2, pi/2)",
    "cos-": "cos t < 0 for t in (pi/2, 3 pi/2)",
    "even-power": "x^(2k) >= 0, and > 0 when x != 0",
    "odd-power": "x^(2k+1) and x^(-(2k+1)) have the sign of x (x != 0 for a negative power)",
    "sqrt": "sqrt(x) > 0 for x > 0, sqrt(x) >= 0 for x >= 0",
    "product": "a product (or quotient) of factors of known signs has the product of their signs",
    "sum": "a sum of terms that are all > 0 (or >= 0 with one > 0) is > 0; likewise < 0",
}

_POS, _NEG, _NNEG, _NPOS, _ZERO = "positive", "negative", "nonnegative", "nonpositive", "zero"


def facts_table():
    """The facts as printable lines ``name: statement``."""
    w = max(map(len, FACTS))
    return [f"{k:<{w}}  {v}" for k, v in FACTS.items()]


class Hypotheses:
    """Strict linear inequalities between symbols (``0 < F``, ``F < L``, ``L < pi/2``, ...)."""

    def __init__(self, inequalities):
        self.rows = []
        for ineq in inequalities:
            if not isinstance(ineq, sp.StrictLessThan | sp.StrictGreaterThan):
                raise ValueError(f"hypotheses must be strict inequalities, got {ineq!r}")
            lhs, rhs = (ineq.lhs, ineq.rhs) if isinstance(ineq, sp.StrictLessThan) else \
                (ineq.rhs, ineq.lhs)
            expr = sp.expand(rhs - lhs)           # expr > 0
            syms = sorted(expr.free_symbols, key=str)
            if syms and sp.Poly(expr, *syms).total_degree() > 1:
                raise ValueError(f"hypothesis {ineq!r} is not linear in its symbols")
            self.rows.append(expr)
        self.text = [sp.sstr(i) for i in inequalities]

    def range_of(self, expr):
        """Open interval ``(lo, hi)`` of a linear ``expr`` over the hypotheses' polytope: the
        inequalities connected to the symbols of ``expr`` (through shared symbols) are taken
        with all their symbols, and ``expr`` is evaluated at the vertices; None when ``expr`` is
        not linear or that polytope is unbounded."""
        syms = sorted(expr.free_symbols, key=str)
        if not syms:
            return (expr, expr)
        try:
            poly = sp.Poly(sp.expand(expr), *syms)
        except sp.PolynomialError:
            return None
        if poly.total_degree() > 1:
            return None
        # the hypotheses connected to the symbols of expr (F < L ties F to L's bound)
        comp = set(syms)
        while True:
            grown = comp.union(*(r.free_symbols for r in self.rows if r.free_symbols & comp))
            if grown == comp:
                break
            comp = grown
        rows = [r for r in self.rows if r.free_symbols and r.free_symbols <= comp]
        syms = sorted(comp, key=str)
        values = []
        for combo in combinations(rows, len(syms)):
            sol = sp.solve([sp.Eq(r, 0) for r in combo], syms, dict=True)
            if len(sol) != 1 or len(sol[0]) != len(syms):
                continue
            pt = sol[0]
            if all(sp.simplify(r.subs(pt)) >= 0 for r in rows):
                values.append(sp.nsimplify(sp.simplify(expr.subs(pt))))
        if not values:
            return None
        # unbounded directions: a bounded polytope in n variables needs n + 1 vertices
        if len(set(values)) == 1 and len(values) < len(syms) + 1:
            return None
        lo, hi = min(values, key=lambda v: float(v)), max(values, key=lambda v: float(v))
        return (sp.simplify(lo), sp.simplify(hi))


def _within(interval, lo, hi):
    """(a, b) inside [lo, hi]: with the open range (a, b), the values lie in (lo, hi)."""
    a, b = interval
    return bool(sp.simplify(a - lo) >= 0) and bool(sp.simplify(hi - b) >= 0)


def _trig(f, arg, hyp, lines, depth):
    rng = hyp.range_of(arg)
    pad = "  " * depth
    if rng is None:
        lines.append(f"{pad}{f.func}({arg}): range of the argument not known -> cannot decide")
        return None
    lines.append(f"{pad}{arg} in ({sp.sstr(rng[0])}, {sp.sstr(rng[1])})  [linear-range]")
    pi = sp.pi
    if f.func is sp.sin:
        if _within(rng, 0, pi):
            return _POS, "sin+"
        if _within(rng, -pi, 0):
            return _NEG, "sin-"
    if f.func is sp.cos:
        if _within(rng, -pi / 2, pi / 2):
            return _POS, "cos+"
        if _within(rng, pi / 2, 3 * pi / 2):
            return _NEG, "cos-"
    return None


_MUL = {(_POS, _POS): _POS, (_POS, _NEG): _NEG, (_NEG, _NEG): _POS, (_NEG, _POS): _NEG,
        (_NNEG, _POS): _NNEG, (_NNEG, _NNEG): _NNEG, (_NPOS, _POS): _NPOS,
        (_NNEG, _NEG): _NPOS, (_NPOS, _NEG): _NNEG, (_NPOS, _NPOS): _NNEG, (_NNEG, _NPOS): _NPOS}


def _mul(a, b):
    if _ZERO in (a, b):
        return _ZERO
    return _MUL.get((a, b)) or _MUL.get((b, a))


def _flip(s):
    return {_POS: _NEG, _NEG: _POS, _NNEG: _NPOS, _NPOS: _NNEG, _ZERO: _ZERO}[s]


def sign(expr, hyp, _depth=0, _lines=None):
    """``(sign, lines)`` of ``expr`` under the hypotheses ``hyp``; sign None: cannot decide."""
    lines = [] if _lines is None else _lines
    pad = "  " * _depth
    if isinstance(expr, int) and not isinstance(expr, bool):
        expr = sp.Integer(expr)
    if not isinstance(expr, sp.Basic):
        raise ValueError(f"expr must be a SymPy expression, got {type(expr).__name__}")
    result = None
    if expr.is_Number or expr in (sp.pi, sp.E):
        result = (_ZERO if expr == 0 else _POS if expr > 0 else _NEG), "const"
    elif expr.is_Symbol:
        rng = hyp.range_of(expr)
        if rng is not None:
            lines.append(f"{pad}{expr} in ({sp.sstr(rng[0])}, {sp.sstr(rng[1])})  [linear-range]")
            if bool(rng[0] >= 0):
                result = _POS, "linear-range"
            elif bool(rng[1] <= 0):
                result = _NEG, "linear-range"
    elif expr.func in (sp.sin, sp.cos):
        result = _trig(expr, expr.args[0], hyp, lines, _depth)
    elif expr.is_Pow:
        base, exp = expr.args
        if exp.is_Integer:
            sb = sign(base, hyp, _depth + 1, lines)[0]
            if int(exp) % 2 == 0:
                result = (_POS if sb in (_POS, _NEG) else _NNEG if sb is not None else _NNEG,
                          "even-power")
                if exp < 0 and sb not in (_POS, _NEG):
                    result = None
            elif sb is not None and not (exp < 0 and sb not in (_POS, _NEG)):
                result = sb, "odd-power"
        elif exp == sp.Rational(1, 2) or exp == -sp.Rational(1, 2):
            sb = sign(base, hyp, _depth + 1, lines)[0]
            if sb == _POS or (sb == _NNEG and exp > 0):
                result = sb, "sqrt"
    elif expr.is_Mul:
        s = _POS
        for factor in expr.args:
            sf = sign(factor, hyp, _depth + 1, lines)[0]
            s = None if sf is None or s is None else _mul(s, sf)
        if s is not None:
            result = s, "product"
    elif expr.is_Add:
        signs = [sign(t, hyp, _depth + 1, lines)[0] for t in expr.args]
        if all(x in (_POS, _NNEG) for x in signs) and _POS in signs:
            result = _POS, "sum"
        elif all(x in (_NEG, _NPOS) for x in signs) and _NEG in signs:
            result = _NEG, "sum"
        elif all(x in (_POS, _NNEG, _ZERO) for x in signs):
            result = _NNEG, "sum"
        elif all(x in (_NEG, _NPOS, _ZERO) for x in signs):
            result = _NPOS, "sum"
    if result is None:
        lines.append(f"{pad}{sp.sstr(expr)}: cannot decide")
        return None, lines
    lines.append(f"{pad}{sp.sstr(expr)}: {result[0]}  [{result[1]}]")
    return result[0], lines


def rewrite(expr, factored):
    """``(ok, lines)``: whether ``expr == factored`` is an exact identity that SymPy verifies
    (trigonometric expansion, then simplification of the difference to 0)."""
    diff = sp.expand_trig(sp.expand(expr - factored))
    diff = sp.simplify(sp.expand(diff))
    ok = diff == 0
    return ok, [f"{sp.sstr(expr)} = {sp.sstr(factored)}: difference reduces to "
                f"{sp.sstr(diff)}  [{'exact identity' if ok else 'NOT an identity'}]"]
