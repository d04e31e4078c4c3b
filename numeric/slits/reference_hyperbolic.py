"""A slit on a sheet of constant negative curvature K < 0, built from hyperboloid vectors.

Nothing here uses a closed form.  On the hyperboloid model of curvature -1 (Minkowski space
with ``<p, q> = p0 q0 + p1 q1 - p2 q2``, points with ``<p, p> = -1``, ``p2 > 0``; lengths
of a sheet of curvature K are scaled by ``sqrt(-K)``, angles are unchanged) the void
F2 X1 F1 X2 (SM Fig. S2, side notation of :mod:`numeric.slits.reference`) is *placed*:

* F2 = (0, 0, 1);
* X1 at distance a from F2 along the direction of angle 0: ``(sinh a, 0, cosh a)``;
* X2 at distance d along the direction of angle alpha: ``(sinh d cos alpha, sinh d sin alpha,
  cosh d)``;
* F1 at distance b from X1 and c from X2 on the far side of the geodesic X1 X2 (the convex
  void): ``F1 = u X1 + v X2 + w N`` with ``N = J (X1 x X2)`` (``J = diag(1, 1, -1)``, so
  ``<N, P> = det[X1, X2, P]``), ``u, v`` from the Gram system ``<F1, X1> = -cosh b``,
  ``<F1, X2> = -cosh c`` and ``w`` from ``<F1, F1> = -1``;

and its angle at X1 is *measured* between the tangent parts ``Q + <Q, X1> X1`` of F2 and F1:
``cos(beta) = (<F2, F1> + cosh a cosh b) / (sinh a sinh b)``.  ``gbar(x)`` is cos(beta) as a
function of ``x = cos(alpha)``, with ``sin(alpha) = sqrt(1 - x^2)``.

The construction is written once against a small backend (``cosh``, ``sinh``, ``sqrt`` and
the arithmetic of its numbers) and run on

* mpmath numbers in a private context (:func:`hyperbolic_gbar`, any digits), and
* python-flint ``arb_series`` in x, whose coefficients are balls that contain the exact
  Taylor coefficients (:func:`enclose_hyperbolic_gbar`: certified gbar, gbar', gbar'' at
  rational data; the sign of w and of the discriminant must be decided by the balls, else
  the precision is raised).
"""
from __future__ import annotations

import random
from fractions import Fraction

import mpmath

from numeric.input.numbers import exact_number, real_input_mp
from numeric.input.precision import check_dps, result, working

__all__ = ["hyperbolic_points", "hyperbolic_gbar", "enclose_hyperbolic_gbar",
           "enclose_hyperbolic_turns", "convex_voids", "HyperbolicDomainError"]

_NAMES = ("side a", "side b", "side c", "side d")


class HyperbolicDomainError(ValueError):
    """No convex void with these sides at this opening (the discriminant is negative)."""


def _mdot(p, q):
    return p[0] * q[0] + p[1] * q[1] - p[2] * q[2]


def _det(p, q, r):
    return (p[0] * (q[1] * r[2] - q[2] * r[1]) - p[1] * (q[0] * r[2] - q[2] * r[0])
            + p[2] * (q[0] * r[1] - q[1] * r[0]))


def _construct(A, B, C, D, x, sin_alpha, cosh, sinh, sqrt, sign):
    """F2, X1, F1, X2 on the hyperboloid for scaled sides A..D and x = cos(alpha); ``sign(v)``
    returns +1 or -1 (or raises when undecidable); returns the points and cos(beta)."""
    zero = x * 0
    F2 = (zero, zero, zero + 1)
    X1 = (sinh(A) + zero, zero, cosh(A) + zero)
    X2 = (sinh(D) * x, sinh(D) * sin_alpha, cosh(D) + zero)
    g = _mdot(X1, X2)                              # -cosh(diagonal)
    cB, cC = cosh(B), cosh(C)
    u = (cB + g * cC) / (1 - g * g)
    v = g * u + cC
    P = tuple(u * X1[k] + v * X2[k] for k in range(3))
    cr = (X1[1] * X2[2] - X1[2] * X2[1], X1[2] * X2[0] - X1[0] * X2[2],
          X1[0] * X2[1] - X1[1] * X2[0])
    N = (cr[0], cr[1], -cr[2])
    disc = (-1 - _mdot(P, P)) / _mdot(N, N)        # w^2
    if sign(disc) < 0:
        raise HyperbolicDomainError("no convex void with these sides at this alpha")
    w = sqrt(disc)
    if sign(_det(X1, X2, F2)) > 0:                 # F1 on the far side of the geodesic X1 X2
        w = -w
    F1 = tuple(P[k] + w * N[k] for k in range(3))
    cos_beta = (_mdot(F2, F1) + cosh(A) * cB) / (sinh(A) * sinh(B))
    return (F2, X1, F1, X2), cos_beta


def _check_sides(ctx, a, b, c, d, K):
    sides = [real_input_mp(ctx, v, n, "(0, inf)") for v, n in zip((a, b, c, d), _NAMES)]
    Kv = real_input_mp(ctx, K, "curvature K", "(-inf, 0)")
    if not Kv < 0:
        raise ValueError(f"curvature K must be negative (a hyperbolic sheet), got {K!r}")
    for s, n in zip(sides, _NAMES):
        if not s > 0:
            raise ValueError(f"{n} must be positive, got {mpmath.nstr(s, 15)}")
    return sides, Kv


def _extra_bits(ctx, scaled):
    """Bits lost to cancellation for small scaled sides: cosh(A) - 1 ~ A^2 / 2, and w^2 is a
    ratio of two quantities of order (A D)^2 (about 4 log10(1/A) digits)."""
    smallest = min(abs(v) for v in scaled)
    if smallest >= 1:
        return 0
    return int(3.33 * (-4 * ctx.log10(smallest) + 5))


def _mp_sign(v):
    return 1 if v >= 0 else -1


def _mp_void(a, b, c, d, K, x, dps, out):
    """Run the construction in a private mpmath context at ``dps`` (+ guard) digits and
    return ``out(points, cos_beta, r)`` evaluated there (``r = sqrt(-K)``)."""
    dps = check_dps(dps)
    if dps is None:
        raise ValueError("dps must be an integer number of digits (this reference is mpmath "
                         "only)")
    with working(dps + 10) as ctx:
        (A, B, C, D), Kv = _check_sides(ctx, a, b, c, d, K)
        xv = real_input_mp(ctx, x, "x = cos(alpha)", "[-1, 1]")
        if not -1 <= xv <= 1:
            raise ValueError(f"x = cos(alpha) must lie in [-1, 1], got {x!r}")
        r = ctx.sqrt(-Kv)
        ctx.prec += _extra_bits(ctx, [v * r for v in (A, B, C, D)])
        pts, cb = _construct(A * r, B * r, C * r, D * r, xv, ctx.sqrt(1 - xv * xv), ctx.cosh,
                             ctx.sinh, ctx.sqrt, _mp_sign)
        return out(pts, cb, r, dps)


def hyperbolic_points(a, b, c, d, K, x, dps=30):
    """The vertices (F2, X1, F1, X2) on the hyperboloid ``<p, p> = 1/K`` (radius
    ``1/sqrt(-K)``) of the void with sides a, b, c, d at ``x = cos(alpha)`` in [-1, 1],
    at ``dps`` digits.  Raises :class:`HyperbolicDomainError` when no convex void exists."""
    return _mp_void(a, b, c, d, K, x, dps,
                    lambda pts, cb, r, n: [result([p / r for p in P], n) for P in pts])


def hyperbolic_gbar(a, b, c, d, K, x, dps=30):
    """cos(beta) at ``x = cos(alpha)`` of the hyperbolic void (module docstring), ``dps``
    digits (10 guard digits, and more for small scaled sides, where the construction
    cancels: see ``_extra_bits``; near the degenerate diagonal X1 = X2 digits are lost)."""
    return _mp_void(a, b, c, d, K, x, dps, lambda pts, cb, r, n: result(cb, n))


def _rational(value, name):
    exact, inexact = exact_number(value, name)
    if not isinstance(exact, Fraction):
        raise ValueError(f"{name} must be rational for a certified enclosure (an int, a "
                         f"Fraction, a float or a text such as '3/2'), got {value!r}")
    return exact


def _exact_args(a, b, c, d, K, x):
    q = [_rational(v, n) for v, n in zip((a, b, c, d, K, x),
                                         _NAMES + ("curvature K", "x = cos(alpha)"))]
    if not q[4] < 0:
        raise ValueError(f"curvature K must be negative (a hyperbolic sheet), got {K!r}")
    for s, n in zip(q[:4], _NAMES):
        if not s > 0:
            raise ValueError(f"{n} must be positive, got {s}")
    if not -1 < q[5] < 1:
        raise ValueError(f"x = cos(alpha) must lie in (-1, 1), got {x!r}")
    return q


def _arb_void(q, series):
    """The construction on balls (``series``: arb_series in x to order 3): the points and
    cos(beta); ArithmeticError when a sign is not decided at the current precision."""
    from flint import arb, arb_series

    def ball(f):
        return arb(f.numerator) / f.denominator

    def sign(v):
        c0 = v if isinstance(v, arb) else v.coeffs()[0]
        if c0 > 0:
            return 1
        if c0 < 0:
            return -1
        raise ArithmeticError("sign undecided")

    r = (-ball(q[4])).sqrt()
    A, B, C, D = (ball(s) * r for s in q[:4])
    xs = arb_series([ball(q[5]), 1], prec=3) if series else ball(q[5])
    sa = (1 - xs * xs).sqrt()
    return _construct(A, B, C, D, xs, sa, lambda t: t.cosh(), lambda t: t.sinh(),
                      lambda t: t.sqrt(), sign)


def enclose_hyperbolic_turns(a, b, c, d, K, x, max_prec=4000):
    """Certified orientation of the void at ``x = cos(alpha)``: the four determinants
    ``det[V_prev, V, V_next]`` at F2, X1, F1, X2 (balls; on the hyperboloid the sign of
    ``det[P, Q, R]`` is the side of the geodesic PQ on which R lies).  All four of one sign,
    each ball excluding 0, certify that the void is a convex quadrilateral (every turn the
    same way; a quadrilateral cannot wind twice).  Rational input as
    :func:`enclose_hyperbolic_gbar`."""
    from numeric.slits.backend_arb import arb_precision

    q = _exact_args(a, b, c, d, K, x)
    prec = 64
    while prec <= max_prec:
        with arb_precision(prec):
            try:
                (F2, X1, F1, X2), _ = _arb_void(q, False)
            except ArithmeticError:
                prec *= 2
                continue
            V = (F2, X1, F1, X2)
            dets = tuple(_det(V[i - 1], V[i], V[(i + 1) % 4]) for i in range(4))
            if not any(t.contains(0) for t in dets):
                return dets
        prec *= 2
    raise ValueError(f"the orientation was not decided within {max_prec} bits")


def enclose_hyperbolic_gbar(a, b, c, d, K, x, digits=30, max_prec=4000):
    """Certified ``(gbar, gbar', gbar'')`` at ``x = cos(alpha)`` (derivatives in x) of the
    hyperbolic void with rational sides a, b, c, d and rational K < 0, as python-flint
    ``arb`` balls that contain the exact values, with relative radius below
    ``10**-digits`` (the precision is doubled until then, up to ``max_prec`` bits).

    The scale ``sqrt(-K)`` is a ball too.  The three numbers are the Taylor coefficients of
    the construction run on ``arb_series`` in x (times 1, 1, 2), so no closed form is used;
    the sign of gbar'' is always decided (the ball excludes 0), the other two only need the
    radius (relative to ``max(|value|, 1)``).  Input: ints, Fractions, floats (their exact
    binary values) or texts such as ``"3/2"`` through the safe grammar.
    Raises :class:`HyperbolicDomainError` when no convex void exists there, and ValueError
    for bad input or when ``max_prec`` does not reach the digits (or decide a sign).
    """
    from flint import arb

    from numeric.slits.backend_arb import arb_precision

    q = _exact_args(a, b, c, d, K, x)
    if isinstance(digits, bool) or not isinstance(digits, int) or not 1 <= digits <= 1000:
        raise ValueError(f"digits must be an integer in [1, 1000], got {digits!r}")
    prec = max(64, int(3.33 * digits) + 32)
    while prec <= max_prec:
        with arb_precision(prec):
            try:
                _, cb = _arb_void(q, True)
            except ArithmeticError:
                prec *= 2
                continue
            co = cb.coeffs()
            vals = (co[0], co[1], 2 * co[2])
            tol = arb(10) ** (-digits)
            ok = all(v.is_finite() and v.rad() <= max(abs(v.mid()), arb(1)) * tol
                     for v in vals) and not vals[2].contains(0) and \
                vals[2].rad() <= abs(vals[2].mid()) * tol
            if ok:
                return tuple(arb(v) for v in vals)
        prec *= 2
    raise ValueError(f"the enclosure did not reach {digits} digits (or decide a sign) "
                     f"within {max_prec} bits")


def convex_voids(rng, K=-1, top=1, side_grid=(1, 100), x_max=Fraction(9, 10)):
    """Random rational voids ``(a, b, c, d, x)`` with a + b = c + d that are certified convex
    at ``x = cos(alpha)`` on curvature ``K`` (an endless generator).  ``rng``: a
    ``random.Random`` or a seed; sides ``top * i / n`` with ``i`` uniform in
    ``side_grid = (lo, n)`` .. n, d = a + b - c (kept when positive); x a multiple of 1/100 in
    [-x_max, x_max]."""
    rng = rng if isinstance(rng, random.Random) else random.Random(rng)
    lo, n = side_grid
    top = Fraction(top)
    xm = int(Fraction(x_max) * 100)
    while True:
        a, b, c = (Fraction(rng.randint(lo, n), n) * top for _ in range(3))
        d = a + b - c
        x = Fraction(rng.randint(-xm, xm), 100)
        if d <= 0:
            continue
        try:
            turns = enclose_hyperbolic_turns(a, b, c, d, K, x)
        except (HyperbolicDomainError, ValueError):
            continue
        if len({t > 0 for t in turns}) == 1:
            yield a, b, c, d, x
