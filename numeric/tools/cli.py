"""The ``sqk`` command line.

``sqk COMMAND [ARGS]``: each command is implemented by a module with a
``main(argv, prog=...)`` function, imported only when the command is used (so ``sqk prove``
does not import scipy and ``sqk bench`` does not build symbolic derivations).  User text is
parsed only by :mod:`numeric.input.parse` (a safe grammar), never by ``eval`` or ``sympify``.
Every error is one line on stderr (``sqk CMD: error: ...``) with exit status 2 (usage, bad
input) or 1 (a computation that failed); results go to stdout, progress bars to stderr.
"""
from __future__ import annotations

import importlib
import sys

from numeric.tools.args import guard

__all__ = ["main", "COMMANDS", "version"]

COMMANDS = {
    "prove": ("proofs.runner", "run the lemma proofs (same as python -m proofs)"),
    "check": ("numeric.tools.check_cli",
              "cross-check every closed form against independent computations"),
    "bench": ("numeric.tools.bench_cli", "measure time per evaluation against digits achieved"),
    "pattern": ("numeric.tools.pattern_cli", "build an undeployed M x N pattern and export it"),
    "deploy": ("numeric.tools.pattern_cli", "deploy a pattern to a given cos(omega) and export it"),
    "design": ("numeric.tools.pattern_cli", "design a pattern compatible at a chosen cos(omega*)"),
    "shape": ("numeric.tools.shape_cli",
              "design a pattern whose deployed rim lies on a circle (inverse shape design)"),
    "energy": ("numeric.tools.energy_cli", "energy along the deployment path (single/multispring)"),
    "view": ("numeric.tools.viewer",
             "write an interactive HTML viewer of the deployment (3D shell, energy, loop)"),
    "sweep": ("numeric.tools.sweep",
              "compatible states over a grid of patterns (sweep states), on a dask cluster"),
    "certify": ("numeric.tools.certify",
                "ball-arithmetic certificate of the convexity lemma (certify convexity)"),
}


def version():
    """The installed version of the ``sqk`` distribution (package metadata)."""
    from importlib.metadata import PackageNotFoundError
    from importlib.metadata import version as _version

    try:
        return _version("sqk")
    except PackageNotFoundError:
        return "unknown (not installed)"


def _usage():
    lines = ["usage: sqk [-h] [-V] COMMAND [ARGS]   (sqk COMMAND --help for a command's options)",
             "", "Proofs, high-precision checks and numerics for spherical quadrilateral "
             "kirigami (SQK) tessellations.", "", "commands:"]
    lines += [f"  {name:8s} {help_}" for name, (_, help_) in COMMANDS.items()]
    lines += ["", "options:", "  -h, --help     show this help and exit",
              "  -V, --version  print the version and exit"]
    return "\n".join(lines)


def _dispatch(cmd, rest):
    module = importlib.import_module(COMMANDS[cmd][0])
    prog = f"sqk {cmd}"
    try:
        if module.__name__ == "numeric.tools.pattern_cli":
            code = module.main([cmd] + rest, prog=prog)
        else:
            code = module.main(rest, prog=prog)
    except SystemExit as exc:  # argparse: --help (0) or a usage error (2, already printed)
        code = exc.code
        if code is not None and not isinstance(code, int):
            print(f"{prog}: error: {code}", file=sys.stderr)
            code = 2
    return 0 if code is None else int(code)


def main(argv=None):
    """``sqk COMMAND [ARGS]``; returns the exit status."""
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv or argv[0] in ("-h", "--help", "help"):
        print(_usage())
        return 0
    if argv[0] in ("-V", "--version"):
        print(f"sqk {version()}")
        return 0
    cmd, rest = argv[0], argv[1:]
    if cmd not in COMMANDS:
        print(f"sqk: error: unknown command {cmd!r}; choose from {', '.join(COMMANDS)} "
              "(sqk --help)", file=sys.stderr)
        return 2
    return guard(f"sqk {cmd}", _dispatch, cmd, rest)


if __name__ == "__main__":
    sys.exit(main())
