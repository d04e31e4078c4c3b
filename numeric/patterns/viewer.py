"""The interactive deployment viewer: one self-contained HTML file (plotly, every script
embedded) with the deployed shell in 3D over a slider in cos(omega), the sphere faintly, open hinges
marked with their gap, and the energy curve and the loop function linked to the slider.

:func:`figure` builds the plotly figure, :func:`write_html` writes it (``Tessellation.to_html``);
``sqk view`` (:mod:`numeric.tools.viewer`) is the command line and takes screenshots in a real
browser.  Imports the patterns layer below it and plotly; nothing of the tools.
"""
from __future__ import annotations

import math
import os

import numpy as np

from numeric.patterns.energy_inputs import cos_values
from numeric.patterns.inputs import int_option, pattern_arg
from numeric.patterns.progress import Progress
from numeric.patterns.states import compatible_states, feasible_interval

__all__ = ["figure", "write_html", "frame_values", "check_html_path", "DEFAULT_STEPS",
           "MAX_STEPS", "MAX_PANELS", "MAX_PANEL_FRAMES", "OPEN_GAP", "CURVE_POINTS"]

#: slider positions of the default sequence of states
DEFAULT_STEPS = 21
#: most slider positions (each is a full copy of the shell in the file)
MAX_STEPS = 501
#: most panels of a viewer (the file holds every panel of every frame)
MAX_PANELS = 2500
#: most panels summed over all slider positions (the size of the file)
MAX_PANEL_FRAMES = 200_000
#: a disconnected hinge with a gap above OPEN_GAP * side is drawn open (red)
OPEN_GAP = 1e-6
#: points of the energy and gap curves between the first and the last state
CURVE_POINTS = 81

_PANEL_COLOR = "#7fb3d5"
_EDGE_COLOR = "#1b2631"
_OPEN_COLOR = "#e0182d"
_CLOSED_COLOR = "#8c8c8c"
_SURFACE_COLOR = "#b8c4cc"

#: glue run after the frames are added: ``#frame=K`` in the URL moves the slider to frame K
_GLUE = """
var gd = document.getElementById('{plot_id}');
function sqkGoToFrame() {
  var m = /frame=(\\d+)/.exec(window.location.hash || '');
  if (!m) { return; }
  Plotly.animate(gd, [m[1]], {mode: 'immediate', frame: {duration: 0, redraw: true},
                              transition: {duration: 0}});
}
sqkGoToFrame();
window.addEventListener('hashchange', sqkGoToFrame);
"""


# ----------------------------------------------------------------------------------------
# inputs
# ----------------------------------------------------------------------------------------
def _flag(value, name):
    if not isinstance(value, (bool, np.bool_)):
        raise ValueError(f"{name} must be True or False, got {value!r}")
    return bool(value)


def _check_tess(tess):
    pattern_arg(tess)
    n = int(tess.M) * int(tess.N)
    if n > MAX_PANELS:
        raise ValueError(f"tess has {tess.M} x {tess.N} = {n} panels; the viewer draws at most "
                         f"{MAX_PANELS} panels (MAX_PANELS)")
    return tess


def frame_values(tess, cos_omegas=None, steps=DEFAULT_STEPS):
    """The states cos(omega) of the slider, a list of floats.

    ``cos_omegas=None``: ``steps`` (an integer from 2 to :data:`MAX_STEPS`) equally spaced
    values from the undeployed state -1 to ``c_r``, the upper end of the feasible domain
    ``[-1, c_r]`` of the whole relaxed tessellation (:func:`feasible_interval`).  Otherwise a
    non-decreasing sequence of numbers in ``[-1, c_r]`` (numbers by the package's input rule,
    or a comma-separated text in the safe grammar), 1 to :data:`MAX_STEPS` values.  At most
    :data:`MAX_PANEL_FRAMES` panels over all positions.
    """
    _check_tess(tess)
    c_r = float(feasible_interval(tess)[1])
    if cos_omegas is None:
        vals = np.linspace(-1.0, c_r, int_option(steps, "steps", 2, MAX_STEPS)).tolist()
        vals[-1] = c_r
    elif not isinstance(cos_omegas, (list, tuple, np.ndarray, str)):
        raise ValueError(f"cos_omegas must be a sequence of cos(omega) values in [-1, {c_r!r}] "
                         f"or None (use steps= for a number of slider positions), got "
                         f"{cos_omegas!r}")
    else:
        vals = [float(v) for v in cos_values(cos_omegas, "cos_omegas")[0]]
        if not 1 <= len(vals) <= MAX_STEPS:
            raise ValueError(f"cos_omegas must hold 1 to {MAX_STEPS} values, got {len(vals)}")
        if vals[-1] > c_r:
            raise ValueError(f"cos_omegas must lie in the feasible domain [-1, {c_r!r}] of "
                             f"this tessellation, got {vals[-1]!r}")
    if len(vals) * tess.M * tess.N > MAX_PANEL_FRAMES:
        raise ValueError(f"steps: {len(vals)} slider positions of {tess.M * tess.N} panels "
                         f"exceed {MAX_PANEL_FRAMES} panels in all (MAX_PANEL_FRAMES)")
    return vals


# ----------------------------------------------------------------------------------------
# geometry of one frame
# ----------------------------------------------------------------------------------------
def _triangles(n_panels):
    """Mesh3d indices: panel p (corners 4p .. 4p+3, cyclic) is two triangles."""
    base = np.repeat(4 * np.arange(n_panels), 2)        # triangles (0, 1, 2), (0, 2, 3)
    step = np.tile([0, 1], n_panels)
    return base, base + 1 + step, base + 2 + step


def _polyline(corners):
    """Closed panel outlines as one line trace: (x, y, z) lists with ``None`` breaks."""
    out = ([], [], [])
    for quad in corners:
        for axis in range(3):
            out[axis].extend([float(q[axis]) for q in quad] + [float(quad[0][axis]), None])
    return out


def _hinges(cfg, side):
    """Disconnected hinges of ``cfg``: midpoints, colours, sizes, hover texts and the
    segments between the two images of the open ones."""
    tess = cfg.tess
    pv = tess.layout.panel_vertices
    ids = tess.panel_ids
    mid, color, size, text = [], [], [], []
    seg = ([], [], [])
    for (v, a, b), gap in zip(cfg.disconnected, cfg.residuals):
        pa = cfg.corners[a][list(pv[a]).index(v)]
        pb = cfg.corners[b][list(pv[b]).index(v)]
        gap = float(gap)
        is_open = gap > OPEN_GAP * side
        mid.append(0.5 * (pa + pb))
        color.append(_OPEN_COLOR if is_open else _CLOSED_COLOR)
        size.append(6 if is_open else 3)
        pa_id, pb_id = ids[a], ids[b]
        text.append(f"hinge between P[{pa_id[0]},{pa_id[1]}] and P[{pb_id[0]},{pb_id[1]}]"
                    f"<br>gap = {gap:.3e}" + ("" if is_open else " (closed)"))
        if is_open:
            for axis in range(3):
                seg[axis].extend([float(pa[axis]), float(pb[axis]), None])
    mid = np.array(mid, dtype=float).reshape(-1, 3)
    return mid, color, size, text, seg


def _frame_geometry(cfg, side):
    """Everything of one frame that changes with cos(omega)."""
    cor = np.asarray(cfg.corners, dtype=float)
    mid, color, size, text, seg = _hinges(cfg, side)
    return dict(points=cor.reshape(-1, 3), edges=_polyline(cor), mid=mid, color=color, size=size, text=text,
                seg=seg, max_gap=float(cfg.max_residual))


# ----------------------------------------------------------------------------------------
# the faint reference surface and the camera
# ----------------------------------------------------------------------------------------
def _basis(d):
    """Two unit vectors completing the unit vector ``d`` to an orthonormal basis."""
    helper = np.array([0.0, 0.0, 1.0]) if abs(d[2]) < 0.9 else np.array([0.0, 1.0, 0.0])
    e1 = np.cross(d, helper)
    e1 /= np.linalg.norm(e1)
    return e1, np.cross(d, e1)


def _surface(tess, all_points):
    """The sphere |y| = 1/sqrt(K) as a cap just larger than the shell (K > 0), the part of the
    hyperboloid under it (K < 0), or the part of the plane z = 0 under the shell (K = 0): ``(x,
    y, z, normal)`` grids and the outward normal at the shell."""
    K = float(tess.K)
    if K == 0:
        lo, hi = all_points.min(axis=0), all_points.max(axis=0)
        pad = 0.08 * max(float(np.max(hi - lo)), 1e-12)
        X, Y = np.meshgrid([lo[0] - pad, hi[0] + pad], [lo[1] - pad, hi[1] + pad])
        return X, Y, np.zeros_like(X), np.array([0.0, 0.0, 1.0])
    if K < 0:   # the sheet x = sqrt(1/|K| + y^2 + z^2) over the shell (Minkowski coordinates)
        lo, hi = all_points[:, 1:].min(axis=0), all_points[:, 1:].max(axis=0)
        pad = 0.08 * max(float(np.max(hi - lo)), 1e-12)
        Y, Z = np.meshgrid(np.linspace(lo[0] - pad, hi[0] + pad, 25),
                           np.linspace(lo[1] - pad, hi[1] + pad, 25))
        d = all_points.mean(axis=0)
        return np.sqrt(-1.0 / K + Y * Y + Z * Z), Y, Z, d / np.linalg.norm(d)
    R = 1.0 / math.sqrt(K)
    d = all_points.mean(axis=0)
    d = d / np.linalg.norm(d) if np.linalg.norm(d) > 0 else np.array([1.0, 0.0, 0.0])
    unit = all_points / np.linalg.norm(all_points, axis=1)[:, None]
    cap = float(np.max(np.arccos(np.clip(unit @ d, -1.0, 1.0))))
    cap = min(math.pi, cap + 0.08 + 0.1 * cap)
    e1, e2 = _basis(d)
    th = np.linspace(0.0, cap, 25)[:, None]
    ph = np.linspace(0.0, 2 * math.pi, 49)[None, :]
    P = R * (np.cos(th)[..., None] * d + np.sin(th)[..., None] *
             (np.cos(ph)[..., None] * e1 + np.sin(ph)[..., None] * e2))
    return P[..., 0], P[..., 1], P[..., 2], d


def _scene_layout(all_points, surf, normal):
    """Equal axis ranges around the shell and the surface, a camera on the outward side."""
    pts = np.vstack([all_points, np.stack([s.ravel() for s in surf], axis=1)])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    c = 0.5 * (lo + hi)
    half = 0.5 * max(float(np.max(hi - lo)), 1e-12) * 1.05
    axis = dict(showbackground=False, showgrid=False, zeroline=False, showticklabels=False,
                title="", showspikes=False)
    e1, _ = _basis(normal)
    eye = normal + 0.35 * e1 + np.array([0.0, 0.0, 0.25])
    eye = 1.45 * eye / np.linalg.norm(eye)
    return dict(
        xaxis=dict(range=[c[0] - half, c[0] + half], **axis),
        yaxis=dict(range=[c[1] - half, c[1] + half], **axis),
        zaxis=dict(range=[c[2] - half, c[2] + half], **axis),
        aspectmode="cube",
        camera=dict(eye=dict(x=float(eye[0]), y=float(eye[1]), z=float(eye[2])),
                    up=dict(x=0, y=0, z=1)))


# ----------------------------------------------------------------------------------------
# the 2D curves
# ----------------------------------------------------------------------------------------
def _curve_grid(values):
    """The frames' states plus CURVE_POINTS equally spaced ones between the first and the last,
    sorted (a continuation path for the energy)."""
    lo, hi = values[0], values[-1]
    grid = set(values)
    if hi > lo:
        grid.update(np.linspace(lo, hi, CURVE_POINTS).tolist())
    return sorted(grid)


def _states(tess):
    """The compatible states (floats), or ``[]`` with a note when they are not isolated."""
    from numeric.patterns.errors import FloppyTessellationError, IncompatibleCountError

    try:
        return [float(x) for x in compatible_states(tess)], ""
    except FloppyTessellationError:
        return [], "floppy: every state is compatible"
    except IncompatibleCountError:
        return [], "compatible states not found"


def _energy_curve(tess, grid, progress):
    from numeric.patterns.energy import energy_path

    recs = energy_path(tess, grid, model="multispring", progress=progress, configurations=False)
    return {float(r.cos_omega): float(r.energy) for r in recs}


def _loop_curve(tess, grid, gaps):
    """3 x 3: ``("loop", xs, g(xs))`` on a dense grid; otherwise ``("gap", grid, max gap)``."""
    if (tess.M, tess.N) == (3, 3):
        from numeric.patterns.propagation import loop_of

        L = loop_of(tess)
        lo, hi = L.domain()
        xs = np.linspace(float(lo), float(hi), 8 * CURVE_POINTS + 1)
        return "loop", xs, np.asarray(L(xs), dtype=float), L
    return "gap", np.array(grid), np.array([gaps[x] for x in grid]), None


# ----------------------------------------------------------------------------------------
# the figure
# ----------------------------------------------------------------------------------------
def figure(tess, cos_omegas=None, energy=True, loop=True, progress=False, steps=DEFAULT_STEPS):
    """The plotly Figure of the viewer (module docstring): frame ``k`` (named ``str(k)``) is
    the relaxed tessellation at the ``k``-th state of :func:`frame_values` ``(tess,
    cos_omegas, steps)``; ``energy`` / ``loop`` (True or False) add the energy panel and the
    loop (3 x 3) or hinge-gap panel; ``progress`` (True or False) shows tqdm bars on stderr.
    Raises ``ValueError`` for bad arguments, a :class:`numeric.patterns.errors.ConvergenceError`
    when the energy path cannot be followed (``energy=False`` skips it)."""
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    from numeric.patterns.placement import deploy

    energy = _flag(energy, "energy")
    loop = _flag(loop, "loop")
    progress = _flag(progress, "progress")
    values = frame_values(tess, cos_omegas, steps)
    side = float(tess.side)
    grid = _curve_grid(values) if (energy or loop) else list(values)
    wanted = set(values)
    need = sorted(wanted | set(grid)) if loop and (tess.M, tess.N) != (3, 3) else values
    bar = Progress(progress, "deploy")
    geo, gaps = {}, {}
    try:
        for c in need:
            cfg = deploy(tess, c)
            gaps[c] = float(cfg.max_residual)
            if c in wanted:
                geo[c] = _frame_geometry(cfg, side)
            bar.fraction(len(gaps) / len(need))
    finally:
        bar.close()
    states, note = _states(tess)
    E = _energy_curve(tess, grid, progress) if energy else None
    curve = _loop_curve(tess, grid, gaps) if loop else None

    panels2d = [p for p, on in (("energy", energy), ("loop", loop)) if on]
    if panels2d:
        rows = len(panels2d)
        specs = [[{"type": "scene", "rowspan": rows}, {"type": "xy"}]] + \
                [[None, {"type": "xy"}] for _ in range(rows - 1)]
        fig = make_subplots(rows=rows, cols=2, specs=specs, column_widths=[0.62, 0.38],
                            horizontal_spacing=0.06, vertical_spacing=0.14)
    else:
        fig = make_subplots(rows=1, cols=1, specs=[[{"type": "scene"}]])

    first = geo[values[0]]
    all_points = np.vstack([geo[c]["points"] for c in values])
    sx, sy, sz, normal = _surface(tess, all_points)
    fig.add_trace(go.Surface(x=sx, y=sy, z=sz, opacity=0.18, showscale=False,
                             colorscale=[[0, _SURFACE_COLOR], [1, _SURFACE_COLOR]],
                             hoverinfo="skip", name="sphere" if float(tess.K) > 0 else "plane",
                             showlegend=False, lighting=dict(ambient=0.9)), row=1, col=1)
    I, J, Kt = _triangles(len(first["points"]) // 4)
    hover = [f"P[{p[0]},{p[1]}]" for p in tess.panel_ids for _ in range(4)]
    dynamic = []  # (trace index, function(frame geometry, c) -> trace update)

    def add(trace, update, row=1, col=1):
        fig.add_trace(trace, row=row, col=col)
        dynamic.append((len(fig.data) - 1, update))

    add(go.Mesh3d(x=first["points"][:, 0], y=first["points"][:, 1], z=first["points"][:, 2],
                  i=I, j=J, k=Kt, color=_PANEL_COLOR, opacity=1.0,
                  flatshading=True, hovertext=hover, hoverinfo="text", name="panels",
                  lighting=dict(ambient=0.75, diffuse=0.5, specular=0.1)),
        lambda g, c: dict(type="mesh3d", x=g["points"][:, 0], y=g["points"][:, 1],
                          z=g["points"][:, 2]))
    add(go.Scatter3d(x=first["edges"][0], y=first["edges"][1], z=first["edges"][2],
                     mode="lines", line=dict(color=_EDGE_COLOR, width=3), hoverinfo="skip",
                     name="edges", showlegend=False),
        lambda g, c: dict(type="scatter3d", x=g["edges"][0], y=g["edges"][1],
                          z=g["edges"][2]))
    add(go.Scatter3d(x=first["seg"][0], y=first["seg"][1], z=first["seg"][2], mode="lines",
                     line=dict(color=_OPEN_COLOR, width=6), hoverinfo="skip",
                     name="hinge gaps", showlegend=False),
        lambda g, c: dict(type="scatter3d", x=g["seg"][0], y=g["seg"][1], z=g["seg"][2]))
    add(go.Scatter3d(x=first["mid"][:, 0], y=first["mid"][:, 1], z=first["mid"][:, 2],
                     mode="markers", marker=dict(color=first["color"], size=first["size"]),
                     hovertext=first["text"], hoverinfo="text", name="disconnected hinges",
                     showlegend=False),
        lambda g, c: dict(type="scatter3d", x=g["mid"][:, 0], y=g["mid"][:, 1],
                          z=g["mid"][:, 2], marker=dict(color=g["color"], size=g["size"]),
                          hovertext=g["text"]))
    row = 1
    if energy:
        xs = np.array(grid)
        fig.add_trace(go.Scatter(x=xs, y=[E[x] for x in grid], mode="lines",
                                 line=dict(color="#1f4e79", width=2), name="energy",
                                 showlegend=False, hovertemplate="cos ω = %{x:.4f}<br>"
                                 "E = %{y:.4e}<extra></extra>"), row=row, col=2)
        add(go.Scatter(x=[values[0]], y=[E[values[0]]], mode="markers",
                       marker=dict(color=_OPEN_COLOR, size=11), showlegend=False,
                       hoverinfo="skip", name="current state"),
            lambda g, c: dict(type="scatter", x=[c], y=[E[c]]), row=row, col=2)
        fig.update_xaxes(title_text="cos ω", range=_pad(values), row=row, col=2)
        fig.update_yaxes(title_text="multispring energy E", exponentformat="power", row=row, col=2)
        _mark_states(fig, states, row)
        row += 1
    if loop:
        kind, xs, ys, L = curve
        fig.add_trace(go.Scatter(x=xs, y=ys, mode="lines", line=dict(color="#1f4e79", width=2),
                                 showlegend=False, name="g" if kind == "loop" else "max gap",
                                 hovertemplate="cos ω = %{x:.4f}<br>" +
                                 ("g = " if kind == "loop" else "max gap = ") +
                                 "%{y:.4e}<extra></extra>"), row=row, col=2)
        if kind == "loop":
            fig.add_trace(go.Scatter(x=[xs[0], xs[-1]], y=[xs[0], xs[-1]], mode="lines",
                                     line=dict(color="#999999", dash="dash", width=1),
                                     hoverinfo="skip", showlegend=False, name="g = x"),
                          row=row, col=2)
            top = float(xs[-1])   # the loop's own c_r; the bisected one may differ in the last bits
            cur = lambda c: float(L(min(c, top)))
        else:
            cur = lambda c: gaps[c]
        add(go.Scatter(x=[values[0]], y=[cur(values[0])], mode="markers",
                       marker=dict(color=_OPEN_COLOR, size=11), showlegend=False,
                       hoverinfo="skip", name="current state"),
            lambda g, c: dict(type="scatter", x=[c], y=[cur(c)]), row=row, col=2)
        fig.update_xaxes(title_text="cos ω", range=_pad(values), row=row, col=2)
        fig.update_yaxes(title_text="loop function g(cos ω)" if kind == "loop"
                         else "largest hinge gap", row=row, col=2)
        _mark_states(fig, states, row)

    title = (f"{tess.M} x {tess.N} SQK tessellation, K = {float(tess.K):.4g}, side = "
             f"{side:.4g}" + (f"; compatible states: {', '.join(f'{x:.4g}' for x in states)}"
                              if states else (f"; {note}" if note else "")))
    frames = []
    for n, c in enumerate(values):
        g = geo[c]
        frames.append(go.Frame(name=str(n), data=[up(g, c) for _, up in dynamic],
                               traces=[idx for idx, _ in dynamic],
                               layout=dict(title=dict(text=_frame_title(title, c, g)))))
    fig.frames = frames
    fig.update_layout(
        title=dict(text=_frame_title(title, values[0], first), x=0.02, font=dict(size=14)),
        scene=_scene_layout(all_points, (sx, sy, sz), normal),
        paper_bgcolor="white", plot_bgcolor="white", margin=dict(l=10, r=20, t=70, b=10),
        sliders=[dict(active=0, x=0.02, len=0.95, y=0.0, yanchor="top", pad=dict(t=30),
                      currentvalue=dict(prefix="cos ω = ", font=dict(size=13)),
                      steps=[dict(label=f"{c:.3f}", method="animate",
                                  args=[[str(n)], dict(mode="immediate", transition=dict(
                                      duration=0), frame=dict(duration=0, redraw=True))])
                             for n, c in enumerate(values)])],
        updatemenus=[dict(type="buttons", direction="left", x=0.02, y=0.0, xanchor="right",
                          yanchor="top", pad=dict(t=35, r=10), showactive=False, buttons=[
                              dict(label="▶", method="animate",
                                   args=[None, dict(fromcurrent=True, mode="immediate",
                                                    frame=dict(duration=250, redraw=True),
                                                    transition=dict(duration=0))]),
                              dict(label="❚❚", method="animate",
                                   args=[[None], dict(mode="immediate",
                                                      frame=dict(duration=0, redraw=False),
                                                      transition=dict(duration=0))])])])
    return fig


def _pad(values):
    lo, hi = values[0], values[-1]
    w = max(hi - lo, 1e-3)
    return [lo - 0.03 * w, hi + 0.03 * w]


def _mark_states(fig, states, row):
    for x in states:
        fig.add_vline(x=x, line=dict(color="#2e8b57", dash="dot", width=1.5), row=row, col=2)


def _frame_title(title, c, g):
    omega = math.degrees(math.acos(max(-1.0, min(1.0, c))))
    return (f"{title}<br><sub>cos ω = {c:.4f} (ω = {omega:.1f}°), largest hinge gap "
            f"{g['max_gap']:.2e}</sub>")


def write_html(tess, path, cos_omegas=None, energy=True, loop=True, progress=False,
               steps=DEFAULT_STEPS):
    """Write the viewer of :func:`figure` to ``path`` as one self-contained HTML file (plotly.js
    embedded, no network needed); returns ``path``.  ``path`` is checked (the folder exists and
    is writable, the path is not a folder) before anything is computed."""
    if not isinstance(path, (str, os.PathLike)):
        raise ValueError(f"path must be a file name, got {path!r}")
    path = check_html_path(os.fspath(path))
    fig = figure(tess, cos_omegas, energy=energy, loop=loop, progress=progress, steps=steps)
    fig.write_html(path, include_plotlyjs=True, full_html=True, auto_play=False,
                   post_script=_GLUE, config=dict(displaylogo=False, responsive=True))
    return path


def check_html_path(path, name="path"):
    """``path`` if a file can be written there (its folder exists, it is not a folder), else a
    ValueError naming ``name`` -- checked before anything is computed."""
    folder = os.path.dirname(os.path.abspath(path))
    if os.path.isdir(path):
        raise ValueError(f"{name}: {path!r} is a folder, expected a file name")
    if not os.path.isdir(folder):
        raise ValueError(f"{name}: cannot write {path!r}: the folder {folder!r} does not exist")
    if not os.access(folder, os.W_OK):
        raise ValueError(f"{name}: cannot write {path!r}: the folder {folder!r} is not writable")
    return path
