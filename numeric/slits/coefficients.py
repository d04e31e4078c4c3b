r"""Coefficients of one slit: the numbers that define w(u) = 1 + cos(beta) (SM Sec. II).

With ``s_t = sin(t sqrt K)/sqrt K`` (``= t`` at K = 0; ``sinh(t sqrt(-K))/sqrt(-K)`` for
K < 0, and ``cos(t sqrt K)`` is then ``cosh(t sqrt(-K))``: every formula below is an identity
of power series in K, continued analytically), u = 1 - cos(alpha), v = 2 - u
(derivation and accuracy in :mod:`numeric.slits.slit`)::

    w = N0 u / D(u),  D(u) = h0 v + h1 u + sqrt(q(u)),  q = qb v (Uq - u),
    N0 = s_d s_{a+b}^2 / s_b,  e0 = s_a s_c + s_b s_d,  e1 = s_a s_d cos((a+b) sqrt K),
    h0 = e0/2,  h1 = s_{a+b} s_{a+d}/2,  qa = 2 p m,  qb = p^2,  Uq = qa/qb = 2m/p,
    p = s_a s_d,  m = s_b s_c,  mp2 = (m - p)^2 = (s_{a+b} s_{a-c})^2,  cs2 = K s_{a+b}^2;

Moebius slits (a = c, b = d; eq:gei, eq:sp-gei-para): N0 = 2P, e0 = 2Q, e1 = -K s_a s_b,
h0 = Q, h1 = P, no root (P = cos^2((a+b) sqrt K/2), Q = cos^2((a-b) sqrt K/2)).

The kernels (:mod:`numeric.slits.kernel`) use the *N0-scaled* set ``h0n = h0/N0``,
``h1n = h1/N0``, ``e0n = e0/N0``, ``e1n = e1/N0``, ``qbn = qb/N0^2``, ``mp2n = mp2/N0^2``:
every formula of w, w', w'' is homogeneous (D, sqrt q, e0, e1 of degree 1; q, qb, mp2 of
degree 2; u, v, Uq, cs2 of degree 0), so w = u/Dn with Dn = D/N0 and the derivative formulas
hold verbatim with N0 = 1.

The coefficients are computed once in an mpmath context (:func:`mp_coefficients`, the only
transcription) and handed to a backend by :func:`for_backend`: an mpmath backend keeps them,
the float64 backend rounds them and keeps ``Uq`` and ``Uq1 = Uq - 1`` as double-doubles
(``Uq_lo``, ``Uq1_lo``) so that the zero of q at gamma = pi stays exact.
"""
from __future__ import annotations

from numeric.input.numbers import eval_exact

__all__ = ["SlitCoefficients", "mp_coefficients", "for_backend", "SCALED_FIELDS"]

#: fields divided by N0 (first) or N0^2 (second) in the kernel's scaled set
SCALED_FIELDS = (("h0", "e0", "e1", "h1"), ("qb", "mp2"))


class SlitCoefficients:
    """Numbers that define w(u) = 1 + cos(beta) for one slit at one precision.

    ``mobius``: D(u) = h0 v + h1 u (no root); else D(u) = h0 v + h1 u + sqrt(v (qa - qb u))
    (v = 2 - u, e0 = 2 h0, e1 = h1 - h0 used by the derivatives).
    ``U`` = min(2, Uq): upper end of the feasible u = 1 - cos(alpha), Uq = 2m/p the zero of
    q at gamma = pi (``Uq_lo``, ``Uq1`` = Uq - 1, ``Uq1_lo``: double-double parts, zero
    for mpmath); ``gamma_end``: the far end of the domain is gamma = pi (U = Uq < 2);
    p = s_a s_d, m = s_b s_c, ratio_bd = s_a s_b/(s_c s_d); mp2 = (m - p)^2,
    cs2 = K s_{a+b}^2 (rationalised derivatives); ``h0n, h1n, e0n, e1n, qbn, mp2n``: the
    N0-scaled set of the kernels (module doc); half: data of
    :func:`numeric.slits.kernel.half_sines`.  Values are numbers of one backend.
    """

    __slots__ = ("N0", "e0", "e1", "qa", "qb", "U", "mobius", "p", "m", "ratio_bd",
                 "two_m", "Uq", "Uq_lo", "Uq1", "Uq1_lo", "h0", "h1", "mp2",
                 "cs2", "half", "gamma_end", "h0n", "h1n", "e0n", "e1n", "qbn", "mp2n")

    def __init__(self, **kw):
        for k, v in kw.items():
            setattr(self, k, v)

    def as_dict(self):
        """The fields as a dict (for inspection)."""
        return {k: getattr(self, k) for k in self.__slots__ if hasattr(self, k)}


def mp_coefficients(ctx, lengths, K, planar, mobius, a_minus_c, a_minus_d, ev=None,
                    m_ge_p=None):
    """The coefficients of the module doc as mpf of ``ctx`` (a dict).

    ``lengths`` = exact (a, b, c, d), ``K`` exact; ``a_minus_c``, ``a_minus_d`` the exact
    differences (so that m - p and the half-angle data do not cancel).  ``ctx`` needs
    ``one, zero, mpf, sqrt, sin, cos`` (``sinh, cosh`` for K < 0); ``ev(ctx, exact)`` evaluates an exact number (default
    :func:`numeric.input.numbers.eval_exact`); ``m_ge_p``: the decision m >= p (i.e.
    a <= c, since m - p = -s_{a+b} s_{a-c}) if the caller made it exactly, else it is taken
    from the computed m and p.  (The ball path of :mod:`numeric.slits.enclose` passes an
    Arb context, an exact Arb evaluator and the exact decision.)"""
    if ev is None:
        ev = eval_exact
    a, b, c, d = (ev(ctx, v) for v in lengths)
    Kv = ev(ctx, K)
    if planar:
        def s(t):
            return t

        def cosf(t):
            return ctx.one
        cos2l = ctx.one
    elif Kv < 0:
        # a hyperbolic sheet: the same closed forms, continued analytically in K
        # (sin(t sqrt K)/sqrt K = sinh(t sqrt(-K))/sqrt(-K), cos(t sqrt K) = cosh(t sqrt(-K)))
        r = ctx.sqrt(-Kv)

        def s(t):
            return ctx.sinh(t * r) / r

        def cosf(t):
            return ctx.cosh(t * r)
        cos2l = ctx.cosh((a + b) * r)
    else:
        r = ctx.sqrt(Kv)

        def s(t):
            return ctx.sin(t * r) / r

        def cosf(t):
            return ctx.cos(t * r)
        cos2l = ctx.cos((a + b) * r)
    sa, sb, sc, sd = s(a), s(b), s(c), s(d)
    p, m = sa * sd, sb * sc
    ratio_bd = (sa * sb) / (sc * sd)
    two = ctx.mpf(2)
    if mobius:
        if planar:
            P = Q = ctx.one
        elif Kv < 0:
            P = ctx.cosh((a + b) * r / 2) ** 2
            Q = ctx.cosh((a - b) * r / 2) ** 2
        else:
            P = ctx.cos((a + b) * r / 2) ** 2
            Q = ctx.cos((a - b) * r / 2) ** 2
        cf = dict(N0=2 * P, e0=2 * Q, e1=-Kv * sa * sb, h0=Q, h1=P, qa=ctx.zero,
                  qb=ctx.zero, mp2=ctx.zero, cs2=ctx.zero, half=None, U=two, mobius=True,
                  p=p, m=m, ratio_bd=ratio_bd, two_m=2 * m, Uq=two,
                  gamma_end=False)
    else:
        s2l = s(a + b)
        e0 = sa * sc + sb * sd
        # m - p = s_b s_c - s_a s_d = -s_{a+b} s_{a-c} (product form: no cancellation for
        # nearly parallelogram slits; a - c is taken exactly)
        m_p = -s2l * s(ev(ctx, a_minus_c))
        # half-angle data for sin^2(beta/2), sin^2(delta/2) (kernel.half_sines)
        dl = ev(ctx, a_minus_d) / 2
        s1, s2 = (a + d) / 2, (b + c) / 2
        half = (s(dl), cosf(dl), s(s1), cosf(s1), s(s2), cosf(s2), Kv * p / 2, sa * sb,
                sc * sd)
        Uq = 2 * m / p
        if m_ge_p is None:
            m_ge_p = bool(m >= p)
        cf = dict(N0=sd * s2l ** 2 / sb, e0=e0, e1=p * cos2l, h0=e0 / 2,
                  h1=s2l * s(a + d) / 2, mp2=m_p * m_p, cs2=Kv * s2l * s2l, half=half,
                  qa=2 * p * m, qb=p * p, U=two if m_ge_p else Uq, mobius=False, p=p, m=m,
                  ratio_bd=ratio_bd, two_m=2 * m, Uq=Uq, gamma_end=not m_ge_p)
    N0 = cf["N0"]
    for k in SCALED_FIELDS[0]:
        cf[k + "n"] = cf[k] / N0
    for k in SCALED_FIELDS[1]:
        cf[k + "n"] = cf[k] / N0 / N0
    return cf


def for_backend(bk, cf):
    """:class:`SlitCoefficients` of the mp dict ``cf`` in backend ``bk``: every number goes
    through ``bk.split`` (hi part kept); ``Uq`` and ``Uq1 = Uq - 1`` keep their lo parts."""
    out = {}
    for k, v in cf.items():
        if isinstance(v, bool) or v is None:
            out[k] = v
        elif isinstance(v, tuple):
            out[k] = tuple(bk.split(t)[0] for t in v)
        elif k == "Uq":
            out["Uq"], out["Uq_lo"] = bk.split(v)
            out["Uq1"], out["Uq1_lo"] = bk.split(v, 1)
        else:
            out[k] = bk.split(v)[0]
    return SlitCoefficients(**out)
