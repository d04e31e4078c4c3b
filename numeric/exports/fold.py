"""FOLD export and import of patterns and deployed configurations (FOLD specification 1.1).

FOLD is the origami community's JSON mesh format (``vertices_coords``, ``faces_vertices``,
``edges_vertices``, ``edges_assignment``, frames).  :func:`to_fold` writes an undeployed
pattern (a ``Tessellation``) or a deployed configuration (the result of ``tess.deploy``) as
one FOLD document; :func:`from_fold` reads the panel corners back; :func:`validate_fold`
checks a document against the profile written here; :func:`write_fold` writes a file.

Geometry written
----------------
* One face per panel ``P[i,j]``, a quad, in the panel order ``tess.panel_ids`` (rows bottom
  to top, columns left to right), its vertices in the corner order bottom-left,
  bottom-right, top-right, top-left: counter-clockwise seen from outside the sphere, so the
  FOLD normal (right-hand rule) points away from the centre (the origin).  At ``K = 0`` the
  panels lie in the plane ``z = 0`` and "outside" is ``+z``.
* Coordinates are the package's own 3D points (the same as the JSON and OBJ exports): on the
  sphere of radius ``1/sqrt(K)`` centred at the origin, lengths in the units in which ``K``
  and ``side`` are given (for ``K = 1`` the unit is the sphere radius); ``frame_unit`` is
  ``"unit"`` (no physical unit) and ``sqk:length_unit`` says this in words.
* Vertices: the corners that are one hinge of the connected tessellation (the pattern's
  hinge list ``tess.hinges()``, SM Sec. IV: two neighbouring panels share exactly one hinge)
  are one FOLD vertex; every other corner (the two sides of a cut at its free end, the four
  corners of the square) is a vertex of its own, although in the undeployed pattern the two
  sides of a cut coincide.  So an M x N pattern has ``4MN - (M-1)N - M(N-1) = 2MN + M + N``
  vertices.
* A hinge is written as one vertex only if its two corner images are within ``hinge_tol``
  times the largest coordinate magnitude in *every* exported state.  A relaxed tessellation
  away from its compatible states has open (disconnected) hinges, the gaps of
  eq:supp-sp-comp; such a hinge is written as two vertices and listed in ``sqk:open_hinges``
  as ``[[face, corner], [face, corner], [gap in each frame]]``, so the coordinates of every
  frame are exactly the deployed corners.  A merged vertex sits at the mean of its corner
  images (they agree to rounding, ~1e-16 of the radius).
* Edges: the four sides of every panel.  Panels meet only at hinge vertices, never along a
  side, so every edge is a boundary edge: ``edges_assignment`` ``"B"`` (each side of a cut is
  a boundary edge of its own panel) and ``edges_foldAngle`` 0 (the specification's value for
  border edges).  ``faces_edges`` and ``edges_faces`` are written too.
* Frames: ``to_fold(obj, frames=[c1, c2, ...])`` appends one frame per deployed state
  ``cos(omega) = c_k`` (``tess.deploy(c_k)``) in ``file_frames``, each with its own
  ``vertices_coords``, ``frame_parent`` 0 and ``frame_inherit`` true (faces and edges come
  from the key frame, frame 0, which is ``obj`` itself).

Custom keys (namespace ``sqk:``): ``sqk:K``, ``sqk:M``, ``sqk:N``, ``sqk:side``,
``sqk:cos_omega`` (null for the undeployed pattern), ``sqk:residual`` (pattern residual, or
largest hinge gap of a configuration, as in the JSON export), ``sqk:length_unit``,
``sqk:outside``, ``sqk:hinge_tol`` (the absolute tolerance used), ``sqk:open_hinges`` and
``faces_sqk:panelId`` (``[i, j]`` of each face).

The module reads the attributes of the objects it is given (``corners``, ``panel_ids``,
``hinges()``, ``deploy``, ``tess``, ``cos_omega``, ``residuals``) and imports no solver.
"""
from __future__ import annotations

import json
import math
import numbers
import os

import numpy as np

from numeric.exports.topology import merged_labels
from numeric.input.numbers import real_input_float

__all__ = ["to_fold", "write_fold", "from_fold", "validate_fold", "check_fold_path", "FOLD_SPEC",
           "HINGE_TOL", "MAX_FRAMES"]

#: FOLD specification version written in ``file_spec``
FOLD_SPEC = 1.1
#: default relative tolerance for merging the two images of a hinge into one vertex
HINGE_TOL = 1e-12
#: most deployed frames one document may hold
MAX_FRAMES = 1000

_LENGTH_UNIT = ("lengths in the units of K and side: the panels lie on the sphere of radius "
                "1/sqrt(K) centred at the origin (K = 1: the unit is the sphere radius; "
                "K = 0: the plane z = 0; K < 0: the hyperboloid x^2 - y^2 - z^2 = 1/|K|, x > 0, "
                "in Minkowski coordinates)")
_OUTSIDE = ("faces are counter-clockwise seen from outside: normals point away from the "
            "origin (K > 0) or along +z (K = 0)")
_ASSIGNMENTS = {1.0: set("BMVFU"), 1.1: set("BMVFU"), 1.2: set("BMVFUCJ")}


# ----------------------------------------------------------------------------------------
# export
# ----------------------------------------------------------------------------------------
def _source(obj):
    """``(tess, key corners, cos_omega, residual)`` of a Tessellation or a Configuration."""
    corners_attr = getattr(obj, "corners", None)
    tess = getattr(obj, "tess", None)
    if tess is not None and corners_attr is not None and not callable(corners_attr):
        cos = getattr(obj, "cos_omega", None)
        res = getattr(obj, "residuals", None)
        if cos is None or res is None:
            raise ValueError("obj must be a Tessellation or a Configuration: this "
                             "configuration has no cos_omega or residuals")
        gaps = [abs(float(r)) for r in res]
        return tess, corners_attr, float(cos), max(gaps, default=0.0)
    if callable(corners_attr) and callable(getattr(obj, "hinges", None)) \
            and callable(getattr(obj, "deploy", None)):
        return obj, corners_attr(), None, float(getattr(obj, "residual", 0.0))
    raise ValueError(f"obj must be a Tessellation or a Configuration (a tess.deploy(...) "
                     f"result), got {type(obj).__name__}")


def _corner_array(corners, n_panels, what):
    try:
        c = np.asarray(corners, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{what} must be a (P, 4, 3) array of numbers") from None
    if c.shape != (n_panels, 4, 3) or not np.all(np.isfinite(c)):
        raise ValueError(f"{what} must be a finite ({n_panels}, 4, 3) array, got shape "
                         f"{c.shape}")
    return c


def _frames_arg(frames):
    if frames is None:
        return []
    try:
        ndim = np.ndim(frames)
    except (TypeError, ValueError):
        ndim = None
    if isinstance(frames, (str, bytes, bytearray, dict)) or not hasattr(frames, "__len__") \
            or ndim != 1:
        raise ValueError(f"frames must be None or a non-empty sequence of cos(omega) values "
                         f"in [-1, 1], got {type(frames).__name__}")
    if not 1 <= len(frames) <= MAX_FRAMES:
        raise ValueError(f"frames must hold 1 to {MAX_FRAMES} cos(omega) values, got "
                         f"{len(frames)}")
    return list(frames)


def _hinge_pairs(tess, n_panels):
    try:
        pairs = [((int(a), int(ca)), (int(b), int(cb))) for (a, ca), (b, cb) in tess.hinges()]
    except (TypeError, ValueError):
        raise ValueError("obj.hinges() must list pairs ((panel, corner), (panel, corner))") \
            from None
    for (a, ca), (b, cb) in pairs:
        if not (0 <= a < n_panels and 0 <= b < n_panels and a != b and 0 <= ca < 4
                and 0 <= cb < 4):
            raise ValueError(f"obj.hinges(): bad hinge ({a}, {ca}) - ({b}, {cb}) for "
                             f"{n_panels} panels")
    return pairs


def _topology(n_panels, pairs, states, tol_abs):
    """Vertex id of every corner (P, 4) and the open hinges (hinge, gaps per state)."""
    closed, open_hinges = [], []
    for (a, ca), (b, cb) in pairs:
        gaps = [float(np.linalg.norm(s[a, ca] - s[b, cb])) for s in states]
        if max(gaps) <= tol_abs:
            closed.append((4 * a + ca, 4 * b + cb))
        else:
            open_hinges.append([[a, ca], [b, cb], gaps])
    ids, nv = merged_labels(4 * n_panels, closed)
    return ids.reshape(n_panels, 4), nv, open_hinges


def _coords(state, ids, nv):
    """Vertex coordinates: the mean of the corner images of each vertex."""
    acc = np.zeros((nv, 3))
    cnt = np.zeros(nv)
    np.add.at(acc, ids.ravel(), state.reshape(-1, 3))
    np.add.at(cnt, ids.ravel(), 1.0)
    return [[float(x) for x in row] for row in acc / cnt[:, None]]


def _edges(faces):
    """FOLD edges of the quads: (edges_vertices, edges_faces, faces_edges)."""
    index, ev, ef, fe = {}, [], [], []
    for f, fv in enumerate(faces):
        row = []
        for i in range(4):
            u, v = fv[i], fv[(i + 1) % 4]
            key = (min(u, v), max(u, v))
            if key not in index:
                index[key] = len(ev)
                ev.append([u, v])
                ef.append([f])
            else:
                ef[index[key]].append(f)
            row.append(index[key])
        fe.append(row)
    return ev, ef, fe


def to_fold(obj, frames=None, hinge_tol=HINGE_TOL):
    """The FOLD document (a dict, FOLD spec 1.1) of a Tessellation or a Configuration.

    ``obj``: an undeployed ``Tessellation`` (key frame class ``creasePattern``) or a deployed
    ``Configuration`` (``foldedForm``).  ``frames``: None or 1 to :data:`MAX_FRAMES` values of
    ``cos(omega)`` (numbers per the package's input rule, each in the feasible domain of
    ``tess.deploy``); each adds a frame with the coordinates of ``tess.deploy(c)``.
    ``hinge_tol`` (a real number in [0, 1e-3]): a hinge is one vertex when its two corner
    images agree to ``hinge_tol`` times the largest coordinate magnitude in every state.
    Layout, orientation and custom keys: module docstring.
    """
    tess, key_corners, cos_key, residual = _source(obj)
    tol = real_input_float(hinge_tol, "hinge_tol", "[0, 1e-3]")
    if np.ndim(tol) != 0:
        raise ValueError(f"hinge_tol must be one real number in [0, 1e-3], got an array of "
                         f"shape {np.shape(tol)}")
    tol = float(tol)
    if not 0 <= tol <= 1e-3:
        raise ValueError(f"hinge_tol must be a finite real number in [0, 1e-3], got {tol!r}")
    cos_frames = _frames_arg(frames)
    panel_ids = [tuple(int(v) for v in pid) for pid in tess.panel_ids]
    n_panels = len(panel_ids)
    M, N, K = int(tess.M), int(tess.N), float(tess.K)
    if n_panels != M * N:
        raise ValueError(f"obj has {n_panels} panels, expected M*N = {M * N}")
    pairs = _hinge_pairs(tess, n_panels)
    states = [_corner_array(key_corners, n_panels, "obj corners")]
    frame_meta = []
    for k, c in enumerate(cos_frames):
        try:
            conf = tess.deploy(c)
        except ValueError as exc:
            raise ValueError(f"frames[{k}]: {exc}") from None
        states.append(_corner_array(conf.corners, n_panels, f"frames[{k}] corners"))
        gaps = [abs(float(r)) for r in conf.residuals]
        frame_meta.append((float(conf.cos_omega), max(gaps, default=0.0)))
    scale = max(float(np.max(np.abs(s))) for s in states) or 1.0
    ids, nv, open_hinges = _topology(n_panels, pairs, states, tol * scale)
    faces = ids.tolist()
    ev, ef, fe = _edges(faces)
    assignment = ["B" if len(f) == 1 else "U" for f in ef]
    planar = all(float(np.max(np.abs(s[..., 2]))) == 0.0 for s in states)
    doc = {
        "file_spec": FOLD_SPEC,
        "file_creator": "sqk",
        "file_title": f"SQK {M} x {N} tessellation (K = {K!r}, side = {float(tess.side)!r})",
        "file_classes": ["singleModel"] + (["animation"] if cos_frames else []),
        "frame_title": ("undeployed pattern" if cos_key is None
                        else f"deployed at cos(omega) = {cos_key!r}"),
        "frame_classes": ["creasePattern" if cos_key is None else "foldedForm"],
        "frame_attributes": ["2D" if planar else "3D", "manifold", "orientable"],
        "frame_unit": "unit",
        "sqk:length_unit": _LENGTH_UNIT,
        "sqk:outside": _OUTSIDE,
        "sqk:K": K, "sqk:M": M, "sqk:N": N, "sqk:side": float(tess.side),
        "sqk:cos_omega": cos_key,
        "sqk:residual": float(residual),
        "sqk:hinge_tol": tol * scale,
        "sqk:open_hinges": open_hinges,
        "vertices_coords": _coords(states[0], ids, nv),
        "faces_vertices": faces,
        "faces_edges": fe,
        "faces_sqk:panelId": [list(p) for p in panel_ids],
        "edges_vertices": ev,
        "edges_faces": ef,
        "edges_assignment": assignment,
        "edges_foldAngle": [0.0] * len(ev),
    }
    if cos_frames:
        doc["file_frames"] = [
            {"frame_title": f"deployed at cos(omega) = {c!r}",
             "frame_classes": ["foldedForm"],
             "frame_parent": 0, "frame_inherit": True,
             "sqk:cos_omega": c, "sqk:residual": r,
             "vertices_coords": _coords(s, ids, nv)}
            for (c, r), s in zip(frame_meta, states[1:])]
    return doc


def check_fold_path(path):
    """The checked output ``path`` as a str (str or os.PathLike, not a directory, in an
    existing writable directory), or ValueError naming ``path``; nothing is written."""
    if isinstance(path, (bytes, bytearray)) or not isinstance(path, (str, os.PathLike)):
        raise ValueError(f"path must be a file path (str or os.PathLike), got "
                         f"{type(path).__name__}")
    p = os.fspath(path)
    if not isinstance(p, str) or not p.strip() or "\x00" in p:
        raise ValueError(f"path must be a non-empty file path, got {p!r}")
    if os.path.isdir(p):
        raise ValueError(f"path must be a file, not the directory {p!r}")
    parent = os.path.dirname(os.path.abspath(p))
    if not os.path.isdir(parent):
        raise ValueError(f"path: the directory {parent!r} does not exist")
    if not os.access(parent, os.W_OK) or (os.path.exists(p) and not os.access(p, os.W_OK)):
        raise ValueError(f"path {p!r} is not writable")
    return p


def write_fold(obj, path, frames=None, hinge_tol=HINGE_TOL):
    """Write ``to_fold(obj, frames, hinge_tol)`` as a ``.fold`` (JSON) file; returns the path.

    ``path`` (str or os.PathLike, in an existing writable directory, not a directory) is
    checked before anything is computed.
    """
    p = check_fold_path(path)
    text = json.dumps(to_fold(obj, frames=frames, hinge_tol=hinge_tol), allow_nan=False)
    with open(p, "w") as fh:
        fh.write(text)
    return p


# ----------------------------------------------------------------------------------------
# validation
# ----------------------------------------------------------------------------------------
def _is_int(v):
    return isinstance(v, numbers.Integral) and not isinstance(v, (bool, np.bool_))


def _is_real(v):
    if not isinstance(v, numbers.Real) or isinstance(v, (bool, np.bool_)):
        return False
    try:
        return math.isfinite(float(v))
    except OverflowError:
        return False


def _list(doc, key, where):
    v = doc.get(key)
    if not isinstance(v, list):
        raise ValueError(f"{where}{key} must be a list, got {type(v).__name__}")
    return v


def _check_coords(frame, where):
    coords = _list(frame, "vertices_coords", where)
    if not coords:
        raise ValueError(f"{where}vertices_coords must not be empty")
    out = np.zeros((len(coords), 3))
    for k, c in enumerate(coords):
        if not isinstance(c, list) or len(c) not in (2, 3) or not all(map(_is_real, c)):
            raise ValueError(f"{where}vertices_coords[{k}] must be 2 or 3 finite numbers, "
                             f"got {c!r}")
        out[k, :len(c)] = c
    return out


def _check_faces(frame, nv, where):
    faces = _list(frame, "faces_vertices", where)
    if not faces:
        raise ValueError(f"{where}faces_vertices must not be empty")
    for f, fv in enumerate(faces):
        if not isinstance(fv, list) or len(fv) != 4:
            n = len(fv) if isinstance(fv, list) else type(fv).__name__
            raise ValueError(f"{where}faces_vertices[{f}] must be a quad (4 vertex ids), "
                             f"got {n}")
        for i, v in enumerate(fv):
            if not _is_int(v) or not 0 <= v < nv:
                raise ValueError(f"{where}faces_vertices[{f}][{i}] = {v!r} is not a vertex "
                                 f"id in [0, {nv})")
        if len(set(fv)) != 4:
            raise ValueError(f"{where}faces_vertices[{f}] repeats a vertex: {fv}")
    used = {v for fv in faces for v in fv}
    if len(used) != nv:
        missing = min(set(range(nv)) - used)
        raise ValueError(f"{where}vertex {missing} is in no face (vertices_coords has {nv} "
                         f"vertices)")
    return faces


def _check_edges(frame, faces, nv, spec, where):
    ev = _list(frame, "edges_vertices", where)
    ea = _list(frame, "edges_assignment", where)
    if len(ea) != len(ev):
        raise ValueError(f"{where}edges_assignment has {len(ea)} entries for {len(ev)} edges")
    index = {}
    for e, uv in enumerate(ev):
        if not isinstance(uv, list) or len(uv) != 2 or not all(_is_int(v) and 0 <= v < nv
                                                               for v in uv) or uv[0] == uv[1]:
            raise ValueError(f"{where}edges_vertices[{e}] must be 2 distinct vertex ids in "
                             f"[0, {nv}), got {uv!r}")
        key = (min(uv), max(uv))
        if key in index:
            raise ValueError(f"{where}edges_vertices[{e}] repeats edge {index[key]}")
        index[key] = e
        if not isinstance(ea[e], str) or ea[e] not in _ASSIGNMENTS[spec]:
            raise ValueError(f"{where}edges_assignment[{e}] = {ea[e]!r} is not one of "
                             f"{sorted(_ASSIGNMENTS[spec])} (file_spec {spec})")
    sides = [[] for _ in ev]                       # (face, +1 along the edge / -1 against)
    for f, fv in enumerate(faces):
        for i in range(4):
            u, v = fv[i], fv[(i + 1) % 4]
            e = index.get((min(u, v), max(u, v)))
            if e is None:
                raise ValueError(f"{where}side {i} [{u}, {v}] of face {f} is not in "
                                 f"edges_vertices")
            sides[e].append((f, 1 if ev[e][0] == u else -1))
    for e, s in enumerate(sides):
        want = {"B": (1,), "C": (1, 2)}.get(ea[e], (2,))
        if len(s) not in want:
            raise ValueError(f"{where}edge {e} ({ea[e]!r}) is a side of {len(s)} faces, "
                             f"expected {' or '.join(map(str, want))}")
        if len(s) == 2 and s[0][1] == s[1][1]:
            raise ValueError(f"{where}faces {s[0][0]} and {s[1][0]} traverse edge {e} in the "
                             f"same direction: inconsistent orientation")
    return ev, ea, sides, index


def _check_edge_extras(frame, faces, ev, ea, sides, index, where):
    if "edges_foldAngle" in frame:
        fa = _list(frame, "edges_foldAngle", where)
        if len(fa) != len(ev):
            raise ValueError(f"{where}edges_foldAngle has {len(fa)} entries for {len(ev)} "
                             f"edges")
        for e, a in enumerate(fa):
            sign_ok = {"B": a == 0, "C": a == 0, "F": a == 0, "J": a == 0, "M": a <= 0,
                       "V": a >= 0}.get(ea[e], True) if _is_real(a) else False
            if not _is_real(a) or not -180 <= a <= 180 or not sign_ok:
                raise ValueError(f"{where}edges_foldAngle[{e}] = {a!r} does not fit "
                                 f"assignment {ea[e]!r} (degrees in [-180, 180]; 0 for B)")
    if "faces_edges" in frame:
        fe = _list(frame, "faces_edges", where)
        for f, fv in enumerate(faces):
            want = [index[(min(fv[i], fv[(i + 1) % 4]), max(fv[i], fv[(i + 1) % 4]))]
                    for i in range(4)]
            if f >= len(fe) or fe[f] != want:
                raise ValueError(f"{where}faces_edges[{f}] must be {want} (the edges "
                                 f"between consecutive faces_vertices)")
        if len(fe) != len(faces):
            raise ValueError(f"{where}faces_edges has {len(fe)} entries for {len(faces)} "
                             f"faces")
    if "edges_faces" in frame:
        efs = _list(frame, "edges_faces", where)
        if len(efs) != len(ev):
            raise ValueError(f"{where}edges_faces has {len(efs)} entries for {len(ev)} edges")
        for e, s in enumerate(sides):
            got = efs[e] if isinstance(efs[e], list) else None
            if got is not None and not all(f is None or _is_int(f) for f in got):
                got = None
            if got is None or sorted(f for f in got if f is not None) != sorted(f for f, _ in s):
                raise ValueError(f"{where}edges_faces[{e}] must list the faces "
                                 f"{sorted(f for f, _ in s)} of that edge, got {efs[e]!r}")


def _check_geometry(coords, faces, K, where):
    """Points on the sphere (K > 0) or the plane z = 0 (K = 0); outward face normals."""
    if K == 0:
        if np.any(coords[:, 2] != 0):
            k = int(np.nonzero(coords[:, 2])[0][0])
            raise ValueError(f"{where}vertices_coords[{k}]: K = 0, vertices must lie in the "
                             f"plane z = 0")
    elif K < 0:
        with np.errstate(all="ignore"):
            q = (coords[:, 0] ** 2 - coords[:, 1] ** 2 - coords[:, 2] ** 2) * -K
        bad = np.nonzero(~((np.abs(q - 1) <= 1e-9) & (coords[:, 0] > 0)))[0]
        if len(bad):
            raise ValueError(f"{where}vertices_coords[{int(bad[0])}] is not on the hyperboloid "
                             f"x^2 - y^2 - z^2 = 1/|K| = {-1 / K!r}, x > 0")
    else:
        with np.errstate(all="ignore"):
            r = np.linalg.norm(coords, axis=1) * math.sqrt(K)
        bad = np.nonzero(~(np.abs(r - 1) <= 1e-9))[0]
        if len(bad):
            raise ValueError(f"{where}vertices_coords[{int(bad[0])}] is not on the sphere of "
                             f"radius 1/sqrt(K) = {1 / math.sqrt(K)!r} about the origin")
    pts = coords[np.asarray(faces)]                                 # (F, 4, 3)
    with np.errstate(all="ignore"):
        normal = np.cross(pts, np.roll(pts, -1, axis=1)).sum(axis=1)    # Newell: 2 x area
        out = normal[:, 2] if K == 0 else np.einsum("fk,fk->f", normal, pts.mean(axis=1))
        size = np.linalg.norm(normal, axis=1) * (1.0 if K == 0 else
                                                 np.linalg.norm(pts.mean(axis=1), axis=1))
        bad = np.nonzero(~(out > 1e-12 * np.maximum(size, 1e-300)))[0]
    if len(bad):
        f = int(bad[0])
        side = "+z" if K == 0 else "away from the centre"
        raise ValueError(f"{where}faces_vertices[{f}] is not counter-clockwise seen from "
                         f"outside: its normal must point {side} (flipped or degenerate "
                         f"face)")


def _check_frame(frame, K, spec, where):
    coords = _check_coords(frame, where)
    faces = _check_faces(frame, len(coords), where)
    edges = _check_edges(frame, faces, len(coords), spec, where)
    _check_geometry(coords, faces, K, where)
    _check_edge_extras(frame, faces, *edges, where)
    ids = frame.get("faces_sqk:panelId")
    if ids is not None and (not isinstance(ids, list) or len(ids) != len(faces) or not all(
            isinstance(p, list) and len(p) == 2 and all(map(_is_int, p)) for p in ids)):
        raise ValueError(f"{where}faces_sqk:panelId must be one [i, j] pair of ints per face")
    return coords, faces


def _as_doc(doc):
    if isinstance(doc, (str, bytes, bytearray)):
        try:
            doc = json.loads(doc)
        except ValueError as exc:
            raise ValueError(f"doc is not valid JSON text: {exc}") from None
    if not isinstance(doc, dict):
        raise ValueError(f"doc must be a FOLD document (a dict or its JSON text), got "
                         f"{type(doc).__name__}")
    return doc


def _frames(doc):
    """Validated effective frames (frame 0 = the key frame): list of (frame dict, coords,
    faces)."""
    doc = _as_doc(doc)
    required = ("file_spec", "vertices_coords", "faces_vertices", "edges_vertices",
                "edges_assignment", "sqk:K")
    for key in required:
        if key not in doc:
            raise ValueError(f"required key {key!r} is missing (required: {list(required)})")
    spec = doc["file_spec"]
    if not _is_real(spec) or float(spec) not in _ASSIGNMENTS:
        raise ValueError(f"file_spec must be one of 1, 1.1, 1.2, got {spec!r}")
    K = doc["sqk:K"]
    if not _is_real(K):
        raise ValueError(f"sqk:K must be a finite real number, got {K!r}")
    key = {k: v for k, v in doc.items() if not k.startswith("file_")}
    out = [(key, *_check_frame(key, float(K), float(spec), ""))]
    raw = doc.get("file_frames", [])
    if not isinstance(raw, list):
        raise ValueError(f"file_frames must be a list, got {type(raw).__name__}")
    for i, fr in enumerate(raw):
        where = f"file_frames[{i}]: "
        if not isinstance(fr, dict):
            raise ValueError(f"{where}a frame must be a dict, got {type(fr).__name__}")
        bad = [k for k in fr if k.startswith("file_")]
        if bad:
            raise ValueError(f"{where}file-level key {bad[0]!r} inside a frame")
        inherit = fr.get("frame_inherit", False)
        if not isinstance(inherit, bool):
            raise ValueError(f"{where}frame_inherit must be true or false, got {inherit!r}")
        par = fr.get("frame_parent")
        if par is not None and (not _is_int(par) or not 0 <= par <= i):
            raise ValueError(f"{where}frame_parent must be an earlier frame id in [0, {i}], "
                             f"got {par!r}")
        if inherit and par is None:
            raise ValueError(f"{where}frame_inherit is true but frame_parent is missing")
        eff = dict(out[par][0]) if inherit else {}
        eff.update(fr)
        out.append((eff, *_check_frame(eff, float(K), float(spec), where)))
    return out


def validate_fold(doc):
    """Check a FOLD document (dict or JSON text) against the profile :func:`to_fold` writes;
    returns the document (a dict) or raises ValueError naming the first problem.

    Checked: the required keys (``file_spec`` 1, 1.1 or 1.2, ``vertices_coords``,
    ``faces_vertices``, ``edges_vertices``, ``edges_assignment``, ``sqk:K``), coordinates
    (2 or 3 finite numbers, on the sphere of radius ``1/sqrt(K)`` or in the plane ``z = 0``),
    every face a quad of distinct vertex ids in range and every vertex in a face, the
    orientation (every face counter-clockwise seen from outside: Newell normal away from the
    origin, or ``+z`` at ``K = 0``; an interior edge traversed in opposite directions), the
    edges matching the faces (each face side is exactly one edge, a ``B`` edge a side of one
    face, ``M``/``V``/``F``/``U`` of two, no dangling edge), ``edges_foldAngle``,
    ``faces_edges`` and ``edges_faces`` when present, and every frame of ``file_frames``
    (``frame_parent`` an earlier frame, ``frame_inherit``, the same checks on the inherited
    frame).
    """
    doc = _as_doc(doc)
    _frames(doc)
    return doc


def from_fold(doc):
    """Panel corners of a FOLD document (dict or JSON text), validated by
    :func:`validate_fold`.

    Returns ``{"corners": (P, 4, 3) array, "panel_ids": list of (i, j) (None without
    ``faces_sqk:panelId``), "K": float, "cos_omega": float or None, "frames": [{"corners",
    "cos_omega"}, ...]}``; the corners of face ``f`` are ``vertices_coords`` at
    ``faces_vertices[f]`` in order, so ``from_fold(to_fold(x))["corners"]`` are the corners of
    ``x`` (hinge corners: the mean of their two images, equal to rounding).
    """
    frames = _frames(_as_doc(doc))
    key, coords, faces = frames[0]
    ids = key.get("faces_sqk:panelId")

    def corners(c, f):
        return c[np.asarray(f)].copy()

    def cos(fr):
        v = fr.get("sqk:cos_omega")
        return float(v) if _is_real(v) else None

    return {"corners": corners(coords, faces),
            "panel_ids": None if ids is None else [tuple(p) for p in ids],
            "K": float(key["sqk:K"]),
            "cos_omega": cos(key),
            "frames": [{"corners": corners(c, f), "cos_omega": cos(fr)}
                       for fr, c, f in frames[1:]]}
