"""FOLD export and import (numeric.exports.fold): valid documents for patterns and deployed
configurations, round trips, hinge vertices, frames and the validator's rejections.

Independent references: the vertex partition is compared with the distinct 3D corner positions
of a deployed configuration compatible at its state (there every cut is open and every hinge
closed, so coinciding corners are exactly the hinges); orientation is measured with the cross
product of the diagonals (the validator uses Newell's sum); frame coordinates are compared
with ``tess.deploy(c).corners``.
"""
import json
import math
import os

import numpy as np
import pytest

from numeric import Tessellation
from numeric.exports.fold import (check_fold_path, from_fold, to_fold, validate_fold,
                                  write_fold)

PATTERNS = {  # (M, N, side, K): the cases of the brief, 3x3 and 5x5 at K = 1 and K = 0
    "3x3 K=1": (3, 3, math.pi / 3, 1),
    "5x5 K=1": (5, 5, math.pi / 3, 1),
    "3x3 K=0": (3, 3, 1.0, 0),
    "5x5 K=0": (5, 5, 1.0, 0),
}
_CACHE = {}


def pattern(name):
    if name not in _CACHE:
        M, N, side, K = PATTERNS[name]
        _CACHE[name] = Tessellation.square(M, N, side, K, kb=0.4)
    return _CACHE[name]


def designed(name, c_star=0.0):
    """A pattern compatible at cos(omega*) = c_star (eq:supp-sp-opt-loop) and its deployed
    configuration there: every hinge closes (gaps ~1e-16), every cut is open."""
    key = ("design", name, c_star)
    if key not in _CACHE:
        res = pattern(name).design(c_star)
        assert res.constraint_residual < 1e-13
        _CACHE[key] = (res.tess, res.tess.deploy(c_star))
    return _CACHE[key]


def clusters(points, tol):
    """Label of each point: points closer than ``tol`` (transitively) share a label."""
    pts = np.asarray(points, float).reshape(-1, 3)
    d = np.linalg.norm(pts[:, None, :] - pts[None, :, :], axis=2)
    label = -np.ones(len(pts), dtype=int)
    n = 0
    for i in range(len(pts)):
        if label[i] < 0:
            stack = [i]
            label[i] = n
            while stack:
                j = stack.pop()
                for k in np.nonzero((d[j] < tol) & (label < 0))[0]:
                    label[k] = n
                    stack.append(k)
            n += 1
    return label, n


def same_partition(a, b):
    """True if the labelings a and b group the same items together."""
    return len(set(zip(a, b))) == len(set(a)) == len(set(b))


def outward(corners, K):
    """Per panel: is the diagonal normal (p2 - p0) x (p3 - p1) outward (away from the origin,
    or +z at K = 0)?  A convex quad counter-clockwise seen from outside has it so."""
    c = np.asarray(corners, float)
    n = np.cross(c[:, 2] - c[:, 0], c[:, 3] - c[:, 1])
    return n[:, 2] > 0 if K == 0 else np.einsum("pk,pk->p", n, c.mean(axis=1)) > 0


def face_corners(doc, coords=None):
    xyz = np.asarray(doc["vertices_coords"] if coords is None else coords, float)
    return xyz[np.asarray(doc["faces_vertices"])]


# ---------------------------------------------------------------------------- valid FOLD
@pytest.mark.parametrize("name", sorted(PATTERNS))
def test_pattern_fold_is_valid(name):
    t = pattern(name)
    M, N, K = t.M, t.N, float(t.K)
    doc = to_fold(t)
    assert validate_fold(doc) is doc
    text = json.dumps(doc, allow_nan=False)          # plain JSON (no NaN, no numpy types)
    validate_fold(text)
    assert doc["file_spec"] == 1.1 and doc["file_creator"] == "sqk"
    assert doc["frame_unit"] == "unit" and "sphere" in doc["sqk:length_unit"]
    assert doc["frame_classes"] == ["creasePattern"] and doc["sqk:cos_omega"] is None
    # K = 0: the plane z = 0, "outside" is +z (2D); K > 0: 3D on the sphere
    assert doc["frame_attributes"][0] == ("2D" if K == 0 else "3D")
    # 4 corners per panel, minus one per hinge: (M-1)N horizontal and M(N-1) vertical
    # neighbour pairs share exactly one hinge (SM Sec. IV) -> 2MN + M + N vertices
    assert len(doc["vertices_coords"]) == 4 * M * N - (M - 1) * N - M * (N - 1)
    assert doc["sqk:open_hinges"] == []
    faces = doc["faces_vertices"]
    assert len(faces) == M * N and all(len(f) == 4 and len(set(f)) == 4 for f in faces)
    assert [tuple(p) for p in doc["faces_sqk:panelId"]] == t.panel_ids
    assert outward(face_corners(doc), K).all()
    # panels meet only at vertices: 4 boundary edges per panel, each the side of one face
    assert len(doc["edges_vertices"]) == 4 * M * N
    assert set(doc["edges_assignment"]) == {"B"} and set(doc["edges_foldAngle"]) == {0.0}
    sides = {frozenset((f[i], f[(i + 1) % 4])) for f in faces for i in range(4)}
    assert sides == {frozenset(e) for e in doc["edges_vertices"]}


def test_deployed_configuration_fold_is_valid():
    tess, conf = designed("3x3 K=1")
    doc = to_fold(conf)
    validate_fold(json.dumps(doc))
    assert doc["frame_classes"] == ["foldedForm"] and doc["sqk:cos_omega"] == 0.0
    assert doc["sqk:open_hinges"] == []               # compatible: every hinge closed
    assert doc["sqk:residual"] == max(abs(float(r)) for r in conf.residuals)
    assert outward(face_corners(doc), 1).all()
    # deployed panels stay on the sphere of radius 1/sqrt(K) = 1
    assert np.allclose(np.linalg.norm(doc["vertices_coords"], axis=1), 1, atol=1e-14)


# ------------------------------------------------------------------- hinges and vertices
@pytest.mark.parametrize("name", ["3x3 K=1", "5x5 K=0",
                                  pytest.param("5x5 K=1", marks=pytest.mark.slow)])
def test_vertices_are_the_distinct_points_of_an_open_deployment(name):
    tess, conf = designed(name)
    radius = 1.0 if float(tess.K) == 0 else 1 / math.sqrt(float(tess.K))
    label, n_open = clusters(conf.corners, 1e-9 * radius)
    for doc in (to_fold(tess), to_fold(conf)):
        ids = np.asarray(doc["faces_vertices"]).ravel()
        assert len(doc["vertices_coords"]) == n_open
        assert same_partition(ids, label)      # the same corners, not only the same count
    # in the undeployed pattern the two sides of every cut coincide: fewer distinct points,
    # so the pattern geometry alone cannot tell hinges from cut ends
    _, n_closed = clusters(tess.corners(), 1e-9 * radius)
    assert n_closed < n_open


def test_open_hinge_of_an_incompatible_state_is_two_vertices():
    t = pattern("3x3 K=1")
    conf = t.deploy(-0.5)                 # compatible only at -1 and 1: one hinge gap
    gaps = sorted(abs(float(r)) for r in conf.residuals)
    assert gaps[-1] > 1e-3 and gaps[-2] < 1e-14
    doc = to_fold(conf)
    validate_fold(doc)
    label, n = clusters(conf.corners, 1e-9)
    # 2MN + M + N vertices of the connected 3x3 tessellation, plus one for the open hinge
    assert len(doc["vertices_coords"]) == n == 2 * 9 + 3 + 3 + 1
    assert same_partition(np.asarray(doc["faces_vertices"]).ravel(), label)
    [(h1, h2, g)] = doc["sqk:open_hinges"]
    # the gap of eq:supp-sp-comp as the package measures it from the panel rotations
    assert g[0] == pytest.approx(gaps[-1], rel=1e-12)
    c = conf.corners
    assert np.linalg.norm(c[h1[0], h1[1]] - c[h2[0], h2[1]]) == pytest.approx(gaps[-1],
                                                                             rel=1e-12)


# ------------------------------------------------------------------------ round trips
@pytest.mark.parametrize("name", sorted(PATTERNS))
def test_round_trip_pattern(name, tmp_path):
    t = pattern(name)
    path = tmp_path / "p.fold"
    assert write_fold(t, path) == str(path)
    with open(path) as fh:
        doc = json.load(fh)
    for src in (to_fold(t), doc, json.dumps(doc)):
        back = from_fold(src)
        assert back["corners"].shape == (t.M * t.N, 4, 3)
        assert np.max(np.abs(back["corners"] - t.corners())) <= 1e-15
        assert back["panel_ids"] == t.panel_ids and back["cos_omega"] is None
        assert back["K"] == float(t.K) and back["frames"] == []


@pytest.mark.parametrize("case", ["compatible", "incompatible", "K=0"])
def test_round_trip_configuration(case):
    if case == "compatible":
        _, conf = designed("3x3 K=1")
    elif case == "incompatible":
        conf = pattern("3x3 K=1").deploy(-0.5)
    else:
        conf = pattern("5x5 K=0").deploy(-0.3)
    back = from_fold(json.dumps(to_fold(conf)))
    assert np.max(np.abs(back["corners"] - conf.corners)) <= 1e-15
    assert back["cos_omega"] == float(conf.cos_omega)


# ---------------------------------------------------------------------------- frames
@pytest.mark.parametrize("name,cs", [("3x3 K=1", [-1, -0.5, 0.5]),
                                     ("5x5 K=0", [-1, "-1/2", 0.25])])
def test_three_frames(name, cs):
    t = pattern(name)
    doc = to_fold(t, frames=cs)
    validate_fold(json.dumps(doc))
    assert "animation" in doc["file_classes"] and len(doc["file_frames"]) == 3
    back = from_fold(doc)
    for fr, got, c in zip(doc["file_frames"], back["frames"], cs):
        assert fr["frame_parent"] == 0 and fr["frame_inherit"] is True
        assert fr["frame_classes"] == ["foldedForm"]
        assert set(fr) >= {"vertices_coords"} and "faces_vertices" not in fr   # inherited
        want = t.deploy(c).corners
        assert np.max(np.abs(face_corners(doc, fr["vertices_coords"]) - want)) <= 1e-15
        assert np.max(np.abs(got["corners"] - want)) <= 1e-15
        assert got["cos_omega"] == float(t.deploy(c).cos_omega)
    # the key frame stays the undeployed pattern
    assert np.max(np.abs(back["corners"] - t.corners())) <= 1e-15


def test_frames_of_a_configuration():
    tess, conf = designed("3x3 K=1")
    doc = to_fold(conf, frames=[-1.0, 0.0, 0.3])
    validate_fold(doc)
    back = from_fold(doc)
    assert np.max(np.abs(back["corners"] - conf.corners)) <= 1e-15
    for got, c in zip(back["frames"], (-1.0, 0.0, 0.3)):
        assert np.max(np.abs(got["corners"] - tess.deploy(c).corners)) <= 1e-15
    # compatible only at -1 and 0: the hinge that opens at 0.3 is two vertices in every
    # frame; closed (to rounding) in the key frame and at -1, open at 0.3
    assert len(doc["sqk:open_hinges"]) >= 1
    for _, _, g in doc["sqk:open_hinges"]:
        assert max(g[:3]) < 1e-14 and g[3] > 1e-6


# ------------------------------------------------------------------ validator rejects
def _doc():
    return json.loads(json.dumps(to_fold(pattern("3x3 K=1"), frames=[-0.5])))


def test_validator_rejects_a_triangle():
    doc = _doc()
    doc["faces_vertices"][3] = doc["faces_vertices"][3][:3]
    with pytest.raises(ValueError, match=r"faces_vertices\[3\] must be a quad"):
        validate_fold(doc)


def test_validator_rejects_an_index_out_of_range():
    doc = _doc()
    nv = len(doc["vertices_coords"])
    doc["faces_vertices"][2][1] = nv
    with pytest.raises(ValueError, match=rf"faces_vertices\[2\]\[1\] = {nv} is not a vertex"):
        validate_fold(doc)
    doc = _doc()
    doc["edges_vertices"][5] = [0, -1]
    with pytest.raises(ValueError, match=r"edges_vertices\[5\]"):
        validate_fold(doc)


@pytest.mark.parametrize("name", ["3x3 K=1", "3x3 K=0"])
def test_validator_rejects_a_flipped_face(name):
    doc = json.loads(json.dumps(to_fold(pattern(name))))
    doc["faces_vertices"][4] = doc["faces_vertices"][4][::-1]   # same edges, clockwise
    with pytest.raises(ValueError, match=r"faces_vertices\[4\] is not counter-clockwise"):
        validate_fold(doc)


def test_validator_rejects_a_flipped_frame():
    doc = _doc()
    fr = doc["file_frames"][0]
    fr["vertices_coords"] = [[-x for x in p] for p in fr["vertices_coords"]]  # point reflection
    with pytest.raises(ValueError, match=r"file_frames\[0\]: faces_vertices\[0\] is not "
                                         r"counter-clockwise"):
        validate_fold(doc)


@pytest.mark.parametrize("edit,message", [
    (lambda d: d.pop("faces_vertices"), "required key 'faces_vertices'"),
    (lambda d: d.pop("sqk:K"), "required key 'sqk:K'"),
    (lambda d: d.update(file_spec=2), "file_spec"),
    (lambda d: d["edges_vertices"].pop(), "edges_assignment has 36 entries for 35 edges"),
    (lambda d: (d["edges_vertices"].pop(), d["edges_assignment"].pop()),
     r"side 3 .* of face 8 is not in edges_vertices"),
    (lambda d: d["edges_assignment"].__setitem__(0, "V"), r"edge 0 \('V'\) is a side of 1"),
    (lambda d: d["edges_assignment"].__setitem__(0, "X"), r"edges_assignment\[0\]"),
    (lambda d: d["edges_foldAngle"].__setitem__(0, 90.0), r"edges_foldAngle\[0\]"),
    (lambda d: d["vertices_coords"].append([1.0, 0.0, 0.0]), "is in no face"),
    (lambda d: d["vertices_coords"][0].__setitem__(0, 2.0), r"vertices_coords\[0\] is not on"),
    (lambda d: d["vertices_coords"][0].__setitem__(0, float("nan")), r"vertices_coords\[0\]"),
    (lambda d: d["faces_edges"][0].reverse(), r"faces_edges\[0\]"),
    (lambda d: d["file_frames"][0].update(frame_parent=3), "frame_parent"),
    (lambda d: d["file_frames"][0]["vertices_coords"].pop(), r"file_frames\[0\]: "),
    (lambda d: d["faces_sqk:panelId"].pop(), "panelId"),
])
def test_validator_names_the_problem(edit, message):
    doc = _doc()
    edit(doc)
    with pytest.raises(ValueError, match=message):
        validate_fold(doc)
    with pytest.raises(ValueError, match=message):
        from_fold(doc)


# ------------------------------------------------------------------------- bad input
@pytest.mark.parametrize("kw,name", [
    (dict(obj=None), "obj"), (dict(obj="3x3"), "obj"), (dict(obj=object()), "obj"),
    (dict(frames="0.5"), "frames"), (dict(frames=[]), "frames"), (dict(frames=0.5), "frames"),
    (dict(frames=[2.0]), r"frames\[0\]"), (dict(frames=[0.0, None]), r"frames\[1\]"),
    (dict(frames=[float("nan")]), r"frames\[0\]"), (dict(frames=["__import__('os')"]),
                                                     r"frames\[0\]"),
    (dict(frames=[[0.1, 0.2]]), "frames"), (dict(frames=[0.0] * 1001), "frames"),
    (dict(hinge_tol=-1), "hinge_tol"), (dict(hinge_tol="nan"), "hinge_tol"),
    (dict(hinge_tol=[1e-12, 1e-12]), "hinge_tol"), (dict(hinge_tol=None), "hinge_tol"),
])
def test_to_fold_bad_arguments(kw, name):
    args = dict(obj=pattern("3x3 K=1"), frames=None, hinge_tol=1e-12)
    args.update(kw)
    with pytest.raises(ValueError, match=name):
        to_fold(args.pop("obj"), **args)


def test_write_fold_checks_the_path_first(tmp_path):
    bad = [tmp_path, tmp_path / "missing" / "x.fold", "", None, 3, b"x.fold", "a\x00b"]
    for path in bad:
        # obj is invalid too: the path error must come first, before any computation
        with pytest.raises(ValueError, match="path"):
            write_fold(object(), path)
        with pytest.raises(ValueError, match="path"):
            check_fold_path(path)
    assert os.listdir(tmp_path) == []
    assert check_fold_path(tmp_path / "ok.fold") == str(tmp_path / "ok.fold")


@pytest.mark.parametrize("doc", [None, 42, [], "not json", "[1, 2]", {}])
def test_from_fold_bad_documents(doc):
    with pytest.raises(ValueError, match="doc|required key"):
        from_fold(doc)


def test_cli_fold_option(tmp_path):
    """``sqk pattern|deploy --fold PATH`` writes a FOLD file that validates and round-trips."""
    import json as _json

    from numeric.exports.fold import from_fold, validate_fold
    from numeric.tools import pattern_cli

    for cmd, extra in (("pattern", []), ("deploy", ["--cos-omega=0"])):
        path = tmp_path / f"{cmd}.fold"
        code = pattern_cli.main([cmd, "--M", "3", "--N", "3", "--side", "pi/3", "--kb", "0.4",
                                 *extra, "--fold", str(path), "--quiet"])
        assert code == 0
        doc = _json.loads(path.read_text())
        validate_fold(doc)
        assert from_fold(doc)["corners"].shape == (9, 4, 3)
