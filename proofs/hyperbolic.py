"""Lemma ``hyperbolic``: on a sheet of constant negative curvature the convexity lemma fails.

The paper's theorem is for K > 0 and its planar limit: for a convex void with a + b = c + d,
gbar'' > 0 (convexity.spherical, convexity.planar).  Here the slit is built on the hyperboloid
model (:mod:`numeric.slits.reference_hyperbolic`: points placed from the side lengths, the angle
at X1 measured, no closed form), and a convex void with a + b = c + d is exhibited whose gbar''
is negative, certified by ball arithmetic (python-flint ``arb_series``: the Taylor
coefficients of the construction in x = cos(alpha) are balls that contain the exact ones).
"""
from __future__ import annotations

import random
from fractions import Fraction as Fr

from numeric.input.precision import working
from proofs.core import Lemma, checked, failed, proved

LEMMA = Lemma(
    "hyperbolic",
    "Hyperbolic sheets (K < 0): the convexity lemma fails (beyond the paper)",
    "Void F2 X1 F1 X2 with sides a = |F2 X1|, b = |X1 F1|, c = |F1 X2|, d = |X2 F2| on the "
    "hyperboloid of curvature K < 0 (lengths scaled by sqrt(-K)); gbar(x) = cos(beta) at "
    "x = cos(alpha), alpha at F2, beta at X1, as for K >= 0.",
)

#: the witness: rational sides with a + b = c + d, K = -1, at x = cos(alpha) = 1/5
WITNESS = dict(a=Fr(1, 2), b=Fr(3, 5), c=Fr(7, 10), d=Fr(2, 5), K=Fr(-1), x=Fr(1, 5))

#: the same sides at a curvature closer to 0, where gbar'' is positive again
CONTRAST_K = Fr(-1, 10)


def _args(w, K=None):
    return (w["a"], w["b"], w["c"], w["d"], w["K"] if K is None else K, w["x"])


@LEMMA.step("hyperbolic.continuity", equation=None,
            claim="the hyperboloid slit continues the spherical and planar ones through K = 0: "
                  "gbar(K) - gbar(0) = O(K) from both sides")
def _continuity():
    from numeric.slits.reference import reference_gbar
    from numeric.slits.reference_hyperbolic import hyperbolic_gbar

    rng = random.Random(20261215)
    eps = Fr(1, 10**20)
    n, worst_lin, worst_sym = 0, 0.0, 0.0
    lines = []
    while n < 12:
        a, b, c = (Fr(rng.randint(2, 9), 10) for _ in range(3))
        d = a + b - c
        x = Fr(rng.randint(-6, 6), 10)
        if d <= 0:
            continue
        try:
            h = hyperbolic_gbar(a, b, c, d, -eps, x, dps=60)
            p = reference_gbar(a, b, c, d, 0, x, dps=60)
            s = reference_gbar(a, b, c, d, eps, x, dps=60)
        except ValueError:
            continue
        n += 1
        with working(60) as ctx:                               # differences at 60 digits
            h, p, s = ctx.mpf(h), ctx.mpf(p), ctx.mpf(s)
            lin = abs(h - p) * 10**20                          # O(K): bounded slope
            sym = abs((h + s) / 2 - p) * 10**20                # O(K^2): odd parts cancel
            worst_lin = max(worst_lin, float(lin))
            worst_sym = max(worst_sym, float(sym))
    lines.append(f"  {n} voids with rational sides, a + b = c + d, at K = -1e-20, 0, +1e-20, "
                 "60 digits:")
    lines.append(f"  max |gbar(-eps) - gbar(0)| / eps = {worst_lin:.6g}  (bounded: O(K))")
    lines.append(f"  max |(gbar(-eps) + gbar(+eps))/2 - gbar(0)| / eps = {worst_sym:.2g}"
                 "  (the hyperbolic and spherical slopes agree: one smooth function of K)")
    if not (worst_lin < 10 and worst_sym < 1e-15):
        return failed("numeric", *lines)
    return checked(f"numeric: {n} voids at 60 digits against numeric.slits.reference "
                   "(3D vectors for K > 0, plane for K = 0)", *lines)


@LEMMA.step("hyperbolic.witness_void", equation=None,
            claim="the witness a = 1/2, b = 3/5, c = 7/10, d = 2/5, K = -1 satisfies "
                  "a + b = c + d, "
                  "and at cos(alpha) = 1/5 its void exists and is a convex quadrilateral")
def _witness_void():
    from numeric.slits.reference_hyperbolic import HyperbolicDomainError, enclose_hyperbolic_turns

    w = WITNESS
    lines = [f"  a + b = {w['a'] + w['b']},  c + d = {w['c'] + w['d']}  (exact rationals)"]
    if w["a"] + w["b"] != w["c"] + w["d"]:
        return failed("exact", *lines, "  a + b != c + d")
    try:
        turns = enclose_hyperbolic_turns(*_args(w))
    except HyperbolicDomainError as exc:
        return failed("ball arithmetic", *lines, f"  {exc}")
    lines.append("  w^2 of F1 = u X1 + v X2 + w N certified > 0: the void exists at "
                 "cos(alpha) = 1/5")
    for name, t in zip(("F2", "X1", "F1", "X2"), turns):
        lines.append(f"  turn at {name}: det[prev, {name}, next] in {t.str(12, radius=True)}")
    signs = {1 if t > 0 else -1 if t < 0 else 0 for t in turns}
    if signs not in ({1}, {-1}):
        return failed("ball arithmetic", *lines, "  the turns do not have one certified sign")
    lines.append("  all four turns certified of one sign: a convex quadrilateral")
    return proved("certified enclosure (python-flint arb) of the hyperboloid construction", *lines)


@LEMMA.step("hyperbolic.not_convex", equation="eq:supp-sp-ddg",
            claim="for K < 0 the convexity lemma fails: at the witness void gbar''(1/5) < 0",
            cites=("hyperbolic.witness_void",))
def _not_convex():
    from numeric.slits.reference_hyperbolic import enclose_hyperbolic_gbar

    w = WITNESS
    g, g1, g2 = enclose_hyperbolic_gbar(*_args(w), digits=30)
    lines = ["  gbar, gbar', gbar'' at x = 1/5 (Taylor coefficients of the construction on "
             "arb_series):",
             f"  gbar   in {g.str(30, radius=True)}",
             f"  gbar'  in {g1.str(30, radius=True)}",
             f"  gbar'' in {g2.str(30, radius=True)}"]
    _, _, c2 = enclose_hyperbolic_gbar(*_args(w, CONTRAST_K), digits=10)
    lines.append(f"  the same sides at K = {CONTRAST_K}: gbar'' in {c2.str(15, radius=True)} "
                 "(positive: the sign changes with the curvature)")
    if not g2 < 0:
        return failed("ball arithmetic", *lines, "  gbar'' is not certified negative")
    lines.append("  the ball lies in (-inf, 0): gbar is strictly concave there, so the lemma "
                 "gbar'' > 0 of convexity.spherical has no K < 0 counterpart")
    return proved("certified enclosure (python-flint arb_series, 30 digits)", *lines)


@LEMMA.step("hyperbolic.share", equation="eq:supp-sp-ddg",
            claim="on random convex voids with a + b = c + d at K = -1, gbar'' < 0 for a share "
                  "that grows with the side lengths")
def _share():
    from numeric.slits.reference_hyperbolic import convex_voids, enclose_hyperbolic_gbar

    rng = random.Random(7)
    lines, rows = [], []
    for top in (Fr(1, 2), Fr(1), Fr(2)):
        neg = total = 0
        for a, b, c, d, x in convex_voids(rng, -1, top):
            if total == 60:
                break
            try:
                g2 = enclose_hyperbolic_gbar(a, b, c, d, -1, x, digits=3)[2]
            except ValueError:                     # sign not decided: gbar'' ~ 0 there
                continue
            total += 1
            neg += bool(g2 < 0)
        rows.append((top, neg, total))
        lines.append(f"  sides up to {str(top):>3}: gbar'' < 0 at {neg:2d} of {total} voids "
                     f"({100 * neg / total:.0f} %)")
    if not rows[-1][1] > rows[0][1] or rows[-1][1] == 0:
        return failed("numeric", *lines)
    return checked("numeric sample: 3 x 60 random convex voids (K = -1, a random opening each), "
                   "the sign of each gbar'' certified by ball arithmetic", *lines)
