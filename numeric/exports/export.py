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
PNG: matplotlib ``Figure`` objects (never pyplot's global state, so a notebook's backend is left
alone).  ``view="pattern"`` draws the panels in the gnomonic chart centred on the square
(geodesic edges stay straight; SM Fig. S4), ``view="3d"`` the shell with equal axes seen from
outside along its mean outward normal, the sphere faint behind it and the open hinges in red
(main text Fig. 2(c)); :func:`combined_figure` puts pattern, shell and loop function side by
side (main text Fig. 2(b)-(d)).  ``draw_*`` draw on given axes.
"""
from __future__ import annotations

import json
import math
import os

import numpy as np

from numeric.input.numbers import real_input_float, show_number

__all__ = ["pattern_json", "configuration_json", "obj_text", "plot", "validate_json",
           "write_outputs", "figure", "combined", "combined_figure", "draw_shell",
           "draw_pattern", "draw_loop", "outward_normal", "panel_normals", "view_angles",
           "hinge_gaps", "hinge_points", "corners_arg", "curvature_arg"]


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
            elif K < 0:
                if abs((c[0] * c[0] - c[1] * c[1] - c[2] * c[2]) * -K - 1) > 1e-9 or c[0] <= 0:
                    raise ValueError("corner not on the hyperboloid x^2 - y^2 - z^2 = 1/|K|, "
                                     "x > 0")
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
    """Gnomonic (right, up) coordinates ``(y/x, z/x)/sqrt(|K|)`` for K != 0 (the square
    faces +x; geodesics are straight lines: the Beltrami-Klein chart for K < 0), ``(x, y)``
    for K = 0."""
    if K == 0:
        return pts[..., 0], pts[..., 1]
    rk = math.sqrt(abs(K))
    return pts[..., 1] / pts[..., 0] / rk, pts[..., 2] / pts[..., 0] / rk


# ----------------------------------------------------------------------------------------
# argument checks shared by the plotting and STL writers
# ----------------------------------------------------------------------------------------
def corners_arg(corners, name="corners"):
    """``corners`` as a float ``(P, 4, 3)`` array with P >= 1 and finite entries, else
    ValueError naming ``name``."""
    try:
        c = np.asarray(corners, dtype=float)
    except (TypeError, ValueError, OverflowError):
        raise ValueError(f"{name} must be a (P, 4, 3) array of finite real numbers") from None
    if c.ndim != 3 or c.shape[1:] != (4, 3) or c.shape[0] == 0:
        raise ValueError(f"{name} must have shape (P, 4, 3) with P >= 1 (panels, corners BL BR "
                         f"TR TL, xyz), got shape {c.shape}")
    if not np.all(np.isfinite(c)):
        raise ValueError(f"{name} must be finite (no NaN or inf)")
    return c


def curvature_arg(K):
    """The curvature ``K`` as a finite float (numbers per the package's input rule; K < 0:
    corners on the hyperboloid x^2 - y^2 - z^2 = 1/|K|, Minkowski coordinates)."""
    k = real_input_float(K, "curvature K", "(-inf, inf)")
    if np.ndim(k) != 0 or not math.isfinite(float(k)):
        raise ValueError(f"curvature K must be one finite real number, got {show_number(K)}")
    return float(k)


def _unit(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


# ----------------------------------------------------------------------------------------
# geometry of a view
# ----------------------------------------------------------------------------------------
def outward_normal(corners, K):
    """The shell's mean outward normal: the normalised mean of the panel centroids (K > 0;
    the sphere of radius 1/sqrt(K) is centred at the origin), ``(0, 0, 1)`` for K = 0 (the
    plane z = 0).  ValueError if the centroids average to the centre of the sphere."""
    c = corners_arg(corners)
    if curvature_arg(K) == 0:
        return np.array([0.0, 0.0, 1.0])
    m = c.mean(axis=1).mean(axis=0)
    n = float(np.linalg.norm(m))
    if not n > 1e-12 * float(np.abs(c).max()):
        raise ValueError("corners: the panel centroids average to the centre of the sphere; "
                         "the shell has no mean outward normal")
    return m / n


def panel_normals(corners, K):
    """Unit normal of every panel, ``(P, 3)``: the direction of the cross product of the two
    diagonals, oriented outward (positive dot product with the panel centroid for K > 0,
    with +z for K = 0)."""
    c = corners_arg(corners)
    K = curvature_arg(K)
    nrm = np.cross(c[:, 2] - c[:, 0], c[:, 3] - c[:, 1])
    length = np.linalg.norm(nrm, axis=1)
    if not np.all(length > 0):
        raise ValueError(f"corners: panel {int(np.argmin(length))} is degenerate (its diagonals "
                         "are parallel); it has no normal")
    nrm = nrm / length[:, None]
    ref = np.broadcast_to([0.0, 0.0, 1.0], nrm.shape) if K == 0 else c.mean(axis=1)
    flip = np.einsum("ij,ij->i", nrm, ref) < 0
    nrm[flip] *= -1
    return nrm


def view_angles(normal):
    """matplotlib ``(elev, azim)`` in degrees of a camera on the ray ``normal`` from the
    centre of the axes (the eye direction is (cos e cos a, cos e sin a, sin e))."""
    n = np.asarray(normal, dtype=float)
    if n.shape != (3,) or not np.all(np.isfinite(n)) or not np.linalg.norm(n) > 0:
        raise ValueError("normal must be a finite nonzero 3-vector")
    n = n / np.linalg.norm(n)
    elev = math.degrees(math.asin(max(-1.0, min(1.0, n[2]))))
    azim = -90.0 if math.hypot(n[0], n[1]) < 1e-12 else math.degrees(math.atan2(n[1], n[0]))
    return elev, azim


def hinge_gaps(config):
    """The open ends of the disconnected hinges of a deployed configuration (eq:supp-sp-comp):
    a list of ``(point_a, point_b, gap, (id_a, id_b))``, one per ``config.disconnected``
    hinge ``(vertex, panel_a, panel_b)``: the hinge vertex as placed with panel a and with
    panel b (3D, same units as ``config.corners``), the gap ``config.residuals[k]`` and the
    two panel ids."""
    try:
        tess, disc, res = config.tess, list(config.disconnected), list(config.residuals)
        pv, ids = np.asarray(tess.layout.panel_vertices), tess.panel_ids
    except (AttributeError, TypeError):
        raise ValueError("config must be a deployed Configuration (with tess, corners, "
                         "residuals and disconnected)") from None
    cor = corners_arg(config.corners, "config.corners")
    out = []
    for (v, a, b), g in zip(disc, res):
        ka, kb = list(pv[a]).index(v), list(pv[b]).index(v)
        out.append((cor[a, ka], cor[b, kb], float(g), (tuple(ids[a]), tuple(ids[b]))))
    return out


def hinge_points(tess):
    """The hinge vertices of an undeployed pattern, ``(H, 3)`` (from ``tess.hinges()``)."""
    try:
        pairs = tess.hinges()
        c = corners_arg(tess.corners(), "tess.corners()")
    except (AttributeError, TypeError):
        raise ValueError("tess must be a Tessellation (with hinges() and corners())") from None
    return np.array([c[a, ka] for (a, ka), _ in pairs]).reshape(-1, 3)


# ----------------------------------------------------------------------------------------
# drawing on given axes
# ----------------------------------------------------------------------------------------
_FACE = np.array([0.62, 0.79, 0.88])   # panel colour (light blue)
_CUT = "#b2182b"                       # cuts and open hinges (red)


def _shade(normals, eye):
    """Panel colours lit from a light near the eye (Lambert, with an ambient part)."""
    up = np.array([0.0, 0.0, 1.0]) if abs(eye[2]) < 0.9 else np.array([0.0, 1.0, 0.0])
    light = _unit(eye + 0.3 * _unit(np.cross(eye, np.cross(up, eye)) + 1e-300))
    lam = np.clip(normals @ light, 0.0, 1.0)
    rgb = _FACE[None, :] * (0.7 + 0.3 * lam[:, None])
    return np.concatenate([rgb, np.ones((len(rgb), 1))], axis=1)


def _cap(n, R, angle, nt=18, nphi=61):
    """Points of the spherical cap of radius ``R`` and angular radius ``angle`` about ``n``."""
    e1 = _unit(np.cross(n, [1.0, 0, 0] if abs(n[0]) < 0.9 else [0, 1.0, 0]))
    e2 = np.cross(n, e1)
    t, p = np.meshgrid(np.linspace(0, angle, nt), np.linspace(0, 2 * math.pi, nphi),
                       indexing="ij")
    return R * (np.cos(t)[..., None] * n + np.sin(t)[..., None]
                * (np.cos(p)[..., None] * e1 + np.sin(p)[..., None] * e2))


def draw_shell(ax, corners, K, gaps=None, ref_corners=None, sphere=True, gap_tol=None):
    """Draw panels ``corners`` (P, 4, 3) on the 3D axes ``ax`` as the paper draws a shell:
    equal data ranges on the three axes (``set_box_aspect``), seen from outside along
    :func:`outward_normal` (orthographic), the sphere of radius 1/sqrt(K) faint behind it
    (K > 0, ``sphere``), ``ref_corners`` (same shape) as grey outlines, and the hinge gaps
    ``gaps`` (:func:`hinge_gaps`) larger than ``gap_tol`` (default 1e-9 x the size of the
    shell) as red segments, with the largest gap written in the lower left corner.
    Returns ``ax``."""
    from mpl_toolkits.mplot3d.art3d import Line3DCollection, Poly3DCollection

    if not callable(getattr(ax, "add_collection3d", None)):
        raise ValueError(f"ax must be a 3D matplotlib Axes (projection='3d'), got "
                         f"{type(ax).__name__}")
    c = corners_arg(corners)
    K = curvature_arg(K)
    n = outward_normal(c, K)
    pts = [c.reshape(-1, 3)]
    ax.computed_zorder = False  # drawing order: sphere, reference, panels, gaps
    if K > 0 and sphere:
        R = 1 / math.sqrt(K)
        ang = float(np.arccos(np.clip(_unit(pts[0]) @ n, -1, 1)).max())
        S = _cap(n, 0.995 * R, min(math.pi, 1.3 * ang + 0.06))
        ax.plot_surface(S[..., 0], S[..., 1], S[..., 2], color="0.7", alpha=0.18, linewidth=0,
                        shade=False, zorder=0)
        ax.plot_wireframe(S[..., 0], S[..., 1], S[..., 2], rstride=3, cstride=5, color="0.5",
                          alpha=0.22, linewidth=0.3, zorder=0)
        pts.append(S.reshape(-1, 3))
    if ref_corners is not None:
        r = corners_arg(ref_corners, "ref_corners")
        ax.add_collection3d(Line3DCollection([np.vstack([q, q[:1]]) for q in r],
                                             colors="0.55", linewidths=0.5, zorder=1))
        pts.append(r.reshape(-1, 3))
    ax.add_collection3d(Poly3DCollection(list(c), facecolors=_shade(panel_normals(c, K), n),
                                         edgecolors="k", linewidths=0.4, zorder=2))
    size = float(np.ptp(pts[0], axis=0).max()) or 1.0
    gaps = None if gaps is None else _gaps_arg(gaps)
    if gaps:
        tol = 1e-9 * size
        if gap_tol is not None:
            tol = real_input_float(gap_tol, "gap_tol", "[0, inf)")
            if np.ndim(tol) != 0 or tol < 0:
                raise ValueError(f"gap_tol must be one number >= 0, got {show_number(gap_tol)}")
            tol = float(tol)
        worst = max(gaps, key=lambda g: g[2])
        opened = [g for g in gaps if g[2] > tol]
        for pa, pb, _, _ in opened:
            seg = np.array([pa, pb], dtype=float)
            ax.plot(seg[:, 0], seg[:, 1], seg[:, 2], color=_CUT, lw=2.0, zorder=3)
            ax.scatter(seg[:, 0], seg[:, 1], seg[:, 2], color=_CUT, s=9, depthshade=False,
                       zorder=3)
        ia, ib = worst[3]
        ax.text2D(0.02, 0.02, f"largest hinge gap {worst[2]:.3g} (P{list(ia)} | P{list(ib)})\n"
                  f"{len(opened)} of {len(gaps)} disconnected hinges open",
                  transform=ax.transAxes, fontsize=8, color=_CUT if opened else "k")
    allp = np.vstack(pts)
    lo, hi = allp.min(axis=0), allp.max(axis=0)
    mid, r = (lo + hi) / 2, float(np.max(hi - lo)) / 2 or 1.0
    ax.set_xlim(mid[0] - r, mid[0] + r)
    ax.set_ylim(mid[1] - r, mid[1] + r)
    ax.set_zlim(mid[2] - r, mid[2] + r)
    ax.set_box_aspect((1, 1, 1), zoom=1.35)
    elev, azim = view_angles(n)
    ax.view_init(elev=elev, azim=azim)
    ax.set_proj_type("ortho")
    ax.set_axis_off()
    return ax


def _gaps_arg(gaps):
    """``gaps`` (:func:`hinge_gaps`) checked: a list of (point, point, gap >= 0, (id, id))."""
    out = []
    try:
        for pa, pb, g, ids in gaps:
            seg = np.asarray([pa, pb], dtype=float)
            g = float(g)
            if seg.shape != (2, 3) or not np.all(np.isfinite(seg)) or not g >= 0 \
                    or not math.isfinite(g) or len(ids) != 2:
                raise ValueError
            out.append((seg[0], seg[1], g, (tuple(ids[0]), tuple(ids[1]))))
    except (TypeError, ValueError, OverflowError):
        raise ValueError("gaps must be a list of (point_a, point_b, gap, (id_a, id_b)) as "
                         "hinge_gaps(config) returns them (finite 3D points, gap >= 0)") from None
    return out


def _points_arg(points, name):
    try:
        h = np.asarray(points, dtype=float)
    except (TypeError, ValueError, OverflowError):
        h = None
    if h is None or h.ndim != 2 or h.shape[1] != 3 or not np.all(np.isfinite(h)):
        raise ValueError(f"{name} must be an (H, 3) array of finite 3D points")
    return h


def _hull(p):
    """Convex hull of 2D points (monotone chain), counter-clockwise, no repeated point."""
    p = sorted(set(map(tuple, p)))
    if len(p) < 3:
        return np.array(p)

    def half(seq):
        h = []
        for q in seq:
            while len(h) >= 2 and ((h[-1][0] - h[-2][0]) * (q[1] - h[-2][1])
                                   - (h[-1][1] - h[-2][1]) * (q[0] - h[-2][0])) <= 0:
                h.pop()
            h.append(q)
        return h[:-1]

    return np.array(half(p) + half(p[::-1]))


def _dist_to_polygon(x, poly):
    """Distance of the points ``x`` (n, 2) to the boundary of the closed polygon ``poly``."""
    a, b = poly, np.roll(poly, -1, axis=0)
    ab = b - a
    t = np.clip(np.einsum("nkj,kj->nk", x[:, None, :] - a[None], ab)
                / np.maximum(np.einsum("kj,kj->k", ab, ab), 1e-300), 0, 1)
    proj = a[None] + t[..., None] * ab[None]
    return np.linalg.norm(x[:, None, :] - proj, axis=2).min(axis=1)


def draw_pattern(ax, corners, K, hinges=None):
    """Draw the undeployed panels ``corners`` (P, 4, 3) on the 2D axes ``ax`` as in SM
    Fig. S4: the gnomonic chart ``(y/x, z/x)/sqrt(K)`` centred on the square (K > 0; geodesic
    edges are straight), the plane ``(x, y)`` for K = 0; equal aspect; the cuts (panel edges
    inside the pattern) in red, the outline in black, ``hinges`` ((H, 3) points) as dots.
    Returns ``ax``."""
    from matplotlib.collections import LineCollection, PolyCollection

    if not callable(getattr(ax, "add_collection", None)) or hasattr(ax, "add_collection3d"):
        raise ValueError(f"ax must be a 2D matplotlib Axes, got {type(ax).__name__}")
    c = corners_arg(corners)
    K = curvature_arg(K)
    if K > 0 and not np.all(c[..., 0] > 0):
        raise ValueError("corners: the pattern chart is centred on +x and needs every corner "
                         "in the hemisphere x > 0")
    u, v = _chart(c, K)
    quads = np.stack([u, v], axis=-1)
    ax.add_collection(PolyCollection(list(quads), facecolors=[_FACE], edgecolors="none"))
    seg = np.stack([quads, np.roll(quads, -1, axis=1)], axis=2).reshape(-1, 2, 2)
    size = max(float(np.ptp(u)), float(np.ptp(v))) or 1.0
    hull = _hull(quads.reshape(-1, 2))
    if len(hull) >= 3:
        d = np.maximum(_dist_to_polygon(seg[:, 0], hull), _dist_to_polygon(seg[:, 1], hull))
        d = np.maximum(d, _dist_to_polygon(seg.mean(axis=1), hull))
        outer = d < 1e-7 * size
    else:
        outer = np.zeros(len(seg), dtype=bool)
    ax.add_collection(LineCollection(list(seg[~outer]), colors=_CUT, linewidths=0.9))
    ax.add_collection(LineCollection(list(seg[outer]), colors="k", linewidths=1.3))
    if hinges is not None:
        h = _points_arg(hinges, "hinges")
        hu, hv = _chart(h, K)
        ax.plot(hu, hv, "o", color="k", ms=2.2)
    pad = 0.04 * size
    ax.set_xlim(float(u.min()) - pad, float(u.max()) + pad)
    ax.set_ylim(float(v.min()) - pad, float(v.max()) + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("y/(x√K)" if K > 0 else "x")
    ax.set_ylabel("z/(x√K)" if K > 0 else "y")
    ax.tick_params(labelsize=7)
    return ax


def draw_loop(ax, loop, mark=None, n=400):
    """Draw the loop function g(x) of ``loop`` (:class:`numeric.slits.loop.Loop`, x =
    cos(omega)) on its domain with the diagonal g(x) = x and the compatible states on it
    (eq:supp-sp-comp, main text Fig. 2(d)); ``mark``: a state drawn as a dotted vertical
    line.  Returns ``ax``."""
    if not callable(getattr(ax, "axvline", None)):
        raise ValueError(f"ax must be a matplotlib Axes, got {type(ax).__name__}")
    try:
        lo, hi = (float(t) for t in loop.domain())
        states = [float(s) for s in loop.compatible_states()]
        if not isinstance(n, (int, np.integer)) or isinstance(n, bool) or not 2 <= n <= 10**6:
            raise ValueError(f"n must be an integer in [2, 1000000], got {n!r}")
        x = np.linspace(lo, hi, int(n))
        g = np.asarray(loop(x), dtype=float)
    except (AttributeError, TypeError):
        raise ValueError("loop must be a Loop (callable on arrays, with domain() and "
                         "compatible_states())") from None
    ax.plot(x, g, color="C0", lw=1.6, label="g(x)")
    ax.plot([lo, hi], [lo, hi], "k--", lw=0.8, label="g(x) = x")
    ax.plot(states, states, "o", color=_CUT, ms=5, label="compatible states", zorder=3)
    for s in states:
        ax.annotate(f"{round(s, 10) + 0.0:.4g}", (s, s), textcoords="offset points",
                    xytext=(5, -11), fontsize=7, color=_CUT)
    if mark is not None:
        m = real_input_float(mark, "mark", f"[{lo:.6g}, {hi:.6g}]")
        if np.ndim(m) != 0:
            raise ValueError(f"mark must be one number, got {show_number(mark)}")
        ax.axvline(float(m), color="0.4", ls=":", lw=1.0, label=f"cos ω = {float(m):.3g}")
    ax.set_xlim(lo, hi)
    ax.set_xlabel("x = cos ω")
    ax.set_ylabel("g(x)")
    ax.legend(fontsize=7, loc="lower right")
    return ax


# ----------------------------------------------------------------------------------------
# figures and PNG files
# ----------------------------------------------------------------------------------------
def _save(fig, path, dpi):
    """Write ``fig`` as PNG to ``path`` (a file name or a binary file object)."""
    if not (isinstance(path, (str, os.PathLike)) or callable(getattr(path, "write", None))):
        raise ValueError(f"path must be a file name or a binary file object, got "
                         f"{type(path).__name__}")
    try:
        fig.savefig(path, format="png", dpi=dpi)
    except OSError as err:
        raise ValueError(f"path {str(path)!r}: cannot write the PNG ({err.strerror or err})") \
            from None
    return path


def figure(view="pattern", corners=None, K=0, title=None, ref_corners=None, gaps=None,
           hinges=None, size=5.0):
    """A matplotlib ``Figure`` (not registered with pyplot) of one view of the panels:
    ``view="pattern"`` (:func:`draw_pattern`) or ``"3d"`` (:func:`draw_shell`)."""
    from matplotlib.figure import Figure

    if view not in ("pattern", "3d"):
        raise ValueError(f"view must be 'pattern' or '3d', got {view!r}")
    fig = Figure(figsize=(size, size))
    if view == "pattern":
        ax = draw_pattern(fig.add_subplot(111), corners, K, hinges=hinges)
    else:
        ax = draw_shell(fig.add_subplot(111, projection="3d"), corners, K, gaps=gaps,
                        ref_corners=ref_corners)
    if title:
        ax.set_title(str(title))
    fig.tight_layout() if view == "pattern" else fig.subplots_adjust(0, 0, 1, 0.94)
    return fig


def plot(corners, K, path, view="pattern", title=None, ref_corners=None, gaps=None,
         hinges=None, dpi=100):
    """Write a PNG of the panels to ``path`` (file name or binary file object): ``view`` =
    "pattern" (gnomonic chart, :func:`draw_pattern`) or "3d" (:func:`draw_shell`; ``gaps``
    from :func:`hinge_gaps` drawn in red, ``ref_corners`` as outlines).  Returns ``path``."""
    return _save(figure(view, corners, K, title, ref_corners, gaps, hinges), path, dpi)


def combined(tess, cos_omega, title=None):
    """Figure like main text Fig. 2(b)-(d) (not registered with pyplot): the pattern
    ``tess`` in its chart, the shell deployed at ``cos_omega`` (``tess.deploy``) with its
    hinge gaps, and the loop function ``tess.loop()`` with the compatible states and
    ``cos_omega`` marked.  Three axes."""
    from matplotlib.figure import Figure

    try:
        config = tess.deploy(cos_omega)
        loop = tess.loop()
        K, corners = tess.K, tess.corners()
    except AttributeError:
        raise ValueError("tess must be a Tessellation (with deploy, loop and corners)") from None
    fig = Figure(figsize=(13.5, 4.6))
    a1 = draw_pattern(fig.add_subplot(1, 3, 1), corners, K, hinges=hinge_points(tess))
    a1.set_title("pattern (undeployed)", fontsize=10)
    a2 = draw_shell(fig.add_subplot(1, 3, 2, projection="3d"), config.corners, K,
                    gaps=hinge_gaps(config))
    a2.set_title(f"deployed, cos ω = {float(config.cos_omega):.4g}", fontsize=10)
    a3 = draw_loop(fig.add_subplot(1, 3, 3), loop, mark=config.cos_omega)
    a3.set_title("loop function around P[2,2]", fontsize=10)
    if title:
        fig.suptitle(str(title))
    fig.subplots_adjust(left=0.05, right=0.98, bottom=0.12, top=0.86, wspace=0.12)
    return fig


def combined_figure(tess, cos_omega, path, title=None, dpi=110):
    """Write :func:`combined` as a PNG to ``path``; returns ``path``."""
    return _save(combined(tess, cos_omega, title), path, dpi)


def write_outputs(obj, out=None, png=None, objfile=None, view="pattern", title=None):
    """Write JSON / PNG / OBJ for a Tessellation or Configuration; returns the JSON text."""
    text = obj.to_json()
    if out:
        with open(out, "w") as fh:
            fh.write(text)
    corners = obj.corners() if callable(getattr(obj, "corners", None)) else obj.corners
    K = obj.K if hasattr(obj, "K") else obj.tess.K
    if png:
        deployed = hasattr(obj, "disconnected")
        plot(corners, K, png, view=view, title=title,
             gaps=hinge_gaps(obj) if deployed and view == "3d" else None,
             hinges=hinge_points(obj) if not deployed and view == "pattern" else None)
    if objfile:
        with open(objfile, "w") as fh:
            fh.write(obj.to_obj())
    return text
