"""Exports of K < 0 patterns and slits: Minkowski coordinates on the hyperboloid.

References: distances and angles measured from the exported points with the Minkowski form
<x, y> = x0 y0 - x1 y1 - x2 y2 (acosh of products of unit vectors, tangent vectors at a
vertex), not taken from the closed forms."""
from __future__ import annotations

import json
import math

import numpy as np
import pytest

from numeric import Slit
from numeric.exports.fold import validate_fold
from numeric.exports.reprs import slit_void_points
from numeric.patterns.pattern import Tessellation


def _q(a, b):
    return a[0] * b[0] - a[1] * b[1] - a[2] * b[2]


@pytest.mark.parametrize("K", [-1.0, -0.25, -3.0])
def test_void_points_have_the_sides_and_the_angle(K):
    s = Slit(0.5, 0.6, 0.7, 0.4, K=K)
    x = 0.2
    P = slit_void_points(s, x) * math.sqrt(-K)         # unit hyperboloid
    r = math.sqrt(-K)
    for p in P:
        assert abs(_q(p, p) - 1) < 1e-12 and p[0] > 0
    sides = [math.acosh(_q(P[i], P[(i + 1) % 4])) / r for i in range(4)]
    assert np.allclose(sides, [0.5, 0.6, 0.7, 0.4], atol=1e-11)
    F2, X1, X2 = P[0], P[1], P[3]
    t1, t2 = X1 - _q(X1, F2) * F2, X2 - _q(X2, F2) * F2
    cos_alpha = -_q(t1, t2) / math.sqrt(_q(t1, t1) * _q(t2, t2))
    assert abs(cos_alpha - x) < 1e-12
    assert len(s._repr_png_()) > 1000


def test_pattern_exports_on_the_hyperboloid(tmp_path):
    t = Tessellation.square(3, 3, 1.0, -1, kb=0.4)
    cfg = t.deploy(-0.3)
    doc = json.loads(cfg.to_json())
    pts = np.array([c for p in doc["panels"] for c in p["corners"]])
    assert np.abs(pts[:, 0] ** 2 - pts[:, 1] ** 2 - pts[:, 2] ** 2 - 1).max() < 1e-12
    validate_fold(t.to_fold())
    assert t.plot(str(tmp_path / "p.png")).endswith("p.png")
    assert cfg.plot(str(tmp_path / "c.png"), view="3d").endswith("c.png")
    assert t.to_html(str(tmp_path / "v.html"), cos_omegas=[-1, -0.5])
    with pytest.raises(ValueError, match="STL"):
        t.to_stl()
    bad = t.to_fold()
    bad["vertices_coords"][0] = [1.0, 0.0, 0.5]
    with pytest.raises(ValueError, match="hyperboloid"):
        validate_fold(bad)
