"""Rendering for notebook display (IPython's ``_repr_png_``, ``_repr_html_``,
``_repr_latex_``) of patterns, configurations, slits, loops and proof steps.

Every function reads the attributes of the object it is given (no solver is imported) and
returns PNG bytes or an HTML / LaTeX string:

* :func:`tessellation_png` / :func:`tessellation_html` -- the pattern in its gnomonic chart
  (:func:`numeric.exports.export.draw_pattern`) and a table of M, N, K, side, residual;
* :func:`configuration_png` / :func:`configuration_html` -- the deployed shell
  (:func:`numeric.exports.export.draw_shell`, open hinges red) and M, N, K, side, cos(omega),
  largest hinge gap (eq:supp-sp-comp);
* :func:`slit_png` / :func:`slit_repr_html` -- the void F2 X1 F1 X2 of a slit (SM Sec. II,
  Fig. S2) at one state, drawn in the gnomonic chart about its centre (geodesic sides are
  straight) with the four angles alpha (F2), beta (X1), gamma (F1), delta (X2) labelled;
  :func:`slit_void_points` gives its vertices;
* :func:`loop_png` / :func:`loop_repr_html` -- g(x) against x with the diagonal and the
  compatible states (eq:supp-sp-comp);
* :func:`step_latex` / :func:`step_html` -- a proof step's claim and status.

Figures are matplotlib ``Figure`` objects, never pyplot's, so a notebook's backend is untouched.
"""
from __future__ import annotations

import base64
import html
import io
import math

import numpy as np

from numeric.exports.export import draw_loop, draw_pattern, draw_shell, hinge_gaps, hinge_points
from numeric.input.numbers import real_input_float

__all__ = ["figure_png", "png_img", "html_table", "tessellation_png", "tessellation_html",
           "configuration_png", "configuration_html", "slit_void_points", "slit_png",
           "slit_repr_html", "loop_png", "loop_repr_html", "step_latex", "step_html",
           "configuration_text"]

_DPI = 80


def _need(obj, name, what, *attrs):
    """ValueError naming ``name`` unless ``obj`` has every attribute in ``attrs``."""
    if not all(hasattr(obj, a) for a in attrs):
        raise ValueError(f"{name} must be a {what}, got {type(obj).__name__}")


def figure_png(fig, dpi=_DPI):
    """PNG bytes of a matplotlib figure."""
    _need(fig, "fig", "matplotlib Figure", "savefig")
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    return buf.getvalue()


def png_img(data, width=None):
    """An HTML ``<img>`` with the PNG bytes ``data`` inline (base64)."""
    if not isinstance(data, (bytes, bytearray)) or not data.startswith(b"\x89PNG"):
        raise ValueError("data must be the bytes of a PNG image")
    w = f' width="{int(width)}"' if width else ""
    return (f'<img{w} alt="sqk figure" src="data:image/png;base64,'
            f'{base64.b64encode(data).decode("ascii")}"/>')


def html_table(rows, caption=None):
    """A small two-column HTML table of ``(name, value)`` rows (both escaped)."""
    try:
        rows = [(k, v) for k, v in rows]
    except (TypeError, ValueError):
        raise ValueError("rows must be a list of (name, value) pairs") from None
    cap = f"<caption>{html.escape(str(caption))}</caption>" if caption else ""
    body = "".join(f"<tr><th style='text-align:left'>{html.escape(str(k))}</th>"
                   f"<td style='text-align:left'>{html.escape(str(v))}</td></tr>"
                   for k, v in rows)
    return f"<table>{cap}{body}</table>"


def _side_by_side(table, img):
    return (f"<div style='display:flex;gap:1em;align-items:flex-start'>"
            f"<div>{table}</div><div>{img}</div></div>")


def _num(v):
    """A number for display: 12 significant digits."""
    return f"{float(v):.12g}"


def _fig(size, **kw):
    from matplotlib.figure import Figure

    return Figure(figsize=size, **kw)


# ----------------------------------------------------------------------------------------
# patterns and configurations
# ----------------------------------------------------------------------------------------
def tessellation_png(tess, size=4.0):
    """PNG bytes of the undeployed pattern in its gnomonic chart, hinges as dots."""
    _need(tess, "tess", "Tessellation", "corners", "hinges", "K", "M", "N")
    fig = _fig((size, size))
    ax = draw_pattern(fig.add_subplot(111), tess.corners(), tess.K, hinges=hinge_points(tess))
    ax.set_title(f"{tess.M} × {tess.N} pattern, K = {_num(tess.K)}", fontsize=9)
    fig.tight_layout()
    return figure_png(fig)


def _pattern_rows(tess):
    return [("M × N", f"{tess.M} × {tess.N}"), ("K", _num(tess.K)), ("side", _num(tess.side))]


def tessellation_html(tess):
    """HTML: table of M, N, K, side, pattern residual, cut-ratio range and the PNG inline."""
    _need(tess, "tess", "Tessellation", "corners", "hinges", "kb", "residual", "side", "dps")
    kb = np.asarray(tess.kb, dtype=float)
    rows = _pattern_rows(tess) + [
        ("cut ratios k_b", f"{kb.min():.6g} … {kb.max():.6g}"),
        ("residual", f"{float(tess.residual):.3e}"),
        ("dps", "float64" if tess.dps is None else tess.dps)]
    return _side_by_side(html_table(rows, "Tessellation"), png_img(tessellation_png(tess)))


def configuration_png(config, size=4.0):
    """PNG bytes of the deployed shell seen along its mean outward normal, open hinges red."""
    _need(config, "config", "Configuration", "tess", "corners", "cos_omega", "disconnected")
    fig = _fig((size, size))
    ax = draw_shell(fig.add_subplot(111, projection="3d"), config.corners, config.tess.K,
                    gaps=hinge_gaps(config))
    ax.set_title(f"cos ω = {float(config.cos_omega):.6g}", fontsize=9)
    fig.subplots_adjust(0, 0, 1, 0.94)
    return figure_png(fig)


def configuration_text(config):
    """Short text: size, K, cos(omega), largest hinge gap."""
    _need(config, "config", "Configuration", "tess", "cos_omega", "residuals", "max_residual")
    t = config.tess
    return (f"<Configuration {t.M}x{t.N}, K={_num(t.K)}, cos_omega={float(config.cos_omega):.6g}, "
            f"max hinge gap={float(config.max_residual):.3e} "
            f"({len(config.residuals)} disconnected hinges)>")


def configuration_html(config):
    """HTML: table of M, N, K, side, cos(omega), largest hinge gap and the PNG inline."""
    _need(config, "config", "Configuration", "tess", "corners", "cos_omega", "disconnected",
          "max_residual")
    gaps = hinge_gaps(config)
    worst = max(gaps, key=lambda g: g[2]) if gaps else None
    rows = _pattern_rows(config.tess) + [
        ("cos ω", _num(config.cos_omega)),
        ("largest hinge gap", f"{float(config.max_residual):.3e}"),
        ("at hinge", f"P{list(worst[3][0])} | P{list(worst[3][1])}" if worst else "—"),
        ("disconnected hinges", len(gaps))]
    return _side_by_side(html_table(rows, "Configuration"), png_img(configuration_png(config)))


# ----------------------------------------------------------------------------------------
# slits
# ----------------------------------------------------------------------------------------
def _slit_state(slit, x):
    _need(slit, "slit", "Slit", "domain", "values", "angles", "is_mobius")
    lo, hi = (float(t) for t in slit.domain())
    if x is None:
        return 0.5 * (lo + hi)
    x = real_input_float(x, "x", f"[{lo:.12g}, {hi:.12g}]")
    if np.ndim(x) != 0:
        raise ValueError(f"x must be one number in the slit's domain [{lo:.12g}, {hi:.12g}]")
    x = float(x)
    if not lo <= x <= hi:
        raise ValueError(f"x must be in the slit's domain [{lo:.12g}, {hi:.12g}], got {x!r}")
    return x


def slit_void_points(slit, x=None):
    """Vertices F2, X1, F1, X2 of the void of ``slit`` at ``x = cos(alpha)`` (default: the
    middle of its domain), a ``(4, 3)`` float array: built from the side lengths and alpha
    alone (F2 at the pole, X1 at distance a along one direction, X2 at distance d at the angle
    alpha from it, F1 at distances b from X1 and c from X2 across the diagonal X1X2), on the
    sphere of radius 1/sqrt(K) centred at the origin, on the hyperboloid x^2 - y^2 - z^2 =
    1/|K| (K < 0, Minkowski coordinates), or in the plane z = 0 (K = 0)."""
    x = _slit_state(slit, x)
    a, b, c, d, K = (float(v) for v in slit.values())
    al = math.acos(max(-1.0, min(1.0, x)))
    if K == 0:
        F2, X1 = np.zeros(2), np.array([a, 0.0])
        X2 = d * np.array([math.cos(al), math.sin(al)])
        e = X2 - X1
        L = float(np.linalg.norm(e))
        s = (b * b - c * c + L * L) / (2 * L)
        h = math.sqrt(max(b * b - s * s, 0.0))
        perp = np.array([-e[1], e[0]]) / L
        side = np.sign(np.dot(F2 - X1, perp)) or 1.0
        F1 = X1 + s * e / L - side * h * perp
        return np.column_stack([np.array([F2, X1, F1, X2]), np.zeros(4)])
    if K < 0:
        return _hyperbolic_void_points(a, b, c, d, K, al)
    rk = math.sqrt(K)
    A, B, C, D = a * rk, b * rk, c * rk, d * rk
    F2 = np.array([0.0, 0.0, 1.0])
    X1 = np.array([math.sin(A), 0.0, math.cos(A)])
    X2 = np.array([math.sin(D) * math.cos(al), math.sin(D) * math.sin(al), math.cos(D)])
    g = float(X1 @ X2)
    l1, l2 = np.linalg.solve([[1.0, g], [g, 1.0]], [math.cos(B), math.cos(C)])
    base = l1 * X1 + l2 * X2
    cr = np.cross(X1, X2)
    mu = math.sqrt(max(1.0 - float(base @ base), 0.0) / float(cr @ cr))
    F1 = base - (np.sign(cr @ F2) or 1.0) * mu * cr   # across the great circle X1X2 from F2
    return np.array([F2, X1, F1, X2]) / rk


def _hyperbolic_void_points(a, b, c, d, K, al):
    """The void of :func:`slit_void_points` on the hyperboloid x^2 - y^2 - z^2 = 1/|K| (K < 0,
    Minkowski coordinates, form Q = diag(1, -1, -1)): F2 at (1, 0, 0)/r, the sides as
    Minkowski products cosh(r side) of unit vectors."""
    rk = math.sqrt(-K)
    A, B, C, D = a * rk, b * rk, c * rk, d * rk
    G = np.diag([1.0, -1.0, -1.0])
    F2 = np.array([1.0, 0.0, 0.0])
    X1 = np.array([math.cosh(A), math.sinh(A), 0.0])
    X2 = np.array([math.cosh(D), math.sinh(D) * math.cos(al), math.sinh(D) * math.sin(al)])
    g = float(X1 @ G @ X2)
    l1, l2 = np.linalg.solve([[1.0, g], [g, 1.0]], [math.cosh(B), math.cosh(C)])
    base = l1 * X1 + l2 * X2
    nrm = G @ np.cross(X1, X2)                       # Q-orthogonal to X1 and X2 (spacelike)
    mu = math.sqrt(max((1.0 - float(base @ G @ base)) / float(nrm @ G @ nrm), 0.0))
    F1 = base - (np.sign(nrm @ G @ F2) or 1.0) * mu * nrm   # across the geodesic X1X2 from F2
    return np.array([F2, X1, F1, X2]) / rk


def slit_png(slit, x=None, size=4.0):
    """PNG bytes of the void of ``slit`` at ``x = cos(alpha)`` (default mid-domain) with its
    sides a, b, c, d and its angles alpha, beta, gamma, delta (``slit.angles(x)``) labelled."""
    from matplotlib.patches import Polygon

    x = _slit_state(slit, x)
    P = slit_void_points(slit, x)
    K = float(slit.values()[4])
    if K > 0:   # gnomonic chart about the normalised centroid: geodesic sides are straight
        m = P.mean(axis=0)
        m /= np.linalg.norm(m)
        e1 = np.cross(m, [0.0, 1.0, 0.0] if abs(m[1]) < 0.9 else [1.0, 0.0, 0.0])
        e1 /= np.linalg.norm(e1)
        e2 = np.cross(m, e1)
        R = 1 / math.sqrt(K)
        T = P / (P @ m)[:, None] * R
        uv = np.column_stack([T @ e1, T @ e2])
    elif K < 0:  # Beltrami-Klein chart about F2 = (1, 0, 0)/r: geodesic sides are straight
        uv = P[:, 1:] / P[:, :1] / math.sqrt(-K)
    else:
        uv = P[:, :2]
    uv = uv - uv.mean(axis=0)
    fig = _fig((size, size))
    ax = fig.add_subplot(111)
    ax.add_patch(Polygon(uv, closed=True, facecolor="#fde0dd", edgecolor="#b2182b", lw=1.4))
    ang = [math.degrees(float(t)) for t in slit.angles(x)]
    names = ("F2", "X1", "F1", "X2")
    greek = ("α", "β", "γ", "δ")
    span = float(np.ptp(uv, axis=0).max()) or 1.0
    for k in range(4):
        off = uv[k] / (np.linalg.norm(uv[k]) or 1.0) * 0.09 * span
        ax.plot(*uv[k], "ko", ms=3)
        ax.annotate(f"{names[k]}\n{greek[k]} = {ang[k]:.2f}°", uv[k] + off, ha="center",
                    va="center", fontsize=7)
    for k, lab in enumerate("abcd"):
        mid = 0.5 * (uv[k] + uv[(k + 1) % 4])
        ax.annotate(lab, mid * 0.8, ha="center", va="center", fontsize=8, color="#b2182b",
                    style="italic")
    ax.set_xlim(uv[:, 0].min() - 0.28 * span, uv[:, 0].max() + 0.28 * span)
    ax.set_ylim(uv[:, 1].min() - 0.22 * span, uv[:, 1].max() + 0.22 * span)
    ax.set_aspect("equal")
    ax.set_axis_off()
    ax.set_title(f"slit void at cos α = {x:.4g}, K = {_num(K)}", fontsize=8)
    fig.tight_layout()
    return figure_png(fig)


def slit_repr_html(slit):
    """HTML: sides a, b, c, d, K, domain of x = cos(alpha), Moebius flag and the void PNG."""
    _need(slit, "slit", "Slit", "domain", "values", "angles", "is_mobius")
    a, b, c, d, K = slit.values()
    lo, hi = slit.domain()
    rows = [("a, b, c, d", ", ".join(_num(v) for v in (a, b, c, d))), ("K", _num(K)),
            ("domain of cos α", f"[{_num(lo)}, {_num(hi)}]"),
            ("Möbius (a = c, b = d)", bool(slit.is_mobius))]
    return _side_by_side(html_table(rows, "Slit"), png_img(slit_png(slit)))


# ----------------------------------------------------------------------------------------
# loops
# ----------------------------------------------------------------------------------------
def loop_png(loop, size=3.8):
    """PNG bytes of g(x) against x = cos(omega) with the diagonal and the compatible states."""
    _need(loop, "loop", "Loop", "domain", "compatible_states", "K")
    fig = _fig((size, size))
    ax = draw_loop(fig.add_subplot(111), loop)
    ax.set_title(f"loop function, K = {_num(loop.K)}", fontsize=9)
    fig.tight_layout()
    return figure_png(fig)


def loop_repr_html(loop):
    """HTML: K, domain, compatible states, slope at the compact state, and the PNG."""
    _need(loop, "loop", "Loop", "domain", "compatible_states", "K", "slope_at_compact",
          "is_mobius", "is_floppy")
    lo, hi = loop.domain()
    rows = [("K", _num(loop.K)), ("domain of x", f"[{_num(lo)}, {_num(hi)}]"),
            ("compatible states", ", ".join(_num(s) for s in loop.compatible_states())),
            ("g′(1)", _num(loop.slope_at_compact())),
            ("Möbius / floppy", f"{bool(loop.is_mobius)} / {bool(loop.is_floppy)}")]
    return _side_by_side(html_table(rows, "Loop"), png_img(loop_png(loop)))


# ----------------------------------------------------------------------------------------
# proof steps
# ----------------------------------------------------------------------------------------
_STATUS_COLOUR = {"proved": "#1a7f37", "erratum": "#9a6700", "checked": "#0969da",
                  "argued": "#8250df", "failed": "#cf222e"}


def step_latex(label_tex, claim_tex, is_math, status):
    """LaTeX display ``$$...$$`` of a proof step: ``label_tex`` (text-mode LaTeX of the step
    id), the claim (math-mode ``claim_tex`` if ``is_math``, else text-mode) and the status."""
    for name, v in (("label_tex", label_tex), ("claim_tex", claim_tex), ("status", status)):
        if not isinstance(v, str):
            raise ValueError(f"{name} must be a str, got {type(v).__name__}")
    claim = claim_tex if is_math else rf"\text{{{claim_tex}}}"
    return rf"$$\text{{{label_tex}:}}\quad {claim}\qquad \text{{[{status}]}}$$"


def step_html(step_id, equation, claim, status, method, seconds, cites=(), claim_tex=None,
              own_status=None):
    """HTML table of a proof step; ``claim_tex`` (math-mode LaTeX) is added as ``$$...$$``
    for MathJax."""
    try:
        seconds = float(seconds)
    except (TypeError, ValueError, OverflowError):
        raise ValueError(f"seconds must be a number, got {type(seconds).__name__}") from None
    if not math.isfinite(seconds):
        raise ValueError("seconds must be finite")
    status = str(status)
    try:
        cites = [str(c) for c in (cites or ())]
    except TypeError:
        raise ValueError("cites must be a list of step ids") from None
    colour = _STATUS_COLOUR.get(status, "#000")
    st = (f"<b style='color:{colour}'>{html.escape(str(status))}</b>"
          + (f" (own check: {html.escape(str(own_status))})"
             if own_status and own_status != status else ""))
    rows = [("step", step_id), ("equation", equation or "—"), ("claim", claim)]
    tab = html_table(rows)
    extra = (f"<tr><th style='text-align:left'>status</th><td style='text-align:left'>{st}"
             f"</td></tr><tr><th style='text-align:left'>method</th>"
             f"<td style='text-align:left'>{html.escape(str(method))}</td></tr>"
             f"<tr><th style='text-align:left'>time</th><td style='text-align:left'>"
             f"{seconds:.3f} s</td></tr>")
    if cites:
        extra += (f"<tr><th style='text-align:left'>cites</th><td style='text-align:left'>"
                  f"{html.escape(', '.join(cites))}</td></tr>")
    if claim_tex:
        extra += (f"<tr><th style='text-align:left'>as formula</th><td style='text-align:left'>"
                  f"$${html.escape(claim_tex)}$$</td></tr>")
    return tab.replace("</table>", extra + "</table>")

