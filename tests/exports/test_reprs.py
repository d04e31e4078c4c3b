"""Notebook display (numeric.exports.reprs and the ``_repr_*_`` methods): PNG bytes, HTML with
the numbers, LaTeX in ``$$...$$``, short text reprs, and the geometry of the drawn slit void.

Independent references: the PNG signature (PNG specification, section 5.2); the numbers in the
HTML are formatted here from the objects' attributes; the void drawn for a slit is rebuilt
from the side lengths and alpha alone, so its side lengths (geodesic distances, arccos of dot
products on the sphere) and its angles beta, gamma, delta (between the tangent vectors of the
sides at each vertex) are compared with ``slit.gbar`` and ``slit.angles`` (the closed forms
of eq:supp-sp-cos-1 and SM Sec. II).
"""
import base64
import math
import re

import numpy as np
import pytest

from numeric import Loop, Slit, Tessellation
from numeric.exports.reprs import (loop_png, loop_repr_html, slit_png, slit_repr_html,
                                   slit_void_points)
from proofs.core import StepRecord

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"  # PNG specification, section 5.2 (file signature)
_CACHE = {}


def pattern(K=1):
    if K not in _CACHE:
        _CACHE[K] = Tessellation.square(3, 3, math.pi / 3 if K else 1.0, K, kb=0.4)
    return _CACHE[K]


def inline_pngs(text):
    out = [base64.b64decode(m) for m in re.findall(r"data:image/png;base64,([A-Za-z0-9+/=]+)",
                                                   text)]
    assert out and all(p.startswith(PNG_MAGIC) for p in out)
    return out


@pytest.mark.parametrize("K", [1, 0])
def test_tessellation_reprs(K):
    t = pattern(K)
    assert t._repr_png_().startswith(PNG_MAGIC)
    h = t._repr_html_()
    inline_pngs(h)
    for text in ("3 × 3", f"{float(t.residual):.3e}", f"{float(t.side):.12g}",
                 f"{float(t.K):.12g}"):
        assert text in h
    r = repr(t)
    assert r.startswith("Tessellation.square(M=3, N=3") and "\n" not in r and len(r) < 120


@pytest.mark.parametrize("K", [1, 0])
def test_configuration_reprs(K):
    cfg = pattern(K).deploy(-0.25)
    assert cfg._repr_png_().startswith(PNG_MAGIC)
    h = cfg._repr_html_()
    inline_pngs(h)
    gap = max(float(g) for g in cfg.residuals)
    for text in ("3 × 3", "-0.25", f"{gap:.3e}", str(len(cfg.disconnected))):
        assert text in h
    r = repr(cfg)
    assert "3x3" in r and "cos_omega=-0.25" in r and f"{gap:.3e}" in r and len(r) < 120


SLITS = [Slit(0.5, 0.4, 0.45, 0.45), Slit(0.5, 0.6, 0.7, 0.4), Slit(0.3, 0.5, 0.3, 0.5),
         Slit(0.5, 0.4, 0.45, 0.45, K=0), Slit(1.2, 0.5, 0.9, 0.8, K="1/4")]


def _tangent(P, Q, K):
    """Unit tangent at P of the geodesic P -> Q (sphere of radius 1/sqrt(K) or plane)."""
    if K == 0:
        v = Q - P
    else:
        p = P / np.linalg.norm(P)
        v = Q - np.dot(Q, p) * p
    return v / np.linalg.norm(v)


@pytest.mark.parametrize("slit", SLITS, ids=repr)
@pytest.mark.parametrize("where", [0.15, 0.5, 0.9])
def test_slit_void_geometry(slit, where):
    a, b, c, d, K = (float(v) for v in slit.values())
    lo, hi = (float(v) for v in slit.domain())
    x = lo + where * (hi - lo)
    F2, X1, F1, X2 = slit_void_points(slit, x)
    pts = (F2, X1, F1, X2)

    def dist(P, Q):
        if K == 0:
            return float(np.linalg.norm(P - Q))
        return math.acos(float(np.dot(P, Q)) * K) / math.sqrt(K)

    for (P, Q), s in zip(zip(pts, pts[1:] + pts[:1]), (a, b, c, d)):
        assert dist(P, Q) == pytest.approx(s, rel=1e-9)
    if K:
        assert all(np.linalg.norm(P) == pytest.approx(1 / math.sqrt(K)) for P in pts)
    angles = [math.acos(max(-1.0, min(1.0, float(np.dot(_tangent(pts[k], pts[k - 1], K),
                                                        _tangent(pts[k], pts[(k + 1) % 4], K))))))
              for k in range(4)]
    assert math.cos(angles[0]) == pytest.approx(x, abs=1e-9)
    assert math.cos(angles[1]) == pytest.approx(float(slit.gbar(x)), abs=1e-8)
    assert angles == pytest.approx([float(v) for v in slit.angles(x)], abs=1e-7)


@pytest.mark.parametrize("slit", SLITS[:2] + SLITS[3:4], ids=repr)
def test_slit_reprs(slit):
    assert slit_png(slit).startswith(PNG_MAGIC)
    h = slit_repr_html(slit)
    inline_pngs(h)
    for v in slit.values()[:4]:
        assert f"{float(v):.12g}" in h
    with pytest.raises(ValueError, match="x must be in"):
        slit_png(slit, x=1.5)


def test_loop_reprs():
    loop = pattern().loop()
    assert loop_png(loop).startswith(PNG_MAGIC)
    h = loop_repr_html(loop)
    inline_pngs(h)
    for s in loop.compatible_states():
        assert f"{float(s):.12g}" in h
    # a loop with a second compatible state (the Loop docstring's example: -0.059694738129)
    other = Loop([(0.34, 0.62, 0.32, 0.64), (0.47, 0.41, 0.4, 0.48), (0.56, 0.59, 0.55, 0.6),
                  (0.42, 0.3, 0.35, 0.37)], K=1)
    assert "-0.0596947381" in loop_repr_html(other)


def _record(step_id, claim, status="proved", own=None):
    return StepRecord(step_id, "eq:supp-sp-cos-1", claim, "SymPy: difference is 0", status,
                      0.25, "slit", [], ["slit.cos2"], own)


def test_step_record_latex_and_html():
    r = _record("slit.cos1", "cosine rule across the diagonal X1X2")
    tex = r._repr_latex_()
    assert tex.startswith("$$") and tex.endswith("$$") and tex.count("$$") == 2
    assert r"\cos" in tex and "proved" in tex   # the claim's formula (proofs.claims.CLAIMS)
    h = r._repr_html_()
    for text in ("slit.cos1", "eq:supp-sp-cos-1", "proved", "0.250 s", "slit.cos2",
                 "cosine rule across the diagonal X1X2"):
        assert text in h
    # a step without an expression: its text, escaped for LaTeX; the weaker status shown
    r2 = _record("no.such_step", "50% & a_1 < b", "argued", "proved")
    tex2 = r2._repr_latex_()
    assert tex2.startswith("$$") and tex2.endswith("$$")
    assert r"50\% \& a\_1" in tex2 and "argued" in tex2
    h2 = r2._repr_html_()
    assert "50% &amp; a_1 &lt; b" in h2 and "own check: proved" in h2
