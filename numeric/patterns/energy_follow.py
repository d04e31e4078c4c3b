"""Following the energy-minimising path from the undeployed state (SM Sec. VI.B).

The path starts at ``cos(omega) = -1`` (``Y`` = the undeployed pattern, ``E = 0``) and is
followed by continuation in the opening angle ``theta = pi - omega``: a predictor from the KKT
tangent (second order, from the previous tangent, on networks that reuse factorisations),
then Newton corrections (:class:`numeric.patterns.energy_kkt.KKTSolver`); a step is halved
when the corrector needs many iterations or fails, and doubled after an easy one.

Branch selection.  The compact states are degenerate: at ``cos(omega) = -1`` the gauge-fixed
Hessian has several zero modes besides the path (E grows like ``(pi - omega)^4`` along them),
so several minimising branches leave the undeployed state.  The first step (opening
``first_step = 0.1`` rad) is therefore started from the rigid-panel kinematic deployment
(``kinematic(cos_omega)``, for a tessellation its ``deploy``: hinge gaps averaged, moved into
the gauge), which selects the branch of the mechanism.  If the followed branch loses
stability (the lowest constrained Hessian eigenvalue reaches zero, seen for 12 x 12 shells)
the state is pushed along the softest mode and energy-descent Newton steps find the
neighbouring minimum: the path jumps, as a quasi-static minimisation would (``jumps`` lists
the cos(omega) of such jumps).
"""
from __future__ import annotations

import math

import numpy as np

from numeric.patterns.overlap import deepest_overlap

__all__ = ["ConvergenceError", "PathFollower"]


class ConvergenceError(RuntimeError, ValueError):
    """The continuation could not reach a requested cos(omega) (step size underflow).

    A ``RuntimeError`` and, like every error of the package's public functions, a
    ``ValueError``.
    """


class PathFollower:
    """Continuation along the energy path of a :class:`KKTSolver`.

    ``kinematic``: optional callable ``cos_omega -> corners (P, 4, 3)`` of the rigid-panel
    mechanism, used to select the branch off the degenerate compact state.
    """

    def __init__(self, solver, kinematic=None):
        self.solver = solver
        #: optional callable cos_omega -> deployed corners (P, 4, 3) of the rigid mechanism
        self.kinematic = kinematic
        #: opening angle (rad) of the first step, started from the kinematic deployment
        self.first_step = 0.1
        #: cos(omega) where the followed branch lost stability and the solver jumped
        self.jumps = []
        #: one dict per jump: where, the softest eigenvalues, the candidates, the choice
        self.jump_log = []
        #: opening (rad) beyond the last stable state at which an escape looks for minima
        self.escape_step = 0.02
        #: pushes tried by an escape, in order, until an admissible minimum is found:
        #: (mode index from the softest, amplitude in units of the shortest rest length)
        self.escape_pushes = ((0, 0.1),)

    # -- starting points from deployed corners -------------------------------------------
    def vertices_from_corners(self, corners):
        """Vertex positions from panel corners (P, 4, 3) of any rigid placement.

        Corners of one hinge group are averaged (a relaxed deployment has gaps at the
        disconnected hinges), the result is projected onto the manifold and moved rigidly
        into the gauge (apex at its undeployed position, y_{1,2} on the undeployed geodesic
        through the apex).  For K != 0 the rigid motion is ``L = F0 g F^T g`` with
        ``g = diag(metric)`` and the frames ``F = [a, b, (g a) x (g b)]``, ``a`` the unit
        normal at the apex and ``b`` the unit tangent towards y_{1,2}: ``F^T g F = g``, so
        ``L`` is a rotation (K > 0) or an orthochronous Lorentz transformation (K < 0)
        taking the frame of the placement to that of the undeployed pattern.
        """
        net, con = self.solver.network, self.solver.constraint
        x1, f2 = con.x1, con.f2
        c = np.asarray(corners, float).reshape(-1, 3)
        Y = np.zeros((net.V, 3))
        np.add.at(Y, net.corner_vertex.ravel(), c)
        Y /= np.bincount(net.corner_vertex.ravel(), minlength=net.V)[:, None]
        if net.K != 0:
            Y = net.to_manifold(Y)
            g = net.metric

            def frame(Z):
                a = net.normal(Z[[x1]])[0]
                b = Z[f2] - net.eps * net.inner(Z[f2], a) * a
                b /= np.sqrt(net.inner(b, b))
                return np.column_stack([a, b, np.cross(a * g, b * g)])

            F = frame(Y)
            Rm = frame(net.Y0) @ (g[:, None] * F.T * g[None, :])
            return Y @ Rm.T
        n = net.n0
        Y = Y - np.outer((Y - net.plane_point) @ n, n)

        def frame2(Z):
            e1 = Z[f2] - Z[x1]
            e1 -= (e1 @ n) * n
            e1 /= np.linalg.norm(e1)
            return np.column_stack([e1, np.cross(n, e1), n])

        Rm = frame2(net.Y0) @ frame2(Y).T
        return (Y - Y[x1]) @ Rm.T + net.Y0[x1]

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
        Yn, ln, inf = self.solver.newton(Yk, 0.0, theta, maxit=200)
        return (Yn, ln, inf, theta) if inf["converged"] else None

    def _escape(self, Y, lam, state, cur, tgt, direction=1.0):
        """Leave a branch that lost stability (fold or symmetry-breaking bifurcation).

        The softest mode of the constrained Hessian at the last stable state is found
        (sparse shift-invert, :meth:`KKTSolver.soft_modes`); the state is pushed along it
        (both signs) and energy-descent Newton steps find a minimum at a slightly larger
        opening (``escape_step``; ``direction=-1``: a smaller one, for a sweep back towards
        the undeployed state).  Branch preference: of the minima found, the admissible
        ones (no two panels interpenetrating, :func:`numeric.patterns.overlap.deepest_overlap`)
        are preferred, and among them the lowest energy.  The choice is recorded in
        ``jump_log`` (cos(omega) of the last stable state, its two softest eigenvalues, each
        candidate's energy and overlap, the index chosen).  Returns the chosen
        ``(Y, lam, info, theta)`` or None.
        """
        solver, net = self.solver, self.solver.network
        k = max(2, 1 + max(mode for mode, _ in self.escape_pushes))
        mu, V = solver.soft_modes(state, k=k)
        nxt = min(tgt, cur + self.escape_step) if direction > 0 else \
            max(tgt, cur - self.escape_step)
        found = []
        scale = float(np.min(net.l0))
        for mode, amp in self.escape_pushes:
            if found and any(not f[0] for f in found):
                break                       # an admissible minimum is in hand
            v = V[:, mode]
            for sgn in (1.0, -1.0):
                Yp = solver.retract(Y, state["D"], sgn * amp * scale * v / np.max(np.abs(v)))
                Yn, ln, inf = solver.newton(Yp, lam, nxt, maxit=300, descent=True)
                if inf["converged"]:
                    depth = deepest_overlap(Yn[net.corner_vertex], net.K)[0]
                    found.append((depth > 0, float(net.energy(Yn)), depth,
                                  (Yn, ln, inf, nxt), (mode, sgn * amp)))
        if not found:
            return None
        pick = min(range(len(found)), key=lambda i: found[i][:2])
        self.jump_log.append(dict(
            cos_omega=-math.cos(cur), to_cos_omega=-math.cos(nxt),
            soft_eigenvalues=[float(x) for x in mu[:2]],
            candidates=[dict(energy=e, overlap=float(d), mode=p[0], push=p[1])
                        for _, e, d, _, p in found],
            chosen=pick))
        return found[pick][3]

    def step(self, Y, lam, state, cur, tgt, h, prev, direction=1.0, max_halvings=30):
        """One continuation step from the state ``(Y, lam)`` at opening ``cur`` towards
        ``tgt`` (``direction`` +1: opening; -1: closing), trying ``h`` and halving it while
        the corrector fails (down to 1e-7 rad).  ``prev``: ``(theta, T, dls)`` of the previous
        step's tangent (second-order predictor) or None.  Returns ``(accepted, h, halvings,
        prev)``: ``accepted = (Y, lam, info, theta)`` or None, and this step's tangent as
        the next ``prev`` (None when nothing was accepted)."""
        solver = self.solver
        try:
            dts, dls = solver.tangent(state)
        except RuntimeError:      # singular KKT matrix: no first-order predictor
            dts, dls = np.zeros(2 * solver.network.V), 0.0
        T = np.einsum("va,vak->vk", dts.reshape(-1, 2), state["D"])
        halvings = 0
        for halvings in range(max_halvings):
            far = cur + direction * h
            nxt = tgt if direction * (tgt - far) <= 1e-12 else far
            Yp, lp = self._predict(Y, lam, T, dls, nxt - cur, cur, prev)
            Yn, ln, inf = self.correct(Yp, lp, nxt, state, small=h < 1e-3)
            if inf["converged"]:
                return (Yn, ln, inf, nxt), h, halvings, (cur, T, dls)
            h *= 0.5
            if h < 1e-7:
                break
        return None, h, halvings, None

    def _predict(self, Y, lam, T, dls, dth, cur, prev):
        """Predicted ``(Y, lam)`` a step ``dth`` on: the tangent ``(T, dls)`` (``T`` in 3D,
        (V, 3)), plus with factorisation reuse the second-order term from the previous
        step's tangent ``prev = (theta, T, dls)`` (a finite difference of the tangents),
        projected back onto the manifold."""
        net = self.solver.network
        Z = Y + dth * T
        lp = lam + dls * dth
        if prev is not None and self.solver.reuse and cur != prev[0]:
            w = 0.5 * dth * dth / (cur - prev[0])
            Z = Z + w * (T - prev[1])
            lp = lp + w * (dls - prev[2])
        if net.K != 0:
            Z = net.to_manifold(Z)
        return Z, lp

    def correct(self, Yp, lp, theta, state, small=False):
        """The corrector of one continuation step from the predicted ``(Yp, lp)`` at opening
        ``theta``; ``info["converged"]`` is False when the step must be shortened.  With
        factorisation reuse (``solver.reuse``) it starts from the tangent's factorisation
        and may make up to 3 new ones in 12 iterations (1 for a ``small`` step, whose
        predictor is close: near a fold, where steps are halved until the branch ends, a
        failure is then cheap); without, Newton must converge within
        6 iterations (a close predictor: the same branch)."""
        solver = self.solver
        if solver.reuse:
            return solver.newton(Yp, lp, theta, maxit=12, lu=state.get("lu"),
                                 max_factorizations=1 if small else 3)
        Yn, ln, inf = solver.newton(Yp, lp, theta, maxit=8)
        if inf["iterations"] > 6:
            inf = dict(inf, converged=False)
        return Yn, ln, inf

    def growth(self, info):
        """Factor for the next step after an accepted one: 2 after an easy correction (at
        most two new factorisations and 5 iterations with reuse; 3 Newton iterations
        without), else 1."""
        if self.solver.reuse:
            easy = info["factorizations"] <= 2 and info["iterations"] <= 5
        else:
            easy = info["iterations"] <= 3
        return 2.0 if easy else 1.0

    def follow(self, targets, max_halvings=30, progress=None):
        """Continuation from the undeployed state through the theta targets (ascending).

        The undeployed state is a degenerate (compact) state: its Hessian has several zero
        modes besides the path, so several energy-minimising branches leave it.  The first
        step off it (and any step where the continuation stalls) therefore starts Newton from
        the kinematic deployment when it is available (:meth:`kinematic_start`), which selects
        the branch of the rigid-panel mechanism; every other step is warm-started from the
        previous solution with the KKT tangent predictor (:meth:`step`).  ``progress(theta)``
        is called after every accepted continuation step.

        Yields ``(target, Y, lam, info)`` for each target.
        """
        solver = self.solver
        Y = solver.network.Y0.copy()
        lam = 0.0
        cur = 0.0
        self.jumps = []
        self.jump_log = []
        Y, lam, info = solver.newton(Y, lam, cur)
        if not info["converged"]:
            raise ConvergenceError("Newton failed at the undeployed state")
        state = info["state"]
        h = prev = None
        for tgt in targets:
            if tgt < cur - 1e-15:
                raise ValueError("cos(omega) values must be increasing from -1")
            while cur < tgt - 1e-15:
                if h is None:
                    h = 0.3          # first step off the degenerate compact state (radians)
                h = min(h, tgt - cur)
                accepted = None
                halvings = 0
                if cur == 0.0:
                    prev = None
                    # small first step: the relaxed deployment is close to the branch only
                    # near the compact state (its hinge gaps grow with the opening)
                    accepted = self._from_kinematic(min(tgt, self.first_step))
                if accepted is None:
                    accepted, h, halvings, prev = self.step(Y, lam, state, cur, tgt, h, prev,
                                                            max_halvings=max_halvings)
                if accepted is None:
                    prev = None
                    accepted = self._escape(Y, lam, state, cur, tgt)
                    if accepted is not None:
                        self.jumps.append(-math.cos(cur))
                        h = max(h, self.escape_step / 2)   # a new branch: steps regrow
                if accepted is None:
                    accepted = self._from_kinematic(tgt)
                if accepted is None:
                    raise ConvergenceError(f"continuation stalled at theta = {cur:.6g} "
                                           f"(cos(omega) = {-math.cos(cur):.6g})")
                Y, lam, info, cur = accepted
                state = info["state"]
                if halvings == 0 or not solver.reuse:   # after a refused step: hold h
                    h *= self.growth(info)
                if progress is not None:
                    progress(cur)
            yield tgt, Y, lam, info
