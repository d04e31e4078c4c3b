"""``sqk check``: every closed form, computed three independent ways, at ``--dps`` digits.

For each formula of the paper the command evaluates, at ``--samples`` random slits or loops
(corners included: K = 0 and K -> 0, K near its bound (a+b) sqrt(K) -> pi, thin and
nearly compact voids, nearly coincident foci, very short and long sides, kites, Moebius
slits; see :mod:`numeric.tools.samples`),

(i)   ``sym``: the SymPy closed form of :mod:`sqk_symbolic` evaluated by a compiled tree walk
      in a private context with generous guard digits (plus the cancellation it incurs at
      small scaled lengths and near the compact state);
(ii)  ``ref``: the independent reference :mod:`numeric.slits.reference` (3D vectors on the
      sphere, angles measured), with derivatives by ``mpmath.diff`` at high precision
      (one-sided at the compact end of the domain);
(iii) ``num``: the numeric layer (:class:`numeric.slits.slit.Slit`, :class:`numeric.slits.loop.Loop`,
      :func:`numeric.slits.mobius.mobius_loop`) at ``dps`` digits.

It prints, per formula label, the number of samples, the worst relative error of each pair
and the digits agreeing (``-log10`` of the worst error; quantities that are cosines are
compared with the scale ``max(|value|, 1)``), and exits non-zero when any row agrees to fewer
than ``dps - 5`` digits (``--min-digits``).  Formulas whose module is not present print a
"not available" row.

Closed-form limits at the compact states (``x = 1`` for one slit, ``x = -1`` for a loop)
are 0/0 in the printed formulas; there ``sym`` is the exact limit returned by
:mod:`sqk_symbolic.loop` for exact input (the binary floats as rationals), evaluated by SymPy
``evalf``; the loop slope uses ``g'(-1) = prod(-gbar_i'(1))``.

A second group of rows evaluates the paper's *printed* formulas in the angles (the
transcription ``sqk_symbolic.slit.PRINTED``: eq:supp-sp-dAlpha-dGamma, eq:supp-sp-dBeta-dDelta,
eq:supp-sp-dBeta-dAlpha, eq:supp-sp-dg, eq:sp-dfi, eq:kgbar with eq:supp-sp-ddg,
eq:supp-sp-id with eq:supp-tanSalpha2, eq:supp-sp-id-2 with eq:supp-sp-dS_alpha/-gamma) at the
angles *measured* on the reference void, against ``mpmath.diff`` of the measured angles.

At K = 0 the spherical closed forms (scaled lengths) are 0/0: those samples are counted in
the ``skip`` column (the numeric layer and the reference are still compared there).

The command line is :mod:`numeric.tools.check_cli` (``sqk check [--dps N] [--samples M]
[--seed S] [--json FILE] [--min-digits D]``).  The rows are built in
:mod:`numeric.tools.check_rows` (closed forms) and :mod:`numeric.tools.check_printed` (printed
formulas), from the three sources of :mod:`numeric.tools.check_sym` (i) and
:mod:`numeric.tools.check_refs` (ii, iii); the closed forms are evaluated by the tree walker of
:mod:`numeric.tools.check_expr` (no generated source, no ``exec``).
"""
from __future__ import annotations

import time

from numeric.input.precision import check_dps
from numeric.tools import samples as _samples_mod
from numeric.tools.check_expr import compile_expr
from numeric.tools.check_printed import PRINTED_ROWS, printed_rows
from numeric.tools.check_refs import ref_loop, ref_slit
from numeric.tools.check_rows import (angles_row, loop_row, mobius_row, mobius_slit_row,
                                      roots_row, slit_row, tf_row)
from numeric.tools.check_table import PAIRS, Row, format_table, rows_json

__all__ = ["run_checks", "format_table", "rows_json", "Row", "PAIRS", "FORMULAS", "ref_slit",
           "ref_loop", "compile_expr"]


FORMULAS = [
    ("sp-cos-1", "gbar(x) = cos(beta)"),
    ("eq:supp-sp-cos-2", "Slit.angles (alpha, beta, gamma, delta)"),
    ("eq:supp-sp-dg", "gbar'(x)"),
    ("eq:supp-sp-ddg", "gbar''(x)"),
    ("eq:supp-sp-ddgp", "gbar'' in the ellipse (t^f) form"),
    ("limit gbar'(1)", "compact state x = 1: gbar'"),
    ("limit gbar''(1)", "compact state x = 1: gbar''"),
    ("eq:supp-sp-gi/eq:sp-comp", "loop function g = g1 o g2 o g3 o g4"),
    ("eq:supp-sp-dgi", "loop derivative g' = prod g_i'"),
    ("eq:supp-sp-ddgi", "loop second derivative g''"),
    ("limit g'(-1)", "compact state x = -1: loop g'"),
    ("eq:sp-gei-para", "one Moebius slit g^e_i(y) = gbar(-y; a, b, a, b)"),
    ("eq:sp-para-loop", "Moebius loop g^e (a=c, b=d)"),
    ("eq:sp-comp", "Loop.compatible_states: g(x*) = x*"),
] + list(PRINTED_ROWS)


def _samples(n, seed):
    S = _samples_mod
    # exact ends x_lo / c_r excluded: gbar' is infinite there and the measured void degenerate
    xk = [k for k in S.X_KINDS if k != "lower"]
    pts = S.random_slit_points(n, seed, x_kinds=xk)
    # every slit also at its compact state (the limits) -- cheap and a real corner
    compact = [S.SlitPoint(p.slit, 1.0, p.slit.tag + "/x-compact") for p in pts if p.x != 1]
    nl = max(3, n // 2)
    lpts = S.random_loop_points(nl, seed, x_kinds=xk)
    lcompact = [S.LoopPoint(p.loop, -1.0, p.loop.tag + "/x-compact") for p in lpts if p.x != -1]
    mpts = S.random_loop_points(max(3, n // 2), seed + 1, mobius=True, x_kinds=xk)
    # exact limits cost ~1 s of SymPy each: a few compact samples suffice
    loops = [p.loop for p in lpts] + S.random_compatible_loops(max(1, n // 5), seed)
    return pts + compact[: max(1, n // 8)], lpts + lcompact[: 1 if n < 10 else 2], mpts, loops


def run_checks(dps=30, samples=20, seed=0, progress=None):
    """Evaluate every row of :data:`FORMULAS` at ``dps`` digits on ``samples`` seeded random
    slits (about half as many loops and Moebius loops, plus compatible loops); returns the
    list of :class:`Row` in that order.  ``progress(i, n, row)`` is called after each row
    (``i`` of ``n`` row groups).  Raises ``ValueError`` for a bad ``dps``, ``samples`` or
    ``seed``."""
    check_dps(dps)
    if isinstance(samples, bool) or not isinstance(samples, int) or samples < 1:
        raise ValueError(f"samples must be an integer >= 1, got {samples!r}")
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise ValueError(f"seed must be an integer >= 0, got {seed!r}")
    if progress is not None and not callable(progress):
        raise ValueError("progress must be None or a callable progress(i, n, row)")
    pts, lpts, mpts, loops = _samples(samples, seed)
    W = dict(FORMULAS)
    makers = [
        lambda: slit_row("sp-cos-1", W["sp-cos-1"], 0, pts, dps, compact=False),
        lambda: angles_row(pts, dps),
        lambda: slit_row("eq:supp-sp-dg", W["eq:supp-sp-dg"], 1, pts, dps, compact=False),
        lambda: slit_row("eq:supp-sp-ddg", W["eq:supp-sp-ddg"], 2, pts, dps, compact=False),
        lambda: tf_row(pts, dps),
        lambda: slit_row("limit gbar'(1)", W["limit gbar'(1)"], 1, pts, dps, compact=True),
        lambda: slit_row("limit gbar''(1)", W["limit gbar''(1)"], 2, pts, dps, compact=True),
        lambda: loop_row("eq:supp-sp-gi/eq:sp-comp", W["eq:supp-sp-gi/eq:sp-comp"], 0, lpts,
                         dps, compact=False),
        lambda: loop_row("eq:supp-sp-dgi", W["eq:supp-sp-dgi"], 1, lpts, dps, compact=False),
        lambda: loop_row("eq:supp-sp-ddgi", W["eq:supp-sp-ddgi"], 2, lpts, dps, compact=False),
        lambda: loop_row("limit g'(-1)", W["limit g'(-1)"], 1, lpts, dps, compact=True),
        lambda: mobius_slit_row(mpts, dps),
        lambda: mobius_row(mpts, dps),
        lambda: roots_row(loops, dps),
        lambda: printed_rows(pts, dps),
    ]
    rows = []
    for i, make in enumerate(makers):
        t0 = time.perf_counter()
        made = make()
        made = made if isinstance(made, list) else [made]
        for row in made:
            row.seconds = (time.perf_counter() - t0) / len(made)
            rows.append(row)
            if progress:
                progress(i + 1, len(makers), row)
    return rows
