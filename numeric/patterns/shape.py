"""Inverse shape design (SM Sec. VII, eq:sp-opt-shape): a pattern on the spherical square whose
deployed shell at ``omega*`` has its rim on the circle ``x = lam0`` of the sphere.

``tess.design_shape(omega_star, circle=lam0)`` (:func:`design_shape`):

1. *Start* (SM): ``tess`` itself when it is compatible at ``omega*``, else the pattern moved
   there by :func:`design` (eq:supp-sp-opt-loop, boundary fixed), with a continuation in the
   side where the direct design fails (:mod:`numeric.patterns.shape_start`).
2. *Frame*: the deployed shell of the start (:func:`deploy`) is turned so that the plane
   fitted to its rim is ``x = const`` with the shell on the side of larger ``x`` (the SM's
   rotation ``R``; afterwards the frame is an unknown of the solver).
3. *Solve* (:mod:`numeric.patterns.shape_solve`): the undeployed vertices, the boundary
   parameters and the deployed points vary; great circles, rigid panels, the state
   ``omega*`` and every hinge stay exact (:mod:`numeric.patterns.shape_system`) while the rim
   is brought to the circle.
4. *Result*: the designed pattern is a :class:`Tessellation` held by its vertices
   (``Tessellation.from_vertices``); it is deployed again by the package's kinematics
   (:func:`deploy`, which knows nothing of the solver) and that configuration, turned into
   the circle's frame, is the one reported and audited (:func:`numeric.patterns.shape_audit.audit`).

The rim: every panel corner on the pattern's boundary (hinges, the square's corners, and both
corners at the end of a free cut).  ``max_circle_distance`` is the largest 3D distance from a
rim corner to the circle ``{x = lam, y^2 + z^2 = 1/K - lam^2}``.
"""
from __future__ import annotations

import math
import time

import numpy as np

from numeric.patterns.errors import DeploymentDomainError, DesignError, PatternError
from numeric.patterns.inputs import int_option, pattern_arg, progress_arg, real_arg, real_option
from numeric.patterns.placement import Configuration, deploy, feasible_top
from numeric.patterns.propagation import propagate
from numeric.patterns.progress import Progress
from numeric.patterns.shape_system import ShapeSystem
from numeric.patterns.shape_solve import solve_shape, solve_shape_scipy
from numeric.patterns.shape_start import compatible_start

__all__ = ["design_shape", "ShapeResult", "circle_distance", "rotate_configuration",
           "panel_area"]


class ShapeResult:
    """Outcome of :func:`design_shape`.

    ``tess`` (the designed pattern, held by its vertices), ``configuration`` (its deployed
    shell at omega*, in the frame where the target circle is ``x = lam``), ``lam``, ``lam0``,
    ``omega_star``, ``max_circle_distance``, ``constraint_residual`` (the larger of the
    largest hinge gap of ``configuration`` and the great-circle residual of ``tess``),
    ``hinge_gap``, ``great_circle_residual``, ``iterations``, ``seconds``, ``message``,
    ``start`` (the compatible start pattern), ``audit`` (the dict of
    :func:`numeric.patterns.shape_audit.audit`), ``success``, ``area_ratio`` (S_dome / S_square:
    the cap ``x >= lam0`` over the area of the pattern's panels, main text ``area.dome``).
    """

    def __init__(self, **kw):
        self.__dict__.update(kw)

    def summary(self):
        """The figures of the design as a plain dict (JSON-ready)."""
        kb, kd = self.tess.cut_ratios()
        return {"omega_star": self.omega_star, "lam0": self.lam0, "lam": self.lam,
                "max_circle_distance": self.max_circle_distance,
                "constraint_residual": self.constraint_residual, "hinge_gap": self.hinge_gap,
                "great_circle_residual": self.great_circle_residual,
                "cut_ratio_range": [float(min(kb.min(), kd.min())),
                                    float(max(kb.max(), kd.max()))],
                "area_ratio": self.area_ratio,
                "start_cut_ratio_range": [float(min(a.min() for a in self.start.cut_ratios())),
                                          float(max(a.max() for a in self.start.cut_ratios()))],
                "iterations": self.iterations, "seconds": self.seconds,
                "success": self.success, "message": self.message,
                "audit": {k: v for k, v in self.audit.items()}}

    def __repr__(self):
        return (f"ShapeResult(lam={self.lam}, max_circle_distance="
                f"{self.max_circle_distance:.3e}, constraint_residual="
                f"{self.constraint_residual:.2e}, success={self.success})")


def circle_distance(points, lam, K=1.0):
    """Largest 3D distance of ``points`` (n, 3) to the circle ``x = lam`` of the sphere of
    radius ``1/sqrt(K)`` centred at the origin."""
    from numeric.patterns.shape_audit import corners_arg

    P = corners_arg(points, "points", (None, 3))
    K = real_arg(K, "K", "(0, inf)")
    lam = real_arg(lam, "lam", "[-1/sqrt(K), 1/sqrt(K)]")
    if not K > 0:
        raise ValueError(f"K must be > 0, got {K!r}")
    rho0 = math.sqrt(max(1.0 / K - lam * lam, 0.0))
    rho = np.hypot(P[:, 1], P[:, 2])
    return float(np.max(np.hypot(P[:, 0] - lam, rho - rho0)))


def panel_area(corners, K=1.0):
    """Total area of spherical quadrilaterals ``corners`` (P, 4, 3) on the sphere of radius
    ``1/sqrt(K)`` (each split into two triangles; Van Oosterom-Strackee excess)."""
    from numeric.patterns.shape_audit import corners_arg

    K = real_arg(K, "K", "(0, inf)")
    if not K > 0:
        raise ValueError(f"K must be > 0, got {K!r}")
    R = 1 / math.sqrt(K)
    C = corners_arg(corners) / R
    total = 0.0
    for a, b, c in ((0, 1, 2), (0, 2, 3)):
        A, B, D = C[:, a], C[:, b], C[:, c]
        num = np.abs(np.einsum("ij,ij->i", A, np.cross(B, D)))
        den = 1 + np.einsum("ij,ij->i", A, B) + np.einsum("ij,ij->i", B, D) + \
            np.einsum("ij,ij->i", D, A)
        total += float(np.sum(2 * np.arctan2(num, den)))
    return total * R * R


def rotate_configuration(cfg, R):
    """The float configuration ``cfg`` turned by the rotation matrix ``R`` (a new object)."""
    R = np.asarray(R, dtype=float)
    return Configuration(cfg.tess, cfg.cos_omega, None, cfg.angles,
                         [R @ np.asarray(T, dtype=float) for T in cfg.transforms],
                         cfg.corners @ R.T, cfg.residuals, cfg.disconnected)


def _kabsch(A, B):
    """Rotation R minimising |R A_i - B_i| (rows are points)."""
    U, _, Vt = np.linalg.svd(A.T @ B)
    D = np.diag([1.0, 1.0, np.sign(np.linalg.det(Vt.T @ U.T))])
    return Vt.T @ D @ U.T


def _frame(Y, rim):
    """Rotation turning the plane fitted to the rim points to ``x = const``, shell at +x."""
    P = Y[rim]
    cen = P.mean(axis=0)
    nrm = np.linalg.svd(P - cen)[2][2]
    if Y.mean(axis=0) @ nrm < cen @ nrm:
        nrm = -nrm
    ex = np.array([1.0, 0.0, 0.0])
    v = np.cross(nrm, ex)
    s, c = np.linalg.norm(v), float(nrm @ ex)
    if s < 1e-15:
        return np.eye(3) if c > 0 else np.diag([-1.0, -1.0, 1.0])
    k = v / s
    Kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + s * Kx + (1 - c) * Kx @ Kx


def _options(omega_star, circle, min_spacing, maxiter, tol, progress, method, kbounds):
    if not isinstance(method, str) or method not in ("trust-constr", "lm"):
        raise DesignError(f"method must be 'trust-constr' or 'lm', got {method!r}"[:200])
    if isinstance(kbounds, (str, bytes)) or not hasattr(kbounds, "__len__") or \
            len(kbounds) != 2:
        raise DesignError(f"kbounds must be a pair (lo, hi) with 0 < lo < hi < 1, got "
                          f"{kbounds!r}"[:200])
    klo = real_arg(kbounds[0], "kbounds[0]", "(0, 1)", DesignError)
    khi = real_arg(kbounds[1], "kbounds[1]", "(0, 1)", DesignError)
    if not 0 < klo < khi < 1:
        raise DesignError(f"kbounds must satisfy 0 < lo < hi < 1, got ({klo!r}, {khi!r})")
    w = real_arg(omega_star, "omega_star", "(0, pi)", DesignError)
    if not 0 < w < math.pi:
        raise DesignError(f"omega_star must be an angle in radians in (0, pi), got {w!r}")
    lam = real_arg(circle, "circle", "(-1/sqrt(K), 1/sqrt(K))", DesignError)
    min_spacing = real_option(min_spacing, "min_spacing", 1e-6, 1.0, DesignError)
    maxiter = int_option(maxiter, "maxiter", 1, 100000, DesignError)
    tol = real_option(tol, "tol", 1e-15, 1.0, DesignError, open_lo=False)
    return (w, lam, min_spacing, maxiter, tol, progress_arg(progress, error=DesignError),
            (klo, khi))


def design_shape(tess, omega_star, circle=-0.2, min_spacing=0.3, maxiter=None, tol=1e-8,
                 progress=False, raise_on_failure=True, method="lm",
                 kbounds=(0.05, 0.95), void_min=1e-3, range_margin=0.02):
    """Pattern whose deployed rim at ``omega_star`` lies on the circle ``x = circle``
    (eq:sp-opt-shape; module docstring).

    ``omega_star``: the angle in radians in (0, pi) (e.g. ``0.6*math.pi``); ``circle``: lam0
    with ``|lam0| sqrt(K) < 1``; ``min_spacing`` in (0, 1]: consecutive boundary parameters
    stay at least ``min_spacing / N`` apart (uniform: ``1/N``); ``maxiter`` 1..100000;
    ``tol``: required ``max_circle_distance`` (a length); ``progress=True``: bar on stderr;
    ``method``: "lm" (default; the Levenberg-Marquardt SQP of
    :mod:`numeric.patterns.shape_solve`, ``maxiter`` default 300, every accepted step checked
    against the package's kinematic deployment) or "trust-constr" (scipy, default 3000
    iterations; its iterates are not checked, so it may end on another branch of the
    deployment, which the result's ``hinge_gap`` and audit then show);
    ``kbounds``: the cut ratios stay in ``(lo, hi)``; ``void_min`` (>= 0, or None): every
    deployed void stays convex with ``det[y_prev, y_v, y_next] >= void_min`` at its four
    corners (unit sphere; the sine of the corner's angle times the lengths of its two sides,
    :meth:`ShapeSystem.void_jacobian`: it keeps every void angle off 0 and pi and small voids
    from closing; ``lm`` only); ``range_margin`` in [0, 1):
    every accepted step keeps the pattern deployable
    to ``cos(omega*) + range_margin`` (at most half the start's own room), so that omega* is
    not at the end of the feasible range, where the kinematics folds (``lm`` only).
    Needs K > 0 and M, N >= 3.  Returns a :class:`ShapeResult`.  Raises :class:`DesignError`
    (a ValueError) for bad arguments, when the start cannot be made compatible at omega*,
    or when the rim stays farther than ``tol`` from the circle (``raise_on_failure=True``;
    the message gives the distance and the residuals, ``err.result`` the best design found).
    """
    pattern_arg(tess, error=DesignError)
    if maxiter is None:
        maxiter = 3000 if method == "trust-constr" else 300
    w, lam0, min_spacing, maxiter, tol, progress, kbounds = _options(
        omega_star, circle, min_spacing, maxiter, tol, progress, method, kbounds)
    if void_min is not None:
        void_min = real_option(void_min, "void_min", 0.0, 0.5, DesignError, open_lo=False)
    range_margin = real_option(range_margin, "range_margin", 0.0, 0.999, DesignError,
                               open_lo=False)
    K = float(tess.K)
    if not K > 0:
        raise DesignError(f"design_shape needs a sphere (K > 0), got K = {K!r}")
    if not abs(lam0) * math.sqrt(K) < 1:
        raise DesignError(f"circle must satisfy |circle| * sqrt(K) < 1 (a circle of the "
                          f"sphere), got {lam0!r}")
    if tess.M < 3 or tess.N < 3:
        raise DesignError("design_shape needs M, N >= 3 (strips have no loop to close)")
    t0 = time.perf_counter()
    cs = math.cos(w)
    rk = math.sqrt(K)
    with Progress(progress, f"shape {tess.M}x{tess.N}") as bar:
        bar.postfix("start: compatible at omega*")
        start = compatible_start(tess, cs, bar)
        cfg = deploy(start, cs)
        system = ShapeSystem(start, cs)
        Y = np.zeros((system.npts, 3))
        Y[system.slot_point] = cfg.corners.reshape(-1, 3) * rk
        Y = Y @ _frame(Y, system.rim).T
        z0 = np.concatenate([system.pattern_vector(start.G, start.t_boundary), Y.reshape(-1)])
        beyond = None
        if range_margin > 0:
            room = feasible_top(start) - cs
            beyond = cs + min(range_margin, 0.5 * room) if room > 0 else None
        if method == "lm":
            out = solve_shape(system, z0, lam0 * rk, min_spacing=min_spacing, maxiter=maxiter,
                              tol=tol * rk / 10, bar=bar, kbounds=kbounds, void_min=void_min,
                              accept=lambda z: _kinematic(start, system, z, cs,
                                                          beyond=beyond) is not None)
        else:
            out = solve_shape_scipy(system, z0, lam0 * rk, min_spacing=min_spacing,
                                    maxiter=maxiter, tol=tol * rk / 10, bar=bar,
                                    kbounds=kbounds)
    result = _result(start, system, out, w, lam0, tol, time.perf_counter() - t0)
    if raise_on_failure and not result.success:
        err = DesignError(
            f"the rim did not reach the circle x = {lam0!r}: max_circle_distance "
            f"{result.max_circle_distance:.3e} > tol {tol:.1e} after {result.iterations} "
            f"iterations ({result.message}); hinge gap {result.hinge_gap:.1e}, great-circle "
            f"residual {result.great_circle_residual:.1e}; the best design is err.result")
        err.result = result
        raise err
    return result


def _pattern_of(start, system, z):
    X = system.undeployed(z)[0]
    G = X[:, 1:] / X[:, :1] / system.rk              # gnomonic chart (module geodesic)
    return type(start).from_vertices(start.M, start.N, start.side, start.K, G,
                                      system.t_boundary(z))


def _kinematic(start, system, z, cs, tol=1e-9, beyond=None):
    """The package's own deployment of the pattern of ``z`` when it is the solver's shell
    (largest hinge gap at most ``tol`` times the side: the same branch) and, with ``beyond``,
    the pattern still deploys to cos(omega) = ``beyond`` (omega* inside its feasible range),
    else None."""
    try:
        tess = _pattern_of(start, system, z)
        cfg = deploy(tess, cs)
        if beyond is not None:
            propagate(tess, beyond)
    except (PatternError, DeploymentDomainError):
        return None
    return (tess, cfg) if float(cfg.max_residual) <= tol * float(start.side) else None


def _result(start, system, out, w, lam0, tol, seconds):
    from numeric.patterns.shape_audit import audit

    z = out["z"]
    rk = system.rk
    try:
        tess = _pattern_of(start, system, z)
    except PatternError as exc:
        raise DesignError(f"the designed vertices do not form a pattern: {exc}") from None
    cs = math.cos(w)
    try:
        cfg = deploy(tess, cs)
    except DeploymentDomainError as exc:
        raise DesignError(f"the designed pattern does not reach omega*: {exc}") from None
    Y = system.split(z)[2] / rk
    R = _kabsch(cfg.corners.reshape(-1, 3), Y[system.slot_point])
    cfg = rotate_configuration(cfg, R)
    rim_corners = cfg.corners.reshape(-1, 3)[_rim_slots(system)]
    dist = circle_distance(rim_corners, lam0, float(start.K))
    gap = float(cfg.max_residual)
    gc = float(tess.great_circle_residual()) / rk
    rep = audit(tess.corners(), cfg.corners, tess.hinges(), float(start.K), lam0)
    K = float(start.K)
    r = 1 / math.sqrt(K)
    area_ratio = 2 * math.pi * r * (r - lam0) / panel_area(tess.corners(), K)
    return ShapeResult(area_ratio=area_ratio, tess=tess, configuration=cfg, lam=lam0, lam0=lam0, omega_star=w,
                       max_circle_distance=dist, constraint_residual=max(gap, gc),
                       hinge_gap=gap, great_circle_residual=gc,
                       iterations=out["iterations"], seconds=seconds, message=out["message"],
                       start=start, audit=rep, success=bool(dist <= tol))


def _rim_slots(system):
    """Corner slots (panel * 4 + corner) whose point is on the rim."""
    on_rim = np.zeros(system.npts, bool)
    on_rim[system.rim] = True
    return np.where(on_rim[system.slot_point])[0]
