r"""One slit of an SQK tessellation: the convex void F2 X1 F1 X2 (SM Sec. II, Fig. S2).

Side lengths a = |F2 X1|, b = |X1 F1|, c = |F1 X2|, d = |X2 F2| on a sphere of Gaussian
curvature K (K = 0: plane), a + b = c + d; opening angles alpha (at F2), beta (X1),
gamma (F1), delta (X2).  The void has one degree of freedom; we parametrise it by
x = cos(alpha) and evaluate

* ``gbar(x)``        = cos(beta)                 (eq. sp-cos-1, eq:cb),
* ``gbar_prime(x)``  = d cos(beta) / d cos(alpha) (eq:supp-sp-dg),
* ``gbar_second(x)`` = second derivative          (eq:supp-sp-ddg),

in float64 (``dps=None``, numpy arrays accepted) or in mpmath with ``dps`` correct digits.

Stable closed form (derived here; checked against the 3D-vector reference)
--------------------------------------------------------------------------
The printed form sp-cos-1 (arccos of ratios with sin(e sqrt K) in the denominator) is 0/0 at
the compact state alpha = 0 when a = d (kites) and loses digits near it for all slits.  We
use instead, with ``s_t = sin(t sqrt K)/sqrt K`` (``= t`` at K = 0), ``u = 1 - cos(alpha)``,
``v = 1 + cos(alpha)``::

    w := 1 + cos(beta) = N0 * u / D(u),
    N0   = s_d * s_{a+b}**2 / s_b,
    D(u) = e0 + e1*u + sqrt(q(u)) = h0*v + h1*u + sqrt(q(u)),
    e0 = s_a s_c + s_b s_d,   e1 = s_a s_d cos((a+b) sqrt K),
    h0 = e0/2,                h1 = e0/2 + e1 = s_{a+b} s_{a+d}/2,
    q(u) = p*v*(2m - p*u),    p = s_a s_d,  m = s_b s_c.

(h1: at alpha = pi the triangle F2X1X2 is flat, e = a + d, and the cosine rule in X1F1X2
gives 1 + cos(beta) = 2 sin(2L) sin(D)/(sin(B) sin(A+D)), i.e. D(2) = e0 + 2 e1 =
s_{a+b} s_{a+d}.)  The h-form is evaluated: all its terms are >= 0 when
a + d <= pi/sqrt(K), so D has no cancellation (Moebius: D = Q v + P u).

Derivation.  Split beta by the diagonal X1X2 (length e, E = e sqrt K) into the angles of the
triangles (A, D, E) and (B, C, E).  With sigma1 = (A+D)/2, sigma2 = (B+C)/2,
delta_ = (A-D)/2 = (C-B)/2 (closure) and the half-angle formulas
cos^2(theta/2) = sin s sin(s-r)/(sin p sin q), sin^2(theta/2) = sin(s-p) sin(s-q)/(sin p sin q),
one gets cos(beta/2) = sqrt(P+ P-) [sqrt(p1+ p2+) - sqrt(p1- p2-)] / (sin E sqrt(sA sB)) with
p1+- = sin(sigma1 +- E/2), p2+- = sin(sigma2 +- E/2), P+- = sin(E/2 +- delta_).  Since
p1+ p2+ - p1- p2- = sin(sigma1+sigma2) sin E = sin(A+B) sin E the bracket is rationalised,
sin E cancels, and with p1+ p1- = sA sD v/2 (cos^2(E/2) = cos^2 sigma1 + sA sD v/2),
P+ P- = sA sD u/2 (sin^2(E/2) = sin^2 delta_ + sA sD u/2) and
p2+ p2- = sB sC - sA sD u/2 the square of cos(beta/2) becomes the rational-plus-one-root
expression above (the even part 2(sin s1 sin s2 cos^2(E/2) + cos s1 cos s2 sin^2(E/2)) is
linear in u and equals e0 + e1 u).  Dividing numerator and denominator by K gives the
K-scaled form, continuous at K = 0 and free of 1 - cos cancellation (K = 1e-30 is fine).

Consequences:

* feasible domain: q >= 0, i.e. ``u <= U = min(2, 2 m/p)``: alpha reaches pi (u = 2) or
  gamma reaches pi (sin^2(gamma/2) = p u/(2m) = 1) first.  In x: ``[1 - U, 1]``.
* compact-state limit (alpha -> 0, beta -> pi: eq:supp-sp-dg is 0/0 there, all four sines
  vanish).  Since w = N0 u/D(u) with D regular at u = 0, gbar'(1) = -w'(0) = -N0/D(0), and
  D(0) = e0 + sqrt(q(0)) = s_a s_c + s_b s_d + 2 sqrt(s_a s_b s_c s_d)
  = (sqrt(s_a s_c) + sqrt(s_b s_d))**2, hence
  ``gbar'(1) = -(s_d/s_b) * s_{a+b}**2 / (sqrt(s_a s_c) + sqrt(s_b s_d))**2``,
  i.e. sin(beta) sin(delta)/(sin(alpha) sin(gamma)) -> sin^2(A+B)/(sqrt(sA sC)+sqrt(sB sD))^2.
  Independent check (planar, first order): opening the segment F2-X1-F1 = F2-X2-F1 by a
  small alpha, with psi_1, psi_2 the small angles of X1F1, X2F1 to the line, b psi_1 =
  d alpha + c psi_2 (heights of F1) and b psi_1^2 = d alpha^2 + c psi_2^2 (second-order
  lengths); the quadratic c(a-d) r^2 + 2cd r + d(d-b) = 0 for r = psi_2/alpha has
  discriminant c d a b, which is where sqrt(abcd) comes from.  At K = 0:
  -(d/b) (a+b)^2/(sqrt(ac)+sqrt(bd))^2; for a = c, b = d it is
  -cos^2(l sqrt K)/cos^2((a-b) sqrt K/2) = -P/Q as eq:sp-gei-para requires.  Tested against
  a one-sided mpmath.diff of the 3D reference (tests/test_numeric_slit.py).
* derivatives: w' = N0 (D - u D')/D**2, w'' = N0 (-u D'' D - 2 D' (D - u D'))/D**3 with
  D - u D' = e0 + (4 q_a - (q_a + 2 q_b) u)/(2 sqrt q) = e0 + q_b (2 (Uq - u) + Uq v)/(2 sqrt q)
  > 0 (Uq = q_a/q_b), q = v (q_a - q_b u), q_a = 2pm,
  q_b = p^2, and, rationalised (no cancellation for nearly parallelogram slits or small K),
  D'' = -q_b (m-p)^2/(q sqrt q) <= 0, D' = -4 q_b ((m-p)^2 + K s_{a+b}^2 q) /
  (2 sqrt q (2 e1 sqrt q - q')) <= 0 (for e1 >= 0; else e1 + q'/(2 sqrt q), both terms < 0),
  m - p = -s_{a+b} s_{a-c}; so w'' is a sum of positive terms (convexity, SM Sec. III).
  gbar' = -w'(u), gbar'' = w''(u).  All regular at u = 0; they diverge (+-inf is returned)
  only at the domain end where q = 0 (alpha or gamma = pi).
* half angles: sin^2(gamma/2) = p u/(2m), cos^2(beta/2) = w/2,
  cos^2(delta/2) = (w/2) s_a s_b/(s_c s_d).

Moebius slits (a = c, b = d) use eq:gei / eq:sp-gei-para instead: N0 = 2P, e0 = 2Q,
e1 = P - Q = -K s_a s_b, h0 = Q, h1 = P, no root (P = cos^2(l sqrt K),
Q = cos^2((a-b) sqrt K/2)).

Accuracy (float64 vs 60 digits; tests/test_numeric_slit.py and a seeded scan of general,
kite, thin, near-pi slits and K in {0, 1e-30, 1e-8, 0.3, 1, 3}): gbar to <= 6e-16 absolute,
gbar', gbar'' to <= 1e-14 relative on the whole domain including the compact end x = 1 and
points 1e-14 (relative) from the far end x_min: the zero of q at gamma = pi is kept exact by
writing qa - qb u = qb ((Uq - 1) + x) with Uq - 1 as a double-double, and alpha = pi is
v = 1 + x; slits with a + b within 1e-8 of pi/sqrt(K) included.  Known loss: ``angles``
computes beta and delta from 1 - cos^2(beta/2) and loses relative accuracy when they tend
to 0, which happens only for nearly-Moebius slits at alpha -> pi (absolute error stays
~1e-16/beta).  mpmath evaluation adds ``GUARD_DIGITS`` and rounds once.

Input lengths and K are stored exactly (floats as their exact binary value, strings parsed
by :func:`numeric.parse.parse_exact`, SymPy numbers kept symbolic and evaluated at each
precision).  Closure a + b = c + d is checked exactly; a float slit that closes only up to
a few ulps is *snapped*: d := a + b - c (exactly), ``slit.snapped`` is True.
"""
from __future__ import annotations

import math
from fractions import Fraction

import mpmath
import numpy as np
from mpmath import libmp

from numeric.input.numbers import (eval_exact, exact_number, real_input_float, real_input_mp,
                                   show_number)
from numeric.input.precision import GUARD_DIGITS, bits, check_dps, result, to_ctx, working

__all__ = ["Slit", "SlitCoefficients", "solve_increasing"]

#: closure a+b-c-d of float input up to this many ulps of a+b is treated as rounding
SNAP_ULPS = 8
_SYMPY_ZERO = mpmath.mpf("1e-40")
_TWO = libmp.from_int(2)


def _exact_add(*terms):
    """Sum of exact numbers with signs: terms = ((+1|-1, value), ...)."""
    if all(isinstance(v, Fraction) for _s, v in terms):
        return sum((s * v for s, v in terms), Fraction(0))
    import sympy as sp

    tot = sp.Integer(0)
    for s, v in terms:
        tot += s * (sp.Rational(v.numerator, v.denominator) if isinstance(v, Fraction) else v)
    return sp.nsimplify(tot) if tot.is_Rational else tot


def _num(value, dps=60):
    with working(dps) as ctx:
        return result(eval_exact(ctx, value), dps)


def solve_increasing(fun, lo, hi, tol, ctx=None, x0=None, maxit=400):
    """Root of an increasing function on [lo, hi] (fun(lo) < 0 <= fun(hi)) by Newton with
    bisection safeguard; fun returns (value, derivative)."""
    x = hi if x0 is None else x0
    for _ in range(maxit):
        fx, dfx = fun(x)
        if fx == 0:
            return x
        if fx > 0:
            hi = x
        else:
            lo = x
        newton_ok = False
        if dfx != 0 and (ctx is None and math.isfinite(dfx) or ctx is not None
                         and ctx.isfinite(dfx)):
            step = fx / dfx
            if abs(step) <= tol * (abs(x) + tol):
                return x - step  # converged (x - step may round to x itself)
            xn = x - step
            if lo < xn < hi:
                newton_ok = True
        if not newton_ok:
            xn = (lo + hi) / 2
        if abs(xn - x) <= tol * (abs(xn) + tol) or hi - lo <= tol * (abs(hi) + tol):
            return xn
        x = xn
    return x


# --------------------------------------------------------------------------- coefficients
class SlitCoefficients:
    """Numbers that define w(u) = 1 + cos(beta) for one slit at one precision.

    ``mobius``: D(u) = h0 v + h1 u (no root); else D(u) = h0 v + h1 u + sqrt(v (qa - qb u))
    (v = 2 - u, e0 = 2 h0, e1 = h1 - h0 used by the derivatives).
    ``U`` = min(2, Uq): upper end of the feasible u = 1 - cos(alpha), Uq = 2m/p the zero of
    q at gamma = pi (``Uq_lo``, ``Uq1`` = Uq - 1, ``Uq1_lo``: double-double parts, float
    only); p = s_a s_d, m = s_b s_c, ratio_bd = s_a s_b/(s_c s_d); mp2 = (m - p)^2,
    cs2 = K s_{a+b}^2 (rationalised derivatives); half: data of :meth:`Slit._half_sines`.
    Values are floats (dps None) or mpf of the context they were built in.
    """

    __slots__ = ("N0", "e0", "e1", "qa", "qb", "U", "mobius", "p", "m", "ratio_bd",
                 "two_m", "Uq", "Uq_lo", "Uq1", "Uq1_lo", "h0", "h1", "mp2",
                 "cs2", "half")

    def __init__(self, **kw):
        for k, v in kw.items():
            setattr(self, k, v)


# --------------------------------------------------------------------------- Slit
class Slit:
    """A slit (convex void) with sides a, b, c, d on curvature K >= 0 (SM Sec. II).

    Validation on construction (``ValueError`` naming the condition and the allowed range):
    K >= 0; every side > 0; a + b = c + d (closure; float input within ``SNAP_ULPS`` ulps is
    snapped, d := a + b - c); a + b < pi/sqrt(K) (a convex spherical quadrilateral has
    perimeter 2(a+b) < 2 pi/sqrt(K); this implies every side < pi/sqrt(K)).

    >>> s = Slit(0.5, 0.4, 0.45, 0.45)
    >>> round(float(s.gbar(1.0)), 12)          # compact state: beta = pi
    -1.0
    >>> s.is_mobius, Slit(0.5, 0.3, 0.5, 0.3).is_mobius
    (False, True)
    """

    def __init__(self, a, b, c, d, K=1):
        vals = []
        inexact = False
        for name, v in zip("abcd", (a, b, c, d)):
            ex, flo = exact_number(v, name)
            vals.append(ex)
            inexact |= flo
        Kx, Kflo = exact_number(K, "K")
        inexact_any = inexact or Kflo
        if _num(Kx, 30) < 0:
            raise ValueError(f"curvature K must be >= 0 (sphere K > 0 or plane K = 0), got {K!r}")
        for name, v in zip("abcd", vals):
            if _num(v, 30) <= 0:
                raise ValueError(f"side {name} must be a positive length, got {v}")
        a_, b_, c_, d_ = vals
        self.snapped = False
        diff = _exact_add((1, a_), (1, b_), (-1, c_), (-1, d_))
        if diff != 0:
            dnum = _num(diff, 60)
            scale = _num(_exact_add((1, a_), (1, b_)), 60)
            if isinstance(diff, Fraction):
                tol = SNAP_ULPS * 2.0 ** -52 * scale if inexact else 0
            else:
                tol = max(SNAP_ULPS * 2.0 ** -52 * scale if inexact else 0,
                          _SYMPY_ZERO * scale)
            if abs(dnum) <= tol:
                d_ = _exact_add((1, a_), (1, b_), (-1, c_))
                self.snapped = True
                if _num(d_, 30) <= 0:
                    raise ValueError("side d must be a positive length")
            else:
                raise ValueError(
                    "closure a + b = c + d violated (a slit is one geodesic cut at the compact "
                    f"state): a + b - c - d = {mpmath.nstr(dnum, 6)}; allowed: 0 (float input "
                    f"within {SNAP_ULPS} ulps is snapped)")
        self.a, self.b, self.c, self.d, self.K = a_, b_, c_, d_, Kx
        self.inexact = inexact_any
        self.planar = (Kx == 0)
        if not self.planar:
            with working(40) as ctx:
                Kv = eval_exact(ctx, Kx)
                lim = ctx.pi / ctx.sqrt(Kv)
                per = eval_exact(ctx, a_) + eval_exact(ctx, b_)
                if not per < lim * (1 - ctx.mpf("1e-35")):
                    raise ValueError(
                        f"a + b = {mpmath.nstr(per, 8)} must be < pi/sqrt(K) = "
                        f"{mpmath.nstr(lim, 8)} (a convex spherical quadrilateral has perimeter "
                        "2(a+b) < 2 pi/sqrt(K)); allowed side lengths: 0 < a, b, c, d, "
                        "a + b = c + d < pi/sqrt(K)")
        self.is_mobius = (a_ == c_ and b_ == d_)
        self._a_minus_c = _exact_add((1, a_), (-1, c_))
        self._a_minus_d = _exact_add((1, a_), (-1, d_))
        self._force_general = False
        self._cache = {}

    # ----------------------------------------------------------------- representation
    def __repr__(self):
        def fmt(v):
            return str(v) if not isinstance(v, Fraction) else (
                repr(float(v)) if v.denominator & (v.denominator - 1) == 0 and v.denominator > 1
                else str(v))
        return "Slit(" + ", ".join(fmt(v) for v in (self.a, self.b, self.c, self.d)) + \
               f", K={fmt(self.K)})"

    @property
    def lengths(self):
        """Exact (a, b, c, d)."""
        return (self.a, self.b, self.c, self.d)

    def values(self, dps=None):
        """(a, b, c, d, K) as floats (dps None) or mpf rounded once to ``dps`` digits."""
        check_dps(dps)
        if dps is None:
            with working(17) as ctx:
                return tuple(float(eval_exact(ctx, v)) for v in self.lengths + (self.K,))
        with working(dps) as ctx:
            return tuple(result(eval_exact(ctx, v), dps) for v in self.lengths + (self.K,))

    # ----------------------------------------------------------------- coefficients
    def _mp_coeffs(self, ctx):
        """Coefficients in ``ctx`` (mpf of ctx)."""
        a, b, c, d = (eval_exact(ctx, v) for v in self.lengths)
        K = eval_exact(ctx, self.K)
        if self.planar:
            def s(t):
                return t
            cos2l = ctx.one
            r = ctx.zero
        else:
            r = ctx.sqrt(K)

            def s(t):
                return ctx.sin(t * r) / r
            cos2l = ctx.cos((a + b) * r)
        sa, sb, sc, sd = s(a), s(b), s(c), s(d)
        p, m = sa * sd, sb * sc
        ratio_bd = (sa * sb) / (sc * sd)
        if self.is_mobius and not self._force_general:
            if self.planar:
                P = Q = ctx.one
            else:
                P = ctx.cos((a + b) * r / 2) ** 2
                Q = ctx.cos((a - b) * r / 2) ** 2
            return dict(N0=2 * P, e0=2 * Q, e1=-K * sa * sb, h0=Q, h1=P, qa=ctx.zero, qb=ctx.zero,
                        mp2=ctx.zero, cs2=ctx.zero, half=None,
                        U=ctx.mpf(2), mobius=True, p=p, m=m, ratio_bd=ratio_bd, two_m=2 * m,
                        Uq=ctx.mpf(2), Uq_lo=ctx.zero, Uq1=ctx.one, Uq1_lo=ctx.zero)
        s2l = s(a + b)
        U = ctx.mpf(2) if m >= p else 2 * m / p
        e0 = sa * sc + sb * sd
        # m - p = s_b s_c - s_a s_d = -s_{a+b} s_{a-c} (product form: no cancellation for
        # nearly parallelogram slits; a - c is taken exactly)
        m_p = -s2l * s(eval_exact(ctx, self._a_minus_c))
        # half-angle data for sin^2(beta/2), sin^2(delta/2) (see _half_sines)
        dl = eval_exact(ctx, self._a_minus_d) / 2
        s1, s2 = (a + d) / 2, (b + c) / 2
        cosf = (lambda t: ctx.one) if self.planar else (lambda t: ctx.cos(t * r))
        half = (s(dl), cosf(dl), s(s1), cosf(s1), s(s2), cosf(s2), K * p / 2, sa * sb, sc * sd)
        return dict(N0=sd * s2l ** 2 / sb, e0=e0, e1=p * cos2l, h0=e0 / 2, h1=s2l * s(a + d) / 2,
                    mp2=m_p * m_p, cs2=K * s2l * s2l, half=half,
                    qa=2 * p * m, qb=p * p, U=U, mobius=False, p=p, m=m, ratio_bd=ratio_bd,
                    two_m=2 * m, Uq=2 * m / p, Uq_lo=ctx.zero,
                    Uq1=2 * m / p - 1, Uq1_lo=ctx.zero)

    def coefficients(self, dps=None, ctx=None):
        """:class:`SlitCoefficients` at ``dps`` (floats for None).  With ``ctx`` (an mpmath
        context from :func:`numeric.precision.working`) values are mpf of that context."""
        check_dps(dps)
        if ctx is not None:
            okey = ("obj", id(ctx), ctx.prec, self._force_general)
            hit = self._cache.get(okey)
            if hit is not None and hit[0] is ctx:
                return hit[1]
        key = ("f", self._force_general) if ctx is None and dps is None else \
              ("m", ctx.prec if ctx is not None else bits(dps + GUARD_DIGITS),
               self._force_general)
        raw = self._cache.get(key)
        if raw is None:
            if key[0] == "f":
                with working(17) as c2:
                    cf = self._mp_coeffs(c2)
                    raw = {k: (v if isinstance(v, bool) or v is None else
                               tuple(float(t) for t in v) if isinstance(v, tuple) else float(v))
                           for k, v in cf.items()}
                    # Uq = qa/qb (the zero of q at gamma = pi) as a double-double, so that
                    # qa - qb u = qb ((Uq - u) + Uq_lo) keeps relative accuracy near it
                    raw["Uq_lo"] = float(cf["Uq"] - raw["Uq"])
                    # and Uq - 1, for Uq - u = (Uq - 1) + x at the slit level (x = cos alpha)
                    raw["Uq1"] = float(cf["Uq"] - 1)
                    # Uq1_lo = Uq - (1 + Uq1): 1 + Uq1 is formed exactly (a Fraction), so
                    # the low part keeps full relative accuracy even when Uq is tiny
                    t = Fraction(1) + Fraction(raw["Uq1"])
                    raw["Uq1_lo"] = float(cf["Uq"] - c2.mpf(t.numerator) / t.denominator)
            else:
                if ctx is not None:
                    cf = self._mp_coeffs(ctx)
                else:
                    with working(dps) as c2:
                        cf = self._mp_coeffs(c2)
                raw = {k: (v if isinstance(v, bool) or v is None else
                           tuple(t._mpf_ for t in v) if isinstance(v, tuple) else v._mpf_)
                       for k, v in cf.items()}
            self._cache[key] = raw
        if key[0] == "f":
            return SlitCoefficients(**raw)
        if ctx is None:
            mk = mpmath.mp.make_mpf
        else:
            mk = ctx.make_mpf

        def conv(v):
            if isinstance(v, bool) or v is None:
                return v
            if isinstance(v, tuple) and not isinstance(v[0], int):
                return tuple(mk(t) for t in v)
            return mk(v)
        obj = SlitCoefficients(**{k: conv(v) for k, v in raw.items()})
        if ctx is None:
            return obj
        # objects bound to this (thread-local, pooled) context; the context is kept alive
        # by the entry, so its id cannot be reused while cached
        if len(self._cache) > 256:
            self._cache.clear()
        self._cache[okey] = (ctx, obj)
        return obj

    def _raw_coeffs(self, ctx):
        """Raw libmp tuples of the coefficients at ``ctx.prec`` (for the fast mp chain)."""
        key = ("m", ctx.prec, self._force_general)
        raw = self._cache.get(key)
        if raw is None:
            self.coefficients(ctx=ctx)
            raw = self._cache[key]
        return raw

    @staticmethod
    def _w_raw(raw, u, prec):
        """w(u) on raw mpf tuples with libmp (same formula as :meth:`_w_mp`)."""
        add, mul = libmp.mpf_add, libmp.mpf_mul
        v = libmp.mpf_sub(_TWO, u, prec, "n")
        D = add(mul(raw["h0"], v, prec, "n"), mul(raw["h1"], u, prec, "n"), prec, "n")
        if not raw["mobius"]:
            q = mul(mul(raw["qb"], v, prec, "n"), libmp.mpf_sub(raw["Uq"], u, prec, "n"),
                    prec, "n")
            if q[0] == 0 and q != libmp.fzero:  # positive
                D = add(D, libmp.mpf_sqrt(q, prec, "n"), prec, "n")
        return libmp.mpf_div(mul(raw["N0"], u, prec, "n"), D, prec, "n")

    # ----------------------------------------------------------------- core in u
    # D(u) = h0 v + h1 u + sqrt(q), v = 2 - u: h0 = e0/2 > 0 and h1 = s_{a+b} s_{a+d}/2
    # (= e0/2 + e1, an identity) are >= 0 whenever a + d <= pi/sqrt(K), so D is then a sum
    # of non-negative terms (Moebius: D = Q v + P u, no cancellation as P -> 0).
    @staticmethod
    def _w_float(cf, u, v=None, dU=None):
        """w = 1 + cos(beta) for u = 1 - cos(alpha) (float / numpy)."""
        if v is None:
            v = 2.0 - u
        if cf.mobius:
            return cf.N0 * u / (cf.h0 * v + cf.h1 * u)
        if dU is None:
            dU = (cf.Uq - u) + cf.Uq_lo
        q = np.maximum(v * (cf.qb * dU), 0.0)
        return cf.N0 * u / (cf.h0 * v + cf.h1 * u + np.sqrt(q))

    @staticmethod
    def _w_mp(ctx, cf, u, v=None, dU=None):
        if v is None:
            v = 2 - u
        if cf.mobius:
            return cf.N0 * u / (cf.h0 * v + cf.h1 * u)
        q = v * (cf.qb * (cf.Uq - u))
        if q < 0:
            q = ctx.zero
        return cf.N0 * u / (cf.h0 * v + cf.h1 * u + ctx.sqrt(q))

    @staticmethod
    def _jet_float(cf, u, v=None, order=2, dU=None):
        """(w, w', w'') at u (float/numpy); +inf derivatives where q = 0."""
        if v is None:
            v = 2.0 - u
        if cf.mobius:
            D = cf.h0 * v + cf.h1 * u
            w = cf.N0 * u / D
            w1 = cf.N0 * cf.e0 / (D * D)
            w2 = -2.0 * cf.e1 * w1 / D
            return w, w1, w2
        if dU is None:
            dU = (cf.Uq - u) + cf.Uq_lo
        lin = cf.qb * dU
        q = np.maximum(v * lin, 0.0)
        sq = np.sqrt(q)
        D = cf.h0 * v + cf.h1 * u + sq
        w = cf.N0 * u / D
        with np.errstate(divide="ignore", invalid="ignore"):
            # 4 qa - (qa + 2 qb) u = qb (2 (Uq - u) + Uq v): non-negative terms
            G = cf.e0 + cf.qb * (2.0 * dU + cf.Uq * v) / (2.0 * sq)
            w1 = cf.N0 * G / (D * D)
            if order < 2:
                w1 = np.where(sq == 0, np.inf, w1) if np.ndim(w1) else (
                    math.inf if sq == 0 else w1)
                return w, w1, None
            X = lin + cf.qb * v  # = -q'
            if cf.e1 >= 0:
                # D' = e1 - X/(2 sqrt q) rationalised: 4 e1^2 q - X^2 = -4 qb ((m-p)^2 +
                # K s_{a+b}^2 q), so D' < 0 without cancellation
                Dp = -4.0 * cf.qb * (cf.mp2 + cf.cs2 * q) / (2.0 * sq * (2.0 * cf.e1 * sq + X))
            else:
                Dp = cf.e1 - X / (2.0 * sq)
            # D'' = (4 q qb - q'^2)/(4 q^1.5) = -qb (m-p)^2/(q sqrt q) < 0
            Dpp = -cf.qb * cf.mp2 / (q * sq)
            w2 = cf.N0 * (-u * Dpp * D - 2.0 * Dp * G) / (D * D * D)
        w1 = np.where(sq == 0, np.inf, w1) if np.ndim(w1) else (math.inf if sq == 0 else w1)
        w2 = np.where(sq == 0, np.inf, w2) if np.ndim(w2) else (math.inf if sq == 0 else w2)
        return w, w1, w2

    @staticmethod
    def _jet_mp(ctx, cf, u, v=None, order=2, dU=None):
        if v is None:
            v = 2 - u
        if cf.mobius:
            D = cf.h0 * v + cf.h1 * u
            w = cf.N0 * u / D
            w1 = cf.N0 * cf.e0 / (D * D)
            w2 = -2 * cf.e1 * w1 / D
            return w, w1, w2
        lin = cf.qb * (cf.Uq - u)
        q = v * lin
        if q <= 0:
            D = cf.h0 * v + cf.h1 * u
            return cf.N0 * u / D, ctx.inf, ctx.inf
        sq = ctx.sqrt(q)
        D = cf.h0 * v + cf.h1 * u + sq
        w = cf.N0 * u / D
        G = cf.e0 + cf.qb * (2 * (cf.Uq - u) + cf.Uq * v) / (2 * sq)
        w1 = cf.N0 * G / (D * D)
        if order < 2:
            return w, w1, None
        X = lin + cf.qb * v
        if cf.e1 >= 0:
            Dp = -4 * cf.qb * (cf.mp2 + cf.cs2 * q) / (2 * sq * (2 * cf.e1 * sq + X))
        else:
            Dp = cf.e1 - X / (2 * sq)
        Dpp = -cf.qb * cf.mp2 / (q * sq)
        w2 = cf.N0 * (-u * Dpp * D - 2 * Dp * G) / (D * D * D)
        return w, w1, w2

    # ----------------------------------------------------------------- domain
    def domain(self, dps=None):
        """Feasible x = cos(alpha): the closed interval ``(x_min, 1)``.

        x_min = 1 - U, U = min(2, 2 s_b s_c/(s_a s_d)): at x_min alpha = pi (U = 2) or
        gamma = pi; at x = 1 the void is compact (alpha = gamma = 0, beta = delta = pi).
        """
        check_dps(dps)
        if dps is None:
            cf = self.coefficients(None)
            return (1.0 - cf.U, 1.0)
        with working(dps) as ctx:
            cf = self.coefficients(ctx=ctx)
            return (result(1 - cf.U, dps), result(ctx.one, dps))

    def slope_at_compact(self, dps=None):
        """gbar'(1) = -(s_d/s_b) s_{a+b}^2/(sqrt(s_a s_c) + sqrt(s_b s_d))^2 (compact limit)."""
        return self.gbar_prime(1, dps)

    def _u_float(self, x):
        cf = self.coefficients(None)
        lo = 1.0 - cf.U
        x = real_input_float(x, "x = cos(alpha)",
                             f"the feasible domain [{show_number(lo)}, 1] of {self!r}")
        tol = 4 * np.finfo(float).eps
        if np.any(x > 1.0) or np.any(x < lo - tol * (1 + abs(lo))):
            bad = x[(x > 1.0) | (x < lo - tol * (1 + abs(lo)))].ravel()[0]
            raise ValueError(f"x = cos(alpha) = {show_number(bad)} outside the feasible domain "
                             f"[{show_number(lo)}, 1] of {self!r} (no convex void there)")
        x = np.maximum(x, lo)
        u, v = 1.0 - x, 1.0 + x
        dU = np.maximum((cf.Uq1 + x) + cf.Uq1_lo, 0.0)  # = Uq - u without rounding 1 - x
        if u.ndim == 0:
            return cf, float(u), float(v), float(dU)
        return cf, u, v, dU

    def _u_mp(self, ctx, x, dps):
        cf = self.coefficients(ctx=ctx)
        lo = 1 - cf.U
        xv = real_input_mp(ctx, x, "x = cos(alpha)",
                           f"the feasible domain [{mpmath.nstr(lo, 12)}, 1] of {self!r}")
        tol = ctx.mpf(10) ** (-dps) * 4
        if isinstance(x, (float, np.floating)):
            tol = max(tol, ctx.mpf(2) ** -51)
        if xv > 1 or xv < lo - tol * (1 + abs(lo)):
            raise ValueError(f"x = cos(alpha) = {mpmath.nstr(xv, 12)} outside the feasible "
                             f"domain [{mpmath.nstr(lo, 12)}, 1] of {self!r}")
        if xv < lo:
            xv = lo
        return cf, 1 - xv, 1 + xv

    # ----------------------------------------------------------------- public values
    def gbar(self, x, dps=None):
        """cos(beta) at x = cos(alpha) (eq. sp-cos-1 in the stable form of the module doc)."""
        check_dps(dps)
        if dps is None:
            cf, u, v, dU = self._u_float(x)
            return self._w_float(cf, u, v, dU) - 1.0
        with working(dps) as ctx:
            cf, u, v = self._u_mp(ctx, x, dps)
            return result(self._w_mp(ctx, cf, u, v) - 1, dps)

    def gbar_prime(self, x, dps=None):
        """d cos(beta)/d cos(alpha) (eq:supp-sp-dg; negative; -inf at a q = 0 end)."""
        check_dps(dps)
        if dps is None:
            cf, u, v, dU = self._u_float(x)
            return -self._jet_float(cf, u, v, order=1, dU=dU)[1]
        with working(dps) as ctx:
            cf, u, v = self._u_mp(ctx, x, dps)
            return result(-self._jet_mp(ctx, cf, u, v, order=1)[1], dps)

    def gbar_second(self, x, dps=None):
        """d^2 cos(beta)/d cos(alpha)^2 (eq:supp-sp-ddg; > 0 for non-parallelograms)."""
        check_dps(dps)
        if dps is None:
            cf, u, v, dU = self._u_float(x)
            return self._jet_float(cf, u, v, order=2, dU=dU)[2]
        with working(dps) as ctx:
            cf, u, v = self._u_mp(ctx, x, dps)
            return result(self._jet_mp(ctx, cf, u, v, order=2)[2], dps)

    @staticmethod
    def _half_sines(cf, u, v, dU, sqrt):
        """(sin^2(beta/2), sin^2(delta/2)) from the half-angle products (module doc):
        sin(beta/2) = (P+ Q1 + P- Q2)/(sin E sqrt(sA sB)),
        sin(delta/2) = (P- Q1 + P+ Q2)/(sin E sqrt(sC sD)), Q1 = sqrt(p2- p1+),
        Q2 = sqrt(p2+ p1-): sums of non-negative terms, accurate as beta, delta -> 0.
        Each factor pair is formed as (direct sum of same-sign terms, product / it).
        K-scaled; needs u > 0 unless a != d (used only where cos(beta) > 0)."""
        s_dl, c_dl, s_s1, c_s1, s_s2, c_s2, Kp2, sab, scd = cf.half
        hp = cf.p / 2
        S2 = s_dl * s_dl + hp * u
        S = sqrt(S2)
        C2 = c_s1 * c_s1 + Kp2 * v
        C = sqrt(C2)
        if s_dl >= 0:
            Pp = S * c_dl + C * s_dl
            Pm = hp * u / Pp
        else:
            Pm = S * c_dl - C * s_dl
            Pp = hp * u / Pm
        if c_s1 >= 0:
            p1p = s_s1 * C + c_s1 * S
            p1m = hp * v / p1p
        else:
            p1m = s_s1 * C - c_s1 * S
            p1p = hp * v / p1m
        W = hp * dU  # = m - p u/2, exact near its zero (gamma = pi): dU = Uq - u
        if c_s2 >= 0:
            p2p = s_s2 * C + c_s2 * S
            p2m = W / p2p
        else:
            p2m = s_s2 * C - c_s2 * S
            p2p = W / p2m
        Q1 = sqrt(p2m * p1p)
        Q2 = sqrt(p2p * p1m)
        sE2 = 4 * S2 * C2
        sb = Pp * Q1 + Pm * Q2
        sd = Pm * Q1 + Pp * Q2
        return sb * sb / (sE2 * sab), sd * sd / (sE2 * scd)

    def angles(self, x, dps=None):
        """(alpha, beta, gamma, delta) at x = cos(alpha), each in [0, pi].

        Half-angle forms with atan2 (full relative accuracy near 0 and pi):
        alpha = 2 atan2(sqrt u, sqrt v), gamma = 2 atan2(sqrt(p u), sqrt(2m - p u)),
        beta = 2 atan2(sin(beta/2), cos(beta/2)) with cos^2(beta/2) = w/2 and, where
        cos(beta) > 0, sin^2(beta/2) from :meth:`_half_sines` (Moebius: Q v / D) instead of
        1 - w/2; delta likewise, cos^2(delta/2) = (w/2) s_a s_b/(s_c s_d).
        """
        check_dps(dps)
        if dps is None:
            cf, u, v, dU = self._u_float(x)
            w = self._w_float(cf, u, v, dU)
            cb2 = w / 2.0
            cd2 = np.minimum(cb2 * cf.ratio_bd, 1.0)
            sb2, sd2 = np.maximum(1.0 - cb2, 0.0), np.maximum(1.0 - cd2, 0.0)
            if np.any(w > 1.0):
                if cf.mobius:
                    hb = cf.h0 * v / (cf.h0 * v + cf.h1 * u)
                    hd = hb
                else:
                    with np.errstate(divide="ignore", invalid="ignore"):
                        hb, hd = self._half_sines(cf, u, v, dU, np.sqrt)
                sb2 = np.where(w > 1.0, hb, sb2)
                sd2 = np.where(cd2 > 0.5, hd, sd2)
            gam_s = np.maximum(cf.p * dU, 0.0)  # 2m - p u
            al = 2.0 * np.arctan2(np.sqrt(u), np.sqrt(v))
            be = 2.0 * np.arctan2(np.sqrt(sb2), np.sqrt(cb2))
            ga = 2.0 * np.arctan2(np.sqrt(cf.p * u), np.sqrt(gam_s))
            de = 2.0 * np.arctan2(np.sqrt(sd2), np.sqrt(cd2))
            if np.ndim(al) == 0:
                return tuple(float(t) for t in (al, be, ga, de))
            return (al, be, ga, de)
        with working(dps) as ctx:
            cf, u, v = self._u_mp(ctx, x, dps)
            w = self._w_mp(ctx, cf, u, v)
            cb2 = w / 2
            cd2 = min(cb2 * cf.ratio_bd, ctx.one)
            sb2, sd2 = max(1 - cb2, ctx.zero), max(1 - cd2, ctx.zero)
            if w > 1 or cd2 > 0.5:
                if cf.mobius:
                    hb = hd = cf.h0 * v / (cf.h0 * v + cf.h1 * u)
                else:
                    hb, hd = self._half_sines(cf, u, v, cf.Uq - u, ctx.sqrt)
                if w > 1:
                    sb2 = hb
                if cd2 > 0.5:
                    sd2 = hd
            gam_s = max(cf.p * (cf.Uq - u), ctx.zero)
            al = 2 * ctx.atan2(ctx.sqrt(u), ctx.sqrt(v))
            be = 2 * ctx.atan2(ctx.sqrt(sb2), ctx.sqrt(cb2))
            ga = 2 * ctx.atan2(ctx.sqrt(cf.p * u), ctx.sqrt(gam_s))
            de = 2 * ctx.atan2(ctx.sqrt(sd2), ctx.sqrt(cd2))
            return result((al, be, ga, de), dps)

    # ----------------------------------------------------------------- inverse
    def gbar_inverse(self, y, dps=None):
        """x = cos(alpha) with gbar(x) = y = cos(beta), y in [-1, gbar(x_min)].

        Closed form: with w = 1 + y, w D(u) = N0 u and sqrt(q) = alpha_w u - 2 h0
        (alpha_w = N0/w + h0 - h1) squares to the quadratic
        (alpha_w^2 - qb) u^2 - (4 alpha_w h0 - qb (2 + Uq)) u + (s_a s_c - s_b s_d)^2 = 0;
        its root with alpha_w u >= 2 h0 in (0, U) starts a bracketed Newton solve on the
        (increasing) forward map w(u) in the working precision (Moebius, exactly:
        u = 2 Q w/(P (2 - w) + Q w)).
        Returns floats (dps None, scalar) or mpf.
        """
        check_dps(dps)
        with working(17 if dps is None else dps) as ctx:
            cf = self.coefficients(ctx=ctx)
            lo = 1 - cf.U
            y_hi = self._w_mp(ctx, cf, cf.U) - 1
            yv = real_input_mp(ctx, y, "y = cos(beta)",
                               f"the range [-1, {mpmath.nstr(y_hi, 12)}] of gbar on the domain")
            tol = ctx.mpf(10) ** (-(17 if dps is None else dps)) * 4
            if dps is None or isinstance(y, (float, np.floating)):
                tol = max(tol, ctx.mpf(2) ** -50)
            if not ctx.isfinite(yv) or yv < -1 - tol or yv > y_hi + tol * (1 + abs(y_hi)):
                raise ValueError(f"y = cos(beta) = {mpmath.nstr(yv, 12)} outside the range "
                                 f"[-1, {mpmath.nstr(y_hi, 12)}] of gbar on the domain")
            w = min(max(yv + 1, ctx.zero), y_hi + 1)
            if w == 0:
                u = ctx.zero
            elif cf.mobius:
                P, Q = cf.h1, cf.h0
                u = 2 * Q * w / (P * (2 - w) + Q * w)
            else:
                guess = None
                al = cf.N0 / w + cf.h0 - cf.h1
                A = al * al - cf.qb
                B = 4 * al * cf.h0 - cf.qb * (2 + cf.Uq)
                C = 4 * cf.h0 * cf.h0 - 2 * cf.qa
                r = ctx.sqrt(max(B * B - 4 * A * C, ctx.zero))
                for c in ((2 * C / (B + r) if B + r != 0 else None),
                          ((B + r) / (2 * A) if A != 0 else None)):
                    if c is not None and 0 < c < cf.U and al * c >= 2 * cf.h0:
                        guess = c
                        break

                def fun(uu):  # w(u) - w: increasing on [0, U]
                    f0, f1, _ = self._jet_mp(ctx, cf, uu, order=1)
                    return f0 - w, f1
                u = solve_increasing(fun, ctx.zero, cf.U, ctx.mpf(2) ** (-ctx.prec + 4),
                                     ctx=ctx, x0=guess)
            x = max(1 - u, lo)
            if dps is None:
                return float(x)
            return result(x, dps)
