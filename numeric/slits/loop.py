r"""Loop function of a 3x3 SQK tessellation and its compatible states (eq:sp-comp).

Four slits C1..C4 around the inner panel, cos(alpha_i) = -cos(beta_{i+1}) (eq:supp-cosalphai),
g_i(x) = gbar_i(-x) (eq:supp-sp-gi), g = g1 o g2 o g3 o g4 acting on x = cos(beta_1):
x -> g4(x) = cos(beta_4) -> g3 -> cos(beta_3) -> g2 -> cos(beta_2) -> g1 -> cos(beta_1).

Working variables.  With t = 1 + x, slit i maps u_i = 1 - cos(alpha_i) = 1 + cos(beta_{i+1})
to w_i = 1 + cos(beta_i) = u_i N0_i / D_i(u_i) (see :mod:`numeric.slits.slit`), so

    1 + g(x) = F(t) = f1(f2(f3(f4(t)))),   g'(x) = prod f_i'(u_i),

and everything near the compact state t -> 0 keeps full relative accuracy.  In particular

    rho(t) := (1 + g(x)) / (1 + x) = prod_i N0_i / D_i(u_i)

is the slope of the secant of the convex F through the origin, hence strictly increasing,
with rho(0) = g'(-1) = prod_i (s_d/s_b) s_{a+b}^2 / (sqrt(s_a s_c) + sqrt(s_b s_d))^2
(closed form of the compact limit, no 0/0).  The compatible states other than x = -1 are
the roots of rho(t) = 1 (at most one, SM Fig. S3): there is one iff g'(-1) < 1 and
rho(c_r + 1) >= 1.

Feasible domain [-1, c_r]: slit i needs u_i <= U_i (alpha_i or gamma_i = pi).  All u_i increase
with x, so c_r + 1 is the smallest t at which some u_j(t) = U_j (or t = U_4); each such t is
found by bracketed Newton on the convex increasing u_j(t), float64 first, then polished in
mpmath.

Accuracy of the float64 path (measured against 60 digits on 39 seeded random loops of
numeric/samples.py, incl. kites, rhombi, near-rhombi, K = 0 and tiny K): with
delta = (c_r - x)/(1 + c_r),

* g(x): <= 4e-16 absolute in the interior and at -1; near c_r the loop function has a
  square-root branch point (g' ~ delta^(-1/2), unless c_r = 1 is a Moebius end) and the
  error grows like 1e-16/sqrt(delta): 2e-13 at delta = 1e-6, 2e-12 at delta = 1e-8, so
  >= 12 digits for delta >= 1e-8;
* g'(x), g''(x): <= 2e-15 relative in the interior (g'' in the rationalised form of
  numeric.slits.slit: no cancellation for near-parallelograms or small K), growing like
  2e-16/delta near c_r (1e-13 at 1e-3, 5e-10 at 1e-6): >= 12 digits for delta >= 1e-3.

The mpmath path adds GUARD_DIGITS (15) and loses the same log10(1/delta) digits near c_r
(so ``dps`` digits are correct for delta >= 1e-15 in values, 1e-14 in derivatives).

Robustness details: inputs up to their own rounding beyond c_r are evaluated at c_r; inside
the chain each slit's input is clamped to its end U_i, so a float c_r that rounds past the
true c_r still gives g(c_r) (never an extrapolated cos > 1).  The float64 decision on the
second compatible state is redone at 20 digits when it is within rounding (g'(-1) or
rho(c_r + 1) within 1e-10 of 1, or a root within 1e-9 of c_r).

The formulas are those of :mod:`numeric.slits.kernel` (``chain_*``), evaluated by one of the
backends of :mod:`numeric.slits.backend`: numpy arrays in chunks of ``_CHUNK`` points (cache
sized), Python floats for scalars, mpmath for ``dps``.

Certified numerics: :meth:`Loop.enclose` (a ball containing g, g' or g'' at an exact point,
:mod:`numeric.slits.enclose`) and ``compatible_states(certify=True)`` (balls each holding
exactly one root, the rest of the domain proved root-free, :mod:`numeric.slits.certify_states`).

The planar loop of four parallelograms (K = 0, a_i = c_i, b_i = d_i) is the identity
(eq:sp-para-loop with P = Q): every state is compatible (``is_floppy``), and
:meth:`Loop.compatible_states` raises :class:`FloppyLoopError`.
"""
from __future__ import annotations

from fractions import Fraction

import mpmath
import numpy as np

from numeric.input.numbers import real_input_float, real_input_mp, show_number
from numeric.input.precision import result, working
from numeric.slits import kernel as _k
from numeric.slits.backend import FLOAT64, FLOAT64_SCALAR, mp_backend
from numeric.slits.common import _dps, solve_increasing
from numeric.slits.slit import Slit

__all__ = ["Loop", "FloppyLoopError"]

_CHUNK = 8192
_X_NAME = "x = cos(beta_1)"


class FloppyLoopError(ValueError):
    """g(x) = x identically (planar parallelogram loop): infinitely many compatible states."""


def _as_slits(slits, K):
    """Four Slit objects from ``slits`` (Slits, or 4-tuples (a, b, c, d) with K given)."""
    what = ("a sequence of 4 slits C1..C4 (Slit objects, or (a, b, c, d) tuples with K "
            "given)")
    if slits is None or isinstance(slits, (str, bytes)) or not hasattr(slits, "__iter__"):
        raise ValueError(f"slits must be {what}, got {slits!r}")
    slits = list(slits)
    if len(slits) != 4:
        raise ValueError(f"a 3x3 loop needs exactly 4 slits ({what}), got {len(slits)}")
    out = []
    for i, s in enumerate(slits, start=1):
        if not isinstance(s, Slit):
            if isinstance(s, (str, bytes)) or not hasattr(s, "__iter__"):
                raise ValueError(f"slit C{i} must be a Slit or a tuple (a, b, c, d), got {s!r}")
            sides = tuple(s)
            if len(sides) != 4:
                raise ValueError(f"slit C{i} must be a Slit or a tuple (a, b, c, d), got "
                                 f"{len(sides)} values")
            if K is None:
                raise ValueError(f"slit C{i} is given by its sides: give the curvature K "
                                 "(any real K, see Slit) or Slit objects")
            try:
                s = Slit(*sides, K=K)
            except ValueError as err:
                raise ValueError(f"slit C{i}: {err}") from None
        out.append(s)
    return out


class Loop:
    """Loop function g = g1 o g2 o g3 o g4 of four slits on the same curvature K.

    ``slits`` = [C1, C2, C3, C4] (:class:`numeric.slits.slit.Slit`, or 4-tuples (a, b, c, d)
    with ``K`` given).  Methods: ``loop(x, dps)``, ``derivative(x, order, dps)``,
    ``domain(dps)``, ``compatible_states(dps)``, ``slope_at_compact(dps)``; attributes
    ``is_mobius``, ``is_floppy``.  Bad input raises ``ValueError`` naming the argument.

    >>> loop = Loop([(0.34, 0.62, 0.32, 0.64), (0.47, 0.41, 0.4, 0.48),
    ...              (0.56, 0.59, 0.55, 0.6), (0.42, 0.3, 0.35, 0.37)], K=1)
    >>> [round(v, 12) for v in loop.compatible_states()]
    [-1.0, -0.059694738129]
    >>> round(loop.slope_at_compact(), 12) < 1
    True
    """

    def __init__(self, slits, K=None):
        out = _as_slits(slits, K)
        Ks = {s.K for s in out}
        if len(Ks) != 1:
            vals = [float(s.K) if isinstance(s.K, Fraction) else s.K for s in out]
            raise ValueError(f"all four slits must lie on the same curvature K, got {vals}")
        self.slits = tuple(out)
        self.K = out[0].K
        self.is_mobius = all(s.is_mobius for s in out)
        self.is_floppy = self.is_mobius and out[0].planar
        self._cache = {}

    def _repr_png_(self):  # notebook display: g(x) with the diagonal and the states
        from numeric.exports.reprs import loop_png
        return loop_png(self)

    def _repr_html_(self):  # notebook display: parameters and picture
        from numeric.exports.reprs import loop_repr_html
        return loop_repr_html(self)

    def __repr__(self):
        return "Loop([" + ", ".join(repr(s) for s in self.slits) + "])"

    # ------------------------------------------------------------------ coefficients
    def _coeffs(self, ctx=None):
        """Coefficients in order of application (C4 first, C1 last): floats or mpf of ctx."""
        if ctx is None:
            return self._cf_float
        key = ("cfs", id(ctx), ctx.prec)
        hit = self._cache.get(key)
        if hit is not None and hit[0] is ctx:
            return hit[1]
        cfs = [s._coeffs_ctx(ctx) for s in self.slits[::-1]]
        if len(self._cache) > 256:
            self._cache.clear()
        self._cache[key] = (ctx, cfs)  # the entry keeps the pooled context alive
        return cfs

    @property
    def _cf_float(self):
        cf = self._cache.get("cf")
        if cf is None:
            cf = self._cache["cf"] = [s._coeffs_float() for s in self.slits[::-1]]
        return cf

    # ------------------------------------------------------------------ public API
    def __call__(self, x, dps=None):
        """g(x), x = cos(beta_1) in [-1, c_r] (numpy arrays vectorised when dps is None)."""
        dps = _dps(dps)
        if dps is None:
            xc, scalar = self._x_float(x)
            cfs = self._cf_float
            if scalar:
                bk = FLOAT64_SCALAR
                return float(_k.chain_value(bk, cfs, *_k.chain_inputs(bk, cfs[0], xc))) - 1.0
            bk = FLOAT64
            flat = xc.reshape(-1)
            out = np.empty_like(flat)
            value, inputs, cf0 = _k.chain_value, _k.chain_inputs, cfs[0]
            for i in range(0, flat.size, _CHUNK):
                out[i:i + _CHUNK] = value(bk, cfs, *inputs(bk, cf0, flat[i:i + _CHUNK]))
            out -= 1.0
            return out.reshape(xc.shape)
        with working(dps) as ctx:
            bk, cfs, xv = self._x_mp(ctx, x, dps)
            return result(_k.chain_value(bk, cfs, *_k.chain_inputs(bk, cfs[0], xv)) - 1, dps)

    def derivative(self, x, order=1, dps=None):
        """g'(x) (order 1, = prod g_i'(x_i), eq:sp-dfi) or g''(x) (order 2, chain rule with
        g_i'' = gbar_i''(-x), eq:supp-sp-ddgi).  +inf at a domain end where g' diverges."""
        if isinstance(order, bool) or order not in (1, 2):
            raise ValueError(f"order must be 1 or 2, got {order!r}")
        order = int(order)
        dps = _dps(dps)
        if dps is None:
            xc, scalar = self._x_float(x)
            cfs = self._cf_float
            if scalar:
                bk = FLOAT64_SCALAR
                return float(_k.chain_jet(bk, cfs, *_k.chain_inputs(bk, cfs[0], xc),
                                          order=order)[order])
            bk = FLOAT64
            flat = xc.reshape(-1)
            out = np.empty_like(flat)
            jet, inputs, cf0 = _k.chain_jet, _k.chain_inputs, cfs[0]
            with bk.errstate():
                for i in range(0, flat.size, _CHUNK):
                    out[i:i + _CHUNK] = jet(bk, cfs, *inputs(bk, cf0, flat[i:i + _CHUNK]),
                                            order=order)[order]
            return out.reshape(xc.shape)
        with working(dps) as ctx:
            bk, cfs, xv = self._x_mp(ctx, x, dps)
            r = _k.chain_jet(bk, cfs, *_k.chain_inputs(bk, cfs[0], xv), order=order)[order]
            return result(r, dps)

    def slope_at_compact(self, dps=None):
        """g'(-1) = prod_i (s_d/s_b) s_{a+b}^2/(sqrt(s_a s_c)+sqrt(s_b s_d))^2 (limit form).

        > 1: only the compact state is compatible; < 1: a second state exists iff
        g(c_r) >= c_r (SM Fig. S3)."""
        dps = _dps(dps)
        if dps is None:
            return float(_k.chain_rho(FLOAT64_SCALAR, self._cf_float, 0.0))
        with working(dps) as ctx:
            return result(_k.chain_rho(mp_backend(ctx), self._coeffs(ctx), ctx.zero), dps)

    def enclose(self, x, digits=30, order=0):
        """Certified ``arb`` ball containing g (``order`` 0), g' (1) or g'' (2) at the exact
        ``x`` in [-1, c_r] (c_r itself enclosed by an interval Newton test), relative radius
        <= 10^-digits (absolute 10^-2digits near 0); an ``arb`` x of positive radius gives an
        enclosure of the range over it.  See :mod:`numeric.slits.enclose` (what is rigorous);
        ``ValueError`` outside the domain or when ``digits`` are not reached."""
        from numeric.slits.enclose import enclose_loop

        return enclose_loop(self, x, digits, order)

    # ------------------------------------------------------------------ inputs
    def _allowed(self, cr):
        return f"the feasible domain [-1, c_r = {show_number(cr)}] of the loop"

    def _x_float(self, x):
        """(x clipped to [-1, c_r], scalar?) for float64 evaluation."""
        cr = self._cr_float()
        hi = cr + 4 * 2.0 ** -52 * (1 + abs(cr))
        if type(x) is not float:
            xa = real_input_float(x, _X_NAME,
                                  self._allowed(cr))
            if xa.ndim == 0:
                x = float(xa)
        if type(x) is float:
            if not -1.0 <= x <= hi:  # also NaN / inf
                if x != x or x in (float("inf"), float("-inf")):
                    raise ValueError(f"{_X_NAME} must be a finite real number in "
                                     f"{self._allowed(cr)}, got {x!r}")
                raise ValueError(f"{_X_NAME} = {show_number(x)} outside "
                                 f"{self._allowed(cr)}")
            return (x if x <= cr else cr), True
        if xa.size == 0:
            return xa.astype(float), False
        lo_v, hi_v = float(np.min(xa)), float(np.max(xa))
        if not (-1.0 <= lo_v and hi_v <= hi):
            bad = xa[~((xa >= -1.0) & (xa <= hi))].ravel()[0]
            raise ValueError(f"{_X_NAME} = {show_number(bad)} outside {self._allowed(cr)}")
        if hi_v > cr:
            xa = np.minimum(xa, cr)
        return xa, False

    def _x_mp(self, ctx, x, dps):
        """(backend, coefficients, x clipped to [-1, c_r]) in ctx."""
        cr = self._cr_ctx(ctx, dps)
        key = ("lim", ctx.prec, dps)
        lims = self._cache.get(key)
        if lims is None:
            tol = 4 * ctx.mpf(10) ** (-dps)
            # a float input carries its own rounding: c_r rounded to float is accepted
            tol_f = max(tol, ctx.mpf(2) ** -51)
            lims = self._cache[key] = tuple((cr + t * (1 + abs(cr)))._mpf_ for t in (tol, tol_f)) \
                + (f"the feasible domain [-1, c_r = {mpmath.nstr(cr, 12)}] of the loop",)
        allowed = lims[2]
        xv = real_input_mp(ctx, x, _X_NAME, allowed)
        hi = ctx.make_mpf(lims[1] if isinstance(x, (float, np.floating)) else lims[0])
        if xv < -1 or xv > hi:
            raise ValueError(f"{_X_NAME} = {mpmath.nstr(xv, 12)} outside {allowed}")
        if xv > cr:
            xv = cr
        return mp_backend(ctx), self._coeffs(ctx), xv

    # ------------------------------------------------------------------ domain
    def _cr_float(self):
        cr = self._cache.get("cr_f")
        if cr is None:
            cr = self._cache["cr_f"] = float(
                self._cr_generic(FLOAT64_SCALAR, None, self._cf_float, 4e-16)) - 1.0
        return cr

    def _cr_ctx(self, ctx, dps):
        key = ("cr", ctx.prec)
        raw = self._cache.get(key)
        if raw is None:
            cfs = self._coeffs(ctx)
            tol = ctx.mpf(2) ** (-ctx.prec + 4)
            T0 = self._cr_float() + 1.0
            T = self._cr_generic(mp_backend(ctx), ctx, cfs, tol, guess=ctx.mpf(T0))
            raw = self._cache[key] = (T - 1)._mpf_
        return ctx.make_mpf(raw)

    def _cr_generic(self, bk, ctx, cfs, tol, guess=None):
        """t_r = c_r + 1 (see module doc): the smallest t at which some u_j(t) = U_j."""
        T = cfs[0].U
        for j in range(1, 4):
            uj, _ = _k.chain_u_at(bk, cfs, T, j)
            if uj > cfs[j].U:
                Uj = cfs[j].U

                def fun(t, j=j, Uj=Uj):
                    u, du = _k.chain_u_at(bk, cfs, t, j)
                    return u - Uj, du
                x0 = None
                if guess is not None and 0 < guess < T:
                    x0 = guess
                T = solve_increasing(fun, 0 * T, T, tol, ctx=ctx, x0=x0)
        return T

    def domain(self, dps=None):
        """Feasible x = cos(beta_1): ``(-1, c_r)``; c_r = first x at which some alpha_i or
        gamma_i reaches pi on deployment (1 if none does before alpha_4 = pi)."""
        dps = _dps(dps)
        if dps is None:
            return (-1.0, float(self._cr_float()))
        with working(dps) as ctx:
            return (result(-ctx.one, dps), result(self._cr_ctx(ctx, dps), dps))

    # ------------------------------------------------------------------ compatible states
    def compatible_states(self, dps=None, certify=False, digits=30, use_lemma=True):
        """Sorted roots of g(x) = x on [-1, c_r] (eq:sp-comp), always starting with -1.

        ``certify=True``: a list of ``arb`` balls, each containing exactly one root, with the
        rest of [-1, c_r] proved root-free, radius <= 10^-digits (1 + |x|), and a
        ``.certificate`` dict (:mod:`numeric.slits.certify_states`; ``use_lemma``: stop
        once two roots are certified, by the convexity lemma).  ``dps`` is then unused.

        g is strictly convex (SM Sec. III) unless floppy, so there is at most one root
        besides -1: it exists iff g'(-1) < 1 and g(c_r) >= c_r; it is the root of the
        increasing rho(t) = (1 + g)/(1 + x) = 1 (no cancellation near -1), solved by
        bracketed Newton in float64 and polished in mpmath at ``dps`` (+ guard) digits.
        Moebius loops (K > 0): exactly [-1, 1] (eq:sp-para-loop).

        K < 0: the convexity lemma fails (lemma ``hyperbolic``), so the roots of rho(t) = 1
        are searched on the whole domain: sign changes of rho - 1 on :data:`SAMPLES` points
        of [0, t_r] (and a root at t_r), each bracket solved by Brent's method (float64) and
        polished by a bracketing solver at ``dps`` digits.  A double root (rho - 1 touching
        0) has no sign change and is not found; ``certify=True`` decides every case.
        """
        dps = _dps(dps)
        if not isinstance(certify, bool):
            raise ValueError(f"certify must be True or False, got {certify!r}")
        if self.is_floppy:
            raise FloppyLoopError("planar loop of parallelograms: g(x) = x for every x "
                                  "(rigidly deployable, every state compatible)")
        if certify:
            from numeric.slits.certify_states import certify_loop_states

            return certify_loop_states(self, digits, use_lemma)
        if float(self.K) < 0:
            return self._sampled_states(dps)
        if dps is None:
            if self.is_mobius:
                return [-1.0, 1.0]
            states, ambiguous = self._float_states()
            if ambiguous:
                # the decision (is there a root? is it at c_r?) is within float64 rounding:
                # decide at 20 digits and round
                return [float(v) for v in self.compatible_states(20)]
            return states
        with working(dps) as ctx:
            if self.is_mobius:
                return [result(-ctx.one, dps), result(ctx.one, dps)]
            bk, cfs = mp_backend(ctx), self._coeffs(ctx)
            tr = self._cr_ctx(ctx, dps) + 1
            r0 = _k.chain_rho(bk, cfs, ctx.zero)
            states = [result(-ctx.one, dps)]
            if r0 >= 1:
                return states
            rr = _k.chain_rho(bk, cfs, tr)
            tol = ctx.mpf(2) ** (-ctx.prec + 6)
            if rr < 1 - tol:
                return states
            if rr <= 1:
                return states + [result(tr - 1, dps)]
            guess = None
            fl, _amb = self._float_states()
            if len(fl) == 2:
                guess = ctx.mpf(fl[1]) + 1
            if guess is not None and not 0 < guess < tr:
                guess = None
            ts = solve_increasing(lambda t: _shift(_k.chain_rho(bk, cfs, t, True)),
                                  ctx.zero, tr, tol, ctx=ctx, x0=guess)
            return states + [result(ts - 1, dps)]

    def _sampled_states(self, dps):
        """Roots of rho(t) = 1 from sign changes on a grid (K < 0; see compatible_states)."""
        from scipy.optimize import brentq

        bk, cfs = FLOAT64_SCALAR, self._cf_float
        tr = self._cr_float() + 1.0
        ts = np.linspace(0.0, tr, SAMPLES + 1)
        hs = [_k.chain_rho(bk, cfs, float(t)) - 1.0 for t in ts]
        h = lambda t: _k.chain_rho(bk, cfs, t) - 1.0
        brackets = [(ts[i - 1], ts[i]) for i in range(2, SAMPLES + 1)
                    if hs[i - 1] * hs[i] < 0]
        if hs[0] * hs[1] < 0:
            brackets.insert(0, (ts[0], ts[1]))
        roots = [brentq(h, a, b, xtol=1e-17, rtol=1e-15, maxiter=200) for a, b in brackets]
        end = abs(hs[-1]) < 1e-12
        if dps is None:
            return [-1.0] + [float(t) - 1.0 for t in roots] + ([tr - 1.0] if end else [])
        with working(dps) as ctx:
            bm, cm = mp_backend(ctx), self._coeffs(ctx)
            trm = self._cr_ctx(ctx, dps) + 1
            hm = lambda t: _k.chain_rho(bm, cm, t) - 1
            out = [result(-ctx.one, dps)]
            for a, b in brackets:
                a, b = ctx.mpf(a), ctx.mpf(min(b, tr))
                out.append(result(ctx.findroot(hm, (a, b), solver="anderson") - 1, dps))
            if end:
                out.append(result(trm - 1, dps))
            return out

    def _float_states(self):
        """Float64 compatible states and whether the float decision is ambiguous (g'(-1),
        rho(t_r) within 1e-10 of 1, or a root within 1e-9 of c_r)."""
        bk, cfs = FLOAT64_SCALAR, self._cf_float
        states = [-1.0]
        tr = self._cr_float() + 1.0
        r0 = _k.chain_rho(bk, cfs, 0.0)
        if r0 >= 1.0:
            return states, r0 - 1.0 < 1e-12
        rr = _k.chain_rho(bk, cfs, tr)
        amb = abs(rr - 1.0) < 1e-10 or 1.0 - r0 < 1e-12
        if rr < 1.0:
            return states, amb
        ts = solve_increasing(lambda t: _shift(_k.chain_rho(bk, cfs, t, True)), 0.0, tr, 4e-16)
        return states + [float(ts) - 1.0], amb or tr - ts < 1e-9 * tr


#: grid points of the root search on hyperbolic loops (K < 0)
SAMPLES = 400


def _shift(pair):
    return pair[0] - 1, pair[1]
