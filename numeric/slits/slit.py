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
  a one-sided mpmath.diff of the 3D reference (tests/slits/test_slit.py).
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

Accuracy (float64 vs 60 digits; tests/slits/test_slit.py, tests/slits/test_backend.py and a
seeded scan of general, kite, thin, near-pi slits and K in {0, 1e-30, 1e-8, 0.3, 1, 3}):
gbar to <= 6e-16 absolute,
gbar', gbar'' to <= 1e-14 relative on the whole domain including the compact end x = 1 and
points 1e-14 (relative) from the far end x_min: the zero of q at gamma = pi is kept exact by
writing qa - qb u = qb ((Uq - 1) + x) with Uq - 1 as a double-double, and alpha = pi is
v = 1 + x; slits with a + b within 1e-8 of pi/sqrt(K) included.  Known loss: ``angles``
computes beta and delta from 1 - cos^2(beta/2) and loses relative accuracy when they tend
to 0, which happens only for nearly-Moebius slits at alpha -> pi (absolute error stays
~1e-16/beta).  mpmath evaluation adds ``GUARD_DIGITS`` and rounds once.

Input lengths and K are stored exactly (floats as their exact binary value, strings parsed
by the safe grammar of :mod:`numeric.input.parse`, SymPy numbers kept symbolic and evaluated
at each precision).

Certified values: :meth:`Slit.enclose` returns a python-flint ``arb`` ball proved to contain
the exact value (the same kernel in ball arithmetic, :mod:`numeric.slits.enclose`).

Layout: the formulas live once in :mod:`numeric.slits.kernel`, written against the backends of
:mod:`numeric.slits.backend` (float64 arrays, float64 scalars, mpmath) and
:mod:`numeric.slits.backend_arb` (Arb balls); the coefficients are
transcribed once in :mod:`numeric.slits.coefficients`; this module validates input, chooses
the backend and rounds results.  Vectorised float64 input runs in chunks of ``_CHUNK``
points.  Closure a + b = c + d is checked exactly; a float slit that closes only up to
a few ulps is *snapped*: d := a + b - c (exactly), ``slit.snapped`` is True.
"""
from __future__ import annotations

import math
from fractions import Fraction

import mpmath
import numpy as np

from numeric.input.numbers import eval_exact, real_input_float, real_input_mp, show_number
from numeric.input.precision import result, working
from numeric.slits import kernel as _k
from numeric.slits.backend import FLOAT64, FLOAT64_SCALAR, mp_backend
from numeric.slits.coefficients import SlitCoefficients, for_backend, mp_coefficients
from numeric.slits.common import _dps, _exact_arg, check_scale, solve_increasing

__all__ = ["Slit", "SlitCoefficients", "solve_increasing", "SNAP_ULPS"]

#: closure a+b-c-d of float input up to this many ulps of a+b is treated as rounding
SNAP_ULPS = 8
_SYMPY_ZERO = mpmath.mpf("1e-40")
#: extra bits of the mpmath coefficient evaluation (see Slit._mp_dict)
_COEFF_GUARD_BITS = 96
_X_NAME = "x = cos(alpha)"
#: points per chunk of the vectorised float64 evaluation (temporaries stay in cache)
_CHUNK = 8192
_SIDES = "0 < a, b, c, d with a + b = c + d < pi/sqrt(K)"
_KRANGE = ("any real K: sphere K > 0 with a + b < pi/sqrt(K), plane K = 0, hyperbolic sheet "
           "K < 0 with (a + b) sqrt(-K) <= 50")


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


class Slit:
    """A slit (convex void) with sides a, b, c, d on curvature K (SM Sec. II; K < 0, a
    hyperbolic sheet, is beyond the paper: the same closed forms continued analytically in K,
    checked against the hyperboloid construction of :mod:`numeric.slits.reference_hyperbolic`).

    Validation on construction (``ValueError`` naming the argument and the allowed range):
    K real; every side > 0; a + b = c + d (closure; float input within ``SNAP_ULPS`` ulps is
    snapped, d := a + b - c); for K > 0, a + b < pi/sqrt(K) (a convex spherical quadrilateral has
    perimeter 2(a+b) < 2 pi/sqrt(K); this implies every side < pi/sqrt(K)).  Numbers follow
    :mod:`numeric.input.numbers` (strings only through the safe grammar).

    Methods take ``dps=None`` (float64; numpy arrays vectorised) or an int (mpmath, ``dps``
    correct digits).  At the far domain end x_lo (alpha = pi or gamma = pi; q = 0) the
    derivatives diverge: ``gbar_prime(x_lo) = -inf``, ``gbar_second(x_lo) = +inf`` (float
    ``-inf``/``inf``, mpmath ``-inf``/``+inf``), for x_lo as :meth:`domain` returns it at the
    same precision (``dps=None``: the float end; ``dps``: the end rounded to dps digits);
    mpmath evaluates any other input as given.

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
            ex, flo = _exact_arg(v, f"side {name}", _SIDES)
            vals.append(ex)
            inexact |= flo
        Kx, Kflo = _exact_arg(K, "curvature K", _KRANGE)
        inexact_any = inexact or Kflo
        for name, v in zip("abcd", vals):
            if _num(v, 30) <= 0:
                raise ValueError(f"side {name} must be a positive length, got {v}; "
                                 f"allowed: {_SIDES}")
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
                    raise ValueError(f"side d must be a positive length; allowed: {_SIDES}")
            else:
                raise ValueError(
                    "closure a + b = c + d violated (a slit is one geodesic cut at the compact "
                    f"state): a + b - c - d = {mpmath.nstr(dnum, 6)}; allowed: 0 (float input "
                    f"within {SNAP_ULPS} ulps is snapped)")
        self.a, self.b, self.c, self.d, self.K = a_, b_, c_, d_, Kx
        self.inexact = inexact_any
        self.planar = (Kx == 0)
        self.hyperbolic = _num(Kx, 30) < 0
        if not self.planar:
            check_scale(a_, b_, Kx, self.hyperbolic, _SIDES, _KRANGE)
        self.is_mobius = (a_ == c_ and b_ == d_)
        self._a_minus_c = _exact_add((1, a_), (-1, c_))
        self._a_minus_d = _exact_add((1, a_), (-1, d_))
        self._force_general = False
        self._cache = {}

    # ----------------------------------------------------------------- representation
    def _repr_png_(self):  # notebook display: the void with its four angles
        from numeric.exports.reprs import slit_png
        return slit_png(self)

    def _repr_html_(self):  # notebook display: parameters and picture
        from numeric.exports.reprs import slit_repr_html
        return slit_repr_html(self)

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
        dps = _dps(dps)
        if dps is None:
            with working(17) as ctx:
                return tuple(float(eval_exact(ctx, v)) for v in self.lengths + (self.K,))
        with working(dps) as ctx:
            return tuple(result(eval_exact(ctx, v), dps) for v in self.lengths + (self.K,))

    # ----------------------------------------------------------------- coefficients
    def _mp_dict(self, ctx):
        """Coefficients in ``ctx``, computed with ``_COEFF_GUARD_BITS`` more bits (sines of
        arguments near pi/sqrt(K) and Uq near 0 cancel; the extra bits are cheap, the
        coefficients are cached per precision)."""
        prec = ctx.prec
        ctx.prec = prec + _COEFF_GUARD_BITS  # a private context (working), never the global
        try:
            return mp_coefficients(ctx, self.lengths, self.K, self.planar,
                                   self.is_mobius and not self._force_general,
                                   self._a_minus_c, self._a_minus_d)
        finally:
            ctx.prec = prec

    def _coeffs_float(self):
        key = ("f", self._force_general)
        cf = self._cache.get(key)
        if cf is None and not self.planar and abs(float(self.K)) < 1e-300:
            # |K| below the float64 range: the planar coefficients are the float64 values (the
            # difference is O(K (a+b)^2), hundreds of digits below the last bit)
            cf = Slit(*self.lengths, K=0)._coeffs_float()
        if cf is None:
            with working(17) as ctx:
                raw = self._mp_dict(ctx)
                cf = for_backend(FLOAT64, raw)
                for k, v in raw.items():  # float64 must represent every coefficient
                    if isinstance(v, bool) or v is None:
                        continue
                    for m, f in zip(v if isinstance(v, tuple) else (v,),
                                    getattr(cf, k) if isinstance(v, tuple) else (getattr(cf, k),)):
                        if not math.isfinite(f) or (f == 0) != (m == 0):
                            raise ValueError(
                                f"{self!r}: the side lengths are outside the float64 range of "
                                f"this slit's coefficients ({k} = {mpmath.nstr(m, 6)}); "
                                "use dps=... (mpmath)")
            self._cache[key] = cf
        return cf

    def _coeffs_ctx(self, ctx):
        """Coefficients as mpf of ``ctx`` (cached per context and precision)."""
        fg = self._force_general
        okey = ("obj", id(ctx), ctx.prec, fg)
        hit = self._cache.get(okey)
        if hit is not None and hit[0] is ctx:
            return hit[1]
        key = ("m", ctx.prec, fg)
        raw = self._cache.get(key)
        bk = mp_backend(ctx)
        if raw is None:
            obj = for_backend(bk, self._mp_dict(ctx))
            self._cache[key] = {k: _raw(v) for k, v in obj.as_dict().items()}
        else:
            obj = SlitCoefficients(**{k: _cooked(ctx.make_mpf, v) for k, v in raw.items()})
        if len(self._cache) > 256:
            self._cache.clear()
        # objects bound to this (thread-local, pooled) context; the entry keeps the context
        # alive, so its id cannot be reused while cached
        self._cache[okey] = (ctx, obj)
        return obj

    def coefficients(self, dps=None, ctx=None):
        """:class:`SlitCoefficients` at ``dps`` (floats for None).  With ``ctx`` (an mpmath
        context from :func:`numeric.input.precision.working`) values are mpf of that
        context; with an int ``dps`` they are global-context mpf carrying dps + guard
        digits."""
        dps = _dps(dps)
        if ctx is not None:
            return self._coeffs_ctx(ctx)
        if dps is None:
            return self._coeffs_float()
        with working(dps) as c2:
            obj = self._coeffs_ctx(c2)
            return SlitCoefficients(**{k: _cooked(mpmath.mp.make_mpf, _raw(v))
                                       for k, v in obj.as_dict().items()})

    # ----------------------------------------------------------------- domain
    def domain(self, dps=None):
        """Feasible x = cos(alpha): the closed interval ``(x_min, 1)``.

        x_min = 1 - U, U = min(2, 2 s_b s_c/(s_a s_d)): at x_min alpha = pi (U = 2) or
        gamma = pi; at x = 1 the void is compact (alpha = gamma = 0, beta = delta = pi).
        """
        dps = _dps(dps)
        if dps is None:
            return (1.0 - self._coeffs_float().U, 1.0)
        with working(dps) as ctx:
            cf = self._coeffs_ctx(ctx)
            return (result(1 - cf.U, dps), result(ctx.one, dps))

    def slope_at_compact(self, dps=None):
        """gbar'(1) = -(s_d/s_b) s_{a+b}^2/(sqrt(s_a s_c) + sqrt(s_b s_d))^2 (compact limit)."""
        return self.gbar_prime(1, dps)

    def _domain_text(self, lo):
        return f"the feasible domain [{show_number(lo)}, 1] of {self!r}"

    def _x_float(self, x, want_end=False):
        """(backend, coefficients, x clipped into the domain, at_end) for float64 input x
        (Python float: the scalar backend; array: numpy); at_end (x is the far end x_lo,
        see :meth:`_in_mp`) only if ``want_end``, else None."""
        cf = self._coeffs_float()
        lo = 1.0 - cf.U
        if type(x) is not float or not math.isfinite(x):
            x = real_input_float(x, _X_NAME, self._domain_text(lo))
            if x.ndim == 0:
                x = float(x)
        tol = 4 * 2.0 ** -52 * (1 + abs(lo))
        x_one = 1.0
        if type(x) is float:
            if not lo - tol <= x <= 1.0:
                raise ValueError(f"{_X_NAME} = {show_number(x)} outside "
                                 f"{self._domain_text(lo)} (no convex void there)")
            # (lo = 1.0: both ends round to the compact one, which wins)
            end = want_end and lo < x_one and x <= lo
            return FLOAT64_SCALAR, cf, (lo if x < lo else x), end
        end = None
        if x.size:
            x_min = x.min()
            if not (x_min >= lo - tol and x.max() <= 1.0):
                bad = (x > 1.0) | (x < lo - tol)
                raise ValueError(f"{_X_NAME} = {show_number(x[bad].ravel()[0])} outside "
                                 f"{self._domain_text(lo)} (no convex void there)")
            if x_min < lo:
                x = np.maximum(x, lo)
            if want_end and lo < x_one and x_min <= lo:
                end = x <= lo
        return FLOAT64, cf, x, end

    def _float_eval(self, x, fn, n_out=1, want_end=False):
        """fn(bk, cf, u, v, dU, at_end) on float64 input: one call for a scalar, chunks of
        ``_CHUNK`` points (cache sized temporaries) into preallocated outputs for arrays."""
        bk, cf, x, end = self._x_float(x, want_end)
        if bk.scalar:
            return fn(bk, cf, *_k.slit_inputs(bk, cf, x), _end(cf, end))
        flat = x.reshape(-1)
        ends = None if end is None else end.reshape(-1)
        outs = [np.empty_like(flat) for _ in range(n_out)]
        inputs = _k.slit_inputs
        with bk.errstate():
            for i in range(0, flat.size, _CHUNK):
                part = slice(i, i + _CHUNK)
                e = None
                if ends is not None:
                    e = ends[part]
                    e = _end(cf, e) if e.any() else None
                r = fn(bk, cf, *inputs(bk, cf, flat[part]), e)
                if n_out == 1:
                    outs[0][part] = r
                else:
                    for o, ri in zip(outs, r):
                        o[part] = ri
        outs = [o.reshape(x.shape) for o in outs]
        return outs[0] if n_out == 1 else tuple(outs)

    def _mp_limits(self, ctx, cf, dps):
        """Cached per precision: (lo, lower acceptance bound for exact / float input, upper
        bound of the end test, the end rounded to dps digits, the allowed-range text); raw
        mpf tuples (text as str)."""
        key = ("lim", ctx.prec, dps, self._force_general)
        lim = self._cache.get(key)
        if lim is None:
            lo = 1 - cf.U
            tol = ctx.mpf(10) ** (-dps) * 4
            tol_f = max(tol, ctx.mpf(2) ** -51)
            scale = 1 + abs(lo)
            lim = self._cache[key] = (
                lo._mpf_, (lo - tol * scale)._mpf_, (lo - tol_f * scale)._mpf_,
                (lo + tol * scale)._mpf_, ctx.convert(result(lo, dps))._mpf_,
                f"the feasible domain [{mpmath.nstr(lo, 12)}, 1] of {self!r}")
        return lim

    def _in_mp(self, ctx, x, dps, want_end=False):
        """(backend, coefficients, u, v, dU, at_end) in ctx.  x is the far end itself if it
        is at or below the working-precision end, or equals the end as :meth:`domain`
        returns it at this ``dps``; any other input (also a float) is evaluated as given
        (float input may lie up to its own rounding below the end: it is clipped)."""
        cf = self._coeffs_ctx(ctx)
        bk = mp_backend(ctx)
        lo_r, below, below_f, near, lo_d, allowed = self._mp_limits(ctx, cf, dps)
        mk = ctx.make_mpf
        xv = real_input_mp(ctx, x, _X_NAME, allowed)
        lo = mk(lo_r)
        if xv > 1 or xv < mk(below_f if isinstance(x, (float, np.floating)) else below):
            raise ValueError(f"{_X_NAME} = {mpmath.nstr(xv, 12)} outside {allowed}")
        end = want_end and xv <= lo
        if want_end and not end and xv < mk(near):
            end = xv == mk(lo_d) and xv < 1
        if xv < lo:
            xv = lo
        return (bk, cf) + _k.slit_inputs(bk, cf, xv) + (_end(cf, end),)

    # ----------------------------------------------------------------- public values
    def gbar(self, x, dps=None):
        """cos(beta) at x = cos(alpha) (eq. sp-cos-1 in the stable form of the module doc)."""
        dps = _dps(dps)
        if dps is None:
            return self._float_eval(x, _f_gbar)
        with working(dps) as ctx:
            bk, cf, u, v, dU, end = self._in_mp(ctx, x, dps)
            return result(_k.w(bk, cf, u, v, dU) - 1, dps)

    def gbar_prime(self, x, dps=None):
        """d cos(beta)/d cos(alpha) (eq:supp-sp-dg): finite and negative on the domain, with
        the compact limit of :meth:`slope_at_compact` at x = 1; -inf at the far end x_lo
        (alpha or gamma = pi, q = 0) except for Moebius slits (finite there)."""
        dps = _dps(dps)
        if dps is None:
            return self._float_eval(x, _f_gbar_prime, want_end=True)
        with working(dps) as ctx:
            bk, cf, u, v, dU, end = self._in_mp(ctx, x, dps, True)
            return result(-_k.jet(bk, cf, u, v, dU, 1, end)[1], dps)

    def gbar_second(self, x, dps=None):
        """d^2 cos(beta)/d cos(alpha)^2 (eq:supp-sp-ddg; > 0 for non-parallelograms); +inf
        at the far end x_lo (alpha or gamma = pi) except for Moebius slits."""
        dps = _dps(dps)
        if dps is None:
            return self._float_eval(x, _f_gbar_second, want_end=True)
        with working(dps) as ctx:
            bk, cf, u, v, dU, end = self._in_mp(ctx, x, dps, True)
            return result(_k.jet(bk, cf, u, v, dU, 2, end)[2], dps)

    def angles(self, x, dps=None):
        """(alpha, beta, gamma, delta) at x = cos(alpha), each in [0, pi] (half-angle forms
        with atan2, :func:`numeric.slits.kernel.angles`: full relative accuracy near 0 and
        pi)."""
        dps = _dps(dps)
        if dps is None:
            return self._float_eval(x, _f_angles, n_out=4)
        with working(dps) as ctx:
            bk, cf, u, v, dU, end = self._in_mp(ctx, x, dps)
            return result(_k.angles(bk, cf, u, v, dU), dps)

    def enclose(self, name, x, digits=30):
        """Certified ``arb`` ball containing ``name`` ("gbar", "gbar_prime", "gbar_second")
        at the exact ``x`` (a float is its exact binary value; strings through the safe
        grammar; SymPy and Fraction exact), with relative radius <= 10^-digits (absolute
        10^-2digits near 0); an ``arb`` x of positive radius gives an enclosure of the range
        over that interval.  Ball arithmetic on the kernel formulas with coefficients enclosed
        from the exact sides; what is rigorous: :mod:`numeric.slits.enclose`.  ``ValueError``
        outside the domain (a float is its exact value: the float end of :meth:`domain` may
        lie just outside), for an interval straddling its end, for a derivative at the exact
        end alpha = pi (infinite), or when ``digits`` are not reached (the message names the
        point and the precision)."""
        from numeric.slits.enclose import enclose_slit

        return enclose_slit(self, name, x, digits)

    # ----------------------------------------------------------------- inverse
    def gbar_inverse(self, y, dps=None):
        """x = cos(alpha) with gbar(x) = y = cos(beta), y in [-1, gbar(x_min)].

        Closed form: with w = 1 + y, w D(u) = N0 u and sqrt(q) = alpha_w u - 2 h0
        (alpha_w = N0/w + h0 - h1) squares to the quadratic
        (alpha_w^2 - qb) u^2 - (4 alpha_w h0 - qb (2 + Uq)) u + (s_a s_c - s_b s_d)^2 = 0;
        its root with alpha_w u >= 2 h0 in (0, U) starts a bracketed Newton solve on the
        (increasing) forward map w(u) in the working precision (Moebius, exactly:
        u = 2 Q w/(P (2 - w) + Q w)).  In the N0-scaled coefficients N0 = 1.
        Returns floats (dps None, scalar) or mpf.
        """
        dps = _dps(dps)
        with working(17 if dps is None else dps) as ctx:
            bk = mp_backend(ctx)
            cf = self._coeffs_ctx(ctx)
            lo = 1 - cf.U
            y_hi = _k.w(bk, cf, cf.U) - 1
            allowed = f"the range [-1, {mpmath.nstr(y_hi, 12)}] of gbar on the domain"
            yv = real_input_mp(ctx, y, "y = cos(beta)",
                               allowed)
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
                P, Q = cf.h1n, cf.h0n
                u = 2 * Q * w / (P * (2 - w) + Q * w)
            else:
                guess = None
                al = 1 / w + cf.h0n - cf.h1n
                A = al * al - cf.qbn
                B = 4 * al * cf.h0n - cf.qbn * (2 + cf.Uq)
                C = 4 * cf.h0n * cf.h0n - 2 * cf.qbn * cf.Uq
                r = ctx.sqrt(max(B * B - 4 * A * C, ctx.zero))
                for c in ((2 * C / (B + r) if B + r != 0 else None),
                          ((B + r) / (2 * A) if A != 0 else None)):
                    if c is not None and 0 < c < cf.U and al * c >= 2 * cf.h0n:
                        guess = c
                        break

                def fun(uu):  # w(u) - w: increasing on [0, U]
                    f0, f1, _ = _k.jet(bk, cf, uu, order=1)
                    return f0 - w, f1
                u = solve_increasing(fun, ctx.zero, cf.U, ctx.mpf(2) ** (-ctx.prec + 4),
                                     ctx=ctx, x0=guess)
            x = max(1 - u, lo)
            if dps is None:
                return float(x)
            return result(x, dps)


def _f_gbar(bk, cf, u, v, dU, end):
    return _k.w(bk, cf, u, v, dU) - bk.one


def _f_gbar_prime(bk, cf, u, v, dU, end):
    return -_k.jet(bk, cf, u, v, dU, 1, end)[1]


def _f_gbar_second(bk, cf, u, v, dU, end):
    return _k.jet(bk, cf, u, v, dU, 2, end)[2]


def _f_angles(bk, cf, u, v, dU, end):
    return _k.angles(bk, cf, u, v, dU)


def _end(cf, end):
    """The at_end argument of the kernel jet: None where it cannot matter."""
    if cf.mobius or end is None or end is False:
        return None
    return end


def _raw(v):
    if isinstance(v, bool) or v is None:
        return v
    if isinstance(v, tuple):
        return tuple(t._mpf_ for t in v)
    return v._mpf_


def _cooked(mk, v):
    if isinstance(v, bool) or v is None:
        return v
    if isinstance(v, tuple) and not isinstance(v[0], int):
        return tuple(mk(t) for t in v)
    return mk(v)
