"""Figures of the energy path: the hysteresis of a sweep up and back down
(:func:`numeric.patterns.energy_hysteresis.hysteresis`), from its plain dict."""
from __future__ import annotations

import numpy as np

__all__ = ["hysteresis_figure", "hysteresis_loop"]


def hysteresis_loop(sweep):
    """``(c_down, c_up)`` of a sweep dict: from the first jump of the down sweep (its lowest
    cos(omega)) to the last jump of the up sweep, where both branches are stable; None when
    a sweep did not jump."""
    if not sweep["jumps_up"] or not sweep["jumps_down"]:
        return None
    return min(sweep["jumps_down"]), max(sweep["jumps_up"])


def hysteresis_figure(sweep, path=None, title=None):
    """Matplotlib figure of a hysteresis sweep: energy against cos(omega) for both sweeps
    (inadmissible states, panels interpenetrating, drawn hollow) and below it the largest
    panel overlap depth of each state, the jumps marked by dotted lines and the loop shaded;
    written as a PNG to ``path`` when given (then closed).
    ``sweep``: the dict with keys ``cos_omega``, ``up``, ``down``, ``overlap_up``,
    ``overlap_down``, ``jumps_up``, ``jumps_down``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    c = np.array(sweep["cos_omega"])
    fig, (ax, bx) = plt.subplots(2, 1, figsize=(7, 6), sharex=True,
                                 gridspec_kw=dict(height_ratios=(2, 1)))
    loop = hysteresis_loop(sweep)
    for key, col, lab in (("up", "C0", "sweep up (from the undeployed state)"),
                          ("down", "C3", "sweep back down")):
        E = np.array(sweep[key])
        ov = np.array(sweep["overlap_" + key])
        bad = ov > 0
        ax.plot(c, E, "-", color=col, lw=1.2, label=lab)
        ax.plot(c[~bad], E[~bad], "o", color=col, ms=3)
        ax.plot(c[bad], E[bad], "o", mfc="none", color=col, ms=4)
        bx.plot(c, ov, "o-", color=col, ms=3, lw=1, label=lab)
    for key, col, what in (("jumps_up", "C0", "jump up"), ("jumps_down", "C3", "jump down")):
        for i, j in enumerate(sweep[key]):
            for a in (ax, bx):
                a.axvline(j, color=col, ls=":", lw=1, label=what if a is ax and i == 0 else None)
    if loop is not None:
        for a in (ax, bx):
            a.axvspan(loop[0], loop[1], color="0.9", zorder=0,
                      label="hysteresis loop" if a is ax else None)
    ax.set_ylabel("multispring energy E")
    ax.set_title(title or "energy path swept up and back down")
    ax.legend(fontsize=8)
    bx.set_xlabel(r"$\cos\omega$")
    bx.set_ylabel("panel overlap depth")
    bx.text(0.01, 0.95, "hollow markers above: panels interpenetrate (overlap > 0)",
            transform=bx.transAxes, fontsize=7, va="top")
    fig.tight_layout()
    if path is not None:
        fig.savefig(path, dpi=130)
        plt.close(fig)
    return fig
