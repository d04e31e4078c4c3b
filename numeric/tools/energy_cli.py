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

import csv
import json
import math
import sys
import time

from numeric.tools.args import (CommandError, Parser, add_quiet, dps, guard, integer,
                                output_path, progress_bar, real, real_list, with_progress)

__all__ = ["main", "build_parser", "compute_curves"]


EXAMPLES = (
    "sqk energy --M 5 --N 5 --side pi/3 --K 1,0.7,0.4,0 --kb 0.4 --steps 40 --png e.png",
    "sqk energy --M 3 --N 3 --side pi/3 --kb 0.4 --design 0,1/2 --csv e.csv --json e.json",
    "sqk energy --M 3 --N 3 --model single-spring --steps 20",
)


def build_parser(prog="sqk energy"):
    """The argument parser of ``sqk energy``."""
    p = Parser(prog, "Elastic energy along the deployment path cos(omega) = -1 .. 1 (SM Sec. VI, "
               "main-text Fig. 3): one curve per value of --K and per --design value. Prints "
               "the curves and their barriers; writes CSV (one row per state), JSON (records "
               "with the configurations) and a PNG plot when asked. Numbers use the safe "
               "grammar (pi/3, 1/sqrt(2)).", EXAMPLES)
    p.add_argument("--M", type=integer(2, 500), default=5,
                   help="panel columns, 2 to 500 (single-spring: 3; --design: >= 3)")
    p.add_argument("--N", type=integer(2, 500), default=5,
                   help="panel rows, 2 to 500 (single-spring: 3; --design: >= 3)")
    p.add_argument("--side", type=real(0, None, lo_open=True), default="pi/3",
                   help="side length of the square, > 0 with side*sqrt(K) < pi/2")
    p.add_argument("--K", type=real_list(-1e12, 1e12), default="1",
                   help="Gaussian curvature(s), comma-separated: one curve each (K < 0: the "
                        "hyperbolic plane, multispring model)")
    p.add_argument("--kb", type=real_list(0, 1, True, True), default="0.4",
                   help="cut ratio(s) k^b in (0, 1): one number or (M-1)(N-1) comma-separated "
                        "(row by row, as for sqk pattern)")
    p.add_argument("--kd", type=real_list(0, 1, True, True), default=None,
                   help="cut ratio(s) k^d, like --kb (default: the values of --kb)")
    p.add_argument("--design", type=real_list(-1, 1, lo_open=True), default=None,
                   help="comma-separated cos(omega*) in (-1, 1]: design patterns compatible "
                        "there (Fig. S7); 1 keeps the pattern as it is")
    p.add_argument("--steps", type=integer(1, 10000), default=40,
                   help="number of equal cos(omega) steps on [-1, 1], 1 to 10000")
    p.add_argument("--model", default="multispring", choices=["multispring", "single-spring"],
                   help="energy model: multispring (eq:supp-sp-energy) or single-spring (3 x 3)")
    p.add_argument("--dps", type=dps, default=None,
                   help="polish every state with mpmath to this many digits, 1 to 100000 "
                        "(default: float64 only)")
    p.add_argument("--csv", type=output_path, metavar="FILE", help="write the curves as CSV")
    p.add_argument("--json", type=output_path, metavar="FILE",
                   help="write records and configurations as JSON")
    p.add_argument("--png", type=output_path, metavar="FILE", help="plot the curves as PNG")
    add_quiet(p)
    return p


def _label(curve):
    lab = f"K = {curve['K']:g}"
    if curve.get("cos_omega_star") is not None:
        lab += f", cos w* = {curve['cos_omega_star']:.4g}"
    return lab


def compute_curves(M, N, side, Ks, kb, kd, steps, model="multispring", dps=None,
                   designs=None, progress=True):
    """Energy curves for the requested patterns; a list of dicts with the records.

    One curve per curvature in ``Ks`` (times one per cos(omega*) in ``designs``: the pattern
    designed to be compatible there, SM eq:supp-sp-opt-loop; 1 keeps the pattern), each on
    ``steps + 1`` equally spaced cos(omega) in [-1, 1] (:func:`numeric.patterns.energy.
    energy_path`).  ``kb``/``kd``: scalars or (M-1, N-1) arrays.  ``progress``: a tqdm bar on
    stderr over all curves, with ETA.
    """
    from numeric.patterns.design import design
    from numeric.patterns.energy import energy_path
    from numeric.patterns.pattern import Tessellation

    if isinstance(steps, bool) or not isinstance(steps, int) or not 1 <= steps <= 10000:
        raise ValueError(f"steps must be an integer from 1 to 10000, got {steps!r}")
    Ks = [float(k) for k in _reals(Ks, "Ks", "[0, inf)")]
    designs = None if designs is None else [float(c) for c in _reals(designs, "designs",
                                                                      "(-1, 1]")]
    if any(not -1 < c <= 1 for c in designs or ()):
        raise ValueError(f"designs: every cos(omega*) must lie in (-1, 1], got {designs}")
    cos_list = [-1.0 + 2.0 * i / steps for i in range(steps + 1)]
    # every pattern first (bad input fails before any energy is computed), then the paths
    jobs = []
    for K in Ks:
        tess = with_progress(Tessellation.square, M, N, side, K, kb=kb, kd=kd,
                             progress=progress)
        for cs in designs or [None]:
            t = tess
            if cs is not None and cs < 1:
                t = with_progress(design, tess, cs, progress=progress).tess
            jobs.append((K, cs, t))
    bar = progress_bar(2.0 * len(jobs), "energy", quiet=not progress, counts=False)
    curves = []
    try:
        for j, (K, cs, tess) in enumerate(jobs):
            cb = None
            if bar is not None:
                bar.set_description_str(f"K={K:g}" + ("" if cs is None else f" w*={cs:.3g}"))

                def cb(c, base=2.0 * j):
                    bar.update(max(0.0, base + c + 1.0 - bar.n))
            t0 = time.perf_counter()
            recs = energy_path(tess, cos_list, model=model, dps=dps,
                               progress=cb if cb is not None else False)
            elapsed = time.perf_counter() - t0
            if bar is not None:
                bar.update(max(0.0, 2.0 * (j + 1) - bar.n))
            curves.append(dict(K=float(K), kb=_plain(kb), kd=_plain(kd if kd is not None else kb),
                               cos_omega_star=cs, model=model, dps=dps, seconds=elapsed,
                               records=recs, M=M, N=N, side=float(side),
                               feasible_range=[float(v) for v in tess.feasible_range()]))
    finally:
        if bar is not None:
            bar.close()
    return curves


def _reals(values, name, allowed):
    """A non-empty 1-D list of real numbers (the input rule), or ValueError naming ``name``."""
    from numeric.input.numbers import real_input_float

    arr = real_input_float(values, name, allowed)
    if arr.ndim != 1 or arr.size == 0:
        raise ValueError(f"{name} must be a non-empty list of numbers in {allowed}, "
                         f"got {values!r}")
    return arr.tolist()


def _plain(k):
    """A cut-ratio argument as JSON-able data (float or nested lists)."""
    if hasattr(k, "tolist"):
        return k.tolist()
    return float(k)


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


def _check(args):
    """The checks that need several arguments; raises CommandError before any work."""
    from numeric.tools.pattern_cli import ratios

    if args.model == "single-spring" and (args.M, args.N) != (3, 3):
        raise CommandError(f"--model single-spring is defined for 3 x 3 patterns, got "
                           f"--M {args.M} --N {args.N}")
    if args.design and (args.M < 3 or args.N < 3):
        raise CommandError("--design needs M, N >= 3 (strips are compatible at every state)")
    if args.M * args.N > 250000:
        raise CommandError(f"pattern too large: {args.M} x {args.N} (at most 250000 panels)")
    return ratios(args.kb, args.M, args.N, "kb"), ratios(args.kd, args.M, args.N, "kd")


def _run(args):
    kb, kd = _check(args)
    curves = compute_curves(args.M, args.N, args.side, args.K, kb, kd, args.steps, args.model,
                            args.dps, args.design, progress=not args.quiet)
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
        lo, hi = c["feasible_range"]
        print(f"# {_label(c)}: feasible range [{lo:g}, c_r = {hi:.6g}] of cos(omega) "
              "(rigid-panel deployment)")
    if args.csv:
        _write_csv(args.csv, curves)
    if args.json:
        _write_json(args.json, curves)
    if args.png:
        _plot(args.png, curves)
    return 0


def main(argv=None, prog="sqk energy"):
    """``sqk energy ARGS``; returns the exit status."""
    args = build_parser(prog).parse_args(argv)
    return guard(prog, _run, args)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
