"""``sqk energy``: elastic energy along the deployment path (SM Sec. VI, main-text Fig. 3).

Example (Fig. 3(a) / Fig. S6)::

    sqk energy --M 5 --N 5 --side pi/3 --K 1,0.7,0.4,0 --kb 0.4 --steps 40 \\
               --model multispring --csv out.csv --json out.json --png out.png

One curve per value of ``--K`` (and per ``--design`` value: patterns designed to be
compatible at cos(omega*), Fig. S7).  Prints the curve(s), writes CSV (one row per state),
JSON (records with the exported configurations) and a PNG plot (matplotlib Agg).
All numbers are parsed by :mod:`numeric.input.parse` (safe grammar: ``pi/3``, ``1/sqrt(2)``).
"""
from __future__ import annotations

import argparse
import csv
import json
import math
import sys
import time

from numeric.input.parse import ExpressionError, parse_list, parse_number

__all__ = ["main", "build_parser", "compute_curves"]


def build_parser():
    p = argparse.ArgumentParser(prog="sqk energy", description=__doc__.split("\n")[0])
    p.add_argument("--M", type=int, default=5, help="panel columns (>= 3)")
    p.add_argument("--N", type=int, default=5, help="panel rows (>= 3)")
    p.add_argument("--side", default="pi/3", help="side length of the square (expression)")
    p.add_argument("--K", default="1", help="Gaussian curvature(s), comma-separated")
    p.add_argument("--kb", default="0.4", help="cut ratio k^b")
    p.add_argument("--kd", default=None, help="cut ratio k^d (default: = kb)")
    p.add_argument("--design", default=None,
                   help="comma-separated cos(omega*): design patterns compatible there (Fig. S7)")
    p.add_argument("--steps", type=int, default=40, help="number of cos(omega) steps on [-1, 1]")
    p.add_argument("--model", default="multispring", choices=["multispring", "single-spring"])
    p.add_argument("--dps", type=int, default=None, help="mpmath digits for the polish")
    p.add_argument("--csv", default=None, help="write the curves to this CSV file")
    p.add_argument("--json", default=None, help="write records and configurations to JSON")
    p.add_argument("--png", default=None, help="plot the curves to this PNG file")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    return p


def _label(curve):
    lab = f"K = {curve['K']:g}"
    if curve.get("cos_omega_star") is not None:
        lab += f", cos w* = {curve['cos_omega_star']:.4g}"
    return lab


def compute_curves(M, N, side, Ks, kb, kd, steps, model="multispring", dps=None,
                   designs=None, progress=True):
    """Energy curves for the requested patterns; a list of dicts with the records."""
    from numeric.patterns.energy import energy_path
    from numeric.patterns.pattern import Tessellation

    cos_list = [-1.0 + 2.0 * i / steps for i in range(steps + 1)]
    jobs = []
    for K in Ks:
        if designs:
            for cs in designs:
                jobs.append((K, cs))
        else:
            jobs.append((K, None))
    curves = []
    for K, cs in jobs:
        tess = Tessellation.square(M, N, side, K, kb=kb, kd=kd)
        if cs is not None and cs < 1:
            tess = tess.design(cs).tess
        bar = None
        cb = None
        if progress:
            try:
                from tqdm import tqdm

                bar = tqdm(total=2.0, delay=1.0, leave=False, file=sys.stderr,
                           desc=f"K={K:g}" + ("" if cs is None else f" w*={cs:.3g}"),
                           bar_format="{l_bar}{bar}| {elapsed}")
                last = [-1.0]

                def cb(c, bar=bar, last=last):
                    bar.update(max(0.0, c - last[0]))
                    last[0] = c
            except ImportError:  # pragma: no cover - tqdm is a dependency
                bar = None
        t0 = time.perf_counter()
        recs = energy_path(tess, cos_list, model=model, dps=dps, progress=cb)
        elapsed = time.perf_counter() - t0
        if bar is not None:
            bar.close()
        curves.append(dict(K=float(K), kb=kb, kd=kd if kd is not None else kb,
                           cos_omega_star=cs, model=model, dps=dps, seconds=elapsed, records=recs,
                           M=M, N=N, side=float(side)))
    return curves


def _text(x, dps):
    """All digits of a record number: repr of a float, ``dps`` digits of an mpmath value
    (str() would round it to the global mpmath precision)."""
    if hasattr(x, "_mpf_"):
        import mpmath

        return mpmath.nstr(x, dps or 15)
    return repr(float(x))


def _write_csv(path, curves):
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["K", "cos_omega_star", "cos_omega", "energy", "constraint_residual",
                    "stationarity", "multiplier"])
        for c in curves:
            for r in c["records"]:
                w.writerow([c["K"], "" if c["cos_omega_star"] is None else c["cos_omega_star"],
                            repr(float(r.cos_omega))]
                           + [_text(v, c.get("dps")) for v in (r.energy, r.constraint_residual,
                                                              r.stationarity, r.multiplier)])


def _write_json(path, curves):
    doc = {"curves": []}
    for c in curves:
        recs = []
        for r in c["records"]:
            d = r.as_dict()
            if r.configuration is not None:
                d["configuration"] = json.loads(r.configuration.to_json())
            recs.append(d)
        doc["curves"].append({k: v for k, v in c.items() if k != "records"} | {"records": recs})
    with open(path, "w") as fh:
        json.dump(doc, fh)


def _plot(path, curves):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5, 3.6))
    for c in curves:
        xs = [float(r.cos_omega) for r in c["records"]]
        ys = [float(r.energy) for r in c["records"]]
        ax.plot(xs, ys, marker="o", ms=2.5, label=_label(c))
    ax.set_xlabel(r"$\cos\omega$")
    ax.set_ylabel("E" if curves and curves[0]["model"] == "multispring" else r"$E_S$")
    ax.set_xlim(-1, 1)
    ax.legend(fontsize=8)
    c0 = curves[0] if curves else {}
    ax.set_title(f"{c0.get('M')}x{c0.get('N')} {c0.get('model', '')}, side {c0.get('side', 0):.4g}",
                 fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=150)
    plt.close(fig)


def main(argv=None):
    args = build_parser().parse_args(argv)
    try:
        side = parse_number(args.side)
        Ks = parse_list(args.K)
        kb = parse_number(args.kb)
        kd = parse_number(args.kd) if args.kd is not None else None
        designs = parse_list(args.design) if args.design else None
    except ExpressionError as exc:
        print(f"sqk energy: {exc}", file=sys.stderr)
        return 2
    if args.steps < 1:
        print("sqk energy: --steps must be >= 1", file=sys.stderr)
        return 2
    bad = [cs for cs in designs or () if not -1 < cs <= 1]
    if bad:
        print(f"sqk energy: --design values cos(omega*) must lie in (-1, 1], got {bad[0]:g}",
              file=sys.stderr)
        return 2
    from numeric.patterns.energy import ConvergenceError

    try:
        curves = compute_curves(args.M, args.N, side, Ks, kb, kd, args.steps, args.model,
                                args.dps, designs, progress=not args.no_progress)
    except ValueError as exc:
        print(f"sqk energy: {exc}", file=sys.stderr)
        return 2
    except ConvergenceError as exc:
        print(f"sqk energy: the energy minimisation did not converge: {exc}", file=sys.stderr)
        return 1
    header = "cos_omega  " + "  ".join(f"{_label(c):>22s}" for c in curves)
    print(header)
    n = len(curves[0]["records"])
    for i in range(n):
        row = f"{float(curves[0]['records'][i].cos_omega):+9.4f}  "
        row += "  ".join(f"{float(c['records'][i].energy):22.6e}" for c in curves)
        print(row)
    for c in curves:
        # the barrier lies between the two compatible states: up to cos(omega*) if designed
        top = c["cos_omega_star"] if c["cos_omega_star"] is not None else 1.0
        Es = [float(r.energy) if float(r.cos_omega) <= top + 1e-12 else -math.inf
              for r in c["records"]]
        imax = max(range(len(Es)), key=Es.__getitem__)
        print(f"# {_label(c)}: barrier {Es[imax]:.6e} at cos(omega) = "
              f"{float(c['records'][imax].cos_omega):+.4f}; {c['seconds']:.2f} s")
    if args.csv:
        _write_csv(args.csv, curves)
    if args.json:
        _write_json(args.json, curves)
    if args.png:
        _plot(args.png, curves)
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
