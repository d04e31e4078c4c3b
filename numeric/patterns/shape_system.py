"""The constraint system of the inverse shape design (SM Sec. VII, eq:sp-opt-shape), with its
exact sparse Jacobian.

Everything is written on the unit sphere (a pattern with curvature K is scaled by sqrt(K);
angles are unchanged).  The unknowns ``z`` are

* the undeployed pattern: the gnomonic coordinates ``(g1, g2)`` of every interior vertex
  ``x[p,q]``, ``x'[p,q]`` (the point is ``(1, g1, g2)/sqrt(1 + g1^2 + g2^2)``) and the interior
  boundary parameters ``t^I_k`` of eq:supp-sp-BV (``I`` = B, U, L, R; ``t_0 = 0`` and
  ``t_N = 1`` are fixed: the square's corners eq:supp-sp-BVC do not move);
* the deployed shell at ``omega*``: one 3D point ``y`` per vertex of the *connected*
  tessellation (the two panel corners at a hinge are one point, so every hinge is closed by
  construction: this is the compatibility eq:supp-sp-comp; at the end of a free cut the two
  corners are two points).

The target circle is ``x = lam`` (the SM's ``g(r, lam) = x - lam``); the shell's frame is part
of the unknowns, so the SM's rotation ``R`` of the shell is absorbed.  Equations (``c(z) = 0``):

==================  ==========================================================================
great circle        ``det[F2, X, F1] = 0`` for both division vertices of every slit
                    (eq:supp-sp-EqSys-2; with it the cut ratios are free, eq:supp-sp-EqSys-1
                    only defines them)
on the sphere       ``y . y = 1`` for every deployed point
rigid panels        ``y_i . y_j = x_i . x_j`` for the four edges and one diagonal of every panel
                    (with the sphere, a panel on the sphere is then congruent to its
                    undeployed self; the orientation is kept by continuity)
the state omega*    ``cos(angle at y[2,2] between y[1,2] and y'[3,2]) = cos(omega*)`` written
                    without division: ``A.C - (A.B)(B.C) - cos(omega*) sqrt((1 - (A.B)^2)(1 -
                    (B.C)^2)) = 0`` (the triple of ``tess.omega_triple()``)
on the circle       ``y_x - lam = 0`` for every deployed point whose undeployed vertex is on
                    the pattern's boundary (the rim: a hinge, a corner of the square, or both
                    corners at the end of a free cut)
==================  ==========================================================================

The deployed shell is determined by the pattern up to a rotation about the x axis (which
keeps the circle); that one-parameter gauge is left to the solver (it penalises the step).
"""
from __future__ import annotations

import math

import numpy as np
import scipy.sparse as sps

from numeric.exports.topology import merged_labels
from numeric.patterns.solver import corners_gnomonic

__all__ = ["ShapeSystem"]

_PAIRS = ((0, 1), (1, 2), (2, 3), (3, 0), (0, 2))
_SIDES = {"B": ("LB", "RB"), "U": ("LU", "RU"), "L": ("LB", "LU"), "R": ("RB", "RU")}


def _unit(g):
    """Unit vectors of gnomonic coordinates ``g`` (n, 2) and their derivatives (n, 3, 2)."""
    n = np.sqrt(1 + g[:, 0] ** 2 + g[:, 1] ** 2)
    w = np.stack([np.ones(len(g)), g[:, 0], g[:, 1]], axis=1)
    x = w / n[:, None]
    d = np.zeros((len(g), 3, 2))
    for k in (0, 1):
        d[:, k + 1, k] += 1 / n
        d[:, :, k] -= w * (g[:, k] / n ** 3)[:, None]
    return x, d


class ShapeSystem:
    """Unknowns, equations and exact sparse Jacobian of eq:sp-opt-shape for one pattern
    (module docstring).  ``tess``: the initial :class:`Tessellation` (K > 0; its topology,
    square and boundary are used; its vertices only as a start)."""

    def __init__(self, tess, cos_omega_star, open_hinges=()):
        L = tess.layout
        self.tess, self.layout = tess, L
        self.M, self.N = tess.M, tess.N
        self.rk = math.sqrt(float(tess.K))
        self.s = float(tess.side) * self.rk                       # angular side
        self.cos_star = float(cos_omega_star)
        cor = corners_gnomonic(math, 1.0, 1.0, self.s)
        self.corner = {k: _unit(np.array([v]))[0][0] for k, v in cor.items()}
        # boundary vertices: side, index, fixed (corner) or the position of its t in z
        self.nf = len(L.free)
        self.t_slots = []                                         # (side, index)
        bmap = {}
        for v, p, q in L.boundary:
            key, i = ("B", p) if q == 0 else ("U", p) if q == tess.N else \
                ("L", q) if p == 0 else ("R", q)
            n_side = tess.M if key in "BU" else tess.N
            if 0 < i < n_side:
                bmap[v] = (key, i, len(self.t_slots))
                self.t_slots.append((key, i))
            else:
                bmap[v] = (key, i, -1)
        self.bmap = bmap
        self.nt = len(self.t_slots)
        # deployed points: corner slots merged at the hinges
        P = len(L.panel_ids)
        opened = {frozenset(h) for h in open_hinges}
        self.open_pairs, closed = [], []
        for (pa, ca), (pb, cb) in tess.hinges():
            pair = (4 * pa + ca, 4 * pb + cb)
            (self.open_pairs if frozenset(((pa, ca), (pb, cb))) in opened else closed).append(pair)
        self.slot_point, npts = merged_labels(4 * P, closed)
        self.npts = npts
        self.point_vertex = np.zeros(self.npts, dtype=int)
        pv = L.panel_vertices.reshape(-1)
        self.point_vertex[self.slot_point] = pv
        bset = {v for v, _, _ in L.boundary}
        self.rim = np.array([i for i in range(self.npts) if self.point_vertex[i] in bset])
        (pa, ca), (_, cx), (pb, cb) = tess.omega_triple()
        self.omega_points = (self.slot_point[4 * pa + ca], self.slot_point[4 * pa + cx],
                             self.slot_point[4 * pb + cb])
        self.open_pairs = np.array([(self.slot_point[a], self.slot_point[b])
                                    for a, b in self.open_pairs], dtype=int).reshape(-1, 2)
        self.n_pattern = 2 * self.nf + self.nt
        self.n = self.n_pattern + 3 * self.npts
        self.panel_points = self.slot_point.reshape(P, 4)

    # ------------------------------------------------------------------ variables
    def pattern_vector(self, G, t_boundary):
        """Pattern part of ``z`` from gnomonic coordinates ``G`` (physical, of ``tess``'s
        chart) and boundary fractions."""
        g = np.asarray(G, dtype=float)[self.layout.free] * self.rk
        t = np.array([float(t_boundary[k][i]) for k, i in self.t_slots])
        return np.concatenate([g.reshape(-1), t])

    def split(self, z):
        g = z[:2 * self.nf].reshape(-1, 2)
        t = z[2 * self.nf:self.n_pattern]
        y = z[self.n_pattern:].reshape(-1, 3)
        return g, t, y

    def t_boundary(self, z):
        """Boundary fractions (dict B, U, L, R of float lists) of ``z``."""
        _, t, _ = self.split(z)
        out = {k: [0.0] + [None] * ((self.M if k in "BU" else self.N) - 1) + [1.0]
               for k in "BULR"}
        for (k, i), val in zip(self.t_slots, t):
            out[k][i] = float(val)
        return out

    def undeployed(self, z):
        """Unit vectors of every undeployed vertex ``(nv, 3)`` and their derivatives:
        ``dg`` (nf, 3, 2) of the interior ones, ``dt`` (nv, 3) of the boundary ones."""
        L = self.layout
        g, t, _ = self.split(z)
        X = np.zeros((L.nv, 3))
        xf, dg = _unit(g)
        X[L.free] = xf
        dt = np.zeros((L.nv, 3))
        s = self.s
        for v, (key, i, slot) in self.bmap.items():
            A, B = (self.corner[c] for c in _SIDES[key])
            if slot < 0:
                X[v] = A if i == 0 else B
                continue
            tt = t[slot]
            X[v] = (math.sin((1 - tt) * s) * A + math.sin(tt * s) * B) / math.sin(s)
            dt[v] = s * (-math.cos((1 - tt) * s) * A + math.cos(tt * s) * B) / math.sin(s)
        return X, dg, dt

    def void_points(self):
        """Deployed point of each void vertex ``F2, X1, F1, X2``, shape (n_voids, 4): the
        corner of the panel that holds the void edge to the next vertex."""
        cache = self.__dict__.get("_void_points")
        if cache is None:
            L = self.layout
            pv = L.panel_vertices.tolist()
            out = np.zeros((len(L.nodes), 4), dtype=int)
            for k, (A, B, C, D) in enumerate(L.void_panels):
                for r, P in enumerate((A, B, C, D)):
                    v = L.void_vertices[k][r]
                    out[k, r] = self.slot_point[4 * P + pv[P].index(v)]
            self._void_points = cache = out
        return cache

    def void_jacobian(self, z, normalized=False):
        """``(v, J)``: at the four vertices of every deployed void (concatenated by role: all
        F2, all X1, all F1, all X2) ``v = det[y_prev, y_v, y_next]`` (unit sphere: ``sin``
        of the void angle there times ``|y_prev x y_v| |y_next x y_v|``, twice the area of
        the corner's triangle to leading order) and its sparse Jacobian; ``normalized=True``:
        ``v`` divided by those two lengths, the sine of the void angle itself.
        A void is convex with its angles in (0, pi) iff its four values are positive; one of
        them reaching 0 (an angle reaching pi) is the end of the feasible domain of the slit."""
        Y = self.split(z)[2]
        V = self.void_points()
        n = len(V)
        vals, rows, cols, data = [], [], [], []
        for r in range(4):
            a, b, c = V[:, (r - 1) % 4], V[:, r], V[:, (r + 1) % 4]
            A, B, C = Y[a], Y[b], Y[c]
            det = np.einsum("ij,ij->i", A, np.cross(B, C))
            AB, CB = np.cross(A, B), np.cross(C, B)
            l1, l2 = np.linalg.norm(AB, axis=1), np.linalg.norm(CB, axis=1)
            if not normalized:
                vals.append(det)
                grads = ((a, np.cross(B, C)), (b, np.cross(C, A)), (c, np.cross(A, B)))
                self._void_rows(rows, cols, data, r, n, grads)
                continue
            v = det / (l1 * l2)
            vals.append(v)
            # d l1 = (AB / l1) . (dA x B + A x dB): d/dA = B x AB / l1, d/dB = AB x A / l1
            dl1_a = np.cross(B, AB) / l1[:, None]
            dl1_b = np.cross(AB, A) / l1[:, None]
            dl2_c = np.cross(B, CB) / l2[:, None]
            dl2_b = np.cross(CB, C) / l2[:, None]
            ll = (l1 * l2)[:, None]
            grads = ((a, np.cross(B, C) / ll - v[:, None] * dl1_a / l1[:, None]),
                     (b, np.cross(C, A) / ll - v[:, None] * (dl1_b / l1[:, None]
                                                              + dl2_b / l2[:, None])),
                     (c, np.cross(A, B) / ll - v[:, None] * dl2_c / l2[:, None]))
            self._void_rows(rows, cols, data, r, n, grads)
        J = sps.csr_matrix((np.concatenate(data), (np.concatenate(rows), np.concatenate(cols))),
                           shape=(4 * n, self.n))
        return np.concatenate(vals), J

    def _void_rows(self, rows, cols, data, r, n, grads):
        rr = r * n + np.arange(n)
        for pts, g in grads:
            for k in range(3):
                rows.append(rr)
                cols.append(self.n_pattern + 3 * pts + k)
                data.append(g[:, k])

    def ratio_jacobian(self, z):
        """``(k, J)``: the cut ratios ``k = (kb, kd)`` of every slit (concatenated, node
        order) measured on ``z`` and their exact sparse Jacobian (CSR)."""
        L = self.layout
        X, dg, dt = self.undeployed(z)
        out_rows, out_cols, out_vals = [], [], []

        def theta(a, b):
            cr = np.cross(a, b)
            s = np.linalg.norm(cr, axis=1)
            c = np.einsum("ij,ij->i", a, b)
            th = np.arctan2(s, c)
            # d theta / d a = c (b x (a x b)) / s - s b (unit vectors, s^2 + c^2 = 1)
            ga = c[:, None] * np.cross(b, cr) / s[:, None] - s[:, None] * b
            gb = c[:, None] * np.cross(a, -cr) / s[:, None] - s[:, None] * a
            return th, ga, gb

        full, gf2, gf1 = theta(X[L.f2], X[L.f1])
        ks = []
        n = len(L.nodes)
        for m, (Xv, E) in enumerate(((L.x1, L.f1), (L.x2, L.f2))):
            part, gx, ge = theta(X[Xv], X[E])
            k = part / full
            ks.append(k)
            r = m * n + np.arange(n)
            # k = part / full: d k = d part / full - k d full / full
            for v, g in ((Xv, gx / full[:, None]), (E, ge / full[:, None]),
                         (L.f2, -(k / full)[:, None] * gf2), (L.f1, -(k / full)[:, None] * gf1)):
                rr, cc, vv = self._chain(r, v, g, dg, dt)
                out_rows += rr
                out_cols += cc
                out_vals += vv
        J = sps.csr_matrix((np.concatenate(out_vals), (np.concatenate(out_rows),
                                                         np.concatenate(out_cols))),
                           shape=(2 * n, self.n))
        return np.concatenate(ks), J

    def _chain(self, r, v, grad3, dg, dt):
        """Sparse entries of ``d(row r)/dz`` for ``d/dX_v = grad3`` (rows of (n, 3))."""
        kind, idx = self._vertex_cols_arr(v)
        rows, cols, vals = [], [], []
        sel = kind == "g"
        if np.any(sel):
            d = np.einsum("ni,nik->nk", grad3[sel], dg[idx[sel]])
            for k in (0, 1):
                rows.append(r[sel])
                cols.append(2 * idx[sel] + k)
                vals.append(d[:, k])
        sel = kind == "t"
        if np.any(sel):
            rows.append(r[sel])
            cols.append(2 * self.nf + idx[sel])
            vals.append(np.einsum("ni,ni->n", grad3[sel], dt[np.asarray(v)[sel]]))
        return rows, cols, vals

    def ratios(self, z):
        """Cut ratios ``(kb, kd)`` per slit (node order of the layout) measured on the
        undeployed vertices of ``z`` (angles on the unit sphere, eq:supp-sp-EqSys-1)."""
        L = self.layout
        X = self.undeployed(z)[0]

        def ang(a, b):
            return np.arctan2(np.linalg.norm(np.cross(a, b), axis=1), np.einsum("ij,ij->i", a, b))

        full = ang(X[L.f2], X[L.f1])
        return ang(X[L.x1], X[L.f1]) / full, ang(X[L.x2], X[L.f2]) / full

    def convexity(self, z):
        """Smallest ``det[x_i, x_i+1, x_i+2]`` over the corners of every undeployed panel
        (positive: every panel convex and counter-clockwise seen from outside)."""
        X = self.undeployed(z)[0][self.layout.panel_vertices]
        out = np.inf
        for i in range(4):
            a, b, c = X[:, i], X[:, (i + 1) % 4], X[:, (i + 2) % 4]
            out = min(out, float(np.min(np.einsum("ij,ij->i", np.cross(a, b), c))))
        return out

    def _vertex_cols(self, v):
        """Columns of z and the derivative selector for undeployed vertex ``v``."""
        u = self.layout.unk[v]
        if u >= 0:
            return ("g", u)
        key, i, slot = self.bmap[v]
        return ("t", slot) if slot >= 0 else (None, None)

    # ------------------------------------------------------------------ equations
    def residual(self, z, lam, blend=None):
        """``c(z)`` (module docstring), in the order great circle, sphere, rigid panels,
        omega*, circle; ``lam`` None leaves out the circle rows.  ``blend = (tau, D0)``:
        the panel products are ``(1 - tau) D0 + tau x_i . x_j`` (the homotopy that makes
        slightly deformed start panels rigid; ``D0`` of :meth:`panel_products`)."""
        return self._evaluate(z, lam, False, blend)[0]

    def jacobian(self, z, lam, blend=None):
        """``(c(z), J)``: the residual and its exact sparse Jacobian (CSR)."""
        return self._evaluate(z, lam, True, blend)

    def panel_products(self, z):
        """The five products ``y_i . y_j`` of every panel of the deployed part, (P, 5)."""
        Y = self.split(z)[2]
        pp = self.panel_points
        return np.stack([np.einsum("ij,ij->i", Y[pp[:, i]], Y[pp[:, j]]) for i, j in _PAIRS],
                        axis=1)

    def _evaluate(self, z, lam, jac, blend=None):
        L = self.layout
        X, dg, dt = self.undeployed(z)
        _, _, Y = self.split(z)
        rows, cols, vals = [], [], []
        res = []
        r0 = 0
        npat = self.n_pattern

        def add_x(r, v, grad3):
            """Row entries for d(...)/dX_v = grad3 (n_rows, 3) chained to z."""
            rr, cc, vv = self._chain(r, v, grad3, dg, dt)
            rows.extend(rr)
            cols.extend(cc)
            vals.extend(vv)

        def add_y(r, pt, grad3):
            for k in range(3):
                rows.append(r)
                cols.append(npat + 3 * pt + k)
                vals.append(grad3[:, k])

        # great circle: det[F2, X, F1]
        for Xv in (L.x1, L.x2):
            F2, XX, F1 = X[L.f2], X[Xv], X[L.f1]
            res.append(np.einsum("ij,ij->i", np.cross(F2, XX), F1))
            if jac:
                r = r0 + np.arange(len(Xv))
                add_x(r, L.f2, np.cross(XX, F1))
                add_x(r, Xv, np.cross(F1, F2))
                add_x(r, L.f1, np.cross(F2, XX))
            r0 += len(Xv)
        # sphere
        res.append(np.einsum("ij,ij->i", Y, Y) - 1)
        if jac:
            r = r0 + np.arange(self.npts)
            add_y(r, np.arange(self.npts), 2 * Y)
        r0 += self.npts
        # rigid panels
        pv = L.panel_vertices
        pp = self.panel_points
        tau, D0 = (1.0, None) if blend is None else blend
        for m, (i, j) in enumerate(_PAIRS):
            yi, yj = Y[pp[:, i]], Y[pp[:, j]]
            xi, xj = X[pv[:, i]], X[pv[:, j]]
            target = np.einsum("ij,ij->i", xi, xj)
            if D0 is not None:
                target = (1 - tau) * D0[:, m] + tau * target
            res.append(np.einsum("ij,ij->i", yi, yj) - target)
            if jac:
                r = r0 + np.arange(len(pv))
                add_y(r, pp[:, i], yj)
                add_y(r, pp[:, j], yi)
                add_x(r, pv[:, i], -tau * xj)
                add_x(r, pv[:, j], -tau * xi)
            r0 += len(pv)
        # omega*
        a, b, c = self.omega_points
        A, B, C = Y[a], Y[b], Y[c]
        ab, bc, ac = A @ B, B @ C, A @ C
        q = (1 - ab * ab) * (1 - bc * bc)
        sq = math.sqrt(max(q, 0.0))
        res.append(np.array([ac - ab * bc - self.cos_star * sq]))
        if jac:
            dq_dab = -2 * ab * (1 - bc * bc)
            dq_dbc = -2 * bc * (1 - ab * ab)
            k = self.cos_star / (2 * sq) if sq > 0 else 0.0
            d_ab = -bc - k * dq_dab
            d_bc = -ab - k * dq_dbc
            gA = C + d_ab * B
            gB = d_ab * A + d_bc * C
            gC = A + d_bc * B
            r = np.array([r0])
            for pt, gr in ((a, gA), (b, gB), (c, gC)):
                add_y(r, np.array([pt]), gr[None, :])
        r0 += 1
        # circle
        if lam is not None:
            res.append(Y[self.rim, 0] - lam)
        if jac and lam is not None:
            r = r0 + np.arange(len(self.rim))
            add_y(r, self.rim, np.tile([1.0, 0.0, 0.0], (len(self.rim), 1)))
        r0 += len(self.rim) if lam is not None else 0
        c = np.concatenate(res)
        if not jac:
            return c, None
        J = sps.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                           shape=(r0, self.n))
        return c, J

    def _vertex_cols_arr(self, v):
        v = np.asarray(v)
        cache = self.__dict__.get("_vc")
        if cache is None:
            L = self.layout
            kind = np.array([None] * L.nv, dtype=object)
            idx = -np.ones(L.nv, dtype=int)
            for w in range(L.nv):
                kk, ii = self._vertex_cols(w)
                kind[w] = kk if kk is not None else ""
                idx[w] = ii if ii is not None else -1
            cache = (kind, idx)
            self._vc = cache
        return cache[0][v], cache[1][v]

    def objective_rows(self, lam0):
        """``(A, b)`` of the least-squares objective ``1/2 |A z - b|^2``: the rim x
        coordinates minus ``lam0`` (``lam0`` None: none) and the three components of the gap
        at every open hinge (:mod:`numeric.patterns.shape_solve`)."""
        rows, cols, vals, b = [], [], [], []
        r = 0
        if lam0 is not None:
            for pt in self.rim:
                rows.append(r)
                cols.append(self.n_pattern + 3 * pt)
                vals.append(1.0)
                b.append(lam0)
                r += 1
        for pa, pb in self.open_pairs:
            for k in range(3):
                rows += [r, r]
                cols += [self.n_pattern + 3 * pa + k, self.n_pattern + 3 * pb + k]
                vals += [1.0, -1.0]
                b.append(0.0)
                r += 1
        A = sps.csr_matrix((vals, (rows, cols)), shape=(r, self.n))
        return A, np.array(b)

    def blocks(self):
        """Row ranges ``{name: slice}`` of :meth:`residual`."""
        L = self.layout
        n = len(L.nodes)
        P = len(L.panel_ids)
        sizes = (("great circle", 2 * n), ("sphere", self.npts), ("rigid panels", len(_PAIRS) * P),
                 ("omega*", 1), ("circle", len(self.rim)))
        out, r = {}, 0
        for name, k in sizes:
            out[name] = slice(r, r + k)
            r += k
        return out
