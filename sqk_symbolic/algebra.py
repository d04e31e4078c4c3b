"""Exact zero-testing tools shared by the SymPy derivations.

Trigonometric identities are turned into polynomial identities and decided by polynomial
reduction, never by a blind ``simplify``:

* :func:`trig_to_algebraic` -- sin/cos of given angles become variables ``s_X``, ``c_X``
  with the relation ``c_X**2 + s_X**2 - 1``;
* :func:`half_angle` -- the tangent half-angle substitution (sin, cos become rational in
  ``t_X``; no relation is needed);
* :func:`sqrt_as_variable` -- a square root becomes a variable ``w`` with ``w**2 - radicand``;
* :func:`reduce_to_zero` -- the numerator of ``together(expr)`` is reduced modulo the
  relations; a zero remainder *proves* the numerator lies in the ideal of the relations,
  i.e. ``expr`` vanishes wherever the relations hold and the denominator does not.

Every function returns what a proof line needs; :meth:`Reduction.describe` prints e.g.
``numerator (12 terms) reduces to 0 modulo c_A**2 + s_A**2 - 1, w**2 - (1 - x**2)``.

>>> import sympy as sp
>>> th = sp.Symbol("theta")
>>> alg = trig_to_algebraic(sp.sin(th)**2 + sp.cos(th)**2 - 1, [th])
>>> reduce_to_zero(alg.expr, alg.relations).is_zero
True
"""
from __future__ import annotations

from dataclasses import dataclass, field

import sympy as sp

from .inputs import as_expr

__all__ = [
    "Algebraic",
    "Reduction",
    "trig_to_algebraic",
    "half_angle",
    "sqrt_as_variable",
    "reduce_to_zero",
    "relations_text",
    "short",
]


def short(expr, limit: int = 160) -> str:
    """Deterministic one-line text of ``expr`` (``sympy.sstr``), shortened to ``limit`` chars.

    A printer: ``expr`` may be any object (non-SymPy objects are shown with ``str``, never
    evaluated); ``limit`` is an integer >= 40."""
    if isinstance(limit, bool) or not isinstance(limit, int) or limit < 40:
        raise ValueError(f"limit must be an integer >= 40 (characters), got {limit!r:.60}")
    text = sp.sstr(expr, order="lex") if isinstance(expr, sp.Basic) else str(expr)
    if len(text) > limit:
        text = text[: limit - 30] + f" ... [{len(text)} chars]"
    return text


def relations_text(relations) -> str:
    """The relations as a comma-separated list of polynomials (for a proof line)."""
    return ", ".join(short(r, 80) for r in relations)


@dataclass(frozen=True)
class Algebraic:
    """An expression after a substitution, with the variables and relations introduced.

    ``symbols`` maps each replaced object (an angle, or a radicand) to its new variable(s);
    ``relations`` are polynomials that vanish (``c**2 + s**2 - 1``, ``w**2 - radicand``).
    """

    expr: sp.Expr
    symbols: dict = field(default_factory=dict)
    relations: tuple = ()

    def describe(self) -> str:
        parts = []
        for key, val in self.symbols.items():
            vals = val if isinstance(val, tuple) else (val,)
            parts.append(f"{short(key, 60)} -> {', '.join(map(str, vals))}")
        return "; ".join(parts)


def _exprs(values, what):
    """A sequence of SymPy expressions (each through :func:`sqk_symbolic.inputs.as_expr`)."""
    if isinstance(values, (str, bytes, dict)) or not hasattr(values, "__iter__"):
        raise ValueError(f"{what} must be a sequence of SymPy expressions, got {values!r:.60}")
    return tuple(as_expr(v, f"an element of {what}") for v in values)


def _symbols(values, what):
    """A sequence of SymPy symbols (polynomial generators)."""
    if isinstance(values, (str, bytes, dict)) or not hasattr(values, "__iter__"):
        raise ValueError(f"{what} must be a sequence of sympy.Symbol, got {values!r:.60}")
    out = tuple(values)
    for v in out:
        if not isinstance(v, sp.Symbol):
            raise ValueError(f"{what} must be a sequence of sympy.Symbol, got {v!r:.60}")
    return out


def _names(names, angles):
    if names is None:
        return [_name_of(t) for t in angles]
    if isinstance(names, (str, bytes)) or not hasattr(names, "__iter__"):
        raise ValueError(f"names must be a sequence of identifiers, got {names!r:.60}")
    names = list(names)
    for n in names:
        if not (isinstance(n, str) and n.isidentifier()):
            raise ValueError(f"names must be identifiers, got {n!r:.60}")
    return names


def _name_of(angle) -> str:
    if isinstance(angle, sp.Symbol):
        return angle.name
    return "".join(ch for ch in sp.sstr(angle) if ch.isalnum()) or "x"


def trig_to_algebraic(expr, angles, names=None, *, expand=True) -> Algebraic:
    """Replace sin, cos, tan, cot of each angle in ``angles`` by algebraic variables.

    ``angles`` are SymPy expressions (symbols such as ``alpha``, or ``a*sqrt(K)``);
    ``names`` optional base names (default: the symbol name).  ``sin(angle)`` becomes
    ``s_<name>``, ``cos(angle)`` becomes ``c_<name>``; multiples such as ``sin(2*angle)`` are
    expanded first when ``expand`` is true.  Returns an :class:`Algebraic` whose relations
    are ``c**2 + s**2 - 1`` for every angle.

    >>> import sympy as sp
    >>> a = sp.Symbol("a")
    >>> trig_to_algebraic(sp.tan(a) * sp.cos(a), [a]).expr
    s_a
    """
    expr = as_expr(expr, "expr")
    angles = _exprs(angles, "angles")
    names = _names(names, angles)
    if expand:
        expr = sp.expand_trig(expr)
    symbols, rels = {}, []
    for angle, name in zip(angles, names):
        c, s = sp.symbols(f"c_{name} s_{name}", real=True)
        expr = expr.subs({sp.tan(angle): s / c, sp.cot(angle): c / s,
                          sp.sec(angle): 1 / c, sp.csc(angle): 1 / s})
        expr = expr.subs({sp.sin(angle): s, sp.cos(angle): c})
        symbols[angle] = (c, s)
        rels.append(c**2 + s**2 - 1)
    return Algebraic(expr, symbols, tuple(rels))


def half_angle(expr, angles, names=None) -> Algebraic:
    """Tangent half-angle substitution: ``t = tan(angle/2)``, so
    ``sin(angle) = 2t/(1+t**2)``, ``cos(angle) = (1-t**2)/(1+t**2)`` (no relation needed).

    Valid for angles in (-pi, pi); tan(angle/2) itself is replaced by ``t`` too.

    >>> import sympy as sp
    >>> a = sp.Symbol("a")
    >>> sp.simplify(half_angle(sp.sin(a)**2 + sp.cos(a)**2, [a]).expr)
    1
    """
    expr = sp.expand_trig(as_expr(expr, "expr"))
    angles = _exprs(angles, "angles")
    names = _names(names, angles)
    symbols = {}
    for angle, name in zip(angles, names):
        t = sp.Symbol(f"t_{name}", real=True)
        expr = expr.subs({sp.tan(angle / 2): t})
        expr = expr.subs({sp.tan(angle): 2 * t / (1 - t**2), sp.cot(angle): (1 - t**2) / (2 * t),
                          sp.sin(angle): 2 * t / (1 + t**2), sp.cos(angle): (1 - t**2) / (1 + t**2)})
        symbols[angle] = t
    return Algebraic(expr, symbols, ())


def sqrt_as_variable(expr, radicand, name="w") -> Algebraic:
    """Replace ``sqrt(radicand)`` (and its odd powers) in ``expr`` by a new variable ``w``.

    Returns an :class:`Algebraic` with the relation ``w**2 - radicand``.  Whether
    ``w >= 0`` matters is left to the caller (reduction modulo ``w**2 - radicand`` proves
    an identity for *both* signs of the root only if the remainder is zero).

    >>> import sympy as sp
    >>> x = sp.Symbol("x")
    >>> alg = sqrt_as_variable(sp.sqrt(1 - x**2)**3 + x, 1 - x**2, "r")
    >>> alg.expr, alg.relations
    (r**3 + x, (r**2 + x**2 - 1,))
    """
    expr = as_expr(expr, "expr")
    radicand = as_expr(radicand, "radicand")
    if isinstance(name, str):
        if not name.isidentifier():
            raise ValueError(f"name must be an identifier (the new variable), got {name!r:.60}")
        w = sp.Symbol(name, real=True)
    elif isinstance(name, sp.Symbol):
        w = name
    else:
        raise ValueError(f"name must be an identifier or a sympy.Symbol, got {name!r:.60}")

    def is_root_power(e):
        return (isinstance(e, sp.Pow) and e.exp.is_Rational and e.exp.q == 2
                and sp.expand(e.base - radicand) == 0)

    def root_power(e):
        return w ** (e.exp.p)

    out = expr.replace(is_root_power, root_power)
    return Algebraic(out, {radicand: w}, (sp.expand(w**2 - radicand),))


@dataclass(frozen=True)
class Reduction:
    """Result of :func:`reduce_to_zero`.

    ``is_zero`` is True when the numerator's remainder modulo the relations is 0: then the
    numerator is a polynomial combination of the relations (an exact certificate).  When
    ``groebner`` is True the remainder was computed modulo a Groebner basis, so a nonzero
    remainder proves the numerator is *not* in the ideal.
    """

    is_zero: bool
    remainder: sp.Expr
    numerator_terms: int
    denominator: sp.Expr
    relations: tuple
    gens: tuple
    groebner: bool

    def describe(self, relations_label: str | None = None) -> str:
        """One proof line; ``relations_label`` replaces the printed list of relations."""
        mod = relations_label or (relations_text(self.relations) if self.relations else "(no relations)")
        basis = " (Groebner basis)" if self.groebner else ""
        if self.is_zero and self.numerator_terms == 0:
            return "numerator is identically 0 after expansion (no relation needed)"
        if self.is_zero:
            return (f"numerator ({self.numerator_terms} terms) reduces to 0 modulo{basis} {mod}")
        return (f"numerator ({self.numerator_terms} terms) leaves remainder "
                f"{short(self.remainder, 120)} modulo{basis} {mod}")

    def __bool__(self):
        return self.is_zero


def _leading_coprime(polys, gens):
    """True when the lex leading monomials are pairwise coprime (Buchberger's first
    criterion): the relations are then already a Groebner basis."""
    lms = []
    for p in polys:
        lm = max(sp.Poly(p, *gens).monoms())          # lex order: tuples compare lexicographically
        lms.append(lm)
    for i in range(len(lms)):
        for j in range(i + 1, len(lms)):
            if any(u and v for u, v in zip(lms[i], lms[j])):
                return False
    return True


def reduce_to_zero(expr, relations=(), gens=None, *, allow_groebner=True) -> Reduction:
    """Decide whether ``expr`` vanishes modulo polynomial ``relations``.

    The numerator of ``together(expr)`` is expanded and reduced (``sympy.reduced``, lex
    order on ``gens``) modulo ``relations``.  ``gens`` defaults to all free symbols, sorted
    by name; put the variables of the relations first (e.g. roots ``w``, then sines ``s_X``)
    so that each relation's leading monomial is the square of its own variable.  If the
    remainder is nonzero and the relations are not known to be a Groebner basis, a Groebner
    basis is computed (``allow_groebner``) and the reduction repeated, so the answer is then
    decisive.  The denominator is returned; it must be nonzero on the domain (the caller
    states why).
    """
    expr = as_expr(expr, "expr")
    num, den = sp.fraction(sp.together(expr))
    num = sp.expand(num)
    relations = tuple(sp.expand(r) for r in _exprs(relations, "relations"))
    if gens is None:
        syms = set(num.free_symbols)
        for r in relations:
            syms |= r.free_symbols
        gens = sorted(syms, key=lambda s: s.name)
    gens = _symbols(gens, "gens")
    nterms = len(sp.Add.make_args(num))
    if num == 0:
        return Reduction(True, sp.Integer(0), 0, den, relations, gens, False)
    if not relations:
        return Reduction(False, num, nterms, den, relations, gens, True)
    is_gb = _leading_coprime(relations, gens)
    _, rem = sp.reduced(num, list(relations), *gens, order="lex")
    rem = sp.expand(rem)
    if rem == 0 or is_gb or not allow_groebner:
        return Reduction(rem == 0, rem, nterms, den, relations, gens, is_gb)
    G = sp.groebner(list(relations), *gens, order="lex")
    _, rem = G.reduce(num)
    rem = sp.expand(rem)
    return Reduction(rem == 0, rem, nterms, den, relations, gens, True)
