"""``sqk bench``: the command line of the benchmarks of :mod:`numeric.tools.bench`.

Prints the tables of time per evaluation against digits achieved (loop function in float64
and mpmath; pattern solve and energy path groups when present) on stdout; writes the whole
report as JSON only when asked (``--json FILE``).  Timings are measured, never asserted.
"""
from __future__ import annotations

import json
import sys

from numeric.tools.args import Parser, add_quiet, guard, output_path, progress_bar

__all__ = ["main", "build_parser"]

EXAMPLES = (
    "sqk bench --quick",
    "sqk bench --json bench.json",
)


def build_parser(prog="sqk bench"):
    """The argument parser of ``sqk bench``."""
    p = Parser(prog, "Measure the time per evaluation of the loop function against the digits "
               "it achieves (float64 vector and scalar, mpmath at 15 to 1000 digits, digits "
               "checked against the 3D-vector reference), plus the pattern-solve and "
               "energy-path benchmarks. Tables on stdout; JSON only with --json.", EXAMPLES)
    p.add_argument("--quick", action="store_true",
                   help="fast smoke run (fewer points, sizes and digits)")
    p.add_argument("--json", type=output_path, metavar="FILE",
                   help="write the whole report as JSON (default: no file)")
    add_quiet(p)
    return p


def _progress(bar):
    """The ``progress(i, n, label)`` callback of :func:`numeric.tools.bench.collect`."""
    def update(i, n, label=None):
        if bar is not None:
            bar.total = n
            if label is not None:
                bar.set_postfix_str(str(label), refresh=False)
            bar.update(i - bar.n)
    return update


def _run(args):
    from numeric.tools import bench

    bar = progress_bar(None, "bench", quiet=args.quiet, unit="task")
    try:
        report = bench.collect(quick=args.quick, progress=_progress(bar))
        text = bench.format_report(report)
    finally:
        if bar is not None:
            bar.close()
    print(text)
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(report, fh, indent=2)
        if not args.quiet:
            print(f"wrote {args.json}", file=sys.stderr)
    return 0


def main(argv=None, prog="sqk bench"):
    """``sqk bench ARGS``; returns the exit status."""
    args = build_parser(prog).parse_args(argv)
    return guard(prog, _run, args)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
