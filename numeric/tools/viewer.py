"""Interactive deployment viewer: one self-contained HTML file (``sqk view``,
``Tessellation.to_html``).

The file shows the relaxed tessellation deployed at a sequence of states cos(omega) from the
undeployed state -1 to the far end of the feasible domain ``[-1, c_r]``
(:func:`numeric.patterns.states.feasible_interval`, SM Sec. IV), with a slider and a play
button over the states.  Every slider position is one plotly frame that updates all linked
traces at once:

* a 3D scene: the rigid panels of :func:`numeric.patterns.placement.deploy` (each quad two
  triangles of one ``Mesh3d``, edges as lines), the sphere ``|y| = 1/sqrt(K)`` drawn faintly
  (the part under the shell; the plane ``z = 0`` at K = 0), and the disconnected hinges of
  eq:supp-sp-comp: a red marker and a red segment between the two images of an open hinge
  (gap above :data:`OPEN_GAP` times the side), a small grey marker at a closed one, the gap
  in the hover text;
* the multispring energy along the deployment path (eq:supp-sp-energy, SM Sec. VI,
  :func:`numeric.patterns.energy.energy_path`) with a marker at the current state;
* the loop function g(cos omega) of the 3 x 3 loop around P[2,2] (eq:sp-comp; 3 x 3
  tessellations, with the diagonal g = x) or, for larger patterns, the largest hinge gap of
  the relaxed tessellation (eq:supp-sp-comp), with a marker at the current state.

The compatible states (Theorem 1, :func:`numeric.patterns.states.compatible_states`) are
dotted vertical lines in both 2D panels.  plotly.js is embedded in the file (no network).  A
URL fragment ``#frame=K`` (0-based) opens the file at slider position K.

Public: :func:`figure` (the plotly Figure), :func:`write_html` (the file), :func:`main`
(``sqk view``), :func:`frame_values` (the states of the slider), :func:`build_parser`,
:func:`find_browser` and :func:`screenshot` (a PNG of a viewer at one slider position taken
by headless Chromium).
"""
from __future__ import annotations

import json
import os
import sys

from numeric.patterns.inputs import int_option
from numeric.patterns.states import feasible_interval
from numeric.patterns.viewer import (CURVE_POINTS, DEFAULT_STEPS, MAX_PANEL_FRAMES, MAX_PANELS,
                                     MAX_STEPS, OPEN_GAP, figure, frame_values, write_html)
from numeric.tools.args import (CommandError, Parser, add_quiet, guard, integer,
                                output_path, with_progress)
from numeric.tools.pattern_cli import add_pattern_arguments

__all__ = ["figure", "write_html", "frame_values", "find_browser", "screenshot", "main",
           "build_parser", "DEFAULT_STEPS",
           "MAX_STEPS", "MAX_PANELS", "MAX_PANEL_FRAMES", "OPEN_GAP", "CURVE_POINTS"]


# ----------------------------------------------------------------------------------------
# screenshots in a real browser
# ----------------------------------------------------------------------------------------
def find_browser():
    """The Chromium executable on the PATH (``chromium`` or ``chromium-browser``), or None."""
    import shutil

    return shutil.which("chromium") or shutil.which("chromium-browser")


def screenshot(html_path, png_path, frame=0, size=(1200, 800), budget_ms=5000, browser=None):
    """A PNG of the viewer ``html_path`` at slider position ``frame`` (an integer >= 0, sent
    as ``#frame=K``), taken by headless Chromium (``browser``: its executable, default
    :func:`find_browser`) in a window of ``size`` = (width, height) pixels (100 to 4000
    each) after ``budget_ms`` (100 to 60000) milliseconds of virtual time; returns
    ``png_path``.  ``ValueError`` for bad arguments or when no browser is found;
    ``OSError`` when the browser fails to write the file."""
    import pathlib
    import subprocess
    import tempfile

    if not isinstance(html_path, (str, os.PathLike)) or not os.path.isfile(html_path):
        raise ValueError(f"html_path must be an existing HTML file, got {html_path!r}")
    if not isinstance(png_path, (str, os.PathLike)):
        raise ValueError(f"png_path must be a file name, got {png_path!r}")
    png_path = output_path(os.fspath(png_path))
    frame = int_option(frame, "frame", 0, MAX_STEPS - 1)
    if not (isinstance(size, (tuple, list)) and len(size) == 2):
        raise ValueError(f"size must be a pair (width, height) of pixels, got {size!r}")
    w, h = (int_option(v, "size", 100, 4000) for v in size)
    budget_ms = int_option(budget_ms, "budget_ms", 100, 60000)
    browser = browser or find_browser()
    if not browser:
        raise ValueError("no browser found: install chromium (or pass browser=...)")
    url = pathlib.Path(html_path).resolve().as_uri() + f"#frame={frame}"
    if os.path.exists(png_path):
        os.remove(png_path)
    with tempfile.TemporaryDirectory() as profile:
        cmd = [browser, "--headless=new", "--disable-gpu", "--no-sandbox", "--hide-scrollbars",
               f"--user-data-dir={profile}", f"--window-size={w},{h}",
               f"--virtual-time-budget={budget_ms}", f"--screenshot={os.path.abspath(png_path)}",
               url]
        try:
            subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                           timeout=120 + budget_ms / 1000, check=False)
        except subprocess.TimeoutExpired:
            raise OSError(f"the browser did not finish the screenshot of {html_path!r}") from None
    if not os.path.isfile(png_path):
        raise OSError(f"the browser wrote no screenshot of {html_path!r}")
    return png_path


# ----------------------------------------------------------------------------------------
# sqk view
# ----------------------------------------------------------------------------------------
_DESCRIPTION = (
    "Write an interactive, self-contained HTML viewer of the deployment of an M x N pattern: "
    "the 3D shell with a slider and a play button over cos(omega) from the undeployed state "
    "-1 to the end of the feasible domain, the sphere (the plane at K = 0), the open hinges, "
    "the multispring energy and the loop function (3 x 3) or the largest hinge gap, with the "
    "compatible states marked.\n\nNumbers use the safe grammar (pi/3, 1/sqrt(2), 2**-3). "
    "--kb/--kd take one number or a comma list of (M-1)(N-1) values, row by row (q = 1 first, "
    "p = 1..M-1 inside).")


def build_parser(prog="sqk view"):
    """The argument parser of ``sqk view``."""
    p = Parser(prog, _DESCRIPTION, (
        "sqk view --M 5 --N 5 --side pi/3 --kb 0.4 --out deploy.html",
        "sqk view --M 3 --N 3 --side pi/3 --kb 0.4 --steps 41 --out loop.html"))
    add_pattern_arguments(p, 2, f"M*N <= {MAX_PANELS}")
    p.add_argument("--steps", default=str(DEFAULT_STEPS), type=integer(2, MAX_STEPS),
                   help=f"slider positions, 2 to {MAX_STEPS}")
    p.add_argument("--no-energy", dest="energy", action="store_false",
                   help="leave out the energy panel and skip the energy path (default: shown)")
    p.add_argument("--no-loop", dest="loop", action="store_false",
                   help="leave out the loop function / hinge gap panel (default: shown)")
    p.add_argument("--out", required=True, type=output_path, metavar="FILE",
                   help="the HTML file to write")
    add_quiet(p)
    return p


def _run(args):
    from numeric.patterns.pattern import Tessellation
    from numeric.tools.pattern_cli import ratios

    M, N = args.M, args.N
    if M * N > MAX_PANELS:
        raise CommandError(f"pattern too large for the viewer: {M} x {N} (at most "
                           f"{MAX_PANELS} panels)")
    kb = ratios(args.kb, M, N, "kb")
    kd = ratios(args.kd, M, N, "kd")
    show = not args.quiet
    tess = with_progress(Tessellation.square, M, N, args.side, args.K, kb=kb, kd=kd,
                         progress=show)
    write_html(tess, args.out, energy=args.energy, loop=args.loop, progress=show,
               steps=args.steps)
    c_r = float(feasible_interval(tess)[1])
    print(json.dumps({"command": "view", "M": M, "N": N, "out": args.out,
                      "frames": args.steps, "cos_omega": [-1.0, c_r],
                      "bytes": os.path.getsize(args.out)}))
    return 0


def main(argv=None, prog="sqk view"):
    """``sqk view ARGS``; returns the exit status."""
    argv = list(sys.argv[1:] if argv is None else argv)
    args = build_parser(prog).parse_args(argv)
    return guard(prog, _run, args)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
