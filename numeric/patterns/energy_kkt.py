"""The constrained minimisation at one opening: tangent chart, KKT system, Newton corrector.

Minimise E(Y) of eq:supp-sp-energy subject to ``theta(Y) = target`` (the constraint of
:mod:`numeric.patterns.energy_constraint`, equivalent to eta = cos(omega) of
eq:supp-pl-opt-energy) on the product of spheres (planes).  The rigid motion (three
parameters, as the three fixed spherical coordinates in eq:supp-pl-opt-energy) is fixed by
keeping the apex ``y_{2,2}`` at its undeployed position and ``y_{1,2}`` on the undeployed great
circle (line for K = 0) through ``y_{2,2}`` and ``y_{1,2}``; the energy does not depend on it.

Riemannian Newton / SQP: each iteration works in tangent coordinates of the current point
(2 per vertex, minus the 3 gauge coordinates), with the exact gradient and the sparse
analytic Hessian of the Lagrangian ``E + lam (theta - target)``, solves the KKT system with a
sparse LU factorisation and retracts onto the sphere by normalisation.  A full step that does
not decrease the l1 merit function is Levenberg-Marquardt damped.
"""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from numeric.patterns.energy_constraint import wrap_angle

__all__ = ["KKTSolver"]


class KKTSolver:
    """KKT system and Newton corrector of a network with an opening constraint.

    ``network`` is a :class:`numeric.patterns.energy_network.SpringNetwork`, ``constraint`` an
    :class:`numeric.patterns.energy_constraint.OpeningConstraint` on it.
    """

    def __init__(self, network, constraint):
        self.network = network
        self.constraint = constraint
        self._pat = None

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

        Two orthonormal tangent directions per vertex; the gauge coordinates have zero
        direction: both of the apex y_{2,2}, and the second of y_{1,2} (whose first direction
        is along the great circle / line through y_{2,2}).
        """
        x1, f2 = self.constraint.x1, self.constraint.f2
        n = self.network.normal(Y)
        aux = np.where(np.abs(n[:, [0]]) < 0.9, np.array([[1.0, 0, 0]]),
                          np.array([[0, 1.0, 0]]))
        t1 = np.cross(n, aux)
        t1 /= np.linalg.norm(t1, axis=1)[:, None]
        t2 = np.cross(n, t1)
        D = np.stack([t1, t2], axis=1)
        w = Y[x1] - Y[f2]
        w = w - n[f2] * (n[f2] @ w)
        D[f2, 0] = w / np.linalg.norm(w)
        D[f2, 1] = 0.0
        D[x1] = 0.0
        return D

    def retract(self, Y, D, dt):
        """Move along the chart coordinates dt (length 2V) and project onto the manifold."""
        Z = Y + np.einsum("va,vak->vk", dt.reshape(-1, 2), D)
        if self.network.K > 0:
            Z *= (1.0 / self.network.sK / np.linalg.norm(Z, axis=1))[:, None]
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
        if net.K > 0:
            nrm = net.normal(Y)
            diag -= net.sK * np.repeat(np.einsum("vk,vk->v", nrm, gL), 2)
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
        ``info``: iterations, stationarity (max norm of the chart gradient), converged,
        residual ``|theta - target|`` and state (the :meth:`kkt` dict at the solution).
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
        s = self.kkt(Y, lam, target)
        res = float(np.max(np.abs(s["g"])))
        for it in range(maxit + 1):
            if res <= gtol and abs(s["r"]) <= ctol:
                return Y, lam, dict(iterations=it, stationarity=res, converged=True,
                                    residual=abs(s["r"]), state=s)
            if it == maxit:
                break
            E0 = net.energy(Y)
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
                phin = net.energy(Yn) + rho * abs(sn["r"])
                ok_res = resn < 0.5 * res and (not descent or res < 1e-9)
                if ok_res or phin <= phi0 + 1e-15 * (1 + abs(phi0)):
                    accepted = True
                    break
                mu = max(10 * mu, 1e-8 * float(np.max(net.k)))
            if not accepted:
                break
            mu = mu / 100 if mu > 1e-12 else 0.0
            Y, lam, s, res = Yn, ln, sn, resn
            # roundoff floor: a step far below the length scale with a tiny residual
            if big < 1e-14 * net.length_scale and res < 1e-10:
                return Y, lam, dict(iterations=it + 1, stationarity=res,
                                    converged=abs(s["r"]) < 1e-12, residual=abs(s["r"]), state=s)
        return Y, lam, dict(iterations=maxit, stationarity=res, converged=False,
                            residual=abs(s["r"]), state=None)

    def tangent(self, state):
        """d(chart coordinates, lambda)/d(theta target) from the KKT matrix of ``state``."""
        lu = spla.splu(state["A"], permc_spec="MMD_AT_PLUS_A")
        rhs = np.zeros(state["m"] + 1)
        rhs[-1] = 1.0
        sol = lu.solve(rhs)
        return sol[:-1], sol[-1]
