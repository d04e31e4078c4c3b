"""Numeric evaluation on the ellipse of a slit (SM Sec. III): vertices, sides, angles, t^f
values and gbar'' by eq:supp-sp-ddgp, and the ellipse of a given slit.

Public functions (every one takes ``dps``: None = float64 result, else mpf with ``dps``
digits): :func:`ellipse_vertices`, :func:`ellipse_sides`, :func:`ellipse_angles`,
:func:`tf_values`, :func:`gbar_second_tf`, :func:`ellipse_from_slit`.  Inputs follow the
package's input rule (:func:`sqk_symbolic.inputs.mp_reals`: numbers of every kind, text only
through the safe grammar); K = 0 is delegated to the plane forms of
:mod:`sqk_symbolic.planar`.  Re-exported by :mod:`sqk_symbolic.ellipse`.
"""
from __future__ import annotations

from numeric.input.precision import check_dps, working

from .inputs import as_exact, mp_reals, numeric_result
from .planar import planar_angles, planar_gbar_second_tf

__all__ = [
    "ellipse_vertices", "ellipse_sides", "ellipse_angles", "tf_values", "gbar_second_tf",
    "ellipse_from_slit",
]

_reals = mp_reals
_ret = numeric_result


def _plane(K):
    """K == 0 for a K that passes the input rule (checked before any comparison)."""
    return bool(as_exact(K, "K", "[0, inf)", symbolic=False).is_zero)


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
    d = 30 if check_dps(dps) is None else dps
    with working(d) as ctx:
        f, l, a1, a2, K = _ellipse_inputs(ctx, f, l, theta1, theta2, K)
        if K == 0:
            raise ValueError("K = 0 is the planar ellipse: use sqk_symbolic.planar.planar_vertices")
        ctx.prec += int(3.33 * _guard(ctx, f, l, K))
        _, _, pts, _ = _unit_geometry(ctx, f, l, a1, a2, K)
        R = 1 / ctx.sqrt(K)
        out = [tuple(R * x for x in pts[n]) for n in ("F1", "F2", "X1", "X2")]
    return _ret(out, dps)



def ellipse_sides(f, l, theta1, theta2, K, dps=None):
    """(a, b, c, d): a = l - s1, b = l + s1, c = l + s2, d = l - s2 with
    sin(s_j sqrt K) = sin(f sqrt K) cos(theta_j) (K > 0); s_j = f cos(theta_j) for K = 0."""
    d_ = 30 if check_dps(dps) is None else dps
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
    if _plane(K):
        return planar_angles(f, l, theta1, theta2, dps)
    d = 30 if check_dps(dps) is None else dps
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
    d = 30 if check_dps(dps) is None else dps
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
    if _plane(K):
        return planar_gbar_second_tf(f, l, theta1, theta2, dps)
    d = 30 if check_dps(dps) is None else dps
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
    d_ = 30 if check_dps(dps) is None else dps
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
