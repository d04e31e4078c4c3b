"""Export of patterns and deployed configurations: JSON, Wavefront OBJ, PNG plots.

JSON schema (one object)::

    {"K": float, "M": int, "N": int, "side": float, "cos_omega": float | null,
     "panels": [{"id": [i, j], "corners": [[x, y, z], [x, y, z], [x, y, z], [x, y, z]]}, ...],
     "residual": float}

Points are 3D, on the sphere of radius 1/sqrt(K) centred at the origin (K = 0: the plane
z = 0).  The panel order is ``tess.panel_ids`` (rows bottom to top, columns left to right)
and the corner order bottom-left, bottom-right, top-right, top-left, in every export of one
tessellation.  ``cos_omega`` is null for the undeployed pattern; ``residual`` is the pattern
residual (pattern) or the largest hinge gap (configuration).

OBJ: one vertex per panel corner, one quad face per panel, same order.
PNG: matplotlib with the Agg backend; ``view="pattern"`` draws the panels in the gnomonic chart
centred on the square (geodesic edges stay straight), ``view="3d"`` a 3D view.
"""
from __future__ import annotations

import json
import math

import numpy as np

__all__ = ["pattern_json", "configuration_json", "obj_text", "plot", "validate_json",
           "write_outputs"]


def _doc(K, M, N, side, cos_omega, panel_ids, corners, residual):
    return {"K": float(K), "M": int(M), "N": int(N), "side": float(side),
            "cos_omega": None if cos_omega is None else float(cos_omega),
            "panels": [{"id": [int(i), int(j)],
                        "corners": [[float(c) for c in pt] for pt in corners[k]]}
                       for k, (i, j) in enumerate(panel_ids)],
            "residual": float(residual)}


def pattern_json(tess):
    """JSON text of the undeployed pattern."""
    return json.dumps(_doc(tess.K, tess.M, tess.N, tess.side, None, tess.panel_ids,
                           tess.corners(), tess.residual))


def configuration_json(config):
    """JSON text of a deployed configuration (residual = largest hinge gap)."""
    t = config.tess
    return json.dumps(_doc(t.K, t.M, t.N, t.side, config.cos_omega, t.panel_ids,
                           config.corners, config.max_residual))


def validate_json(text, extensions=False):
    """Check a JSON export against the schema; returns the parsed object or raises ValueError.

    ``extensions=True`` accepts extra keys beside the schema's (the energy exports add
    ``energy``, ``spring_length``, ``springs`` and per-panel ``rest_corners``); the schema's
    own keys are always required and checked.
    """
    doc = json.loads(text)
    keys = {"K", "M", "N", "side", "cos_omega", "panels", "residual"}
    if not keys <= set(doc) or (not extensions and set(doc) != keys):
        raise ValueError(f"keys {sorted(doc)} != {sorted(keys)}")
    for k in ("K", "side", "residual"):
        if not isinstance(doc[k], float):
            raise ValueError(f"{k} must be a float")
    for k in ("M", "N"):
        if not isinstance(doc[k], int):
            raise ValueError(f"{k} must be an int")
    if doc["cos_omega"] is not None and not isinstance(doc["cos_omega"], float):
        raise ValueError("cos_omega must be a float or null")
    if len(doc["panels"]) != doc["M"] * doc["N"]:
        raise ValueError("there must be M*N panels")
    K = doc["K"]
    for p in doc["panels"]:
        pkeys = set(p)
        if (not {"id", "corners"} <= pkeys or (not extensions and pkeys != {"id", "corners"})
                or len(p["id"]) != 2 or len(p["corners"]) != 4):
            raise ValueError(f"bad panel entry {p}")
        for c in p["corners"]:
            if len(c) != 3 or not all(isinstance(v, float) for v in c):
                raise ValueError("corners must be 3 floats")
            if K == 0:
                if c[2] != 0.0:
                    raise ValueError("K = 0: corners must lie in the plane z = 0")
            elif abs(math.sqrt(sum(v * v for v in c)) * math.sqrt(K) - 1) > 1e-9:
                raise ValueError("corner not on the sphere of radius 1/sqrt(K)")
    return doc


def obj_text(corners, panel_ids):
    """Wavefront OBJ: 4 vertices and one quad face per panel."""
    lines = ["# sqk panels: one quad per panel, corners BL BR TR TL"]
    for pts in corners:
        for x, y, z in pts:
            lines.append(f"v {float(x):.17g} {float(y):.17g} {float(z):.17g}")
    for k, (i, j) in enumerate(panel_ids):
        b = 4 * k + 1
        lines.append(f"g P_{i}_{j}")
        lines.append(f"f {b} {b + 1} {b + 2} {b + 3}")
    return "\n".join(lines) + "\n"


def _chart(pts, K):
    """Gnomonic (right, up) coordinates ``(y/x, z/x)/sqrt(K)`` for K > 0 (the square faces
    +x; geodesics are straight lines), ``(x, y)`` for K = 0."""
    if K == 0:
        return pts[..., 0], pts[..., 1]
    rk = math.sqrt(K)
    return pts[..., 1] / pts[..., 0] / rk, pts[..., 2] / pts[..., 0] / rk


def plot(corners, K, path, view="pattern", title=None, ref_corners=None):
    """Write a PNG of the panels (``view`` = "pattern" or "3d")."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Polygon

    if view not in ("pattern", "3d"):
        raise ValueError(f"view must be 'pattern' or '3d', got {view!r}")
    fig = plt.figure(figsize=(5, 5), dpi=100)
    if view == "pattern":
        ax = fig.add_subplot(111)
        u, v = _chart(np.asarray(corners, dtype=float), float(K))
        for k in range(len(u)):
            ax.add_patch(Polygon(np.stack([u[k], v[k]], axis=1), closed=True,
                                 facecolor="#9ecae1", edgecolor="k", lw=0.6))
        ax.set_xlim(u.min() - 0.05 * np.ptp(u), u.max() + 0.05 * np.ptp(u))
        ax.set_ylim(v.min() - 0.05 * np.ptp(v), v.max() + 0.05 * np.ptp(v))
        ax.set_aspect("equal")
    else:
        from mpl_toolkits.mplot3d.art3d import Poly3DCollection

        ax = fig.add_subplot(111, projection="3d")
        c = np.asarray(corners, dtype=float)
        ax.add_collection3d(Poly3DCollection(list(c), facecolor="#9ecae1", edgecolor="k",
                                             linewidths=0.4))
        lo, hi = c.reshape(-1, 3).min(axis=0), c.reshape(-1, 3).max(axis=0)
        mid, r = (lo + hi) / 2, max(hi - lo) / 2 or 1.0
        ax.set_xlim(mid[0] - r, mid[0] + r)
        ax.set_ylim(mid[1] - r, mid[1] + r)
        ax.set_zlim(mid[2] - r, mid[2] + r)
    if title:
        ax.set_title(title)
    fig.savefig(path)
    plt.close(fig)
    return path


def write_outputs(obj, out=None, png=None, objfile=None, view="pattern", title=None):
    """Write JSON / PNG / OBJ for a Tessellation or Configuration; returns the JSON text."""
    text = obj.to_json()
    if out:
        with open(out, "w") as fh:
            fh.write(text)
    corners = obj.corners() if callable(getattr(obj, "corners", None)) else obj.corners
    K = obj.K if hasattr(obj, "K") else obj.tess.K
    if png:
        plot(corners, K, png, view=view, title=title)
    if objfile:
        with open(objfile, "w") as fh:
            fh.write(obj.to_obj())
    return text
