"""ASCII STL export (numeric.exports.stl): facet counts, outward normals, watertight slabs.

Independent references: the STL text is parsed here with its own reader (the ASCII STL
grammar: ``solid``, ``facet normal``, ``outer loop``, three ``vertex``, ``endloop``,
``endfacet``, ``endsolid``); normals are recomputed from the written vertices (right-hand
rule); watertightness is counted on edges keyed by the written vertex coordinates; the slab
volume from the divergence theorem (sum of v0 . (v1 x v2) / 6 over the facets) is compared
with the prism volume thickness x (mid-surface area vectors . panel normal), both from the
parsed vertices.
"""
import argparse
import math
from collections import Counter

import numpy as np
import pytest

from numeric import Tessellation
from numeric.exports.stl import add_stl_options, stl_triangles, to_stl, write_from_args

_CACHE = {}


def pattern(K):
    if K not in _CACHE:
        _CACHE[K] = Tessellation.square(3, 3, math.pi / 3 if K else 1.0, K, kb=0.4)
    return _CACHE[K]


def parse_stl(text):
    """Facets of an ASCII STL text: list of (normal (3,), vertices (3, 3), vertex keys)."""
    lines = [ln.split() for ln in text.strip().splitlines()]
    assert lines[0][0] == "solid" and lines[-1][0] == "endsolid"
    facets, k = [], 1
    while k < len(lines) - 1:
        head = lines[k]
        assert head[:2] == ["facet", "normal"] and len(head) == 5, head
        assert lines[k + 1] == ["outer", "loop"]
        verts = lines[k + 2:k + 5]
        assert all(v[0] == "vertex" and len(v) == 4 for v in verts), verts
        assert lines[k + 5] == ["endloop"] and lines[k + 6] == ["endfacet"]
        facets.append((np.array([float(t) for t in head[2:]]),
                       np.array([[float(t) for t in v[1:]] for v in verts]),
                       [tuple(v[1:]) for v in verts]))
        k += 7
    return facets


def _right_hand(v):
    n = np.cross(v[1] - v[0], v[2] - v[0])
    return n / np.linalg.norm(n)


@pytest.mark.parametrize("K", [1, 0])
@pytest.mark.parametrize("deployed", [False, True])
def test_surface_two_triangles_per_panel_normals_outward(K, deployed):
    t = pattern(K)
    obj = t.deploy(-0.3) if deployed else t
    facets = parse_stl(to_stl(obj))
    P = t.M * t.N
    assert len(facets) == 2 * P                       # 2 triangles per panel (the brief)
    assert sum(len(f[2]) for f in facets) == 6 * P
    for n, v, _ in facets:
        assert np.linalg.norm(n) == pytest.approx(1, abs=1e-8)
        assert np.dot(n, _right_hand(v)) > 1 - 1e-8   # written normal = right-hand normal
        if K:
            assert np.dot(n, v.mean(axis=0)) > 0      # away from the sphere's centre
        else:
            assert n[2] > 1 - 1e-12                   # the plane z = 0, facing +z
    # the triangles cover the corners: every panel corner occurs among the vertices
    corners = obj.corners if deployed else t.corners()
    verts = np.vstack([f[1] for f in facets])
    for q in corners.reshape(-1, 3):
        assert np.min(np.linalg.norm(verts - q, axis=1)) < 1e-15 * max(1, np.abs(q).max()) + 1e-300


@pytest.mark.parametrize("K", [1, 0])
@pytest.mark.parametrize("deployed", [False, True])
def test_slab_is_watertight_and_outward(K, deployed):
    t = pattern(K)
    obj = t.deploy(0.2) if deployed else t
    th = 0.02
    facets = parse_stl(to_stl(obj, thickness=th))
    P = t.M * t.N
    assert len(facets) == 12 * P                      # top 2 + bottom 2 + 4 walls x 2
    for p in range(P):  # each slab is a closed solid (slabs of neighbours may touch)
        edges, directed = Counter(), Counter()
        for _, _, keys in facets[12 * p:12 * (p + 1)]:
            for i in range(3):
                a, b = keys[i], keys[(i + 1) % 3]
                edges[frozenset((a, b))] += 1
                directed[(a, b)] += 1
        assert len(edges) == 18                       # closed triangulated prism: E = 3F/2
        assert set(edges.values()) == {2}             # every edge in exactly 2 triangles
        assert set(directed.values()) == {1}          # ... once each way: consistently oriented
    R = 1 / math.sqrt(K) if K else None
    corners = obj.corners if deployed else t.corners()
    for p in range(P):
        slab = facets[12 * p:12 * (p + 1)]
        vol = sum(np.dot(v[0], np.cross(v[1], v[2])) for _, v, _ in slab) / 6
        c = corners[p]
        nrm = np.cross(c[2] - c[0], c[3] - c[1])
        nrm /= np.linalg.norm(nrm)
        area = 0.5 * (np.cross(c[1] - c[0], c[2] - c[0]) + np.cross(c[2] - c[0], c[3] - c[0]))
        assert vol == pytest.approx(th * abs(np.dot(area, nrm)), rel=1e-9)   # outward: > 0
        for n, v, _ in slab:
            assert np.dot(n, _right_hand(v)) > 1 - 1e-8
            if K and np.all(np.linalg.norm(v, axis=1) > R + th / 4):   # a top face
                assert np.dot(n, v.mean(axis=0)) > 0


def test_path_and_methods(tmp_path):
    t = pattern(1)
    path = tmp_path / "p.stl"
    text = t.to_stl(0.01, path=str(path))
    assert path.read_text() == text
    cfg = t.deploy(0.0)
    assert cfg.to_stl() == to_stl(cfg)
    assert to_stl(cfg).startswith("solid sqk_configuration")
    tri, fn = stl_triangles(cfg.corners, 1, "1/100")  # text through the safe grammar
    assert tri.shape == (12 * 9, 3, 3) and fn.shape == (12 * 9, 3)


@pytest.mark.parametrize("bad", [-0.1, float("nan"), float("inf"), "abc", "1e309", None, 1j,
                                 [0.1, 0.2], 1.0, 2.0, "__import__('os')"])
def test_bad_thickness(bad):
    # 1.0 and 2.0 reach the sphere's centre for K = 1 (allowed: [0, 1/sqrt(K)))
    with pytest.raises(ValueError, match="thickness"):
        to_stl(pattern(1), thickness=bad)


def test_bad_obj_and_path(tmp_path):
    for bad in (None, 3, "x", object()):
        with pytest.raises(ValueError, match="obj"):
            to_stl(bad)
    with pytest.raises(ValueError, match="path"):
        to_stl(pattern(1), path=str(tmp_path / "missing" / "x.stl"))


def test_cli_options(tmp_path):
    p = add_stl_options(argparse.ArgumentParser())
    out = tmp_path / "o.stl"
    args = p.parse_args(["--stl", str(out), "--thickness", "pi/200"])
    assert args.thickness == pytest.approx(math.pi / 200)
    assert write_from_args(pattern(1), args) == str(out)
    assert len(parse_stl(out.read_text())) == 12 * 9
    assert write_from_args(pattern(1), p.parse_args([])) is None
    with pytest.raises(SystemExit):
        p.parse_args(["--thickness", "-1"])
