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

Speed (2-core machine shared with other jobs; ``sqk bench`` measures properly): the
vectorised float64 loop runs in chunks of 8192 points with ~12 in-place numpy passes per
slit, 16-20 million evaluations/s; scalar mpmath at 50 digits ~4,000-10,000 evaluations/s.

The planar loop of four parallelograms (K = 0, a_i = c_i, b_i = d_i) is the identity
(eq:sp-para-loop with P = Q): every state is compatible (``is_floppy``), and
:meth:`Loop.compatible_states` raises :class:`FloppyLoopError`.
"""
from __future__ import annotations

import math

import mpmath
import numpy as np
from mpmath import libmp

from fractions import Fraction

from numeric.input.precision import check_dps, result, working
from numeric.slits.slit import Slit, solve_increasing
from numeric.input.numbers import real_input_float, real_input_mp, show_number

__all__ = ["Loop", "FloppyLoopError"]

_CHUNK = 8192


class FloppyLoopError(ValueError):
    """g(x) = x identically (planar parallelogram loop): infinitely many compatible states."""


class Loop:
    """Loop function g = g1 o g2 o g3 o g4 of four slits on the same curvature K.

    ``slits`` = [C1, C2, C3, C4] (:class:`numeric.slit.Slit`, or 4-tuples (a, b, c, d) with
    ``K`` given).  Methods: ``loop(x, dps)``, ``derivative(x, order, dps)``,
    ``domain(dps)``, ``compatible_states(dps)``, ``slope_at_compact(dps)``; attributes
    ``is_mobius``, ``is_floppy``.

    >>> loop = Loop([(0.34, 0.62, 0.32, 0.64), (0.47, 0.41, 0.4, 0.48),
    ...              (0.56, 0.59, 0.55, 0.6), (0.42, 0.3, 0.35, 0.37)], K=1)
    >>> [round(v, 12) for v in loop.compatible_states()]
    [-1.0, -0.059694738129]
    >>> round(loop.slope_at_compact(), 12) < 1
    True
    """

    def __init__(self, slits, K=None):
        slits = list(slits)
        if len(slits) != 4:
            raise ValueError(f"a 3x3 loop needs exactly 4 slits, got {len(slits)}")
        out = []
        for s in slits:
            if not isinstance(s, Slit):
                if K is None:
                    raise ValueError("give Slit objects or the curvature K")
                s = Slit(*s, K=K)
            out.append(s)
        Ks = {s.K for s in out}
        if len(Ks) != 1:
            vals = [float(s.K) if isinstance(s.K, Fraction) else s.K for s in out]
            raise ValueError(f"all four slits must lie on the same curvature K, got {vals}")
        self.slits = tuple(out)
        self.K = out[0].K
        self.is_mobius = all(s.is_mobius for s in out)
        self.is_floppy = self.is_mobius and out[0].planar
        self._cache = {}

    def __repr__(self):
        return "Loop([" + ", ".join(repr(s) for s in self.slits) + "])"

    # ------------------------------------------------------------------ chain pieces
    def _coeffs(self, ctx=None):
        # order of application: C4 first, C1 last
        return [s.coefficients(None, ctx=ctx) for s in self.slits[::-1]]

    def _F_float(self, x, t):
        """F(t) = 1 + g(x), t = 1 + x, for float x (already clipped into the domain).

        The first slit gets 2 - t = 1 - x and Uq - t = (Uq - 1) - x from x itself, so the
        rounding of 1 + x does not enter its square root near the branch point."""
        cfs = self._cf_float
        cf = cfs[0]
        u = Slit._w_float(cf, t, 1.0 - x, (cf.Uq1 - x) + cf.Uq1_lo)
        for cf in cfs[1:]:
            # rounding may push u a hair past this slit's end U (when x is c_r rounded):
            # evaluate at the end instead of extrapolating the root beyond it
            u = Slit._w_float(cf, min(u, cf.U))
        return u

    @property
    def _cf_float(self):
        cf = self._cache.get("cf")
        if cf is None:
            cf = self._cache["cf"] = self._coeffs(None)
        return cf

    def _F_mp(self, ctx, cfs, t):
        """F(t) in ctx; the chain runs on raw libmp tuples (about twice as fast)."""
        prec = ctx.prec
        u = t._mpf_
        for i, s in enumerate(self.slits[::-1]):
            raw = s._raw_coeffs(ctx)
            if i and libmp.mpf_cmp(u, raw["U"]) > 0:
                u = raw["U"]
            u = Slit._w_raw(raw, u, prec)
        return ctx.make_mpf(u)

    def _jet(self, t, cfs, ctx=None, order=2, x=None):
        """(F, F', F'') at t by forward-mode chain rule (x = t - 1 given: see _F_float)."""
        val, d1, d2 = t, 1, 0
        for i, cf in enumerate(cfs):
            if i:
                val = np.minimum(val, cf.U) if ctx is None else min(val, cf.U)
            if ctx is None:
                if i == 0 and x is not None:
                    w, w1, w2 = Slit._jet_float(cf, val, 1.0 - x, order=order,
                                                dU=(cf.Uq1 - x) + cf.Uq1_lo)
                else:
                    w, w1, w2 = Slit._jet_float(cf, val, order=order)
            else:
                w, w1, w2 = Slit._jet_mp(ctx, cf, val, order=order)
            if order >= 2:
                d2 = w2 * d1 * d1 + w1 * d2
            d1 = w1 * d1
            val = w
        return val, d1, d2

    def _rho(self, t, cfs, ctx=None, with_derivative=False):
        """rho(t) = F(t)/t = prod N0/D(u) and optionally d rho/dt (no cancellation)."""
        rho = 1
        dlog = 0  # d log rho / dt
        du = 1  # du_i/dt
        u = t
        for i, cf in enumerate(cfs):
            if i and u > cf.U:
                u = cf.U
            if ctx is None:
                w, w1, _ = Slit._jet_float(cf, u, order=1)
            else:
                w, w1, _ = Slit._jet_mp(ctx, cf, u, order=1)
            v = 2 - u
            if cf.mobius:
                D = cf.h0 * v + cf.h1 * u
                Dp = cf.e1
            else:
                lin = cf.qb * ((cf.Uq - u) + cf.Uq_lo)
                q = v * lin
                if ctx is None:
                    sq = math.sqrt(max(q, 0.0))
                else:
                    sq = ctx.sqrt(q) if q > 0 else ctx.zero
                D = cf.h0 * v + cf.h1 * u + sq
                Dp = cf.e1 + (-lin - cf.qb * v) / (2 * sq) if sq != 0 else -(
                    math.inf if ctx is None else ctx.inf)
            rho = rho * cf.N0 / D
            if with_derivative:
                dlog = dlog - Dp / D * du
                du = du * w1
            u = w
        if with_derivative:
            return rho, rho * dlog
        return rho

    # ------------------------------------------------------------------ public API
    def __call__(self, x, dps=None):
        """g(x), x = cos(beta_1) in [-1, c_r] (numpy arrays vectorised when dps is None)."""
        check_dps(dps)
        if dps is None:
            xc, t, scalar = self._t_float(x)
            if scalar:
                return float(self._F_float(xc, t)) - 1.0
            flat, xf = t.reshape(-1), xc.reshape(-1)
            out = np.empty_like(flat)
            for i in range(0, flat.size, _CHUNK):
                out[i:i + _CHUNK] = self._F_chunk(xf[i:i + _CHUNK], flat[i:i + _CHUNK])
            out -= 1.0
            return out.reshape(t.shape)
        with working(dps) as ctx:
            cfs, t = self._t_mp(ctx, x, dps)
            return result(self._F_mp(ctx, cfs, t) - 1, dps)

    @property
    def _chunk_coeffs(self):
        co = self._cache.get("chunk")
        if co is None:
            co = []
            for cf in self._cf_float:
                # u <- u / (D/N0): the division by N0 is folded into the coefficients
                sqb = math.sqrt(cf.qb) / cf.N0
                co.append((cf.mobius, cf.h0 / cf.N0, cf.h1 / cf.N0, sqb, cf.Uq, cf.Uq_lo,
                           cf.Uq1, cf.Uq1_lo, cf.U))
            self._cache["chunk"] = co
        return co

    def _F_chunk(self, x, t):
        """Cache-friendly in-place evaluation of F on a 1-D float array (~12 passes/slit)."""
        u = t.copy()
        D = np.empty_like(u)
        r = np.empty_like(u)
        v = np.empty_like(u)
        for i, (mob, h0, h1, sqb, Uq, Uq_lo, Uq1, Uq1_lo, U) in enumerate(self._chunk_coeffs):
            # v = 2 - u; the first slit takes v = 1 - x and Uq - u = (Uq - 1) - x from x
            # itself (see _F_float); later inputs are clamped to the slit's end U
            if i == 0:
                np.subtract(1.0, x, out=v)
            else:
                np.minimum(u, U, out=u)
                np.subtract(2.0, u, out=v)
            np.multiply(v, h0, out=D)
            np.multiply(u, h1, out=r)
            D += r
            if not mob:
                # sqrt(qb v (Uq - u)) / N0, clipped at the branch point q = 0
                if i == 0:
                    np.subtract(Uq1, x, out=r)
                    r += Uq1_lo
                else:
                    np.subtract(Uq, u, out=r)
                    if Uq_lo:
                        r += Uq_lo
                r *= v
                np.maximum(r, 0.0, out=r)
                np.sqrt(r, out=r)
                r *= sqb
                D += r
            u /= D
        return u

    def derivative(self, x, order=1, dps=None):
        """g'(x) (order 1, = prod g_i'(x_i), eq:sp-dfi) or g''(x) (order 2, chain rule with
        g_i'' = gbar_i''(-x), eq:supp-sp-ddgi).  +inf at a domain end where g' diverges."""
        if order not in (1, 2):
            raise ValueError(f"order must be 1 or 2, got {order!r}")
        check_dps(dps)
        if dps is None:
            xc, t, scalar = self._t_float(x)
            with np.errstate(invalid="ignore"):
                _F, d1, d2 = self._jet(t, self._cf_float, order=order, x=xc)
            r = d1 if order == 1 else d2
            if np.ndim(r) and np.any(np.isnan(r)):
                r = np.where(np.isnan(r), np.inf, r)
            return float(r) if scalar else r
        with working(dps) as ctx:
            cfs, t = self._t_mp(ctx, x, dps)
            _F, d1, d2 = self._jet(t, cfs, ctx=ctx, order=order)
            r = d1 if order == 1 else d2
            if ctx.isnan(r):
                r = ctx.inf
            return result(r, dps)

    def slope_at_compact(self, dps=None):
        """g'(-1) = prod_i (s_d/s_b) s_{a+b}^2/(sqrt(s_a s_c)+sqrt(s_b s_d))^2 (limit form).

        > 1: only the compact state is compatible; < 1: a second state exists iff
        g(c_r) >= c_r (SM Fig. S3)."""
        check_dps(dps)
        if dps is None:
            return float(self._rho(0.0, self._cf_float))
        with working(dps) as ctx:
            return result(self._rho(ctx.zero, self._coeffs(ctx), ctx=ctx), dps)

    # ------------------------------------------------------------------ inputs
    def _t_float(self, x):
        cr = self._cr_float()
        xa = real_input_float(x, "x = cos(beta_1)",
                              f"the feasible domain [-1, c_r = {show_number(cr)}] of the loop")
        hi = cr + 4 * np.finfo(float).eps * (1 + abs(cr))
        if xa.ndim == 0:
            xv = float(xa)
            if not -1.0 <= xv <= hi:
                raise ValueError(f"x = cos(beta_1) = {show_number(xv)} outside the feasible "
                                 f"domain [-1, c_r = {show_number(cr)}] of the loop")
            xv = min(xv, cr)
            return xv, 1.0 + xv, True
        if xa.size == 0:
            return xa.astype(float), xa.astype(float), False
        lo_v, hi_v = float(np.min(xa)), float(np.max(xa))
        if not (-1.0 <= lo_v and hi_v <= hi):  # NaN propagates into min/max
            bad = xa[~((xa >= -1.0) & (xa <= hi))].ravel()[0]
            raise ValueError(f"x = cos(beta_1) = {show_number(bad)} outside the feasible "
                             f"domain [-1, c_r = {show_number(cr)}] of the loop")
        if hi_v > cr:
            xa = np.minimum(xa, cr)
        return xa, 1.0 + xa, False

    def _t_mp(self, ctx, x, dps):
        cr = self._cr_ctx(ctx, dps)
        xv = real_input_mp(ctx, x, "x = cos(beta_1)",
                           f"the feasible domain [-1, c_r = {mpmath.nstr(cr, 12)}] of the loop")
        key = ("lim", ctx.prec, dps)
        lims = self._cache.get(key)
        if lims is None:
            tol = 4 * ctx.mpf(10) ** (-dps)
            # a float input carries its own rounding: c_r rounded to float is accepted
            tol_f = max(tol, ctx.mpf(2) ** -51)
            lims = self._cache[key] = tuple((cr + t * (1 + abs(cr)))._mpf_ for t in (tol, tol_f))
        hi = ctx.make_mpf(lims[1] if isinstance(x, (float, np.floating)) else lims[0])
        if xv < -1 or xv > hi:
            raise ValueError(f"x = cos(beta_1) = {mpmath.nstr(xv, 12)} outside the feasible "
                             f"domain [-1, c_r = {mpmath.nstr(cr, 12)}] of the loop")
        if xv > cr:
            xv = cr
        return self._coeffs(ctx), 1 + xv

    # ------------------------------------------------------------------ domain
    def _u_at(self, t, cfs, j, ctx=None):
        """Input u of the chain position j (0 = C4) at loop t, and du/dt."""
        u, du = t, 1
        for cf in cfs[:j]:
            if ctx is None:
                w, w1, _ = Slit._jet_float(cf, u, order=1)
            else:
                w, w1, _ = Slit._jet_mp(ctx, cf, u, order=1)
            u, du = w, du * w1
        return u, du

    def _solve_increasing(self, fun, lo, hi, tol, ctx=None, x0=None, maxit=400):
        return solve_increasing(fun, lo, hi, tol, ctx=ctx, x0=x0, maxit=maxit)

    def _cr_float(self):
        cr = self._cache.get("cr_f")
        if cr is None:
            cr = self._cache["cr_f"] = self._cr_generic(None, self._cf_float, 4e-16)
        return cr

    def _cr_ctx(self, ctx, dps):
        key = ("cr", ctx.prec)
        raw = self._cache.get(key)
        if raw is None:
            cfs = self._coeffs(ctx)
            tol = ctx.mpf(2) ** (-ctx.prec + 4)
            T0 = self._cr_float() + 1.0
            T = self._cr_generic(ctx, cfs, tol, guess=ctx.mpf(T0))
            raw = self._cache[key] = (T - 1)._mpf_
        return ctx.make_mpf(raw)

    def _cr_generic(self, ctx, cfs, tol, guess=None):
        """t_r = c_r + 1 (see module doc)."""
        T = cfs[0].U
        for j in range(1, 4):
            uj, _ = self._u_at(T, cfs, j, ctx)
            if uj > cfs[j].U:
                Uj = cfs[j].U

                def fun(t, j=j, Uj=Uj):
                    u, du = self._u_at(t, cfs, j, ctx)
                    return u - Uj, du
                x0 = None
                if guess is not None and 0 < guess < T:
                    x0 = guess
                T = self._solve_increasing(fun, 0 * T, T, tol, ctx=ctx, x0=x0)
        return T - 1 if ctx is None else T

    def domain(self, dps=None):
        """Feasible x = cos(beta_1): ``(-1, c_r)``; c_r = first x at which some alpha_i or
        gamma_i reaches pi on deployment (1 if none does before alpha_4 = pi)."""
        check_dps(dps)
        if dps is None:
            return (-1.0, float(self._cr_float()))
        with working(dps) as ctx:
            return (result(-ctx.one, dps), result(self._cr_ctx(ctx, dps), dps))

    # ------------------------------------------------------------------ compatible states
    def compatible_states(self, dps=None):
        """Sorted roots of g(x) = x on [-1, c_r] (eq:sp-comp), always starting with -1.

        g is strictly convex (SM Sec. III) unless floppy, so there is at most one root
        besides -1: it exists iff g'(-1) < 1 and g(c_r) >= c_r; it is the root of the
        increasing rho(t) = (1 + g)/(1 + x) = 1 (no cancellation near -1), solved by
        bracketed Newton in float64 and polished in mpmath at ``dps`` (+ guard) digits.
        Moebius loops (K > 0): exactly [-1, 1] (eq:sp-para-loop).
        """
        check_dps(dps)
        if self.is_floppy:
            raise FloppyLoopError("planar loop of parallelograms: g(x) = x for every x "
                                  "(rigidly deployable, every state compatible)")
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
            cfs = self._coeffs(ctx)
            tr = self._cr_ctx(ctx, dps) + 1
            r0 = self._rho(ctx.zero, cfs, ctx)
            states = [result(-ctx.one, dps)]
            if r0 >= 1:
                return states
            rr = self._rho(tr, cfs, ctx)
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
            ts = self._solve_increasing(
                lambda t: self._shift(self._rho(t, cfs, ctx, True)), ctx.zero, tr, tol,
                ctx=ctx, x0=guess)
            return states + [result(ts - 1, dps)]

    def _float_states(self):
        """Float64 compatible states and whether the float decision is ambiguous (g'(-1),
        rho(t_r) within 1e-10 of 1, or a root within 1e-9 of c_r)."""
        states = [-1.0]
        cfs = self._cf_float
        tr = self._cr_float() + 1.0
        r0 = self._rho(0.0, cfs)
        if r0 >= 1.0:
            return states, r0 - 1.0 < 1e-12
        rr = self._rho(tr, cfs)
        amb = abs(rr - 1.0) < 1e-10 or 1.0 - r0 < 1e-12
        if rr < 1.0:
            return states, amb
        ts = self._solve_increasing(lambda t: self._shift(self._rho(t, cfs, None, True)),
                                    0.0, tr, 4e-16)
        return states + [float(ts) - 1.0], amb or tr - ts < 1e-9 * tr

    @staticmethod
    def _shift(pair):
        return pair[0] - 1, pair[1]
