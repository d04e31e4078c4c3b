"""Parameters and feasible domain of one slit for the exact closed forms (SM Sec. II).

Validation of a slit (a, b, c, d, K) and of x = cos(alpha), in the order and style of the
numeric layer (``numeric.slits.slit.Slit``), when decidable (numbers, not symbols): K >= 0;
every side > 0; closure a + b = c + d (exactly; floats to ``SNAP_ULPS`` ulps); every side
< pi/sqrt(K) and (a + b) sqrt(K) < pi; x in the feasible domain [x_lo, 1]
(:func:`slit_domain`): x_lo = 1 - U, U = min(2, 2 s_B s_C/(s_A s_D)) (plane: 2bc/(ad)),
alpha = pi or gamma = pi at x_lo, the compact state at x = 1.  Arguments are converted by
:func:`sqk_symbolic.inputs.as_exact` (text only through the safe grammar).  Used by
:mod:`sqk_symbolic.loop`, which re-exports :func:`slit_domain`.

>>> slit_domain(2, 1, 1, 2, 0)
(1/2, 1)
"""
from __future__ import annotations

from functools import lru_cache

import mpmath
import sympy as sp

from numeric.input.precision import result, to_ctx, working

from .inputs import SNAP_ULPS, as_exact, is_inexact
from .void import SYMBOLS

__all__ = ["slit_domain"]

_TOL = sp.Float("1e-40", 50)
_MARGIN = mpmath.mpf("1e-40")
_SMALL = 1e-6
_S = SYMBOLS
_SIDE_RANGE = "(0, pi/sqrt(K)) with a + b = c + d < pi/sqrt(K)"


def _finite(expr, what):
    """Reject nan and infinities in an (already converted) SymPy value with a ValueError."""
    if expr.has(sp.nan, sp.zoo, sp.oo, -sp.oo):
        raise ValueError(f"{what} must be a finite real number, got {expr}")
    return expr


def _sign(expr, what):
    """Sign of a real number expression (+1, -1, 0 if |value| < 1e-40), None if symbolic."""
    expr = _finite(expr, what)
    if not expr.is_number:
        return None
    v = sp.N(expr, 60)
    re, im = v.as_real_imag()
    if abs(im) > _TOL * (1 + abs(re)):
        raise ValueError(f"{what} must be real, got {expr}")
    if abs(re) < _TOL:
        return 0
    return 1 if re > 0 else -1


def _show(v, n=15):
    """A value for an error message: exact numbers as they are, others to ``n`` digits."""
    if v.is_Rational or not v.is_number:
        return str(v)
    return str(sp.N(v, n))


def _params(a, b, c, d, K):
    vals = [as_exact(v, f"side {n}", _SIDE_RANGE) for n, v in zip("abcd", (a, b, c, d))]
    Kv = as_exact(K, "K", "[0, inf) (sphere K > 0, plane K = 0)")
    return _params_cached(*vals, Kv)


@lru_cache(maxsize=256)
def _params_cached(a, b, c, d, K):
    return _Params(a, b, c, d, K)


def _exact_value(v):
    """Floats replaced by their exact binary values (Rationals)."""
    return v.xreplace({f: sp.Rational(f) for f in v.atoms(sp.Float)})


def _check_closure(a, b, c, d):
    """a + b = c + d: exactly for exact input; within SNAP_ULPS ulps of a + b for floats."""
    gap = a + b - c - d       # no simplify: a numeric gap is decided by evaluation below
    if not gap.is_number or gap.is_zero:
        return
    inexact = is_inexact(a, b, c, d)
    scale = abs(sp.N(a + b, 20))
    tol = _TOL * scale
    if inexact:
        prec = min(f._prec for v in (a, b, c, d) for f in v.atoms(sp.Float))
        tol = max(tol, SNAP_ULPS * sp.Float(2, 30) ** (1 - prec) * scale)
        gap = sum((_exact_value(v) for v in (a, b)), sp.Integer(0)) - _exact_value(c) - _exact_value(d)
    if (gap.is_Rational and not inexact) or abs(sp.N(gap, 60)) > tol:
        raise ValueError("slit sides must satisfy the closure a + b = c + d (allowed: exactly, "
                         f"or within {SNAP_ULPS} ulps for float input), got a + b - c - d = "
                         f"{sp.N(gap, 6)}")


class _Params:
    """Validated parameters of one slit and their trigonometric values.

    Checks, when decidable (numbers, not symbols), in the order and style of the numeric
    layer (:class:`numeric.slits.slit.Slit`): K >= 0; every side > 0; a + b = c + d;
    every side < pi/sqrt(K) and (a + b) sqrt(K) < pi (K > 0).
    """

    def __init__(self, a, b, c, d, K):
        s = _exact_sign(K, "K")          # exact for Rational/Float: K = 10**-50 is a sphere
        if s is not None and s < 0:
            raise ValueError(f"K must be >= 0 (sphere K > 0, plane K = 0), got K = {_show(K)}")
        self.planar = bool(K.is_number and K.is_zero)
        if s == 0 and not self.planar:
            raise ValueError(f"K = {K} is too close to 0 to decide between plane and sphere; "
                             "pass K = 0 exactly for the plane")
        rk = sp.sqrt(K)
        for name, v in zip("abcd", (a, b, c, d)):
            if _exact_sign(v, name) not in (None, 1):
                raise ValueError(f"side {name} must be > 0 (a positive length), got {name} = {_show(v)}")
            if not self.planar and _sign(sp.pi - v * rk, name) not in (None, 1):
                raise ValueError(f"side {name} must be < pi/sqrt(K) = {_show(sp.pi / rk, 8)}, "
                                 f"got {name} = {_show(v)}, K = {_show(K)}")
        _check_closure(a, b, c, d)
        if not self.planar and _sign(sp.pi - (a + b) * rk, "a + b") not in (None, 1):
            raise ValueError(f"a + b must be < pi/sqrt(K) = {_show(sp.pi / rk, 8)}, got a + b = "
                             f"{_show(a + b, 8)} (a convex spherical quadrilateral has perimeter "
                             "2(a+b) < 2 pi/sqrt(K)); allowed side lengths: 0 < a, b, c, d, "
                             "a + b = c + d < pi/sqrt(K)")
        self.lengths = (a, b, c, d)
        self.K = K
        self.numeric = all(v.is_number for v in (a, b, c, d, K))
        A, B, C, D = (v * rk for v in (a, b, c, d))
        self.scaled = (a, b, c, d) if self.planar else (A, B, C, D)
        self.trig = {_S["cA"]: sp.cos(A), _S["sA"]: sp.sin(A), _S["cB"]: sp.cos(B), _S["sB"]: sp.sin(B),
                     _S["cC"]: sp.cos(C), _S["sC"]: sp.sin(C), _S["cD"]: sp.cos(D), _S["sD"]: sp.sin(D)}
        # all scaled lengths tiny (K l^2 -> 0): SymPy's evalf of the explicit radical forms
        # loses every digit to cancellation at low requested precision (A ~ 1e-14 already
        # wrong at evalf(5)), so such values are returned unevaluated with adaptive evalf
        self.small = bool(self.numeric and not self.planar
                          and max(abs(sp.N(v, 20)) for v in (A, B, C, D)) < _SMALL)
        self.a_eq_d = _sign(a - d, "a - d") == 0 if (a - d).is_number else False
        self.a_d_eq_b_c = (_sign(a + d - b - c, "a + d - b - c") == 0) if (a + d - b - c).is_number else False

    def ce(self, x):
        t = self.trig
        return t[_S["cA"]] * t[_S["cD"]] + t[_S["sA"]] * t[_S["sD"]] * x

    def cos_BC(self):
        t = self.trig
        return t[_S["cB"]] * t[_S["cC"]] - t[_S["sB"]] * t[_S["sC"]]

    def p_m(self):
        """(p, m) = (s_A s_D, s_B s_C) (plane: (a d, b c)): the root end of the domain is
        gamma = pi at x = 1 - 2m/p when m < p, alpha = pi at x = -1 otherwise."""
        if self.planar:
            a, b, c, d = self.lengths
            return a * d, b * c
        t = self.trig
        return t[_S["sA"]] * t[_S["sD"]], t[_S["sB"]] * t[_S["sC"]]

    @property
    def x_lo(self):
        """Exact lower end of the feasible domain [x_lo, 1] (sp.Max(-1, ...) if symbolic)."""
        p, m = self.p_m()
        root = 1 - 2 * m / p
        if not self.numeric:
            return sp.Max(-1, root)
        if self.a_d_eq_b_c or _sign(m - p, "m - p") != -1:
            return sp.Integer(-1)
        return root

    def domain_text(self):
        return f"[{_show(self.x_lo)}, 1]" if self.numeric else "[-1, 1]"

    def describe(self):
        return f"(a, b, c, d) = ({', '.join(_show(v, 8) for v in self.lengths)}), K = {_show(self.K, 8)}"


def slit_domain(a, b, c, d, K):
    """Feasible domain ``(x_lo, 1)`` of x = cos(alpha), exact SymPy numbers (closed interval).

    x_lo = 1 - U, U = min(2, 2 s_B s_C/(s_A s_D)) with s_X = sin(X sqrt K) (plane: 2bc/(ad)):
    at x_lo either alpha = pi (U = 2) or gamma = pi; at x = 1 the void is compact (the
    feasible domain of :meth:`numeric.slits.slit.Slit.domain`).  Moebius slits (a = c,
    b = d) have U = 2.  For symbolic sides x_lo is ``Max(-1, 1 - 2 s_B s_C/(s_A s_D))``.

    >>> slit_domain(1, 2, 2, 1, 0)
    (-1, 1)
    >>> slit_domain(2, 1, 1, 2, 0)
    (1/2, 1)
    """
    P = _params(a, b, c, d, K)
    return P.x_lo, sp.Integer(1)


def _gamma_margin(P, x, dps=50):
    """(ce - cos(B + C)) / (2 s_B s_C) = 1 - s_A s_D (1 - x)/(2 s_B s_C), without cancellation:
    < 0 means no void (gamma > pi), 0 means gamma = pi (a + b = c + d used)."""
    with working(dps) as ctx:
        xv = to_ctx(ctx, x)
        A, B, C, D = (to_ctx(ctx, v) for v in P.scaled)
        if P.planar:      # ((b + c)^2 - e^2)/(4 b c) = 1 - a d (1 - x)/(2 b c)
            return result(1 - A * D * (1 - xv) / (2 * B * C), dps)
        val = 1 - ctx.sin(A) * ctx.sin(D) * (1 - xv) / (2 * ctx.sin(B) * ctx.sin(C))
        return result(val, dps)


def _exact_sign(v, what="x"):
    """Sign of a Rational/Float exactly, else via :func:`_sign`."""
    v = _finite(v, what)
    if v.is_Rational or v.is_Float:
        return int(bool(v > 0)) - int(bool(v < 0))
    return _sign(v, what)


def _outside(P, x, why):
    return ValueError(f"x = cos(alpha) = {_show(x)} outside the feasible domain {P.domain_text()} "
                      f"of the slit {P.describe()} ({why})")


def _check_x(P, x, evaluate=False):
    """Domain of a numeric x = cos(alpha) (already a SymPy value); returns x.  ``evaluate``:
    compare a 50-digit value of x (for x built from unevaluated functions)."""
    if not x.is_number:
        return x
    xv = sp.N(x, 50) if evaluate else x
    if _exact_sign(xv - 1) == 1 or _exact_sign(xv + 1) == -1:
        raise _outside(P, xv, "x = cos(alpha) must lie in [-1, 1]")
    if P.numeric and _gamma_margin(P, xv) < -_MARGIN:
        raise _outside(P, xv, "no convex void there: the diagonal X1X2 would be longer than "
                       "b + c, gamma > pi; the feasible range is cos(e sqrt K) >= cos((b + c) sqrt K)")
    return x


def _as_x(x, what="x = cos(alpha)"):
    return as_exact(x, what, "the feasible domain [x_lo, 1] of the slit (see slit_domain)")


def _is(x, value):
    """x is exactly the number ``value`` (structurally; no simplification of large trees)."""
    return x.is_number and x == value
