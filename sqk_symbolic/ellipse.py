"""The spherical ellipse behind a slit with a + b = c + d (SM Sec. III, eq:fandx -- eq:supp-sp-tfi).

A slit F2 X1 F1 X2 with a + b = c + d = 2l is two points X1, X2 on the spherical ellipse with
foci F1, F2 (focal distance 2f, major axis 2l).  Everything is done on the **unit sphere with
scaled lengths** F = f sqrt(K), L = l sqrt(K) (the sphere of radius 1/sqrt(K) is the unit
sphere scaled by 1/sqrt(K); see :func:`scaling_identities`).

Algebraic variables (all real)::

    sf, cf = sin F, cos F          sl, cl = sin L, cos L
    s1, c1 = sin th1, cos th1      s2, c2 = sin th2, cos th2
    kap1, kap2 = cos(sigma_j) = sqrt(1 - sf**2 c_j**2) = cf * k^f_j      (k^f_j of eq:supp-sp-tfi)
    w = sqrt(sl**2 - sf**2)        (so that y_j = w s_j / cf)

with the *square rules* :data:`RULES` (``kap_j**2 -> 1 - sf**2 c_j**2``, ``w**2 -> sl**2 - sf**2``,
``c**2 -> 1 - s**2``).  Their leading monomials are pairwise coprime, so the rules form a
Groebner basis and the remainder computed by :func:`reduce_poly` is the unique normal form:
an expression whose numerator reduces to 0 vanishes at every point satisfying the relations.

Unit-sphere vertices (eq:fandx times sqrt(K))::

    F1 = (-sf, 0, cf),  F2 = (sf, 0, cf),
    X_j = (sl c_j, w s_j / cf, kap_j cl / cf),

and with sin(sigma_j) = sf c_j, cos(sigma_j) = kap_j:  |F2 X_j| = L - sigma_j,
|F1 X_j| = L + sigma_j, so a = L - sigma1, b = L + sigma1, d = L - sigma2, c = L + sigma2.

Public symbolic objects (cached, built lazily): :func:`vertices`, :func:`triple_products`,
:func:`tf_printed`, :func:`tf_trig`, :func:`bracket`, :func:`tf_form`, and the identity checks
used by ``proofs/convexity.py``.

Public numeric functions (every one takes ``dps``; None = float64 result):
:func:`ellipse_vertices`, :func:`ellipse_sides`, :func:`ellipse_angles`, :func:`tf_values`,
:func:`gbar_second_tf`, :func:`ellipse_from_slit`.
"""
from __future__ import annotations

from functools import lru_cache
from types import SimpleNamespace

import sympy as sp

from sqk_symbolic.slit import ddg_bracket, ddg_bracket_cleared
from numeric.input.precision import result, working

__all__ = [
    "S", "RULES", "GENS", "reduce_poly", "reduce_expr",
    "vertices", "triple_products", "tf_printed", "tf_trig", "bracket", "tf_form",
    "ellipse_vertices", "ellipse_sides", "ellipse_angles", "tf_values", "gbar_second_tf",
    "ellipse_from_slit",
]

# --------------------------------------------------------------------------- symbols / rules

S = SimpleNamespace(**{n: sp.Symbol(n, real=True) for n in
                       "sf cf sl cl s1 c1 s2 c2 kap1 kap2 w".split()})
#: trigonometric symbols (scaled lengths F, L; angles theta_j) for the series of Sec. V
T = SimpleNamespace(F=sp.Symbol("F", positive=True), L=sp.Symbol("L", positive=True),
                    th1=sp.Symbol("theta1", real=True), th2=sp.Symbol("theta2", real=True))

#: square rules, in reduction order (a replacement only uses variables reduced later)
RULES = (
    (S.kap1, 1 - S.sf**2 * S.c1**2),
    (S.kap2, 1 - S.sf**2 * S.c2**2),
    (S.w, S.sl**2 - S.sf**2),
    (S.cf, 1 - S.sf**2),
    (S.cl, 1 - S.sl**2),
    (S.c1, 1 - S.s1**2),
    (S.c2, 1 - S.s2**2),
)
GENS = (S.kap1, S.kap2, S.w, S.cf, S.cl, S.c1, S.c2, S.sf, S.sl, S.s1, S.s2)


def rules_text():
    return ", ".join(f"{v}**2 = {sp.sstr(r, order='lex')}" for v, r in RULES)


def reduce_poly(expr, rules=RULES, gens=GENS):
    """Normal form of the polynomial ``expr`` modulo ``v**2 - R`` for each rule ``(v, R)``.

    Each variable is split as p = sum_k p_k v**k and rewritten sum_k p_k R**(k//2) v**(k%2).
    Returns a ``sympy.Poly`` in ``gens``.
    """
    p = sp.Poly(sp.expand(expr), *gens)
    for v, R in rules:
        i = gens.index(v)
        Rp = sp.Poly(R, *gens)
        groups = {}
        for mon, coeff in p.terms():
            mm = list(mon)
            q, mm[i] = divmod(mon[i], 2)
            groups.setdefault(q, {})[tuple(mm)] = coeff
        out = sp.Poly(0, *gens)
        for q, dct in groups.items():
            out += sp.Poly.from_dict(dct, *gens) * Rp**q
        p = out
    return p


def reduce_expr(expr, rules=RULES, gens=GENS):
    """(numerator terms, reduced numerator Poly, denominator) of ``together(expr)``."""
    num, den = sp.fraction(sp.together(sp.expand(expr)))
    nterms = len(sp.Poly(sp.expand(num), *gens).terms()) if num != 0 else 0
    return nterms, reduce_poly(num, rules, gens), den


def is_zero(expr) -> bool:
    return reduce_expr(expr)[1].is_zero


# --------------------------------------------------------------------------- symbolic geometry

def _det(u, v, w):
    return sp.Matrix.hstack(u, v, w).det()


@lru_cache(maxsize=None)
def vertices():
    """(F1, F2, X1, X2) on the unit sphere (eq:fandx times sqrt(K)), as SymPy column vectors."""
    F1 = sp.Matrix([-S.sf, 0, S.cf])
    F2 = sp.Matrix([S.sf, 0, S.cf])
    X1 = sp.Matrix([S.sl * S.c1, S.w * S.s1 / S.cf, S.kap1 * S.cl / S.cf])
    X2 = sp.Matrix([S.sl * S.c2, S.w * S.s2 / S.cf, S.kap2 * S.cl / S.cf])
    return F1, F2, X1, X2


@lru_cache(maxsize=None)
def triple_products():
    """The unit-sphere values of eq:sss (P_*) and eq:ssc (Q_*).

    For unit vectors, [(u x v) x (u x w)] . u = det(u, v, w) and (u x v).(u x w) =
    v.w - (u.v)(u.w); so P_alpha = det(F2, X1, X2) = sin A sin D sin(alpha),
    Q_alpha = X1.X2 - (F2.X1)(F2.X2) = sin A sin D cos(alpha), etc.
    Returned as the literal triple products of eq:sss / eq:ssc (not the simplified forms).
    """
    F1, F2, X1, X2 = vertices()

    def P(u, v, w):
        return (u.cross(v)).cross(u.cross(w)).dot(u)

    def Q(u, v, w):
        return u.cross(v).dot(u.cross(w))

    return {
        "P_alpha": P(F2, X1, X2), "P_beta": P(X1, F1, F2),
        "P_gamma": P(F1, X2, X1), "P_delta": P(X2, F2, F1),
        "Q_alpha": Q(F2, X1, X2), "Q_beta": Q(X1, F1, F2),
        "Q_gamma": Q(F1, X2, X1), "Q_delta": Q(X2, F2, F1),
    }


@lru_cache(maxsize=None)
def tf_printed():
    """t^f_1..t^f_4 exactly as printed in eq:supp-sp-tfi, in the algebraic variables.

    k^f_j = kap_j / cf,  tan F = sf / cf,  sin(th1 - th2) = s1 c2 - c1 s2.
    """
    k1, k2 = S.kap1 / S.cf, S.kap2 / S.cf
    s1, s2, sf, cf = S.s1, S.s2, S.sf, S.cf
    Sd = s1 * S.c2 - S.c1 * s2
    t1 = (4 * sf**2 * (sf / cf)**2 * (k2 * s1 - k1 * s2)**2 * s1**2 * s2**2
          - sf**2 * (s1**2 - s2**2)**2)
    t2 = cf**2 * (2 * s1**2 - Sd**2 + 2 * s2**2) * Sd**2
    t3 = sf**2 * (k2 * s1 - k1 * s2)**2
    t4 = -cf**2 * Sd**2
    return t1, t2, t3, t4


@lru_cache(maxsize=None)
def tf_trig():
    """t^f_1..t^f_4 of eq:supp-sp-tfi in trigonometric form, in T.F (= f sqrt K), T.th1, T.th2."""
    F, a1, a2 = T.F, T.th1, T.th2
    k1 = sp.sqrt(sp.cos(a1)**2 + sp.sin(a1)**2 / sp.cos(F)**2)
    k2 = sp.sqrt(sp.cos(a2)**2 + sp.sin(a2)**2 / sp.cos(F)**2)
    s1, s2, Sd = sp.sin(a1), sp.sin(a2), sp.sin(a1 - a2)
    t1 = (4 * sp.sin(F)**2 * sp.tan(F)**2 * (k2 * s1 - k1 * s2)**2 * s1**2 * s2**2
          - sp.sin(F)**2 * (s1**2 - s2**2)**2)
    t2 = sp.cos(F)**2 * (2 * s1**2 - Sd**2 + 2 * s2**2) * Sd**2
    t3 = sp.sin(F)**2 * (k2 * s1 - k1 * s2)**2
    t4 = -sp.cos(F)**2 * Sd**2
    return t1, t2, t3, t4


@lru_cache(maxsize=None)
def reduced_products():
    """P = det(u, v, w), Q = v.w - (u.v)(u.w) for the same (u, v, w) as :func:`triple_products`.

    Equal to the literal triple products wherever |u| = 1 (:func:`check_sss_ssc`); the
    lower degree keeps the reduction of eq:supp-sp-ddgp fast."""
    F1, F2, X1, X2 = vertices()
    args = {"alpha": (F2, X1, X2), "beta": (X1, F1, F2), "gamma": (F1, X2, X1), "delta": (X2, F2, F1)}
    out = {}
    for n, (u, v, w) in args.items():
        out[f"P_{n}"] = _det(u, v, w)
        out[f"Q_{n}"] = v.dot(w) - u.dot(v) * u.dot(w)
    return out


@lru_cache(maxsize=None)
def check_vector_identities():
    """Generic 3-vectors: (u x v) x (u x w) - det(u, v, w) u  and
    (u x v).(u x w) - [(u.u)(v.w) - (u.v)(u.w)]  (both expand to 0)."""
    u = sp.Matrix(sp.symbols("u1:4", real=True))
    v = sp.Matrix(sp.symbols("v1:4", real=True))
    w = sp.Matrix(sp.symbols("w1:4", real=True))
    lhs = (u.cross(v)).cross(u.cross(w)) - _det(u, v, w) * u
    lag = u.cross(v).dot(u.cross(w)) - (u.dot(u) * v.dot(w) - u.dot(v) * u.dot(w))
    return all(sp.expand(x) == 0 for x in lhs) and sp.expand(lag) == 0


@lru_cache(maxsize=None)
def check_sss_ssc():
    """Literal triple products of eq:sss / eq:ssc minus :func:`reduced_products` (unit sphere)."""
    lit, red = triple_products(), reduced_products()
    return {k: reduce_expr(lit[k] - red[k]) for k in lit}


@lru_cache(maxsize=None)
def bracket():
    """The bracket of eq:supp-sp-ddg in eq:sss / eq:ssc form.

    sin A sin D sin(alpha) cot(gamma) = P_alpha Q_gamma / P_gamma (the factor sin B sin C of
    cot(gamma) = Q_gamma/P_gamma cancels), and so on:
    bracket = -(Pa Qg/Pg + Pg Qa/Pa + Pb Qd/Pd + Pd Qb/Pb).
    """
    tp = reduced_products()
    Pa, Pb, Pg, Pd, Qa, Qb, Qg, Qd = pq_of(tp)
    return ddg_bracket(Pa, Pb, Pg, Pd, Qa, Qb, Qg, Qd)


@lru_cache(maxsize=None)
def tf_parts():
    """(prefactor, numerator N, denominator D) of eq:supp-sp-ddgp with the printed t^f."""
    t1, t2, t3, t4 = tf_printed()
    pre = (S.sf**2 - S.sl**2) / (S.s1 * S.s2)
    return pre, t1 * S.cl**2 + t2 * S.sl**2, t3 * S.cl**2 + t4 * S.sl**2


@lru_cache(maxsize=None)
def tf_form():
    """The right-hand side of eq:supp-sp-ddgp divided by kbar_g: prefactor * N / D."""
    pre, N, D = tf_parts()
    return pre * N / D


# --------------------------------------------------------------------------- identity checks

@lru_cache(maxsize=None)
def check_unit_and_foci():
    """|X_j|^2 - 1, F2.X_j - cos(L - sigma_j), F1.X_j - cos(L + sigma_j), cos^2+sin^2 of sigma_j."""
    F1, F2, X1, X2 = vertices()
    out = {}
    for j, (X, kap, c) in enumerate(((X1, S.kap1, S.c1), (X2, S.kap2, S.c2)), 1):
        sig_c, sig_s = kap, S.sf * c
        out[f"|X{j}|^2 - 1"] = reduce_expr(X.dot(X) - 1)
        out[f"F2.X{j} - cos(L - sigma{j})"] = reduce_expr(F2.dot(X) - (S.cl * sig_c + S.sl * sig_s))
        out[f"F1.X{j} - cos(L + sigma{j})"] = reduce_expr(F1.dot(X) - (S.cl * sig_c - S.sl * sig_s))
        out[f"cos^2 sigma{j} + sin^2 sigma{j} - 1"] = reduce_expr(sig_c**2 + sig_s**2 - 1)
    return out


@lru_cache(maxsize=None)
def simplified_triple_products():
    """Closed forms of the P's (checked by reduction): with Kd = tf cl (k2 s1 - k1 s2),
    P_alpha = w (Kd - sl S12), P_gamma = w (Kd + sl S12), P_beta = 2 sf w s1, P_delta = -2 sf w s2,
    where S12 = sin(th1 - th2) and w s_j = cf y_j."""
    tp = reduced_products()
    Sd = S.s1 * S.c2 - S.c1 * S.s2
    Kd = S.sf * S.cl * (S.kap2 * S.s1 - S.kap1 * S.s2) / S.cf**2
    closed = {
        "P_alpha": S.w * (Kd - S.sl * Sd),
        "P_gamma": S.w * (Kd + S.sl * Sd),
        "P_beta": 2 * S.sf * S.w * S.s1,
        "P_delta": -2 * S.sf * S.w * S.s2,
    }
    return closed, {k: reduce_expr(tp[k] - v) for k, v in closed.items()}


@lru_cache(maxsize=None)
def check_id2():
    """Numerator and denominator of eq:supp-sp-id-2 minus (y1 - y2) sin 2F (unit sphere)."""
    F1, F2, X1, X2 = vertices()
    tp = reduced_products()
    y1, y2 = X1[1], X2[1]
    target = (y1 - y2) * 2 * S.sf * S.cf
    num = tp["P_delta"] + tp["P_beta"]
    # A = (cos A + cos D)/(sin A sin D cos(alpha) + cos A cos D + 1); by eq:ssc and the cosine
    # rule the denominator is X1.X2 + 1, cos a = F2.X1, cos d = F2.X2; likewise for B.
    e = X1.dot(X2)
    A = (F2.dot(X1) + F2.dot(X2)) / (tp["Q_alpha"] + F2.dot(X1) * F2.dot(X2) + 1)
    B = (F1.dot(X1) + F1.dot(X2)) / (tp["Q_gamma"] + F1.dot(X2) * F1.dot(X1) + 1)
    den = B * tp["P_alpha"] + A * tp["P_gamma"]
    return {
        "numerator - (y1-y2) sin2F": reduce_expr(num - target),
        "denominator - (y1-y2) sin2F": reduce_expr(den - target),
        "cosine rule: Q_alpha + cos a cos d - X1.X2": reduce_expr(tp["Q_alpha"] + F2.dot(X1) * F2.dot(X2) - e),
    }


def pq_of(tp):
    """(P_alpha, P_beta, P_gamma, P_delta, Q_alpha, ..., Q_delta) of a triple-product dict."""
    names = ("alpha", "beta", "gamma", "delta")
    return tuple(tp[f"P_{n}"] for n in names) + tuple(tp[f"Q_{n}"] for n in names)


@lru_cache(maxsize=None)
def check_ddgp():
    """bracket * (s1 s2) * D - (sf^2 - sl^2) * N, over the common denominator of the P's."""
    tp = reduced_products()
    Pa, Pb, Pg, Pd, Qa, Qb, Qg, Qd = pq_of(tp)
    pre, N, D = tf_parts()
    # bracket * Pa Pb Pg Pd = -Sigma (a polynomial); the claim bracket = pre N / D becomes
    # -Sigma * s1 s2 D = (sf^2 - sl^2) N Pa Pb Pg Pd.
    Sigma, _ = ddg_bracket_cleared(Pa, Pb, Pg, Pd, Qa, Qb, Qg, Qd)
    expr = -Sigma * S.s1 * S.s2 * D - (S.sf**2 - S.sl**2) * N * Pa * Pb * Pg * Pd
    return reduce_expr(expr)


@lru_cache(maxsize=None)
def check_denominator():
    """D (sl^2 - sf^2) - cf^2 P_alpha P_gamma  (eq. after eq:supp-sp-tfi)."""
    tp = reduced_products()
    _, _, D = tf_parts()
    return reduce_expr(D * (S.sl**2 - S.sf**2) - S.cf**2 * tp["P_alpha"] * tp["P_gamma"])


def _sin_diff():
    return S.s1 * S.c2 - S.c1 * S.s2


@lru_cache(maxsize=None)
def check_t2_rewrite():
    """t^f_2 minus its printed rewriting (second display after eq:supp-sp-tfi)."""
    t2 = tf_printed()[1]
    s1, s2, c1, c2 = S.s1, S.s2, S.c1, S.c2
    rew = S.cf**2 * (2 * s1**2 * s2**2 + (s1 + s2)**2 + 2 * (c1 * c2 - 1) * s1 * s2) * _sin_diff()**2
    return rew, reduce_expr(t2 - rew)


@lru_cache(maxsize=None)
def check_endpoint():
    """t1 cf^2 + t2 sf^2 minus the printed right-hand side (value of N at L = F)."""
    t1, t2, _, _ = tf_printed()
    k1, k2 = S.kap1 / S.cf, S.kap2 / S.cf
    rhs = 4 * S.sf**2 * S.s1**2 * S.s2**2 * (S.cf**2 * _sin_diff()**2
                                            + S.sf**2 * (k2 * S.s1 - k1 * S.s2)**2)
    return rhs, reduce_expr(t1 * S.cf**2 + t2 * S.sf**2 - rhs)


@lru_cache(maxsize=None)
def check_interpolation():
    """N(u) - [(1 - lam) N(sf^2) + lam N(1)], lam = (u - sf^2)/(1 - sf^2), u = sl^2 (cl^2 = 1 - u)."""
    t1, t2, _, _ = tf_printed()
    u = sp.Symbol("u", real=True)
    Nu = t1 * (1 - u) + t2 * u
    lam = (u - S.sf**2) / (1 - S.sf**2)
    N0 = t1 * (1 - S.sf**2) + t2 * S.sf**2
    N1 = t2
    diff = sp.together(Nu - ((1 - lam) * N0 + lam * N1))
    num, den = sp.fraction(diff)
    return sp.expand(num) == 0, den


# --------------------------------------------------------------------------- numerics

def _reals(ctx, triples):
    """(name, value, allowed range) triples converted to ``ctx``; a value that is not a finite
    real number (None, text, NaN, inf, complex) raises ValueError naming it -- never a NaN."""
    from numeric.input.numbers import real_input_mp

    return [real_input_mp(ctx, v, name, allowed) for name, v, allowed in triples]


def _ellipse_inputs(ctx, f, l, th1, th2, K):
    """(f, l, theta1, theta2, K) converted to ``ctx`` and checked against the domain."""
    vals = _reals(ctx, (("f", f, "(0, l)"), ("l", l, "(f, pi/(2 sqrt(K)))"),
                        ("theta1", th1, "(0, pi)"), ("theta2", th2, "(-pi, 0)"),
                        ("K", K, "[0, inf)")))
    _check_inputs(ctx, *vals)
    return vals


def _check_inputs(ctx, f, l, th1, th2, K):
    if K < 0:
        raise ValueError(f"K must be >= 0, got {K}")
    if not 0 < f < l:
        raise ValueError(f"need 0 < f < l (focal half-distance below semi-major axis), got f={f}, l={l}")
    if K > 0 and not l * ctx.sqrt(K) < ctx.pi / 2:
        raise ValueError(f"need l*sqrt(K) < pi/2, got {l * ctx.sqrt(K)}")
    if not 0 < th1 < ctx.pi:
        raise ValueError(f"theta1 must lie in (0, pi), got {th1}")
    if not -ctx.pi < th2 < 0:
        raise ValueError(f"theta2 must lie in (-pi, 0), got {th2}")


def _guard(ctx, f, l, K):
    """Extra digits for the cancellations of small scaled lengths and thin slits."""
    r = ctx.sqrt(K) if K > 0 else 1
    small = min(f * r, (l - f) * r, ctx.mpf(1))
    return 10 + max(0, int(-2 * ctx.log10(small)))


def _unit_geometry(ctx, f, l, th1, th2, K):
    """Vertices, sines of the sides, and the P's / Q's on the unit sphere (K > 0)."""
    r = ctx.sqrt(K)
    Fs, Ls = f * r, l * r
    sf, cf, sl, cl = ctx.sin(Fs), ctx.cos(Fs), ctx.sin(Ls), ctx.cos(Ls)
    w = ctx.sqrt(ctx.sin(Ls - Fs) * ctx.sin(Ls + Fs))   # sqrt(sl^2 - sf^2), stable for thin slits
    pts = {"F1": (-sf, ctx.zero, cf), "F2": (sf, ctx.zero, cf)}
    sig = {}
    for j, th in ((1, th1), (2, th2)):
        s, c = ctx.sin(th), ctx.cos(th)
        kap = ctx.sqrt(1 - (sf * c)**2)
        pts[f"X{j}"] = (sl * c, w * s / cf, kap * cl / cf)
        sig[j] = ctx.asin(sf * c)
    sides = {"a": Ls - sig[1], "b": Ls + sig[1], "d": Ls - sig[2], "c": Ls + sig[2]}
    return Fs, Ls, pts, sides


def _dot(p, q):
    return p[0] * q[0] + p[1] * q[1] + p[2] * q[2]


def _cross(p, q):
    return (p[1] * q[2] - p[2] * q[1], p[2] * q[0] - p[0] * q[2], p[0] * q[1] - p[1] * q[0])


def _PQ(P, V, W):
    return _dot(P, _cross(V, W)), _dot(V, W) - _dot(P, V) * _dot(P, W)


def _angles_unit(ctx, pts):
    F1, F2, X1, X2 = pts["F1"], pts["F2"], pts["X1"], pts["X2"]
    PQ = {"alpha": _PQ(F2, X1, X2), "beta": _PQ(X1, F1, F2),
          "gamma": _PQ(F1, X2, X1), "delta": _PQ(X2, F2, F1)}
    for name in ("alpha", "gamma"):
        if PQ[name][0] <= 0:
            raise ValueError(f"not a convex void: the angle {name} is >= pi (need "
                             "tan(f)cot(l)(k2 sin th1 - k1 sin th2) > |sin(th1 - th2)|)")
    return {k: ctx.atan2(p, q) for k, (p, q) in PQ.items()}, PQ


def ellipse_vertices(f, l, theta1, theta2, K, dps=None):
    """(F1, F2, X1, X2) of eq:fandx on the sphere of radius 1/sqrt(K) (K > 0)."""
    d = 30 if dps is None else dps
    with working(d) as ctx:
        f, l, a1, a2, K = _ellipse_inputs(ctx, f, l, theta1, theta2, K)
        if K == 0:
            raise ValueError("K = 0 is the planar ellipse: use sqk_symbolic.planar.planar_vertices")
        ctx.prec += int(3.33 * _guard(ctx, f, l, K))
        _, _, pts, _ = _unit_geometry(ctx, f, l, a1, a2, K)
        R = 1 / ctx.sqrt(K)
        out = [tuple(R * x for x in pts[n]) for n in ("F1", "F2", "X1", "X2")]
    return _ret(out, dps)


def _ret(x, dps):
    if dps is None:
        if isinstance(x, (list, tuple)):
            return type(x)(_ret(v, None) for v in x)
        return float(x)
    return result(x, dps)


def ellipse_sides(f, l, theta1, theta2, K, dps=None):
    """(a, b, c, d): a = l - s1, b = l + s1, c = l + s2, d = l - s2 with
    sin(s_j sqrt K) = sin(f sqrt K) cos(theta_j) (K > 0); s_j = f cos(theta_j) for K = 0."""
    d_ = 30 if dps is None else dps
    with working(d_) as ctx:
        f, l, a1, a2, K = _ellipse_inputs(ctx, f, l, theta1, theta2, K)
        if K == 0:
            s1, s2 = f * ctx.cos(a1), f * ctx.cos(a2)
        else:
            r = ctx.sqrt(K)
            s1 = ctx.asin(ctx.sin(f * r) * ctx.cos(a1)) / r
            s2 = ctx.asin(ctx.sin(f * r) * ctx.cos(a2)) / r
        out = [l - s1, l + s1, l + s2, l - s2]
    return _ret(out, dps)


def ellipse_angles(f, l, theta1, theta2, K, dps=None):
    """(alpha, beta, gamma, delta) of the void, from eq:sss / eq:ssc (atan2(P, Q)).

    Raises ValueError if the void is not convex (alpha or gamma >= pi)."""
    if K == 0:
        from .planar import planar_angles
        return planar_angles(f, l, theta1, theta2, dps)
    d = 30 if dps is None else dps
    with working(d) as ctx:
        f, l, a1, a2, K = _ellipse_inputs(ctx, f, l, theta1, theta2, K)
        ctx.prec += int(3.33 * _guard(ctx, f, l, K))
        _, _, pts, _ = _unit_geometry(ctx, f, l, a1, a2, K)
        ang, _ = _angles_unit(ctx, pts)
        out = [ang[n] for n in ("alpha", "beta", "gamma", "delta")]
    return _ret(out, dps)


def _tf_numeric(ctx, Fs, th1, th2):
    sf, cf = ctx.sin(Fs), ctx.cos(Fs)
    s1, s2 = ctx.sin(th1), ctx.sin(th2)
    k1 = ctx.sqrt(ctx.cos(th1)**2 + s1**2 / cf**2)
    k2 = ctx.sqrt(ctx.cos(th2)**2 + s2**2 / cf**2)
    Sd = ctx.sin(th1 - th2)
    m = k2 * s1 - k1 * s2
    t1 = 4 * sf**2 * ctx.tan(Fs)**2 * m**2 * s1**2 * s2**2 - sf**2 * (s1**2 - s2**2)**2
    t2 = cf**2 * (2 * s1**2 - Sd**2 + 2 * s2**2) * Sd**2
    t3 = sf**2 * m**2
    t4 = -cf**2 * Sd**2
    return t1, t2, t3, t4


def tf_values(f, l, theta1, theta2, K, dps=None):
    """(t^f_1, t^f_2, t^f_3, t^f_4) of eq:supp-sp-tfi at f sqrt(K) (K > 0; they do not depend on l)."""
    d = 30 if dps is None else dps
    with working(d) as ctx:
        f, l, a1, a2, K = _ellipse_inputs(ctx, f, l, theta1, theta2, K)
        if K == 0:
            raise ValueError("K = 0: use sqk_symbolic.planar.planar_tf_values")
        ctx.prec += int(3.33 * _guard(ctx, f, l, K))
        out = list(_tf_numeric(ctx, f * ctx.sqrt(K), a1, a2))
    return _ret(out, dps)


def gbar_second_tf(f, l, theta1, theta2, K, dps=None):
    """gbar'' = d^2 cos(beta) / d cos(alpha)^2 of the slit on the ellipse, via eq:supp-sp-ddgp.

    kbar_g (eq:kgbar) from the angles of eq:sss / eq:ssc, times
    (sin^2 F - sin^2 L)/(sin th1 sin th2) * (t1 cos^2 L + t2 sin^2 L)/(t3 cos^2 L + t4 sin^2 L).
    Domain: 0 < f < l, l sqrt(K) < pi/2, th1 in (0, pi), th2 in (-pi, 0), convex void.
    K = 0 gives the planar form (eq:supp-pl-ddgp, :func:`sqk_symbolic.planar.planar_gbar_second_tf`).

    >>> v = gbar_second_tf(0.3, 0.9, 1.1, -2.0, 1.0)
    >>> isinstance(v, float) and v > 0
    True
    """
    if K == 0:
        from .planar import planar_gbar_second_tf
        return planar_gbar_second_tf(f, l, theta1, theta2, dps)
    d = 30 if dps is None else dps
    with working(d) as ctx:
        f, l, a1, a2, K = _ellipse_inputs(ctx, f, l, theta1, theta2, K)
        ctx.prec += int(3.33 * _guard(ctx, f, l, K))
        Fs, Ls, pts, sd = _unit_geometry(ctx, f, l, a1, a2, K)
        ang, _ = _angles_unit(ctx, pts)
        sa, sb, sc, sdd = (ctx.sin(sd[n]) for n in ("a", "b", "c", "d"))
        kg = (ctx.sin(ang["beta"]) * ctx.sin(ang["delta"]) * sdd
              / (ctx.sin(ang["alpha"])**2 * ctx.sin(ang["gamma"])**2 * sb**2 * sc))
        t1, t2, t3, t4 = _tf_numeric(ctx, Fs, a1, a2)
        sl2, cl2 = ctx.sin(Ls)**2, ctx.cos(Ls)**2
        pre = -ctx.sin(Ls - Fs) * ctx.sin(Ls + Fs) / (ctx.sin(a1) * ctx.sin(a2))
        val = kg * pre * (t1 * cl2 + t2 * sl2) / (t3 * cl2 + t4 * sl2)
    return _ret(val, dps)


def ellipse_from_slit(a, b, c, d, K, cos_alpha, dps=None):
    """(f, l, theta1, theta2) of the slit with sides a, b, c, d (a + b = c + d) at cos(alpha).

    l = (a + b)/2;  sigma1 = (b - a)/2, sigma2 = (c - d)/2;  beta from the diagonal X1X2
    (cosine rules in the triangles F2X1X2 and X1F1X2), then the focal distance 2f from the
    triangle F2X1F1: sin^2 F = sin^2 L - sin A sin B cos^2(beta/2) (planar: f^2 = l^2 - a b
    cos^2(beta/2));  cos(theta_j) = sin(sigma_j sqrt K)/sin(F) (planar: sigma_j / f),
    theta1 in (0, pi), theta2 in (-pi, 0).  Requires a + b = c + d (to 1e-(dps-5) relative),
    (a+b) sqrt(K) < pi, and a convex void at this cos(alpha); raises ValueError otherwise.
    """
    d_ = 30 if dps is None else dps
    with working(d_) as ctx:
        a, b, c, dd, K, x = _reals(ctx, (("a", a, "(0, pi/sqrt(K))"), ("b", b, "(0, pi/sqrt(K))"),
                                         ("c", c, "(0, pi/sqrt(K))"), ("d", d, "(0, pi/sqrt(K))"),
                                         ("K", K, "[0, inf)"), ("cos(alpha)", cos_alpha, "(-1, 1)")))
        if K < 0:
            raise ValueError(f"K must be >= 0, got {K}")
        if min(a, b, c, dd) <= 0:
            raise ValueError("side lengths must be positive")
        if abs((a + b) - (c + dd)) > ctx.mpf(10)**(-(d_ - 5)) * (a + b):
            raise ValueError(f"need a + b = c + d, got {a + b} vs {c + dd}")
        if not -1 < x < 1:
            raise ValueError(f"cos(alpha) must lie in (-1, 1), got {x}")
        r = ctx.sqrt(K) if K > 0 else ctx.one
        if K > 0 and not (a + b) * r < ctx.pi:
            raise ValueError("need (a + b) sqrt(K) < pi (ellipse with l sqrt(K) < pi/2)")
        # cosine rules of tiny scaled lengths lose ~2 log10(1/A) digits, coincident foci ~ as many
        small = min(a, b, c, dd) * r
        ctx.prec += int(3.33 * (60 + max(0, int(-4 * ctx.log10(small)))))
        tol = ctx.mpf(2) ** (40 - ctx.prec)

        def acos(v):
            # arguments computed from valid data may overshoot +-1 by rounding only
            if abs(v) > 1 + tol:
                raise ValueError("no convex void with these sides at this cos(alpha)")
            return ctx.acos(max(-ctx.one, min(ctx.one, v)))

        A, B, C, D = a * r, b * r, c * r, dd * r
        L = (A + B) / 2
        if K > 0:
            cE = ctx.cos(A) * ctx.cos(D) + ctx.sin(A) * ctx.sin(D) * x
            E = acos(cE)
            b1 = acos((ctx.cos(D) - ctx.cos(A) * cE) / (ctx.sin(A) * ctx.sin(E)))
            b2 = acos((ctx.cos(C) - ctx.cos(B) * cE) / (ctx.sin(B) * ctx.sin(E)))
            sF2 = ctx.sin(L)**2 - ctx.sin(A) * ctx.sin(B) * ctx.cos((b1 + b2) / 2)**2
            if not sF2 > 0:
                raise ValueError("degenerate void (coincident foci)")
            sF = ctx.sqrt(sF2)
            Fs = ctx.asin(sF)
            cth1 = ctx.sin((B - A) / 2) / sF
            cth2 = ctx.sin((C - D) / 2) / sF
        else:
            E2 = A**2 + D**2 - 2 * A * D * x
            E = ctx.sqrt(E2)
            b1 = acos((A**2 + E2 - D**2) / (2 * A * E))
            b2 = acos((B**2 + E2 - C**2) / (2 * B * E))
            sF2 = L**2 - A * B * ctx.cos((b1 + b2) / 2)**2
            if not sF2 > 0:
                raise ValueError("degenerate void (coincident foci)")
            Fs = ctx.sqrt(sF2)
            cth1, cth2 = (B - A) / 2 / Fs, (C - D) / 2 / Fs
        if b1 + b2 >= ctx.pi or abs(cth1) >= 1 or abs(cth2) >= 1:
            raise ValueError("no convex void with these sides at this cos(alpha)")
        out = [Fs / r, L / r, ctx.acos(cth1), -ctx.acos(cth2)]
    return _ret(out, dps)
