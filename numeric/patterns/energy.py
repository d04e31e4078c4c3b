"""Elastic energy along the deployment path (SM Sec. VI).

Two models, one entry point :func:`energy_path`:

``model="multispring"`` (eq:supp-sp-energy, eq:supp-pl-opt-energy)
    Every panel is six springs between its four corners: the four edges and the two
    diagonals, corner pairs :data:`SPRING_PAIRS`.  A spring's rest length ``l0`` is its length
    in the undeployed pattern and its stiffness is ``k = 1/l0``, so

        E(Y) = sum_n (k_n / 2) (l_n(Y) - l0_n)^2 .

    **Spring length is the chord** ``|y_i - y_j|`` (straight 3D distance), in the rest and in
    the deployed state alike; it is smooth everywhere and, for a fixed panel size, differs from
    the geodesic only at relative order ``K l^2``.  Corners that are the same hinge vertex in
    the connected tessellation are one variable ``y`` shared by the panels meeting there.
    Every vertex lies on the sphere ``|y| = 1/sqrt(K)`` centred at the origin (``K > 0``) or
    in the plane of the pattern (``K = 0``).

    For a given ``cos(omega)`` the energy is minimised subject to the kinematic constraint
    ``eta(y_{1,2}, y_{2,2}, y'_{3,2}) = cos(omega)`` (SM, definition of eta).  The rigid
    motion (three parameters, as the three fixed spherical coordinates in
    eq:supp-pl-opt-energy) is fixed by keeping the apex ``y_{2,2}`` of the angle at its
    undeployed position and ``y_{1,2}`` on the undeployed great circle (line for K = 0)
    through ``y_{2,2}`` and ``y_{1,2}``.  The energy does not depend on this choice.

    The constraint is imposed as ``theta(Y) = pi - omega`` where ``theta`` is the *signed*
    opening angle at ``y_{2,2}`` (``atan2``), which is the same set as ``eta = cos(omega)`` on
    the deployment branch but, unlike ``eta``, has a non-vanishing gradient at the compact
    states ``cos(omega) = -1, 1``.  The sign is the side towards which the apex moves when the
    slit opens: the side of the two panels hinged at the apex.

    The optimiser is a Riemannian Newton / SQP method on the product of spheres (planes):
    each iteration works in tangent coordinates of the current point (2 per vertex, minus the
    3 gauge coordinates), with the exact (analytic) gradient and the sparse analytic Hessian
    of the Lagrangian, solves the KKT system with a sparse LU factorisation and retracts
    onto the sphere by normalisation.  The path is followed from the undeployed state
    ``cos(omega) = -1`` (where ``Y`` is the undeployed pattern and ``E = 0``) by continuation
    in ``theta``: a first-order predictor from the KKT tangent, then Newton corrections
    (Levenberg-Marquardt damped when a full step does not decrease the l1 merit function);
    a step is halved when the corrector needs many iterations or fails.

    Branch selection.  The compact states are degenerate: at ``cos(omega) = -1`` the
    gauge-fixed Hessian has several zero modes besides the path (E grows like
    ``(pi - omega)^4`` along them), so several minimising branches leave the undeployed
    state.  The first step (opening ``first_step = 0.1`` rad) is therefore started from the
    rigid-panel kinematic deployment ``tess.deploy(cos_omega)`` (numeric.patterns.kinematics: hinge
    gaps averaged, moved into the gauge), which selects the branch of the mechanism.  If the
    followed branch loses stability (the lowest constrained Hessian eigenvalue reaches zero,
    seen for 12 x 12 shells) the state is pushed along the softest mode and energy-descent
    Newton steps find the neighbouring minimum: the path jumps, as a quasi-static
    minimisation would (``model.jumps`` lists the cos(omega) of such jumps).

``model="single-spring"`` (eq:cosc1hatsk)
    For 3 x 3 tessellations: the closed form ``E_S(cos beta_1)`` of the single-spring model
    from :func:`numeric.spring.single_spring_energy` (helper D).

Precision: the path is computed in float64; ``dps`` (int) polishes the requested states with
mpmath (residual in ``dps + guard`` digits, float64 KKT factorisation as the approximate
Jacobian, i.e. iterative refinement) and returns mpmath energies.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from numeric.input.precision import check_dps, result, to_ctx, working

__all__ = [
    "SPRING_PAIRS",
    "SpringModel",
    "EnergyRecord",
    "EnergyConfiguration",
    "energy_path",
    "hessian_spectrum",
    "energy_from_json",
    "eta",
    "ConvergenceError",
]

#: corner pairs of the six springs of a panel: four edges (corner order 0-1-2-3 around the
#: panel), then the two diagonals.
SPRING_PAIRS = ((0, 1), (1, 2), (2, 3), (3, 0), (0, 2), (1, 3))


class ConvergenceError(RuntimeError):
    """The continuation could not reach a requested cos(omega) (step size underflow)."""


# ----------------------------------------------------------------------------------------
# The constraint: signed opening angle theta = atan2(S, C) at the apex X1 between F2 and F1.
#   n = sK * X1 + n0  (unit normal at X1: X1/R on the sphere, the fixed plane normal for K=0)
#   v1 = F2 - X1, v3 = F1 - X1
#   S = sigma * n . (v1 x v3),  C = (n.v1)(n.v3) - v1.v3 = -(tangential parts of v1, v3 dotted)
# On the manifold, cos(beta) = -C/sqrt(S^2+C^2) equals eta of the SM and theta = pi - beta.
# ----------------------------------------------------------------------------------------

@functools.lru_cache(maxsize=1)
def _theta_parts():
    """Lambdified S, C, their gradients and Hessians in q = (n, v1, v3) (9 numbers).

    Written in the small differences v1 = F2 - X1, v3 = F1 - X1 and the unit normal n (not
    in the raw coordinates, whose size 1/sqrt(K) would cause cancellation as K -> 0).
    """
    import sympy as sy

    qs = sy.symbols("q0:9", real=True)
    sig = sy.Symbol("sig", real=True)
    n = sy.Matrix(qs[0:3])
    v1 = sy.Matrix(qs[3:6])
    v3 = sy.Matrix(qs[6:9])
    S = sig * n.dot(v1.cross(v3))
    C = n.dot(v1) * n.dot(v3) - v1.dot(v3)
    args = list(qs) + [sig]
    out = {}
    for name, f in (("S", S), ("C", C)):
        grad = [sy.diff(f, x) for x in qs]
        hess = [[sy.diff(g, x) for x in qs] for g in grad]
        out[name] = (
            sy.lambdify(args, f, modules=[{}]),
            sy.lambdify(args, grad, modules=[{}]),
            sy.lambdify(args, hess, modules=[{}]),
        )
    return out


def _q_of(x9, sK, n0):
    """q = (n, v1, v3) from (X1, F2, F1): n = sK X1 + n0, v1 = F2 - X1, v3 = F1 - X1."""
    X1, F2, F1 = x9[0:3], x9[3:6], x9[6:9]
    return ([sK * X1[i] + n0[i] for i in range(3)] + [F2[i] - X1[i] for i in range(3)]
            + [F1[i] - X1[i] for i in range(3)])


def _dq_dx(sK):
    """The constant Jacobian dq/dx9 (9 x 9)."""
    eye = np.eye(3)
    z = np.zeros((3, 3))
    return np.block([[sK * eye, z, z], [-eye, eye, z], [-eye, z, eye]])


def _grad_x(gq, sK):
    """dq/dx^T gq with generic arithmetic (floats or mpmath numbers)."""
    n, v1, v3 = gq[0:3], gq[3:6], gq[6:9]
    return ([sK * n[i] - v1[i] - v3[i] for i in range(3)] + list(v1) + list(v3))


def _theta_derivs(x9, sK, sig, n0, order=2):
    """theta, its gradient (9) and Hessian (9x9) in (X1, F2, F1) for float64 input."""
    parts = _theta_parts()
    x9 = np.asarray(x9, float)
    q = _q_of(x9, float(sK), np.asarray(n0, float))
    args = [float(v) for v in q] + [float(sig)]
    S = parts["S"][0](*args)
    C = parts["C"][0](*args)
    th = math.atan2(S, C)
    if order == 0:
        return th, None, None
    A = _dq_dx(float(sK))
    gS = A.T @ np.array(parts["S"][1](*args), float)
    gC = A.T @ np.array(parts["C"][1](*args), float)
    D = S * S + C * C
    g = (C * gS - S * gC) / D
    if order == 1:
        return th, g, None
    HS = A.T @ np.array(parts["S"][2](*args), float) @ A
    HC = A.T @ np.array(parts["C"][2](*args), float) @ A
    num = C * gS - S * gC
    dnum = np.outer(gS, gC) + C * HS - np.outer(gC, gS) - S * HC  # d(num_i)/dx_j = [i, j]
    dD = 2 * S * gS + 2 * C * gC
    H = dnum / D - np.outer(num, dD) / D ** 2
    H = 0.5 * (H + H.T)
    return th, g, H


def _wrap(x):
    """Angle difference wrapped to (-pi, pi]."""
    return (x + math.pi) % (2 * math.pi) - math.pi


def eta(v1, v2, v3, K, n0=None):
    """The SM's eta(v1, v2, v3): cosine of the angle at v2 between the arcs to v1 and v3.

    For K > 0 (sphere centred at the origin) this is the SM formula with cross products; for
    K = 0 the planar analogue (angle between v1 - v2 and v3 - v2).
    """
    v1, v2, v3 = (np.asarray(v, float) for v in (v1, v2, v3))
    if K > 0:
        a = np.cross(v1, v2)
        b = np.cross(v3, v2)
    else:
        a = v1 - v2
        b = v3 - v2
    return float(a @ b / (np.linalg.norm(a) * np.linalg.norm(b)))


# ----------------------------------------------------------------------------------------
# The spring model on plain arrays
# ----------------------------------------------------------------------------------------

class SpringModel:
    """Multispring model of a tessellation given by plain arrays (eq:supp-sp-energy).

    Parameters
    ----------
    rest_corners : array (P, 4, 3)
        Undeployed corners of every panel, in order around the panel.  On the sphere of
        radius ``1/sqrt(K)`` centred at the origin for ``K > 0``; in one plane for ``K = 0``.
    hinges : iterable of tuples of ``(panel_index, corner_index)``
        Corners that are one vertex of the connected tessellation (they must coincide in
        the undeployed pattern).
    omega_triple : three ``(panel_index, corner_index)``
        The corners giving ``y_{1,2}, y_{2,2}, y'_{3,2}`` with
        ``cos(omega) = eta(y_{1,2}, y_{2,2}, y'_{3,2})``.
    K : float >= 0
        Gaussian curvature.
    orientation : +1, -1 or None
        Sign of the opening; ``None`` derives it from the pattern (the apex moves towards
        the panels hinged at it).
    meta : dict, optional
        Extra fields for the JSON export (``M, N, side, panel_ids``).
    """

    def __init__(self, rest_corners, hinges, omega_triple, K, orientation=None, meta=None,
                 kinematic=None):
        corners = np.array(rest_corners, dtype=float)
        if corners.ndim != 3 or corners.shape[1:] != (4, 3):
            raise ValueError(f"rest_corners must have shape (P, 4, 3), got {corners.shape}")
        if not np.all(np.isfinite(corners)):
            raise ValueError("rest_corners contain non-finite values")
        K = float(K)
        if not (K >= 0 and math.isfinite(K)):
            raise ValueError(f"K must be a finite number >= 0, got {K}")
        self.K = K
        self.sK = math.sqrt(K)
        self.P = P = corners.shape[0]
        self.rest_corners = corners
        self.meta = dict(meta or {})
        #: optional callable cos_omega -> deployed corners (P, 4, 3) of the rigid mechanism
        self.kinematic = kinematic
        #: opening angle (rad) of the first step, started from the kinematic deployment
        self.first_step = 0.1

        # union-find over hinge groups: corner (p, c) -> vertex
        parent = list(range(4 * P))

        def find(i):
            while parent[i] != i:
                parent[i] = parent[parent[i]]
                i = parent[i]
            return i

        def cid(pc):
            p, c = (int(pc[0]), int(pc[1]))
            if not (0 <= p < P and 0 <= c < 4):
                raise ValueError(f"corner {pc} out of range (P = {P} panels, 4 corners)")
            return 4 * p + c

        for group in hinges:
            ids = [cid(pc) for pc in group]
            for i in ids[1:]:
                ra, rb = find(ids[0]), find(i)
                if ra != rb:
                    parent[rb] = ra
        roots = [find(i) for i in range(4 * P)]
        uniq, vid = np.unique(roots, return_inverse=True)
        self.corner_vertex = vid.reshape(P, 4)
        self.V = V = len(uniq)
        for p in range(P):
            if len(set(self.corner_vertex[p])) != 4:
                raise ValueError(f"panel {p} has two corners in the same hinge group")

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
        if K > 0:
            R = 1.0 / self.sK
            r = np.linalg.norm(Y0, axis=1)
            if np.max(np.abs(r - R)) > 1e-7 * R:
                raise ValueError("for K > 0 the corners must lie on the sphere |y| = 1/sqrt(K) "
                                 "centred at the origin")
            Y0 *= (R / r)[:, None]
            self.n0 = np.zeros(3)
        else:
            c0 = Y0.mean(0)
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
        self.l0 = np.linalg.norm(Y0[self.I] - Y0[self.J], axis=1)
        if np.min(self.l0) <= 1e-12 * scale:
            raise ValueError("degenerate panel: two corners of a panel coincide")
        self.k = 1.0 / self.l0
        #: natural energy scale sum k l0^2 / 2; scaled energies are E / energy_scale
        self.energy_scale = float(0.5 * np.sum(self.k * self.l0 ** 2))

        # omega triple and gauge
        if len(omega_triple) != 3:
            raise ValueError("omega_triple must be three (panel, corner) pairs")
        f2, x1, f1 = (int(self.corner_vertex[tuple(map(int, pc))]) for pc in omega_triple)
        if len({f2, x1, f1}) != 3:
            raise ValueError("the omega triple must be three distinct vertices")
        self.f2, self.x1, self.f1 = f2, x1, f1
        if orientation is None:
            orientation = self._orientation()
        if orientation not in (1, -1):
            raise ValueError(f"orientation must be +1 or -1, got {orientation!r}")
        self.sigma = int(orientation)
        th0 = self.theta(Y0)
        if abs(th0) > 1e-6:
            raise ValueError(f"the omega triple is not a straight slit in the undeployed "
                             f"pattern (opening angle {math.pi - abs(th0):.6g} rad)")

    # -- geometry helpers --------------------------------------------------------------
    def normal(self, Y):
        """Unit normals at the vertices (V, 3)."""
        if self.K > 0:
            return Y / np.linalg.norm(Y, axis=1)[:, None]
        return np.broadcast_to(self.n0, Y.shape)

    def _orientation(self):
        Y0 = self.Y0
        x1 = self.x1
        panels = [p for p in range(self.P) if x1 in self.corner_vertex[p]]
        centroid = Y0[np.unique(self.corner_vertex[panels].ravel())].mean(0)
        n = self.normal(Y0[[x1]])[0]
        u = centroid - Y0[x1]
        u -= n * (n @ u)
        t = Y0[self.f1] - Y0[self.f2]
        s = float(n @ np.cross(t, u))
        if abs(s) < 1e-12 * self.length_scale ** 2:
            raise ValueError("cannot determine the opening direction from the pattern; "
                             "pass orientation=+1 or -1")
        return 1 if s > 0 else -1

    def _x9(self, Y):
        return np.concatenate([Y[self.x1], Y[self.f2], Y[self.f1]])

    def theta(self, Y):
        """Signed opening angle pi - omega at the apex (0 in the undeployed pattern)."""
        return _theta_derivs(self._x9(Y), self.sK, self.sigma, self.n0, order=0)[0]

    def eta(self, Y):
        """cos(omega) = eta(y_{1,2}, y_{2,2}, y'_{3,2}) as printed in the SM."""
        return eta(Y[self.f2], Y[self.x1], Y[self.f1], self.K)

    # -- energy ------------------------------------------------------------------------
    def _springs(self, Y):
        """Spring vectors d = y_I - y_J (S, 3), chord lengths l and forces k (l - l0) d / l."""
        d = Y[self.I] - Y[self.J]
        l = np.sqrt(np.einsum("ij,ij->i", d, d))
        return d, l, (self.k * (l - self.l0) / l)[:, None] * d

    def _spring_hessians(self, d, l):
        """Per-spring 3x3 Hessian blocks k [e e^T + (1 - l0/l)(I - e e^T)], e = d/l."""
        e = d / l[:, None]
        ee = e[:, :, None] * e[:, None, :]
        return self.k[:, None, None] * (ee + (1 - self.l0 / l)[:, None, None] * (np.eye(3)[None] - ee))

    def energy(self, Y):
        """E(Y) of eq:supp-sp-energy (chord lengths), float64."""
        d = Y[self.I] - Y[self.J]
        l = np.sqrt(np.einsum("ij,ij->i", d, d))
        return float(0.5 * np.sum(self.k * (l - self.l0) ** 2))

    def energy_grad(self, Y):
        """Euclidean gradient dE/dY, shape (V, 3)."""
        return self._assemble(self._springs(Y)[2])

    def _assemble(self, f):
        """Sum spring forces f (S, 3) onto the vertices: +f at I, -f at J."""
        g = np.zeros((self.V, 3))
        for c in range(3):
            g[:, c] = np.bincount(self.I, f[:, c], self.V) - np.bincount(self.J, f[:, c], self.V)
        return g

    def energy_hess(self, Y):
        """Euclidean Hessian d2E/dY2 as a sparse (3V, 3V) matrix."""
        d, l, _ = self._springs(Y)
        h = self._spring_hessians(d, l)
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

    # -- tangent chart -----------------------------------------------------------------
    def _pattern(self):
        """Fixed sparsity pattern of the KKT matrix (built once): COO -> CSC data map."""
        if getattr(self, "_pat", None) is not None:
            return self._pat
        V = self.V
        n = 2 * V + 1
        I, J = self.I, self.J
        ab = np.arange(2)
        rows, cols = [], []
        for a_, b_ in ((I, I), (J, J), (I, J), (J, I)):
            rows.append((2 * a_[:, None, None] + ab[None, :, None] + 0 * ab[None, None, :]).ravel())
            cols.append((2 * b_[:, None, None] + ab[None, None, :] + 0 * ab[None, :, None]).ravel())
        trip = np.array([self.x1, self.f2, self.f1])
        tv = (2 * trip[:, None] + ab[None]).ravel()           # 6 chart vars of the triple
        rr, cc = np.meshgrid(tv, tv, indexing="ij")
        rows.append(rr.ravel())
        cols.append(cc.ravel())
        diag = np.arange(2 * V)
        rows.append(diag)
        cols.append(diag)                                      # curvature / gauge diagonal
        last = np.full(2 * V, 2 * V)
        rows += [diag, last]
        cols += [last, diag]                                   # constraint row / column
        rows = np.concatenate(rows)
        cols = np.concatenate(cols)
        key = cols.astype(np.int64) * n + rows
        uniq, inv = np.unique(key, return_inverse=True)
        ucols = uniq // n
        urows = uniq % n
        indptr = np.concatenate([[0], np.cumsum(np.bincount(ucols, minlength=n))])
        free = np.ones(2 * V, bool)
        free[2 * self.x1] = free[2 * self.x1 + 1] = False
        free[2 * self.f2 + 1] = False
        self._pat = dict(n=n, inv=inv, nnz=len(uniq), indices=urows.astype(np.int32),
                         indptr=indptr.astype(np.int32), tv=tv, free=free)
        return self._pat

    def chart(self, Y):
        """Tangent directions D (V, 2, 3) of the chart coordinates at Y.

        Two orthonormal tangent directions per vertex; the gauge coordinates have zero
        direction: both of the apex y_{2,2}, and the second of y_{1,2} (whose first direction
        is along the great circle / line through y_{2,2}).
        """
        n = self.normal(Y)
        helper = np.where(np.abs(n[:, [0]]) < 0.9, np.array([[1.0, 0, 0]]),
                          np.array([[0, 1.0, 0]]))
        t1 = np.cross(n, helper)
        t1 /= np.linalg.norm(t1, axis=1)[:, None]
        t2 = np.cross(n, t1)
        D = np.stack([t1, t2], axis=1)
        w = Y[self.x1] - Y[self.f2]
        w = w - n[self.f2] * (n[self.f2] @ w)
        D[self.f2, 0] = w / np.linalg.norm(w)
        D[self.f2, 1] = 0.0
        D[self.x1] = 0.0
        return D

    def retract(self, Y, D, dt):
        """Move along the chart coordinates dt (length 2V) and project onto the manifold."""
        Z = Y + np.einsum("va,vak->vk", dt.reshape(-1, 2), D)
        if self.K > 0:
            Z *= (1.0 / self.sK / np.linalg.norm(Z, axis=1))[:, None]
        return Z

    def kkt(self, Y, lam, target, need_matrix=True):
        """Chart gradient of the Lagrangian E + lam*(theta - target), constraint gradient a,
        residual r and (optionally) the KKT matrix [[H, a], [a^T, 0]] (gauge rows = identity).
        """
        D = self.chart(Y)
        pat = self._pattern()
        V = self.V
        d, l, f = self._springs(Y)
        gE = self._assemble(f)
        th, gth9, Hth9 = _theta_derivs(self._x9(Y), self.sK, self.sigma, self.n0,
                                       order=2 if need_matrix else 1)
        trip = (self.x1, self.f2, self.f1)
        gth = np.zeros_like(Y)
        for k_, v in enumerate(trip):
            gth[v] += gth9[3 * k_:3 * k_ + 3]
        gL = gE + lam * gth
        g = np.einsum("vak,vk->va", D, gL).ravel()
        a = np.einsum("vak,vk->va", D, gth).ravel()
        r = _wrap(th - target)
        out = dict(D=D, g=g, a=a, r=r, theta=th, free=pat["free"])
        if not need_matrix:
            return out
        h = self._spring_hessians(d, l)
        DI, DJ = D[self.I], D[self.J]
        hDI = h @ DI.transpose(0, 2, 1)
        hDJ = h @ DJ.transpose(0, 2, 1)
        blocks = [DI @ hDI, DJ @ hDJ, -(DI @ hDJ), -(DJ @ hDI)]
        Dt = np.zeros((9, 6))
        for k_, v in enumerate(trip):
            Dt[3 * k_:3 * k_ + 3, 2 * k_:2 * k_ + 2] = D[v].T
        Ht = lam * (Dt.T @ Hth9 @ Dt)
        diag = np.zeros(2 * V)
        if self.K > 0:
            nrm = self.normal(Y)
            diag -= self.sK * np.repeat(np.einsum("vk,vk->v", nrm, gL), 2)
        free = pat["free"]
        diag[~free] = 1.0
        g[~free] = 0.0
        a[~free] = 0.0
        vals = np.concatenate([b.ravel() for b in blocks] + [Ht.ravel(), diag, a, a])
        data = np.bincount(pat["inv"], vals, pat["nnz"])
        # gauge coordinates have zero directions, so their rows/columns vanish except the
        # unit diagonal set above
        A = sp.csc_matrix((data, pat["indices"], pat["indptr"]), shape=(pat["n"], pat["n"]))
        out["A"] = A
        out["H"] = A[:-1, :-1]
        out["m"] = 2 * V
        return out

    # -- Newton corrector ----------------------------------------------------------------
    def newton(self, Y, lam, target, maxit=12, gtol=None, ctol=None, descent=False):
        """Solve the KKT conditions at fixed theta = target; returns (Y, lam, info).

        Newton/SQP steps on the KKT system, globalised by Levenberg-Marquardt damping
        (``H + mu I`` on the free coordinates) when a full step increases the l1 merit
        function ``E + rho |theta - target|`` without reducing the first-order residual.
        ``descent=True`` accepts only merit decreases (used to leave an unstable branch).
        """
        step_cap = 0.25 * float(np.min(self.l0))
        # round-off floors: coordinates are O(|y|) (the sphere radius), lengths O(l0)
        ymax = float(np.max(np.abs(self.Y0)))
        if gtol is None:
            gtol = max(1e-13, 32 * 2.2e-16 * float(np.max(self.k)) * ymax)
        if ctol is None:
            ctol = max(1e-14, 64 * 2.2e-16 * ymax / float(np.min(self.l0)))
        mu = 0.0
        free = self._pattern()["free"]
        Ifree = sp.diags(np.concatenate([free.astype(float), [0.0]])).tocsc()
        s = self.kkt(Y, lam, target)
        res = float(np.max(np.abs(s["g"])))
        for it in range(maxit + 1):
            if res <= gtol and abs(s["r"]) <= ctol:
                return Y, lam, dict(iterations=it, stationarity=res, converged=True,
                                    residual=abs(s["r"]), state=s)
            if it == maxit:
                break
            E0 = self.energy(Y)
            accepted = False
            for _attempt in range(10):
                A = s["A"] if mu == 0 else (s["A"] + mu * Ifree).tocsc()
                try:
                    sol = spla.splu(A, permc_spec="MMD_AT_PLUS_A").solve(np.concatenate([-s["g"], [-s["r"]]]))
                except RuntimeError:
                    sol = np.full(A.shape[0], np.nan)
                if not np.all(np.isfinite(sol)):
                    mu = max(10 * mu, 1e-8)
                    continue
                dt, dlam = sol[:-1], sol[-1]
                big = float(np.max(np.abs(dt)))
                if big > step_cap:
                    dt = dt * (step_cap / big)
                    dlam = dlam * (step_cap / big)
                Yn = self.retract(Y, s["D"], dt)
                ln = lam + dlam
                sn = self.kkt(Yn, ln, target)
                resn = float(np.max(np.abs(sn["g"])))
                rho = 2 * max(abs(lam), abs(ln)) + 1e-12
                phi0 = E0 + rho * abs(s["r"])
                phin = self.energy(Yn) + rho * abs(sn["r"])
                ok_res = resn < 0.5 * res and (not descent or res < 1e-9)
                if ok_res or phin <= phi0 + 1e-15 * (1 + abs(phi0)):
                    accepted = True
                    break
                mu = max(10 * mu, 1e-8 * float(np.max(self.k)))
            if not accepted:
                break
            mu = mu / 100 if mu > 1e-12 else 0.0
            Y, lam, s, res_old, res = Yn, ln, sn, res, resn
            # roundoff floor: a step far below the length scale with a tiny residual
            if big < 1e-14 * self.length_scale and res < 1e-10:
                return Y, lam, dict(iterations=it + 1, stationarity=res,
                                    converged=abs(s["r"]) < 1e-12, residual=abs(s["r"]), state=s)
        return Y, lam, dict(iterations=maxit, stationarity=res, converged=False,
                            residual=abs(s["r"]), state=None)

    def tangent(self, state):
        """d(chart coordinates, lambda)/d(theta target) from the KKT matrix."""
        lu = spla.splu(state["A"], permc_spec="MMD_AT_PLUS_A")
        rhs = np.zeros(state["m"] + 1)
        rhs[-1] = 1.0
        sol = lu.solve(rhs)
        return sol[:-1], sol[-1]

    # -- continuation ----------------------------------------------------------------------
    def kinematic_start(self, theta):
        """Starting point at opening angle theta from the kinematic (relaxed) deployment.

        Uses ``self.kinematic(cos_omega) -> corners (P, 4, 3)`` when set (for a
        Tessellation: ``tess.deploy(cos_omega).corners``); returns None otherwise.
        """
        if self.kinematic is None:
            return None
        try:
            corners = self.kinematic(-math.cos(theta))
        except (ValueError, ArithmeticError):
            return None
        return self.vertices_from_corners(corners)

    def _from_kinematic(self, theta):
        """Newton at opening theta started from the kinematic deployment: the accepted
        (Y, lam, info, theta) or None."""
        Yk = self.kinematic_start(theta)
        if Yk is None:
            return None
        Yn, ln, inf = self.newton(Yk, 0.0, theta, maxit=60)
        return (Yn, ln, inf, theta) if inf["converged"] else None

    def _escape(self, Y, lam, state, cur, tgt, step=0.02):
        """Leave a branch that lost stability (fold or symmetry-breaking bifurcation).

        The softest mode of the constrained Hessian is found; the state is pushed along it
        (both signs) and energy-descent Newton steps find a minimum at a slightly larger
        opening.  Returns the lower of the two minima, or None.
        """
        free = state["free"]
        H = state["H"].toarray()[np.ix_(free, free)]
        a = state["a"][free]
        a = a / np.linalg.norm(a)
        Pa = np.eye(len(a)) - np.outer(a, a)
        Hs = 0.5 * (H + H.T)
        big = 10.0 * (np.abs(Hs).sum(axis=1).max() + 1.0)   # pushes the a-direction to the top
        w, U = np.linalg.eigh(Pa @ Hs @ Pa + big * np.outer(a, a))
        v = np.zeros(2 * self.V)
        v[free] = U[:, 0]
        nxt = min(tgt, cur + step)
        best = None
        amp = 0.1 * float(np.min(self.l0))
        for sgn in (1.0, -1.0):
            Yp = self.retract(Y, state["D"], sgn * amp * v / np.max(np.abs(v)))
            Yn, ln, inf = self.newton(Yp, lam, nxt, maxit=300, descent=True)
            if inf["converged"]:
                E = self.energy(Yn)
                if best is None or E < best[0]:
                    best = (E, (Yn, ln, inf, nxt))
        return None if best is None else best[1]

    def follow(self, targets, max_halvings=30, progress=None):
        """Continuation from the undeployed state through the theta targets (ascending).

        The undeployed state is a degenerate (compact) state: its Hessian has several zero
        modes besides the path, so several energy-minimising branches leave it.  The first
        step off it (and any step where the continuation stalls) therefore starts Newton from
        the kinematic deployment when it is available (:meth:`kinematic_start`), which selects
        the branch of the rigid-panel mechanism; every other step is warm-started from the
        previous solution with the first-order KKT predictor.

        Yields ``(target, Y, lam, info)`` for each target.
        """
        Y = self.Y0.copy()
        lam = 0.0
        cur = 0.0
        #: cos(omega) where the followed branch lost stability and the solver jumped
        self.jumps = []
        Y, lam, info = self.newton(Y, lam, cur)
        if not info["converged"]:
            raise ConvergenceError("Newton failed at the undeployed state")
        state = info["state"]
        h = None
        for tgt in targets:
            if tgt < cur - 1e-15:
                raise ValueError("cos(omega) values must be increasing from -1")
            while cur < tgt - 1e-15:
                if h is None:
                    h = 0.3          # first step off the degenerate compact state (radians)
                h = min(h, tgt - cur)
                accepted = None
                if cur == 0.0:
                    # small first step: the relaxed deployment is close to the branch only
                    # near the compact state (its hinge gaps grow with the opening)
                    accepted = self._from_kinematic(min(tgt, self.first_step))
                if accepted is None:
                    dts, dls = self.tangent(state)
                    for _ in range(max_halvings):
                        nxt = cur + h if tgt - (cur + h) > 1e-12 else tgt
                        Yp = self.retract(Y, state["D"], dts * (nxt - cur))
                        lp = lam + dls * (nxt - cur)
                        Yn, ln, inf = self.newton(Yp, lp, nxt, maxit=8)
                        if inf["converged"] and inf["iterations"] <= 6:
                            accepted = (Yn, ln, inf, nxt)
                            break
                        h *= 0.5
                        if h < 1e-7:
                            break
                if accepted is None:
                    accepted = self._escape(Y, lam, state, cur, tgt)
                    if accepted is not None:
                        self.jumps.append(-math.cos(cur))
                if accepted is None:
                    accepted = self._from_kinematic(tgt)
                if accepted is None:
                    raise ConvergenceError(f"continuation stalled at theta = {cur:.6g} "
                                           f"(cos(omega) = {-math.cos(cur):.6g})")
                Y, lam, info, cur = accepted
                state = info["state"]
                if info["iterations"] <= 3:
                    h *= 2.0
                if progress is not None:
                    progress(cur)
            yield tgt, Y, lam, info

    # -- starting points from deployed corners -------------------------------------------
    def vertices_from_corners(self, corners):
        """Vertex positions from panel corners (P, 4, 3) of any rigid placement.

        Corners of one hinge group are averaged (a relaxed deployment has gaps at the
        disconnected hinges), the result is projected onto the manifold and moved rigidly
        into this model's gauge (apex at its undeployed position, y_{1,2} on the undeployed
        great circle through the apex).
        """
        c = np.asarray(corners, float).reshape(-1, 3)
        Y = np.zeros((self.V, 3))
        np.add.at(Y, self.corner_vertex.ravel(), c)
        Y /= np.bincount(self.corner_vertex.ravel(), minlength=self.V)[:, None]
        if self.K > 0:
            Y *= (1.0 / self.sK / np.linalg.norm(Y, axis=1))[:, None]

            def frame(Z):
                a = Z[self.x1] / np.linalg.norm(Z[self.x1])
                b = Z[self.f2] - (Z[self.f2] @ a) * a
                b /= np.linalg.norm(b)
                return np.column_stack([a, b, np.cross(a, b)])

            Rm = frame(self.Y0) @ frame(Y).T
            return Y @ Rm.T
        n = self.n0
        Y = Y - np.outer((Y - self.plane_point) @ n, n)

        def frame2(Z):
            e1 = Z[self.f2] - Z[self.x1]
            e1 -= (e1 @ n) * n
            e1 /= np.linalg.norm(e1)
            return np.column_stack([e1, np.cross(n, e1), n])

        Rm = frame2(self.Y0) @ frame2(Y).T
        return (Y - Y[self.x1]) @ Rm.T + self.Y0[self.x1]

    # -- mpmath polish -----------------------------------------------------------------
    def polish(self, Y, lam, target, dps, iterations=12, cos_omega=None):
        """Refine a float64 solution to ``dps`` digits (iterative refinement).

        ``cos_omega`` (float, mpf or exact number), when given, replaces the float
        ``target``: the opening angle pi - acos(cos_omega) is then computed in mpmath, so the
        polished state satisfies eta = cos_omega to ``dps`` digits (a float target would be
        off by ~1e-16).

        The residual (chart gradient of the Lagrangian and the constraint) is evaluated in
        mpmath at ``dps + guard`` digits; the correction uses the float64 KKT factorisation
        at the float solution.  Rest lengths are those of the given rest corners taken as
        exact.  At a degenerate (compact) state the float Jacobian is nearly singular and
        the refinement does not contract; then the best iterate is kept and the returned
        stationarity says how far it got.  Returns (mp vertex list, mp lambda, dict with
        energy, stationarity, residual as mpmath numbers of the global context).
        """
        check_dps(dps)
        s = self.kkt(Y, lam, target)
        lu = spla.splu(s["A"])
        Dm = s["D"]
        freevars = [(v, a_) for v in range(self.V) for a_ in range(2) if s["free"][2 * v + a_]]
        parts = _theta_parts()
        with working(dps) as ctx:
            mp = ctx.mpf
            Yq = [[mp(float(c)) for c in row] for row in Y]
            if self.K > 0:
                R = 1 / ctx.sqrt(to_ctx(ctx, self.K))
                sK = ctx.sqrt(to_ctx(ctx, self.K))
                for row in Yq:
                    nr = ctx.sqrt(sum(c * c for c in row))
                    row[:] = [c * R / nr for c in row]
            else:
                sK = mp(0)
            n0 = [mp(float(c)) for c in self.n0]
            rest = [[mp(float(c)) for c in row] for row in self.Y0]
            if self.K > 0:
                for row in rest:
                    nr = ctx.sqrt(sum(c * c for c in row))
                    row[:] = [c * R / nr for c in row]
            l0 = []
            for i, j in zip(self.I, self.J):
                l0.append(ctx.sqrt(sum((rest[i][t] - rest[j][t]) ** 2 for t in range(3))))
            lamq = mp(float(lam))
            if cos_omega is None:
                tq = to_ctx(ctx, target)
            else:
                tq = ctx.pi - ctx.acos(to_ctx(ctx, cos_omega))

            def residual(Yq, lamq):
                gE = [[mp(0)] * 3 for _ in range(self.V)]
                Eq = mp(0)
                for n_, (i, j) in enumerate(zip(self.I, self.J)):
                    d = [Yq[i][t] - Yq[j][t] for t in range(3)]
                    l = ctx.sqrt(d[0] ** 2 + d[1] ** 2 + d[2] ** 2)
                    dl = l - l0[n_]
                    Eq += dl * dl / (2 * l0[n_])
                    f = dl / (l0[n_] * l)
                    for t in range(3):
                        gE[i][t] += f * d[t]
                        gE[j][t] -= f * d[t]
                x9 = Yq[self.x1] + Yq[self.f2] + Yq[self.f1]
                args = _q_of(x9, sK, n0) + [mp(self.sigma)]
                S = parts["S"][0](*args)
                C = parts["C"][0](*args)
                gS = _grad_x(parts["S"][1](*args), sK)
                gC = _grad_x(parts["C"][1](*args), sK)
                D = S * S + C * C
                th = ctx.atan2(S, C)
                for k, v in enumerate((self.x1, self.f2, self.f1)):
                    for t in range(3):
                        gE[v][t] += lamq * (C * gS[3 * k + t] - S * gC[3 * k + t]) / D
                # chart directions: float directions projected on the exact tangent plane
                g = []
                D3 = []
                for v, a_ in freevars:
                    dq = [mp(float(c)) for c in Dm[v, a_]]
                    if self.K > 0:
                        nv = [c * sK for c in Yq[v]]
                    else:
                        nv = n0
                    if v == self.f2:
                        dq = [Yq[self.x1][t] - Yq[v][t] for t in range(3)]
                    pr = sum(dq[t] * nv[t] for t in range(3))
                    dq = [dq[t] - pr * nv[t] for t in range(3)]
                    nd = ctx.sqrt(sum(c * c for c in dq))
                    dq = [c / nd for c in dq]
                    D3.append(dq)
                    g.append(sum(dq[t] * gE[v][t] for t in range(3)))
                r = th - tq
                r = r - 2 * ctx.pi * ctx.nint(r / (2 * ctx.pi))
                return Eq, g, r, D3, th

            best = None
            for _ in range(iterations):
                Eq, g, r, D3, th = residual(Yq, lamq)
                gmax = max(abs(c) for c in g) if g else mp(0)
                size = max(gmax, abs(r))
                if best is not None and size > best[0] / 2:
                    # no contraction: the float Jacobian is too poor (degenerate compact
                    # state); keep the best iterate
                    Yq, lamq = best[1], best[2]
                    break
                best = (size, [row[:] for row in Yq], lamq)
                tiny = mp(10) ** (-(dps + 3))
                if gmax < tiny and abs(r) < tiny:
                    break
                rhs = np.zeros(2 * self.V + 1)
                for k, (v, a_) in enumerate(freevars):
                    rhs[2 * v + a_] = -float(g[k])
                rhs[-1] = -float(r)
                sol = lu.solve(rhs)
                for k, (v, a_) in enumerate(freevars):
                    for t in range(3):
                        Yq[v][t] += mp(float(sol[2 * v + a_])) * D3[k][t]
                if self.K > 0:
                    for v in set(v for v, _ in freevars):
                        nr = ctx.sqrt(sum(c * c for c in Yq[v]))
                        Yq[v] = [c * R / nr for c in Yq[v]]
                lamq += mp(float(sol[-1]))
            Eq, g, r, D3, th = residual(Yq, lamq)
            gmax = max(abs(c) for c in g) if g else mp(0)
            # |eta - cos(omega)| with eta = cos(pi - theta) on the manifold (as the float path)
            Yout = [[result(c, dps) for c in row] for row in Yq]
            return Yout, result(lamq, dps), dict(energy=result(Eq, dps),
                                                 stationarity=result(gmax, dps),
                                                 residual=result(abs(ctx.cos(th) - ctx.cos(tq)), dps),
                                                 theta_residual=result(abs(r), dps))

    # -- constructors ------------------------------------------------------------------
    @classmethod
    def from_tessellation(cls, tess, orientation=None):
        """Build from a :class:`numeric.pattern.Tessellation` (helper E's data contract)."""
        meta = dict(K=tess.K, M=tess.M, N=tess.N, side=tess.side,
                    panel_ids=[list(map(int, pid)) for pid in tess.panel_ids])
        kin = None
        if callable(getattr(tess, "deploy", None)):
            kin = lambda c: np.asarray(tess.deploy(c).corners, float)  # noqa: E731
        return cls(tess.corners(), tess.hinges(), tess.omega_triple(), float(tess.K),
                   orientation=orientation, meta=meta, kinematic=kin)


# ----------------------------------------------------------------------------------------
# Records and export
# ----------------------------------------------------------------------------------------

def _mpstr(x, dps):
    """All ``dps`` digits of an mpmath number as text (independent of mp.dps)."""
    from mpmath import libmp

    return libmp.to_str(x._mpf_, int(dps) + 1)


def _num(x):
    return float(x)


@dataclass
class EnergyConfiguration:
    """A state on the energy path: the panel corners (shared hinge vertices) and its energy.

    ``to_json()`` (JSON text, like ``Configuration.to_json``) has the deploy schema (K, M, N,
    side, cos_omega, panels[id, corners], residual = |eta - cos(omega)|) plus ``energy``,
    ``spring_length`` ("chord"), ``springs`` (the corner pairs) and per panel
    ``rest_corners`` (undeployed corners) so that the energy can be recomputed from the file
    alone (:func:`energy_from_json`); after an mpmath polish also ``energy_mp`` and per panel
    ``corners_mp`` (decimal strings).
    """

    model: SpringModel
    Y: np.ndarray
    cos_omega: float
    energy: float
    residual: float
    Ymp: list | None = None
    dps: int | None = None

    @property
    def corners(self):
        """Deployed panel corners (P, 4, 3)."""
        return self.Y[self.model.corner_vertex]

    def to_json(self):
        """JSON text: the deploy schema plus energy and the data to recompute it."""
        import json

        m = self.model
        ids = m.meta.get("panel_ids") or [[p, 0] for p in range(m.P)]
        panels = []
        cv = m.corner_vertex
        for p in range(m.P):
            entry = dict(id=[int(v) for v in ids[p]], corners=self.Y[cv[p]].tolist(),
                         rest_corners=m.rest_corners[p].tolist())
            if self.Ymp is not None:
                entry["corners_mp"] = [[_mpstr(c, self.dps) for c in self.Ymp[cv[p, k]]]
                                       for k in range(4)]
            panels.append(entry)
        doc = {
            "K": float(m.meta.get("K", m.K)),
            "M": None if m.meta.get("M") is None else int(m.meta["M"]),
            "N": None if m.meta.get("N") is None else int(m.meta["N"]),
            "side": None if m.meta.get("side") is None else float(m.meta["side"]),
            "cos_omega": float(self.cos_omega),
            "panels": panels,
            "residual": float(self.residual),
            "energy": float(self.energy),
            "spring_length": "chord",
            "springs": [list(p) for p in SPRING_PAIRS],
        }
        if hasattr(self.energy, "_mpf_"):
            doc["energy_mp"] = _mpstr(self.energy, self.dps)
        return json.dumps(doc)


@dataclass
class EnergyRecord:
    """One step of the energy path.

    cos_omega, energy (E of eq:supp-sp-energy, or E_S for the single-spring model),
    constraint_residual |eta - cos(omega)|, stationarity (max norm of the chart gradient of
    the Lagrangian: the optimiser's first-order measure), configuration (with to_json()),
    multiplier (Lagrange multiplier of the angle constraint theta = pi - omega, so that
    dE/domega = lambda along the path), iterations (Newton iterations of the last corrector).
    For ``model="single-spring"`` (a closed form, no optimisation) constraint_residual and
    stationarity are 0 by construction and configuration is None.
    """

    cos_omega: float
    energy: float
    constraint_residual: float
    stationarity: float
    configuration: object = None
    multiplier: float = 0.0
    iterations: int = 0
    extra: dict = field(default_factory=dict)

    def as_dict(self):
        return dict(cos_omega=_num(self.cos_omega), energy=_num(self.energy),
                    constraint_residual=_num(self.constraint_residual),
                    stationarity=_num(self.stationarity), multiplier=_num(self.multiplier),
                    iterations=self.iterations)


def energy_from_json(doc):
    """Recompute the multispring energy (chord springs, k = 1/l0) from an export (text or dict)."""
    if isinstance(doc, str):
        import json

        doc = json.loads(doc)
    if doc.get("spring_length") != "chord":
        raise ValueError("only chord spring lengths are supported")
    pairs = doc.get("springs", SPRING_PAIRS)
    E = 0.0
    for panel in doc["panels"]:
        y = np.array(panel["corners"], dtype=float)
        x = np.array(panel["rest_corners"], dtype=float)
        for a, b in pairs:
            l0 = float(np.linalg.norm(x[a] - x[b]))
            l = float(np.linalg.norm(y[a] - y[b]))
            E += 0.5 * (l - l0) ** 2 / l0
    return E


# ----------------------------------------------------------------------------------------
# Public entry points
# ----------------------------------------------------------------------------------------

def _cos_list(cos_omegas):
    if isinstance(cos_omegas, (int, np.integer)) and not isinstance(cos_omegas, bool):
        if cos_omegas < 1:
            raise ValueError(f"number of steps must be >= 1, got {cos_omegas}")
        return list(np.linspace(-1.0, 1.0, int(cos_omegas) + 1))
    if isinstance(cos_omegas, (str, bytes)):
        raise ValueError("cos_omegas must be numbers (parse text with numeric.input.parse first)")
    try:
        vals = [float(c) for c in cos_omegas]
    except (TypeError, ValueError):
        raise ValueError(f"cos_omegas must be an int step count or a sequence of numbers in "
                         f"[-1, 1], got {cos_omegas!r}") from None
    if not vals:
        raise ValueError("cos_omegas is empty")
    for c in vals:
        if not (-1.0 <= c <= 1.0):
            raise ValueError(f"cos(omega) must lie in [-1, 1], got {c}")
    if any(b < a for a, b in zip(vals, vals[1:])):
        raise ValueError("cos_omegas must be non-decreasing (the path starts at cos(omega) = -1)")
    return vals


def _as_model(obj):
    if isinstance(obj, SpringModel):
        return obj
    return SpringModel.from_tessellation(obj)


def _progress_bar(progress):
    """(callback, bar) for :func:`energy_path`: a tqdm bar on stderr that appears only when
    the path takes more than 1 s (``progress=True``), the caller's callable, or nothing."""
    if progress is None or progress is False:
        return None, None
    if callable(progress) and progress is not True:
        return progress, None
    if progress is not True:
        raise ValueError(f"progress must be True, False, None or a callable, got {progress!r}")
    import sys

    try:
        from tqdm import tqdm
    except ImportError:       # a declared dependency; without it the path runs silently
        return None, None
    bar = tqdm(total=2.0, delay=1.0, leave=False, file=sys.stderr, desc="energy path",
               bar_format="{l_bar}{bar}| {elapsed}{postfix}")
    last = [-1.0]

    def update(c):
        bar.update(max(0.0, c - last[0]))
        bar.set_postfix_str(f"{c:+.3f}", refresh=False)
        last[0] = c

    return update, bar


def energy_path(tess, cos_omegas, model="multispring", dps=None, polish=None, progress=True,
                configurations=True, spectrum=0):
    """Energy along the deployment path from cos(omega) = -1.

    Parameters
    ----------
    tess : Tessellation or SpringModel
    cos_omegas : increasing values in [-1, 1], or an int n (n + 1 equally spaced values)
    model : "multispring" (eq:supp-sp-energy) or "single-spring" (3 x 3, eq:cosc1hatsk)
    dps : None (float64) or digits; with an int, the states listed in ``polish`` (indices
        into cos_omegas, default all) are refined with mpmath and the record's numbers are
        mpmath values.
    progress : True (default): a tqdm progress bar on stderr, shown only if the path takes
        more than 1 s; a callable(cos_omega) called after every continuation step instead;
        None or False: nothing.
    spectrum : k > 0 stores the k lowest eigenvalues of the gauge-fixed Hessian of the
        Lagrangian (``record.extra["spectrum"]``) and of its restriction to the constraint
        tangent space (``record.extra["spectrum_constrained"]``), see :func:`hessian_spectrum`.

    Returns a list of :class:`EnergyRecord`, one per requested cos(omega).
    """
    check_dps(dps)
    cos_list = _cos_list(cos_omegas)
    if polish is not None:
        polish = set(polish)
        if not all(isinstance(i, (int, np.integer)) and 0 <= i < len(cos_list) for i in polish):
            raise ValueError(f"polish must list indices into cos_omegas (0 .. {len(cos_list) - 1}), "
                             f"got {sorted(polish, key=str)}")
    if model == "single-spring":
        return _single_spring_path(tess, cos_list, dps)
    if model != "multispring":
        raise ValueError(f"model must be 'multispring' or 'single-spring', got {model!r}")
    m = _as_model(tess)
    targets = [math.pi - math.acos(c) for c in cos_list]
    update, bar = _progress_bar(progress)
    try:
        return _multispring_path(m, cos_list, targets, dps, polish, update, configurations,
                                 spectrum)
    finally:
        if bar is not None:
            bar.close()


def _multispring_path(m, cos_list, targets, dps, polish, update, configurations, spectrum):
    cb = None if update is None else (lambda th: update(-math.cos(th)))  # noqa: E731
    out = []
    for idx, (c, (tgt, Y, lam, info)) in enumerate(zip(cos_list, m.follow(targets, progress=cb))):
        E = m.energy(Y)
        res = abs(m.eta(Y) - c)
        stat = info["stationarity"]
        Ymp = None
        if dps is not None and (polish is None or idx in polish):
            Ymp, lam, pinfo = m.polish(Y, lam, tgt, dps, cos_omega=c)
            E, stat = pinfo["energy"], pinfo["stationarity"]
            res = pinfo["residual"]
        conf = EnergyConfiguration(m, Y.copy(), c, E, res, Ymp=Ymp, dps=dps) \
            if configurations else None
        extra = {}
        if spectrum:
            extra["spectrum"] = hessian_spectrum(m, c, k=spectrum, state=(Y, lam))
            extra["spectrum_constrained"] = hessian_spectrum(m, c, k=spectrum, state=(Y, lam),
                                                             constrained=True)
        out.append(EnergyRecord(cos_omega=c, energy=E, constraint_residual=res,
                                stationarity=stat, configuration=conf, multiplier=lam,
                                iterations=info["iterations"], extra=extra))
    return out


def _single_spring_path(tess, cos_list, dps):
    from numeric.slits.spring import single_spring_energy

    if getattr(tess, "M", None) != 3 or getattr(tess, "N", None) != 3:
        raise ValueError("the single-spring model is defined for 3 x 3 tessellations")
    slits = tess.slits() if callable(getattr(tess, "slits", None)) else tess.slits
    out = []
    for c in cos_list:
        E = single_spring_energy(slits, c, dps=dps)
        out.append(EnergyRecord(cos_omega=c, energy=E, constraint_residual=0.0,
                                stationarity=0.0, configuration=None))
    return out


def hessian_spectrum(tess, cos_omega, k=6, constrained=False, state=None):
    """Lowest ``k`` eigenvalues of the gauge-fixed Hessian of the Lagrangian at a path state.

    The state at ``cos_omega`` is found by continuation from cos(omega) = -1 (or passed as
    ``state=(Y, lam)``).  The Hessian is taken in orthonormal tangent coordinates of the
    vertices with the three gauge coordinates removed (so rigid motions are not zero modes).
    ``constrained=False`` gives the Hessian of E alone (plus the multiplier term) on all
    free coordinates: a zero eigenvalue is an infinitesimal zero-energy mode; at a floppy
    (K = 0, parallelogram) state there is one, along the path.  ``constrained=True``
    restricts to the tangent space of the angle constraint.
    Returns a numpy array of eigenvalues (ascending).
    """
    m = _as_model(tess)
    tgt = math.pi - math.acos(_cos_list([cos_omega])[0])
    if state is None:
        *_, (t_, Y, lam, info) = list(m.follow([tgt]))
    else:
        Y, lam = state
    s = m.kkt(Y, lam, tgt)
    free = s["free"]
    H = s["H"].toarray()[np.ix_(free, free)]
    H = 0.5 * (H + H.T)
    if constrained:
        a = s["a"][free] / np.linalg.norm(s["a"][free])
        Q, _ = np.linalg.qr(np.column_stack([a, np.eye(len(a))]))
        Z = Q[:, 1:]
        H = Z.T @ H @ Z
    ev = np.linalg.eigvalsh(H)
    return ev[:k]
