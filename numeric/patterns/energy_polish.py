"""mpmath polish of a float64 state of the energy path (iterative refinement).

The residual of the KKT conditions of eq:supp-sp-energy under the opening constraint (chart
gradient of the Lagrangian ``E + lam (theta - target)`` and ``theta - target``) is evaluated
in mpmath at ``dps + guard`` digits in a private context
(:func:`numeric.input.precision.working`); the correction uses the float64 KKT factorisation at
the float solution as the approximate Jacobian.  The geometry is that of
:mod:`numeric.patterns.energy_network` for every sign of K: the ambient form
``<a, b> = eps a_0 b_0 + a_1 b_1 + a_2 b_2``, chord springs ``sqrt(<d, d>)``, the surface
``K <y, y> = 1``.
"""
from __future__ import annotations

import numpy as np
import scipy.sparse.linalg as spla

from numeric.input.precision import check_dps, result, to_ctx, working
from numeric.patterns.energy_constraint import grad_x, metric_sign, q_of, theta_parts

__all__ = ["polish_state"]


class _MpProblem:
    """The spring network and constraint rebuilt in the mpmath context ``ctx``."""

    def __init__(self, ctx, solver, Dm, freevars):
        net, con = solver.network, solver.constraint
        self.ctx, self.net, self.con = ctx, net, con
        self.Dm, self.freevars = Dm, freevars
        self.eps = metric_sign(net.K)
        self.parts = theta_parts(self.eps)
        mp = ctx.mpf
        self.sK = ctx.sqrt(abs(to_ctx(ctx, net.K)))
        self.n0 = [mp(float(c)) for c in net.n0]
        rest = [[mp(float(c)) for c in row] for row in net.Y0]
        if net.K != 0:
            for row in rest:
                self.to_manifold(row)
        self.l0 = []
        for i, j in zip(net.I, net.J):
            d = [rest[i][t] - rest[j][t] for t in range(3)]
            self.l0.append(ctx.sqrt(self.form(d, d)))

    def form(self, a, b):
        """The ambient form ``<a, b> = eps a_0 b_0 + a_1 b_1 + a_2 b_2`` (mp lists)."""
        return self.eps * a[0] * b[0] + a[1] * b[1] + a[2] * b[2]

    def to_manifold(self, row):
        """Scale a vertex (list of 3 mp numbers, in place) onto ``K <y, y> = 1`` along the
        ray from the origin (the row is near the surface: a polish correction)."""
        nr = self.ctx.sqrt(self.eps * self.form(row, row))
        row[:] = [c / (self.sK * nr) for c in row]

    def residual(self, Yq, lamq, tq):
        """(E, chart gradient of the Lagrangian on the free coordinates, theta - tq wrapped to
        (-pi, pi], the mp chart directions, theta) at mp vertices Yq and multiplier lamq."""
        ctx, net, con, parts = self.ctx, self.net, self.con, self.parts
        mp = ctx.mpf
        l0, sK, n0 = self.l0, self.sK, self.n0
        gE = [[mp(0)] * 3 for _ in range(net.V)]
        Eq = mp(0)
        g3 = (self.eps, 1, 1)
        for n_, (i, j) in enumerate(zip(net.I, net.J)):
            d = [Yq[i][t] - Yq[j][t] for t in range(3)]
            l = ctx.sqrt(self.form(d, d))
            dl = l - l0[n_]
            Eq += dl * dl / (2 * l0[n_])
            f = dl / (l0[n_] * l)
            for t in range(3):
                gE[i][t] += f * g3[t] * d[t]
                gE[j][t] -= f * g3[t] * d[t]
        x9 = Yq[con.x1] + Yq[con.f2] + Yq[con.f1]
        args = q_of(x9, sK, n0) + [mp(con.sigma)]
        S = parts["S"][0](*args)
        C = parts["C"][0](*args)
        gS = grad_x(parts["S"][1](*args), sK)
        gC = grad_x(parts["C"][1](*args), sK)
        D = S * S + C * C
        th = ctx.atan2(S, C)
        for k, v in enumerate(con.triple):
            for t in range(3):
                gE[v][t] += lamq * (C * gS[3 * k + t] - S * gC[3 * k + t]) / D
        # chart directions: float directions projected on the exact tangent plane
        g = []
        D3 = []
        for v, a_ in self.freevars:
            dq = [mp(float(c)) for c in self.Dm[v, a_]]
            if net.K != 0:
                nv = [c * sK for c in Yq[v]]
            else:
                nv = n0
            if v == con.f2:
                dq = [Yq[con.x1][t] - Yq[v][t] for t in range(3)]
            pr = self.eps * self.form(dq, nv)
            dq = [dq[t] - pr * nv[t] for t in range(3)]
            nd = ctx.sqrt(self.form(dq, dq))
            dq = [c / nd for c in dq]
            D3.append(dq)
            g.append(sum(dq[t] * gE[v][t] for t in range(3)))
        r = th - tq
        r = r - 2 * ctx.pi * ctx.nint(r / (2 * ctx.pi))
        return Eq, g, r, D3, th


def polish_state(solver, Y, lam, target, dps, iterations=12, cos_omega=None):
    """Refine a float64 solution ``(Y, lam)`` at opening ``target`` to ``dps`` digits.

    ``solver`` is the :class:`numeric.patterns.energy_kkt.KKTSolver` of the path.
    ``cos_omega`` (float, mpf or exact number), when given, replaces the float ``target``:
    the opening angle pi - acos(cos_omega) is then computed in mpmath, so the polished state
    satisfies eta = cos_omega to ``dps`` digits (a float target would be off by ~1e-16).

    Rest lengths are those of the given rest corners taken as exact.  At a degenerate
    (compact) state the float Jacobian is nearly singular and the refinement does not
    contract; then the best iterate is kept and the returned stationarity says how far it
    got.  Returns (mp vertex list, mp lambda, dict with energy, stationarity, residual
    ``|cos(theta) - cos(pi - omega)|`` and theta_residual as mpmath numbers of the global
    context).
    """
    check_dps(dps)
    net = solver.network
    s = solver.kkt(Y, lam, target)
    lu = spla.splu(s["A"])
    freevars = [(v, a_) for v in range(net.V) for a_ in range(2) if s["free"][2 * v + a_]]
    with working(dps) as ctx:
        mp = ctx.mpf
        prob = _MpProblem(ctx, solver, s["D"], freevars)
        Yq = [[mp(float(c)) for c in row] for row in Y]
        if net.K != 0:
            for row in Yq:
                prob.to_manifold(row)
        lamq = mp(float(lam))
        if cos_omega is None:
            tq = to_ctx(ctx, target)
        else:
            tq = ctx.pi - ctx.acos(to_ctx(ctx, cos_omega))

        best = None
        for _ in range(iterations):
            Eq, g, r, D3, th = prob.residual(Yq, lamq, tq)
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
            rhs = np.zeros(2 * net.V + 1)
            for k, (v, a_) in enumerate(freevars):
                rhs[2 * v + a_] = -float(g[k])
            rhs[-1] = -float(r)
            sol = lu.solve(rhs)
            for k, (v, a_) in enumerate(freevars):
                for t in range(3):
                    Yq[v][t] += mp(float(sol[2 * v + a_])) * D3[k][t]
            if net.K != 0:
                for v in set(v for v, _ in freevars):
                    prob.to_manifold(Yq[v])
            lamq += mp(float(sol[-1]))
        Eq, g, r, D3, th = prob.residual(Yq, lamq, tq)
        gmax = max(abs(c) for c in g) if g else mp(0)
        # |eta - cos(omega)| with eta = cos(pi - theta) on the manifold (as the float path)
        Yout = [[result(c, dps) for c in row] for row in Yq]
        return Yout, result(lamq, dps), dict(energy=result(Eq, dps),
                                             stationarity=result(gmax, dps),
                                             residual=result(abs(ctx.cos(th) - ctx.cos(tq)), dps),
                                             theta_residual=result(abs(r), dps))
