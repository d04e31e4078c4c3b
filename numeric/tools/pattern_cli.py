"""``sqk pattern | deploy | design``: build, deploy and design M x N SQK patterns.

Each command solves the undeployed pattern on the spherical square (SM eq:supp-sp-BVC,
eq:supp-sp-EqSys-1/2), prints a one-line JSON summary on stdout and writes the files it is
asked for (``--out`` JSON, ``--png`` plot, ``--obj`` Wavefront OBJ).  Every output path is
checked before the work starts.  Numbers are read by the safe grammar of
:mod:`numeric.input.parse` (``pi/3``, ``1/sqrt(2)``); negative numbers need the ``=`` form
(``--cos-omega=-1/2``).
"""
from __future__ import annotations

import json
import sys

import numpy as np

from numeric.exports.stl import add_stl_options, write_from_args

from numeric.tools.args import (CommandError, Parser, add_quiet, dps, guard, integer,
                                output_path, real, real_list, with_progress)

__all__ = ["main", "build_parser", "ratios", "COMMANDS", "add_pattern_arguments"]

_COMMON = ("Numbers use the safe grammar (pi/3, 1/sqrt(2), 2**-3); negative numbers need the "
           "= form (--cos-omega=-1/2). --kb/--kd take one number or a comma list of "
           "(M-1)(N-1) values, row by row (q = 1 first, p = 1..M-1 inside).")

#: command -> (description, examples)
COMMANDS = {
    "pattern": (
        "Build the undeployed M x N pattern on the spherical square of side --side on the "
        "sphere of curvature K (K = 0: the plane), and export it.",
        ("sqk pattern --M 3 --N 3 --side pi/3 --kb 0.4 --out p.json --png p.png --obj p.obj",
         "sqk pattern --M 5 --N 5 --side 1 --K 0 --kb 0.3,0.4,0.5,0.6,0.4,0.4,0.4,0.4,"
         "0.5,0.5,0.5,0.5,0.3,0.3,0.3,0.3")),
    "deploy": (
        "Deploy the pattern to the state cos(omega) = --cos-omega (the relaxed tessellation: "
        "each loop closed, hinges between loops may open), print the hinge gaps and export "
        "the deployed configuration.",
        ("sqk deploy --M 3 --N 3 --side pi/3 --kb 0.4 --cos-omega=0 --states --png d.png",
         "sqk deploy --M 4 --N 3 --side 1 --kb 0.45 --cos-omega=-1/2 --out d.json")),
    "design": (
        "Design the pattern closest to the cut ratios --kb/--kd that is compatible at "
        "cos(omega*) = --cos-omega-star (SM eq:supp-sp-opt-loop); print and write (--out) the "
        "designed cut ratios, the objective, the constraint residual and the pattern. --png "
        "shows it deployed at cos(omega*).",
        ("sqk design --M 3 --N 3 --side pi/3 --kb 0.4 --cos-omega-star=0 --out s.json",
         "sqk design --M 4 --N 4 --side pi/3 --kb 0.4 --cos-omega-star=1/2 --states")),
}


def add_pattern_arguments(p, lo=2, why="M*N <= 250000"):
    """The options that define a square pattern: --M, --N (``lo`` to 500), --side, --K, --kb,
    --kd (shared by pattern, deploy, design and view)."""
    p.add_argument("--M", required=True, type=integer(lo, 500),
                   help=f"columns of panels, {lo} to 500 ({why})")
    p.add_argument("--N", required=True, type=integer(lo, 500),
                   help=f"rows of panels, {lo} to 500")
    p.add_argument("--side", required=True, type=real(0, None, lo_open=True),
                   help="side length of the square, > 0 with side*sqrt(K) < pi/2, e.g. pi/3")
    p.add_argument("--K", default="1", type=real(-1e12, 1e12),
                   help="Gaussian curvature (K < 0: the hyperbolic plane, side*sqrt(-K) <= 4)")
    p.add_argument("--kb", default="0.5", type=real_list(0, 1, True, True),
                   help="cut ratio(s) k^b in (0, 1): one number or (M-1)(N-1) comma-separated")
    p.add_argument("--kd", default=None, type=real_list(0, 1, True, True),
                   help="cut ratio(s) k^d in (0, 1), like --kb (default: the values of --kb)")


def build_parser(cmd, prog=None):
    """The argument parser of ``sqk CMD`` (CMD one of :data:`COMMANDS`)."""
    description, examples = COMMANDS[cmd]
    p = Parser(prog or f"sqk {cmd}", f"{description}\n\n{_COMMON}", examples)
    lo = 3 if cmd == "design" else 2
    why = "designing needs a 3 x 3 loop" if cmd == "design" else "2 is a strip"
    add_pattern_arguments(p, lo, f"{why}; M*N <= 250000")
    p.add_argument("--dps", default=None, type=dps,
                   help="polish the pattern to this many digits, 1 to 100000 "
                        "(default: float64 only)")
    if cmd == "deploy":
        p.add_argument("--cos-omega", required=True, type=real(-1, 1),
                       help="cos(omega) of the deployed state, in [-1, 1]")
    if cmd == "design":
        p.add_argument("--cos-omega-star", required=True, type=real(-1, 1, lo_open=True),
                       help="cos(omega*) at which the design is compatible, in (-1, 1]")
    p.add_argument("--out", type=output_path, metavar="FILE", help="write a JSON file")
    p.add_argument("--png", type=output_path, metavar="FILE", help="write a PNG plot")
    p.add_argument("--obj", type=output_path, metavar="FILE", help="write a Wavefront OBJ file")
    p.add_argument("--fold", type=output_path, metavar="FILE",
                   help="write a FOLD file (the origami community's JSON format)")
    add_stl_options(p, path_type=output_path)
    p.add_argument("--view", choices=("pattern", "3d"), default=None,
                   help="PNG view (default: pattern for 'pattern', 3d for deploy and design)")
    p.add_argument("--states", action="store_true",
                   help="also compute the compatible states cos(omega*) (1 or 2 values)")
    if cmd == "pattern":
        p.add_argument("--no-range", action="store_true",
                       help="do not compute the feasible range [-1, c_r] of cos(omega) (it costs "
                            "about 15 pattern solves)")
    add_quiet(p)
    return p


def ratios(values, M, N, name="kb"):
    """Cut ratios from a parsed ``--kb``/``--kd`` list: one value (all slits) or
    (M-1)(N-1) values row by row (q = 1 first, p = 1..M-1 inside) as an (M-1, N-1) array."""
    if values is None:
        return None
    n = (M - 1) * (N - 1)
    if len(values) == 1:
        return values[0]
    if len(values) != n:
        raise CommandError(f"--{name}: expected 1 or (M-1)(N-1) = {n} cut ratios, "
                           f"got {len(values)}")
    return np.array(values, dtype=float).reshape(N - 1, M - 1).T


def _run(cmd, args):
    from numeric.exports.export import plot, write_outputs
    from numeric.patterns.design import design
    from numeric.patterns.pattern import Tessellation

    M, N = args.M, args.N
    if M * N > 250000:
        raise CommandError(f"pattern too large: {M} x {N} (at most 250000 panels)")
    kb = ratios(args.kb, M, N, "kb")
    kd = ratios(args.kd, M, N, "kd")
    show = not args.quiet
    tess = with_progress(Tessellation.square, M, N, args.side, args.K, kb=kb, kd=kd,
                         dps=args.dps, progress=show)
    info = {"command": cmd, "M": M, "N": N, "residual": float(tess.residual)}
    doc = None
    if cmd == "pattern":
        write_outputs(tess, args.out, args.png, args.obj, view=args.view or "pattern",
                      title=f"{M} x {N} pattern")
        # the feasible range [-1, c_r] of cos(omega): the tightest slit decides (a bisection
        # on deployments, ~15x the pattern solve: skipped with --no-range)
        if not args.no_range:
            info["feasible_range"] = [float(v) for v in tess.feasible_range()]
    elif cmd == "deploy":
        c = args.cos_omega
        cfg = tess.deploy(c)
        write_outputs(cfg, args.out, args.png, args.obj, view=args.view or "3d",
                      title=f"cos(omega) = {c:.6g}")
        info.update(cos_omega=c, hinge_gaps=[float(g) for g in cfg.residuals],
                    max_gap=float(cfg.max_residual))
    else:
        c = args.cos_omega_star
        res = with_progress(design, tess, c, progress=show)
        tess = res.tess
        info.update(residual=float(tess.residual), cos_omega_star=float(res.cos_omega_star),
                    kb=np.asarray(res.kb, float).tolist(), kd=np.asarray(res.kd, float).tolist(),
                    objective=float(res.objective),
                    constraint_residual=float(res.constraint_residual),
                    mismatch=float(res.mismatch), iterations=int(res.iterations),
                    success=bool(res.success))
        write_outputs(tess, None, None, args.obj)
        if args.png:
            from numeric.exports.export import hinge_gaps

            shown = tess.deploy(c)
            view = args.view or "3d"
            plot(shown.corners, tess.K, args.png, view=view,
                 title=f"designed, cos(omega*) = {c:.6g}",
                 gaps=hinge_gaps(shown) if view == "3d" else None)
        doc = json.loads(tess.to_json())
    if args.fold:
        from numeric.exports.fold import write_fold

        write_fold(cfg if cmd == "deploy" else tess, args.fold)
    write_from_args(cfg if cmd == "deploy" else tess, args)
    if args.states:
        info["compatible_states"] = [float(x) for x in tess.compatible_states()]
    if doc is not None and args.out:
        # the designed pattern (schema keys) and everything the run found
        doc.update({k: v for k, v in info.items() if k not in ("M", "N", "residual")})
        with open(args.out, "w") as fh:
            json.dump(doc, fh)
    print(json.dumps(info))
    return 0


def main(argv=None, prog=None):
    """``sqk pattern|deploy|design ARGS``: ``argv[0]`` is the command name."""
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv or argv[0] not in COMMANDS:
        print("usage: sqk {pattern,deploy,design} --M M --N N --side S [options] "
              "(sqk pattern --help for the options)", file=sys.stderr)
        return 2
    cmd = argv[0]
    name = prog or f"sqk {cmd}"
    args = build_parser(cmd, name).parse_args(argv[1:])
    return guard(name, _run, cmd, args)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
