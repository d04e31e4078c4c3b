"""ASCII STL of the panels of a pattern or a deployed configuration (for printing, laser
cutting and finite-element meshing).

``to_stl(obj, thickness=0.0, path=None)``: ``obj`` is a Tessellation (undeployed corners,
``tess.corners()``) or a Configuration (``config.corners``); points in the units of the
sphere of radius 1/sqrt(K) (K = 0: the plane z = 0), panel order ``panel_ids``.

* ``thickness = 0``: every panel as two triangles (corners BL BR TR and BL TR TL), 2 facets
  per panel, each facet's normal the right-hand normal of its vertex order, oriented outward
  (away from the centre of the sphere for K > 0, +z for K = 0);
* ``thickness > 0``: every panel a closed slab, its corners offset by +-thickness/2 along the
  panel's outward unit normal (:func:`numeric.exports.export.panel_normals`): top and bottom
  two triangles each and two per side wall, 12 facets per panel, every facet normal pointing
  out of the slab, every edge shared by exactly two facets (watertight).

A panel of the paper is a spherical quadrilateral (SM Sec. II); its two flat triangles are the
chordal approximation.  ``thickness`` is limited to ``[0, 1/sqrt(K))`` for K > 0 so the inner
face stays on the outer side of the sphere's centre.
"""
from __future__ import annotations

import math
import os

import numpy as np

from numeric.exports.export import corners_arg, curvature_arg, panel_normals
from numeric.input.numbers import real_input_float, show_number

__all__ = ["to_stl", "stl_triangles", "thickness_arg", "add_stl_options", "write_from_args"]

#: triangles of a quad BL BR TR TL (indices 0..3)
_QUAD = ((0, 1, 2), (0, 2, 3))


def _obj_arg(obj):
    """(corners, K, name) of a Tessellation or Configuration."""
    if hasattr(obj, "tess") and hasattr(obj, "corners") and not callable(obj.corners):
        return obj.corners, obj.tess.K, "sqk_configuration"
    if callable(getattr(obj, "corners", None)) and hasattr(obj, "K"):
        return obj.corners(), obj.K, "sqk_pattern"
    raise ValueError(f"obj must be a Tessellation or a Configuration, got {type(obj).__name__}")


def thickness_arg(thickness, K=0):
    """``thickness`` as a float in ``[0, 1/sqrt(K))`` (K > 0) or ``[0, inf)`` (K = 0)."""
    K = curvature_arg(K)
    allowed = "[0, 1/sqrt(K))" if K > 0 else "[0, inf)"
    t = real_input_float(thickness, "thickness", allowed)
    if np.ndim(t) != 0:
        raise ValueError(f"thickness must be one real number in {allowed}")
    t = float(t)
    if t < 0 or (K > 0 and not t < 1 / math.sqrt(K)):
        raise ValueError(f"thickness must be in {allowed}"
                         + (f" = [0, {1 / math.sqrt(K):.6g})" if K > 0 else "")
                         + f", got {show_number(thickness)}")
    return t


def _oriented(tri, outward):
    """Triangles ``(T, 3, 3)`` reordered so that their right-hand normals have a positive
    component along ``outward`` (T, 3); returns (triangles, unit normals)."""
    nrm = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    flip = np.einsum("ij,ij->i", nrm, outward) < 0
    tri = tri.copy()
    tri[flip] = tri[flip][:, ::-1]
    nrm[flip] *= -1
    length = np.linalg.norm(nrm, axis=1, keepdims=True)
    return tri, nrm / np.where(length > 0, length, 1.0)


def stl_triangles(corners, K, thickness=0.0):
    """Triangles and unit outward normals of the panels ``corners`` (P, 4, 3) on curvature
    ``K``: ``(T, 3, 3)`` and ``(T, 3)`` arrays, T = 2P (thickness 0) or 12P (slabs), panel by
    panel (module docstring)."""
    c = corners_arg(corners)
    K = curvature_arg(K)
    if K < 0:
        raise ValueError("K must be >= 0 for STL: the corners of a K < 0 pattern are Minkowski "
                         "coordinates on the hyperboloid, which no rigid sheet in Euclidean "
                         "space reproduces (use to_json, to_obj or to_fold)")
    t = thickness_arg(thickness, K)
    nrm = panel_normals(c, K)
    if t == 0:
        tri = np.stack([c[:, list(q)] for q in _QUAD], axis=1)           # (P, 2, 3, 3)
        out = np.repeat(nrm[:, None, :], 2, axis=1)
        tri, fn = _oriented(tri.reshape(-1, 3, 3), out.reshape(-1, 3))
        return tri, fn
    top = c + 0.5 * t * nrm[:, None, :]
    bot = c - 0.5 * t * nrm[:, None, :]
    centre = c.mean(axis=1)
    faces, dirs = [], []
    for q in _QUAD:
        faces += [top[:, list(q)], bot[:, list(q)]]
        dirs += [nrm, -nrm]
    for k in range(4):
        m = (k + 1) % 4
        wall = np.stack([top[:, k], top[:, m], bot[:, m], bot[:, k]], axis=1)
        away = 0.5 * (c[:, k] + c[:, m]) - centre   # from the panel centre out through the wall
        for q in _QUAD:
            faces.append(wall[:, list(q)])
            dirs.append(away)
    tri = np.stack(faces, axis=1)                                         # (P, 12, 3, 3)
    out = np.stack(dirs, axis=1)
    return _oriented(tri.reshape(-1, 3, 3), out.reshape(-1, 3))


def to_stl(obj, thickness=0.0, path=None):
    """ASCII STL text of a Tessellation or Configuration ``obj`` (module docstring); written
    to ``path`` as well when given.  Returns the text."""
    corners, K, name = _obj_arg(obj)
    tri, fn = stl_triangles(corners, K, thickness)
    lines = [f"solid {name}"]
    for n, (a, b, c) in zip(fn, tri):
        lines.append(f"  facet normal {n[0]:.9e} {n[1]:.9e} {n[2]:.9e}")
        lines.append("    outer loop")
        for x, y, z in (a, b, c):
            lines.append(f"      vertex {x:.17g} {y:.17g} {z:.17g}")
        lines.append("    endloop")
        lines.append("  endfacet")
    lines.append(f"endsolid {name}")
    text = "\n".join(lines) + "\n"
    if path is not None:
        if not isinstance(path, (str, os.PathLike)) or not str(path):
            raise ValueError(f"path must be a file name, got {path!r}")
        try:
            with open(path, "w") as fh:
                fh.write(text)
        except (OSError, TypeError) as err:
            raise ValueError(f"path {path!r}: cannot write the STL file "
                             f"({getattr(err, 'strerror', None) or err})") from None
    return text


def _thickness_type(text):
    import argparse

    try:
        return thickness_arg(text)
    except ValueError as err:
        raise argparse.ArgumentTypeError(str(err)) from None


def add_stl_options(parser, path_type=None):
    """Add ``--stl PATH`` and ``--thickness T`` to an argparse parser; returns ``parser``.
    ``path_type``: the argparse ``type`` of ``--stl`` (e.g. a writable-path check)."""
    if not callable(getattr(parser, "add_argument", None)):
        raise ValueError(f"parser must be an argparse parser, got {type(parser).__name__}")
    if path_type is not None and not callable(path_type):
        raise ValueError("path_type must be callable (an argparse type)")
    parser.add_argument("--stl", metavar="PATH", default=None, type=path_type,
                        help="write the panels as ASCII STL (2 triangles per panel; "
                             "with --thickness, closed slabs of 12)")
    parser.add_argument("--thickness", metavar="T", type=_thickness_type, default=0.0,
                        help="panel thickness for --stl, in the units of the corners "
                             "(default 0: a surface; K > 0: less than 1/sqrt(K))")
    return parser


def write_from_args(obj, args):
    """Write ``to_stl(obj, args.thickness, args.stl)`` when ``args.stl`` is set; returns the
    path or None."""
    path = getattr(args, "stl", None)
    if path is None or path == "":
        return None
    to_stl(obj, thickness=getattr(args, "thickness", 0.0), path=path)
    return path
