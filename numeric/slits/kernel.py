r"""The closed forms of one slit and of the loop, written once for every backend.

Each function takes a backend ``bk`` (:mod:`numeric.slits.backend`: float64 numpy arrays,
float64 scalars, an mpmath context; :mod:`numeric.slits.backend_arb`: Arb balls) and coefficient objects
(:class:`numeric.slits.coefficients.SlitCoefficients`) whose numbers belong to it.  This is
the only transcription of the formulas; :mod:`numeric.slits.slit` and
:mod:`numeric.slits.loop` only validate input, choose a backend and round results.

Slit (derivation in :mod:`numeric.slits.slit`; N0-scaled coefficients, so N0 = 1 below):
with u = 1 - cos(alpha), v = 1 + cos(alpha) = 2 - u, dU = Uq - u,

    D = h0 v + h1 u + sqrt(q),  q = v (qb dU),  w = 1 + cos(beta) = u / D,
    w'  = G / D^2,  G = D - u D' = e0 + qb (2 dU + Uq v)/(2 sqrt q)     (eq:supp-sp-dg),
    w'' = (-u D'' D - 2 D' G)/D^3                                      (eq:supp-sp-ddg),
    D'' = -qb mp2/(q sqrt q),
    D'  = -4 qb (mp2 + cs2 q)/(2 sqrt q (2 e1 sqrt q + X)) (e1 >= 0), else e1 - X/(2 sqrt q),
    X = qb (dU + v) = -q'.

gbar = w - 1, gbar' = -w', gbar'' = w''.  Where q = 0 (alpha = pi or gamma = pi: the far
domain end) w' and w'' are +inf, so gbar' = -inf and gbar'' = +inf there.  Denominators are
guarded before division and the infinite values selected with ``bk.where`` afterwards, so
no backend ever divides by zero.

Loop (eq:sp-comp, :mod:`numeric.slits.loop`): with t = 1 + x the chain C4 -> C1 maps
u_i -> w_i = u_{i-1}; F(t) = 1 + g(x), derivatives by the forward chain rule, and
rho(t) = F(t)/t = prod_i 1/D_i(u_i) (no 0/0 at t = 0).
"""
from __future__ import annotations

__all__ = ["slit_inputs", "denominator", "w", "jet", "half_sines", "angles",
           "chain_inputs", "chain_value", "chain_jet", "chain_rho", "chain_u_at"]


# ------------------------------------------------------------------------------ slit
def slit_inputs(bk, cf, x):
    """(u, v, dU) at x = cos(alpha) (already clipped into the domain): u = 1 - x, v = 1 + x,
    dU = Uq - u = (Uq - 1) + x from x itself (double-double; no rounding of 1 - x enters
    the root near gamma = pi)."""
    return bk.one - x, bk.one + x, bk.max0(bk.dd_add(cf.Uq1, cf.Uq1_lo, x))


def denominator(bk, cf, u, v, dU):
    """(D, lin, q, sqrt q) with D = h0 v + h1 u + sqrt(q), lin = qb dU, q = v lin >= 0
    (Moebius: D = h0 v + h1 u and lin = q = sqrt q = None)."""
    D = cf.h0n * v + cf.h1n * u
    if cf.mobius:
        return D, None, None, None
    lin = cf.qbn * dU
    q = bk.max0(v * lin)
    sq = bk.sqrt(q)
    return D + sq, lin, q, sq


def w(bk, cf, u, v=None, dU=None):
    """w = 1 + cos(beta) = u/D(u) at u = 1 - cos(alpha) (v = 2 - u, dU = Uq - u by default)."""
    if v is None:
        v = bk.two - u
    if dU is None and not cf.mobius:
        dU = bk.dd_sub(cf.Uq, cf.Uq_lo, u)
    return u / denominator(bk, cf, u, v, dU)[0]


def _jet_parts(bk, cf, u, v, dU, order, slope=False, at_end=None):
    """(w, w', w'', D, D') with w'' = None for order < 2 and D' = None unless ``slope``
    (see the module doc).  ``at_end`` (bool or boolean array, optional): the
    input is the far domain end x_lo as the caller rounded it; the derivatives are the
    infinite values of the end there even if q rounded to a tiny positive number."""
    if v is None:
        v = bk.two - u
    if dU is None and not cf.mobius:
        dU = bk.dd_sub(cf.Uq, cf.Uq_lo, u)
    D, lin, q, sq = denominator(bk, cf, u, v, dU)
    ww = u / D
    if cf.mobius:
        w1 = cf.e0n / (D * D)
        w2 = -bk.two * cf.e1n * w1 / D if order >= 2 else None
        return ww, w1, w2, D, cf.e1n
    two = bk.two
    end = bk.eq_zero(sq)  # q = 0: alpha = pi or gamma = pi, w' = w'' = +inf
    if at_end is not None:
        end = bk.logical_or(end, at_end)
    guard = bk.any(end)  # (no end point: skip the guards, same values)
    s1 = bk.where(end, bk.one, sq) if guard else sq  # guarded root
    # 4 qa - (qa + 2 qb) u = qb (2 (Uq - u) + Uq v): non-negative terms
    G = cf.e0n + cf.qbn * (two * dU + cf.Uq * v) / (two * s1)
    w1 = G / (D * D)
    if guard:
        w1 = bk.where(end, bk.inf, w1)
    if order < 2 and not slope:
        return ww, w1, None, D, None
    X = lin + cf.qbn * v  # = -q'
    if cf.e1n >= 0:
        # D' = e1 - X/(2 sqrt q) rationalised: 4 e1^2 q - X^2 = -4 qb ((m-p)^2 +
        # K s_{a+b}^2 q), so D' < 0 without cancellation
        Dp = -4 * cf.qbn * (cf.mp2n + cf.cs2 * q) / (two * s1 * (two * cf.e1n * s1 + X))
    else:
        Dp = cf.e1n - X / (two * s1)
    if slope and guard:
        Dp_out = bk.where(end, -bk.inf, Dp)
    else:
        Dp_out = Dp if slope else None
    if order < 2:
        return ww, w1, None, D, Dp_out
    # D'' = (4 q qb - q'^2)/(4 q^1.5) = -qb (m-p)^2/(q sqrt q) < 0
    q1 = bk.where(end, bk.one, q) if guard else q
    Dpp = -cf.qbn * cf.mp2n / (q1 * s1)
    w2 = (-u * Dpp * D - two * Dp * G) / (D * D * D)
    if guard:
        w2 = bk.where(end, bk.inf, w2)
    return ww, w1, w2, D, Dp_out


def jet(bk, cf, u, v=None, dU=None, order=2, at_end=None):
    """(w, w', w'') at u (w'' = None for order 1); +inf derivatives where q = 0 or where
    ``at_end`` (see :func:`_jet_parts`)."""
    return _jet_parts(bk, cf, u, v, dU, order, at_end=at_end)[:3]


def half_sines(bk, cf, u, v, dU):
    """(sin^2(beta/2), sin^2(delta/2)) from the half-angle products (slit module doc):
    sin(beta/2) = (P+ Q1 + P- Q2)/(sin E sqrt(sA sB)),
    sin(delta/2) = (P- Q1 + P+ Q2)/(sin E sqrt(sC sD)), Q1 = sqrt(p2- p1+),
    Q2 = sqrt(p2+ p1-): sums of non-negative terms, accurate as beta, delta -> 0.
    Each factor pair is formed as (direct sum of same-sign terms, product / it).
    K-scaled; needs u > 0 unless a != d (used only where cos(beta) > 0)."""
    sqrt = bk.sqrt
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
    Q1 = sqrt(bk.max0(p2m * p1p))
    Q2 = sqrt(bk.max0(p2p * p1m))
    sE2 = 4 * S2 * C2
    sb = Pp * Q1 + Pm * Q2
    sd = Pm * Q1 + Pp * Q2
    return sb * sb / (sE2 * sab), sd * sd / (sE2 * scd)


def angles(bk, cf, u, v, dU):
    """(alpha, beta, gamma, delta), each in [0, pi], by half-angle forms with atan2:
    alpha = 2 atan2(sqrt u, sqrt v), gamma = 2 atan2(sqrt(p u), sqrt(2m - p u)),
    beta = 2 atan2(sin(beta/2), cos(beta/2)) with cos^2(beta/2) = w/2 and, where
    cos(beta) > 0, sin^2(beta/2) from :func:`half_sines` (Moebius: Q v / D) instead of
    1 - w/2; delta likewise, cos^2(delta/2) = (w/2) s_a s_b/(s_c s_d)."""
    one, half, sqrt = bk.one, bk.half, bk.sqrt
    ww = w(bk, cf, u, v, dU)
    cb2 = ww * half
    cd2 = bk.minimum(cb2 * cf.ratio_bd, one)
    sb2, sd2 = bk.max0(one - cb2), bk.max0(one - cd2)
    big_b, big_d = ww > one, cd2 > half
    if bk.any(big_b) or bk.any(big_d):
        if cf.mobius:
            hb = cf.h0n * v / denominator(bk, cf, u, v, dU)[0]
            hd = hb
        else:
            with bk.errstate():
                hb, hd = half_sines(bk, cf, u, v, dU)
        sb2 = bk.where(big_b, hb, sb2)
        sd2 = bk.where(big_d, hd, sd2)
    two = bk.two
    al = two * bk.atan2(sqrt(u), sqrt(v))
    be = two * bk.atan2(sqrt(sb2), sqrt(cb2))
    ga = two * bk.atan2(sqrt(cf.p * u), sqrt(bk.max0(cf.p * dU)))  # p dU = 2m - p u
    de = two * bk.atan2(sqrt(sd2), sqrt(cd2))
    return al, be, ga, de


# ------------------------------------------------------------------------------ loop
def chain_inputs(bk, cf, x):
    """(t, v, dU) of the first slit of the chain (C4) at loop x = cos(beta_1): t = 1 + x,
    v = 2 - t = 1 - x and dU = Uq - t = (Uq - 1) - x from x itself, so the rounding of
    1 + x does not enter its root near the branch point."""
    return bk.one + x, bk.one - x, bk.dd_sub(cf.Uq1, cf.Uq1_lo, x)


def chain_value(bk, cfs, t, v0=None, dU0=None):
    """F(t) = f1(f2(f3(f4(t)))) = 1 + g(x); cfs in order of application (C4 first).

    Later inputs are clamped to the slit's end U (a float c_r rounded past the true c_r
    gives g(c_r), never an extrapolated root)."""
    u = w(bk, cfs[0], t, v0, dU0)
    minimum = bk.minimum
    for cf in cfs[1:]:
        u = w(bk, cf, minimum(u, cf.U))
    return u


def chain_jet(bk, cfs, t, v0=None, dU0=None, order=2):
    """(F, F', F'') at t by the forward chain rule (F'' = None for order 1); an infinite
    slit derivative times a zero one (NaN) is returned as +inf."""
    val, d1, d2 = t, bk.one, bk.zero
    for i, cf in enumerate(cfs):
        if i:
            val = bk.minimum(val, cf.U)
            ww, w1, w2 = jet(bk, cf, val, order=order)
        else:
            ww, w1, w2 = jet(bk, cf, val, v0, dU0, order=order)
        if order >= 2:
            d2 = w2 * d1 * d1 + w1 * d2
        d1 = w1 * d1
        val = ww
    return val, _nan_to_inf(bk, d1), (_nan_to_inf(bk, d2) if order >= 2 else None)


def _nan_to_inf(bk, r):
    nan = bk.isnan(r)
    return bk.where(nan, bk.inf, r) if bk.any(nan) else r


def chain_rho(bk, cfs, t, with_derivative=False):
    """rho(t) = F(t)/t = prod_i 1/D_i(u_i) (N0-scaled D; rho(0) = g'(-1)) and optionally
    d rho/dt = rho * sum_i (-D_i'/D_i) du_i/dt (no cancellation)."""
    rho, dlog, du, u = bk.one, bk.zero, bk.one, t
    for i, cf in enumerate(cfs):
        if i:
            u = bk.minimum(u, cf.U)
        if with_derivative:
            ww, w1, _w2, D, Dp = _jet_parts(bk, cf, u, None, None, 1, slope=True)
            dlog = dlog - Dp / D * du
            du = du * w1
        else:
            v = bk.two - u
            D = denominator(bk, cf, u, v, None if cf.mobius else
                            bk.dd_sub(cf.Uq, cf.Uq_lo, u))[0]
            ww = u / D
        rho = rho / D
        u = ww
    if with_derivative:
        return rho, rho * dlog
    return rho


def chain_u_at(bk, cfs, t, j):
    """Input u of chain position j (0 = C4) at loop t, and du/dt."""
    u, du = t, bk.one
    for cf in cfs[:j]:
        ww, w1, _ = jet(bk, cf, u, order=1)
        u, du = ww, du * w1
    return u, du
