r"""Closed-form loop function of Moebius slits a_i = c_i, b_i = d_i (SM Sec. III).

eq:sp-gei-para: g_i^e(x) = ((P_i+Q_i) x + (P_i-Q_i)) / ((P_i+Q_i) + (P_i-Q_i) x),
P_i = cos^2((a_i+b_i) sqrt K/2), Q_i = cos^2((a_i-b_i) sqrt K/2); these are Moebius maps
with matrix [[P+Q, P-Q], [P-Q, P+Q]], so the loop (eq:sp-ge-para, eq:sp-para-loop) has the
same form with P = prod P_i, Q = prod Q_i.

Stable evaluation: P_i - Q_i = -sin(a_i sqrt K) sin(b_i sqrt K) = -K s_a s_b exactly (no
cancellation as K -> 0), and P - Q = sum_i P_1..P_{i-1} (P_i - Q_i) Q_{i+1}..Q_4 (telescoping).
The value is returned as -1 + 2 P (1+x)/den for x <= 0 and 1 - 2 Q (1-x)/den for x > 0,
den = (P+Q) + (P-Q) x = P (1+x) + Q (1-x) (no cancellation, also as P -> 0), so it keeps
relative accuracy of 1 + g near -1 and of 1 - g near +1.
Compatible states: x = +-1 for K > 0 (P < Q); g = identity for K = 0.

On a hyperbolic sheet (K < 0) the same chain holds with the hyperbolic laws of cosines: with
r = sqrt(-K), P_i = cosh^2((a_i+b_i) r/2), Q_i = cosh^2((a_i-b_i) r/2) and
P_i - Q_i = sinh(a_i r) sinh(b_i r) > 0 (the analytic continuation sqrt K -> i sqrt(-K) of the
sphere's forms), so P > Q and the states are again x = +-1 (now g'(-1) = P/Q > 1).
"""
from __future__ import annotations

import numpy as np

from numeric.input.numbers import eval_exact, real_input_float, real_input_mp, show_number
from numeric.input.precision import result, working
from numeric.slits.common import _dps
from numeric.slits.slit import Slit

__all__ = ["mobius_loop", "mobius_pq"]


def _slits(pairs, K):
    what = "four (a_i, b_i) pairs of Moebius slits a_i = c_i, b_i = d_i"
    if pairs is None or isinstance(pairs, (str, bytes)) or not hasattr(pairs, "__iter__"):
        raise ValueError(f"pairs must be {what}, got {pairs!r}")
    pairs = list(pairs)
    if len(pairs) != 4:
        raise ValueError(f"a 3x3 loop needs 4 (a_i, b_i) pairs, got {len(pairs)}")
    out = []
    for p in pairs:
        try:
            if isinstance(p, (str, bytes)):
                raise TypeError
            a, b = p
        except (TypeError, ValueError):
            raise ValueError(f"each pair must be (a_i, b_i), got {p!r}") from None
        out.append(Slit(a, b, a, b, K=K))
    return out


def _pq(ctx, slits):
    K = eval_exact(ctx, slits[0].K)
    r = ctx.sqrt(abs(K))
    # sphere: cos, and P_i - Q_i = -sin(a r) sin(b r); hyperbolic sheet: cosh, and +sinh sinh
    cos, sin, sign = (ctx.cos, ctx.sin, -1) if K > 0 else (ctx.cosh, ctx.sinh, 1)
    Ps, Qs, Ds = [], [], []
    for s in slits:
        a, b = eval_exact(ctx, s.a), eval_exact(ctx, s.b)
        if K == 0:
            Ps.append(ctx.one)
            Qs.append(ctx.one)
            Ds.append(ctx.zero)
        else:
            Ps.append(cos((a + b) * r / 2) ** 2)
            Qs.append(cos((a - b) * r / 2) ** 2)
            Ds.append(sign * sin(a * r) * sin(b * r))
    P = Ps[0] * Ps[1] * Ps[2] * Ps[3]
    Q = Qs[0] * Qs[1] * Qs[2] * Qs[3]
    diff = ctx.zero
    for i in range(4):
        term = Ds[i]
        for j in range(i):
            term *= Ps[j]
        for j in range(i + 1, 4):
            term *= Qs[j]
        diff += term
    return P, Q, diff


def mobius_pq(pairs, K, dps=None):
    """(P, Q, P - Q) of eq:sp-para-loop for pairs [(a_1, b_1), ..., (a_4, b_4)]."""
    dps = _dps(dps)
    slits = _slits(pairs, K)
    with working(17 if dps is None else dps) as ctx:
        vals = _pq(ctx, slits)
        if dps is None:
            return tuple(float(v) for v in vals)
        return result(vals, dps)


def _eval(P, Q, D, x, t, s, lt):
    # (P + Q) + (P - Q) x = P (1 + x) + Q (1 - x): a sum of non-negative terms
    den = P * t + Q * s
    return lt(x, -1 + 2 * P * t / den, 1 - 2 * Q * s / den)


def mobius_loop(pairs, K, x, dps=None):
    """g^e(x) (eq:sp-para-loop) for Moebius slits, x = cos(beta_1) in [-1, 1].

    ``pairs`` = [(a_i, b_i)] (a_i = c_i, b_i = d_i); any real K with the side bounds of
    :class:`Slit` (cosh for K < 0, see the module docstring); float64 (numpy arrays
    accepted) or mpmath at ``dps`` digits.

    >>> pairs = [(0.5, 0.3), (0.4, 0.45), (0.6, 0.2), (0.35, 0.5)]
    >>> mobius_loop(pairs, 1, -1.0), mobius_loop(pairs, 1, 1.0), mobius_loop(pairs, 0, 0.25)
    (-1.0, 1.0, 0.25)
    """
    dps = _dps(dps)
    slits = _slits(pairs, K)
    if dps is None:
        with working(17) as ctx:
            P, Q, D = (float(v) for v in _pq(ctx, slits))
        xa = real_input_float(x, "x = cos(beta_1)", "[-1, 1]")
        if np.any(xa < -1) or np.any(xa > 1):
            bad = xa[(xa < -1) | (xa > 1)].ravel()[0]
            raise ValueError(f"x = cos(beta_1) must lie in [-1, 1], got {show_number(bad)}")
        out = _eval(P, Q, D, xa, 1.0 + xa, 1.0 - xa, lambda c, p, q: np.where(c <= 0, p, q))
        return float(out) if out.ndim == 0 else out
    with working(dps) as ctx:
        P, Q, D = _pq(ctx, slits)
        xv = real_input_mp(ctx, x, "x = cos(beta_1)", "[-1, 1]")
        if not -1 <= xv <= 1:
            raise ValueError(f"x = cos(beta_1) must lie in [-1, 1], got {show_number(xv)}")
        return result(_eval(P, Q, D, xv, 1 + xv, 1 - xv, lambda c, p, q: p if c <= 0 else q),
                      dps)
