"""The PNG map of a ``sqk sweep states`` run (matplotlib Agg): over the (kb, kd) grid, the
number of compatible states of each pattern (Theorem 1, SM eq:supp-sp-comp: -1 and at most
one more) and the position cos(omega*) of the second one.
"""
from __future__ import annotations

import math
import os

__all__ = ["plot_states", "valid_record", "MAX_MAP_ROWS", "RECORD_FIELDS"]

#: the most (side, K) pairs a map draws (one row each)
MAX_MAP_ROWS = 12
#: the fields every sweep record has
RECORD_FIELDS = ("kb", "kd", "K", "side", "states")


def _is_num(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def valid_record(rec):
    """True when ``rec`` is a sweep record: a dict with finite numbers ``kb, kd, K, side``
    and ``states`` a list of finite numbers or ``None`` (the pattern failed)."""
    if not isinstance(rec, dict) or any(k not in rec for k in RECORD_FIELDS):
        return False
    if not all(_is_num(rec[k]) for k in RECORD_FIELDS[:4]):
        return False
    st = rec["states"]
    return st is None or (isinstance(st, list) and all(_is_num(x) for x in st))


def _edges(vals):
    import numpy as np

    v = np.asarray(sorted(vals), dtype=float)
    if v.size == 1:
        h = 0.05 * max(abs(v[0]), 1e-3)
        return np.array([v[0] - h, v[0] + h])
    mid = 0.5 * (v[1:] + v[:-1])
    return np.concatenate([[v[0] - (mid[0] - v[0])], mid, [v[-1] + (v[-1] - mid[-1])]])


def plot_states(records, path, title=None):
    """A PNG map (matplotlib Agg) of sweep records over their (kb, kd) grid: per (side, K)
    one row with the number of compatible states (0 where the pattern failed) and the
    second compatible state cos(omega*) (blank where there is none).  At most
    :data:`MAX_MAP_ROWS` rows."""
    import numpy as np

    if isinstance(records, (str, bytes, dict)) or not hasattr(records, "__iter__"):
        raise ValueError(f"records must be a non-empty list of sweep records, got "
                         f"{records!r:.80}")
    records = list(records)
    if not isinstance(path, (str, os.PathLike)) or not str(path).strip():
        raise ValueError(f"path must be a file path, got {path!r}")
    if title is not None and not isinstance(title, str):
        raise ValueError(f"title must be a text or None, got {title!r}")
    if not records or not all(valid_record(r) for r in records):
        raise ValueError("records must be a non-empty list of sweep records")
    pairs = sorted({(float(r["side"]), float(r["K"])) for r in records})
    if len(pairs) > MAX_MAP_ROWS:
        raise ValueError(f"records: a map draws at most {MAX_MAP_ROWS} (side, K) pairs, got "
                         f"{len(pairs)}")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import BoundaryNorm, ListedColormap

    kbs = sorted({float(r["kb"]) for r in records})
    kds = sorted({float(r["kd"]) for r in records})
    ix = {v: i for i, v in enumerate(kbs)}
    iy = {v: i for i, v in enumerate(kds)}
    xe, ye = _edges(kbs), _edges(kds)
    cmap = ListedColormap(["0.8", "tab:orange", "tab:blue"])
    norm = BoundaryNorm([-0.5, 0.5, 1.5, 2.5], cmap.N)
    fig, axes = plt.subplots(len(pairs), 2, figsize=(9.0, 3.8 * len(pairs)), squeeze=False)
    for row, (side, K) in enumerate(pairs):
        count = np.full((len(kds), len(kbs)), np.nan)
        second = np.full((len(kds), len(kbs)), np.nan)
        for r in records:
            if (float(r["side"]), float(r["K"])) != (side, K):
                continue
            j, i = iy[float(r["kd"])], ix[float(r["kb"])]
            st = r["states"]
            count[j, i] = 0 if st is None else min(len(st), 2)
            if st is not None and len(st) >= 2:
                second[j, i] = sorted(st)[1]
        a0, a1 = axes[row]
        m0 = a0.pcolormesh(xe, ye, np.ma.masked_invalid(count), cmap=cmap, norm=norm)
        cb = fig.colorbar(m0, ax=a0, ticks=[0, 1, 2])
        cb.ax.set_yticklabels(["failed", "1", "2"])
        m1 = a1.pcolormesh(xe, ye, np.ma.masked_invalid(second), cmap="viridis",
                           vmin=-1.0, vmax=1.0)
        fig.colorbar(m1, ax=a1, label=r"second state $\cos\omega^*$")
        for ax, what in ((a0, "number of compatible states"), (a1, "second compatible state")):
            ax.set_xlabel(r"$k^b$")
            ax.set_ylabel(r"$k^d$")
            ax.set_title(f"{what}\nside {side:.6g}, K {K:.6g}", fontsize=9)
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
