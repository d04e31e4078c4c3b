"""``sqk bench``: time per evaluation of the loop function against the digits it achieves,
plus the pattern and energy benchmarks; :func:`collect` measures, :func:`format_report`
prints (the command line is :mod:`numeric.tools.bench_cli`).

Loop modes, on one fixed, generic 3x3 loop (four non-parallelogram slits on K = 1 with a
second compatible state, so the whole feasible domain [-1, c_r] is exercised; eq:sp-comp):

* ``float64 vector`` -- :class:`numeric.slits.loop.Loop` on a numpy array of 10**6 points
  (quick: 10**4), time per element;
* ``float64 scalar`` -- one Python float at a time;
* ``mpmath`` at 15, 30, 50, 100, 300 and 1000 digits (``dps``; quick: 15 and 50);
* ``arb certified`` at 15, 50, 300 and 1000 digits (quick: 15 and 50) --
  :meth:`numeric.slits.loop.Loop.enclose`: one certified ball per point (python-flint Arb,
  adaptive precision), time per ball; its "digits" are ``-log10`` of the worst relative
  radius achieved (radius / max(|g|, 10^-digits)), a proved bound, not an error measured
  against the reference (``max error`` shows the worst radius).

"Digits achieved" is ``-log10`` of the worst absolute error (|g| <= 1) on a subset of the
points against the *independent* reference (:mod:`numeric.slits.reference`: the void built
from 3D vectors and its angle measured, chained through the four slits) at ``dps + 20``
digits (float64 modes: 40 digits).

Every timing is repeated (5 runs, fewer when a row's time budget is spent, at least 3) with
BLAS pinned to one thread, and reported as the median and the spread ``[min, max]``
(:mod:`numeric.tools.bench_timing`); the report records the machine (CPU, cores, load, BLAS
library and threads, versions).  Timings are printed and returned, never asserted.
The pattern rows come from :mod:`numeric.tools.bench_pattern`, the energy rows from
:mod:`numeric.tools.bench_energy`.
"""
from __future__ import annotations

import math

import mpmath
import numpy as np

from numeric.input.precision import result, to_ctx, working
from numeric.slits import reference as _ref
from numeric.tools import bench_energy, bench_pattern, bench_shape
from numeric.tools.bench_timing import fmt_time, fmt_timing, machine_info, per_unit, timed

__all__ = ["collect", "format_report", "loop_rows", "machine_info", "format_loop_table",
           "format_generic_table", "BENCH_SLITS", "BENCH_K", "MP_DIGITS", "QUICK_MP_DIGITS",
           "CERT_DIGITS", "QUICK_CERT_DIGITS", "certified_rows", "CORNER", "OPTIONAL_GROUPS"]

#: The benchmark loop (slits C1..C4 as (a, b, c, d), a + b = c + d exactly in binary).
#: Each slit is a perturbed parallelogram; the loop has the compatible states -1 and one
#: deployed state inside [-1, c_r] (printed with the table).
BENCH_SLITS = (
    (0.5, 0.375, 0.4375, 0.4375),
    (0.625, 0.25, 0.59375, 0.28125),
    (0.4375, 0.5, 0.46875, 0.46875),
    (0.5625, 0.3125, 0.53125, 0.34375),
)
BENCH_K = 1.0

MP_DIGITS = (15, 30, 50, 100, 300, 1000)
QUICK_MP_DIGITS = (15, 50)
CERT_DIGITS = (15, 50, 300, 1000)
QUICK_CERT_DIGITS = (15, 50)


def _loop():
    from numeric.slits.loop import Loop
    from numeric.slits.slit import Slit
    return Loop([Slit(*s, K=BENCH_K) for s in BENCH_SLITS])


def _points(cr, n):
    """n points spread over [-1, c_r], denser near both ends (the corners of the domain)."""
    s = (np.arange(n) + 0.5) / n
    s = 0.5 - 0.5 * np.cos(np.pi * s)  # Chebyshev-like clustering at both ends
    return -1.0 + (cr + 1.0) * s


def _reference_loop(x, dps):
    """g(x) from numeric.slits.reference (3D vectors), chained x -> g4 -> g3 -> g2 -> g1."""
    with working(dps) as ctx:
        y = to_ctx(ctx, x)
        for s in reversed(BENCH_SLITS):
            if y == -1:
                break  # compact state: g_i(-1) = -1 exactly
            y = to_ctx(ctx, _ref.reference_gbar(*s, BENCH_K, -y, dps=dps + 10))
        return result(y, dps)


#: Points closer than this (relative to the domain length) to c_r are "corner" points:
#: there g has a square-root branch point and float64 loses digits like eps/sqrt(c_r - x).
CORNER = 1e-6


def _digits(values, xs, ref_dps, cr):
    """Digits achieved: -log10 of the worst absolute error (|g| <= 1) against the reference,
    over all points and over the points at least CORNER (relative) away from c_r.
    Returns (digits_all, digits_interior, worst error as text)."""
    worst = {"all": mpmath.mpf(0), "interior": mpmath.mpf(0)}
    for v, x in zip(values, xs):
        r = _reference_loop(x, ref_dps)
        with working(ref_dps) as ctx:
            e = result(abs(to_ctx(ctx, v) - to_ctx(ctx, r)), 20)
        worst["all"] = max(worst["all"], e)
        if (cr - x) >= CORNER * (cr + 1):
            worst["interior"] = max(worst["interior"], e)

    def dig(e):
        return float(ref_dps) if e == 0 else -float(mpmath.log10(e))
    return dig(worst["all"]), dig(worst["interior"]), mpmath.nstr(worst["all"], 3)



def _mode_row(mode, dps, n, stats, digits):
    d, di, err = digits
    per = per_unit(stats, n)
    return dict(mode=mode, dps=dps, points=n, digits=d, digits_interior=di, max_error=err,
                median=per["median"], spread=per["spread"], repeats=per["repeats"],
                cpu_median=per["cpu_median"], evals_per_second=n / stats["median"])


def loop_rows(quick=False, progress=None):
    """The loop-function benchmark: ``(rows, meta)``, one row per mode with the time per
    evaluation (``median``, ``spread = [min, max]`` seconds, ``repeats``), the digits achieved
    (all points / interior) and ``evals_per_second`` (from the median); ``progress(row)`` is
    called after each mode."""
    loop = _loop()
    cr = float(loop.domain()[1])
    rows = []
    n_vec = 10_000 if quick else 1_000_000
    n_check = 6 if quick else 24
    xs_vec = _points(cr, n_vec)
    check_idx = np.linspace(0, n_vec - 1, n_check).astype(int)
    xs_check = [float(xs_vec[i]) for i in check_idx]
    repeats, budget = (3, 0.5) if quick else (5, 5.0)

    loop(xs_vec[:100])  # warm-up (imports, first-call caches), untimed
    st, vals = timed(lambda: loop(xs_vec), repeats, budget)
    dig = _digits([float(vals[i]) for i in check_idx], xs_check, 40, cr)
    rows.append(_mode_row("float64 vector", None, n_vec, st, dig))
    if progress:
        progress(rows[-1])

    n_sc = 2_000 if quick else 20_000
    xs_sc = [float(v) for v in _points(cr, n_sc)]
    st, _ = timed(lambda: [loop(x) for x in xs_sc], repeats, budget)
    dig = _digits([loop(x) for x in xs_check], xs_check, 40, cr)
    rows.append(_mode_row("float64 scalar", None, n_sc, st, dig))
    if progress:
        progress(rows[-1])

    for dps in (QUICK_MP_DIGITS if quick else MP_DIGITS):
        # fewer points at high precision: about 0.1-1 s per run
        n_mp = max(20, int((200 if quick else 2000) / (1 + dps / 30)))
        xs_mp = [float(v) for v in _points(cr, n_mp)]
        st, _ = timed(lambda xs=xs_mp, dps=dps: [loop(x, dps=dps) for x in xs],
                      repeats, budget)
        nd = 3 if dps >= 300 else (4 if quick else 8)
        sub = [xs_check[i] for i in np.linspace(0, len(xs_check) - 1, nd).astype(int)]
        dig = _digits([loop(x, dps=dps) for x in sub], sub, dps + 20, cr)
        rows.append(_mode_row("mpmath", dps, n_mp, st, dig))
        if progress:
            progress(rows[-1])
    meta = {"c_r": cr, "compatible_states": [float(v) for v in loop.compatible_states()],
            "check_points": len(xs_check),
            "closest_to_c_r": float(cr - max(xs_check))}
    return rows, meta


def _radius_digits(balls, xs, digits, cr):
    """(digits over all points, over the points away from c_r, worst radius as text): digits
    = -log10 of the worst radius / max(|mid|, 10^-digits)."""
    floor = mpmath.mpf(10) ** -digits
    worst = {"all": mpmath.mpf(0), "interior": mpmath.mpf(0)}
    worst_rad = mpmath.mpf(0)
    with mpmath.workdps(30):
        for b, x in zip(balls, xs):
            rad, mid = mpmath.mpf(b.rad()), abs(mpmath.mpf(b.mid()))
            rel = rad / max(mid, floor)
            worst_rad = max(worst_rad, rad)
            worst["all"] = max(worst["all"], rel)
            if (cr - x) >= CORNER * (cr + 1):
                worst["interior"] = max(worst["interior"], rel)

        def dig(e):
            return 2.0 * digits if e == 0 else -float(mpmath.log10(e))
        return dig(worst["all"]), dig(worst["interior"]), mpmath.nstr(worst_rad, 3)


def certified_rows(quick=False, progress=None, repeats=None, budget=None):
    """Certified loop evaluations (:meth:`numeric.slits.loop.Loop.enclose`) at
    ``CERT_DIGITS`` (quick: ``QUICK_CERT_DIGITS``): rows of the loop table, mode
    ``arb certified``; ``digits`` from the radii achieved (:func:`_radius_digits`)."""
    loop = _loop()
    cr = float(loop.domain()[1])
    if repeats is None:
        repeats, budget = (3, 0.5) if quick else (5, 5.0)
    rows = []
    for digits in (QUICK_CERT_DIGITS if quick else CERT_DIGITS):
        n_c = max(50, int((1000 if quick else 10000) / (1 + digits / 30)))
        xs_c = [float(v) for v in _points(cr, n_c)]
        loop.enclose(xs_c[0], digits)  # coefficients and c_r at this precision, untimed
        st, balls = timed(lambda xs=xs_c, d=digits: [loop.enclose(x, d) for x in xs],
                          repeats, budget)
        rows.append(_mode_row("arb certified", digits, n_c, st,
                              _radius_digits(balls, xs_c, digits, cr)))
        if progress:
            progress(rows[-1])
    return rows


def format_loop_table(rows):
    """The loop table: mode, digits (all / interior), worst error, wall time per evaluation
    as median [min-max] x repeats, median process CPU time per evaluation, evaluations per
    second (from the wall median)."""
    head = (f"{'mode':16s} {'dps':>5s} {'points':>8s} {'digits':>7s} {'interior':>8s} "
            f"{'max error':>10s} {'time/eval: median [min-max] xN':>34s} {'cpu/eval':>9s} "
            f"{'evals/s':>10s}")
    lines = [head, "-" * len(head)]
    for r in rows:
        req = "f64" if r["dps"] is None else str(r["dps"])
        lines.append(f"{r['mode']:16s} {req:>5s} {r['points']:8d} {r['digits']:7.1f} "
                     f"{r['digits_interior']:8.1f} {r['max_error']:>10s} "
                     f"{fmt_timing(r):>34s} {fmt_time(r.get('cpu_median')):>9s} "
                     f"{r['evals_per_second']:10.4g}")
    return "\n".join(lines)


def _cell(key, v):
    if v is None:
        return "-"
    if key in ("median", "per_step", "seconds", "cpu_median"):
        return fmt_time(v)
    if isinstance(v, float):
        return f"{v:.4g}"
    if isinstance(v, (list, tuple)) and v and all(isinstance(t, float) for t in v):
        if key == "speedup_range":
            return f"{v[0]:.3g}-{v[-1]:.3g}"
        return "[" + ", ".join(f"{t:.4g}" for t in v) + "]"
    return str(v)


def format_generic_table(rows):
    """A table of dict rows (columns = union of keys, in first-seen order); a timed row's
    ``median``, ``spread``, ``repeats`` are printed as one column ``median [min-max] xN``
    (wall clock) and ``cpu_median`` as ``cpu``."""
    if not rows:
        return "(no rows)"
    cols = []
    for r in rows:
        for k in r:
            if k in ("spread", "repeats"):
                continue
            if k not in cols:
                cols.append(k)
    names = {"median": "median [min-max] xN", "cpu_median": "cpu"}
    cells = [[(fmt_timing(r) if c == "median" and "spread" in r else _cell(c, r.get(c)))
              for c in cols] for r in rows]
    heads = [names.get(c, c) for c in cols]
    widths = [max(len(h), *(len(row[i]) for row in cells)) for i, h in enumerate(heads)]
    lines = [" ".join(h.rjust(w) for h, w in zip(heads, widths)),
             " ".join("-" * w for w in widths)]
    lines += [" ".join(v.rjust(w) for v, w in zip(row, widths)) for row in cells]
    return "\n".join(lines)


def _jsonable(v):
    if isinstance(v, dict):
        return {k: _jsonable(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_jsonable(x) for x in v]
    if isinstance(v, (np.floating, np.integer)):
        v = v.item()
    if isinstance(v, float) and not math.isfinite(v):
        return str(v)
    if hasattr(v, "_mpf_"):
        return float(v)
    return v


#: The row groups after the loop table: (report key, module with ``rows(quick)``).
OPTIONAL_GROUPS = (("pattern", "numeric.tools.bench_pattern"),
                   ("energy", "numeric.tools.bench_energy"),
                   ("shape", "numeric.tools.bench_shape"))
_GROUPS = {"pattern": bench_pattern, "energy": bench_energy, "shape": bench_shape}


def collect(quick=False, progress=None):
    """Run every benchmark and return the whole report (JSON-able): ``machine``
    (:func:`numeric.tools.bench_timing.machine_info`), ``quick``, ``loop`` (``meta``, ``rows``),
    ``pattern`` and ``energy`` (lists of rows; ``{"error": ...}`` if a group raised); the
    certified rows are ``loop["certified"]`` (printed in the loop table).
    ``progress(i, n, label)`` is called after each loop mode and each group."""
    if not isinstance(quick, bool):
        raise ValueError(f"quick must be True or False, got {quick!r}")
    if progress is not None and not callable(progress):
        raise ValueError("progress must be None or a callable progress(i, n, label)")
    n = 2 + len(QUICK_MP_DIGITS if quick else MP_DIGITS) + len(OPTIONAL_GROUPS) + \
        len(QUICK_CERT_DIGITS if quick else CERT_DIGITS)
    done = [0]

    def step(label):
        done[0] += 1
        if progress:
            progress(done[0], n, label)

    report = {"machine": machine_info(), "quick": quick}
    rows, meta = loop_rows(quick, lambda row: step(
        row["mode"] + ("" if row["dps"] is None else f" {row['dps']}")))
    report["loop"] = {"meta": meta, "rows": rows}
    try:
        report["loop"]["certified"] = certified_rows(quick, lambda row: step(
            f"{row['mode']} {row['dps']}"))
    except Exception as exc:  # noqa: BLE001 -- a failing group is reported, not fatal
        report["loop"]["certified"] = {"error": f"{type(exc).__name__}: {exc}"}
    for name, _ in OPTIONAL_GROUPS:
        try:
            report[name] = list(_GROUPS[name].rows(quick))
        except Exception as exc:  # noqa: BLE001 -- a failing group is reported, not fatal
            report[name] = {"error": f"{type(exc).__name__}: {exc}"}
        step(name)
    report["machine"]["load_average_end"] = machine_info()["load_average"]
    return _jsonable(report)


def _machine_lines(info):
    blas = ", ".join(f"{b['library']} {b['version']} ({b['threads']} threads by default)"
                     for b in info.get("blas") or []) or "unknown"
    return [f"machine: {info['cpu']} ({info['cores']} cores), {info['platform']}, "
            f"load average {info.get('load_average')} at the start, "
            f"{info.get('load_average_end')} at the end",
            f"python {info['python']}, numpy {info['numpy']}, scipy {info.get('scipy')}, "
            f"mpmath {info['mpmath']} (backend {info['mpmath_backend']}), sympy {info['sympy']}",
            f"BLAS: {blas}; timed sections: {info.get('timed_blas_threads')}",
            "times: wall clock, median [min-max] over xN repeats, and the median process CPU "
            "time (cpu), which a loaded machine inflates less; never asserted"]


def _certified(report):
    rows = report["loop"].get("certified")
    return rows if isinstance(rows, list) else []


def format_report(report):
    """The text ``sqk bench`` prints for a :func:`collect` report."""
    meta = report["loop"]["meta"]
    lines = ["sqk bench" + (" --quick" if report["quick"] else "")]
    lines += _machine_lines(report["machine"])
    lines += ["", f"loop function g = g1 o g2 o g3 o g4 (eq:sp-comp), K = {BENCH_K}, "
              f"slits {BENCH_SLITS}",
              f"domain [-1, c_r = {meta['c_r']:.12g}], compatible states "
              f"{meta['compatible_states']}",
              "digits: -log10(worst |error|) vs numeric.slits.reference (3D vectors) at dps + 20 "
              f"(float64: 40) on {meta['check_points']} points clustered at both ends "
              f"(closest to c_r: {meta['closest_to_c_r']:.1e});",
              f"interior: the same without points within {CORNER:g} (relative) of c_r, where g "
              "has a square-root branch point", "",
              format_loop_table(report["loop"]["rows"] + _certified(report))]
    if _certified(report):
        lines.append("arb certified: Loop.enclose, a ball proved to contain g(x); digits = "
                     "-log10(worst radius/|g|), max error = worst radius (a bound)")
    elif isinstance(report["loop"].get("certified"), dict):
        lines.append(f"arb certified rows failed: {report['loop']['certified']['error']}")
    notes = {
        "pattern": ["sparse Newton and dense baseline: the same equations from the same start "
                    "(the K = 0 solution); speedup = median dense / median sparse "
                    "(range: min/max over the repeats)",
                    "fit: exponent p of median time ~ unknowns^p over the sizes named (wall "
                    "clock; exponent_cpu: CPU time)"],
        "energy": ["Newton, first steps and SLSQP baseline: the same first steps of the same "
                   "5x5 path; speedup = median SLSQP / median Newton over those steps",
                   "path at size: the same 40-step path on n x n shells (side pi/3, K = 1, "
                   "k = 0.4); fit: exponent p of per-step time ~ unknowns^p (1 = linear)"],
        "shape": ["design_shape from the same compatible start (built once, untimed) with the "
                  "same number of iterations; the rim distance each method reached"],
    }
    for name, module in OPTIONAL_GROUPS:
        extra = report.get(name)
        if extra is None:
            lines.append(f"\n[{name}] {module} not available")
        elif isinstance(extra, dict):
            lines.append(f"\n[{name}] {module}.rows failed: {extra['error']}")
        else:
            lines.append(f"\n[{name}] {module}")
            lines.append(format_generic_table(extra))
            lines += [f"  {n}" for n in notes[name]]
    return "\n".join(lines)
