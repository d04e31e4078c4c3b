"""The spring network of the multispring model (SM Sec. VI.B, eq:supp-sp-energy).

Every panel is six springs between its four corners: the four edges and the two diagonals,
corner pairs :data:`SPRING_PAIRS`.  A spring's rest length ``l0`` is its length in the
undeployed pattern and its stiffness is ``k = 1/l0``, so

    E(Y) = sum_n (k_n / 2) (l_n(Y) - l0_n)^2 .

Corners that are one hinge vertex of the connected tessellation are one variable ``y``
shared by the panels meeting there.

Geometry, written once for every curvature sign.  With ``eps = +1`` for ``K >= 0`` and
``eps = -1`` for ``K < 0`` the ambient space carries the form

    <a, b> = eps a_0 b_0 + a_1 b_1 + a_2 b_2      (``metric = (eps, 1, 1)``):

the Euclidean dot product for ``K >= 0`` and minus the Minkowski form
``G = diag(1, -1, -1)`` for ``K < 0``.  The vertices lie on the surface ``K <y, y> = 1``:
the sphere ``|y| = 1/sqrt(K)`` centred at the origin (``K > 0``), the upper sheet
``x^2 - y^2 - z^2 = 1/|K|``, ``x > 0``, of the hyperboloid (``K < 0``, the Minkowski
coordinates of ``tess.corners()``), or the plane of the pattern (``K = 0``).  The unit normal
is ``n = sqrt(|K|) y`` with ``<n, n> = eps`` (the fixed plane normal for ``K = 0``).

Spring length is the chord ``l = sqrt(<y_i - y_j, y_i - y_j>)`` in the rest and in the
deployed state alike: the straight 3D distance ``2 sin(d/2)/sqrt(K)`` on the sphere, the
Minkowski chord ``sqrt(-G(y_i - y_j, y_i - y_j)) = 2 sinh(d/2)/sqrt(-K)`` on the hyperboloid
(``d`` the geodesic distance; a chord between two points of the sheet is spacelike), the
distance ``d`` in the plane; so ``l = d (1 - K d^2/24 + ...)`` is one analytic function of
``K`` and the energy is continuous through ``K = 0`` from both sides.
:class:`SpringNetwork` holds the topology and the rest geometry and evaluates E, its
coordinate gradient ``dE/dY`` and its analytic sparse Hessian in float64.
"""
from __future__ import annotations

import math

import numpy as np
import scipy.sparse as sp

from numeric.exports.topology import merged_labels
from numeric.input.numbers import real_input_float

__all__ = ["SPRING_PAIRS", "SpringNetwork", "chord_lengths"]

#: corner pairs of the six springs of a panel: four edges (corner order 0-1-2-3 around the
#: panel), then the two diagonals.
SPRING_PAIRS = ((0, 1), (1, 2), (2, 3), (3, 0), (0, 2), (1, 3))


def chord_lengths(d, metric):
    """Chord lengths ``sqrt(<d, d>)`` of difference vectors d (..., 3) in the ambient form
    with diagonal ``metric = (eps, 1, 1)`` (module docstring; NaN where ``<d, d> < 0``)."""
    with np.errstate(invalid="ignore"):
        return np.sqrt(np.einsum("...k,...k->...", d * metric, d))


def _corner_array(rest_corners):
    try:
        corners = np.array(rest_corners, dtype=float)
    except (TypeError, ValueError, OverflowError):
        raise ValueError("rest_corners must be a (P, 4, 3) array of real numbers") from None
    if corners.ndim != 3 or corners.shape[1:] != (4, 3) or corners.shape[0] < 1:
        raise ValueError(f"rest_corners must have shape (P, 4, 3) with P >= 1, "
                         f"got {corners.shape}")
    if not np.all(np.isfinite(corners)):
        raise ValueError("rest_corners contain non-finite values")
    return corners


def _hinge_ids(hinges, P):
    """Corner ids ``4 p + c`` of every hinge group, validated."""
    def cid(pc):
        try:
            p, c = (int(pc[0]), int(pc[1]))
            if len(pc) != 2:
                raise ValueError
        except (TypeError, ValueError, IndexError, OverflowError):
            raise ValueError(f"hinges must list groups of (panel_index, corner_index) pairs, "
                             f"got {pc!r}") from None
        if not (0 <= p < P and 0 <= c < 4):
            raise ValueError(f"corner {pc} out of range (P = {P} panels, 4 corners)")
        return 4 * p + c

    try:
        groups = [list(group) for group in hinges]
    except TypeError:
        raise ValueError(f"hinges must be an iterable of groups of (panel_index, corner_index) "
                         f"pairs, got {hinges!r}") from None
    return [[cid(pc) for pc in group] for group in groups]


def _components(corner_vertex, V):
    """Number of connected pieces of the panels joined at shared vertices."""
    pairs = [(int(row[0]), int(v)) for row in corner_vertex for v in row[1:]]
    return merged_labels(V, pairs)[1]


class SpringNetwork:
    """Panels, hinge vertices and springs of a tessellation given by plain arrays.

    Parameters
    ----------
    rest_corners : array (P, 4, 3)
        Undeployed corners of every panel, in order around the panel: on the surface
        ``K <y, y> = 1`` of the module docstring (the sphere of radius ``1/sqrt(K)`` centred
        at the origin for ``K > 0``, the upper sheet of the hyperboloid
        ``x^2 - y^2 - z^2 = 1/|K|`` for ``K < 0``), in one plane for ``K = 0``.
    hinges : iterable of tuples of ``(panel_index, corner_index)``
        Corners that are one vertex of the connected tessellation (they must coincide in
        the undeployed pattern).
    K : finite real number
        Gaussian curvature.

    Attributes: ``P`` panels, ``V`` vertices, ``corner_vertex`` (P, 4) vertex of each corner,
    ``Y0`` (V, 3) undeployed vertices (projected exactly onto the manifold), ``sK`` =
    ``sqrt(|K|)``, ``eps`` (+1 for K >= 0, -1 for K < 0) and ``metric = (eps, 1, 1)`` (the
    ambient form, module docstring), ``n0`` the plane normal (K = 0; zeros otherwise),
    ``plane_point`` (K = 0), springs ``I, J`` (vertex indices), rest lengths ``l0``,
    stiffnesses ``k = 1/l0``, ``energy_scale = sum k l0^2 / 2`` and ``length_scale`` (largest
    distance of a corner from the centroid).
    """

    def __init__(self, rest_corners, hinges, K):
        corners = _corner_array(rest_corners)
        Kx = real_input_float(K, "K", "(-inf, inf)")
        if np.ndim(Kx) != 0:
            raise ValueError(f"K must be one finite real number, got an array of shape "
                             f"{np.shape(Kx)}")
        K = float(Kx)
        if not math.isfinite(K):
            raise ValueError(f"K must be a finite real number in (-inf, inf), got {K}")
        self.K = K
        self.sK = math.sqrt(abs(K))
        self.eps = 1.0 if K >= 0 else -1.0
        self.metric = np.array([self.eps, 1.0, 1.0])
        self.P = P = corners.shape[0]
        self.rest_corners = corners

        # hinge groups merged: corner (p, c) -> vertex
        pairs = [(ids[0], i) for ids in _hinge_ids(hinges, P) for i in ids[1:]]
        vid, V = merged_labels(4 * P, pairs)
        self.corner_vertex = vid.reshape(P, 4)
        self.V = V
        for p in range(P):
            if len(set(self.corner_vertex[p])) != 4:
                raise ValueError(f"panel {p} has two corners in the same hinge group")
        if _components(self.corner_vertex, V) != 1:
            raise ValueError("the hinges must connect all panels into one tessellation "
                             "(the panels fall apart into separate pieces)")

        flat = corners.reshape(-1, 3)
        Y0 = np.zeros((V, 3))
        np.add.at(Y0, vid, flat)
        count = np.bincount(vid, minlength=V)
        Y0 /= count[:, None]
        scale = float(np.max(np.linalg.norm(flat - flat.mean(0), axis=1))) or 1.0
        spread = float(np.max(np.linalg.norm(flat - Y0[vid], axis=1)))
        if spread > 1e-7 * scale:
            raise ValueError(f"hinged corners do not coincide in the undeployed pattern "
                             f"(largest gap {spread:.3g})")
        self.length_scale = scale

        # manifold
        if K != 0:
            if not self.on_manifold(Y0, 1e-7):
                raise ValueError(
                    "for K > 0 the corners must lie on the sphere |y| = 1/sqrt(K) centred at "
                    "the origin" if K > 0 else
                    "for K < 0 the corners must lie on the upper sheet of the hyperboloid "
                    "x^2 - y^2 - z^2 = 1/|K|, x > 0 (Minkowski coordinates)")
            Y0 = self.to_manifold(Y0)
            self.n0 = np.zeros(3)
        else:
            c0 = Y0.mean(0)
            if V < 3:
                raise ValueError("for K = 0 the pattern needs at least three vertices")
            _, s, vt = np.linalg.svd(Y0 - c0)
            n0 = vt[2]
            if s[2] > 1e-7 * scale * math.sqrt(V):
                raise ValueError("for K = 0 the corners must lie in one plane")
            # snap exactly onto the plane
            Y0 -= np.outer((Y0 - c0) @ n0, n0)
            self.n0 = n0
            self.plane_point = c0
        self.Y0 = Y0

        # springs
        I, J = [], []
        for p in range(P):
            for a, b in SPRING_PAIRS:
                I.append(self.corner_vertex[p, a])
                J.append(self.corner_vertex[p, b])
        self.I = np.array(I)
        self.J = np.array(J)
        self.l0 = self.chords(Y0[self.I] - Y0[self.J])
        if np.min(self.l0) <= 1e-12 * scale:
            raise ValueError("degenerate panel: two corners of a panel coincide")
        self.k = 1.0 / self.l0
        #: natural energy scale sum k l0^2 / 2; scaled energies are E / energy_scale
        self.energy_scale = float(0.5 * np.sum(self.k * self.l0 ** 2))

    # -- the ambient form <a, b> = eps a_0 b_0 + a_1 b_1 + a_2 b_2 ----------------------
    def inner(self, A, B):
        """``<a, b>`` row by row of A, B (..., 3): module docstring."""
        return np.einsum("...k,...k->...", A * self.metric, B)

    def chords(self, d):
        """Chord lengths ``sqrt(<d, d>)`` of difference vectors d (..., 3) (module
        docstring: Euclidean for K >= 0, Minkowski for K < 0).  For K < 0 every d must be
        spacelike (``<d, d> >= 0``), as a chord between two points of the sheet is."""
        l = chord_lengths(d, self.metric)
        if self.K < 0 and np.any(np.isnan(l)):
            raise ValueError("Y: for K < 0 the vertices must lie on the hyperboloid (a spring "
                             "vector y_i - y_j is timelike, so it has no Minkowski chord)")
        return l

    def on_manifold(self, Y, rtol):
        """Whether every row of Y (V, 3) is on the surface ``K <y, y> = 1`` (upper sheet for
        K < 0) to the relative tolerance ``rtol`` in ``sqrt(|<y, y>|)`` (K != 0)."""
        q = self.eps * self.inner(Y, Y)
        R = 1.0 / self.sK
        ok = np.all(q > 0) and np.max(np.abs(np.sqrt(np.maximum(q, 0)) - R)) <= rtol * R
        return bool(ok and (self.K > 0 or np.all(Y[:, 0] > 0)))

    def to_manifold(self, Z):
        """Project points Z (V, 3) onto the surface ``K <y, y> = 1`` (K != 0) along the ray
        from the origin, ``y = Z / (sqrt(|K|) sqrt(eps <Z, Z>))``.  For K < 0 a point off
        the future cone of the origin (no such ray: only after a step longer than the
        curvature radius) is lifted vertically instead, ``x = sqrt(1/|K| + y^2 + z^2)``."""
        q = self.eps * self.inner(Z, Z)
        good = q > 0
        if self.K < 0:
            good &= Z[:, 0] > 0
        out = Z * (1.0 / self.sK / np.sqrt(np.where(good, q, 1.0)))[:, None]
        if not np.all(good):
            bad = ~good
            out[bad, 1:] = Z[bad, 1:]
            out[bad, 0] = np.sqrt(1.0 / abs(self.K) + np.sum(Z[bad, 1:] ** 2, axis=1))
        return out

    def normal(self, Y):
        """Unit normals at the vertices (V, 3): ``Y / sqrt(eps <Y, Y>)`` (``<n, n> = eps``)
        for K != 0, the plane normal for K = 0."""
        if self.K != 0:
            return Y / np.sqrt(self.eps * self.inner(Y, Y))[:, None]
        return np.broadcast_to(self.n0, Y.shape)

    def springs(self, Y):
        """Spring vectors d = y_I - y_J (S, 3), chord lengths l = sqrt(<d, d>) and forces
        dE_n/dy_I = k (l - l0) (metric d) / l."""
        d = Y[self.I] - Y[self.J]
        l = self.chords(d)
        return d, l, (self.k * (l - self.l0) / l)[:, None] * (d * self.metric)

    def spring_hessians(self, d, l):
        """Per-spring 3x3 Hessian blocks k [e e^T + (1 - l0/l)(diag(metric) - e e^T)],
        e = (metric d)/l = dl/dd."""
        e = d * self.metric / l[:, None]
        ee = e[:, :, None] * e[:, None, :]
        return self.k[:, None, None] * (ee + (1 - self.l0 / l)[:, None, None]
                                        * (np.diag(self.metric)[None] - ee))

    def energy(self, Y):
        """E(Y) of eq:supp-sp-energy (chord lengths, module docstring), float64."""
        l = self.chords(Y[self.I] - Y[self.J])
        return float(0.5 * np.sum(self.k * (l - self.l0) ** 2))

    def energy_grad(self, Y):
        """Coordinate gradient dE/dY, shape (V, 3)."""
        return self.assemble(self.springs(Y)[2])

    def assemble(self, f):
        """Sum spring forces f (S, 3) onto the vertices: +f at I, -f at J."""
        g = np.zeros((self.V, 3))
        for c in range(3):
            g[:, c] = np.bincount(self.I, f[:, c], self.V) - np.bincount(self.J, f[:, c], self.V)
        return g

    def energy_hess(self, Y):
        """Coordinate Hessian d2E/dY2 as a sparse (3V, 3V) matrix."""
        d, l, _ = self.springs(Y)
        h = self.spring_hessians(d, l)
        rows, cols, vals = [], [], []
        ii = np.arange(3)
        for a, b, s in ((self.I, self.I, 1), (self.J, self.J, 1), (self.I, self.J, -1),
                        (self.J, self.I, -1)):
            r = (3 * a[:, None, None] + ii[None, :, None]) + 0 * ii[None, None, :]
            c = (3 * b[:, None, None] + ii[None, None, :]) + 0 * ii[None, :, None]
            rows.append(r.ravel())
            cols.append(c.ravel())
            vals.append((s * h).ravel())
        n = 3 * self.V
        return sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                             shape=(n, n))
