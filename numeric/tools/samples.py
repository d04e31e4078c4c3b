"""Generators of valid slits, loops and evaluation points that reach the corners.

Used by ``sqk check`` (plain seeded generators); the test suite's hypothesis strategies
(``tests/strategies.py``) draw through the same builders (:func:`build_slit`,
:func:`build_point`, :func:`build_loop`, :func:`build_loop_point`) with a hypothesis source of
randomness.  This module does not import hypothesis.

A *slit* (SM Fig. S2) is ``SlitParams(a, b, c, d, K)`` with ``a + b = c + d`` holding
*exactly* for the binary floats (every length is an integer multiple of one power of two, so
the sum is exact and any precision sees the same quadrilateral), each length in
``(0, pi/sqrt(K))`` and, because a convex spherical quadrilateral has perimeter
``a + b + c + d < 2 pi/sqrt(K)``, ``(a + b) sqrt(K) < pi`` (equivalently
``0 < f sqrt(K) < l sqrt(K) < pi/2`` of SM Sec. III).  ``K = 0`` is the planar case.

The feasible ``x = cos(alpha)`` of one slit is ``[x_lo, 1]``: ``x = 1`` is the compact
(undeployed) state ``alpha = 0, beta = pi``; ``x_lo = max(-1, x_gamma)`` where ``alpha`` or
``gamma`` reaches ``pi`` (``x_gamma`` is where the diagonal ``X1X2`` equals ``b + c``,
eq:supp-sp-cos-1 with ``cos(gamma) = -1``).  A loop of four slits acts on
``x = cos(beta_1)`` in ``[-1, c_r]`` (main text after eq:sp-comp); :func:`loop_cr` finds
``c_r`` by bisection on feasibility of the chain ``x -> g4 -> g3 -> g2 -> g1``
(``g_i(y) = gbar_i(-y)``, eq:supp-sp-gi).

Corners deliberately produced (the ``tag`` says which):

* curvature: ``K = 0`` exactly, ``K`` from ``1e-30`` to ``1e-4`` with O(1) lengths
  (scaled lengths ``a sqrt(K)`` down to 1e-15), moderate ``K``, and ``K`` within a relative
  ``1e-12`` of its upper bound ``(pi/(a+b))^2``;
* shape: generic, very short / very long sides (ratio down to 1e-14), a single length near
  ``pi/sqrt(K)`` (``near_pi``), Moebius slits (``a = c, b = d``), kites (``a = d, b = c``:
  the diagonal vanishes at the compact state), rhombi and near-rhombi (``a ~ b ~ c ~ d``,
  where the foci coincide, ``f -> 0``, as ``alpha, gamma -> pi`` together);
* state: interior, exactly compact (``x = 1``), nearly compact (thin void, ``f -> l``),
  near the lower end ``x_lo`` (``alpha`` or ``gamma`` near ``pi``), optionally exactly at it.

Two front ends share one construction: the plain-Python seeded generators here
(``random_slits(n, seed)``, ``random_slit_points``, ``random_loops``, ``random_loop_points``)
used by ``sqk check``, and the hypothesis strategies of the test suite (``slits()``,
``slit_points()``, ``mobius_slits()``, ``loops()``, ``loop_points()``).

>>> cases = random_slit_points(5, seed=1)
>>> all(c.slit.a + c.slit.b == c.slit.c + c.slit.d for c in cases)
True
"""
from __future__ import annotations

import functools
import math
import random
from fractions import Fraction
from typing import NamedTuple

import mpmath

from numeric.input.precision import result, to_ctx, working

__all__ = [
    "SlitParams", "SlitPoint", "LoopCase", "LoopPoint",
    "x_range", "loop_cr", "gbar_mp", "feasible_loop",
    "random_slits", "random_slit_points", "random_mobius", "random_loops", "random_loop_points",
    "random_compatible_loops", "has_second_state", "loop_value_mp",
    "SeededSource", "build_slit", "build_point", "build_loop", "build_loop_point",
    "K_KINDS", "SHAPE_KINDS", "LOOP_SHAPES", "X_KINDS",
]

#: Digits used for the domain bounds (x_lo, c_r) that decide which x are feasible.
_DPS = 40


class SlitParams(NamedTuple):
    """Side lengths and curvature of one slit; ``Slit(*p)`` builds it."""
    a: float
    b: float
    c: float
    d: float
    K: float
    tag: str = ""

    @property
    def sides(self):
        return (self.a, self.b, self.c, self.d)

    @property
    def args(self):
        """``(a, b, c, d, K)`` without the tag."""
        return (self.a, self.b, self.c, self.d, self.K)


class SlitPoint(NamedTuple):
    """A slit and a feasible ``x = cos(alpha)``."""
    slit: SlitParams
    x: float
    tag: str = ""


class LoopCase(NamedTuple):
    """Four slits of one curvature (the 3x3 loop, eq:sp-comp)."""
    slits: tuple
    K: float
    tag: str = ""


class LoopPoint(NamedTuple):
    """A loop and a feasible ``x = cos(beta_1)`` in ``[-1, c_r]``."""
    loop: LoopCase
    x: float
    tag: str = ""


# ----------------------------------------------------------------------------------------
# Independent mpmath helpers (cosine rules only; used to place x inside the domain)
# ----------------------------------------------------------------------------------------

def _extra(ctx, K, sides):
    """Digits lost in 1 - cos(a sqrt K) when the scaled lengths are tiny."""
    if K == 0:
        return 0
    s = min(sides) * ctx.sqrt(K)
    return max(0, int(-2 * ctx.log10(s)) + 5)


def _x_lo_ctx(ctx, a, b, c, d, K):
    if K == 0:
        xg = (a * a + d * d - (b + c) ** 2) / (2 * a * d)
    else:
        r = ctx.sqrt(K)
        A, B, C, D = a * r, b * r, c * r, d * r
        xg = (ctx.cos(B + C) - ctx.cos(A) * ctx.cos(D)) / (ctx.sin(A) * ctx.sin(D))
    return max(-ctx.one, xg)


def x_range(slit, dps=_DPS):
    """``(x_lo, 1)``: the feasible ``cos(alpha)`` of one slit, as mpmath numbers.

    For ``K = 0`` ``x_lo`` is exact rational arithmetic rounded once.
    """
    a, b, c, d, K = slit[:5]
    if K == 0:
        fa, fb, fc, fd = (Fraction(v) for v in (a, b, c, d))
        xg = (fa * fa + fd * fd - (fb + fc) ** 2) / (2 * fa * fd)
        xg = max(Fraction(-1), xg)
        with working(dps) as ctx:
            return result(ctx.mpf(xg.numerator) / xg.denominator, dps), mpmath.mpf(1)
    with working(dps) as ctx:
        v = [to_ctx(ctx, t) for t in (a, b, c, d, K)]
        ctx.prec += int(3.33 * _extra(ctx, v[4], v[:4]))
        return result(_x_lo_ctx(ctx, *v), dps), mpmath.mpf(1)


def _gbar_ctx(ctx, a, b, c, d, K, x):
    """cos(beta) from x = cos(alpha) by the cosine rules in the two triangles of X1X2."""
    if K == 0:
        e2 = a * a + d * d - 2 * a * d * x
        if e2 <= 0:
            return -ctx.one
        e = ctx.sqrt(e2)
        c1 = (a * a + e2 - d * d) / (2 * a * e)
        c2 = (b * b + e2 - c * c) / (2 * b * e)
    else:
        r = ctx.sqrt(K)
        A, B, C, D = a * r, b * r, c * r, d * r
        ce = ctx.cos(A) * ctx.cos(D) + ctx.sin(A) * ctx.sin(D) * x
        if ce >= 1:
            return -ctx.one
        e = ctx.acos(ce)
        se = ctx.sin(e)
        c1 = (ctx.cos(D) - ctx.cos(A) * ce) / (ctx.sin(A) * se)
        c2 = (ctx.cos(C) - ctx.cos(B) * ce) / (ctx.sin(B) * se)
    clip = lambda t: min(ctx.one, max(-ctx.one, t))
    return ctx.cos(ctx.acos(clip(c1)) + ctx.acos(clip(c2)))


def gbar_mp(slit, x, dps=_DPS):
    """cos(beta) at ``x = cos(alpha)`` (sp-cos-1 written with the two triangle angles).

    Only used to locate ``c_r``; the tests compare the package against
    :mod:`numeric.slits.reference`, not against this.
    """
    with working(dps) as ctx:
        v = [to_ctx(ctx, t) for t in slit[:5]]
        ctx.prec += int(3.33 * _extra(ctx, v[4], v[:4]))
        return result(_gbar_ctx(ctx, *v, to_ctx(ctx, x)), dps)


def _chain_ok(ctx, pre, x):
    y = x
    for (a, b, c, d, K, xlo) in reversed(pre):  # g4 acts first
        if -y < xlo or -y > 1:
            return False
        y = _gbar_ctx(ctx, a, b, c, d, K, -y)
    return True


def _prepared(ctx, slits):
    pre = []
    for s in slits:
        v = [to_ctx(ctx, t) for t in s[:5]]
        pre.append((*v, _x_lo_ctx(ctx, *v)))
    return pre


def feasible_loop(slits, x, dps=_DPS):
    """True when ``x = cos(beta_1)`` keeps every ``cos(alpha_i)`` in its slit's range."""
    with working(dps) as ctx:
        vals = [t for s in slits for t in s[:4]]
        ctx.prec += int(3.33 * _extra(ctx, to_ctx(ctx, slits[0][4]), [to_ctx(ctx, t) for t in vals]))
        return _chain_ok(ctx, _prepared(ctx, slits), to_ctx(ctx, x))


def loop_cr(slits, dps=_DPS):
    """Upper end ``c_r`` of the loop's feasible domain ``[-1, c_r]`` (bisection, ``dps`` digits).

    Feasibility is monotone in ``x`` because every ``g_i`` is increasing (eq:supp-sp-dgi).
    Cached per (slits, dps).
    """
    return _loop_cr(tuple(tuple(s[:5]) for s in slits), dps)


@functools.lru_cache(maxsize=2048)
def _loop_cr(slits, dps):
    with working(dps) as ctx:
        vals = [t for s in slits for t in s[:4]]
        ctx.prec += int(3.33 * _extra(ctx, to_ctx(ctx, slits[0][4]), [to_ctx(ctx, t) for t in vals]))
        pre = _prepared(ctx, slits)
        if _chain_ok(ctx, pre, ctx.one):
            return mpmath.mpf(1)
        lo, hi = -ctx.one, ctx.one
        for _ in range(int(3.33 * dps) + 8):
            mid = (lo + hi) / 2
            if _chain_ok(ctx, pre, mid):
                lo = mid
            else:
                hi = mid
        return result(lo, dps)


# ----------------------------------------------------------------------------------------
# One construction, two sources of randomness
# ----------------------------------------------------------------------------------------

K_KINDS = ("zero", "tiny", "small", "moderate", "near_max")
SHAPE_KINDS = ("generic", "short", "long", "near_pi", "mobius", "kite", "rhombus",
               "near_rhombus", "near_mobius")
#: Shapes used in loops: very short/long sides leave a loop almost no room to deploy
#: (c_r within 1e-12 of -1), which says nothing about the loop function.
LOOP_SHAPES = ("generic", "mobius", "kite", "rhombus", "near_rhombus")
X_KINDS = ("interior", "compact", "near_compact", "near_lower", "lower")


class SeededSource:
    """A source of randomness for the builders below: ``choice(options)`` picks one option,
    ``unit()`` a float in [0, 1).  This one draws from ``random.Random(seed)``; the test
    suite's hypothesis strategies pass a source drawing from hypothesis instead, so both
    front ends share one construction."""

    def __init__(self, rng):
        self.rng = rng

    def choice(self, options):
        """One of ``options``."""
        return self.rng.choice(list(options))

    def unit(self):
        """A float in [0, 1)."""
        return self.rng.random()


def _between(src, lo, hi):
    return lo + (hi - lo) * src.unit()


def _tiny(src, lo_exp, hi_exp):
    """10**(-u) with u uniform in [lo_exp, hi_exp]."""
    return 10.0 ** (-_between(src, lo_exp, hi_exp))


def _quantum(s):
    """The power of two of which s and every length built from it are integer multiples."""
    return math.ldexp(1.0, math.frexp(s)[1] - 53)


def _snap(t, s):
    """A multiple of the quantum of ``s`` in [q, s - q] near ``t * s``."""
    q = _quantum(s)
    n = round(t * s / q)
    n = min(max(n, 1), round(s / q) - 1)
    return n * q


def _lengths(src, shape, s):
    """Four lengths with a + b = c + d = s exactly (binary floats)."""
    if shape == "rhombus":
        h = s / 2  # exact
        return h, h, h, h
    if shape in ("generic", "mobius", "kite"):
        t = _between(src, 0.03, 0.97)
        r = _between(src, 0.03, 0.97)
    elif shape == "short":
        t = _tiny(src, 2, 14)
        r = src.choice([_tiny(src, 2, 14), _between(src, 0.03, 0.97), 1 - _tiny(src, 2, 14)])
    elif shape in ("long", "near_pi"):
        t = 1 - _tiny(src, 2, 14)
        r = src.choice([_tiny(src, 2, 14), _between(src, 0.03, 0.97), 1 - _tiny(src, 2, 14)])
    elif shape == "near_mobius":
        t = _between(src, 0.03, 0.97)
        r = t + src.choice([1, -1]) * _tiny(src, 2, 6) * min(t, 1 - t)
    elif shape == "near_rhombus":
        t = 0.5 + src.choice([1, -1]) * _tiny(src, 3, 13)
        r = 0.5 + src.choice([1, -1]) * _tiny(src, 3, 13)
    else:
        raise ValueError(f"unknown shape {shape!r}")
    a = _snap(t, s)
    b = s - a
    if shape == "near_mobius":
        # c close to a (not equal): r is the fraction of c; a perturbed parallelogram
        c = _snap(r, s)
        if c == a:
            c = a + _quantum(s)
        return a, b, c, s - c
    if shape == "mobius":
        c, d = a, b
    elif shape == "kite":
        c, d = b, a
    else:
        c = _snap(r, s)
        d = s - c
    assert Fraction(a) + Fraction(b) == Fraction(c) + Fraction(d)
    return a, b, c, d


def _curvature(src, kind, s):
    """K for total length s = a + b, with s sqrt(K) < pi checked exactly afterwards."""
    if kind == "zero":
        return 0.0
    if kind == "tiny":
        return src.choice([1e-30, 1e-24, 1e-16, _tiny(src, 12, 30)]) / (s * s)
    if kind == "small":
        return _tiny(src, 3, 11) / (s * s)
    if kind == "moderate":
        u = _between(src, 0.05, 0.95)
    elif kind == "near_max":
        u = 1 - _tiny(src, 3, 12)
    else:
        raise ValueError(f"unknown curvature kind {kind!r}")
    return (u * math.pi / s) ** 2


def _valid_total(s, K):
    if K == 0:
        return True
    with working(_DPS) as ctx:
        return ctx.mpf(s) ** 2 * ctx.mpf(K) < ctx.pi ** 2


def build_slit(src, shape=None, kind=None, s=None, K=None):
    """A valid slit drawn from ``src``: ``shape`` in SHAPE_KINDS, curvature ``kind`` in
    K_KINDS (None: drawn), total length ``s = a + b`` and ``K`` (None: drawn); the tag says
    ``shape/K-kind``."""
    shape = shape or src.choice(SHAPE_KINDS)
    if shape == "near_pi":
        kind = "near_max"
    kind = kind or src.choice(K_KINDS)
    if s is None:
        s = src.choice([1.0, 10.0 ** _between(src, -1, 1)])
    a, b, c, d = _lengths(src, shape, s)
    if K is None:
        K = _curvature(src, kind, s)
    while not _valid_total(a + b, K):  # float rounding of K above the bound: step back
        K = math.nextafter(K, 0.0)
    return SlitParams(a, b, c, d, K, f"{shape}/K-{kind}")


def _float_at_least(v, lo, hi):
    """A float near mpmath ``v`` clamped into [lo, hi] (mpmath bounds, compared exactly)."""
    x = float(v)
    while mpmath.mpf(x) < lo:
        x = math.nextafter(x, math.inf)
    while mpmath.mpf(x) > hi:
        x = math.nextafter(x, -math.inf)
    return x


def _x_in(src, lo, hi, kind, hi_is_compact=True):
    """A feasible float in [lo, hi]; ``kind`` picks the corner (hi = compact end for slits)."""
    width = hi - lo
    near_hi = lambda: hi - width * _tiny(src, 1, 15)
    near_lo = lambda: lo + width * _tiny(src, 1, 14)
    if kind == "interior":
        v = lo + width * _between(src, 0.02, 0.98)
    elif kind == "compact":
        v = hi if hi_is_compact else lo
    elif kind == "near_compact":
        v = near_hi() if hi_is_compact else near_lo()
    elif kind == "near_lower":
        v = near_lo() if hi_is_compact else near_hi()
    elif kind == "lower":
        v = lo if hi_is_compact else hi
    else:
        raise ValueError(f"unknown x kind {kind!r}")
    return _float_at_least(v, lo, hi)


def _actual_kind(x, kind, compact):
    """A domain narrower than the float spacing rounds every x to the compact end: say so."""
    return "compact" if x == compact else kind


def build_point(src, slit=None, x_kinds=X_KINDS, **slit_kw):
    """A :class:`SlitPoint`: ``slit`` (None: :func:`build_slit` with ``slit_kw``) and a
    feasible x = cos(alpha) of a kind drawn from ``x_kinds``."""
    slit = slit or build_slit(src, **slit_kw)
    lo, hi = x_range(slit)
    shape = slit.tag.split("/")[0]
    kinds = list(x_kinds)
    if shape in ("rhombus", "near_rhombus") and "near_lower" in kinds:
        kinds += ["near_lower"] * 3  # foci nearly coincide: alpha, gamma -> pi together
    kind = src.choice(kinds)
    x = _x_in(src, lo, hi, kind)
    return SlitPoint(slit, x, f"{slit.tag}/x-{_actual_kind(x, kind, 1.0)}")


def build_loop(src, mobius=False, kind=None):
    """A :class:`LoopCase` of four slits sharing one curvature of ``kind`` (None: drawn);
    ``mobius``: every slit a Moebius slit (a = c, b = d)."""
    kind = kind or src.choice(K_KINDS)
    # one curvature for four slits: fix it from the largest total length
    totals = [src.choice([1.0, 10.0 ** _between(src, -1, 0.5)]) for _ in range(4)]
    K = _curvature(src, kind, max(totals))
    out = []
    for s in totals:
        shape = "mobius" if mobius else src.choice(LOOP_SHAPES)
        out.append(build_slit(src, shape=shape, kind=kind, s=s, K=K))
    tag = ("mobius" if mobius else "+".join(sl.tag.split("/")[0] for sl in out)) + f"/K-{kind}"
    return LoopCase(tuple(out), K, tag)


def build_loop_point(src, mobius=False, x_kinds=X_KINDS, loop=None):
    """A :class:`LoopPoint`: ``loop`` (None: :func:`build_loop`) and x = cos(beta_1) in
    [-1, c_r] of a kind drawn from ``x_kinds`` (``compact`` is x = -1)."""
    loop = loop or build_loop(src, mobius=mobius)
    cr = loop_cr(loop.slits)
    kind = src.choice(list(x_kinds))
    # loop domain [-1, c_r]: -1 is the compact state, c_r the deployment limit
    x = _x_in(src, mpmath.mpf(-1), cr, kind, hi_is_compact=False)
    return LoopPoint(loop, x, f"{loop.tag}/x-{_actual_kind(x, kind, -1.0)}")


# ----------------------------------------------------------------------------------------
# Plain-Python front end (sqk check)
# ----------------------------------------------------------------------------------------

def random_slits(n, seed=0):
    """``n`` valid slits; the first ones cycle through every shape and curvature kind."""
    src = SeededSource(random.Random(seed))
    shapes = SHAPE_KINDS
    kinds = K_KINDS
    out = []
    for i in range(n):
        if i < len(shapes) * 2:
            out.append(build_slit(src, shape=shapes[i % len(shapes)],
                                   kind=kinds[i % len(kinds)]))
        else:
            out.append(build_slit(src))
    return out


def random_slit_points(n, seed=0, x_kinds=X_KINDS):
    """``n`` (slit, x) pairs with x feasible, cycling through slit and x corners first."""
    src = SeededSource(random.Random(seed))
    xk = list(x_kinds)
    out = []
    for i, slit in enumerate(random_slits(n, seed)):
        if i < 3 * len(xk):
            lo, hi = x_range(slit)
            kind = xk[i % len(xk)]
            x = _x_in(src, lo, hi, kind)
            out.append(SlitPoint(slit, x, f"{slit.tag}/x-{_actual_kind(x, kind, 1.0)}"))
        else:
            out.append(build_point(src, slit=slit, x_kinds=xk))
    return out


def random_mobius(n, seed=0):
    """``n`` Moebius slits (a = c, b = d) over every curvature kind."""
    src = SeededSource(random.Random(seed))
    return [build_slit(src, shape="mobius", kind=K_KINDS[i % len(K_KINDS)]) for i in range(n)]


def random_loops(n, seed=0, mobius=False):
    """``n`` four-slit loops (one K each) over every curvature kind."""
    src = SeededSource(random.Random(seed))
    return [build_loop(src, mobius=mobius, kind=K_KINDS[i % len(K_KINDS)]) for i in range(n)]


def loop_value_mp(slits, x, dps=_DPS):
    """g(x) by the cosine-rule chain (independent of the package; used to pick loops)."""
    with working(dps) as ctx:
        vals = [t for s in slits for t in s[:4]]
        ctx.prec += int(3.33 * _extra(ctx, to_ctx(ctx, slits[0][4]), [to_ctx(ctx, t) for t in vals]))
        y = to_ctx(ctx, x)
        for s in reversed(slits):
            y = _gbar_ctx(ctx, *[to_ctx(ctx, t) for t in s[:5]], -y)
        return result(y, dps)


def has_second_state(slits, dps=_DPS):
    """True when g(x) = x has a root besides -1 on [-1, c_r]: by convexity (SM Sec. III)
    iff g'(-1) < 1 and g(c_r) >= c_r; g'(-1) is the secant slope at 1 + x = 1e-25."""
    cr = loop_cr(slits, dps)
    if cr >= 1 and all(s[0] == s[2] and s[1] == s[3] for s in slits):
        return True  # Moebius loop: the second compact state x = 1
    with working(dps + 30) as ctx:
        tau = ctx.mpf(10) ** -25
        g = to_ctx(ctx, loop_value_mp(slits, -1 + tau, dps + 30))
        slope = (1 + g) / tau
        gcr = to_ctx(ctx, loop_value_mp(slits, cr, dps + 30))
        return bool(slope < 1 and gcr >= to_ctx(ctx, cr))


def random_compatible_loops(n, seed=0, max_tries=400):
    """``n`` loops of near-Moebius slits (moderate K) that have a second compatible state."""
    src = SeededSource(random.Random(seed + 104729))
    out = []
    for _ in range(max_tries):
        if len(out) >= n:
            break
        K = (_between(src, 0.2, 0.9) * math.pi / 1.25) ** 2
        slits_ = tuple(build_slit(src, shape="near_mobius", kind="moderate",
                                   s=src.choice([1.0, 0.8, 1.2, 0.9]), K=K) for _ in range(4))
        if has_second_state(slits_):
            out.append(LoopCase(slits_, K, "near_mobius x4/K-moderate/two-states"))
    return out


def random_loop_points(n, seed=0, mobius=False, x_kinds=X_KINDS):
    """``n`` (loop, x) pairs with ``x`` in ``[-1, c_r]``, cycling through the x corners."""
    src = SeededSource(random.Random(seed + 7919))
    xk = list(x_kinds)
    out = []
    for i, loop in enumerate(random_loops(n, seed, mobius=mobius)):
        kind = xk[i % len(xk)]
        cr = loop_cr(loop.slits)
        x = _x_in(src, mpmath.mpf(-1), cr, kind, hi_is_compact=False)
        out.append(LoopPoint(loop, x, f"{loop.tag}/x-{_actual_kind(x, kind, -1.0)}"))
    return out
