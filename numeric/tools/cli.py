"""The ``sqk`` command line.

``sqk COMMAND [ARGS]``: each command is implemented by a module with a ``main(argv)``
function, imported only when the command is used (so ``sqk prove`` does not import scipy
and ``sqk bench`` does not build symbolic derivations).  User text is parsed only by
:mod:`numeric.input.parse` (a safe grammar), never by ``eval`` or ``sympify``.
"""
from __future__ import annotations

import importlib
import sys

COMMANDS = {
    "prove": ("proofs.runner", "run the lemma proofs (same as python -m proofs)"),
    "check": ("numeric.tools.check", "cross-check every closed form against independent computations"),
    "bench": ("numeric.tools.bench", "measure time per evaluation against digits achieved"),
    "pattern": ("numeric.tools.pattern_cli", "build an undeployed M x N pattern and export it"),
    "deploy": ("numeric.tools.pattern_cli", "deploy a pattern to a given cos(omega) and export it"),
    "design": ("numeric.tools.pattern_cli", "design a pattern compatible at a chosen cos(omega*)"),
    "energy": ("numeric.tools.energy_cli", "energy along the deployment path (single/multispring)"),
}


def _usage():
    lines = ["usage: sqk COMMAND [ARGS]   (sqk COMMAND --help for a command's options)", "",
             "commands:"]
    lines += [f"  {name:8s} {help_}" for name, (_, help_) in COMMANDS.items()]
    return "\n".join(lines)


def main(argv=None):
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv or argv[0] in ("-h", "--help", "help"):
        print(_usage())
        return 0
    cmd, rest = argv[0], argv[1:]
    if cmd not in COMMANDS:
        print(f"sqk: unknown command {cmd!r}\n\n{_usage()}", file=sys.stderr)
        return 2
    module = importlib.import_module(COMMANDS[cmd][0])
    if module.__name__ == "numeric.tools.pattern_cli":
        return module.main([cmd] + rest)
    code = module.main(rest)
    return 0 if code is None else int(code)


if __name__ == "__main__":
    sys.exit(main())
