"""``sqk shape``: inverse shape design (SM Sec. VII, eq:sp-opt-shape).

Builds the M x N pattern on the spherical square with cut ratios --kb (uniform boundary), makes
it compatible at omega* if it is not (eq:supp-sp-opt-loop) and designs the pattern whose
deployed rim at omega* lies on the circle x = --circle (:func:`numeric.patterns.shape.
design_shape`).  Prints a one-line JSON summary (distance to the circle, hinge closure,
cut-ratio range, the audit of the deployed shell); ``--out`` writes the pattern schema plus the
deployed shell and every figure, ``--obj`` and ``--fold`` the deployed shell, ``--png`` the
pattern and the shell with the target circle.  When the rim does not reach the circle within --tol the command
fails (exit 1) with the distance reached; ``--best`` writes and prints the best design instead.
"""
from __future__ import annotations

import json
import math
import sys

import numpy as np

from numeric.tools.args import (Parser, add_quiet, integer, output_path, real,
                                with_progress)

__all__ = ["main", "build_parser", "shape_document"]

_EXAMPLES = (
    "sqk shape --M 6 --N 6 --side 0.465*pi --omega-star 0.6*pi --circle=-0.2 --out dome.json "
    "--obj dome.obj --png dome.png --best",
    "sqk shape --M 4 --N 4 --side 0.3*pi --omega-star 0.5*pi --circle 0.65 --maxiter 20 --best")


def build_parser(prog="sqk shape"):
    p = Parser(prog, "Design a pattern whose deployed rim at omega* lies on the circle x = "
               "lam0 of the sphere (SM eq:sp-opt-shape). Numbers use the safe grammar "
               "(0.6*pi); negative numbers need the = form (--circle=-0.2).", _EXAMPLES)
    p.add_argument("--M", default=6, type=integer(3, 40), help="columns of panels, 3 to 40")
    p.add_argument("--N", default=6, type=integer(3, 40), help="rows of panels, 3 to 40")
    p.add_argument("--side", required=True, type=real(0, math.pi / 2, lo_open=True,
                                                      hi_open=True),
                   help="side of the spherical square on the unit sphere, in (0, pi/2)")
    p.add_argument("--omega-star", required=True, type=real(0, math.pi, True, True),
                   help="the deployed state omega* in radians, in (0, pi), e.g. 0.6*pi")
    p.add_argument("--circle", required=True, type=real(-1, 1, True, True),
                   help="lam0 of the target circle x = lam0, in (-1, 1)")
    p.add_argument("--kb", default="0.5", type=real(0, 1, True, True),
                   help="uniform cut ratio of the start pattern (k^b = k^d)")
    p.add_argument("--min-spacing", default="0.3", type=real(0, 1, True),
                   help="boundary parameters stay at least this / N apart (uniform: 1)")
    p.add_argument("--void-min", default="1e-3", type=real(0, 0.5),
                   help="every deployed void stays convex: det[y_prev, y_v, y_next] >= this at its "
                        "corners (unit sphere)")
    p.add_argument("--range-margin", default="0.02", type=real(0, 0.999),
                   help="keep the pattern deployable to cos(omega*) + this (at most half the "
                        "start's own room), so that omega* is not at the end of its range")
    p.add_argument("--method", default="lm", choices=("lm", "trust-constr"),
                   help="solver: the Levenberg-Marquardt SQP (each step checked against the kinematic "
                        "deployment) or scipy's trust-constr")
    p.add_argument("--maxiter", default=None, type=integer(1, 100000),
                   help="iterations of the solver (default: 300 lm, 3000 trust-constr)")
    p.add_argument("--tol", default="1e-8", type=real(1e-15, 1),
                   help="required largest distance of the rim to the circle")
    p.add_argument("--best", action="store_true",
                   help="when the circle is not reached, write and print the best design "
                        "(exit 0) instead of failing")
    p.add_argument("--out", type=output_path, metavar="FILE", help="write a JSON file")
    p.add_argument("--obj", type=output_path, metavar="FILE",
                   help="write the deployed shell as a Wavefront OBJ file")
    p.add_argument("--png", type=output_path, metavar="FILE",
                   help="write a PNG: the pattern and the shell with the target circle")
    p.add_argument("--fold", type=output_path, metavar="FILE",
                   help="write the deployed shell as a FOLD file (the origami community's "
                        "JSON format; every hinge one vertex)")
    p.add_argument("--energy", type=output_path, metavar="FILE",
                   help="also compute the multispring energy path from -1 through omega* to "
                        "the end of the feasible range (bistability) and plot it (PNG)")
    p.add_argument("--mirror", type=output_path, metavar="FILE",
                   help="write the shell and its mirror image in x = 0 as one OBJ (for a "
                        "hemisphere, circle 0: the two close the sphere)")
    add_quiet(p)
    return p


def shape_document(result):
    """The JSON document of a design: the pattern schema plus ``deployed`` (the shell's panel
    corners at omega*, in the circle's frame) and the figures of ``result.summary()``."""
    doc = json.loads(result.tess.to_json())
    doc["boundary"] = {k: [float(t) for t in v] for k, v in result.tess.t_boundary.items()}
    kb, kd = result.tess.cut_ratios()
    doc["kb"], doc["kd"] = kb.tolist(), kd.tolist()
    doc["deployed"] = {"cos_omega": float(result.configuration.cos_omega),
                       "corners": result.configuration.corners.tolist()}
    doc.update(result.summary())
    return doc


def _run(args):
    from numeric.patterns.errors import DesignError
    from numeric.patterns.pattern import Tessellation

    show = not args.quiet
    tess = with_progress(Tessellation.square, args.M, args.N, args.side, 1, kb=args.kb,
                         progress=show)
    try:
        res = with_progress(tess.design_shape, args.omega_star, circle=args.circle,
                            min_spacing=args.min_spacing, maxiter=args.maxiter, tol=args.tol,
                            method=args.method, void_min=args.void_min,
                            range_margin=args.range_margin, progress=show)
    except DesignError as exc:
        res = getattr(exc, "result", None)
        if res is None or not args.best:
            raise
        print(f"sqk shape: warning: {exc}".split("; the best design")[0], file=sys.stderr)
    extra = {}
    if args.fold:
        from numeric.exports.fold import write_fold

        write_fold(res.configuration, args.fold)
    if args.energy:
        from numeric.exports.shape_plot import energy_figure
        from numeric.patterns.shape_checks import bistability

        b = bistability(res.tess, math.cos(args.omega_star), progress=show)
        energy_figure(b["cos_omegas"], b["energies"], math.cos(args.omega_star), args.energy,
                      title=f"{args.M} x {args.N} design: zero energy at cos(omega) = -1 and "
                            f"{math.cos(args.omega_star):.4g}")
        extra["bistability"] = b
    if args.mirror:
        from numeric.exports.export import obj_text
        from numeric.patterns.shape_audit import square_rim
        from numeric.patterns.shape_checks import mirror_shell

        shell = res.configuration.corners
        mirrored, miss = mirror_shell(shell, square_rim(res.tess.corners()))
        ids = res.tess.panel_ids
        with open(args.mirror, "w") as fh:
            fh.write(obj_text(np.concatenate([shell, mirrored]),
                              ids + [(i, j + res.tess.N) for i, j in ids]))
        extra["mirror_miss"] = miss
    if args.out:
        doc = shape_document(res)
        doc.update(extra)
        with open(args.out, "w") as fh:
            json.dump(doc, fh)
    if args.obj:
        from numeric.exports.export import obj_text

        with open(args.obj, "w") as fh:
            fh.write(obj_text(res.configuration.corners, res.tess.panel_ids))
    if args.png:
        from numeric.exports.shape_plot import shape_figure

        shape_figure(res.tess.corners(), res.configuration.corners, res.lam, args.png,
                     title=f"{args.M} x {args.N}, omega* = {args.omega_star / math.pi:.4g} pi, "
                           f"x = {res.lam:g}: rim distance {res.max_circle_distance:.2e}")
    s = res.summary()
    s.pop("audit")
    s["audit_passed"] = bool(res.audit["passed"])
    if "bistability" in extra:
        b = extra["bistability"]
        s.update(bistable=b["bistable"], zero_states=b["zero_states"], barrier=b["barrier"])
    if "mirror_miss" in extra:
        s["mirror_miss"] = extra["mirror_miss"]
    print(json.dumps({"command": "shape", "M": args.M, "N": args.N, **s}))
    return 0


def main(argv=None, prog="sqk shape"):
    from numeric.tools.args import guard

    argv = list(sys.argv[1:] if argv is None else argv)
    args = build_parser(prog).parse_args(argv)
    return guard(prog, _run, args)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
