"""The interactive deployment viewer (numeric.tools.viewer, ``sqk view``).

Fast tests read the plotly Figure and the HTML file; the browser test (skipped without
Chromium, marked slow) renders the file in headless Chromium at two slider positions.
"""
import io
import json
import re
from contextlib import redirect_stdout
from fractions import Fraction

import numpy as np
import pytest

from numeric.tools import viewer
from numeric.patterns.pattern import Tessellation

# A 3 x 3 pattern with a compatible state inside its feasible domain (found by the loop of
# Theorem 1: tess.compatible_states() = [-1, -0.28478547...], c_r = 0.0857...).
SIDE, KB, KD = 1.2, 0.2, 0.6


@pytest.fixture(scope="module")
def tess():
    return Tessellation.square(3, 3, SIDE, 1, kb=KB, kd=KD)


@pytest.fixture(scope="module")
def fig(tess):
    return viewer.figure(tess, steps=5)


def _trace(frame_or_fig, name):
    for d in frame_or_fig.data:
        if d.name == name:
            return d
    raise AssertionError(f"no trace {name!r}")


def _frame_trace(fig, frame, name):
    """The trace ``name`` of ``frame``: frames carry only the traces they update, in the
    order of ``frame.traces`` (indices into fig.data)."""
    for idx, d in zip(frame.traces, frame.data):
        if fig.data[idx].name == name:
            return d
    raise AssertionError(f"frame has no trace {name!r}")


def _xyz(trace):
    return np.array([[np.nan if v is None else v for v in trace[a]] for a in "xyz"],
                    dtype=float).T


def _extract_frames(html):
    """The list passed to Plotly.addFrames in the HTML file (the JSON array after the id)."""
    m = re.search(r"Plotly\.addFrames\('[^']+',\s*", html)
    assert m, "no Plotly.addFrames call"
    frames, _ = json.JSONDecoder().raw_decode(html, m.end())
    return frames


# ----------------------------------------------------------------------------------------
# frames and geometry
# ----------------------------------------------------------------------------------------
def test_frames_span_the_feasible_domain(tess, fig):
    from numeric.patterns.states import feasible_interval

    c_r = feasible_interval(tess)[1]
    vals = viewer.frame_values(tess, steps=5)
    # equally spaced from the undeployed state -1 to c_r (numpy linspace, computed another way)
    assert vals == pytest.approx(np.linspace(-1, c_r, 5).tolist(), abs=1e-15)
    assert vals[0] == -1.0 and vals[-1] == c_r
    assert [f.name for f in fig.frames] == ["0", "1", "2", "3", "4"]
    assert len(fig.layout.sliders[0].steps) == 5


def test_traces_are_finite(fig):
    for d in list(fig.data) + [d for f in fig.frames for d in f.data]:
        for a in ("x", "y", "z"):
            vals = getattr(d, a, None)
            if vals is None:
                continue
            arr = np.array(vals, dtype=object).ravel()
            nums = np.array([v for v in arr if v is not None], dtype=float)
            assert np.all(np.isfinite(nums)), (d.name, a)


def test_first_frame_is_the_undeployed_pattern(tess, fig):
    # at cos(omega) = -1 every void angle is its undeployed value, so the drawn panels are the
    # undeployed corners of the pattern (tess.corners(), unit sphere; K = 1 here)
    mesh = _frame_trace(fig, fig.frames[0], "panels")
    pts = _xyz(mesh)
    assert np.allclose(pts, np.asarray(tess.corners(), float).reshape(-1, 3), atol=1e-13)


def test_panels_are_rigid_and_on_the_sphere(tess, fig):
    # rigid panels (SM Sec. IV): every drawn quad keeps the undeployed side and diagonal
    # lengths and its corners stay on the sphere |y| = 1/sqrt(K) = 1, in every frame
    rest = np.asarray(tess.corners(), float)
    pairs = [(0, 1), (1, 2), (2, 3), (3, 0), (0, 2), (1, 3)]
    L0 = np.array([[np.linalg.norm(q[a] - q[b]) for a, b in pairs] for q in rest])
    for f in fig.frames:
        q = _xyz(_frame_trace(fig, f, "panels")).reshape(-1, 4, 3)
        L = np.array([[np.linalg.norm(p[a] - p[b]) for a, b in pairs] for p in q])
        assert np.allclose(L, L0, atol=1e-12)
        assert np.allclose(np.linalg.norm(q, axis=2), 1.0, atol=1e-12)
    # the triangles cover each quad by the diagonal (0, 2)
    mesh = _trace(fig, "panels")
    tri = np.stack([mesh.i, mesh.j, mesh.k], axis=1)
    assert tri.shape == (2 * 9, 3)
    assert all(set(t) <= set(range(4 * (t[0] // 4), 4 * (t[0] // 4) + 4)) for t in tri)


def test_gap_segments_have_the_reported_lengths(fig):
    # each red segment joins the two images of an open hinge: its length is the gap printed in
    # the hover text (eq:supp-sp-comp, a chord of the unit sphere)
    seen_open = False
    for f in fig.frames:
        seg = _xyz(_frame_trace(fig, f, "hinge gaps"))
        lengths = [np.linalg.norm(seg[k] - seg[k + 1]) for k in range(0, len(seg), 3)]
        texts = _frame_trace(fig, f, "disconnected hinges").hovertext
        gaps = [float(re.search(r"gap = ([0-9.e+-]+)", t).group(1)) for t in texts
                if "closed" not in t]
        assert sorted(lengths) == pytest.approx(sorted(gaps), rel=2e-3, abs=1e-12)
        seen_open |= bool(gaps)
    assert seen_open


def test_compatible_state_is_closed_and_stress_free(tess):
    # three independent computations agree at the compatible state x* of the loop (Theorem 1):
    # the relaxed tessellation closes (all hinges drawn closed, no gap segment), the
    # multispring energy (SM Sec. VI, a constrained minimisation) vanishes, g(x*) = x*
    x_star = [float(x) for x in tess.compatible_states()][1]
    f = viewer.figure(tess, cos_omegas=[-1.0, x_star, 0.0])
    at, off = f.frames[1], f.frames[2]
    texts = _frame_trace(f, at, "disconnected hinges").hovertext
    assert all("closed" in t for t in texts)
    assert _xyz(_frame_trace(f, at, "hinge gaps")).size == 0
    markers = [(idx, d) for idx, d in zip(at.traces, at.data) if d.type == "scatter"]
    energy, loop = [d.y[0] for _, d in markers]
    assert abs(energy) < 1e-20
    assert loop == pytest.approx(x_star, abs=1e-12)
    # away from it: a hinge opens and the energy is positive
    assert any("closed" not in t for t in _frame_trace(f, off, "disconnected hinges").hovertext)
    assert [d.y[0] for d in off.data if d.type == "scatter"][0] > 1e-8


def test_larger_pattern_shows_the_largest_gap(tmp_path):
    t = Tessellation.square(4, 3, 1.0, 1, kb=0.45)
    f = viewer.figure(t, steps=3, energy=False)
    names = [d.name for d in f.data]
    assert "max gap" in names and "energy" not in names
    # the moving marker is the largest hinge gap at the frame's state: the largest length
    # among the frame's red segments (measured in 3D)
    f1 = f.frames[1]
    seg = _xyz(_frame_trace(f, f1, "hinge gaps"))
    longest = max(np.linalg.norm(seg[k] - seg[k + 1]) for k in range(0, len(seg), 3))
    marker = [d for d in f1.data if d.type == "scatter"][0]
    assert marker.y[0] == pytest.approx(longest, rel=1e-9)


def test_plane_at_zero_curvature():
    t = Tessellation.square(3, 3, 1.0, 0, kb=0.4)
    f = viewer.figure(t, steps=2, energy=False, loop=False)
    plane = _trace(f, "plane")
    assert np.all(np.asarray(plane.z, float) == 0)
    for fr in f.frames:
        assert np.all(_xyz(_frame_trace(f, fr, "panels"))[:, 2] == 0)


# ----------------------------------------------------------------------------------------
# the HTML file
# ----------------------------------------------------------------------------------------
def test_html_is_self_contained(tess, tmp_path):
    path = tmp_path / "v.html"
    assert viewer.write_html(tess, path, steps=4) == str(path)
    html = path.read_text(encoding="utf-8")
    assert not re.search(r"<script[^>]*\bsrc\s*=", html, re.IGNORECASE)
    assert "<script src=\"http" not in html
    assert "Plotly.newPlot" in html and "Plotly.addFrames" in html
    assert len(html) > 1_000_000        # plotly.js itself is embedded (about 4.6 MB)
    frames = _extract_frames(html)
    assert [fr["name"] for fr in frames] == ["0", "1", "2", "3"]
    assert "location.hash" in html      # the #frame=K glue


@pytest.mark.parametrize("kw, word", [
    (dict(steps=1), "steps"), (dict(steps=True), "steps"), (dict(steps=2.0), "steps"),
    (dict(cos_omegas=0.5), "cos_omegas"), (dict(cos_omegas=[0.0, -0.5]), "cos_omegas"),
    (dict(cos_omegas=[-1, 0.5]), "feasible"), (dict(cos_omegas="-1, 2"), "cos_omegas"),
    (dict(cos_omegas=[]), "cos_omegas"), (dict(cos_omegas=Fraction(1, 2)), "cos_omegas"),
    (dict(cos_omegas="-1, __import__('os')"), "cos_omegas"), (dict(energy="yes"), "energy"),
    (dict(loop=None), "loop"), (dict(progress=1), "progress")])
def test_bad_arguments(tess, kw, word):
    with pytest.raises(ValueError, match=word):
        viewer.figure(tess, **kw)


def test_size_limits():
    # 50 x 50 panels: 80 slider positions would hold 200000 panels in the file
    big = Tessellation.square(50, 50, 1.0, 1, kb=0.4)
    assert len(viewer.frame_values(big, steps=80)) == 80
    with pytest.raises(ValueError, match="steps"):
        viewer.frame_values(big, steps=81)
    with pytest.raises(ValueError, match="panels"):
        viewer.figure(Tessellation.square(51, 50, 1.0, 1, kb=0.4), steps=2)


def test_bad_pattern_and_path(tess, tmp_path):
    with pytest.raises(ValueError, match="tess"):
        viewer.figure("not a pattern")
    with pytest.raises(ValueError, match="folder"):
        viewer.write_html(tess, tmp_path / "missing" / "v.html")
    with pytest.raises(ValueError, match="folder"):
        viewer.write_html(tess, tmp_path)
    with pytest.raises(ValueError, match="path"):
        viewer.write_html(tess, 3)


def test_command_line(tmp_path):
    out = tmp_path / "d.html"
    buf = io.StringIO()
    with redirect_stdout(buf):
        code = viewer.main(["--M", "3", "--N", "3", "--side", "pi/3", "--kb", "0.4",
                            "--steps", "3", "--no-energy", "--quiet", "--out", str(out)])
    assert code == 0
    info = json.loads(buf.getvalue())
    assert info["frames"] == 3 and info["bytes"] == out.stat().st_size
    assert len(_extract_frames(out.read_text(encoding="utf-8"))) == 3


@pytest.mark.parametrize("argv", [
    ["--M", "3", "--N", "3", "--side", "1", "--steps", "1", "--out", "x.html"],
    ["--M", "3", "--N", "3", "--side", "1", "--out", "/nonexistent-folder/x.html"],
    ["--M", "3", "--N", "3", "--side", "1"],
    ["--M", "60", "--N", "60", "--side", "1", "--out", "x.html"]])
def test_command_line_errors(argv, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    try:
        code = viewer.main(argv)
    except SystemExit as exc:  # argparse usage error
        code = exc.code
    assert code == 2
    err = capsys.readouterr().err
    assert "error" in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "x.html").exists()


# ----------------------------------------------------------------------------------------
# a real browser
# ----------------------------------------------------------------------------------------
@pytest.mark.slow
@pytest.mark.skipif(viewer.find_browser() is None, reason="no chromium found")
def test_renders_in_headless_chromium(tess, tmp_path):
    from PIL import Image

    html = viewer.write_html(tess, tmp_path / "v.html", steps=9)
    shots = []
    for k in (0, 8):
        png = viewer.screenshot(html, tmp_path / f"s{k}.png", frame=k, size=(1200, 800))
        img = np.asarray(Image.open(png).convert("RGB"), dtype=float)
        assert img.shape == (800, 1200, 3)
        shots.append(img)
    # the 3D scene occupies the left ~60 % of the page, between the title and the slider
    area = (slice(90, 600), slice(20, 700))
    for img in shots:
        dark = np.mean(img[area].sum(axis=2) < 3 * 200)   # panels, edges: well below white
        assert dark > 0.03, dark
    diff = np.mean(np.abs(shots[0][area] - shots[1][area]).sum(axis=2) > 30)
    assert diff > 0.02, diff
    # the 2D panels change too (the moving markers): the right part differs somewhat
    right = (slice(60, 650), slice(700, 1190))
    assert np.any(np.abs(shots[0][right] - shots[1][right]).sum(axis=2) > 30)


def test_tessellation_to_html(tmp_path):
    """``tess.to_html(path, cos_omegas=...)`` writes the same self-contained viewer."""
    import math

    from numeric import Tessellation

    tess = Tessellation.square(3, 3, side=math.pi / 3, K=1, kb=0.4)
    path = tess.to_html(str(tmp_path / "v.html"), cos_omegas=[-1.0, -0.5, 0.0])
    text = (tmp_path / "v.html").read_text()
    assert path.endswith("v.html") and "<script src=\"http" not in text
    assert text.count("Plotly") > 0
