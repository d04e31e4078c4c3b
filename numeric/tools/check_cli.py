"""``sqk check``: the command line of the cross-check table of :mod:`numeric.tools.check`.

Every closed form of the paper is evaluated three independent ways (SymPy closed form,
3D-vector reference, numeric layer) at ``--samples`` seeded random slits and loops, at
``--dps`` digits; the table is printed on stdout (``--json FILE`` also writes it) and the exit
status is 1 when a formula agrees to fewer than ``--min-digits`` digits.
"""
from __future__ import annotations

import json
import sys
import time

from numeric.input.precision import MAX_DPS
from numeric.tools.args import (Parser, add_quiet, dps, fail, guard, integer, output_path,
                                progress_bar, real)

__all__ = ["main", "build_parser", "parse_args"]

EXAMPLES = (
    "sqk check --dps 50 --samples 20",
    "sqk check --dps 16 --samples 2 --seed 3 --json check.json --quiet",
)


def build_parser(prog="sqk check"):
    """The argument parser of ``sqk check``."""
    p = Parser(prog, "Cross-check every closed form of the paper against independent "
               "computations: the SymPy closed form, the 3D-vector reference and the numeric "
               "layer, at --dps digits on seeded random slits and loops (corner cases "
               "included). Prints one row per formula label with the digits agreeing; exit "
               "status 1 if a row agrees to fewer than --min-digits digits.", EXAMPLES)
    p.add_argument("--dps", type=dps, default=30,
                   help="digits of the comparison, 1 to 100000 (large values are slow)")
    p.add_argument("--samples", type=integer(1, 100000), default=20,
                   help="random slits, 1 to 100000 (loops: about half as many)")
    p.add_argument("--seed", type=integer(0, 2 ** 53 - 1), default=0,
                   help="random seed, >= 0 (the same seed gives the same samples)")
    p.add_argument("--min-digits", type=real(0, MAX_DPS), default=None,
                   help="digits required per formula, 0 to 100000 (default: dps - 5)")
    p.add_argument("--json", type=output_path, metavar="FILE", help="also write the table as JSON")
    add_quiet(p)
    return p


def parse_args(argv=None, prog="sqk check"):
    """Parsed and validated arguments (``SystemExit(2)`` with one line on stderr if bad)."""
    return build_parser(prog).parse_args(argv)


def _run(args, prog):
    from numeric.tools import check

    min_digits = args.dps - 5 if args.min_digits is None else args.min_digits
    t0 = time.perf_counter()
    bar = progress_bar(None, "check", quiet=args.quiet, unit="row")

    def progress(i, n, row):
        if bar is not None:
            bar.total = n
            bar.set_postfix_str(row.label, refresh=False)
            bar.update(i - bar.n)

    try:
        rows = check.run_checks(args.dps, args.samples, args.seed, progress=progress)
    finally:
        if bar is not None:
            bar.close()
    print(f"{prog}: dps = {args.dps}, samples = {args.samples}, seed = {args.seed}")
    print(check.format_table(rows, args.dps, min_digits))
    elapsed = time.perf_counter() - t0
    status = [r.status(min_digits, args.dps) for r in rows]
    bad = [r.label for r, s in zip(rows, status) if s == "FAIL"]
    missing = [r.label for r, s in zip(rows, status) if s == "n/a"]
    print(f"\n{len(rows) - len(bad) - len(missing)} ok, {len(bad)} failed, "
          f"{len(missing)} not available ({elapsed:.1f} s)")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump({"dps": args.dps, "samples": args.samples, "seed": args.seed,
                       "min_digits": min_digits, "passed": not bad,
                       "rows": check.rows_json(rows, args.dps, min_digits)}, fh, indent=2)
    if bad:
        return fail(prog, f"{len(bad)} formula(s) below {min_digits:g} digits: "
                    + ", ".join(bad), 1)
    return 0


def main(argv=None, prog="sqk check"):
    """``sqk check ARGS``; returns the exit status (0 all rows pass, 1 a row fails)."""
    args = parse_args(argv, prog)
    return guard(prog, _run, args, prog)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
