"""``sqk bench``: time per evaluation of the loop function against the digits it achieves.

Modes measured on one fixed, generic 3x3 loop (four non-parallelogram slits on K = 1 with a
second compatible state, so the whole feasible domain [-1, c_r] is exercised):

* ``float64 vector`` -- :class:`numeric.loop.Loop` on a numpy array of 10**6 points
  (time per element);
* ``float64 scalar`` -- one Python float at a time;
* ``mpmath`` at 15, 30, 50, 100, 300 and 1000 digits (``dps``).

"Digits achieved" is ``-log10`` of the worst absolute error (|g| <= 1) on a subset of the
points against the *independent* reference (:mod:`numeric.slits.reference`: the void built from 3D
vectors and its angle measured, chained through the four slits) at ``dps + 20`` digits
(float64 modes: 40 digits).  Timings are wall-clock, best of a few repeats; they are
printed and written to JSON, never asserted.

Optional row groups from other modules are appended when importable: ``numeric.tools.bench_pattern``
and ``numeric.tools.bench_energy``, each exposing ``rows(quick: bool) -> list[dict]``.

Usage: ``sqk bench [--json FILE] [--quick]`` (default JSON file ``sqk-bench.json``).
"""
from __future__ import annotations

import argparse
import importlib
import json
import math
import os
import platform
import sys
import time

import mpmath
import numpy as np

from numeric.input.precision import result, to_ctx, working
from numeric.slits import reference as _ref

__all__ = ["main", "loop_rows", "machine_info", "BENCH_SLITS", "BENCH_K"]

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


def machine_info():
    """CPU model, cores and library versions (for the table header and JSON)."""
    cpu = platform.processor() or "unknown"
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                if line.lower().startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    try:
        import sympy
        sympy_version = sympy.__version__
    except ImportError:  # pragma: no cover
        sympy_version = None
    return {
        "cpu": cpu,
        "cores": os.cpu_count(),
        "platform": platform.platform(),
        "python": platform.python_version(),
        "numpy": np.__version__,
        "mpmath": mpmath.__version__,
        "mpmath_backend": mpmath.libmp.BACKEND,
        "sympy": sympy_version,
    }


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


def _time(fn, min_seconds, max_repeats=5):
    """Best wall time of ``fn()`` over repeats lasting at least ``min_seconds`` in total."""
    best, total, k = math.inf, 0.0, 0
    while k < max_repeats and (k == 0 or total < min_seconds):
        t0 = time.perf_counter()
        fn()
        dt = time.perf_counter() - t0
        best, total, k = min(best, dt), total + dt, k + 1
    return best


def loop_rows(quick=False, progress=None):
    """The loop-function benchmark: one dict per mode."""
    loop = _loop()
    cr = float(loop.domain()[1])
    rows = []
    n_vec = 10_000 if quick else 1_000_000
    n_check = 6 if quick else 24
    xs_vec = _points(cr, n_vec)
    check_idx = np.linspace(0, n_vec - 1, n_check).astype(int)
    xs_check = [float(xs_vec[i]) for i in check_idx]

    out = {}
    t = _time(lambda: out.__setitem__("v", loop(xs_vec)), 0.2 if quick else 1.0, 3)
    d, di, err = _digits([float(out["v"][i]) for i in check_idx], xs_check, 40, cr)
    rows.append(dict(mode="float64 vector", dps=None, points=n_vec, digits=d,
                     digits_interior=di, max_error=err, seconds_per_eval=t / n_vec,
                     evals_per_second=n_vec / t))
    if progress:
        progress(rows[-1])

    n_sc = 2_000 if quick else 20_000
    xs_sc = [float(v) for v in _points(cr, n_sc)]

    def scalar():
        for x in xs_sc:
            loop(x)
    t = _time(scalar, 0.2 if quick else 1.0, 3)
    vals = [loop(x) for x in xs_check]
    d, di, err = _digits(vals, xs_check, 40, cr)
    rows.append(dict(mode="float64 scalar", dps=None, points=n_sc, digits=d,
                     digits_interior=di, max_error=err, seconds_per_eval=t / n_sc,
                     evals_per_second=n_sc / t))
    if progress:
        progress(rows[-1])

    for dps in (QUICK_MP_DIGITS if quick else MP_DIGITS):
        # fewer points at high precision; time budget ~0.5-2 s per mode
        n_mp = max(20, int((200 if quick else 2000) / (1 + dps / 30)))
        xs_mp = [float(v) for v in _points(cr, n_mp)]

        def mp_eval(xs=xs_mp, dps=dps):
            for x in xs:
                loop(x, dps=dps)
        t = _time(mp_eval, 0.1 if quick else 1.0, 2 if quick else 3)
        nd = 3 if dps >= 300 else (4 if quick else 8)
        sub = [xs_check[i] for i in np.linspace(0, len(xs_check) - 1, nd).astype(int)]
        vals = [loop(x, dps=dps) for x in sub]
        d, di, err = _digits(vals, sub, dps + 20, cr)
        rows.append(dict(mode="mpmath", dps=dps, points=n_mp, digits=d, digits_interior=di,
                         max_error=err, seconds_per_eval=t / n_mp,
                         evals_per_second=n_mp / t))
        if progress:
            progress(rows[-1])
    meta = {"c_r": cr, "compatible_states": [float(v) for v in loop.compatible_states()],
            "check_points": len(xs_check),
            "closest_to_c_r": float(cr - max(xs_check))}
    return rows, meta


def _fmt_time(s):
    if s is None:
        return "-"
    for unit, scale in (("s", 1.0), ("ms", 1e-3), ("us", 1e-6), ("ns", 1e-9)):
        if s >= scale:
            return f"{s / scale:.3g} {unit}"
    return f"{s:.3g} s"


def format_loop_table(rows):
    head = f"{'mode':16s} {'dps':>5s} {'points':>8s} {'digits':>7s} {'interior':>8s} " \
           f"{'max error':>10s} {'time/eval':>10s} {'evals/s':>11s}"
    lines = [head, "-" * len(head)]
    for r in rows:
        req = "f64" if r["dps"] is None else str(r["dps"])
        lines.append(f"{r['mode']:16s} {req:>5s} {r['points']:8d} {r['digits']:7.1f} "
                     f"{r['digits_interior']:8.1f} {r['max_error']:>10s} "
                     f"{_fmt_time(r['seconds_per_eval']):>10s} {r['evals_per_second']:11.4g}")
    return "\n".join(lines)


def format_generic_table(rows):
    """A table of arbitrary dict rows (columns = union of keys, in first-seen order)."""
    if not rows:
        return "(no rows)"
    cols = []
    for r in rows:
        for k in r:
            if k not in cols:
                cols.append(k)

    def cell(v):
        if v is None:
            return "-"
        if isinstance(v, float):
            return f"{v:.4g}"
        return str(v)
    cells = [[cell(r.get(c)) for c in cols] for r in rows]
    widths = [max(len(c), *(len(row[i]) for row in cells)) for i, c in enumerate(cols)]
    lines = [" ".join(c.rjust(w) for c, w in zip(cols, widths)),
             " ".join("-" * w for w in widths)]
    lines += [" ".join(v.rjust(w) for v, w in zip(row, widths)) for row in cells]
    return "\n".join(lines)


def _jsonable(v):
    if isinstance(v, dict):
        return {k: _jsonable(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_jsonable(x) for x in v]
    if isinstance(v, (np.floating, np.integer)):
        return v.item()
    if isinstance(v, float) and not math.isfinite(v):
        return str(v)
    if hasattr(v, "_mpf_"):
        return float(v)
    return v


OPTIONAL_GROUPS = (("pattern", "numeric.tools.bench_pattern"), ("energy", "numeric.tools.bench_energy"))


def _parser():
    p = argparse.ArgumentParser(prog="sqk bench", description=__doc__.split("\n\n")[0])
    p.add_argument("--json", metavar="FILE", default="sqk-bench.json",
                   help="JSON output file (default sqk-bench.json)")
    p.add_argument("--quick", action="store_true", help="fast smoke run (fewer points and digits)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    return p


def main(argv=None):
    args = _parser().parse_args(argv)
    info = machine_info()
    print("sqk bench" + (" --quick" if args.quick else ""))
    print(f"machine: {info['cpu']} ({info['cores']} cores), {info['platform']}")
    print(f"python {info['python']}, numpy {info['numpy']}, mpmath {info['mpmath']} "
          f"(backend {info['mpmath_backend']}), sympy {info['sympy']}")
    total = 2 + len(QUICK_MP_DIGITS if args.quick else MP_DIGITS)
    bar = None
    if not args.no_progress and sys.stderr.isatty():
        try:
            from tqdm import tqdm
            bar = tqdm(total=total, desc="loop modes", file=sys.stderr, leave=False)
        except ImportError:  # pragma: no cover
            bar = None

    def progress(row):
        if bar is not None:
            bar.update(1)
            bar.set_postfix_str(row["mode"] + ("" if row["dps"] is None else f" {row['dps']}"))

    try:
        rows, meta = loop_rows(args.quick, progress)
    finally:
        if bar is not None:
            bar.close()
    print(f"\nloop function g = g1 o g2 o g3 o g4 (eq:sp-comp), K = {BENCH_K}, slits {BENCH_SLITS}")
    print(f"domain [-1, c_r = {meta['c_r']:.12g}], compatible states {meta['compatible_states']}")
    print("digits: -log10(worst |error|) vs numeric.slits.reference (3D vectors) at dps + 20 "
          f"(float64: 40) on {meta['check_points']} points clustered at both ends "
          f"(closest to c_r: {meta['closest_to_c_r']:.1e});")
    print(f"interior: the same without points within {CORNER:g} (relative) of c_r, where g has "
          "a square-root branch point\n")
    print(format_loop_table(rows))
    report = {"machine": info, "quick": args.quick, "loop": {"meta": meta, "rows": rows}}
    for name, module in OPTIONAL_GROUPS:
        try:
            mod = importlib.import_module(module)
        except ImportError:
            print(f"\n[{name}] {module} not available")
            report[name] = None
            continue
        try:
            extra = list(mod.rows(args.quick))
        except Exception as exc:  # noqa: BLE001 -- another module's failure is reported, not fatal
            print(f"\n[{name}] {module}.rows failed: {type(exc).__name__}: {exc}")
            report[name] = {"error": f"{type(exc).__name__}: {exc}"}
            continue
        print(f"\n[{name}] {module}")
        print(format_generic_table(extra))
        report[name] = extra
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(_jsonable(report), fh, indent=2)
        print(f"\nwrote {args.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
