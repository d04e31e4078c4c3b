"""Enclosures and adaptive subdivision of the convexity certificate (SM Sec. III).

In scaled variables F = f sqrt(K), L = l sqrt(K) and ellipse angles th1 in (0, pi),
th2 in (-pi, 0) (eq:fandx), the bracket of eq:supp-sp-ddg equals
(sin^2 F - sin^2 L)/(sin th1 sin th2) * N / D (eq:supp-sp-ddgp) with

    N = t1 cos^2 L + t2 sin^2 L,   D = t3 cos^2 L + t4 sin^2 L,

and t1..t4 as printed in eq:supp-sp-tfi.  Exactly (with S12 = sin(th1 - th2), m = k2 sin th1 -
k1 sin th2, the identities sin^2 th1 - sin^2 th2 = sin(th1 + th2) S12 and 2 sin^2 th1 +
2 sin^2 th2 - S12^2 = 4 sin^2 th1 sin^2 th2 + sin^2(th1 + th2)):

    N = 4 s1^2 s2^2 Q + (s1^2 - s2^2)^2 (sin^2 L - sin^2 F),
    Q = sin^2F tan^2F cos^2L m^2 + cos^2F sin^2L S12^2,

so at a point with L >= F (both in (0, pi/2)) N >= 4 s1^2 s2^2 Q, and the lower bound of N
over a box is that of the product s1^2 s2^2 Q: no cancellation, also where N ~ s1^2 s2^2
(th1 -> 0, th2 -> -pi) or t2 -> 0 (th1 - th2 -> pi).  The checker verifies this identity
exactly (polynomials in the sines and cosines, reduced by their Pythagorean relations).

:func:`certify_convexity` covers a 4-D box of (F, L, th1, th2) by sub-boxes, found by adaptive
bisection, each with a verdict that python-flint ``arb`` balls establish; every verdict is
about the box's points with L - F >= margin (so L >= F_lo + margin: the lower L end used is
max(L_lo, F_lo + margin)):

* ``"positive"``: lower bounds of N (by the product above) and of D over the box are > 0;
* ``"excluded"``: either L - F <= margin everywhere in the box (a thin slit, outside the
  certified domain), or no point of the box is a convex void: the criterion of the convexity
  domain, G = tan F cos L (k2 sin th1 - k1 sin th2) - sin L |sin(th1 - th2)| > 0, fails
  everywhere (G's upper bound is <= 0);
* ``"boundary"``: N > 0 and M = tan F cos L m > 0 on the box, so D > 0 at its convex points
  by the exact factorisation D = cos^2 F (M - sin L |S12|)(M + sin L |S12|) (expand, with
  sin F = tan F cos F).  The generator uses it for boxes that may meet G = 0 (where D -> 0
  and no box can be "positive") once G varies by at most ``boundary_tol`` over the box.

Enclosures.  Q and D are affine in u = sin^2 L, which is increasing in L on [0, pi/2], so their
extremes over an L-interval are at its two ends; at each end the enclosure over (F, th1, th2)
is the mean-value form f(c) + sum_i df/dx_i(X) (X_i - c_i) (gradients by forward
differentiation in ball arithmetic), intersected with the plain ball evaluation.  G is
decreasing in L (tan F cos L and -sin L both decrease), so its maximum is at the lower L end.
A box is split along the coordinate whose derivative bound contributes most to the width of
the failing enclosure.
"""
from __future__ import annotations

import math
import time
from contextlib import contextmanager
from fractions import Fraction

import flint
from flint import arb

from numeric.input.numbers import real_input_float

__all__ = ["certify_convexity", "subdivide", "step", "summarise", "NAMES", "FULL_DOMAIN", "DEFAULT_DOMAIN",
           "TINY_DOMAIN", "FULL_BOX", "DEFAULT_BOX", "DEFAULT_MARGIN", "BOUNDARY_TOL", "EDGES",
           "VERDICTS", "PREC", "check_domain", "evaluate_box", "check_options"]

#: the coordinates of a box, in this order
NAMES = ("F", "L", "th1", "th2")
#: working precision of the balls (bits)
PREC = 64
#: points with L - F <= DEFAULT_MARGIN (thin slits, the edge L -> F) are outside the domain
DEFAULT_MARGIN = 0.01
#: a box that may meet G = 0 becomes "boundary" once G varies by at most this over it
BOUNDARY_TOL = 0.1
#: the lemma's domain away from its degenerate edges
FULL_DOMAIN = {"F": (0.05, 0.5), "L": (0.06, math.pi / 2 - 0.05),
               "th1": (0.05, math.pi - 0.05), "th2": (-math.pi + 0.05, -0.05)}
#: the default box of the command line (certified in about a minute; away from L -> F)
DEFAULT_DOMAIN = {"F": (0.2, 0.4), "L": (0.6, 1.2), "th1": (0.5, math.pi - 0.5),
                  "th2": (-math.pi + 0.5, -0.5)}
#: FULL_DOMAIN and DEFAULT_DOMAIN as --box text
FULL_BOX = "F=0.05:0.5,L=0.06:pi/2-0.05,th1=0.05:pi-0.05,th2=-pi+0.05:-0.05"
DEFAULT_BOX = "F=0.2:0.4,L=0.6:1.2,th1=0.5:pi-0.5,th2=-pi+0.5:-0.5"
#: a box certified in a few seconds (tests, CI)
TINY_DOMAIN = {"F": (0.3, 0.4), "L": (0.6, 0.9), "th1": (1.0, 1.6), "th2": (-2.2, -1.4)}

#: what each verdict of a certificate asserts (written into the certificate)
VERDICTS = {
    "positive": "N > 0 and D > 0 at the box's points with L - F >= margin (N >= 4 s1^2 s2^2 Q "
                "there; ball bounds of Q and D at L = max(L_lo, F_lo + margin) and L = L_hi)",
    "excluded": "L - F <= margin on the whole box (outside the domain), or G <= 0 at its points "
                "with L - F >= margin (no convex void; G is largest at the lowest L)",
    "boundary": "N > 0 (N >= 4 s1^2 s2^2 Q) and M = tan F cos L m > 0 at the box's points with "
                "L - F >= margin; D > 0 "
                "at its convex points (G > 0) by D = cos^2F (M - sin L |S12|)(M + sin L |S12|)",
}

EDGES = {
    "F -> 0": "not reached: F >= F_lo > 0 on the domain (t1, t3 carry sin^2 F; Q >= "
              "cos^2F sin^2L S12^2 and sin^2F tan^2F cos^2L m^2 are bounded by balls)",
    "L -> F": "outside the domain: points with L - F <= margin are excluded (thin slits); on the "
              "rest L > F, so the term (s1^2 - s2^2)^2 (sin^2 L - sin^2 F) of N is >= 0 and "
              "N >= 4 s1^2 s2^2 Q (exact identity, verified by the checker)",
    "th1 -> 0, pi; th2 -> 0, -pi": "handled by the factor s1^2 s2^2 of N's lower bound "
              "(N ~ s1^2 s2^2 there): its ball is > 0 on every box with th1 in (0, pi), "
              "th2 in (-pi, 0); no cancellation is left to resolve by bisection",
    "th1 - th2 -> pi": "handled by the same identity (t2 -> 0 there; Q >= sin^2F tan^2F "
              "cos^2L m^2 > 0 with m > 0); D = t3 cos^2 L > 0 on the face itself",
    "L -> pi/2": "not reached: L <= L_hi < pi/2 (cos L > 0 in Q, M and D)",
    "G = 0": "not an edge: boxes that may meet the boundary of the convex voids (D = 0 there) "
             "are 'boundary' (N > 0, M > 0; D > 0 at convex points by D = cos^2F (M - sin L "
             "|S12|)(M + sin L |S12|), an exact identity verified by the checker)",
}


@contextmanager
def _precision(bits):
    """Ball precision ``bits`` inside the block; the previous precision is restored."""
    old = flint.ctx.prec
    flint.ctx.prec = bits
    try:
        yield
    finally:
        flint.ctx.prec = old


# ---------------------------------------------------------------- forward differentiation

class _Jet:
    """A ball value with its gradient over (F, th1, th2) (balls, enclosing over the box)."""

    __slots__ = ("v", "d")

    def __init__(self, v, d):
        self.v, self.d = v, d

    def __add__(self, o):
        if isinstance(o, _Jet):
            return _Jet(self.v + o.v, [a + b for a, b in zip(self.d, o.d)])
        return _Jet(self.v + o, self.d)

    __radd__ = __add__

    def __neg__(self):
        return _Jet(-self.v, [-a for a in self.d])

    __sub__ = lambda self, o: self + (-o)      # noqa: E731
    __rsub__ = lambda self, o: (-self) + o     # noqa: E731

    def __mul__(self, o):
        if isinstance(o, _Jet):
            return _Jet(self.v * o.v, [self.v * b + o.v * a for a, b in zip(self.d, o.d)])
        return _Jet(self.v * o, [a * o for a in self.d])

    __rmul__ = __mul__

    def __truediv__(self, o):
        if isinstance(o, _Jet):
            q = self.v / o.v
            return _Jet(q, [(a - q * b) / o.v for a, b in zip(self.d, o.d)])
        return _Jet(self.v / o, [a / o for a in self.d])


def _sq_ball(x):
    """x^2 for a ball as the interval [min |x|^2, max |x|^2] (the ball product x * x is wider:
    it does not know both factors are the same number)."""
    if x.is_exact():
        return x * x
    if x.contains(0):
        return arb(0).union(x.abs_upper() ** 2)
    a, b = (x.lower(), x.upper()) if x > 0 else (-x.upper(), -x.lower())
    return (a * a).union(b * b)


def _sq(x):
    if isinstance(x, _Jet):
        return _Jet(_sq_ball(x.v), [2 * x.v * a for a in x.d])
    return _sq_ball(x)


def _prod_pos(*fs):
    """Product of balls or jets whose values are all >= 0 (squares and products or positive
    combinations of squares); the value is intersected with the
    interval [prod of lower ends, prod of upper ends] (the ball product alone is wider)."""
    out = fs[0]
    for f in fs[1:]:
        out = out * f
    vals = [f.v if isinstance(f, _Jet) else f for f in fs]
    lo, hi = arb(1), arb(1)
    for v in vals:     # each factor is >= 0 by construction (a square, or made of squares)
        lo, hi = lo * max(v.lower(), arb(0)), hi * v.upper()
    if isinstance(out, _Jet):
        return _Jet(out.v.intersection(lo.union(hi)), out.d)
    return out.intersection(lo.union(hi))


def _sqrt(x):
    if isinstance(x, _Jet):
        r = x.v.sqrt()
        return _Jet(r, [a / (2 * r) for a in x.d])
    return x.sqrt()


def _abs_ball(x):
    """|x| for a ball, tight also when the ball contains 0."""
    return x if x > 0 else -x if x < 0 else arb(0).union(x.abs_upper())


def _sin_cos(lo, hi):
    """Enclosures of sin and cos over [lo, hi] (balls lo, hi; |lo|, |hi| < 3 pi): the hull of
    the end values and of the extreme values +-1 at every k pi/2 the interval may contain."""
    if lo.is_exact() and hi.is_exact() and lo == hi:
        return lo.sin_cos()
    s_lo, c_lo = lo.sin_cos()
    s_hi, c_hi = hi.sin_cos()
    s, c = s_lo.union(s_hi), c_lo.union(c_hi)
    half = arb.pi() / 2
    k0 = math.floor(float(lo.mid()) / (math.pi / 2)) - 1
    for k in range(k0, math.ceil(float(hi.mid()) / (math.pi / 2)) + 2):
        x = k * half
        if not (hi < x or lo > x):     # the interval may contain k pi/2
            if k % 2:
                s = s.union(arb(1 if k % 4 in (1, -3) else -1))
            else:
                c = c.union(arb(1 if k % 4 == 0 else -1))
    return s, c


def _quantities(box, jets):
    """t^f_1..t^f_4 (eq:supp-sp-tfi), m = k2 s1 - k1 s2, tan F and S12 = sin(th1 - th2), as
    jets over the box's (F, th1, th2) (``jets=True``) or, for a box of points, as balls.

    k^f_j = sqrt(cos^2 th_j + sin^2 th_j / cos^2 F), as printed."""
    (f0, f1), (a0, a1), (b0, b1) = box
    sF, cF = _sin_cos(arb(f0), arb(f1))
    tF = arb(f0).tan().union(arb(f1).tan())      # tan is increasing on (0, pi/2)
    s1, c1 = _sin_cos(arb(a0), arb(a1))
    s2, c2 = _sin_cos(arb(b0), arb(b1))
    S12, C12 = _sin_cos(arb(a0) - arb(b1), arb(a1) - arb(b0))
    if jets:
        z = arb(0)
        sF, cF, tF = _Jet(sF, [cF, z, z]), _Jet(cF, [-sF, z, z]), _Jet(tF, [1 + tF * tF, z, z])
        s1, c1 = _Jet(s1, [z, c1, z]), _Jet(c1, [z, -s1, z])
        s2, c2 = _Jet(s2, [z, z, c2]), _Jet(c2, [z, z, -s2])
        S12 = _Jet(S12, [z, C12, -C12])
    cF2 = _sq(cF)
    k1 = _sqrt(_sq(c1) + _sq(s1) / cF2)
    k2 = _sqrt(_sq(c2) + _sq(s2) / cF2)
    m = k2 * s1 - k1 * s2
    sF2, m2, a2, b2, S2 = _sq(sF), _sq(m), _sq(s1), _sq(s2), _sq(S12)
    t1 = 4 * sF2 * _sq(tF) * m2 * a2 * b2 - sF2 * _sq(a2 - b2)
    t2 = cF2 * (2 * a2 - S2 + 2 * b2) * S2
    t3 = _prod_pos(sF2, m2)
    t4 = -_prod_pos(cF2, S2)
    # N = 4 s1^2 s2^2 Q + (s1^2 - s2^2)^2 (sin^2 L - sin^2 F), Q = qa cos^2 L + qb sin^2 L
    qa = _prod_pos(sF2, _sq(tF), m2)
    qb = _prod_pos(cF2, S2)
    return {"t1": t1, "t2": t2, "t3": t3, "t4": t4, "m": m, "tF": tF, "S12": S12,
            "qa": qa, "qb": qb, "A": _prod_pos(a2, b2)}


def _ball(lo, hi):
    """The ball enclosing [lo, hi] (floats, exact)."""
    return arb(lo).union(arb(hi)) if lo != hi else arb(lo)


def _centre(lo, hi):
    """A float inside [lo, hi]: the rounded midpoint."""
    return lo + (hi - lo) / 2 if lo <= lo + (hi - lo) / 2 <= hi else lo


def _mean_value(jet, centre, dx):
    """Mean-value enclosure f(c) + sum_i grad_i(X) (X_i - c_i), intersected with ``jet.v``."""
    enc = centre
    for g, d in zip(jet.d, dx):
        enc = enc + g * d
    return enc.intersection(jet.v)


def _lower_L(box, margin):
    """The lower L end that matters: max(L_lo, F_lo + margin) as a ball (points of the box with
    a smaller L have L - F < margin: outside the domain)."""
    if margin is None or Fraction(box["F"][0]) + Fraction(margin) <= Fraction(box["L"][0]):
        return arb(box["L"][0])
    return arb(box["F"][0]) + arb(margin)


def evaluate_box(box, margin=None):
    """Ball enclosures over ``box`` ({name: (lo, hi)} of floats, names :data:`NAMES`).

    With ``margin``, L_lo is raised to F_lo + margin where that is larger (only points with
    L - F < margin are dropped).
    Keys: ``N_lo, N_hi, D_lo, D_hi`` (N, D over (F, th1, th2) at L = L_lo, L_hi; N and D are
    affine in sin^2 L, so their range over the box is spanned by these), ``Q_lo, Q_hi`` and
    ``Nb_lo, Nb_hi`` (Q and 4 s1^2 s2^2 Q, a lower bound of N where L >= F), ``G_lo, G_hi`` (the
    convexity function G, decreasing in L: its largest and smallest values are at L_lo, L_hi),
    ``M`` (tan F cos L m at L_hi, where it is smallest), ``Nc_lo`` ... (centre values) and the
    split scores ``wN_lo`` ... (|df/dx_i| times the half-width, per (F, th1, th2)).
    Computed at :data:`PREC` bits; the precision is restored afterwards."""
    with _precision(PREC):
        ivs = [box["F"], box["th1"], box["th2"]]
        c = [_centre(lo, hi) for lo, hi in ivs]
        dx = [_ball(lo, hi) - ci for (lo, hi), ci in zip(ivs, c)]
        r = [(hi - lo) / 2 for lo, hi in ivs]
        qj = _quantities(ivs, jets=True)
        qc = _quantities([(v, v) for v in c], jets=False)
        out = {}
        for key, Lv in (("lo", _lower_L(box, margin)), ("hi", arb(box["L"][1]))):
            sl, cl = Lv.sin_cos()
            sl2, cl2 = sl * sl, cl * cl
            for name, (a, b) in (("N", ("t1", "t2")), ("D", ("t3", "t4")), ("Q", ("qa", "qb"))):
                jet = qj[a] * cl2 + qj[b] * sl2
                centre = qc[a] * cl2 + qc[b] * sl2
                out[f"{name}_{key}"] = _mean_value(jet, centre, dx)
                out[f"{name}c_{key}"] = float(centre.mid())
                out[f"w{name}_{key}"] = [(abs(float(g.mid())) + float(g.rad())) * ri
                                         for g, ri in zip(jet.d, r)]
            A = qj["A"].v if isinstance(qj["A"], _Jet) else qj["A"]
            out[f"Nb_{key}"] = 4 * _prod_pos(A, out[f"Q_{key}"])
            out[f"G_{key}"] = _convexity(qj, qc, sl, cl, dx)
            if key == "hi":
                out["M"] = qj["tF"].v * cl * qj["m"].v
        return out


def _convexity(qj, qc, sl, cl, dx):
    """Enclosure of G = tan F cos L m - sin L |S12| at one L (mean-value form where S12 keeps
    its sign over the box, plain balls where it changes sign)."""
    S = qj["S12"].v
    plain = qj["tF"].v * cl * qj["m"].v - sl * _abs_ball(S)
    if not (S > 0 or S < 0):
        return plain
    sign = 1 if S > 0 else -1
    jet = qj["tF"] * qj["m"] * cl - qj["S12"] * (sign * sl)
    return _mean_value(jet, qc["tF"] * qc["m"] * cl - qc["S12"] * (sign * sl), dx)


# ---------------------------------------------------------------- the subdivision

def _positive(x):
    """x > 0 certainly, with a relative safety margin (so that a re-evaluation with other
    rounding also finds x > 0)."""
    return x > 0 and x.lower() > 1e-12 * (abs(x.mid()) + x.rad())


def _negative_or_zero(x):
    """x <= 0 certainly, with the relative safety margin of :func:`_positive`."""
    return x <= 0 and -x.upper() >= 1e-12 * (abs(x.mid()) + x.rad())


_lower = lambda x: math.nextafter(float(x.lower()), -math.inf)   # noqa: E731 (a float bound)


def _thin(box, margin):
    """L - F <= margin at every point of the box (exact rational comparison)."""
    return Fraction(box["L"][1]) - Fraction(box["F"][0]) <= Fraction(margin)


def _meets_thin(box, margin):   # some point of the box has L - F <= margin
    return Fraction(box["L"][0]) - Fraction(box["F"][1]) <= Fraction(margin)


def _decide(box, margin, boundary_tol):
    """(verdict, record) for a box, or (None, split coordinate)."""
    if _thin(box, margin):
        return "excluded", {"reason": "thin slit"}
    e = evaluate_box(box, margin)
    n_lo, d_lo = (e["Nb_lo"], e["Nb_hi"]), (e["D_lo"], e["D_hi"])
    n_ok = all(_positive(x) for x in n_lo)
    if n_ok and all(_positive(x) for x in d_lo):
        return "positive", {"N_lower": min(map(_lower, n_lo)), "D_lower": min(map(_lower, d_lo)),
                            "reason": "N > 0, D > 0"}
    if _negative_or_zero(e["G_lo"]):
        return "excluded", {"reason": "not convex"}
    g_range = float(e["G_lo"].upper()) - float(e["G_hi"].lower())
    if n_ok and _positive(e["M"]) and not e["G_hi"] > 0 and g_range <= boundary_tol:
        return "boundary", {"N_lower": min(map(_lower, n_lo)),
                            "reason": "N > 0, M > 0"}
    return None, _split_axis(box, e, n_ok, margin)


def _split_axis(box, e, n_ok, margin):
    """The coordinate to bisect: the one contributing most to the failing enclosure."""
    q = "D" if n_ok else "Q"
    end = "lo" if e[f"{q}_lo"].lower() < e[f"{q}_hi"].lower() else "hi"
    w = e[f"w{q}_{end}"]
    scores = {"F": w[0], "th1": w[1], "th2": w[2], "L": 0.0}
    if n_ok:   # D (convexity) fails: D and G also vary along L
        scores["L"] = abs(e["Dc_lo"] - e["Dc_hi"]) / 2
    wf, wl = box["F"][1] - box["F"][0], box["L"][1] - box["L"][0]
    if _meets_thin(box, margin) and wf > margin / 2:
        # the box crosses L - F = margin and is wide in F: its lowest L, F_lo + margin, is far
        # below the slit line at F_hi; cut it down along F or L
        key = "L" if wl >= SLIT_SPLIT * wf else "F"
        scores[key] = max(scores[key], max(scores.values()) * 1.01 + 1e-300)
    if not all(math.isfinite(v) for v in scores.values()):   # no usable enclosure: widest scaled
        return max(NAMES, key=lambda n: (box[n][1] - box[n][0]) / _DOMAIN_WIDTH[n])
    return max(scores, key=scores.get)


#: a box crossing L - F = margin is cut along L when L is this many times wider than F
SLIT_SPLIT = 4.0
#: widths that scale the coordinates when no enclosure guides the split (widest scaled)
_DOMAIN_WIDTH = {n: FULL_DOMAIN[n][1] - FULL_DOMAIN[n][0] for n in NAMES}


def _bisect(box, axis):
    lo, hi = box[axis]
    m = _centre(lo, hi)
    if not lo < m < hi:
        return None
    left, right = dict(box), dict(box)
    left[axis], right[axis] = (lo, m), (m, hi)
    return left, right


def _volume(box):
    v = Fraction(1)
    for n in NAMES:
        v *= Fraction(box[n][1]) - Fraction(box[n][0])
    return v


_RANGES = {"F": "(0, pi/2)", "L": "(0, pi/2)", "th1": "(0, pi)", "th2": "(-pi, 0)"}


def _margin(margin):
    m = _float(margin, "margin (minimum of L - F)", "[0, pi/2)")
    if not 0 <= m < math.pi / 2:
        raise ValueError(f"margin (minimum of L - F) must lie in [0, pi/2), got {margin!r}")
    return m


def check_domain(box, margin=DEFAULT_MARGIN):
    """The domain as {name: (lo, hi)} of floats; ValueError unless it lies inside the lemma's
    hypotheses: 0 < F, L < pi/2, th1 in (0, pi), th2 in (-pi, 0), lo < hi; margin >= 0."""
    if not isinstance(box, dict) or set(box) != set(NAMES):
        raise ValueError(f"box must give exactly the intervals {', '.join(NAMES)}, got {box!r}")
    _margin(margin)
    out = {}
    for n in NAMES:
        iv = box[n]
        if not isinstance(iv, (tuple, list)) or len(iv) != 2:
            raise ValueError(f"box {n} must be a pair (lo, hi), got {iv!r}")
        lo, hi = (_float(v, f"box {n}", _RANGES[n]) for v in iv)
        if not lo < hi:
            raise ValueError(f"box {n} needs lo < hi, got {lo!r}, {hi!r}")
        out[n] = (lo, hi)
    with _precision(PREC):
        pi = arb.pi()
        ok = {"F": arb(out["F"][0]) > 0 and arb(out["F"][1]) < pi / 2,
              "L": arb(out["L"][0]) > 0 and arb(out["L"][1]) < pi / 2,
              "th1": arb(out["th1"][0]) > 0 and arb(out["th1"][1]) < pi,
              "th2": arb(out["th2"][0]) > -pi and arb(out["th2"][1]) < 0}
    for n in NAMES:
        if not ok[n]:
            raise ValueError(f"box {n} = {list(out[n])} must lie inside {_RANGES[n]}")
    return out


def _float(v, name, allowed):
    """One endpoint as a float (the package's input rule; text through the safe grammar)."""
    f = real_input_float(v, name, allowed)
    if f.ndim != 0:
        raise ValueError(f"{name} must be one number in {allowed}, got {v!r}")
    return float(f)


def check_options(max_depth, max_boxes, progress, boundary_tol, margin):
    """The subdivision options, checked (ValueError naming the argument); returns the margin as
    a float."""
    if isinstance(max_depth, bool) or not isinstance(max_depth, int) or not 0 <= max_depth <= 200:
        raise ValueError(f"max_depth must be an integer in [0, 200], got {max_depth!r}")
    if isinstance(max_boxes, bool) or not isinstance(max_boxes, int) or max_boxes < 1:
        raise ValueError(f"max_boxes must be an integer >= 1, got {max_boxes!r}")
    if progress is not None and not callable(progress):
        raise ValueError("progress must be a callable or None")
    if isinstance(boundary_tol, bool) or not isinstance(boundary_tol, (int, float)) or \
            not boundary_tol > 0:
        raise ValueError(f"boundary_tol must be a number > 0, got {boundary_tol!r}")
    return _margin(margin)


def step(b, depth, margin, boundary_tol, max_depth):
    """One step of the subdivision: (record, None) for a box with a verdict (or "unresolved"
    at ``max_depth``), else (None, its two halves)."""
    verdict, info = _decide(b, margin, boundary_tol)
    halves = None
    if verdict is None and depth < max_depth:
        halves = _bisect(b, info)
    if halves is not None:
        return None, halves
    rec = {n: [b[n][0], b[n][1]] for n in NAMES}
    if verdict is None:
        rec.update(verdict="unresolved", reason=f"undecided after {depth} bisections")
    else:
        rec.update(verdict=verdict, **info)
    return rec, None


def subdivide(dom, margin, boundary_tol, max_depth, max_boxes, progress=None, depth=0):
    """(box records, stats) of the adaptive bisection of ``dom`` (checked floats, see
    :func:`check_domain`; options as for :func:`certify_convexity`, already checked), which
    is ``depth`` bisections below the certified domain.  The records are JSON-ready:
    ``{F: [lo, hi], ..., verdict, reason, ...}``."""
    t0 = time.perf_counter()
    total = _volume(dom)
    done = Fraction(0)
    stack = [(dom, depth)]
    boxes, stats = [], {"evaluated": 0, "max_depth": 0}
    last = t0
    while stack:
        b, depth = stack.pop()
        stats["evaluated"] += 1
        stats["max_depth"] = max(stats["max_depth"], depth)
        rec, halves = step(b, depth, margin, boundary_tol, max_depth)
        if halves is not None:
            if len(boxes) + len(stack) + 2 > max_boxes:
                raise ValueError(f"more than max_boxes = {max_boxes} boxes needed; "
                                 "certify a smaller box or raise max_boxes")
            stack.extend((h, depth + 1) for h in reversed(halves))
            continue
        boxes.append(rec)
        done += _volume(b)
        now = time.perf_counter()
        if progress is not None and now - last > 0.25:
            last = now
            progress(float(done / total))
    if progress is not None:
        progress(1.0)
    return boxes, stats


def summarise(dom, margin, boxes, stats, seconds):
    """The certificate document of the box records ``boxes`` covering ``dom`` (stats: the
    evaluation counts; ``seconds``: the time it took)."""
    total = _volume(dom)
    vols = {}
    for rec in boxes:
        key = rec["verdict"] + (" (thin slit)" if rec["reason"].startswith("thin") else "")
        vols[key] = vols.get(key, Fraction(0)) + _volume(rec)
    stats = dict(stats)
    stats.update(boxes=len(boxes), seconds=round(seconds, 3),
                 counts={k: sum(1 for r in boxes if r["verdict"] == k)
                         for k in ("positive", "excluded", "boundary", "unresolved")},
                 volume_fraction={k: float(v / total) for k, v in sorted(vols.items())},
                 precision_bits=PREC)
    return {"certificate": "sqk convexity: N > 0 and D > 0 of eq:supp-sp-ddgp on convex voids",
            "formula": "N = t1 cos^2 L + t2 sin^2 L, D = t3 cos^2 L + t4 sin^2 L, t^f_i of "
                       "eq:supp-sp-tfi; convex iff G = tan F cos L (k2 s1 - k1 s2) - sin L "
                       "|sin(th1 - th2)| > 0; N = 4 s1^2 s2^2 Q + (s1^2 - s2^2)^2 (sin^2 L - "
                       "sin^2 F), Q = sin^2F tan^2F cos^2L m^2 + cos^2F sin^2L S12^2",
            "domain": {n: [dom[n][0], dom[n][1]] for n in NAMES},
            "margin": float(margin),
            "verdicts": VERDICTS, "boxes": boxes, "edges": EDGES, "stats": stats}


def certify_convexity(box=None, max_depth=60, progress=None, margin=DEFAULT_MARGIN,
                      max_boxes=2_000_000, boundary_tol=BOUNDARY_TOL):
    """Certificate that N > 0 and D > 0 of eq:supp-sp-ddgp on the convex voids of ``box``.

    ``box``: {"F": (lo, hi), "L": ..., "th1": ..., "th2": ...} (floats, or strings of the safe
    grammar), default :data:`DEFAULT_DOMAIN`; points with L - F <= ``margin`` are outside the
    certified domain.  Boxes are bisected (at most ``max_depth`` times along a path, at most
    ``max_boxes`` boxes) until each is "positive", "excluded" or "boundary" (module docstring);
    a box that is still undecided at ``max_depth`` is kept with verdict "unresolved" (the
    checker rejects it).  ``progress(fraction)`` is called now and then with the decided
    fraction of the volume.  Returns the certificate dict (JSON-ready; floats written with
    ``repr`` round-trip exactly)."""
    margin = check_options(max_depth, max_boxes, progress, boundary_tol, margin)
    dom = check_domain(DEFAULT_DOMAIN if box is None else box, margin)
    t0 = time.perf_counter()
    boxes, stats = subdivide(dom, margin, boundary_tol, max_depth, max_boxes, progress)
    return summarise(dom, margin, boxes, stats, time.perf_counter() - t0)
