"""Planar slits on an ellipse: the K -> 0 limit of SM Sec. III (SM Sec. V, eq:supp-pl-dg --
eq:supp-pl-tfi).

Planar ellipse with foci F1 = (-f, 0), F2 = (f, 0) and semi-major axis l:
X_j = (l cos th_j, m sin th_j), m = sqrt(l^2 - f^2), th1 in (0, pi), th2 in (-pi, 0);
|F2 X_j| = l - f cos th_j, |F1 X_j| = l + f cos th_j, so a = l - f c1, b = l + f c1,
c = l + f c2, d = l - f c2.

The limits are *derived* from the spherical objects of :mod:`sqk_symbolic.ellipse` by scaling
every length by eps on the unit sphere (equivalently K = eps^2 at fixed lengths) and
expanding in eps (:func:`limit_tf`, :func:`limit_vertices`, :func:`limit_triple_products`).

Public numeric functions: :func:`planar_vertices`, :func:`planar_angles`,
:func:`planar_tf_values`, :func:`planar_gbar_second_tf` (all take ``dps``; None = float64).
"""
from __future__ import annotations

from functools import lru_cache
from types import SimpleNamespace

import sympy as sp

from numeric.input.precision import check_dps, working

from . import ellipse_coords as E
from .inputs import mp_reals, numeric_result
from .void import ddg_bracket, ddg_bracket_cleared

__all__ = [
    "P", "PRULES", "PGENS", "planar_tf_printed", "planar_tf_derived", "limit_tf",
    "limit_vertices", "limit_triple_products", "planar_triple_products", "planar_bracket",
    "planar_vertices", "planar_angles", "planar_tf_values", "planar_gbar_second_tf",
]

P = SimpleNamespace(f=sp.Symbol("f", positive=True), l=sp.Symbol("l", positive=True),
                    m=sp.Symbol("m", positive=True),
                    s1=E.S.s1, c1=E.S.c1, s2=E.S.s2, c2=E.S.c2)
EPS = sp.Symbol("epsilon", positive=True)
PRULES = ((P.m, P.l**2 - P.f**2), (P.c1, 1 - P.s1**2), (P.c2, 1 - P.s2**2))
PGENS = (P.m, P.c1, P.c2, P.f, P.l, P.s1, P.s2)


def preduce(expr):
    """(numerator terms, reduced numerator Poly, denominator) modulo :data:`PRULES`."""
    return E.reduce_expr(expr, PRULES, PGENS)


def _sd():
    return P.s1 * P.c2 - P.c1 * P.s2


@lru_cache(maxsize=None)
def planar_tf_printed():
    """tilde t^f_1..4 exactly as printed in eq:supp-pl-tfi."""
    s1, s2, f, Sd = P.s1, P.s2, P.f, _sd()
    return (-f**2 * (s1**2 - s2**2)**2,
            (2 * s1**2 - Sd**2 + 2 * s2**2) * Sd**2,
            f**2 * (s1 - s2)**2,
            -Sd**2)


# --------------------------------------------------------------------------- limits in eps
#
# Series are computed as truncated Taylor polynomials in EPS: every building block
# (sin(eps F), cos(eps F), sec, the square roots k_j = sqrt(1 + s_j^2 tan^2(eps F)),
# w = sqrt(sin^2(eps L) - sin^2(eps F)) = eps m sqrt(1 + z)) is analytic at eps = 0, so
# products of truncations are exact up to the truncation order.

ORDER = 3   # keep eps^0, eps^1, eps^2


def _trunc(expr, n=ORDER):
    expr = sp.expand(expr)
    return sum(expr.coeff(EPS, k) * EPS**k for k in range(n))


def _taylor(fn_of_eps, n=ORDER + 2):
    """Taylor polynomial (degree < n) of a scalar function of EPS alone (sympy.series)."""
    return sp.series(fn_of_eps, EPS, 0, n).removeO()


def _sqrt1p(z, n=ORDER + 2):
    """sqrt(1 + z) for z = O(eps^2): binomial series, truncated at eps^n."""
    out, term = 0, sp.Integer(1)
    for k in range(n // 2 + 1):
        out += sp.binomial(sp.Rational(1, 2), k) * term
        term = _trunc(term * z, n)
    return _trunc(out, n)


@lru_cache(maxsize=None)
def _blocks():
    f, l = P.f, P.l
    sf = _taylor(sp.sin(EPS * f))
    cf = _taylor(sp.cos(EPS * f))
    sec = _taylor(1 / sp.cos(EPS * f))
    tf = _taylor(sp.tan(EPS * f))
    sl = _taylor(sp.sin(EPS * l))
    cl = _taylor(sp.cos(EPS * l))
    k = {j: _sqrt1p(_trunc(s**2 * tf**2, ORDER + 2)) for j, s in ((1, P.s1), (2, P.s2))}
    kap = {j: _sqrt1p(_trunc(-sf**2 * c**2, ORDER + 2)) for j, c in ((1, P.c1), (2, P.c2))}
    # w / eps = sqrt((sin^2 eps l - sin^2 eps f)/eps^2) = m sqrt(1 + z)
    q = _trunc(sp.expand(_taylor(sp.sin(EPS * l)**2 - sp.sin(EPS * f)**2, ORDER + 4) / EPS**2), ORDER + 2)
    z = _trunc(sp.expand((q - (l**2 - f**2)) / (l**2 - f**2)), ORDER + 2)
    w = EPS * P.m * _sqrt1p(z)
    return dict(sf=sf, cf=cf, sec=sec, tf=tf, sl=sl, cl=cl, k=k, kap=kap, w=_trunc(w, ORDER + 2))


def _coeffs(expr, n=ORDER):
    expr = sp.expand(expr)
    return [sp.expand(expr.coeff(EPS, k)) for k in range(n)]


@lru_cache(maxsize=None)
def limit_tf():
    """Truncated eps-series of the spherical t^f (eq:supp-sp-tfi, k^f_j = sqrt(1 + s_j^2 tan^2 F))
    and of N = t1 cos^2 L + t2 sin^2 L, D = t3 cos^2 L + t4 sin^2 L and the prefactor
    (sin^2 F - sin^2 L)/(s1 s2), at F = eps f, L = eps l.  Coefficients of eps^0..eps^2."""
    b = _blocks()
    sf, cf, tf, k1, k2 = b["sf"], b["cf"], b["tf"], b["k"][1], b["k"][2]
    s1, s2, Sd = P.s1, P.s2, _sd()
    mk = _trunc(k2 * s1 - k1 * s2, ORDER + 2)
    t1 = _trunc(4 * _trunc(sf**2 * tf**2) * mk**2 * s1**2 * s2**2 - sf**2 * (s1**2 - s2**2)**2)
    t2 = _trunc(cf**2 * (2 * s1**2 - Sd**2 + 2 * s2**2) * Sd**2)
    t3 = _trunc(sf**2 * mk**2)
    t4 = _trunc(-cf**2 * Sd**2)
    cl2, sl2 = _trunc(b["cl"]**2), _trunc(b["sl"]**2)
    out = {"t1": _coeffs(t1), "t2": _coeffs(t2), "t3": _coeffs(t3), "t4": _coeffs(t4),
           "N": _coeffs(_trunc(t1 * cl2 + t2 * sl2)), "D": _coeffs(_trunc(t3 * cl2 + t4 * sl2))}
    out["prefactor"] = [sp.expand(c / (s1 * s2)) for c in _coeffs(_trunc(b["sf"]**2 - b["sl"]**2))]
    return out


@lru_cache(maxsize=None)
def planar_tf_derived():
    """(t~1, t~2, t~3, t~4) read off the limits: N = eps^2 (t~1 + t~2 l^2) + O(eps^3),
    D = eps^2 (t~3 + t~4 l^2) + O(eps^3), t~1 and t~3 being the l-free parts."""
    lim = limit_tf()
    N2, D2 = lim["N"][2], lim["D"][2]
    return (N2.coeff(P.l, 0), N2.coeff(P.l, 2), D2.coeff(P.l, 0), D2.coeff(P.l, 2)), (N2, D2)


@lru_cache(maxsize=None)
def _series_vertices():
    """eps-series of the unit-sphere vertices of eq:fandx at F = eps f, L = eps l."""
    b = _blocks()
    F1 = sp.Matrix([-b["sf"], 0, b["cf"]])
    F2 = sp.Matrix([b["sf"], 0, b["cf"]])

    def X(s, c, kap):
        return sp.Matrix([_trunc(b["sl"] * c, 5), _trunc(b["w"] * s * b["sec"], 5),
                          _trunc(kap * b["cl"] * b["sec"], 5)])

    return F1, F2, X(P.s1, P.c1, b["kap"][1]), X(P.s2, P.c2, b["kap"][2])


@lru_cache(maxsize=None)
def limit_vertices():
    """{name: ([x0, x1, x2], [y0, y1, y2], [z0, z1, z2])}: eps-coefficients of the coordinates."""
    return {n: (_coeffs(V[0]), _coeffs(V[1]), _coeffs(V[2]))
            for n, V in zip(("F1", "F2", "X1", "X2"), _series_vertices())}


@lru_cache(maxsize=None)
def planar_vertices_sym():
    """Planar ellipse vertices F1, F2, X1, X2 (2-vectors)."""
    return (sp.Matrix([-P.f, 0]), sp.Matrix([P.f, 0]),
            sp.Matrix([P.l * P.c1, P.m * P.s1]), sp.Matrix([P.l * P.c2, P.m * P.s2]))


def _cr(u, v):
    return u[0] * v[1] - u[1] * v[0]


@lru_cache(maxsize=None)
def planar_triple_products():
    """Planar P (cross) and Q (dot) of the edges at each vertex: P_alpha = ad sin(alpha), ..."""
    F1, F2, X1, X2 = planar_vertices_sym()

    def PQ(p, q, r):
        u, v = q - p, r - p
        return _cr(u, v), u.dot(v)

    out = {}
    for name, args in (("alpha", (F2, X1, X2)), ("beta", (X1, F1, F2)),
                       ("gamma", (F1, X2, X1)), ("delta", (X2, F2, F1))):
        out[f"P_{name}"], out[f"Q_{name}"] = PQ(*args)
    return out


@lru_cache(maxsize=None)
def limit_triple_products():
    """For each P, Q of eq:sss / eq:ssc at F = eps f, L = eps l: the eps^0, eps^1 coefficients
    (which vanish) and the reduction of (eps^2 coefficient - planar P, Q)."""
    F1, F2, X1, X2 = _series_vertices()

    def Pf(u, v, w):
        return _trunc(sp.Matrix.hstack(u, v, w).det())

    def Qf(u, v, w):
        return _trunc(v.dot(w) - u.dot(v) * u.dot(w))

    sph = {"alpha": (F2, X1, X2), "beta": (X1, F1, F2), "gamma": (F1, X2, X1), "delta": (X2, F2, F1)}
    plan = planar_triple_products()
    out = {}
    for name, (u, v, w) in sph.items():
        for kind, fn in (("P", Pf), ("Q", Qf)):
            c = _coeffs(fn(u, v, w))
            lead = [preduce(c[0])[1].is_zero, preduce(c[1])[1].is_zero]
            out[f"{kind}_{name}"] = (lead, preduce(c[2] - plan[f"{kind}_{name}"]))
    return out


@lru_cache(maxsize=None)
def planar_bracket():
    """The planar bracket -(ad sin(alpha) cot(gamma) + ...) from the planar P, Q."""
    tp = planar_triple_products()
    Pa, Pb, Pg, Pd, Qa, Qb, Qg, Qd = E.pq_of(tp)
    return ddg_bracket(Pa, Pb, Pg, Pd, Qa, Qb, Qg, Qd)


@lru_cache(maxsize=None)
def check_planar_ddgp():
    """planar bracket * s1 s2 * D~ - (f^2 - l^2) N~ over the common denominator (exact)."""
    tp = planar_triple_products()
    Pa, Pb, Pg, Pd, Qa, Qb, Qg, Qd = E.pq_of(tp)
    t1, t2, t3, t4 = planar_tf_printed()
    N, D = t1 + t2 * P.l**2, t3 + t4 * P.l**2
    Sigma, _ = ddg_bracket_cleared(Pa, Pb, Pg, Pd, Qa, Qb, Qg, Qd)
    return preduce(-Sigma * P.s1 * P.s2 * D - (P.f**2 - P.l**2) * N * Pa * Pb * Pg * Pd)


# --------------------------------------------------------------------------- numerics

def _check(ctx, f, l, th1, th2):
    if not 0 < f < l:
        raise ValueError(f"need 0 < f < l, got f={f}, l={l}")
    if not 0 < th1 < ctx.pi:
        raise ValueError(f"theta1 must lie in (0, pi), got {th1}")
    if not -ctx.pi < th2 < 0:
        raise ValueError(f"theta2 must lie in (-pi, 0), got {th2}")


def _geom(ctx, f, l, th1, th2):
    m = ctx.sqrt((l - f) * (l + f))
    pts = {"F1": (-f, ctx.zero), "F2": (f, ctx.zero),
           "X1": (l * ctx.cos(th1), m * ctx.sin(th1)), "X2": (l * ctx.cos(th2), m * ctx.sin(th2))}

    def PQ(p, q, r):
        u = (q[0] - p[0], q[1] - p[1])
        v = (r[0] - p[0], r[1] - p[1])
        return u[0] * v[1] - u[1] * v[0], u[0] * v[0] + u[1] * v[1]

    F1, F2, X1, X2 = (pts[n] for n in ("F1", "F2", "X1", "X2"))
    pq = {"alpha": PQ(F2, X1, X2), "beta": PQ(X1, F1, F2),
          "gamma": PQ(F1, X2, X1), "delta": PQ(X2, F2, F1)}
    for name in ("alpha", "gamma"):
        if pq[name][0] <= 0:
            raise ValueError(f"not a convex void: the angle {name} is >= pi "
                             "(need f (sin th1 - sin th2) > l |sin(th1 - th2)|)")
    sides = {"a": l - f * ctx.cos(th1), "b": l + f * ctx.cos(th1),
             "c": l + f * ctx.cos(th2), "d": l - f * ctx.cos(th2)}
    return pts, pq, sides


def _inputs(ctx, f, l, th1, th2):
    vals = mp_reals(ctx, (("f", f, "(0, l)"), ("l", l, "(f, inf)"), ("theta1", th1, "(0, pi)"),
                          ("theta2", th2, "(-pi, 0)")))
    _check(ctx, *vals)
    ctx.prec += int(3.33 * (10 + max(0, int(-2 * ctx.log10(min(vals[0] / vals[1], 1 - vals[0] / vals[1]))))))
    return vals


def planar_vertices(f, l, theta1, theta2, dps=None):
    """(F1, F2, X1, X2) of the planar ellipse (2-tuples)."""
    with working(30 if check_dps(dps) is None else dps) as ctx:
        pts, _, _ = _geom(ctx, *_inputs(ctx, f, l, theta1, theta2))
        out = [pts[n] for n in ("F1", "F2", "X1", "X2")]
    return numeric_result(out, dps)


def planar_angles(f, l, theta1, theta2, dps=None):
    """(alpha, beta, gamma, delta) of the planar void on the ellipse; ValueError if not convex."""
    with working(30 if check_dps(dps) is None else dps) as ctx:
        _, pq, _ = _geom(ctx, *_inputs(ctx, f, l, theta1, theta2))
        out = [ctx.atan2(*pq[n]) for n in ("alpha", "beta", "gamma", "delta")]
    return numeric_result(out, dps)


def _ptf(ctx, f, th1, th2):
    s1, s2, Sd = ctx.sin(th1), ctx.sin(th2), ctx.sin(th1 - th2)
    return (-f**2 * (s1**2 - s2**2)**2, (2 * s1**2 - Sd**2 + 2 * s2**2) * Sd**2,
            f**2 * (s1 - s2)**2, -Sd**2)


def planar_tf_values(f, l, theta1, theta2, dps=None):
    """(t~1, t~2, t~3, t~4) of eq:supp-pl-tfi."""
    with working(30 if check_dps(dps) is None else dps) as ctx:
        f, l, a1, a2 = _inputs(ctx, f, l, theta1, theta2)
        out = list(_ptf(ctx, f, a1, a2))
    return numeric_result(out, dps)


def planar_gbar_second_tf(f, l, theta1, theta2, dps=None):
    """g~'' of the planar slit on the ellipse via eq:supp-pl-ddgp:
    k~_g (f^2 - l^2)/(sin th1 sin th2) (t~1 + t~2 l^2)/(t~3 + t~4 l^2),
    k~_g = d sin(beta) sin(delta) / (b^2 c sin^2(alpha) sin^2(gamma)).
    Zero for parallelograms (th1 - th2 = pi)."""
    with working(30 if check_dps(dps) is None else dps) as ctx:
        f, l, a1, a2 = _inputs(ctx, f, l, theta1, theta2)
        pts, pq, sd = _geom(ctx, f, l, a1, a2)
        ang = {k: ctx.atan2(*v) for k, v in pq.items()}
        kg = (sd["d"] * ctx.sin(ang["beta"]) * ctx.sin(ang["delta"])
              / (sd["b"]**2 * sd["c"] * ctx.sin(ang["alpha"])**2 * ctx.sin(ang["gamma"])**2))
        t1, t2, t3, t4 = _ptf(ctx, f, a1, a2)
        val = kg * (-(l - f) * (l + f)) / (ctx.sin(a1) * ctx.sin(a2)) * (t1 + t2 * l**2) / (t3 + t4 * l**2)
    return numeric_result(val, dps)
