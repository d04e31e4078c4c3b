"""``sqk check``, sources (ii) and (iii): the independent reference and the numeric layer.

(ii) :func:`ref_slit` and :func:`ref_loop` are cos(beta) = gbar(x) (sp-cos-1) and the loop
function g = g1 o g2 o g3 o g4 (eq:supp-sp-gi, eq:sp-comp) from
:mod:`numeric.slits.reference` (the void built from 3D vectors on the sphere and its angle
measured), with derivatives by ``mpmath.diff`` at high precision (one-sided at the ends of the
domain); the working digits grow where the measured void degenerates (both ends of the domain,
and ``(a + b) sqrt(K) -> pi``).

(iii) :func:`num_slit` and :func:`num_loop` build the numeric layer's
:class:`numeric.slits.slit.Slit` and :class:`numeric.slits.loop.Loop`.
"""
from __future__ import annotations

import functools

import mpmath

from numeric.input.precision import result, to_ctx, working
from numeric.slits import reference as _ref
from numeric.tools import samples

__all__ = ["ref_slit", "ref_loop", "ref_digits", "num_slit", "num_loop"]


@functools.lru_cache(maxsize=4096)
def _x_lo(slit):
    """Lower end of the slit's feasible cos(alpha) (numeric.tools.samples.x_range, 60 digits)."""
    return samples.x_range(slit, dps=60)[0]


@functools.lru_cache(maxsize=4096)
def _near_pi_digits(slit):
    """(a + b) sqrt(K) -> pi: the void nearly fills a lune and beta, delta -> pi."""
    if slit[4] == 0:
        return 0
    with working(30) as ctx:
        gap = ctx.pi - (to_ctx(ctx, slit[0]) + to_ctx(ctx, slit[1])) * ctx.sqrt(to_ctx(ctx, slit[4]))
        return max(0, int(-2 * ctx.log10(gap)) + 2)


def ref_digits(ctx, slit, t):
    """Digits for the reference at cos(alpha) = t: the measured void degenerates at both
    ends of the domain (a triangle of the diagonal flattens), where sqrt of a quantity
    ~ gap costs -log10(gap) digits."""
    d = int(ctx.prec / 3.33) + 10 + _near_pi_digits(slit)
    lo = _x_lo(slit)
    for gap in (1 - t, t - lo):
        if gap > 0:
            d += max(0, int(-mpmath.log10(gap)) + 2)
    return d


def _ref_gbar_ctx(ctx, slit, t):
    """cos(beta) from the 3D reference at the context's current precision."""
    if t == 1:  # compact state: beta = pi exactly (the measured void is degenerate)
        return -ctx.one
    return to_ctx(ctx, _ref.reference_gbar(*slit[:5], t, dps=ref_digits(ctx, slit, t)))


def _ref_loop_ctx(ctx, slits, t):
    y = t
    for s in reversed(slits):  # x -> g4 -> g3 -> g2 -> g1, g_i(y) = gbar_i(-y)
        y = _ref_gbar_ctx(ctx, s, -y)
    return y


def _diff(ctx, f, x0, n, lo, hi):
    """n-th derivative by mpmath.diff in ``ctx``; one-sided at the ends of [lo, hi]."""
    opts = {}
    if x0 >= hi:
        opts = {"direction": -1, "singular": True}
    elif x0 <= lo:
        opts = {"direction": 1, "singular": True}
    return ctx.diff(f, x0, n, **opts)


def ref_slit(slit, x, n, dps):
    """n-th derivative (n = 0, 1, 2) of cos(beta) in x = cos(alpha), from the reference."""
    with working(dps + 10) as ctx:
        xv = to_ctx(ctx, x)
        if n == 0:
            if xv == 1:  # compact state: beta = pi exactly (the measured void is degenerate)
                return mpmath.mpf(-1)
            return result(_ref_gbar_ctx(ctx, slit, xv), dps + 10)
        f = lambda t: _ref_gbar_ctx(ctx, slit, t)
        return result(_diff(ctx, f, xv, n, -ctx.one, ctx.one), dps + 10)


def ref_loop(slits, x, n, dps):
    """n-th derivative of the loop function g = g1 o g2 o g3 o g4 from the reference."""
    with working(dps + 10) as ctx:
        xv = to_ctx(ctx, x)
        if n == 0:
            if xv == -1:  # compact state: every g_i maps -1 to -1 (beta_i = pi)
                return mpmath.mpf(-1)
            return result(_ref_loop_ctx(ctx, slits, xv), dps + 10)
        f = lambda t: _ref_loop_ctx(ctx, slits, t)
        return result(_diff(ctx, f, xv, n, -ctx.one, ctx.one), dps + 10)


# ----------------------------------------------------------------------------------------
# (iii) numeric layer
# ----------------------------------------------------------------------------------------

def num_slit(slit):
    """The numeric layer's Slit for ``(a, b, c, d, K, ...)`` (imported when used)."""
    from numeric.slits.slit import Slit
    return Slit(*slit[:4], K=slit[4])


def num_loop(slits):
    """The numeric layer's Loop of four slits (imported when used)."""
    from numeric.slits.loop import Loop
    return Loop([num_slit(s) for s in slits])
