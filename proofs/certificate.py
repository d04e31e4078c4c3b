"""Independent checker of a ball-arithmetic convexity certificate (SM Sec. III).

Run: ``python -m proofs.certificate check FILE``; exit status 0 only when the certificate is
verified, 1 when a box fails (the box is named on stderr, one line), 2 for an unreadable or
malformed file.  :func:`check` does the same on a loaded document.

What a certificate claims.  In scaled variables F = f sqrt(K), L = l sqrt(K) and ellipse angles
th1, th2 (eq:fandx), the bracket of eq:supp-sp-ddg is
(sin^2 F - sin^2 L)/(sin th1 sin th2) * N / D (eq:supp-sp-ddgp) with N = t1 cos^2 L + t2 sin^2 L,
D = t3 cos^2 L + t4 sin^2 L and t1..t4 of eq:supp-sp-tfi (transcribed below, nothing imported
from the package).  The void is convex iff G = M - sin L |S12| > 0, M = tan F cos L m,
m = k2 sin th1 - k1 sin th2, S12 = sin(th1 - th2).  The certificate covers its domain (a box
minus the points with L - F <= margin) by boxes with verdicts

* ``positive``: N > 0 and D > 0 on the box's points with L - F >= margin;
* ``excluded``: L - F <= margin on the whole box, or G <= 0 on the box's points with
  L - F >= margin (no convex void);
* ``boundary``: N > 0 and M > 0 there; then D > 0 at every convex point of it,
  because D = cos^2 F (M - sin L |S12|)(M + sin L |S12|) exactly (verified here as a
  polynomial identity, with sin F = tan F cos F).

so N > 0 and D > 0 at every convex void of the domain.

N is bounded below through its exact decomposition (verified here as a polynomial identity in
the sines and cosines of F, L, th1, th2, reduced modulo their four Pythagorean relations, with
tan F and m free)

    N = 4 s1^2 s2^2 Q + (s1^2 - s2^2)^2 (sin^2 L - sin^2 F),
    Q = sin^2F tan^2F cos^2L m^2 + cos^2F sin^2L S12^2,

so at every point with L >= F (both in (0, pi/2), hence sin^2 L >= sin^2 F) N >= 4 s1^2 s2^2 Q:
"N > 0" of a box is the ball bound 4 s1^2 s2^2 Q > 0 at both L ends (Q is affine in sin^2 L).
This takes the vanishing factor s1^2 s2^2 (th1 -> 0, pi; th2 -> 0, -pi) and the cancellation
at th1 - th2 -> pi (t2 -> 0) out of the enclosure.

How the checker re-establishes a verdict (python-flint ``arb`` balls, 64 bits, precision
restored afterwards).  On the domain, 0 < L < pi/2 (checked), so u = sin^2 L increases with L;
N and D are affine in u, hence their extremes over a box are at L = L_lo or L = L_hi.  M and
G decrease in L (tan F > 0, m > 0 since sin th1 > 0 > sin th2, cos L decreases, sin L
increases); Q too is affine in u.  A box's points with L - F >= margin have L >= F_lo + margin, so the lower L end
used is max(L_lo, F_lo + margin); a box with L - F <= margin everywhere holds no point of the
domain (its verdict holds vacuously).  At a fixed L, a function f of (F, th1, th2) is enclosed
over the box by the mean-value form f(c) + sum_i df/dx_i(X) (X_i - c_i), intersected with the plain ball value;
the derivatives are computed by forward differentiation in ball arithmetic, sin and cos over
an interval by their end values and the extremes +-1 inside; squares and products of
non-negative factors as intervals [product of lower ends, product of upper ends].

Cover.  The boxes must tile the domain box exactly: all endpoints are binary floats, compared
exactly; the tiling is checked by recursive guillotine cuts (a cut at x_d = c is valid when
every box lies on one side; a leaf is one box equal to its cell), and the total volume is
compared with the domain's volume in exact rational arithmetic (:class:`fractions.Fraction`).
"""
from __future__ import annotations

import json
import math
import sys
from fractions import Fraction

import flint
from flint import arb

__all__ = ["check", "check_file", "main", "CertificateError", "NAMES", "VERDICTS"]

NAMES = ("F", "L", "th1", "th2")
VERDICTS = ("positive", "excluded", "boundary")
_PREC = 64


class CertificateError(ValueError):
    """A malformed certificate (missing fields, non-numbers, empty intervals)."""


class _Prec:
    """``with _Prec(bits):`` sets the ball precision and restores the previous one."""

    def __init__(self, bits):
        self.bits = bits

    def __enter__(self):
        self.old = flint.ctx.prec
        flint.ctx.prec = self.bits

    def __exit__(self, *exc):
        flint.ctx.prec = self.old


# ---------------------------------------------------------------- structure

def _num(x, where):
    if isinstance(x, bool) or not isinstance(x, (int, float)):
        raise CertificateError(f"{where}: expected a number, got {x!r}")
    if isinstance(x, float) and not math.isfinite(x):
        raise CertificateError(f"{where}: expected a finite number, got {x!r}")
    if isinstance(x, int) and not (abs(x) < 2 ** 1000 and float(x) == x):
        raise CertificateError(f"{where}: {x!r} is not a binary float")
    return float(x)


def _box(rec, where):
    if not isinstance(rec, dict):
        raise CertificateError(f"{where}: expected an object, got {type(rec).__name__}")
    out = {}
    for n in NAMES:
        iv = rec.get(n)
        if not isinstance(iv, list) or len(iv) != 2:
            raise CertificateError(f"{where}: {n} must be [lo, hi], got {iv!r}")
        lo, hi = _num(iv[0], f"{where} {n}"), _num(iv[1], f"{where} {n}")
        if not lo < hi:
            raise CertificateError(f"{where}: {n} = [{lo!r}, {hi!r}] is empty")
        out[n] = (lo, hi)
    return out


def _parse(doc):
    """(domain, margin, boxes, verdicts) of a certificate document, or CertificateError."""
    if not isinstance(doc, dict):
        raise CertificateError("the certificate must be a JSON object")
    for key in ("domain", "boxes", "margin"):
        if key not in doc:
            raise CertificateError(f"missing field {key!r}")
    dom = _box(doc["domain"], "domain")
    margin = _num(doc["margin"], "margin")
    if margin < 0:
        raise CertificateError(f"margin must be >= 0, got {margin!r}")
    if not isinstance(doc["boxes"], list) or not doc["boxes"]:
        raise CertificateError("boxes must be a non-empty list")
    boxes, verdicts = [], []
    for i, rec in enumerate(doc["boxes"]):
        boxes.append(_box(rec, f"box {i}"))
        verdicts.append(rec.get("verdict"))
    return dom, margin, boxes, verdicts


def _show(i, b, verdict=None):
    text = ", ".join(f"{n}=[{b[n][0]!r}, {b[n][1]!r}]" for n in NAMES)
    return f"box {i} ({text}" + (f", verdict {verdict!r})" if verdict is not None else ")")


def _domain_ok(dom):
    """The lemma's hypotheses hold on the domain box (pi from arb)."""
    with _Prec(_PREC):
        pi = arb.pi()
        tests = {"F": (arb(dom["F"][0]) > 0, arb(dom["F"][1]) < pi / 2),
                 "L": (arb(dom["L"][0]) > 0, arb(dom["L"][1]) < pi / 2),
                 "th1": (arb(dom["th1"][0]) > 0, arb(dom["th1"][1]) < pi),
                 "th2": (arb(dom["th2"][0]) > -pi, arb(dom["th2"][1]) < 0)}
    ranges = {"F": "(0, pi/2)", "L": "(0, pi/2)", "th1": "(0, pi)", "th2": "(-pi, 0)"}
    for n in NAMES:
        if not all(tests[n]):
            return f"domain {n} = {list(dom[n])} is not inside {ranges[n]}"
    return None


# ---------------------------------------------------------------- exact cover

def _mid(lo, hi):
    m = lo + (hi - lo) / 2
    return m if lo < m < hi else None


def _cut(cell, boxes, idx):
    """(d, c, left, right) of a guillotine cut of ``cell`` that no box of ``idx`` crosses."""
    for d, n in sorted(enumerate(NAMES), key=lambda t: -(cell[t[1]][1] - cell[t[1]][0])):
        c = _mid(*cell[n])          # the bisection point first (a linear test) ...
        if c is not None:
            left = [i for i in idx if boxes[i][n][1] <= c]
            if len(left) < len(idx) and all(boxes[i][n][0] >= c for i in idx
                                            if boxes[i][n][1] > c):
                return n, c, left, [i for i in idx if boxes[i][n][1] > c]
    for n in NAMES:                 # ... then any cut along a box face
        order = sorted(idx, key=lambda i: boxes[i][n][0])
        reach, best = -math.inf, None
        for k in range(1, len(order)):
            reach = max(reach, boxes[order[k - 1]][n][1])
            if reach <= boxes[order[k]][n][0]:
                if best is None or abs(2 * k - len(order)) < abs(2 * best - len(order)):
                    best = k
        if best is not None:
            return n, boxes[order[best]][n][0], order[:best], order[best:]
    return None


def _cover(dom, boxes):
    """None if the boxes tile ``dom`` exactly, else a one-line reason naming a box or cell."""
    for i, b in enumerate(boxes):
        if any(b[n][0] < dom[n][0] or b[n][1] > dom[n][1] for n in NAMES):
            return f"{_show(i, b)} is not inside the domain"
    stack = [(dom, list(range(len(boxes))))]
    while stack:
        cell, idx = stack.pop()
        if not idx:
            return f"gap: no box covers the cell {_show('-', cell)[6:]}"
        if len(idx) == 1:
            b = boxes[idx[0]]
            if b != cell:
                return f"gap: {_show(idx[0], b)} does not fill its cell {_show('-', cell)[6:]}"
            continue
        cut = _cut(cell, boxes, idx)
        if cut is None:
            return (f"overlap: {_show(idx[0], boxes[idx[0]])} and {len(idx) - 1} other boxes "
                    f"cannot be separated inside the cell {_show('-', cell)[6:]}")
        n, c, left, right = cut
        lc, rc = dict(cell), dict(cell)
        lc[n], rc[n] = (cell[n][0], c), (c, cell[n][1])
        stack.append((rc, right))
        stack.append((lc, left))
    vol = sum((_volume(b) for b in boxes), Fraction(0))
    if vol != _volume(dom):
        return f"the boxes' total volume {float(vol)!r} differs from the domain's"
    return None


def _volume(b):
    v = Fraction(1)
    for n in NAMES:
        v *= Fraction(b[n][1]) - Fraction(b[n][0])
    return v


# ---------------------------------------------------------------- ball evaluation

class _D:
    """Ball value and gradient in (F, th1, th2)."""

    __slots__ = ("x", "g")

    def __init__(self, x, g):
        self.x, self.g = x, g

    def _lift(self, o):
        return o if isinstance(o, _D) else _D(o, (0, 0, 0))

    def __add__(self, o):
        o = self._lift(o)
        return _D(self.x + o.x, tuple(a + b for a, b in zip(self.g, o.g)))

    __radd__ = __add__

    def __sub__(self, o):
        o = self._lift(o)
        return _D(self.x - o.x, tuple(a - b for a, b in zip(self.g, o.g)))

    def __rsub__(self, o):
        return self._lift(o) - self

    def __neg__(self):
        return _D(-self.x, tuple(-a for a in self.g))

    def __mul__(self, o):
        o = self._lift(o)
        return _D(self.x * o.x, tuple(self.x * b + o.x * a for a, b in zip(self.g, o.g)))

    __rmul__ = __mul__

    def __truediv__(self, o):
        o = self._lift(o)
        q = self.x / o.x
        return _D(q, tuple((a - q * b) / o.x for a, b in zip(self.g, o.g)))


def _square(v):
    """v^2 as the interval [min v^2, max v^2] (for a ball containing 0: [0, max v^2])."""
    if isinstance(v, _D):
        return _D(_square(v.x), tuple(2 * v.x * a for a in v.g))
    if v.is_exact():
        return v * v
    if v.contains(0):
        return arb(0).union(v.abs_upper() ** 2)
    lo, hi = (v.lower(), v.upper()) if v > 0 else (-v.upper(), -v.lower())
    return (lo * lo).union(hi * hi)      # [min v^2, max v^2]: tighter than the ball v * v


def _pos_mul(*fs):
    """The product of balls (or _D values) that are all >= 0 (squares, and products or positive
    combinations of squares: the only use), its value enclosed as the
    interval [prod of lower ends, prod of upper ends] (tighter than the ball product)."""
    out = fs[0]
    for f in fs[1:]:
        out = out * f
    vals = [f.x if isinstance(f, _D) else f for f in fs]
    lo, hi = arb(1), arb(1)
    for v in vals:     # each factor is >= 0 by construction (a square, or made of squares)
        lo, hi = lo * max(v.lower(), arb(0)), hi * v.upper()
    tight = lo.union(hi)
    if isinstance(out, _D):
        return _D(out.x.intersection(tight), out.g)
    return out.intersection(tight)


def _root(v):
    if isinstance(v, _D):
        r = v.x.sqrt()
        return _D(r, tuple(a / (2 * r) for a in v.g))
    return v.sqrt()


def _sc(lo, hi):
    """(sin, cos) over [lo, hi] (balls): end values and the extremes at k pi/2 inside."""
    s_a, c_a = lo.sin_cos()
    if lo is hi:
        return s_a, c_a
    s_b, c_b = hi.sin_cos()
    s, c = s_a.union(s_b), c_a.union(c_b)
    q = arb.pi() / 2
    for k in range(math.floor(float(lo.mid()) / (math.pi / 2)) - 1,
                   math.ceil(float(hi.mid()) / (math.pi / 2)) + 2):
        if not (hi < k * q or lo > k * q):
            if k % 2:
                s = s.union(arb(1 if k % 4 == 1 else -1))
            else:
                c = c.union(arb(1 if k % 4 == 0 else -1))
    return s, c


def _eq_tfi(F, A, B, grad):
    """eq:supp-sp-tfi over F x A x B (pairs of floats; grad=False: points).

    Returns t1, t2, t3, t4, m = k2 sin th1 - k1 sin th2, tan F, S12 = sin(th1 - th2), with
    k^f_j = sqrt(cos^2 th_j + sin^2 th_j / cos^2 F)."""
    ball = (lambda lo, hi: (arb(lo), arb(hi))) if grad else (lambda lo, hi: (arb(lo),) * 2)
    (f0, f1), (a0, a1), (b0, b1) = ball(*F), ball(*A), ball(*B)
    sf, cf = _sc(f0, f1)
    tf = f0.tan().union(f1.tan())
    s1, c1 = _sc(a0, a1)
    s2, c2 = _sc(b0, b1)
    S, C = _sc(a0 - b1, a1 - b0) if grad else (a0 - b0).sin_cos()
    if grad:
        sf, cf, tf = _D(sf, (cf, 0, 0)), _D(cf, (-sf, 0, 0)), _D(tf, (1 + tf * tf, 0, 0))
        s1, c1 = _D(s1, (0, c1, 0)), _D(c1, (0, -s1, 0))
        s2, c2 = _D(s2, (0, 0, c2)), _D(c2, (0, 0, -s2))
        S = _D(S, (0, C, -C))
    k1 = _root(_square(c1) + _square(s1) / _square(cf))
    k2 = _root(_square(c2) + _square(s2) / _square(cf))
    m = k2 * s1 - k1 * s2
    t1 = (4 * _square(sf) * _square(tf) * _square(m) * _square(s1) * _square(s2)
          - _square(sf) * _square(_square(s1) - _square(s2)))
    t2 = _square(cf) * (2 * _square(s1) - _square(S) + 2 * _square(s2)) * _square(S)
    t3 = _pos_mul(_square(sf), _square(m))
    t4 = -_pos_mul(_square(cf), _square(S))
    # N = 4 s1^2 s2^2 Q + (s1^2 - s2^2)^2 (sin^2 L - sin^2 F), Q = qa cos^2 L + qb sin^2 L
    qa = _pos_mul(_square(sf), _square(tf), _square(m))
    qb = _pos_mul(_square(cf), _square(S))
    s12 = _pos_mul(_square(s1), _square(s2))
    return t1, t2, t3, t4, m, tf, S, qa, qb, (s12.x if isinstance(s12, _D) else s12)


class _Box:
    """Enclosures over one box at a chosen L (see the module docstring)."""

    def __init__(self, b):
        self.b = b
        parts = [b["F"], b["th1"], b["th2"]]
        self.c = [lo + (hi - lo) / 2 if lo <= lo + (hi - lo) / 2 <= hi else lo for lo, hi in parts]
        self.dx = [arb(lo).union(arb(hi)) - arb(ci) for (lo, hi), ci in zip(parts, self.c)]
        self.X = _eq_tfi(*parts, grad=True)
        self.P = _eq_tfi(*[(ci, ci) for ci in self.c], grad=False)

    def _enclose(self, fn, L):
        """fn(quantities, sin L, cos L) over (F, th1, th2), mean-value form."""
        s, c = arb(L).sin_cos()
        whole, centre = fn(self.X, s, c), fn(self.P, s, c)
        if not isinstance(whole, _D):
            return whole
        out = centre
        for g, d in zip(whole.g, self.dx):
            out = out + g * d
        return out.intersection(whole.x)

    def N(self, L):
        return self._enclose(lambda q, s, c: q[0] * (c * c) + q[1] * (s * s), L)

    def D(self, L):
        return self._enclose(lambda q, s, c: q[2] * (c * c) + q[3] * (s * s), L)

    def N_lower(self, L):
        """4 s1^2 s2^2 Q at L: a lower bound of N at the box's points with this L >= F."""
        q = self._enclose(lambda q, s, c: q[7] * (c * c) + q[8] * (s * s), L)
        return 4 * _pos_mul(self.X[9], q)

    def M(self, L):
        return self.X[5].x * arb(L).cos() * self.X[4].x

    def G(self, L):
        S = self.X[6].x
        if S > 0 or S < 0:
            sg = 1 if S > 0 else -1
            return self._enclose(lambda q, s, c: q[5] * c * q[4] - q[6] * (sg * s), L)
        absS = arb(0).union(S.abs_upper())
        return self.X[5].x * arb(L).cos() * self.X[4].x - arb(L).sin() * absS


def _factorisation_ok():
    """D = cos^2F (M - sin L S)(M + sin L S) with M = tan F cos L m, as polynomials in
    (tan F, cos F, cos L, sin L, m, S) after sin F = tan F cos F (|S12|^2 = S12^2)."""
    ctx = flint.fmpz_mpoly_ctx.get(("t", "cf", "cl", "sl", "m", "S"), "lex")
    t, cf, cl, sl, m, S = ctx.gens()
    sf = t * cf
    D = (sf ** 2 * m ** 2) * cl ** 2 + (-(cf ** 2) * S ** 2) * sl ** 2   # t3 cl^2 + t4 sl^2
    M = t * cl * m
    return D - cf ** 2 * (M - sl * S) * (M + sl * S) == 0


def _reduce(p, pairs):
    """The normal form of the polynomial ``p`` modulo c^2 + s^2 - 1 for each (c, s) of
    ``pairs`` (generator indices): every c^(2j + e) becomes c^e (1 - s^2)^j.  The leading
    terms c^2 are pairwise coprime, so this is a Groebner basis and the normal form is 0
    exactly when p vanishes wherever c^2 + s^2 = 1 for all pairs."""
    ctx = p.context()
    gens = ctx.gens()
    out = ctx.from_dict({})
    for exps, coef in p.to_dict().items():
        exps = list(exps)
        term = ctx.from_dict({}) + int(coef)
        for ci, si in pairs:
            j, exps[ci] = divmod(exps[ci], 2)
            term = term * (1 - gens[si] ** 2) ** j
        for k, e in enumerate(exps):
            term = term * gens[k] ** e
        out = out + term
    return out


def _sos_ok():
    """N = t1 cos^2 L + t2 sin^2 L (eq:supp-sp-tfi as printed) equals
    4 s1^2 s2^2 (sin^2F tan^2F cos^2L m^2 + cos^2F sin^2L S12^2) + (s1^2 - s2^2)^2 (sin^2 L -
    sin^2 F), with S12 = s1 c2 - c1 s2, as polynomials in the sines and cosines of F, L, th1,
    th2 (tan F and m free) modulo the four Pythagorean relations."""
    names = ("c1", "s1", "c2", "s2", "cf", "sf", "cl", "sl", "t", "m")
    ctx = flint.fmpz_mpoly_ctx.get(names, "lex")
    c1, s1, c2, s2, cf, sf, cl, sl, t, m = ctx.gens()
    S = s1 * c2 - c1 * s2
    t1 = 4 * sf ** 2 * t ** 2 * m ** 2 * s1 ** 2 * s2 ** 2 - sf ** 2 * (s1 ** 2 - s2 ** 2) ** 2
    t2 = cf ** 2 * (2 * s1 ** 2 - S ** 2 + 2 * s2 ** 2) * S ** 2
    lhs = t1 * cl ** 2 + t2 * sl ** 2
    rhs = (4 * s1 ** 2 * s2 ** 2 * (sf ** 2 * t ** 2 * cl ** 2 * m ** 2 + cf ** 2 * sl ** 2 * S ** 2)
           + (s1 ** 2 - s2 ** 2) ** 2 * (sl ** 2 - sf ** 2))
    return _reduce(lhs - rhs, ((0, 1), (2, 3), (4, 5), (6, 7))) == 0


def _verdict(i, b, verdict, margin):
    """None if the box's verdict holds, else the reason (one line)."""
    L0, L1 = b["L"]
    if verdict not in VERDICTS:
        return f"{_show(i, b, verdict)}: unknown verdict (expected one of {', '.join(VERDICTS)})"
    if Fraction(L1) - Fraction(b["F"][0]) <= Fraction(margin):
        return None      # L - F <= margin on the whole box: no point of the domain
    if Fraction(b["F"][0]) + Fraction(margin) > Fraction(L0):
        # points with L < F_lo + margin have L - F < margin: outside the domain, so the box
        # is checked on L in [F_lo + margin, L_hi] (the ball arb(F_lo) + arb(margin))
        L0 = arb(b["F"][0]) + arb(margin)
    if verdict == "excluded":
        g = _Box(b).G(L0)
        if g <= 0:
            return None
        return f"{_show(i, b, verdict)}: neither L - F <= {margin!r} nor G <= 0 (G <= {float(g.upper()):.3g})"
    box = _Box(b)
    for L in (L0, L1):     # N >= 4 s1^2 s2^2 Q at points with L >= F (_sos_ok), Q affine in u
        n = box.N_lower(L)
        if not n > 0:
            return f"{_show(i, b, verdict)}: N >= {float(n.lower()):.3g} at L = {L!r} is not > 0"
    if verdict == "positive":
        for L in (L0, L1):
            d = box.D(L)
            if not d > 0:
                return f"{_show(i, b, verdict)}: D >= {float(d.lower()):.3g} at L = {L!r} is not > 0"
        return None
    m = box.M(L1)
    if not m > 0:
        return f"{_show(i, b, verdict)}: M >= {float(m.lower()):.3g} is not > 0"
    return None


def check(doc):
    """(ok, message): ``ok`` when the certificate ``doc`` (a loaded JSON object) covers its
    domain exactly and every verdict holds; ``message`` names the first offending box."""
    try:
        dom, margin, boxes, verdicts = _parse(doc)
    except CertificateError as exc:
        return False, f"malformed certificate: {exc}"
    bad = _domain_ok(dom)
    if bad:
        return False, bad
    with _Prec(_PREC):
        if not _factorisation_ok():
            return False, "the factorisation of D does not hold"
        if not _sos_ok():
            return False, "the decomposition of N does not hold"
        bad = _cover(dom, boxes)
        if bad:
            return False, bad
        counts = {v: 0 for v in VERDICTS}
        for i, (b, v) in enumerate(zip(boxes, verdicts)):
            reason = _verdict(i, b, v, margin)
            if reason:
                return False, reason
            counts[v] += 1
    dtext = ", ".join(f"{n}=[{dom[n][0]!r}, {dom[n][1]!r}]" for n in NAMES)
    return True, (f"verified: {len(boxes)} boxes tile {dtext} exactly ({counts}); N > 0 and "
                  f"D > 0 at every convex void with L - F > {margin!r} there (identities for "
                  f"N and D checked exactly)")


def check_file(path):
    """(ok, message) for a certificate file; unreadable or non-JSON files raise
    :class:`CertificateError`."""
    try:
        with open(path) as fh:
            doc = json.load(fh)
    except (OSError, UnicodeDecodeError, json.JSONDecodeError, RecursionError) as exc:
        raise CertificateError(f"cannot read {path!r}: {exc}") from None
    return check(doc)


def main(argv=None):
    """``python -m proofs.certificate check FILE``; returns the exit status."""
    argv = list(sys.argv[1:] if argv is None else argv)
    if len(argv) != 2 or argv[0] != "check":
        print("usage: python -m proofs.certificate check FILE", file=sys.stderr)
        return 2
    try:
        ok, msg = check_file(argv[1])
    except CertificateError as exc:
        print(f"proofs.certificate: error: {exc}", file=sys.stderr)
        return 2
    if not ok:
        code = 2 if msg.startswith("malformed") else 1
        print(f"proofs.certificate: FAILED: {' '.join(msg.split())}", file=sys.stderr)
        return code
    print(msg)
    return 0


if __name__ == "__main__":
    sys.exit(main())
