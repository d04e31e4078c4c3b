"""Exact closed forms of a slit and of the loop function (SymPy expressions).

All functions return SymPy expressions, exact for exact input (``sympy.pi/7``,
``Rational(1, 3)``), so ``.evalf(n)`` gives any number of digits; symbols are accepted too.
The formulas are the derived templates of :func:`sqk_symbolic.slit.closed_forms`
(proof lemma ``slit``):

* :func:`gbar` -- cos(beta) as a function of x = cos(alpha)                     (sp-cos-1)
* :func:`gbar_prime` -- d cos(beta)/d cos(alpha)                            (eq:supp-sp-dg)
* :func:`gbar_second` -- second derivative, kbar_g times the bracket       (eq:supp-sp-ddg)
* :func:`loop_function` -- g = g1 o g2 o g3 o g4 with g_i(y) = gbar_i(-y)   (eq:supp-sp-gi)

Conventions (package notation): a = |F2X1|, b = |X1F1|, c = |F1X2|, d = |X2F2| with
a + b = c + d, lengths in (0, pi/sqrt(K)), K > 0.  These are the *spherical* forms: K = 0
(the planar limit) is rejected with ``ValueError``; use the planar forms (SM Sec. V, numeric
layer) for flat sheets.

Checks made when decidable (numeric arguments): K > 0; 0 < length*sqrt(K) < pi;
a + b = c + d (exactly for exact input, to 1e-12 relative for inexact floats); for numeric x,
-1 <= x <= 1 and the void exists (cos(e sqrt K) >= cos((b + c) sqrt K), i.e. gamma <= pi).
Symbolic arguments are assumed to satisfy these.

At the compact state x = 1 (alpha = 0, beta = pi) the closed forms are 0/0; there the
functions use the factorised form G2 = sin A sin D (1 - x)(cos(e sqrt K) - cos(B + C))
(valid because a + b = c + d), which makes gbar analytic at x = 1, and differentiate it
exactly.  At x = -1 (alpha = pi) gbar' is unbounded unless a + d = b + c (then the second
compact state beta = 0 is reached and the form is rational); likewise at gamma = pi.

>>> import sympy as sp
>>> gbar(1, 2, 2, 1, 1, sp.Rational(1, 3)).evalf(20)
-0.64460465962003484296
>>> gbar(1, 2, 2, 1, 1, 1)
-1
"""
from __future__ import annotations

from functools import lru_cache

import sympy as sp

from . import slit as _slit

__all__ = ["gbar", "gbar_prime", "gbar_second", "loop_function"]

_TOL = sp.Float("1e-40", 50)
_FLOAT_TOL = 1e-12
_S = _slit.SYMBOLS


def _sign(expr, what):
    """Sign of a real number expression (+1, -1, 0 if |value| < 1e-40), None if symbolic."""
    expr = sp.sympify(expr)
    if not expr.is_number:
        return None
    v = sp.N(expr, 60)
    re, im = v.as_real_imag()
    if abs(im) > _TOL * (1 + abs(re)):
        raise ValueError(f"{what} must be real, got {expr}")
    if abs(re) < _TOL:
        return 0
    return 1 if re > 0 else -1


def _has_float(*vals):
    return any(v.has(sp.Float) for v in vals)


class _Params:
    """Validated parameters of one slit and their trigonometric values."""

    def __init__(self, a, b, c, d, K):
        a, b, c, d, K = (sp.sympify(v) for v in (a, b, c, d, K))
        s = _sign(K, "K")
        if s is not None and s <= 0:
            raise ValueError(f"K must be > 0 for the spherical closed forms, got K = {K} "
                             "(K = 0 is the planar limit: use the planar forms of SM Sec. V)")
        rk = sp.sqrt(K)
        for name, v in zip("abcd", (a, b, c, d)):
            if _sign(v, name) not in (None, 1):
                raise ValueError(f"side length {name} must be > 0, got {v}")
            if _sign(sp.pi - v * rk, name) not in (None, 1):
                raise ValueError(f"side length {name} must be < pi/sqrt(K), got {name} = {v}, K = {K}")
        gap = sp.simplify(a + b - c - d)
        if gap.is_number and gap != 0:
            tol = _FLOAT_TOL * sp.N(abs(a + b) + 1, 20) if _has_float(a, b, c, d) else _TOL
            if abs(sp.N(gap, 60)) > tol:
                raise ValueError(f"slit sides must satisfy a + b = c + d, got a + b - c - d = {sp.N(gap, 15)}")
        self.lengths = (a, b, c, d)
        self.K = K
        A, B, C, D = (v * rk for v in (a, b, c, d))
        self.scaled = (A, B, C, D)
        self.trig = {_S["cA"]: sp.cos(A), _S["sA"]: sp.sin(A), _S["cB"]: sp.cos(B), _S["sB"]: sp.sin(B),
                     _S["cC"]: sp.cos(C), _S["sC"]: sp.sin(C), _S["cD"]: sp.cos(D), _S["sD"]: sp.sin(D)}
        self.a_eq_d = _sign(a - d, "a - d") == 0 if (a - d).is_number else False
        self.a_d_eq_b_c = (_sign(a + d - b - c, "a + d - b - c") == 0) if (a + d - b - c).is_number else False

    def ce(self, x):
        t = self.trig
        return t[_S["cA"]] * t[_S["cD"]] + t[_S["sA"]] * t[_S["sD"]] * x

    def cos_BC(self):
        t = self.trig
        return t[_S["cB"]] * t[_S["cC"]] - t[_S["sB"]] * t[_S["sC"]]


def _check_x(P, x):
    """Domain of a numeric x = cos(alpha); returns the sympified x."""
    x = sp.sympify(x)
    if not x.is_number:
        return x
    if _sign(x - 1, "x") == 1 or _sign(x + 1, "x") == -1:
        raise ValueError(f"x = cos(alpha) must lie in [-1, 1], got {x}")
    if _sign(P.ce(x) - P.cos_BC(), "x") == -1:
        raise ValueError(
            f"no convex void at x = cos(alpha) = {sp.N(x, 15)}: the diagonal X1X2 would be longer "
            f"than b + c (gamma > pi); the feasible range is cos(e sqrt K) >= cos((b + c) sqrt K)")
    return x


def _is(x, value):
    return x.is_number and _sign(x - value, "x") == 0 and sp.simplify(x - value) == 0


def _template(name, P, x):
    f = _slit.closed_forms()
    subs = dict(P.trig)
    G2 = f["G2"].xreplace(P.trig).xreplace({_S["x"]: x})
    subs.update({_S["x"]: x, _S["r"]: sp.sqrt(1 - x**2), _S["W"]: sp.sqrt(G2)})
    return f[name].xreplace(subs)


def _regular(P, t, end):
    """gbar in a form analytic at x = end (+1 or -1), as an expression in the symbol t."""
    tr = P.trig
    cA, sA, cB, sB = tr[_S["cA"]], tr[_S["sA"]], tr[_S["cB"]], tr[_S["sB"]]
    cC, cD, sD = tr[_S["cC"]], tr[_S["cD"]], tr[_S["sD"]]
    ce = cA * cD + sA * sD * t
    N = (cC - cB * ce) * (cD - cA * ce)
    if end == 1 and P.a_eq_d:
        # a = d, b = c: 1 - ce = sin^2 A (1 - t) cancels (step slit.compact)
        return (cA * cB * sA * (1 - t) - sp.sqrt((1 + t) * (ce - P.cos_BC()))) / (sB * (1 + ce))
    if end == 1:
        # r W = (1 - t) sqrt(sA sD (1 + t)(ce - cos(B + C)))  (G2 factorised, a + b = c + d)
        rw = (1 - t) * sp.sqrt(sA * sD * (1 + t) * (ce - P.cos_BC()))
        return (N - sA * sD * rw) / (sA * sB * (1 - ce**2))
    # end == -1 with a + d = b + c: ce - cos(B + C) = sA sD (1 + t), so r W = sA sD (1 - t^2)
    return (N - sA**2 * sD**2 * (1 - t**2)) / (sA * sB * (1 - ce**2))


def _endpoint(P, x, order):
    """Exact value of the order-th derivative at x = +-1, or None if x is not an endpoint."""
    if not x.is_number:
        return None
    for end in (1, -1):
        if _is(x, end):
            if end == 1 and order == 0:
                return sp.Integer(-1)                  # compact state, step slit.compact
            if end == -1 and not P.a_d_eq_b_c:
                if order == 0:
                    return None                         # the template is regular here
                raise ValueError("gbar' and gbar'' are unbounded at x = cos(alpha) = -1 (alpha = pi) "
                                 "unless a + d = b + c")
            t = sp.Dummy("t")
            expr = _regular(P, t, end)
            return sp.diff(expr, t, order).subs(t, end)
    return None


def _check_gamma(P, x):
    if x.is_number:
        G2 = _slit.closed_forms()["G2"].xreplace(P.trig).xreplace({_S["x"]: x})
        if _sign(G2, "G2") == 0:
            raise ValueError(f"gbar' and gbar'' are unbounded at x = {sp.N(x, 15)} where gamma = pi "
                             "(upper end of the feasible range)")


def gbar(a, b, c, d, K, x):
    """cos(beta) as a function of x = cos(alpha) (sp-cos-1, eq:cb).

    gbar(x) = [(c_C - c_B ce)(c_D - c_A ce) - s_A s_D sqrt(1 - x^2) sqrt(G2)] / (s_A s_B (1 - ce^2)),
    ce = c_A c_D + s_A s_D x,  G2 = 1 - c_B^2 - c_C^2 - ce^2 + 2 c_B c_C ce,
    with c_A = cos(a sqrt K), s_A = sin(a sqrt K), ...  gbar(1) = -1 exactly (undeployed state).

    >>> import sympy as sp
    >>> round(float(gbar(1, 2, 2, 1, sp.Rational(1, 4), 0)), 12)
    -0.155604829413
    """
    P = _Params(a, b, c, d, K)
    x = _check_x(P, x)
    end = _endpoint(P, x, 0)
    if end is not None:
        return end
    return _template("gbar", P, x)


def gbar_prime(a, b, c, d, K, x):
    """d cos(beta)/d cos(alpha) = -sin(D) sin(beta) sin(delta)/(sin(B) sin(alpha) sin(gamma))
    (eq:supp-sp-dg), with the sines written through x (step slit.dbeta).  Negative inside the
    feasible range; exact limit at the compact state x = 1.

    >>> import sympy as sp
    >>> round(float(gbar_prime(1, 2, 2, 1, sp.Rational(1, 4), 0)), 12)
    -0.822002034017
    """
    P = _Params(a, b, c, d, K)
    x = _check_x(P, x)
    end = _endpoint(P, x, 1)
    if end is not None:
        return end
    _check_gamma(P, x)
    return _template("gbar_prime", P, x)


def gbar_second(a, b, c, d, K, x):
    """d^2 cos(beta)/d cos(alpha)^2 = kbar_g * [bracket] (eq:supp-sp-ddg, eq:kgbar), the
    sines and cosines of beta, gamma, delta written through x; exact limit at x = 1."""
    P = _Params(a, b, c, d, K)
    x = _check_x(P, x)
    end = _endpoint(P, x, 2)
    if end is not None:
        return end
    _check_gamma(P, x)
    return _template("gbar_second", P, x)


def loop_function(slits, K, x):
    """Loop function g = g1 o g2 o g3 o g4 at x = cos(beta_1) (eq:sp-comp, eq:supp-sp-gi).

    ``slits`` is a sequence of four (a, b, c, d) tuples (slits C_1..C_4 of a 3x3
    tessellation; any nonempty sequence is accepted), g_i(y) = gbar(-y; a_i, b_i, c_i, d_i, K),
    applied as x -> g4(x) -> g3 -> g2 -> g1.  Raises ``ValueError`` when an intermediate angle
    leaves the feasible range.  g(-1) = -1 exactly.

    >>> import sympy as sp
    >>> s = [(1, 2, 2, 1)] * 4
    >>> loop_function(s, sp.Rational(1, 4), -1)
    -1
    """
    slits = list(slits)
    if not slits:
        raise ValueError("loop_function needs at least one slit (four for a 3x3 tessellation)")
    y = sp.sympify(x)
    for k, sl in enumerate(reversed(slits)):
        if len(sl) != 4:
            raise ValueError(f"each slit is a tuple (a, b, c, d), got {sl!r}")
        try:
            y = gbar(*sl, K, -y)
        except ValueError as exc:
            raise ValueError(f"slit C_{len(slits) - k}: {exc}") from None
    return y
