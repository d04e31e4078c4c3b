"""The constrained minimisation at one opening: tangent chart, KKT system, Newton corrector.

Minimise E(Y) of eq:supp-sp-energy subject to ``theta(Y) = target`` (the constraint of
:mod:`numeric.patterns.energy_constraint`, equivalent to eta = cos(omega) of
eq:supp-pl-opt-energy) on the product of spheres (hyperboloids for K < 0, planes for K = 0;
:mod:`numeric.patterns.energy_network`).  The rigid motion (three parameters, as the three
fixed spherical coordinates in eq:supp-pl-opt-energy) is fixed by keeping the apex ``y_{2,2}``
at its undeployed position and ``y_{1,2}`` on the undeployed geodesic (great circle, the
hyperboloid's section by a plane through the origin for K < 0, line for K = 0) through
``y_{2,2}`` and ``y_{1,2}``; the energy does not depend on it.

Riemannian Newton / SQP: each iteration works in tangent coordinates of the current point
(2 per vertex, minus the 3 gauge coordinates; the directions are orthonormal in the ambient
form ``<., .>`` of the network, which is positive definite on every tangent plane), with the
exact gradient and the sparse analytic Hessian of the Lagrangian ``E + lam (theta - target)``,
solves the KKT system with a sparse LU factorisation and retracts onto the surface along the
ray from the origin (:meth:`SpringNetwork.to_manifold`).  That retraction moves a point
``y + t u`` (``<u, u> = 1``) with acceleration ``-K y``, so the chart Hessian carries the
curvature term ``-K <u, u> y . dL/dY = -eps sqrt(|K|) n . dL/dY`` on its diagonal.  A full
step that does not decrease the l1 merit function is Levenberg-Marquardt damped.

Cost.  The sparsity pattern of the KKT matrix is fixed along a path, so it is computed once
(:meth:`KKTSolver.pattern`) and each assembly scatters new values into it.  A factorisation
is reused while it still contracts the residual like Newton's (chord steps): the tangent's
factorisation serves the first corrector steps of the next opening, and a new one is made only
when a reused step is refused.  The softest modes of the constrained Hessian (to leave a
branch at a fold) come from the same factorisation by shift-invert Lanczos
(:meth:`KKTSolver.soft_modes`), not from a dense eigensolver.
"""
from __future__ import annotations

import math

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from numeric.patterns.energy_constraint import wrap_angle

__all__ = ["KKTSolver", "REUSE_MIN_UNKNOWNS"]

#: chart unknowns (2 per vertex) from which factorisations are reused by default
REUSE_MIN_UNKNOWNS = 200


class KKTSolver:
    """KKT system and Newton corrector of a network with an opening constraint.

    ``network`` is a :class:`numeric.patterns.energy_network.SpringNetwork`, ``constraint`` an
    :class:`numeric.patterns.energy_constraint.OpeningConstraint` on it.
    """

    def __init__(self, network, constraint):
        self.network = network
        self.constraint = constraint
        self._pat = None
        #: largest residual ratio of an accepted chord step (reused factorisation)
        self.chord_rate = 0.2
        #: reuse factorisations (chord steps); off for small networks, where a factorisation
        #: costs less than the extra assembly a refused chord step wastes
        self.reuse = 2 * network.V >= REUSE_MIN_UNKNOWNS

    def pattern(self):
        """Fixed sparsity pattern of the KKT matrix (built once): COO -> CSC data map and the
        mask ``free`` of the non-gauge chart coordinates."""
        if self._pat is not None:
            return self._pat
        net, con = self.network, self.constraint
        V = net.V
        n = 2 * V + 1
        I, J = net.I, net.J
        ab = np.arange(2)
        rows, cols = [], []
        for a_, b_ in ((I, I), (J, J), (I, J), (J, I)):
            rows.append((2 * a_[:, None, None] + ab[None, :, None] + 0 * ab[None, None, :]).ravel())
            cols.append((2 * b_[:, None, None] + ab[None, None, :] + 0 * ab[None, :, None]).ravel())
        trip = np.array(con.triple)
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
        free[2 * con.x1] = free[2 * con.x1 + 1] = False
        free[2 * con.f2 + 1] = False
        self._pat = dict(n=n, inv=inv, nnz=len(uniq), indices=urows.astype(np.int32),
                         indptr=indptr.astype(np.int32), tv=tv, free=free)
        return self._pat

    # -- tangent chart -----------------------------------------------------------------
    def chart(self, Y):
        """Tangent directions D (V, 2, 3) of the chart coordinates at Y.

        Two tangent directions per vertex, orthonormal in the ambient form ``<., .>`` (for
        ``g = metric``: ``t1 = (g n) x aux``, ``t2 = (g n) x (g t1)``, both ``<n, .>``-orthogonal);
        the gauge coordinates have zero direction: both of the apex y_{2,2}, and the second
        of y_{1,2} (whose first direction is along the geodesic through y_{2,2}).
        """
        net = self.network
        x1, f2 = self.constraint.x1, self.constraint.f2
        g = net.metric
        n = net.normal(Y)
        aux = np.where(np.abs(n[:, [0]]) < 0.9, np.array([[1.0, 0, 0]]),
                          np.array([[0, 1.0, 0]]))
        t1 = np.cross(n * g, aux)
        t1 /= np.sqrt(net.inner(t1, t1))[:, None]
        t2 = np.cross(n * g, t1 * g)
        D = np.stack([t1, t2], axis=1)
        w = Y[x1] - Y[f2]
        w = w - net.eps * n[f2] * net.inner(n[f2], w)
        D[f2, 0] = w / np.sqrt(net.inner(w, w))
        D[f2, 1] = 0.0
        D[x1] = 0.0
        return D

    def retract(self, Y, D, dt):
        """Move along the chart coordinates dt (length 2V) and project onto the manifold."""
        Z = Y + np.einsum("va,vak->vk", dt.reshape(-1, 2), D)
        if self.network.K != 0:
            Z = self.network.to_manifold(Z)
        return Z

    # -- KKT system ----------------------------------------------------------------------
    def kkt(self, Y, lam, target, need_matrix=True):
        """Chart gradient of the Lagrangian E + lam*(theta - target), constraint gradient a,
        residual r and (optionally) the KKT matrix [[H, a], [a^T, 0]] (gauge rows = identity).
        """
        net, con = self.network, self.constraint
        D = self.chart(Y)
        pat = self.pattern()
        V = net.V
        d, l, f = net.springs(Y)
        gE = net.assemble(f)
        th, gth9, Hth9 = con.derivs(Y, order=2 if need_matrix else 1)
        trip = con.triple
        gth = np.zeros_like(Y)
        for k_, v in enumerate(trip):
            gth[v] += gth9[3 * k_:3 * k_ + 3]
        gL = gE + lam * gth
        g = np.einsum("vak,vk->va", D, gL).ravel()
        a = np.einsum("vak,vk->va", D, gth).ravel()
        r = wrap_angle(th - target)
        out = dict(D=D, g=g, a=a, r=r, theta=th, free=pat["free"])
        if not need_matrix:
            return out
        h = net.spring_hessians(d, l)
        DI, DJ = D[net.I], D[net.J]
        hDI = h @ DI.transpose(0, 2, 1)
        hDJ = h @ DJ.transpose(0, 2, 1)
        blocks = [DI @ hDI, DJ @ hDJ, -(DI @ hDJ), -(DJ @ hDI)]
        Dt = np.zeros((9, 6))
        for k_, v in enumerate(trip):
            Dt[3 * k_:3 * k_ + 3, 2 * k_:2 * k_ + 2] = D[v].T
        Ht = lam * (Dt.T @ Hth9 @ Dt)
        diag = np.zeros(2 * V)
        if net.K != 0:        # curvature term of the retraction (module docstring)
            nrm = net.normal(Y)
            diag -= net.eps * net.sK * np.repeat(np.einsum("vk,vk->v", nrm, gL), 2)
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
    @staticmethod
    def factor(A):
        """Sparse LU factorisation of a KKT matrix (SuperLU).  The matrix is symmetric, so
        the ordering is minimum degree on A^T + A and SuperLU's symmetric mode pivots on the
        diagonal when it is at least 1/100 of its column (otherwise off it: the constraint
        row has a zero diagonal); this keeps the fill of a symmetric factorisation, about a
        quarter less than with partial pivoting."""
        return spla.splu(A, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.01,
                         options=dict(SymmetricMode=True))

    def newton(self, Y, lam, target, maxit=12, gtol=None, ctol=None, descent=False, lu=None,
               max_factorizations=None):
        """Solve the KKT conditions at fixed theta = target; returns (Y, lam, info).

        Newton/SQP steps on the KKT system, globalised by Levenberg-Marquardt damping
        (``H + mu I`` on the free coordinates) when a full step increases the l1 merit
        function ``E + rho |theta - target|`` without reducing the first-order residual.
        ``descent=True`` accepts only merit decreases (used to leave an unstable branch) and
        refactorises at every step.

        Factorisations are reused (chord steps): after a step is accepted, the next one is
        first tried with the factorisation already in hand (``lu``: one of an earlier KKT
        matrix, e.g. the tangent's), kept when it reduces the residual by ``chord_rate``
        (0.2) or, while damped, the merit function; otherwise the matrix is assembled and
        factorised afresh.  The pattern of the matrix is fixed (:meth:`pattern`), so
        an assembly is a scatter of the new values.  ``max_factorizations``: give up after
        that many (None: no limit).

        ``info``: iterations, factorizations, stationarity (max norm of the chart gradient),
        converged, residual ``|theta - target|`` and state (the :meth:`kkt` dict at the
        solution, with its matrix).
        """
        net = self.network
        step_cap = 0.25 * float(np.min(net.l0))
        # round-off floors: coordinates are O(|y|) (the sphere radius), lengths O(l0)
        ymax = float(np.max(np.abs(net.Y0)))
        if gtol is None:
            gtol = max(1e-13, 32 * 2.2e-16 * float(np.max(net.k)) * ymax)
        if ctol is None:
            ctol = max(1e-14, 64 * 2.2e-16 * ymax / float(np.min(net.l0)))
        mu = 0.0
        free = self.pattern()["free"]
        Ifree = sp.diags(np.concatenate([free.astype(float), [0.0]])).tocsc()
        if not self.reuse:
            lu = None
        s = self.kkt(Y, lam, target, need_matrix=lu is None)
        res = float(np.max(np.abs(s["g"])))
        nfac = 0

        def trial(sol, s, res):
            dt, dlam = sol[:-1], sol[-1]
            big = float(np.max(np.abs(dt)))
            if big > step_cap:
                dt = dt * (step_cap / big)
                dlam = dlam * (step_cap / big)
            Yn = self.retract(Y, s["D"], dt)
            ln = lam + dlam
            sn = self.kkt(Yn, ln, target, need_matrix=False)
            resn = float(np.max(np.abs(sn["g"])))
            rho = 2 * max(abs(lam), abs(ln)) + 1e-12
            phi0 = E0 + rho * abs(s["r"])
            phin = net.energy(Yn) + rho * abs(sn["r"])
            ok_res = resn < 0.5 * res and (not descent or res < 1e-9)
            ok = ok_res or phin <= phi0 + 1e-15 * (1 + abs(phi0))
            return ok, Yn, ln, sn, resn, big, ok_res

        def done(it, conv, s):
            if "A" not in s:
                s = self.kkt(Y, lam, target)
            return Y, lam, dict(iterations=it, factorizations=nfac, stationarity=res,
                                converged=conv, residual=abs(s["r"]), state=s)

        for it in range(maxit + 1):
            if res <= gtol and abs(s["r"]) <= ctol:
                return done(it, True, s)
            if it == maxit:
                break
            E0 = net.energy(Y)
            rhs = np.concatenate([-s["g"], [-s["r"]]])
            accepted = False
            if lu is not None:                     # chord step: the factorisation in hand
                sol = lu.solve(rhs)
                if np.all(np.isfinite(sol)):
                    accepted, Yn, ln, sn, resn, big, _ = trial(sol, s, res)
                    # a chord step is kept when it contracts like Newton's (or, damped,
                    # descends); otherwise the matrix is refreshed
                    accepted = accepted and (resn <= self.chord_rate * res or mu > 0)
                if not accepted:
                    lu = None
            if not accepted:
                if "A" not in s:
                    s = self.kkt(Y, lam, target)
                for _attempt in range(10):
                    if max_factorizations is not None and nfac >= max_factorizations:
                        break
                    A = s["A"] if mu == 0 else (s["A"] + mu * Ifree).tocsc()
                    nfac += 1
                    try:
                        lu = self.factor(A)
                        sol = lu.solve(rhs)
                    except RuntimeError:
                        lu, sol = None, np.full(A.shape[0], np.nan)
                    if np.all(np.isfinite(sol)):
                        accepted, Yn, ln, sn, resn, big, _ = trial(sol, s, res)
                        if accepted:
                            break
                    mu = max(10 * mu, 1e-8 if lu is None else 1e-8 * float(np.max(net.k)))
                    lu = None
                if not accepted:
                    break
                mu = mu / 100 if mu > 1e-12 else 0.0
                if descent or not self.reuse:     # a descent takes Newton's own steps
                    lu = None
            Y, lam, s, res = Yn, ln, sn, resn
            # roundoff floor: a step far below the length scale with a tiny residual
            if big < 1e-14 * net.length_scale and res < 1e-10:
                return done(it + 1, abs(s["r"]) < 1e-12, s)
        return Y, lam, dict(iterations=maxit, factorizations=nfac, stationarity=res,
                            converged=False, residual=abs(s["r"]), state=None)

    def tangent(self, state):
        """d(chart coordinates, lambda)/d(theta target) from the KKT matrix of ``state``;
        the factorisation is kept in ``state["lu"]`` (for :meth:`soft_modes` and as the
        first chord matrix of the next corrector)."""
        lu = state.get("lu")
        if lu is None:
            lu = state["lu"] = self.factor(state["A"])
        rhs = np.zeros(state["m"] + 1)
        rhs[-1] = 1.0
        sol = lu.solve(rhs)
        return sol[:-1], sol[-1]

    def soft_modes(self, state, k=2):
        """The ``k`` eigenvalues of the constrained Hessian (the Hessian of the Lagrangian on
        the tangent space of the angle constraint, gauge removed) nearest 0, ascending, and
        their eigenvectors (chart coordinates, (2V, k)).

        Shift-invert without a new factorisation: the (1, 1) block of the inverse KKT matrix
        is the inverse of the constrained Hessian on that tangent space (and 0 along the
        constraint gradient), so ARPACK's largest-magnitude eigenvalues ``nu`` of
        ``x -> (A^-1 [x; 0])[:2V]`` on the free coordinates give ``1 / nu``.  Sparse: the
        cost is a few dozen triangular solves with ``state["lu"]``."""
        lu = state.get("lu")
        if lu is None:
            lu = state["lu"] = self.factor(state["A"])
        free = state["free"]
        m = state["m"]
        nf = int(free.sum())
        k = max(1, min(int(k), nf - 2))

        def op(x):
            v = np.zeros(m + 1)
            v[:m][free] = np.ravel(x)
            return lu.solve(v)[:m][free]

        L = spla.LinearOperator((nf, nf), matvec=op, dtype=float)
        nu, U = spla.eigsh(L, k=k, which="LM", v0=np.ones(nf) / math.sqrt(nf))
        mu = 1.0 / nu
        order = np.argsort(mu)
        V = np.zeros((m, k))
        V[free] = U[:, order]
        return mu[order], V
