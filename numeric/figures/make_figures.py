"""Regenerate the README figures: ``python -m numeric.figures.make_figures [--out DIR]``.

* ``loop_fig2d.png``   -- loop functions of the 3x3 pattern (side pi/3, K = 1, k = 0.4) and of
  its design compatible at cos(omega*) = 0, against the 45-degree line (main text Fig. 2(d));
* ``pattern_5x5.png``, ``deploy_5x5_cos0.png`` -- a 5x5 pattern and its relaxed deployment;
* ``energy_fig3a.png`` -- multispring energy of 5x5 shells for K = 1, 0.7, 0.4, 0 (Fig. 3(a));
* ``combined_3x3.png`` -- the 3x3 pattern designed compatible at cos(omega*) = 0: pattern,
  shell deployed at cos(omega) = 0 and loop function side by side (Fig. 2(b)-(d));
* ``hysteresis_12x12.png`` -- the multispring energy of the 12x12 shell (side pi/3, K = 1,
  k = 0.4) swept from cos(omega) = -1 to -0.2 and back, with the panel overlap depth
  (:func:`numeric.patterns.energy_hysteresis.hysteresis`).

Shells are drawn with equal axes, seen from outside along their mean outward normal, the
sphere faint behind them and open hinges in red (:func:`numeric.exports.export.draw_shell`).

The figures are written to ``--out DIR`` (default: the folder of this module, i.e. the
README figures of a source checkout); ``--only NAME ...`` makes a subset.  Works from an
installed copy: nothing is read from the source tree.
"""
from __future__ import annotations

import argparse
import contextlib
import io
import os
import sys
from pathlib import Path

import numpy as np

__all__ = ["main", "loop_figure", "combined_3x3", "hysteresis_12x12", "FIGURES", "HERE"]

HERE = Path(__file__).resolve().parent

#: figure name -> file name
FIGURES = {
    "loop": "loop_fig2d.png",
    "pattern": "pattern_5x5.png",
    "deploy": "deploy_5x5_cos0.png",
    "energy": "energy_fig3a.png",
    "combined": "combined_3x3.png",
    "hysteresis": "hysteresis_12x12.png",
}

#: the shape designs (SM Sec. VII), made only when named with --only (minutes each):
#: name -> (file, M, side / pi, omega* / pi, circle, title)
SHAPES = {
    "shape_s8": ("shape_s8.png", 6, 0.3, 0.5, 0.65, "Fig. S8 target"),
    "shape_dome": ("shape_dome.png", 6, 0.465, 0.6, -0.2, "Fig. 4 dome target"),
    "shape_s9": ("shape_s9.png", 6, 0.45, 0.7, 0.0, "Fig. S9 hemisphere target"),
}


def loop_figure(path=HERE / FIGURES["loop"]):
    """Loop functions g(x) of the 3x3 pattern and of its design at cos(omega*) = 0 with
    their compatible states (main text Fig. 2(d), eq:sp-comp) as a PNG at ``path``."""
    from matplotlib.figure import Figure

    from numeric.patterns.pattern import Tessellation

    base = Tessellation.square(3, 3, side=np.pi / 3, K=1, kb=0.4)
    designed = base.design(0.0).tess
    fig = Figure(figsize=(4.6, 4.4))
    ax = fig.add_subplot(111)
    for tess, label, colour in ((base, "k = 0.4", "C0"),
                                (designed, "designed, cos ω* = 0", "C1")):
        loop = tess.loop()
        lo, hi = (float(t) for t in loop.domain())
        x = np.linspace(lo, hi, 400)
        ax.plot(x, loop(x), color=colour, lw=1.6, label=label)
        states = [float(s) for s in loop.compatible_states()]
        ax.plot(states, states, "o", color=colour, mec="k", ms=6, zorder=3, clip_on=False)
    ax.plot([-1, 1], [-1, 1], "k--", lw=0.8, label="g(x) = x")
    ax.set_xlim(-1, 1)
    ax.set_ylim(-1, 1)
    ax.set_aspect("equal")
    ax.set_xlabel("x = cos ω")
    ax.set_ylabel("g(x)")
    ax.set_title("3×3 loop functions, compatible states (Fig. 2(d))", fontsize=10)
    ax.legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    fig.savefig(path, format="png", dpi=110)
    return path


def combined_3x3(path=HERE / FIGURES["combined"]):
    """The 3x3 pattern (side pi/3, K = 1, k = 0.4) designed compatible at cos(omega*) = 0:
    pattern, shell deployed at cos(omega) = 0 and loop function (main text Fig. 2(b)-(d),
    eq:supp-sp-opt-loop) as a PNG at ``path``."""
    from numeric.exports.export import combined_figure
    from numeric.patterns.pattern import Tessellation

    designed = Tessellation.square(3, 3, side=np.pi / 3, K=1, kb=0.4).design(0.0).tess
    return combined_figure(designed, 0.0, path,
                           title="3×3 pattern (side π/3, K = 1) designed compatible at "
                                 "cos ω* = 0")


def shape_design_figure(name, path):
    """The shape design ``name`` of :data:`SHAPES`: pattern, shell with the target circle and
    energy path, as a PNG at ``path``."""
    import math

    from numeric.exports.shape_plot import shape_figure
    from numeric.patterns.pattern import Tessellation
    from numeric.patterns.shape_checks import bistability

    _, M, s, w, lam, what = SHAPES[name]
    tess = Tessellation.square(M, M, s * math.pi, 1, kb=0.5)
    res = tess.design_shape(w * math.pi, circle=lam, raise_on_failure=False)
    b = bistability(res.tess, math.cos(w * math.pi))
    shape_figure(res.tess.corners(), res.configuration.corners, lam, path,
                 title=f"{what}: {M} x {M}, s = {s:g} pi, omega* = {w:g} pi, x = {lam:g}; best "
                       f"rim distance {res.max_circle_distance:.3f} (circle not reached), "
                       f"hinge gap {res.hinge_gap:.1e}",
                 energy=(b["cos_omegas"], b["energies"], math.cos(w * math.pi)))
    return path


def hysteresis_12x12(path=HERE / FIGURES["hysteresis"]):
    """The 12x12 shell's energy swept up to cos(omega) = -0.2 and back (41 grid values)."""
    import math

    from numeric.exports.energy_plot import hysteresis_figure
    from numeric.patterns.energy_hysteresis import hysteresis
    from numeric.patterns.pattern import Tessellation

    tess = Tessellation.square(12, 12, math.pi / 3, 1, kb=0.4)
    sweep = hysteresis(tess, list(np.linspace(-1, -0.2, 41)))
    lo, hi = sweep.loop()
    hysteresis_figure(sweep, str(path), title=f"12 x 12 shell (side pi/3, K = 1, k = 0.4): "
                                              f"hysteresis loop {lo:.3f} .. {hi:.3f}")
    return path


def _make(name, out):
    from numeric.tools import energy_cli, pattern_cli

    if name in SHAPES:
        shape_design_figure(name, str(out / SHAPES[name][0]))
        return 0
    path = str(out / FIGURES[name])
    if name == "loop":
        loop_figure(path)
        return 0
    if name == "combined":
        combined_3x3(path)
        return 0
    if name == "hysteresis":
        hysteresis_12x12(path)
        return 0
    if name == "pattern":
        return pattern_cli.main(["pattern", "--M", "5", "--N", "5", "--side", "pi/3", "--kb",
                                 "0.4", "--quiet", "--png", path])
    if name == "deploy":
        return pattern_cli.main(["deploy", "--M", "5", "--N", "5", "--side", "pi/3", "--kb",
                                 "0.4", "--cos-omega=0", "--view", "3d", "--quiet", "--png", path])
    return energy_cli.main(["--M", "5", "--N", "5", "--side", "pi/3", "--K", "1,0.7,0.4,0",
                            "--kb", "0.4", "--steps", "40", "--quiet", "--png", path])


def main(argv=None):
    """Write the figures; returns the exit status."""
    p = argparse.ArgumentParser(prog="python -m numeric.figures.make_figures",
                                description="Regenerate the README figures.",
                                allow_abbrev=False)
    p.add_argument("--out", default=str(HERE), metavar="DIR",
                   help="folder to write the PNGs into (created if its parent exists; "
                        "default: the folder of this module)")
    p.add_argument("--only", nargs="+", choices=list(FIGURES) + list(SHAPES), metavar="NAME",
                   help=f"make only these figures ({', '.join(FIGURES)}; the shape designs "
                        f"{', '.join(SHAPES)} are made only when named)")
    args = p.parse_args(argv)
    out = Path(args.out)
    prog = p.prog
    if out.exists() and not out.is_dir():
        print(f"{prog}: error: --out {args.out!r} is not a folder", file=sys.stderr)
        return 2
    if not out.exists():
        if not out.parent.is_dir():
            print(f"{prog}: error: --out {args.out!r}: the folder {str(out.parent)!r} does "
                  "not exist", file=sys.stderr)
            return 2
        out.mkdir()
    if not os.access(out, os.W_OK | os.X_OK):
        print(f"{prog}: error: --out {args.out!r} is not writable", file=sys.stderr)
        return 2
    for name in args.only or FIGURES:
        with contextlib.redirect_stdout(io.StringIO()):  # the commands' summaries
            code = _make(name, out)
        if code:
            print(f"{prog}: error: the {name} figure failed (exit status {code})",
                  file=sys.stderr)
            return code
        print(out / (SHAPES[name][0] if name in SHAPES else FIGURES[name]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
