"""Regenerate the README figures: ``python -m numeric.figures.make_figures``.

* ``loop_fig2d.png``   -- loop functions of the 3x3 pattern (side pi/3, K = 1, k = 0.4) and of
  its design compatible at cos(omega*) = 0, against the 45-degree line (main text Fig. 2(d));
* ``pattern_5x5.png``, ``deploy_5x5_cos0.png`` -- a 5x5 pattern and its relaxed deployment;
* ``energy_fig3a.png`` -- multispring energy of 5x5 shells for K = 1, 0.7, 0.4, 0 (Fig. 3(a)).
"""
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from numeric import Tessellation  # noqa: E402

HERE = Path(__file__).resolve().parent


def loop_figure(path=HERE / "loop_fig2d.png"):
    base = Tessellation.square(3, 3, side=np.pi / 3, K=1, kb=0.4)
    designed = base.design(0.0).tess
    fig, ax = plt.subplots(figsize=(4.6, 4.2))
    for tess, label in ((base, "k = 0.4"), (designed, "designed, cos ω* = 0")):
        loop = tess.loop()
        lo, hi = loop.domain()
        x = np.linspace(lo, hi, 400)
        ax.plot(x, loop(x), label=label)
        for s in loop.compatible_states():
            ax.plot([s], [s], "ko", ms=4)
    ax.plot([-1, 1], [-1, 1], "k--", lw=0.8, label="g(x) = x")
    ax.set_xlabel("x = cos β₁")
    ax.set_ylabel("g(x)")
    ax.set_title("3×3 loop functions (Fig. 2(d))")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main():
    from numeric.tools import energy_cli, pattern_cli

    loop_figure()
    pattern_cli.main(["pattern", "--M", "5", "--N", "5", "--side", "pi/3", "--kb", "0.4",
                      "--png", str(HERE / "pattern_5x5.png")])
    pattern_cli.main(["deploy", "--M", "5", "--N", "5", "--side", "pi/3", "--kb", "0.4",
                      "--cos-omega=0", "--view", "3d", "--png", str(HERE / "deploy_5x5_cos0.png")])
    energy_cli.main(["--M", "5", "--N", "5", "--side", "pi/3", "--K", "1,0.7,0.4,0", "--kb", "0.4",
                     "--steps", "40", "--png", str(HERE / "energy_fig3a.png")])


if __name__ == "__main__":
    main()
