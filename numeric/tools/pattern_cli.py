"""``sqk pattern | deploy | design``: build, deploy and design M x N SQK patterns.

Examples::

    sqk pattern --M 3 --N 3 --side pi/3 --K 1 --kb 0.4 --out p.json --png p.png --obj p.obj
    sqk deploy  --M 3 --N 3 --side pi/3 --K 1 --kb 0.4 --cos-omega 0 --out d.json --png d.png
    sqk design  --M 3 --N 3 --side pi/3 --K 1 --kb 0.4 --cos-omega-star 0 --out s.json

Negative numbers need the ``=`` form (``--cos-omega=-1/2``).  Numbers are parsed only by :func:`numeric.parse.parse_number` (``pi/3``, ``1/sqrt(2)``...).
``--kb``/``--kd`` take one number or a comma list of (M-1)(N-1) values (row by row, q = 1
first, p = 1..M-1 inside).  ``deploy`` writes the relaxed configuration and prints its
hinge gaps; ``design`` writes the designed pattern and, with ``--png``, a 3D view of it
deployed at cos(omega*).  ``--states`` prints the compatible states.
"""
from __future__ import annotations

import argparse
import json
import sys

import numpy as np

from numeric.input.parse import ExpressionError, parse_list, parse_number

__all__ = ["main"]


def _parser(cmd):
    p = argparse.ArgumentParser(prog=f"sqk {cmd}", description=__doc__.split("\n\n")[0])
    p.add_argument("--M", required=True, help="columns of panels (>= 2)")
    p.add_argument("--N", required=True, help="rows of panels (>= 2)")
    p.add_argument("--side", required=True, help="side length of the square, e.g. pi/3")
    p.add_argument("--K", default="1", help="Gaussian curvature (>= 0; default 1)")
    p.add_argument("--kb", default="0.5", help="cut ratio k^b: number or comma list")
    p.add_argument("--kd", default=None, help="cut ratio k^d (default: = kb)")
    p.add_argument("--dps", default=None, help="polish the pattern to this many digits")
    p.add_argument("--out", default=None, help="JSON output file")
    p.add_argument("--png", default=None, help="PNG plot")
    p.add_argument("--obj", default=None, help="Wavefront OBJ output")
    p.add_argument("--view", choices=("pattern", "3d"), default=None,
                   help="PNG view (default: pattern for 'pattern', 3d otherwise)")
    p.add_argument("--states", action="store_true", help="print the compatible states")
    if cmd == "deploy":
        p.add_argument("--cos-omega", required=True, help="cos(omega) of the deployed state")
    if cmd == "design":
        p.add_argument("--cos-omega-star", required=True, help="target compatible cos(omega*)")
    return p


def _int(text, name):
    v = parse_number(text)
    if v != int(v):
        raise ExpressionError(f"{name} must be an integer, got {text!r}")
    return int(v)


def _ratios(text, M, N):
    vals = parse_list(text)
    if len(vals) == 1:
        return vals[0]
    if len(vals) != (M - 1) * (N - 1):
        raise ExpressionError(f"expected 1 or (M-1)(N-1) = {(M - 1) * (N - 1)} cut ratios, "
                              f"got {len(vals)}")
    return np.array(vals).reshape(N - 1, M - 1).T


def main(argv):
    from numeric.exports.export import plot, write_outputs
    from numeric.patterns.pattern import Tessellation

    argv = list(argv)
    if not argv or argv[0] not in ("pattern", "deploy", "design"):
        print("usage: sqk pattern|deploy|design --M M --N N --side S [options]", file=sys.stderr)
        return 2
    cmd = argv[0]
    args = _parser(cmd).parse_args(argv[1:])
    try:
        M, N = _int(args.M, "M"), _int(args.N, "N")
        side = parse_number(args.side)
        K = parse_number(args.K)
        dps = None if args.dps is None else _int(args.dps, "dps")
        kb = _ratios(args.kb, M, N)
        kd = None if args.kd is None else _ratios(args.kd, M, N)
        tess = Tessellation.square(M, N, side, K, kb=kb, kd=kd, dps=dps)
        info = {"command": cmd, "M": M, "N": N, "residual": float(tess.residual)}
        if cmd == "pattern":
            write_outputs(tess, args.out, args.png, args.obj, view=args.view or "pattern",
                          title=f"{M} x {N} pattern")
        elif cmd == "deploy":
            c = parse_number(args.cos_omega)
            cfg = tess.deploy(c)
            write_outputs(cfg, args.out, args.png, args.obj, view=args.view or "3d",
                          title=f"cos(omega) = {c:.6g}")
            info.update(cos_omega=c, hinge_gaps=[float(g) for g in cfg.residuals],
                        max_gap=float(cfg.max_residual))
        else:
            c = parse_number(args.cos_omega_star)
            res = tess.design(c)
            tess = res.tess
            write_outputs(tess, args.out, None, args.obj)
            if args.png:
                plot(tess.deploy(c).corners, tess.K, args.png, view=args.view or "3d",
                     title=f"designed, cos(omega*) = {c:.6g}")
            info.update(cos_omega_star=c, objective=res.objective,
                        constraint_residual=res.constraint_residual,
                        kb=res.kb.tolist(), kd=res.kd.tolist())
        if args.states:
            info["compatible_states"] = [float(x) for x in tess.compatible_states()]
    except ValueError as exc:
        print(f"sqk {cmd}: error: {exc}", file=sys.stderr)
        return 1
    print(json.dumps(info))
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main(sys.argv[1:]))
