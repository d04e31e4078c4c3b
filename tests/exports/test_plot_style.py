"""Figure style of numeric.exports.export: equal 3D axes, the view along the shell's mean outward
normal, hinge gaps, the pattern chart and the three-panel figure.

Independent references: the mean outward normal is recomputed here panel by panel from the
corners (centroid of the four corners, averaged, normalised) and, for the undeployed
symmetric pattern, it is the +x axis on which the gnomonic chart is centred (the square faces
+x, numeric.patterns.square; uniform cut ratios make the pattern symmetric under the
quarter turn about that axis); the camera direction is rebuilt from matplotlib's documented
(elev, azim) convention; hinge gaps are compared with the distance of the two placements of
the hinge vertex taken from the panel corners.  No pixel is compared.
"""
import io
import math

import numpy as np
import pytest

from numeric import Tessellation
from numeric.exports.export import (combined, combined_figure, draw_pattern, figure, hinge_gaps,
                                    hinge_points, outward_normal, plot)

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"  # PNG specification, section 5.2 (file signature)
_CACHE = {}


def pattern(M=3, K=1):
    key = (M, K)
    if key not in _CACHE:
        _CACHE[key] = Tessellation.square(M, M, math.pi / 3 if K else 1.0, K, kb=0.4)
    return _CACHE[key]


def camera(ax):
    """Unit vector from the centre of the axes to the camera (matplotlib Axes3D.view_init:
    elevation above the xy plane, azimuth about z from +x)."""
    e, a = math.radians(ax.elev), math.radians(ax.azim)
    return np.array([math.cos(e) * math.cos(a), math.cos(e) * math.sin(a), math.sin(e)])


def mean_normal(corners):
    total = np.zeros(3)
    for panel in corners:
        total += sum(panel) / 4
    return total / np.linalg.norm(total)


def angle_deg(u, v):
    return math.degrees(math.acos(max(-1.0, min(1.0, float(np.dot(u, v))))))


def _ax3d(corners, K, **kw):
    fig = figure("3d", corners, K, **kw)
    assert len(fig.axes) == 1
    return fig.axes[0]


@pytest.mark.parametrize("M,K,c", [(3, 1, 0.0), (5, 1, -0.4), (3, 1, None), (5, 0, 0.3)])
def test_equal_ranges_and_view_along_normal(M, K, c):
    t = pattern(M, K)
    corners = t.corners() if c is None else t.deploy(c).corners
    ax = _ax3d(corners, K)
    lims = [ax.get_xlim3d(), ax.get_ylim3d(), ax.get_zlim3d()]
    spans = [hi - lo for lo, hi in lims]
    assert max(spans) - min(spans) <= 1e-12 * max(spans)          # equal data ranges
    pts = corners.reshape(-1, 3)
    for k, (lo, hi) in enumerate(lims):                            # the shell is inside them
        assert lo <= pts[:, k].min() and pts[:, k].max() <= hi
    box = np.asarray(ax._box_aspect, float)   # what Axes3D.set_box_aspect stored (scaled)
    assert np.ptp(box) <= 1e-12 * box.max()                        # equal box aspect
    n = np.array([0.0, 0.0, 1.0]) if K == 0 else mean_normal(corners)
    assert angle_deg(camera(ax), n) < 2.0                          # within 2 degrees
    if K:
        assert np.dot(camera(ax), pts.mean(axis=0)) > 0            # from outside
        assert angle_deg(outward_normal(corners, K), n) < 1e-9


def test_undeployed_symmetric_pattern_is_seen_along_x():
    ax = _ax3d(pattern(5).corners(), 1)
    assert angle_deg(camera(ax), [1.0, 0.0, 0.0]) < 1.0


def test_hinge_gaps_and_corner_text():
    t = pattern(5)
    cfg = t.deploy(0.0)
    gaps = hinge_gaps(cfg)
    assert len(gaps) == len(cfg.disconnected) == len(cfg.residuals) > 0
    for (pa, pb, g, ids), r in zip(gaps, cfg.residuals):
        assert np.linalg.norm(pa - pb) == pytest.approx(float(r), rel=1e-9, abs=1e-14)
        assert ids[0] in t.panel_ids and ids[1] in t.panel_ids
    ax = _ax3d(cfg.corners, 1, gaps=gaps)
    texts = " ".join(tx.get_text() for tx in ax.texts)
    assert f"{max(g for _, _, g, _ in gaps):.3g}" in texts          # the largest gap printed
    tol = 1e-9 * np.ptp(cfg.corners.reshape(-1, 3), axis=0).max()
    n_open = sum(g > tol for _, _, g, _ in gaps)
    red = [ln for ln in ax.lines if ln.get_color() == "#b2182b"]
    assert len(red) == n_open > 0                                   # one red segment per open


def test_pattern_view_equal_aspect_and_cuts():
    from matplotlib.figure import Figure

    t = pattern(3)
    ax = draw_pattern(Figure().add_subplot(111), t.corners(), t.K, hinges=hinge_points(t))
    assert ax.get_aspect() == 1.0
    # cuts (red) and outline (black): 9 panels x 4 edges in all; the outline of the square
    # is 4 x 3 panel edges (3 panels along each side)
    segs = [len(col.get_segments()) for col in ax.collections[1:]]
    assert sum(segs) == 36 and segs[1] == 12
    with pytest.raises(ValueError, match="x > 0"):
        draw_pattern(Figure().add_subplot(111), -t.corners(), t.K)


def test_combined_figure_has_three_axes(tmp_path):
    fig = combined(pattern(3), 0.0)
    assert len(fig.axes) == 3
    assert sum(hasattr(a, "get_zlim3d") for a in fig.axes) == 1    # one 3D shell
    path = combined_figure(pattern(3), "-1/2", str(tmp_path / "c.png"))
    assert open(path, "rb").read(8) == PNG_MAGIC


@pytest.mark.parametrize("view", ["pattern", "3d"])
def test_plot_writes_png(tmp_path, view):
    t = pattern(3)
    p = plot(t.corners(), t.K, str(tmp_path / "a.png"), view=view, title="x")
    assert open(p, "rb").read(8) == PNG_MAGIC
    buf = io.BytesIO()
    plot(t.deploy(0.1).corners, 1, buf, view="3d", gaps=hinge_gaps(t.deploy(0.1)))
    assert buf.getvalue().startswith(PNG_MAGIC)


def test_bad_plot_input(tmp_path):
    t = pattern(3)
    c = t.corners()
    cases = [dict(view="side"), dict(corners=c[:, :3]), dict(corners=np.full_like(c, np.nan)),
             dict(corners="abc"), dict(K=[1, 2]), dict(K="nan"), dict(K=None),
             dict(path=str(tmp_path / "missing" / "a.png")), dict(path=3)]
    for kw in cases:
        args = dict(corners=c, K=1, path=str(tmp_path / "a.png"), view="3d") | kw
        with pytest.raises(ValueError):
            plot(args.pop("corners"), args.pop("K"), args.pop("path"), **args)
    with pytest.raises(ValueError, match="config"):
        hinge_gaps(t)
    with pytest.raises(ValueError, match="tess"):
        combined(c, 0.0)
    from matplotlib.figure import Figure

    from numeric.exports.export import draw_loop, draw_shell
    with pytest.raises(ValueError, match="3D"):
        draw_shell(Figure().add_subplot(111), c, 1)
    with pytest.raises(ValueError, match="2D"):
        draw_pattern(Figure().add_subplot(111, projection="3d"), c, 1)
    with pytest.raises(ValueError, match="ax"):
        draw_loop(None, t.loop())
    with pytest.raises(ValueError, match="loop"):
        draw_loop(Figure().add_subplot(111), t)


def test_make_figures_combined(tmp_path):
    from numeric.figures.make_figures import FIGURES, main

    assert FIGURES["combined"] == "combined_3x3.png"
    assert main(["--out", str(tmp_path), "--only", "combined"]) == 0
    assert (tmp_path / "combined_3x3.png").read_bytes()[:8] == PNG_MAGIC
