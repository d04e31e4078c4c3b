"""Lemma ``hyperbolic``: the slit on a sheet of constant negative curvature (beyond the paper).

The paper's theorem is for K > 0 and its planar limit: for a convex void with a + b = c + d,
gbar'' > 0 (convexity.spherical, convexity.planar).  For K < 0:

* the chain gbar, gbar', gbar'' is derived from the hyperbolic laws of cosines
  (:mod:`sqk_symbolic.hyperbolic`: hyperbolic.laws, hyperbolic.chain), and the substitution
  sqrt(K) -> i sqrt(-K) is proved to turn the spherical chain into it term by term
  (hyperbolic.substitution); the closed forms agree with the hyperboloid construction
  (hyperbolic.reference);
* the slit is built on the hyperboloid model (:mod:`numeric.slits.reference_hyperbolic`:
  points placed from the side lengths, the angle at X1 measured, no closed form), and a convex
  void with a + b = c + d is exhibited whose gbar'' is negative, certified by ball arithmetic
  (python-flint ``arb_series``: the Taylor coefficients of the construction in x = cos(alpha)
  are balls that contain the exact ones);
* for a = c, b = d gbar'' < 0 everywhere (hyperbolic.mobius, exact), so a sufficient condition
  for gbar'' > 0 must keep a - c away from 0 (and their loop is still eq:sp-para-loop, with
  cosh^2 in P and Q: hyperbolic.mobius_loop, exact); the condition |a - c| >= (a + b)^2 sqrt(-K) is
  checked on random voids (hyperbolic.sufficient) and certified on a region of (scale, x) for
  one shape by ball arithmetic on scale-free forms (hyperbolic.sufficient_box).
"""
from __future__ import annotations

import functools
import random
from fractions import Fraction as Fr

from numeric.input.precision import working
from proofs.core import Lemma, Outcome, checked, failed, proved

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


def _out(d):
    return Outcome(d.status, d.method, list(d.lines))


@LEMMA.step("hyperbolic.laws", equation="eq:supp-sp-cos-1",
            claim="hyperbolic law of cosines cosh c = cosh a cosh b - sinh a sinh b cos(gamma) "
                  "(lengths scaled by sqrt(-K)), the sine rule and the angle law, derived from "
                  "hyperboloid vectors; each is the spherical law with sqrt(K) -> i sqrt(-K)")
def _laws():
    from sqk_symbolic.hyperbolic import laws

    return _out(laws())


@LEMMA.step("hyperbolic.chain", equation="eq:supp-sp-ddg",
            claim="for K < 0: gbar = cos(beta1 + beta2) on the diagonal (hyperbolic sp-cos-1), "
                  "gbar' = -sinh D sin(beta) sin(delta)/(sinh B sin(alpha) sin(gamma)) "
                  "(eq:supp-sp-dg), gbar'' = kbar_g [-S_alpha cot(gamma) - S_gamma cot(alpha) - "
                  "S_beta cot(delta) - S_delta cot(beta)] with sin -> sinh on the sides "
                  "(eq:supp-sp-ddg, eq:kgbar)",
            cites=("hyperbolic.laws",))
def _chain():
    from sqk_symbolic.hyperbolic import chain

    return _out(chain())


@LEMMA.step("hyperbolic.substitution", equation="eq:supp-sp-ddg",
            claim="the spherical chain (slit.gbar, slit.dbeta, slit.ddg) with sqrt(K) -> "
                  "i sqrt(-K), i.e. c_X -> cosh, s_X -> i sinh, W -> -W_h, is the hyperbolic "
                  "chain term by term: relations, branches, templates, d/dx and printed rates",
            cites=("hyperbolic.chain", "slit.gbar", "slit.dbeta", "slit.ddg"))
def _substitution():
    from sqk_symbolic.hyperbolic import substitution

    return _out(substitution())


#: rational test points (a, b, c, d, K, x) for hyperbolic.reference (not all with a + b = c + d)
REFERENCE_POINTS = (
    (Fr(1, 2), Fr(3, 5), Fr(7, 10), Fr(2, 5), Fr(-1), Fr(1, 5)),
    (Fr(1, 2), Fr(3, 5), Fr(7, 10), Fr(2, 5), Fr(-1, 10), Fr(-3, 10)),
    (Fr(3, 10), Fr(1, 2), Fr(2, 5), Fr(2, 5), Fr(-3), Fr(1, 2)),
    (Fr(2, 5), Fr(7, 20), Fr(3, 10), Fr(9, 20), Fr(-1, 4), Fr(0)),
    (Fr(1), Fr(6, 5), Fr(3, 2), Fr(7, 10), Fr(-1), Fr(-1, 5)),
    (Fr(1, 4), Fr(1, 2), Fr(1, 3), Fr(2, 5), Fr(-2), Fr(3, 5)),
)
REFERENCE_DIGITS = 40


@LEMMA.step("hyperbolic.reference", equation="eq:supp-sp-ddg",
            claim="the symbolic hyperbolic gbar, gbar', gbar'' (hyperbolic.chain) agree with the "
                  "hyperboloid construction of numeric.slits.reference_hyperbolic",
            cites=("hyperbolic.chain",))
def _reference():
    import mpmath

    from numeric.slits.reference_hyperbolic import enclose_hyperbolic_gbar, hyperbolic_gbar
    from sqk_symbolic.hyperbolic import numeric_values

    n, dig = len(REFERENCE_POINTS), REFERENCE_DIGITS
    lines, worst, inside = [], 0.0, 0
    for pt in REFERENCE_POINTS:
        ref = hyperbolic_gbar(*pt, dps=dig + 10)
        balls = enclose_hyperbolic_gbar(*pt, digits=dig)
        with working(dig + 30) as ctx:
            sym = numeric_values(*(ctx.mpf(v.numerator) / v.denominator for v in pt), ctx)
            worst = max(worst, float(abs(sym[0] - ctx.mpf(ref)) / max(1, abs(sym[0]))))
            ok = 0
            for v, ball in zip(sym, balls):
                mid = ctx.mpf(ball.mid().str(dig + 15, radius=False))
                rad = ctx.mpf(ball.rad().str(5, radius=False))
                ok += bool(abs(v - mid) <= rad + ctx.mpf(10) ** (-dig) * max(1, abs(mid)))
            g2 = mpmath.nstr(sym[2], 20)
        inside += ok
        lines.append(f"  a, b, c, d = {', '.join(map(str, pt[:4]))}, K = {pt[4]}, x = {pt[5]}: "
                     f"gbar'' = {g2}, {ok}/3 values in the certified balls")
    lines.append(f"  max |gbar_symbolic - gbar_hyperboloid| / max(1, |gbar|) = {worst:.2g} "
                 f"(both at >= {dig} digits)")
    if not (worst < 10.0 ** (-dig + 2) and inside == 3 * n):
        return failed("numeric", *lines)
    return checked(f"numeric: {n} rational points (K = -1/10 .. -3), the closed forms evaluated "
                   f"at {dig + 30} digits against the hyperboloid construction (mpmath, {dig} "
                   f"digits) and its certified balls (arb_series, relative radius 1e-{dig})",
                   *lines)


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


@LEMMA.step("hyperbolic.mobius", equation="eq:gei",
            claim="for a = c, b = d and K < 0, gbar(x) = (sinh A sinh B - x (1 + cosh A cosh B))/"
                  "((1 + cosh A cosh B) - x sinh A sinh B) and gbar'' = -2 sinh A sinh B "
                  "(cosh A + cosh B)^2/(1 + cosh A cosh B - x sinh A sinh B)^3 < 0 on (-1, 1)",
            cites=("hyperbolic.chain",))
def _mobius():
    from sqk_symbolic.hyperbolic import mobius_case

    return _out(mobius_case())


@LEMMA.step("hyperbolic.mobius_loop", equation="eq:sp-para-loop",
            claim="for a_i = c_i, b_i = d_i and K < 0 the loop is eq:sp-para-loop with P, Q = "
                  "prod cosh^2[(a_i +- b_i) sqrt(-K)/2]; P > Q, so its compatible states are "
                  "exactly x = +-1, and g'(-1) = P/Q > 1",
            cites=("hyperbolic.mobius", "mobius.compose", "mobius.loop", "mobius.roots"))
def _mobius_loop():
    from sqk_symbolic.hyperbolic_loop import loop_case

    return _out(loop_case())


#: the sufficient condition of hyperbolic.sufficient: |a - c| >= KAPPA (a + b)^2 sqrt(-K)
KAPPA = Fr(1)
#: the sampled scales lam = (a + b) sqrt(-K): (lo, hi] bins, and the voids drawn per bin
SUFFICIENT_BINS = ((Fr(1, 20), Fr(1, 4)), (Fr(1, 4), Fr(1, 2)), (Fr(1, 2), Fr(3, 4)),
                   (Fr(3, 4), Fr(19, 20)))
SUFFICIENT_PER_BIN = 100


def _sample_void(rng, lo, hi, near):
    """A void with a + b = 1 = c + d at scale lam in (lo, hi] (K = -lam^2), sides a = p,
    c = q; ``near``: |p - q| < lam/4 (near a = c), else |p - q| >= KAPPA lam (half of them
    within 2/100 of the edge KAPPA lam); x = j/200 (half of them in [0.8, 0.995])."""
    lam = lo + (hi - lo) * Fr(rng.randint(1, 100), 100)
    edge = not near and rng.random() < 0.5             # on the edge |p - q| ~ KAPPA lam
    while True:
        p, q = Fr(rng.randint(2, 98), 100), Fr(rng.randint(2, 98), 100)
        if edge:
            step = -(-KAPPA * lam * 100 // 1) + rng.randint(0, 1)   # ceil(KAPPA lam 100) (+1)
            q = p + Fr(step, 100) * rng.choice((1, -1))
            if not Fr(1, 100) < q < Fr(99, 100):
                continue
        dev = abs(p - q)
        if (dev < lam / 4) if near else (dev >= KAPPA * lam):
            break
    j = rng.randint(160, 199) if rng.random() < 0.5 else rng.randint(-199, 199)
    return p, 1 - p, q, 1 - q, -lam * lam, Fr(j, 200)


def _signs(rng, bins, per_bin, near):
    from numeric.slits.reference_hyperbolic import (HyperbolicDomainError, enclose_hyperbolic_gbar,
                                                    enclose_hyperbolic_turns)

    rows = []
    for lo, hi in bins:
        pos = neg = undecided = 0
        while pos + neg + undecided < per_bin:
            v = _sample_void(rng, lo, hi, near)
            try:
                turns = enclose_hyperbolic_turns(*v)
            except (HyperbolicDomainError, ValueError):
                continue
            if len({t > 0 for t in turns}) != 1:
                continue                                     # not a convex void
            try:
                g2 = enclose_hyperbolic_gbar(*v, digits=3)[2]
            except ValueError:
                undecided += 1
                continue
            pos, neg = pos + bool(g2 > 0), neg + bool(g2 < 0)
        rows.append((lo, hi, pos, neg, undecided))
    return rows


@LEMMA.step("hyperbolic.sufficient", equation="eq:supp-sp-ddg",
            claim="for K < 0, a convex void with a + b = c + d, (a + b) sqrt(-K) < 1 and "
                  "|a - c| >= (a + b)^2 sqrt(-K) has gbar'' > 0 (conjectured sufficient "
                  "condition; the bound cannot be dropped: gbar'' < 0 at a = c, hyperbolic.mobius)",
            cites=("hyperbolic.mobius",))
def _sufficient():
    rng = random.Random(20261222)
    inside = _signs(rng, SUFFICIENT_BINS, SUFFICIENT_PER_BIN, near=False)
    near = _signs(rng, SUFFICIENT_BINS, SUFFICIENT_PER_BIN // 5, near=True)
    lines = ["  lam = (a + b) sqrt(-K); a + b = c + d = 1, K = -lam^2; sides multiples of 1/100, "
             "x = j/200 (half of them in [0.8, 0.995], near the compact state where gbar'' is "
             "smallest), half of the voids within 2/100 of the edge |a - c| = lam (a + b); each "
             "void certified convex (four turns of one sign), each sign of gbar'' certified by "
             "ball arithmetic:",
             "  condition |a - c| >= lam (a + b):"]
    lines += [f"    lam in ({lo}, {hi}]: gbar'' > 0 at {p} voids, < 0 at {n}, undecided {u}"
              for lo, hi, p, n, u in inside]
    lines.append("  contrast, |a - c| < lam (a + b)/4 (near the Moebius voids a = c):")
    lines += [f"    lam in ({lo}, {hi}]: gbar'' > 0 at {p} voids, < 0 at {n}, undecided {u}"
              for lo, hi, p, n, u in near]
    total = sum(r[2] + r[3] + r[4] for r in inside)
    bad = sum(r[3] + r[4] for r in inside)
    lines.append("  Certified on a region only for one shape (hyperbolic.sufficient_box, next step); "
                 "a box certificate over all four parameters (a/(a+b), c/(a+b), lam, x) is not built.")
    if bad or not any(r[3] for r in near):
        return failed("numeric", *lines)
    return checked(f"numeric sample: {total} random convex voids in {len(inside)} bins of lam "
                   f"= (a + b) sqrt(-K) in (1/20, 19/20], each sign of gbar'' certified by ball "
                   "arithmetic; 0 with gbar'' <= 0", *lines)


#: hyperbolic.sufficient_box: the shape a : b : c : d (a + b = c + d = 1), the scales
#: lam = (a + b) sqrt(-K) and the openings x = cos(alpha) certified, and the box budget
BOX_SHAPE = (Fr(1, 5), Fr(4, 5), Fr(3, 5), Fr(2, 5))
BOX_LAM = (Fr(0), Fr(2, 5))
BOX_X = (Fr(-1, 2), Fr(1, 2))
BOX_BUDGET = 1500


def _ball(q):
    from flint import arb

    return arb(q.numerator) / q.denominator


def _side_jets(m, lo, hi):
    """sigma = sinh(m lam)/lam, kappa = (cosh(m lam) - 1)/lam^2 and their lam-derivatives
    over lam in [lo, hi] (lo >= 0): the hull of the values at the two ends.  Each is a power
    series in lam with positive coefficients (sigma = sum m^(2k+1) lam^(2k)/(2k+1)!, kappa =
    sum m^(2k+2) lam^(2k)/(2k+2)!, and their derivatives), hence increasing on lam >= 0."""
    from flint import arb

    def at(q):
        lam = _ball(q)
        if q == 0:
            return m, m * m / 2, arb(0), arb(0)
        t = m * lam
        sh, ch = t.sinh(), t.cosh()
        return (sh / lam, (ch - 1) / lam**2, (m * lam * ch - sh) / lam**2,
                (m * lam * sh - 2 * (ch - 1)) / lam**3)
    return tuple(u.union(v) for u, v in zip(at(lo), at(hi)))


def _box_values(reg, lam_box, x_ball, jet):
    """(G, S_beta/lam^2, S_delta/lam^2, Sigma/lam^10) at the box (jets over (lam, x)) or at a
    point (balls); None when G is not certified > 0."""
    from flint import arb

    from numeric.tools.certify_boxes import _Jet
    from sqk_symbolic import hyperbolic as H

    one, zero = arb(1), arb(0)
    env = {}
    for m, s_, k_ in zip(BOX_SHAPE, H.SIGMAS, H.KAPPAS):
        sv, kv, ds, dk = _side_jets(_ball(m), *lam_box)
        env[s_], env[k_] = (_Jet(sv, [ds, zero]), _Jet(kv, [dk, zero])) if jet else (sv, kv)
    lam, r = _ball(lam_box[0]).union(_ball(lam_box[1])), (1 - x_ball * x_ball).sqrt()
    if jet:
        env.update({H.LAM: _Jet(lam, [one, zero]), H.x: _Jet(x_ball, [zero, one]),
                    H.r: _Jet(r, [zero, -x_ball / r])})
    else:
        env.update({H.LAM: lam, H.x: x_ball, H.r: r})
    g = H.evaluate(reg["G2"], env)
    if not (g.v if jet else g) > 0:
        return None
    w = (g.v if jet else g).sqrt()
    env[H.W_REG] = _Jet(w, [a / (2 * w) for a in g.d]) if jet else w
    q = [H.evaluate(n, env) / H.evaluate(d, env) for n, d in reg["q"]]
    u, sigma = _sigma_template()
    return g, q[1], q[3], H.evaluate(sigma, dict(zip(u, q)))


@functools.lru_cache(maxsize=None)
def _sigma_template():
    """Symbols u1..u8 (S_alpha .. C_delta) and Sigma = ddg_bracket_cleared(u)[0] (a template)."""
    import sympy as sp

    from sqk_symbolic.void import ddg_bracket_cleared

    u = sp.symbols("u1:9")
    return u, ddg_bracket_cleared(*u)[0]


def _box_certified(reg, box):
    """Mean-value enclosures f(c) + grad f(B) (B - c) over the box ((lam), (x)) of G,
    S_beta, S_delta and Sigma; True when G, S_beta, S_delta > 0 and Sigma < 0 are certified."""
    from numeric.tools.certify_boxes import _mean_value

    (l0, l1), (x0, x1) = box
    X, lm, xm = _ball(x0).union(_ball(x1)), (l0 + l1) / 2, (x0 + x1) / 2
    dx = [_ball(l0).union(_ball(l1)) - _ball(lm), X - _ball(xm)]
    jets, centre = _box_values(reg, (l0, l1), X, True), _box_values(reg, (lm, lm), _ball(xm), False)
    if jets is None or centre is None:
        return False
    g, sb, sd, sig = (_mean_value(j, c, dx) for j, c in zip(jets, centre))
    return bool(g > 0 and sb > 0 and sd > 0 and sig < 0)


@LEMMA.step("hyperbolic.sufficient_box", equation="eq:supp-sp-ddg",
            claim="certified region: for the voids with a : b : c : d = 1 : 4 : 3 : 2 (a + b = "
                  "c + d, |a - c| = 2 (a + b)/5), every scale lam = (a + b) sqrt(-K) in (0, 2/5] "
                  "and every x = cos(alpha) in [-1/2, 1/2], the void exists with beta, gamma, "
                  "delta in (0, pi) and gbar'' > 0",
            cites=("hyperbolic.chain",))
def _sufficient_box():
    import flint
    import sympy as sp

    from sqk_symbolic import hyperbolic as H
    from sqk_symbolic.void import ddg_bracket, ddg_bracket_cleared

    reg = H.regular_forms()
    u, t = sp.symbols("u1:9"), sp.Symbol("t")
    sigma, prod = ddg_bracket_cleared(*u)
    ident = H._zero(ddg_bracket(*u) + sigma / prod) and \
        H._zero(ddg_bracket_cleared(*(t * v for v in u))[0] - t**5 * sigma)
    shape_ok = BOX_SHAPE[0] + BOX_SHAPE[1] == BOX_SHAPE[2] + BOX_SHAPE[3] == 1
    old, flint.ctx.prec = flint.ctx.prec, 96
    try:
        stack, done, n = [(BOX_LAM, BOX_X)], 0, 0
        while stack and n < BOX_BUDGET:
            box = stack.pop()
            n += 1
            if _box_certified(reg, box):
                done += 1
                continue
            (l0, l1), (x0, x1) = box
            if 2 * (l1 - l0) > x1 - x0:
                m = (l0 + l1) / 2
                stack += [((l0, m), (x0, x1)), ((m, l1), (x0, x1))]
            else:
                m = (x0 + x1) / 2
                stack += [((l0, l1), (x0, m)), ((l0, l1), (m, x1))]
    finally:
        flint.ctx.prec = old
    lines = [
        f"  shape a, b, c, d = {', '.join(map(str, BOX_SHAPE))} times (a + b), a + b = c + d: "
        f"{shape_ok}; K = -lam^2/(a + b)^2, lam in [{BOX_LAM[0]}, {BOX_LAM[1]}], x in "
        f"[{BOX_X[0]}, {BOX_X[1]}] (the boxes reach lam = 0, the plane, where the forms are the "
        "K -> 0 limits).",
        "  Scale-free forms (sqk_symbolic.hyperbolic.regular_forms, exact): C_X = 1 + lam^2 kappa_X, "
        "S_X = lam sigma_X, W_h = lam^2 w give G2h = lam^4 G and S_alpha .. C_delta = lam^2 q_i "
        f"(q_i ratios of polynomials): {reg['ok']}.",
        "  gbar'' = kbar_g [bracket] (hyperbolic.chain), bracket = -Sigma/(S_alpha S_beta S_gamma "
        "S_delta) with Sigma of eq:supp-sp-ddg cleared, homogeneous of degree 5: "
        f"{ident}; kbar_g > 0, S_alpha = S_A S_D r > 0, S_gamma = W_h > 0 when G > 0.",
        "  So gbar'' > 0 at a point where G > 0, S_beta > 0, S_delta > 0 (beta, delta in (0, pi)) "
        "and Sigma/lam^10 < 0.",
        "  On each box: mean-value enclosures f(c) + grad f(B)(B - c) in arb balls (96 bits), "
        "forward gradients over (lam, x) (sigma, kappa and their lam-derivatives enclosed by their "
        "values at the box ends: power series with positive coefficients, increasing in lam).",
        f"  {done} boxes certified, {len(stack)} left undecided, {n} evaluated (budget {BOX_BUDGET}).",
    ]
    if not (reg["ok"] and ident and shape_ok and not stack):
        return failed("certified enclosure (python-flint arb)", *lines)
    return proved(f"certified enclosure (python-flint arb, mean-value form) on {done} boxes "
                  "covering the region", *lines)


# the steps on the number of compatible states of hyperbolic 3 x 3 tessellations
from proofs.hyperbolic_states import register  # noqa: E402

register(LEMMA)
