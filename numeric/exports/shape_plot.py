"""Picture of a shape design (SM Fig. 4, Fig. S8): the undeployed pattern and the deployed
shell on the sphere with the target circle ``x = lam`` drawn, side by side (PNG)."""
from __future__ import annotations

import math

import numpy as np

__all__ = ["shape_figure", "energy_figure"]


def _panels(ax, corners, **kw):
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    ax.add_collection3d(Poly3DCollection(list(corners), **kw))


def shape_figure(rest, deployed, lam, path, K=1.0, title=None, energy=None):
    """Write ``path`` (PNG): left the pattern ``rest`` (P, 4, 3), right the shell
    ``deployed`` (P, 4, 3) with the circle ``x = lam`` of the sphere of radius 1/sqrt(K);
    ``energy = (cos_omegas, energies, cos_omega_star)`` adds the energy path as a third
    panel."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    R = 1 / math.sqrt(K)
    cols = 2 if energy is None else 3
    fig = plt.figure(figsize=(5.5 * cols, 5.2))
    if energy is not None:
        _energy_axes(fig.add_subplot(1, 3, 3), *energy)
    for k, (C, name) in enumerate(((rest, "pattern"), (deployed, "deployed at omega*"))):
        ax = fig.add_subplot(1, cols, k + 1, projection="3d")
        _panels(ax, C, facecolor="#7fa7d9", edgecolor="#1f3b63", linewidths=0.6, alpha=0.95)
        if k == 1:
            t = np.linspace(0, 2 * math.pi, 361)
            rho = math.sqrt(max(R * R - lam * lam, 0.0))
            ax.plot(np.full_like(t, lam), rho * np.cos(t), rho * np.sin(t), color="#d62728",
                    lw=1.5, label=f"target circle x = {lam:g}")
            ax.legend(loc="lower left", fontsize=8)
        ax.set_title(name)
        pts = np.asarray(C, dtype=float).reshape(-1, 3)
        mid = 0.5 * (pts.max(axis=0) + pts.min(axis=0))
        half = 0.55 * float(np.max(pts.max(axis=0) - pts.min(axis=0)))
        if k == 1:
            half = max(half, 0.55 * 2 * math.sqrt(max(R * R - lam * lam, 0.0)))
        for setter, m in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), mid):
            setter(m - half, m + half)
        ax.set_box_aspect((1, 1, 1))
        ax.view_init(elev=15, azim=-30 if k == 1 else 0)
        ax.set_axis_off()
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _energy_axes(ax, cos_omegas, energies, cos_omega_star, title=None):
    x = np.asarray(cos_omegas, dtype=float)
    E = np.asarray(energies, dtype=float)
    ax.plot(x, E, "o-", ms=3, color="#1f77b4", label="multispring energy (path)")
    i = int(np.argmin(np.abs(x - cos_omega_star)))
    ax.plot([x[0], x[i]], [0.0, 0.0], "s", color="#d62728", ms=7,
            label="compatible states (energy 0)")
    ax.axvline(cos_omega_star, color="#d62728", lw=0.8, ls="--")
    if E[i] > 1e-12 * max(float(E.max()), 1e-300):
        ax.annotate(f"the path does not reach it:\nE = {E[i]:.2e} at omega*", (x[i], E[i]),
                    xytext=(-150, -30), textcoords="offset points", fontsize=8,
                    arrowprops={"arrowstyle": "->", "lw": 0.8})
    ax.set_xlabel("cos(omega)")
    ax.set_ylabel("energy")
    ax.legend(fontsize=8)
    ax.set_title(title or "energy along the deployment path", fontsize=9)


def energy_figure(cos_omegas, energies, cos_omega_star, path, title=None):
    """Write ``path`` (PNG): the multispring energy along the deployment path, the two
    compatible states (cos(omega) = -1 and cos(omega*)) marked."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 3.6))
    _energy_axes(ax, cos_omegas, energies, cos_omega_star, title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
