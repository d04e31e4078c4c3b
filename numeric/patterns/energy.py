"""Elastic energy along the deployment path (SM Sec. VI).

Two models, one entry point :func:`energy_path`:

``model="multispring"`` (eq:supp-sp-energy, eq:supp-pl-opt-energy)
    Every panel is six springs between its four corners (edges and diagonals) with rest
    length ``l0`` = the undeployed chord length and stiffness ``k = 1/l0``,
    ``E(Y) = sum_n (k_n / 2) (l_n(Y) - l0_n)^2``; hinge corners are shared vertices on the
    sphere ``|y| = 1/sqrt(K)`` (``K > 0``), on the upper sheet of the hyperboloid
    ``x^2 - y^2 - z^2 = 1/|K|`` in Minkowski space (``K < 0``) or in the plane (``K = 0``).
    Lengths are chords of the ambient space: Euclidean ``|y_i - y_j| = 2 sin(d/2)/sqrt(K)``
    on the sphere, Minkowski ``sqrt(-G(y_i - y_j, y_i - y_j)) = 2 sinh(d/2)/sqrt(-K)`` on the
    hyperboloid (``G = diag(1, -1, -1)``, ``d`` the geodesic distance), so E is continuous
    through ``K = 0`` from both sides; angles on the hyperboloid are measured with ``G``
    (:mod:`numeric.patterns.energy_network`).  For a given
    ``cos(omega)`` E is minimised subject to the kinematic constraint
    ``eta(y_{1,2}, y_{2,2}, y'_{3,2}) = cos(omega)`` (SM, definition of eta), imposed as the
    signed opening angle ``theta = pi - omega`` at the apex, with the rigid motion fixed by a
    gauge (apex fixed, ``y_{1,2}`` on its undeployed great circle).  The path is followed by
    continuation from the undeployed state ``cos(omega) = -1``.

``model="single-spring"`` (eq:cosc1hatsk)
    For 3 x 3 tessellations with ``K >= 0``: the closed form ``E_S(cos beta_1)`` of the
    single-spring model (:func:`numeric.slits.spring.single_spring_energy`).

The objects of the multispring model, one module each:

* :mod:`numeric.patterns.energy_network` -- :class:`SpringNetwork`: springs, E, gradient,
  analytic sparse Hessian (SM Sec. VI.B);
* :mod:`numeric.patterns.energy_constraint` -- :class:`OpeningConstraint`: the signed
  opening angle and its derivatives, the SM's :func:`eta`;
* :mod:`numeric.patterns.energy_kkt` -- :class:`KKTSolver`: tangent chart, KKT system,
  Riemannian Newton / SQP corrector;
* :mod:`numeric.patterns.energy_follow` -- :class:`PathFollower`: continuation, kinematic
  start (branch selection), escape from a branch that lost stability;
* :mod:`numeric.patterns.energy_polish` -- mpmath refinement of a state;
* :mod:`numeric.patterns.energy_records` -- :class:`EnergyRecord`,
  :class:`EnergyConfiguration`, :func:`energy_from_json`;
* :mod:`numeric.patterns.energy_inputs`, :mod:`numeric.patterns.energy_progress` -- argument
  checks and the progress bar.

:class:`SpringModel` composes the first four.  Precision: the path is computed in float64;
``dps`` (int) polishes the requested states with mpmath (residual in ``dps + guard`` digits,
float64 KKT factorisation as the approximate Jacobian, i.e. iterative refinement) and
returns mpmath energies.
"""
from __future__ import annotations

import math

import numpy as np

from numeric.patterns.energy_constraint import OpeningConstraint, eta
from numeric.patterns.energy_follow import ConvergenceError, PathFollower
from numeric.patterns.energy_inputs import (MAX_STATES, MODELS, check_model, check_state,
                                            check_tessellation_like, cos_value, cos_values,
                                            count, dps_arg, flag, number_as_float,
                                            polish_indices)
from numeric.patterns.energy_kkt import KKTSolver
from numeric.patterns.energy_network import SPRING_PAIRS, SpringNetwork
from numeric.patterns.energy_polish import polish_state
from numeric.patterns.energy_progress import path_progress
from numeric.patterns.energy_records import EnergyConfiguration, EnergyRecord, energy_from_json
from numeric.patterns.errors import DeploymentDomainError
from numeric.patterns.overlap import InadmissibleError, deepest_overlap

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
    "InadmissibleError",
    "MODELS",
    "MAX_STATES",
]


def _part_attr(part, name, doc, writable=False):
    """A property of SpringModel that reads (and writes) ``self.<part>.<name>``."""
    def get(self):
        return getattr(getattr(self, part), name)

    def put(self, value):
        setattr(getattr(self, part), name, value)

    return property(get, put if writable else None, doc=doc)


class SpringModel:
    """Multispring model of a tessellation given by plain arrays (eq:supp-sp-energy).

    Parameters
    ----------
    rest_corners : array (P, 4, 3)
        Undeployed corners of every panel, in order around the panel.  On the sphere of
        radius ``1/sqrt(K)`` centred at the origin for ``K > 0``; on the upper sheet of the
        hyperboloid ``x^2 - y^2 - z^2 = 1/|K|`` (Minkowski coordinates) for ``K < 0``; in one
        plane for ``K = 0``.
    hinges : iterable of tuples of ``(panel_index, corner_index)``
        Corners that are one vertex of the connected tessellation (they must coincide in
        the undeployed pattern).
    omega_triple : three ``(panel_index, corner_index)``
        The corners giving ``y_{1,2}, y_{2,2}, y'_{3,2}`` with
        ``cos(omega) = eta(y_{1,2}, y_{2,2}, y'_{3,2})``.
    K : finite real number
        Gaussian curvature.
    orientation : +1, -1 or None
        Sign of the opening; ``None`` derives it from the pattern (the apex moves towards
        the panels hinged at it).
    meta : dict, optional
        Extra fields for the JSON export (``M, N, side, panel_ids``).
    kinematic : callable, optional
        ``cos_omega -> corners (P, 4, 3)`` of the rigid-panel mechanism (branch selection).

    The parts: ``network`` (:class:`SpringNetwork`), ``constraint``
    (:class:`OpeningConstraint`), ``solver`` (:class:`KKTSolver`), ``follower``
    (:class:`PathFollower`); their attributes and methods are available on the model.
    """

    def __init__(self, rest_corners, hinges, omega_triple, K, orientation=None, meta=None,
                 kinematic=None):
        if meta is not None and not isinstance(meta, dict):
            raise ValueError(f"meta must be None or a dict, got {type(meta).__name__}")
        if kinematic is not None and not callable(kinematic):
            raise ValueError("kinematic must be None or a callable cos_omega -> corners")
        self.network = SpringNetwork(rest_corners, hinges, K)
        self.constraint = OpeningConstraint(self.network, omega_triple, orientation)
        self.solver = KKTSolver(self.network, self.constraint)
        self.follower = PathFollower(self.solver, kinematic)
        self.meta = dict(meta or {})

    # -- the parts' data ----------------------------------------------------------------
    K = _part_attr("network", "K", "Gaussian curvature.")
    sK = _part_attr("network", "sK", "sqrt(|K|).")
    metric = _part_attr("network", "metric", "Diagonal (eps, 1, 1) of the ambient form "
                        "(eps = +1 for K >= 0, -1 for K < 0).")
    P = _part_attr("network", "P", "Number of panels.")
    V = _part_attr("network", "V", "Number of vertices.")
    rest_corners = _part_attr("network", "rest_corners", "Undeployed corners (P, 4, 3).")
    corner_vertex = _part_attr("network", "corner_vertex", "Vertex of each corner (P, 4).")
    Y0 = _part_attr("network", "Y0", "Undeployed vertices (V, 3).")
    n0 = _part_attr("network", "n0", "Plane normal (K = 0; zeros otherwise).")
    plane_point = _part_attr("network", "plane_point", "A point of the plane (K = 0).")
    I = _part_attr("network", "I", "First vertex of every spring.")  # noqa: E741
    J = _part_attr("network", "J", "Second vertex of every spring.")
    l0 = _part_attr("network", "l0", "Rest lengths (chords).")
    k = _part_attr("network", "k", "Stiffnesses 1/l0.")
    energy_scale = _part_attr("network", "energy_scale", "sum k l0^2 / 2.")
    length_scale = _part_attr("network", "length_scale", "Size of the pattern.")
    f2 = _part_attr("constraint", "f2", "Vertex y_{1,2}.")
    x1 = _part_attr("constraint", "x1", "Vertex y_{2,2} (the apex).")
    f1 = _part_attr("constraint", "f1", "Vertex y'_{3,2}.")
    sigma = _part_attr("constraint", "sigma", "Sign of the opening.")
    kinematic = _part_attr("follower", "kinematic", "cos_omega -> corners, or None.", True)
    first_step = _part_attr("follower", "first_step", "Opening (rad) of the first step.", True)
    jumps = _part_attr("follower", "jumps", "cos(omega) where the path jumped branches.")
    jump_log = _part_attr("follower", "jump_log", "Per jump: where, the softest eigenvalues, "
                         "the candidate minima (energy, overlap) and the one chosen.")

    # -- the parts' methods ---------------------------------------------------------------
    def normal(self, Y):
        """Unit normals at the vertices (V, 3)."""
        return self.network.normal(Y)

    def energy(self, Y):
        """E(Y) of eq:supp-sp-energy (chord lengths of the ambient space), float64."""
        return self.network.energy(Y)

    def energy_grad(self, Y):
        """Coordinate gradient dE/dY, shape (V, 3)."""
        return self.network.energy_grad(Y)

    def energy_hess(self, Y):
        """Coordinate Hessian d2E/dY2 as a sparse (3V, 3V) matrix."""
        return self.network.energy_hess(Y)

    def theta(self, Y):
        """Signed opening angle pi - omega at the apex (0 in the undeployed pattern)."""
        return self.constraint.theta(Y)

    def eta(self, Y):
        """cos(omega) = eta(y_{1,2}, y_{2,2}, y'_{3,2}) as printed in the SM."""
        return self.constraint.eta(Y)

    def chart(self, Y):
        """Tangent directions D (V, 2, 3) of the chart coordinates (see KKTSolver.chart)."""
        return self.solver.chart(Y)

    def retract(self, Y, D, dt):
        """Move along the chart coordinates dt (length 2V) and project onto the manifold."""
        return self.solver.retract(Y, D, dt)

    def kkt(self, Y, lam, target, need_matrix=True):
        """Gradient, constraint and KKT matrix of the Lagrangian (see KKTSolver.kkt)."""
        return self.solver.kkt(Y, lam, target, need_matrix=need_matrix)

    def newton(self, Y, lam, target, maxit=12, gtol=None, ctol=None, descent=False):
        """Solve the KKT conditions at fixed theta = target (see KKTSolver.newton)."""
        return self.solver.newton(Y, lam, target, maxit=maxit, gtol=gtol, ctol=ctol,
                                  descent=descent)

    def tangent(self, state):
        """d(chart coordinates, lambda)/d(theta target) from the KKT matrix."""
        return self.solver.tangent(state)

    def vertices_from_corners(self, corners):
        """Vertex positions in the gauge from panel corners (see PathFollower)."""
        return self.follower.vertices_from_corners(corners)

    def kinematic_start(self, theta):
        """Starting point at opening theta from the kinematic deployment, or None."""
        return self.follower.kinematic_start(theta)

    def follow(self, targets, max_halvings=30, progress=None):
        """Continuation through the theta targets; yields (target, Y, lam, info)."""
        return self.follower.follow(targets, max_halvings=max_halvings, progress=progress)

    def polish(self, Y, lam, target, dps, iterations=12, cos_omega=None):
        """Refine a float64 state to ``dps`` digits (see energy_polish.polish_state)."""
        return polish_state(self.solver, Y, lam, target, dps, iterations=iterations,
                            cos_omega=cos_omega)

    # -- constructors ------------------------------------------------------------------
    @classmethod
    def from_tessellation(cls, tess, orientation=None):
        """Build from a :class:`numeric.patterns.pattern.Tessellation`.

        Uses the data contract documented in numeric.patterns.pattern: ``K, M, N, side,
        panel_ids``, ``corners()``, ``hinges()``, ``omega_triple()`` and (for the branch
        selection) ``deploy(cos_omega).corners``.
        """
        check_tessellation_like(tess)
        K = number_as_float(tess.K, "tess.K", "(-inf, inf)")
        meta = dict(K=K, M=count(tess.M, "tess.M", 1), N=count(tess.N, "tess.N", 1),
                    side=number_as_float(tess.side, "tess.side", "(0, inf)"))
        try:
            meta["panel_ids"] = [[int(v) for v in pid] for pid in tess.panel_ids]
            corners, hinges, triple = tess.corners(), tess.hinges(), tess.omega_triple()
        except (TypeError, AttributeError, IndexError, KeyError, OverflowError) as exc:
            raise ValueError(f"tess does not follow the Tessellation data contract: {exc}") \
                from None
        kin = None
        if callable(getattr(tess, "deploy", None)):
            def kin(c):
                try:
                    out = np.asarray(tess.deploy(c).corners, float)
                except (TypeError, AttributeError) as exc:
                    raise ValueError(f"tess.deploy({c}) does not give corners: {exc}") from None
                if out.shape != np.shape(corners) or not np.all(np.isfinite(out)):
                    raise ValueError(f"tess.deploy({c}).corners must be finite, of the shape "
                                     f"of tess.corners()")
                return out
        try:
            m = cls(corners, hinges, triple, K, orientation=orientation, meta=meta,
                    kinematic=kin)
        except ValueError as exc:
            raise ValueError(f"tess is not a valid pattern: {exc}") from None
        if len(meta["panel_ids"]) != m.P or any(len(pid) != 2 for pid in meta["panel_ids"]):
            raise ValueError(f"tess.panel_ids must list {m.P} (i, j) pairs, one per panel")
        return m


# ----------------------------------------------------------------------------------------
# Public entry points
# ----------------------------------------------------------------------------------------

def _as_model(obj):
    if isinstance(obj, SpringModel):
        return obj
    return SpringModel.from_tessellation(obj)


def _feasible_top(tess):
    """c_r of a Tessellation (None for a SpringModel or anything without a feasible range)."""
    fr = getattr(tess, "feasible_range", None)
    if not callable(fr) or isinstance(tess, SpringModel):
        return None
    return float(fr()[1])


def _range_note(tess, c):
    """Text naming the feasible range when the state ``c`` lies beyond it, else ''."""
    top = _feasible_top(tess)
    if top is None or not float(c) > top:
        return ""
    return (f"; cos_omega = {float(c)!r} lies beyond the feasible range [-1, c_r = {top!r}] "
            f"of this {tess.M} x {tess.N} pattern (no rigid-panel deployment exists there)")


def _inadmissible(tess, c, depth, pair, ids):
    who = "" if pair is None else f"panels {ids[pair[0]]} and {ids[pair[1]]} "
    return InadmissibleError(
        f"the energy-path state cos_omega = {float(c)!r} is not admissible: {who}"
        f"interpenetrate by a depth of {depth:.6g} (largest panel overlap)"
        + _range_note(tess, c))


def energy_path(tess, cos_omegas, model="multispring", dps=None, polish=None, progress=True,
                configurations=True, spectrum=0, admissible=False):
    """Energy along the deployment path from cos(omega) = -1 (SM Sec. VI).

    Parameters
    ----------
    tess : Tessellation or SpringModel
    cos_omegas : non-decreasing values in [-1, 1] (numbers by the package's input rule, or a
        comma-separated text in the safe grammar), or an int n in [1, MAX_STATES - 1]
        (n + 1 equally spaced values); at most ``MAX_STATES`` values.
    model : "multispring" (eq:supp-sp-energy) or "single-spring" (3 x 3, eq:cosc1hatsk)
    dps : None (float64) or an integer (Python or NumPy) in [1, 100000]; with an integer, the
        states listed in ``polish`` (indices into cos_omegas, default all) are refined with
        mpmath (exact input values keep all their digits) and the record's numbers are
        mpmath values.
    progress : True (default): a tqdm bar on stderr counting the states, with the estimated
        time remaining, shown only if the path takes more than 1 s; a callable(cos_omega)
        called after every continuation step instead; None or False: nothing.
    configurations : bool, store the deployed states (``record.configuration``).
    spectrum : int k >= 0; k > 0 stores the k lowest eigenvalues of the gauge-fixed Hessian
        of the Lagrangian (``record.extra["spectrum"]``) and of its restriction to the
        constraint tangent space (``record.extra["spectrum_constrained"]``), see
        :func:`hessian_spectrum`.
    admissible : bool; True raises :class:`InadmissibleError` (a ValueError) naming the
        state and the depth at the first state whose panels interpenetrate
        (``record.overlap > 0``; every record carries ``overlap``).

    Returns a list of :class:`EnergyRecord`, one per requested cos(omega).  Bad arguments
    raise ``ValueError`` naming the argument; a continuation that cannot reach a state
    raises :class:`ConvergenceError` (also a ValueError).  For a Tessellation, errors at
    states beyond its feasible range ``[-1, c_r]`` (``tess.feasible_range()``) name it.
    """
    model = check_model(model)
    dps = dps_arg(dps)
    cos_list, exact_list = cos_values(cos_omegas)
    polish = polish_indices(polish, len(cos_list))
    configurations = flag(configurations, "configurations")
    spectrum = count(spectrum, "spectrum", 0)
    admissible = flag(admissible, "admissible")
    if not (progress is None or callable(progress) or isinstance(progress, (bool, np.bool_))):
        raise ValueError(f"progress must be True, False, None or a callable f(cos_omega), "
                         f"got {progress!r}")
    if model == "single-spring":
        return _single_spring_path(tess, cos_list, exact_list, dps, admissible)
    m = _as_model(tess)
    targets = [math.pi - math.acos(c) for c in cos_list]
    update, bar = path_progress(progress, targets)
    try:
        return _multispring_path(m, cos_list, exact_list, targets, dps, polish, update, bar,
                                 configurations, spectrum, admissible, tess)
    except ConvergenceError as exc:
        note = _range_note(tess, max(cos_list))
        if not note:
            raise
        raise ConvergenceError(f"{exc}{note}") from None
    finally:
        if bar is not None:
            bar.close()


def _multispring_path(m, cos_list, exact_list, targets, dps, polish, update, bar,
                      configurations, spectrum, admissible, tess):
    out = []
    seen = 0
    ids = m.meta.get("panel_ids") or [[p, 0] for p in range(m.P)]
    for idx, (c, (tgt, Y, lam, info)) in enumerate(zip(cos_list, m.follow(targets,
                                                                          progress=update))):
        depth, pair = deepest_overlap(Y[m.corner_vertex], m.K)
        if admissible and depth > 0:
            raise _inadmissible(tess, c, depth, pair, ids)
        E = m.energy(Y)
        res = abs(m.eta(Y) - c)
        stat = info["stationarity"]
        lam_f = lam
        Ymp = None
        if dps is not None and (polish is None or idx in polish):
            Ymp, lam, pinfo = m.polish(Y, lam, tgt, dps, cos_omega=exact_list[idx])
            E, stat = pinfo["energy"], pinfo["stationarity"]
            res = pinfo["residual"]
        conf = EnergyConfiguration(m, Y.copy(), c, E, res, Ymp=Ymp, dps=dps) \
            if configurations else None
        extra = {}
        log = m.follower.jump_log
        if len(log) > seen:           # jumps since the previous record, with the choice
            extra["jumps"] = log[seen:]
            seen = len(log)
        if spectrum:      # float64, at the float state (lam_f: its multiplier)
            extra["spectrum"] = _spectrum(m, tgt, spectrum, Y, lam_f, False)
            extra["spectrum_constrained"] = _spectrum(m, tgt, spectrum, Y, lam_f, True)
        out.append(EnergyRecord(cos_omega=c, energy=E, constraint_residual=res,
                                stationarity=stat, configuration=conf, multiplier=lam,
                                iterations=info["iterations"], extra=extra, overlap=depth))
        if bar is not None:
            bar.state_done()
    return out


def _single_spring_path(tess, cos_list, exact_list, dps, admissible):
    from numeric.slits.spring import single_spring_energy

    if getattr(tess, "M", None) != 3 or getattr(tess, "N", None) != 3 \
            or not callable(getattr(tess, "slits", None)):
        raise ValueError("the single-spring model is defined for 3 x 3 tessellations "
                         "(tess must be a 3 x 3 Tessellation)")
    K = number_as_float(tess.K, "tess.K", "(-inf, inf)")
    if K < 0:
        raise ValueError(f"the single-spring model (eq:cosc1hatsk) is defined for K >= 0, "
                         f"got tess.K = {K!r}; use model='multispring' for K < 0")
    slits = tess.slits()
    out = []
    for c, ex in zip(cos_list, exact_list):
        E = single_spring_energy(slits, c if dps is None else ex, dps=dps)
        try:
            corners = tess.deploy(c).corners
        except DeploymentDomainError:
            corners = None
        except (AttributeError, TypeError) as exc:
            raise ValueError(f"tess.deploy({c}) does not give a configuration with corners: "
                             f"{exc}") from None
        depth, pair = (math.inf, None) if corners is None else \
            deepest_overlap(corners, K)
        if admissible and depth > 0:
            raise _inadmissible(tess, c, depth, pair, tess.panel_ids)
        out.append(EnergyRecord(cos_omega=c, energy=E, constraint_residual=0.0,
                                stationarity=0.0, configuration=None, overlap=depth))
    return out


def _spectrum(m, tgt, k, Y, lam, constrained):
    s = m.kkt(Y, lam, tgt)
    free = s["free"]
    H = s["H"].toarray()[np.ix_(free, free)]
    H = 0.5 * (H + H.T)
    if constrained:
        a = s["a"][free] / np.linalg.norm(s["a"][free])
        Q, _ = np.linalg.qr(np.column_stack([a, np.eye(len(a))]))
        Z = Q[:, 1:]
        H = Z.T @ H @ Z
    if not np.all(np.isfinite(H)):
        raise ValueError("state is degenerate: the Hessian at it is not finite")
    ev = np.linalg.eigvalsh(H)
    return ev[:k]


def hessian_spectrum(tess, cos_omega, k=6, constrained=False, state=None):
    """Lowest ``k`` eigenvalues of the gauge-fixed Hessian of the Lagrangian at a path state.

    ``tess``: Tessellation or SpringModel; ``cos_omega``: one number in [-1, 1]; ``k``: an
    integer >= 1 (at most the number of free coordinates are returned); ``constrained``:
    bool.  The state at ``cos_omega`` is found by continuation from cos(omega) = -1 (or
    passed as ``state=(Y, lam)``: vertices (V, 3) on the model's sphere / hyperboloid /
    plane and the multiplier).  The Hessian is taken in orthonormal tangent coordinates of
    the vertices with the three gauge coordinates removed (so rigid motions are not zero
    modes).
    ``constrained=False`` gives the Hessian of E alone (plus the multiplier term) on all
    free coordinates: a zero eigenvalue is an infinitesimal zero-energy mode; at a floppy
    (K = 0, parallelogram) state there is one, along the path.  ``constrained=True``
    restricts to the tangent space of the angle constraint.
    Returns a numpy array of eigenvalues (ascending).
    """
    c, _ = cos_value(cos_omega)
    k = count(k, "k", 1)
    constrained = flag(constrained, "constrained")
    m = _as_model(tess)
    tgt = math.pi - math.acos(c)
    if state is None:
        *_, (t_, Y, lam, info) = list(m.follow([tgt]))
    else:
        Y, lam = check_state(state, m.V)
        _check_on_manifold(m, Y)
    return _spectrum(m, tgt, k, Y, lam, constrained)


def _check_on_manifold(m, Y):
    scale = m.length_scale
    if m.K > 0:
        if not m.network.on_manifold(Y, 1e-6):
            raise ValueError("state[0] (vertices Y) must lie on the sphere |y| = 1/sqrt(K)")
    elif m.K < 0:
        if not m.network.on_manifold(Y, 1e-6):
            raise ValueError("state[0] (vertices Y) must lie on the upper sheet of the "
                             "hyperboloid x^2 - y^2 - z^2 = 1/|K|, x > 0")
    elif np.max(np.abs((Y - m.plane_point) @ m.n0)) > 1e-6 * scale:
        raise ValueError("state[0] (vertices Y) must lie in the plane of the pattern")
