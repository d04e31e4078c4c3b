"""Lemma ``hyperbolic``, continued (:func:`register` adds these steps to it): a 3 x 3
tessellation of the hyperbolic plane with three compatible states.

On the sphere Theorem 1 allows a 3 x 3 tessellation two compatible states, because g is
convex (eq:supp-sp-ddg).  On a sheet of curvature K < 0 that convexity fails
(``hyperbolic.not_convex``), and the pattern ``STAR`` below (exact rational data, K = -1,
uniform boundary, found by ``sqk sweep search``: sample 1169 of seed 0, rounded) has three:

* ``hyperbolic.three_states`` (certified): the loop of its four slits, with the slit sides as
  exact rationals (the pattern's sides at 60 digits rounded to :data:`SIDE_DIGITS` digits,
  d = a + b - c), has exactly three roots of g(x) = x on [-1, c_r]: each isolated by an
  interval Newton test in ball arithmetic, the rest of [-1, c_r] excluded box by box (no
  convexity lemma: numeric.slits.certify_states never uses it for K < 0);
* ``hyperbolic.three_states_pattern`` (numeric): the pattern's own sides agree with those
  rationals, and deploying the panels at each state closes every hinge;
* ``hyperbolic.state_count`` (numeric): what a random search of patterns finds.
"""
from __future__ import annotations

from fractions import Fraction as Fr

from numeric.input.precision import working
from proofs.core import checked, failed, proved

#: the pattern: Tessellation.square(3, 3, side, K, kb, kd), uniform boundary
STAR = dict(side=Fr(11, 3), K=Fr(-1),
            kb=((Fr(23, 100), Fr(73, 100)), (Fr(49, 100), Fr(19, 50))),
            kd=((Fr(4, 5), Fr(14, 25)), (Fr(77, 100), Fr(61, 100))))
#: digits of the pattern solve, of the rational slit sides, and of the certified balls
PATTERN_DPS, SIDE_DIGITS, BALL_DIGITS = 60, 45, 30
#: the slice of the random search re-run by hyperbolic.state_count (sqk sweep search)
SEARCH = dict(n=300, seed=0)

_CACHE = {}


def _grid(rows):
    return [[str(v) for v in row] for row in rows]


def star_pattern():
    """The pattern STAR at PATTERN_DPS digits (cached per data)."""
    from numeric.patterns.pattern import Tessellation

    key = ("tess", repr(STAR), PATTERN_DPS)
    if key not in _CACHE:
        _CACHE[key] = Tessellation.square(3, 3, str(STAR["side"]), str(STAR["K"]),
                                          kb=_grid(STAR["kb"]), kd=_grid(STAR["kd"]),
                                          dps=PATTERN_DPS)
    return _CACHE[key]


def star_loop_sides():
    """The four slits of the pattern's loop as exact rationals (a, b, c, d), d = a + b - c:
    the sides at PATTERN_DPS digits rounded to SIDE_DIGITS significant digits."""
    import mpmath

    key = ("sides", repr(STAR), PATTERN_DPS, SIDE_DIGITS)
    if key not in _CACHE:
        loop = star_pattern().loop(dps=PATTERN_DPS)
        out = []
        for s in loop.slits:
            a, b, c = (Fr(mpmath.nstr(v, SIDE_DIGITS, min_fixed=-1, max_fixed=1))
                       for v in s.values(PATTERN_DPS)[:3])
            out.append((a, b, c, a + b - c))
        _CACHE[key] = out
    return _CACHE[key]


def _data_lines():
    S = STAR
    return [f"  pattern P*: 3 x 3, K = {S['K']}, side = {S['side']}, uniform boundary,",
            f"    k^b = {[[str(v) for v in r] for r in S['kb']]} (rows p = 1, 2; q = 1, 2),",
            f"    k^d = {[[str(v) for v in r] for r in S['kd']]}"]


def _three_states():
    from numeric.slits.loop import Loop
    from numeric.slits.slit import Slit

    lines = _data_lines()
    sides = star_loop_sides()
    for i, (a, b, c, d) in enumerate(sides, 1):
        lines.append(f"  slit {i}: a, b, c, d = " + ", ".join(
            f"{float(v):.15f}" for v in (a, b, c, d)) + "  (45-digit rationals, d = a + b - c)")
    loop = Loop([Slit(*s, K=STAR["K"]) for s in sides])
    try:
        cert = loop.compatible_states(certify=True, digits=BALL_DIGITS)
    except ValueError as exc:
        return failed("ball arithmetic", *lines, f"  not certified: {exc}")
    c_r = cert.certificate["c_r"]
    lines.append(f"  c_r = {c_r.str(20, radius=True)}")
    for r in cert.certificate["roots"]:
        lines.append(f"  root x = {r['x'].str(BALL_DIGITS, radius=True)}: {r['how']}")
    boxes = cert.certificate["boxes"]
    lines.append(f"  the rest of [-1, c_r]: {len(boxes)} boxes, each excluded by interval "
                 "arithmetic; convexity lemma used: "
                 f"{'no' if cert.certificate['lemma'] is None else cert.certificate['lemma']}")
    if len(cert) != 3 or cert.certificate["lemma"] is not None:
        return failed("ball arithmetic", *lines, f"  {len(cert)} certified states, not three")
    return proved("certified enclosure (python-flint arb): interval Newton + exclusion of every "
                  "other box of [-1, c_r]", *lines)


def _three_states_pattern():
    import mpmath

    from numeric.slits.loop import Loop
    from numeric.slits.slit import Slit

    lines = _data_lines()
    tess = star_pattern()
    lines.append(f"  pattern equations solved at {PATTERN_DPS} digits: residual "
                 f"{mpmath.nstr(tess.residual, 3)}")
    sides = star_loop_sides()
    loop60 = tess.loop(dps=PATTERN_DPS)
    with working(PATTERN_DPS) as ctx:
        dev = max(abs(ctx.mpf(v) - ctx.mpf(q.numerator) / q.denominator)
                  for s, qs in zip(loop60.slits, sides)
                  for v, q in zip(s.values(PATTERN_DPS)[:4], qs))
    lines.append(f"  max |side(P*) - side(rational loop)| = {mpmath.nstr(dev, 3)}")
    cert = Loop([Slit(*s, K=STAR["K"]) for s in sides]).compatible_states(
        certify=True, digits=BALL_DIGITS)
    worst, inside = 0.0, []
    for ball in cert:
        x = ball.mid().str(35, radius=False)
        cfg = tess.deploy(x, dps=40)
        g = max(float(r) for r in cfg.residuals) if len(cfg.residuals) else 0.0
        worst = max(worst, g)
        lines.append(f"  deployed at x = {float(ball.mid()):.15f} (40 digits): largest hinge gap "
                     f"{g:.2g} (a length)")
    for a, b in zip(cert, list(cert)[1:]):
        mid = (float(a.mid()) + float(b.mid())) / 2
        inside.append(float(tess.deploy(mid).max_residual))
    lines.append(f"  between consecutive states the largest gap is at least {min(inside):.3g} "
                 "(float64): three separate states")
    fl = [float(v) for v in tess.compatible_states(n_grid=400)]
    lines.append(f"  float64 Tessellation.compatible_states (deploy and audit every hinge): "
                 f"{[round(v, 12) for v in fl]}")
    ok = (dev < 1e-44 and worst < 1e-30 and min(inside) > 1e-4 and len(fl) == 3
          and all(abs(f - float(b.mid())) < 1e-10 for f, b in zip(fl, cert)))
    if not ok:
        return failed("numeric", *lines)
    return checked(f"numeric: the pattern solved at {PATTERN_DPS} digits, deployed at "
                   f"40 digits at the three certified states (a double root or a side change "
                   f"of 1e-45 cannot move a simple certified root out of its ball)", *lines)


def _state_count():
    from numeric.tools.sweep_search import search_states, three_state_records

    res = search_states(SEARCH["n"], seed=SEARCH["seed"], workers=0, progress=False)
    counts = {}
    for r in res:
        k = "not built" if r["states"] is None else len(r["states"])
        counts[k] = counts.get(k, 0) + 1
    hits = three_state_records(res)
    lines = [f"  samples 0 .. {SEARCH['n'] - 1} of seed {SEARCH['seed']} (K = -1, side*sqrt(-K) "
             "in [0.5, 4], cut ratios in [0.15, 0.85], half with a random boundary):",
             "  states per pattern: " + ", ".join(f"{k}: {v}" for k, v in
                                                 sorted(counts.items(), key=str))]
    for r in hits:
        lines.append(f"  sample {r['sample']}: {[round(x, 6) for x in r['states']]}, audited "
                     f"(deploy, every hinge) {r['audited']}")
    most = max((len(r["states"]) for r in res if r["states"]), default=0)
    if not hits or not all(r["audited"] for r in hits):
        return failed("numeric", *lines)
    return checked(f"numeric: {SEARCH['n']} random patterns in float64 (sign changes of "
                   f"g(x) - x on 400 points, every three-state pattern audited by deployment);"
                   f" the largest count found is {most}; no argument bounds it", *lines)


_CLAIMS = {
    "hyperbolic.three_states": (
        "eq:sp-comp", (),
        "the loop of the four slits of P* (K = -1, side = 11/3, k^b = [[23/100, 73/100], "
        "[49/100, 19/50]], k^d = [[4/5, 14/25], [77/100, 61/100]]), with its sides as 45-digit "
        "rationals, has exactly three compatible states: g(x) = x has three roots on [-1, c_r] "
        "(Theorem 1 allows two on the sphere)"),
    "hyperbolic.three_states_pattern": (
        "eq:supp-sp-comp", ("hyperbolic.three_states",),
        "the tessellation P* itself has these three compatible states: its slit sides are "
        "those of hyperbolic.three_states to 45 digits, and at each state every hinge of the "
        "deployed panels closes"),
    "hyperbolic.state_count": (
        None, (),
        "among random hyperbolic 3 x 3 tessellations (sqk sweep search) some have three "
        "compatible states; none found has more"),
}


def register(lemma):
    """Register the steps of this module on the lemma ``hyperbolic``, after its own."""
    funcs = {"hyperbolic.three_states": _three_states,
             "hyperbolic.three_states_pattern": _three_states_pattern,
             "hyperbolic.state_count": _state_count}
    for step_id, (equation, cites, claim) in _CLAIMS.items():
        lemma.step(step_id, equation=equation, claim=claim, cites=cites)(funcs[step_id])
