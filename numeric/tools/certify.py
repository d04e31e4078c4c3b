"""``sqk certify convexity``: the ball-arithmetic certificate of the sign facts behind
gbar'' > 0 (SM Sec. III, eq:supp-sp-ddgp with t^f_i of eq:supp-sp-tfi), serially or on a
dask.distributed cluster.

The enclosures and the subdivision are in :mod:`numeric.tools.certify_boxes` (re-exported
here), the split into top-level sub-boxes certified on workers in
:mod:`numeric.tools.certify_workers`.  The certificate is re-checked by the separate checker
``python -m proofs.certificate check FILE``, which recomputes every verdict with its own
transcription, verifies the exact identities it relies on and checks the exact cover of the
domain.  Command line::

    sqk certify convexity --out cert.json            # DEFAULT_DOMAIN
    sqk certify convexity --tiny --out tiny.json     # TINY_DOMAIN, under a second
    sqk certify convexity --box F=0.05:0.5,L=0.06:pi/2-0.05,th1=0.05:pi-0.05,th2=-pi+0.05:-0.05 \\
        --workers 2 --out full.json                 # FULL_DOMAIN (see EDGES)
    python -m proofs.certificate check cert.json
"""
from __future__ import annotations

import json

from numeric.input.parse import ExpressionError, parse_number
from numeric.tools.certify_boxes import (BOUNDARY_TOL, DEFAULT_BOX, DEFAULT_DOMAIN,
                                         DEFAULT_MARGIN, EDGES, FULL_BOX, FULL_DOMAIN, NAMES,
                                         PREC, TINY_DOMAIN, VERDICTS, certify_convexity,
                                         check_domain, evaluate_box)
from numeric.tools.certify_workers import ClusterError, certify_on_cluster

__all__ = ["certify_convexity", "certify_on_cluster", "parse_box", "main", "NAMES",
           "FULL_DOMAIN", "DEFAULT_DOMAIN", "TINY_DOMAIN", "FULL_BOX", "DEFAULT_BOX",
           "DEFAULT_MARGIN", "BOUNDARY_TOL", "EDGES", "VERDICTS", "PREC", "build_parser",
           "check_domain", "evaluate_box"]


# ---------------------------------------------------------------- command line

def parse_box(text):
    """``"F=LO:HI,L=LO:HI,th1=LO:HI,th2=LO:HI"`` -> {name: (lo, hi)} (numbers in the safe
    grammar, e.g. ``pi/2-0.05``); ValueError for anything else."""
    if not isinstance(text, str) or not text.strip():
        raise ValueError(f"--box: expected F=LO:HI,L=LO:HI,th1=LO:HI,th2=LO:HI, got {text!r}")
    out = {}
    for part in text.split(","):
        name, eq, rng = part.partition("=")
        name = name.strip()
        if not eq or name not in NAMES or name in out:
            raise ValueError(f"--box: bad or repeated item {part.strip()!r}; expected "
                             "F=LO:HI,L=LO:HI,th1=LO:HI,th2=LO:HI")
        lo, colon, hi = rng.partition(":")
        if not colon or ":" in hi:
            raise ValueError(f"--box: {name} needs LO:HI, got {rng.strip()!r}")
        try:
            out[name] = (parse_number(lo), parse_number(hi))
        except ExpressionError as exc:
            raise ValueError(f"--box {name}: {exc}") from None
    missing = [n for n in NAMES if n not in out]
    if missing:
        raise ValueError(f"--box: missing {', '.join(missing)}")
    return check_domain(out)


def build_parser(prog="sqk certify"):
    from numeric.tools.args import Parser, add_quiet, integer, output_path, real

    def box_arg(text):
        from numeric.tools.args import BadArgument
        try:
            return parse_box(text)
        except ValueError as exc:
            raise BadArgument(str(exc)) from None

    p = Parser(prog, "Ball-arithmetic certificate (python-flint arb) that N > 0 and D > 0 of "
               "eq:supp-sp-ddgp on the convex voids of a box of (F, L, th1, th2); check it with "
               "python -m proofs.certificate check FILE.",
               examples=[f"{prog} convexity --out cert.json",
                         f"{prog} convexity --tiny --out tiny.json",
                         f"{prog} convexity --box {FULL_BOX} --workers 2 --out full.json"])
    p.add_argument("what", choices=["convexity"], help="the lemma to certify")
    p.add_argument("--box", type=box_arg, default=None,
                   help=f"F=LO:HI,L=LO:HI,th1=LO:HI,th2=LO:HI (default: {DEFAULT_BOX})")
    p.add_argument("--tiny", action="store_true", help="the small test box (a few seconds)")
    p.add_argument("--margin", type=real(0, 1, what="the margin"), default=DEFAULT_MARGIN,
                   help="points with L - F <= margin are outside the domain")
    p.add_argument("--boundary-tol", type=real(0, None, lo_open=True, what="a tolerance"),
                   default=BOUNDARY_TOL,
                   help="a box that may meet G = 0 is 'boundary' once G varies by at most this "
                        "on it (smaller: fewer boundary points, more boxes)")
    p.add_argument("--max-depth", type=integer(0, 200), default=60, help="bisections per path")
    p.add_argument("--workers", type=integer(0, 1024), default=0,
                   help="0: in-process, serially (default); N >= 1: a local dask cluster of N "
                        "worker processes certifies top-level sub-boxes")
    p.add_argument("--scheduler", default=None, metavar="ADDRESS",
                   help="an existing dask scheduler, e.g. tcp://127.0.0.1:8786 (instead of "
                        "--workers)")
    p.add_argument("--split", type=integer(0, 12), default=None,
                   help="with --workers/--scheduler: 2^SPLIT top-level sub-boxes (default: "
                        "enough for 8 per worker)")
    p.add_argument("--out", type=output_path, required=True, help="certificate file (JSON)")
    p.add_argument("--check", action="store_true",
                   help="run the separate checker (proofs.certificate) on the result")
    add_quiet(p)
    return p


def _run(args):
    from numeric.tools.args import EXIT_FAILED, CommandError, fail, progress_bar

    if args.tiny and args.box is not None:
        raise CommandError("give --box or --tiny, not both")
    if args.workers and args.scheduler is not None:
        raise CommandError("give --workers or --scheduler, not both")
    if args.split is not None and not (args.workers or args.scheduler is not None):
        raise CommandError("--split needs --workers N >= 1 or --scheduler")
    box = TINY_DOMAIN if args.tiny else args.box
    bar = progress_bar(1.0, "certify", quiet=args.quiet, counts=False)
    progress = None if bar is None else (lambda f: (setattr(bar, "n", f), bar.refresh()))
    try:
        if args.workers or args.scheduler is not None:
            cert = certify_on_cluster(box, workers=args.workers, scheduler=args.scheduler,
                                      split=args.split, max_depth=args.max_depth,
                                      progress=progress, margin=args.margin,
                                      boundary_tol=args.boundary_tol)
        else:
            cert = certify_convexity(box, max_depth=args.max_depth, progress=progress,
                                     margin=args.margin, boundary_tol=args.boundary_tol)
    except RuntimeError as exc:      # ClusterError, or the scheduler cannot be reached
        if isinstance(exc, ClusterError) or type(exc).__name__ == "SweepError":
            return fail(args.prog, f"the cluster failed: {exc}", EXIT_FAILED)
        raise
    finally:
        if bar is not None:
            bar.close()
    with open(args.out, "w") as fh:
        json.dump(cert, fh, indent=None, separators=(",", ":"))
        fh.write("\n")
    st = cert["stats"]
    print(f"{args.out}: {st['boxes']} boxes ({st['counts']}), {st['seconds']} s, "
          f"max depth {st['max_depth']}; volume: {st['volume_fraction']}")
    if st["counts"]["unresolved"]:
        return fail(args.prog, f"not certified: {st['counts']['unresolved']} boxes unresolved "
                    f"after --max-depth {args.max_depth} bisections", EXIT_FAILED)
    if args.check:
        from proofs.certificate import check
        ok, msg = check(cert)
        if not ok:
            return fail(args.prog, f"the checker rejects the certificate: {msg}", EXIT_FAILED)
        print("checked: " + msg)
    return 0


def main(argv=None, prog="sqk certify"):
    """``sqk certify convexity [--box ...] --out FILE``; returns the exit status."""
    from numeric.tools.args import guard

    args = build_parser(prog).parse_args(argv)
    args.prog = prog
    return guard(prog, _run, args)
