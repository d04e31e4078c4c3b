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
a + b = c + d, lengths in (0, pi/sqrt(K)), K >= 0.  K = 0 exactly selects the plane forms
(:func:`sqk_symbolic.slit.planar_forms`, the K -> 0 limit of the spherical ones, proof step
``slit.planar``); a positive K, however small, uses the spherical forms (continuous as
K -> 0: tests compare K = 1e-30 with K = 0).

Input (:mod:`sqk_symbolic.inputs`): SymPy numbers and expressions (Symbols allowed), Python
int/float, NumPy scalars, Fraction, mpmath mpf, and text only through the safe grammar
(``"pi/7"``); text is never evaluated.  Floats are kept as SymPy Floats (their exact binary
value), so results are Floats.  Anything else raises ``ValueError``.

Checks made when decidable (numeric arguments), like ``numeric.slits.slit.Slit``: K >= 0;
every side > 0; a + b = c + d (exactly for exact input, to ``SNAP_ULPS`` ulps for floats);
(a + b) sqrt(K) < pi; for numeric x, x in the feasible domain [x_lo, 1]
(:func:`slit_domain`: -1 <= x and the void exists, cos(e sqrt K) >= cos((b + c) sqrt K),
i.e. gamma <= pi).  Symbolic arguments are assumed to satisfy these.

When every scaled length is below 1e-6 (K l^2 -> 0) the numeric results are returned
unevaluated (:class:`GbarValue`, :class:`GbarDerivative`; exact, ``doit()`` expands them)
because SymPy's ``evalf`` of the explicit radicals loses all digits to cancellation there at
low requested precision; their ``evalf(n)`` is adaptive and correct.

At the compact state x = 1 (alpha = 0, beta = pi) the closed forms are 0/0; there the
functions use the factorised form G2 = sin A sin D (1 - x)(cos(e sqrt K) - cos(B + C))
(valid because a + b = c + d), which makes gbar analytic at x = 1, and differentiate it
exactly.  At the other end x_lo of the domain (alpha = pi at x_lo = -1, or gamma = pi) the
square root of the stable form vanishes and gbar', gbar'' diverge unless the slit is Moebius
(a = c, b = d: then x = -1 is the second compact state beta = 0 and the form is rational);
exactly there :func:`gbar_prime` returns ``-oo`` and :func:`gbar_second` ``+oo`` (the numeric
layer returns -inf, +inf).

>>> import sympy as sp
>>> gbar(1, 2, 2, 1, 1, sp.Rational(1, 3)).evalf(20)   # reference_gbar gives the same digits
-0.99420230955979612728
>>> gbar(1, 2, 2, 1, 1, 1)
-1
"""
from __future__ import annotations

import mpmath
import sympy as sp

from numeric.input.precision import result, to_ctx, working

from . import slit as _slit
from .feasible import _check_x as _feasible_check_x
from .feasible import (_MARGIN, _S, _SMALL, _TOL, _Params, _as_x, _check_closure, _exact_sign,
                       _exact_value, _finite, _gamma_margin, _is, _outside, _params,
                       _params_cached, _show, _sign, slit_domain)
from .inputs import as_exact, has_non_finite

__all__ = ["gbar", "gbar_prime", "gbar_second", "loop_function", "slit_domain", "GbarValue",
           "GbarDerivative"]

#: names kept importable from this module (defined in sqk_symbolic.feasible)
_REEXPORTED = (_MARGIN, _SMALL, _TOL, _Params, _check_closure, _exact_value, _finite, _outside,
               _params_cached, _sign)


def _check_x(P, x):
    """Domain of a numeric x (:func:`sqk_symbolic.feasible._check_x`); x built from
    :class:`GbarValue` objects is compared through its 50-digit value."""
    return _feasible_check_x(P, x, evaluate=x.is_number and x.has(GbarValue))


def _template(name, P, x):
    if P.planar:
        f = _slit.planar_forms()
        subs = dict(zip((_S["pa"], _S["pb"], _S["pc"], _S["pd"]), P.lengths))
    else:
        f = _slit.closed_forms()
        subs = dict(P.trig)
    G2 = f["G2"].xreplace(subs).xreplace({_S["x"]: x})
    subs.update({_S["x"]: x, _S["r"]: sp.sqrt(1 - x**2), _S["W"]: sp.sqrt(G2)})
    return f[name].xreplace(subs)


def _regular(P, t, end):
    """gbar in a form analytic at x = end (+1 or -1), as an expression in the symbol t."""
    if P.planar:
        return _regular_planar(P, t, end)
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


def _regular_planar(P, t, end):
    """K = 0: e^2 = (a - d)^2 + u, u = 2 a d (1 - t); (b + c)^2 - e^2 = 4 b c - u;
    a^2 + e^2 - d^2 = 2 a (a - d) + u, b^2 + e^2 - c^2 = 2 b (d - a) + u (a + b = c + d)."""
    a, b, c, d = P.lengths
    u = 2 * a * d * (1 - t)
    e2 = (a - d)**2 + u
    if end == 1 and P.a_eq_d:
        return (e2 - sp.sqrt(2 * a**2 * (1 + t) * (4 * b**2 - e2))) / (4 * a * b)
    n = (2 * a * (a - d) + u) * (2 * b * (d - a) + u)
    if end == 1:
        rw = (1 - t) * sp.sqrt(2 * a * d * (1 + t) * (4 * b * c - u))
        return (n - 2 * a * d * rw) / (4 * a * b * e2)
    return (n - 4 * a**2 * d**2 * (1 - t**2)) / (4 * a * b * e2)


#: signed limits of gbar', gbar'' at the root end of the domain (q = 0: alpha or gamma = pi)
_DIVERGENT = {1: -sp.oo, 2: sp.oo}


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
                if P.numeric:
                    return _DIVERGENT[order]            # alpha = pi is the root end (x_lo = -1)
                raise ValueError("gbar' and gbar'' are unbounded at x = cos(alpha) = -1 (alpha = pi) "
                                 "unless a + d = b + c; with symbolic sides the sign cannot be decided")
            t = sp.Dummy("t")
            expr = _regular(P, t, end)
            return sp.diff(expr, t, order).subs(t, end)
    return None


def _at_gamma_pi(P, x):
    """True when the numeric x is exactly the root end x_lo = 1 - 2m/p (gamma = pi) of a
    non-Moebius slit; False when it is decidably another point.  Within 1e-40 of x_lo the
    point must be exactly x_lo (decided by SymPy's simplification, else at 400 digits)."""
    if not (x.is_number and P.numeric) or P.a_d_eq_b_c:
        return False
    xv = sp.N(x, 50) if x.has(GbarValue) else x
    if abs(_gamma_margin(P, xv)) > _MARGIN:
        return False
    if x.has(GbarValue):
        raise ValueError(f"x = cos(alpha) = {_show(xv)} is within 1e-40 of the end x_lo = "
                         f"{_show(P.x_lo)} of the feasible domain of the slit {P.describe()}, where "
                         "gbar' and gbar'' diverge; pass x exactly (slit_domain gives x_lo)")
    p, m = P.p_m()
    diff = x - (1 - 2 * m / p)
    if diff == 0 or sp.simplify(diff) == 0:
        return True
    if abs(_gamma_margin(P, x, dps=400)) > mpmath.mpf(10) ** -380:
        return False                                  # a genuine (tiny but nonzero) distance
    raise ValueError(f"cannot decide whether x = cos(alpha) = {_show(x)} is the end x_lo = "
                     f"{_show(P.x_lo)} of the feasible domain of the slit {P.describe()} (equal to "
                     "380 digits but not provably), where gbar' and gbar'' diverge; pass x exactly "
                     "as slit_domain gives it, or a point farther from the end")


def _basic_args(args, names):
    """Constructor arguments of the unevaluated functions: SymPy objects as they are (the
    library builds them from validated values), anything else through the input rule --
    never SymPy's own conversion, which would evaluate text."""
    if len(args) != len(names):
        raise ValueError(f"expected {len(names)} arguments ({', '.join(names)}), got {len(args)}")
    out = []
    for v, n in zip(args, names):
        if not isinstance(v, sp.Basic):
            v = as_exact(v, n, "numbers (see gbar)")
        elif not isinstance(v, sp.Expr) or has_non_finite(v) or v.has(sp.I):
            # (a cheap test, also for large expressions; booleans such as sympy.true are no numbers)
            raise ValueError(f"{n} must be a finite real number (see gbar), got {v}")
        out.append(v)
    return out


class GbarValue(sp.Function):
    """gbar(a, b, c, d, K, x) at a numeric x, kept unevaluated.

    Returned by :func:`gbar` when x is itself a large expression (e.g. inside
    :func:`loop_function`): substituting the explicit radical form into itself four times
    makes a tree that SymPy's ``evalf`` walks in exponential time.  ``evalf(n)`` of this
    object evaluates the argument first and then the closed form, in linear time, raising the
    working precision until two evaluations agree (adaptive guard digits).  ``doit()``
    returns the explicit radical expression.
    """

    nargs = 6

    def __new__(cls, *args, **options):
        return super().__new__(cls, *_basic_args(args, ("a", "b", "c", "d", "K", "x")), **options)

    @classmethod
    def eval(cls, *args):
        return None

    def doit(self, **hints):
        a, b, c, d, K, x = (v.doit(**hints) if hints.get("deep", True) else v for v in self.args)
        P = _params(a, b, c, d, K)
        return _template("gbar", P, x)

    def _eval_evalf(self, prec):
        a, b, c, d, K, x = self.args
        P = _params(a, b, c, d, K)
        dps = mpmath.libmp.prec_to_dps(prec)
        prev = None
        for guard in (10, 30, 80, 200, 500):
            val = _gbar_mp(P, x, dps + guard)
            if prev is not None and abs(val - prev) <= mpmath.mpf(10) ** (-(dps + 2)) * (1 + abs(val)):
                return sp.Float(mpmath.nstr(val, dps + 5), dps)
            prev = val
        raise ValueError(f"gbar: could not reach {dps} digits (argument too close to a singular point)")


def _radicand(ctx, rad, dps):
    """The radicand of r W, with round-off below 0 at gamma = pi clamped to 0; a clearly
    negative one (no void: the argument left the feasible range) is a ValueError, not a
    complex value."""
    if rad >= 0:
        return rad
    if rad > -ctx.mpf(10) ** (-dps):
        return ctx.zero
    raise ValueError("gbar: no convex void at this argument (gamma > pi, outside the feasible range)")


def _gbar_mp(P, x, dps):
    """gbar at x in mpmath, in a cancellation-free form (a + b = c + d used):

    with u = s_A s_D (1 - x):  ce = cos(A - D) - u,  1 - ce = 2 sin^2((A - D)/2) + u,
    c_C - c_B ce = s_B sin(B - C) + c_B u,  c_D - c_A ce = s_A sin(A - D) + c_A u,
    ce - cos(B + C) = 2 s_B s_C - u,  r W = (1 - x) sqrt(s_A s_D (1 + x)(ce - cos(B + C))).
    """
    with working(dps) as ctx:
        xv = to_ctx(ctx, x)
        A, B, C, D = (to_ctx(ctx, v) for v in P.scaled)
        if 1 - xv == 0:
            return mpmath.mpf(-1)
        if P.planar:
            u = 2 * A * D * (1 - xv)
            e2 = (A - D) ** 2 + u
            rad = _radicand(ctx, 2 * A * D * (1 + xv) * (4 * B * C - u), dps)
            num = (2 * A * (A - D) + u) * (2 * B * (D - A) + u) - 2 * A * D * (1 - xv) * ctx.sqrt(rad)
            return result(num / (4 * A * B * e2), dps)
        sA, sB, sC, sD = ctx.sin(A), ctx.sin(B), ctx.sin(C), ctx.sin(D)
        cA, cB = ctx.cos(A), ctx.cos(B)
        omx = 1 - xv
        if omx == 0:
            return mpmath.mpf(-1)
        u = sA * sD * omx
        one_m_ce = 2 * ctx.sin((A - D) / 2) ** 2 + u
        one_p_ce = 2 - one_m_ce
        num = (sB * ctx.sin(B - C) + cB * u) * (sA * ctx.sin(A - D) + cA * u)
        rad = _radicand(ctx, sA * sD * (1 + xv) * (2 * sB * sC - u), dps)
        rw = omx * ctx.sqrt(rad)
        val = (num - sA * sD * rw) / (sA * sB * one_m_ce * one_p_ce)
        return result(val, dps)


def _large(x):
    if not x.is_number or x.is_Rational or x.is_Float:
        return False
    if x.has(GbarValue):
        return True
    for n, _ in enumerate(sp.preorder_traversal(x)):
        if n > 300:
            return True
    return False


def gbar(a, b, c, d, K, x):
    """cos(beta) as a function of x = cos(alpha) (sp-cos-1, eq:cb).

    gbar(x) = [(c_C - c_B ce)(c_D - c_A ce) - s_A s_D sqrt(1 - x^2) sqrt(G2)] / (s_A s_B (1 - ce^2)),
    ce = c_A c_D + s_A s_D x,  G2 = 1 - c_B^2 - c_C^2 - ce^2 + 2 c_B c_C ce,
    with c_A = cos(a sqrt K), s_A = sin(a sqrt K), ...  gbar(1) = -1 exactly (undeployed state).
    Domain: x in [x_lo, 1] (:func:`slit_domain`); gbar is finite on the whole closed domain.
    For a numeric x that is itself a large expression a :class:`GbarValue` is returned
    (same value, linear-time ``evalf``).

    >>> import sympy as sp
    >>> round(float(gbar(1, 2, 2, 1, sp.Rational(1, 4), 0)), 12)   # reference_gbar: same digits
    -0.578604148143
    """
    P = _params(a, b, c, d, K)
    return _closed_form("gbar", 0, P, _as_x(x))


def _closed_form(name, order, P, x):
    """Validate x, then the exact endpoint limit, a :class:`GbarValue` (gbar of a large x)
    or the template ``name`` (derivative ``order`` of gbar) at x."""
    x = _check_x(P, x)
    end = _endpoint(P, x, order)
    if end is not None:
        return end
    if order:
        if _at_gamma_pi(P, x):
            return _DIVERGENT[order]
        if P.small and x.is_number:
            return GbarDerivative(order, *P.lengths, P.K, x)
    elif _large(x) or (P.small and x.is_number):
        return GbarValue(*P.lengths, P.K, x)
    return _template(name, P, x)


class GbarDerivative(sp.Function):
    """gbar' (order 1) or gbar'' (order 2) at numeric arguments, kept unevaluated.

    Returned by :func:`gbar_prime`, :func:`gbar_second` when every scaled length is below
    1e-6 (K l^2 -> 0), where SymPy's ``evalf`` of the explicit form cancels catastrophically
    at low requested precision.  ``evalf(n)`` evaluates the explicit form at increasing
    working precision until two evaluations agree; ``doit()`` returns the explicit form.
    """

    nargs = 7

    def __new__(cls, *args, **options):
        args = _basic_args(args, ("order", "a", "b", "c", "d", "K", "x"))
        if args[0] not in (1, 2):
            raise ValueError(f"order must be 1 (gbar') or 2 (gbar''), got {args[0]}")
        return super().__new__(cls, *args, **options)

    @classmethod
    def eval(cls, *args):
        return None

    def _explicit(self):
        order, a, b, c, d, K, x = self.args
        return _template(("gbar_prime", "gbar_second")[int(order) - 1], _params(a, b, c, d, K), x)

    def doit(self, **hints):
        return self._explicit()

    def _eval_evalf(self, prec):
        expr = self._explicit()
        dps = mpmath.libmp.prec_to_dps(prec)
        prev = None
        ten = sp.Float(10, 30)
        for guard in (20, 60, 150, 400, 1000):
            re, im = sp.N(expr, dps + guard).as_real_imag()
            if abs(im) > ten ** (-(dps + 5)) * abs(re):
                prev = None               # a complex value: cancellation under a square root
                continue
            if prev is not None and abs(re - prev) <= ten ** (-(dps + 2)) * abs(re) + ten ** (-(dps + guard // 2)):
                return sp.Float(re, dps)
            prev = re
        raise ValueError(f"gbar' / gbar'': could not reach {dps} digits at these tiny scaled lengths "
                         "(K l^2 -> 0); the plane forms (K = 0) are their limit")


def gbar_prime(a, b, c, d, K, x):
    """d cos(beta)/d cos(alpha) = -sin(D) sin(beta) sin(delta)/(sin(B) sin(alpha) sin(gamma))
    (eq:supp-sp-dg), with the sines written through x (step slit.dbeta).  Negative inside the
    feasible range; exact limit at the compact state x = 1.

    At the other end x_lo of the domain (:func:`slit_domain`) of a slit that is not Moebius
    (not a = c, b = d) the square root sqrt(q) of the stable form vanishes (alpha = pi at
    x_lo = -1, or gamma = pi) and gbar' diverges: ``-sympy.oo`` is returned when x is
    exactly that point, like ``numeric.slits.slit.Slit.gbar_prime`` returns -inf there.
    Moebius slits are regular at x = -1 (exact limit).

    >>> import sympy as sp
    >>> round(float(gbar_prime(1, 2, 2, 1, sp.Rational(1, 4), 0)), 12)   # mpmath.diff of the reference
    -0.513932099663
    >>> gbar_prime(2, 1, 1, 2, 0, "1/2")      # x_lo = 1 - 2bc/(ad) = 1/2: gamma = pi
    -oo
    """
    P = _params(a, b, c, d, K)
    return _closed_form("gbar_prime", 1, P, _as_x(x))


def gbar_second(a, b, c, d, K, x):
    """d^2 cos(beta)/d cos(alpha)^2 = kbar_g * [bracket] (eq:supp-sp-ddg, eq:kgbar), the
    sines and cosines of beta, gamma, delta written through x; exact limit at x = 1.

    ``+sympy.oo`` exactly at the root end x_lo of the domain of a non-Moebius slit (where
    gbar' is -oo; see :func:`gbar_prime`), as ``numeric.slits.slit.Slit.gbar_second``
    returns +inf there.

    >>> gbar_second(2, 1, 1, 2, 0, "1/2")
    oo
    """
    P = _params(a, b, c, d, K)
    return _closed_form("gbar_second", 2, P, _as_x(x))


def _slit_tuples(slits):
    if isinstance(slits, (str, bytes, dict)) or not hasattr(slits, "__iter__"):
        raise ValueError(f"slits must be a sequence of (a, b, c, d) tuples, got {slits!r:.60}")
    out = []
    for sl in slits:
        if isinstance(sl, (str, bytes, dict)) or not hasattr(sl, "__iter__"):
            raise ValueError(f"each slit is a tuple (a, b, c, d), got {sl!r:.60}")
        sl = tuple(sl)
        if len(sl) != 4:
            raise ValueError(f"each slit is a tuple (a, b, c, d), got {sl!r:.60}")
        out.append(sl)
    if not out:
        raise ValueError("loop_function needs at least one slit (four for a 3x3 tessellation)")
    return out


def loop_function(slits, K, x):
    """Loop function g = g1 o g2 o g3 o g4 at x = cos(beta_1) (eq:sp-comp, eq:supp-sp-gi).

    ``slits`` is a sequence of four (a, b, c, d) tuples (slits C_1..C_4 of a 3x3
    tessellation; any nonempty sequence is accepted), g_i(y) = gbar(-y; a_i, b_i, c_i, d_i, K),
    applied as x -> g4(x) -> g3 -> g2 -> g1.  g(-1) = -1 exactly.

    Domain: the loop domain [-1, c_r] of x (``numeric.slits.loop.Loop.domain``), decided
    for numeric input by evaluating the chain: x must lie in [-1, 1] and every intermediate
    -y in the feasible domain of the next slit (:func:`slit_domain`); otherwise
    ``ValueError`` naming the slit.  Every slit is validated like :func:`gbar`.

    For numeric x the result is a nest of :class:`GbarValue` objects (exact and unevaluated;
    ``evalf(n)`` costs time linear in the number of slits, ``doit()`` expands the radicals);
    for symbolic x it is the explicit composed closed form.

    >>> import sympy as sp
    >>> s = [(1, 2, 2, 1)] * 4
    >>> loop_function(s, sp.Rational(1, 4), -1)
    -1
    """
    slits = _slit_tuples(slits)
    params = [_params(*sl, K) for sl in slits]          # every slit and K validated first
    y = as_exact(x, "x = cos(beta_1)", "the loop domain [-1, c_r] (c_r <= 1)")
    if y.is_number and (_exact_sign(y - 1) == 1 or _exact_sign(y + 1) == -1):
        raise ValueError(f"x = cos(beta_1) must lie in the loop domain [-1, c_r] (c_r <= 1), "
                         f"got {_show(y)}")
    for k, P in enumerate(reversed(params)):
        try:
            z = _closed_form("gbar", 0, P, -y)
            if y.is_number and z.is_number and not z.is_Rational and not isinstance(z, GbarValue):
                # keep the composition unevaluated so evalf stays linear in the depth
                z = GbarValue(*P.lengths, P.K, -y)
        except ValueError as exc:
            raise ValueError(f"slit C_{len(slits) - k}: {exc}") from None
        y = z
    return y
