"""Zero-energy transitions of rigid panels with spherical joints (SM Sec. VIII, out-of-surface
motion).

With revolute hinges (rotation about the radial direction only) a compatible tessellation is
bistable: every panel stays on the sphere and the relaxed deployment closes only at the two
compatible states (Theorem 1, eq:supp-sp-comp), so the transition costs elastic energy.  SM
Sec. VIII replaces some hinges by spherical (ball) joints, which let panels leave the surface,
so that the transition can run through configurations in which every joint is closed: a
zero-energy path.  This module constructs such a path and searches for the fewest spherical
joints that permit one.

The path (:func:`zero_energy_path`)
-----------------------------------
Each panel ``p`` is a rigid body: its undeployed corners ``x`` (``tess.corners()``) move to
``R_p (x - c_p) + s_p`` (``c_p`` the undeployed centroid).  A joint at a hinge of panels
``a, b`` with undeployed hinge point ``h`` is closed when

* both images of ``h`` coincide (3 equations), and for a *revolute* joint also
* the hinge axis, the radial direction ``n = h / |h|`` of the undeployed pattern (the plane
  normal for K = 0) carried by either panel, agrees: ``R_a n = R_b n`` (2 equations).

The path parameter is ``omega`` from ``pi`` (the undeployed state, cos(omega) = -1) to the
compatible ``omega*``, ``steps`` equal steps in ``omega``.  At each ``omega`` the reference is
the relaxed deployment ``tess.deploy(cos(omega))`` (panels on the sphere, gaps at the
disconnected hinges, eq:supp-sp-comp); the path point is the closed configuration nearest to
it (least squares in the corners, panel ``P[1,1]`` kept where the reference has it), found by
Gauss-Newton with the joint equations as constraints (null-space step), continued from the
previous point.  Both ends have zero gaps, so there the path is the reference itself.  A step
is accepted when it closes every joint to ``tol``, two half steps end at the same configuration
and the half-way point lies near the chord of the step (no jump to another branch of closed
configurations); else it is halved, up to ``max_halvings`` times.  The path *exists* (for this
construction) when every step is accepted and the last point is the compatible state;
otherwise ``reason`` says where and why it stopped: the joints stay open (no closed
configuration near the reference), the nearest closed configuration jumps (the branch followed
folds back), or the branch followed ends elsewhere (with revolute hinges it stays at the
undeployed state).

The out-of-surface distance of a panel is the largest distance of its corners from the surface
of the pattern: ``| |y| - 1/sqrt(K) |`` (K > 0), ``|y_z|`` (K = 0, the plane z = 0).  Panels
joined to ``P[1,1]`` by a chain of revolute hinges stay on the sphere (each revolute axis then
passes through the centre), so only panels behind a spherical joint leave the surface.

The search (:func:`spherical_joints_for_transition`)
----------------------------------------------------
Subsets of hinges made spherical are tried in order of size.  A panel held by exactly two
spherical joints can always spin about the line through them (a bar between the two points);
a subset whose first-order mobility (:func:`numeric.patterns.mobility.mobility_of`) at the
compatible state, less these spins, is zero cannot work (that state is then rigid up to spins,
an isolated configuration that no path reaches) and is not tried further; the others are tried
with :func:`zero_energy_path`.  A superset of a working
set works too (every closed configuration stays closed when a revolute joint is relaxed), so
the first size with a working set is the minimum.  Small patterns (at most ``exact_hinges``
hinges, the 3 x 3 has 12) are enumerated completely; for larger ones the sizes are enumerated
within a budget (a lower bound) and a greedy pass gives an upper bound: starting from every
hinge spherical, hinges are made revolute again one at a time, those whose two panels turn
least against each other along the all-spherical path first, as long as a path remains.
"""
from __future__ import annotations

import itertools
import math

import numpy as np

from numeric.patterns.inputs import int_option, pattern_arg, progress_arg, real_arg, real_option
from numeric.patterns.mobility import joint_kinds, mobility_of
from numeric.patterns.progress import Progress

__all__ = ["ZeroEnergyPath", "JointSearch", "zero_energy_path",
           "spherical_joints_for_transition", "out_of_surface_distance"]

#: the largest rotation (radians) of one panel in one Gauss-Newton step
_MAX_TURN = 0.3


def _skew(v):
    """``[v]_x`` for an array of vectors (..., 3): ``[v]_x w = v x w``."""
    z = np.zeros(v.shape[:-1])
    return np.stack([np.stack([z, -v[..., 2], v[..., 1]], -1),
                     np.stack([v[..., 2], z, -v[..., 0]], -1),
                     np.stack([-v[..., 1], v[..., 0], z], -1)], -2)


def _exp(w):
    """Rotation matrices exp([w]_x) of rotation vectors w (n, 3) (Rodrigues)."""
    th = np.linalg.norm(w, axis=1)
    k = np.where(th[:, None] > 0, w / np.where(th > 0, th, 1.0)[:, None], 0.0)
    Kx = _skew(k)
    return np.eye(3) + np.sin(th)[:, None, None] * Kx + \
        (1 - np.cos(th))[:, None, None] * (Kx @ Kx)


def _kabsch(local, Y):
    """Rotation R (P, 3, 3) and centroid s (P, 3) with ``R local + s`` closest to Y."""
    s = Y.mean(axis=1)
    H = np.einsum("pki,pkj->pij", local, Y - s[:, None, :])
    U, _, Vt = np.linalg.svd(H)
    d = np.sign(np.linalg.det(np.einsum("pij,pjk->pik", U, Vt)))
    D = np.broadcast_to(np.eye(3), H.shape).copy()
    D[:, 2, 2] = d
    R = np.einsum("pji,pjk,pkl->pil", Vt, D, np.transpose(U, (0, 2, 1)))
    return R, s


def out_of_surface_distance(corners, K):
    """Per panel, the largest distance of its corners from the pattern's surface: the sphere
    of radius ``1/sqrt(K)`` about the origin (K > 0) or the plane z = 0 (K = 0); corners
    ``(..., 4, 3)``, result ``(...)``."""
    C = np.asarray(corners, float)
    if K > 0:
        d = np.abs(np.linalg.norm(C, axis=-1) - 1.0 / math.sqrt(K))
    else:
        d = np.abs(C[..., 2])
    return d.max(axis=-1)


class _Joints:
    """The joint equations and the distance objective of rigid panels (module docstring).

    Unknowns: per panel except ``fixed``, a rotation vector and a translation of its centroid;
    the rotation columns are scaled by the length ``scale`` so that every column is a
    length."""

    def __init__(self, rest, hinges, kinds, K, fixed=0):
        self.P = len(rest)
        self.local = rest - rest.mean(axis=1)[:, None, :]
        H = np.array([(a, ca, b, cb) for (a, ca), (b, cb) in hinges], dtype=int).reshape(-1, 4)
        self.a, self.ca, self.b, self.cb = H.T
        rev = np.array([k == "revolute" for k in kinds], dtype=bool)
        self.ra, self.rb = self.a[rev], self.b[rev]
        h = 0.5 * (rest[self.ra, self.ca[rev]] + rest[self.rb, self.cb[rev]])
        self.axis = h / np.linalg.norm(h, axis=1)[:, None] if K > 0 else \
            np.tile([0.0, 0.0, 1.0], (len(h), 1))
        self.fixed = fixed
        self.keep = np.array([j for j in range(6 * self.P) if j // 6 != fixed])
        self.n = 6 * (self.P - 1)
        edges = np.linalg.norm(np.roll(rest, -1, axis=1) - rest, axis=2)
        self.scale = float(np.median(edges))

    def corners(self, R, s):
        return np.einsum("pij,pkj->pki", R, self.local) + s[:, None, :]

    def equations(self, R, s, jacobian=True):
        """Joint residuals ``c`` (hinge points, then revolute axes times ``scale``: lengths),
        their Jacobian (None without ``jacobian``), the largest point gap and the largest axis
        angle (radians)."""
        X = self.corners(R, s)
        Xa, Xb = X[self.a, self.ca], X[self.b, self.cb]
        ua = np.einsum("hij,hj->hi", R[self.ra], self.axis)
        ub = np.einsum("hij,hj->hi", R[self.rb], self.axis)
        mid = ua + ub
        mid /= np.linalg.norm(mid, axis=1)[:, None]
        aux = np.where(np.abs(mid[:, :1]) < 0.9, [[1.0, 0, 0]], [[0, 1.0, 0]])
        t1 = np.cross(mid, aux)
        t1 /= np.linalg.norm(t1, axis=1)[:, None]
        T = np.stack([t1, np.cross(mid, t1)], axis=1) * self.scale          # (Hr, 2, 3)
        cp, ca = Xa - Xb, np.einsum("hkj,hj->hk", T, ua - ub)
        gap = float(np.linalg.norm(cp, axis=1).max(initial=0.0))
        chord = np.linalg.norm(ua - ub, axis=1)
        ang = float((2 * np.arcsin(np.minimum(1.0, 0.5 * chord))).max(initial=0.0))
        c = np.concatenate([cp.reshape(-1), ca.reshape(-1)])
        if not jacobian:
            return c, None, gap, ang
        nh, nr, P = len(Xa), len(ua), self.P
        Jp = np.zeros((nh, P, 3, 6))
        i = np.arange(nh)
        Jp[i, self.a, :, :3] = -_skew(Xa - s[self.a]) / self.scale
        Jp[i, self.a, :, 3:] = np.eye(3)
        Jp[i, self.b, :, :3] = _skew(Xb - s[self.b]) / self.scale
        Jp[i, self.b, :, 3:] = -np.eye(3)
        Jr = np.zeros((nr, P, 2, 6))
        i = np.arange(nr)
        Jr[i, self.ra, :, :3] = -T @ _skew(ua) / self.scale
        Jr[i, self.rb, :, :3] = T @ _skew(ub) / self.scale
        A = np.concatenate([Jp.transpose(0, 2, 1, 3).reshape(3 * nh, 6 * P),
                            Jr.transpose(0, 2, 1, 3).reshape(2 * nr, 6 * P)])
        return c, A[:, self.keep], gap, ang

    def objective(self, R, s, Y):
        """Corner misfit ``X - Y`` (all panels; the fixed one has no columns) and its
        Jacobian."""
        X = self.corners(R, s)
        P = self.P
        B = np.zeros((P, 4, 3, P, 6))
        p = np.arange(P)
        B[p, :, :, p, :3] = -_skew(X - s[:, None, :]) / self.scale
        B[p, :, :, p, 3:] = np.eye(3)
        return (X - Y).reshape(-1), B.reshape(12 * P, 6 * P)[:, self.keep]

    def apply(self, R, s, d):
        d = np.insert(d, 6 * self.fixed, np.zeros(6)).reshape(self.P, 6)
        return np.einsum("pij,pjk->pik", _exp(d[:, :3] / self.scale), R), s + d[:, 3:]

    def restore(self, R, s, tol, maxiter=30):
        """Close the joints from ``(R, s)`` by Gauss-Newton with minimum-norm steps:
        ``(R, s, closed, gap, angle)``; stops when the residual no longer falls."""
        best, stalls = None, 0
        for _ in range(maxiter):
            c, A, gap, ang = self.equations(R, s)
            cn = float(np.abs(c).max(initial=0.0))
            if best is not None and cn > 0.5 * best:
                stalls += 1
            else:
                stalls = 0
            best = cn if best is None else min(best, cn)
            if cn <= 1e-14 * self.scale or stalls >= 3:
                break
            d = -np.linalg.lstsq(A, c, rcond=1e-10)[0]
            turn = np.linalg.norm(d.reshape(-1, 6)[:, :3], axis=1).max() / self.scale
            if turn > _MAX_TURN:
                d *= _MAX_TURN / turn
            R, s = self.apply(R, s, d)
        c, _, gap, ang = self.equations(R, s, jacobian=False)
        return R, s, (gap <= tol * self.scale and ang <= tol), gap, ang

    def close(self, R, s, Y, tol, maxiter=60):
        """Nearest closed configuration to the corners ``Y`` from the start ``(R, s)``:
        feasibility is restored (:meth:`restore`), then Gauss-Newton steps in the tangent
        space of the closed configurations, each followed by a restoration, lower the
        distance to ``Y`` (back-tracking) until the step is below ``1e-10 scale``.
        Returns ``(R, s, info)``, ``info`` with ``closed`` (joints closed to ``tol``),
        ``gap``, ``angle``, ``rank`` (of the joint Jacobian), ``dof`` (first-order internal
        freedom, 6 (P - 1) - rank), ``step`` (the last tangent step, a length: how far from
        the nearest the point may be) and ``iterations``."""
        R, s, closed, gap, ang = self.restore(R, s, tol)
        last = math.inf
        it = 0
        while closed and it < maxiter:
            it += 1
            c, A, _, _ = self.equations(R, s)
            r, B = self.objective(R, s, Y)
            _, S, Vt = np.linalg.svd(A, full_matrices=True)
            rank = int(np.sum(S > 1e-9 * S[0])) if len(S) and S[0] > 0 else 0
            N = Vt[rank:].T
            if not N.shape[1]:
                break
            d = N @ np.linalg.lstsq(B @ N, -r, rcond=None)[0]
            turn = np.linalg.norm(d.reshape(-1, 6)[:, :3], axis=1).max() / self.scale
            if turn > _MAX_TURN:
                d *= _MAX_TURN / turn
            f0, step, moved = float(r @ r), 1.0, False
            for _ in range(8):
                R1, s1, ok, g1, a1 = self.restore(*self.apply(R, s, step * d), tol)
                X1 = self.corners(R1, s1).reshape(-1) - Y.reshape(-1)
                if ok and float(X1 @ X1) <= f0 * (1 + 1e-12):
                    R, s, gap, ang, moved = R1, s1, g1, a1, True
                    break
                step *= 0.5
            last = step * float(np.abs(d).max())
            if not moved or last <= 1e-10 * self.scale:
                break
        _, A, _, _ = self.equations(R, s)
        S = np.linalg.svd(A, compute_uv=False)
        rank = int(np.sum(S > 1e-9 * S[0])) if len(S) and S[0] > 0 else 0
        return R, s, dict(closed=closed, gap=gap, angle=ang, rank=rank, dof=self.n - rank,
                          step=last if it else 0.0, iterations=it)


# ----------------------------------------------------------------------------------------
# the path
# ----------------------------------------------------------------------------------------
class ZeroEnergyPath:
    """A path of closed rigid-panel configurations from cos(omega) = -1 towards the compatible
    cos(omega*) (module docstring), one entry per sample (the start, then the middle and the
    end of every accepted step).

    Attributes: ``cos_omegas`` (S,), ``corners`` (S, P, 4, 3; panels in ``tess.panel_ids``
    order), ``rotations`` (S, P, 3, 3) and ``centroids`` (S, P, 3) (corner ``x`` of panel
    ``p`` goes to ``R (x - c_p) + s``, ``c_p`` its undeployed centroid), ``out_of_surface``
    (S, P: per panel the largest distance of a corner from the surface), ``max_gap`` (S,: the
    largest distance between the two images of a hinge point, a length), ``max_angle`` (S,:
    the largest angle between the two panels' copies of a revolute axis, radians),
    ``distance`` (S,: the largest corner distance to the relaxed deployment), ``dof`` (S,:
    first-order internal freedom, spins included), ``exists`` (True when the path reached the
    compatible state with every joint closed), ``reason`` (why not, else ""),
    ``cos_omega_star``, ``spherical`` (the hinge indices with spherical joints), ``joints``
    (the kind of every hinge), ``panel_ids``, ``K``, ``tol``.
    """

    def __init__(self, **fields):
        self.__dict__.update(fields)

    @property
    def max_out_of_surface(self):
        """The largest out-of-surface distance of any panel along the path (a length)."""
        return float(self.out_of_surface.max()) if self.out_of_surface.size else 0.0

    @property
    def peak_out_of_surface(self):
        """Per panel, the largest out-of-surface distance along the path (P,)."""
        return self.out_of_surface.max(axis=0)

    def __repr__(self):
        state = "exists" if self.exists else f"does not exist ({self.reason})"
        return (f"ZeroEnergyPath(spherical={list(self.spherical)}, steps={len(self.cos_omegas)}"
                f", max_out_of_surface={self.max_out_of_surface:.4g}, "
                f"max_gap={float(self.max_gap.max()):.2e}: {state})")


def _star_arg(tess, cos_omega_star):
    """The compatible cos(omega*) > -1 to end at (None: the pattern's own), or None when the
    pattern has none."""
    if cos_omega_star is None:
        others = [float(c) for c in tess.compatible_states() if float(c) > -1 + 1e-9]
        return others[0] if others else None
    c = real_arg(cos_omega_star, "cos_omega_star", "(-1, 1]")
    if not -1 < c <= 1:
        raise ValueError(f"cos_omega_star must be a compatible state in (-1, 1], got {c!r}")
    try:
        gap = float(tess.deploy(c).max_residual)
    except ValueError as exc:
        raise ValueError(f"cos_omega_star must be a compatible state of the pattern: {exc}") \
            from None
    if gap > 1e-7 * float(tess.side):
        raise ValueError(f"cos_omega_star must be a compatible state of the pattern (every "
                         f"hinge closed): at {c!r} the relaxed deployment has a gap of "
                         f"{gap:.3g}; tess.compatible_states() lists them")
    return c


def _options(tess, joints, steps, tol, max_halvings, progress):
    pattern_arg(tess)
    K = float(tess.K)
    if not K >= 0:
        raise ValueError(f"the pattern's K must be >= 0 for out-of-surface paths, got {K!r} "
                         "(rigid panels move in Euclidean space; K < 0 panels live on the "
                         "Minkowski hyperboloid)")
    kinds = joint_kinds(joints, len(tess.hinges()))
    steps = int_option(steps, "steps", 8, 10000)
    tol = real_option(tol, "tol", 0.0, 1e-3)
    max_halvings = int_option(max_halvings, "max_halvings", 0, 30)
    return K, kinds, steps, tol, max_halvings, progress_arg(progress)


def zero_energy_path(tess, joints=None, cos_omega_star=None, steps=32, tol=1e-9,
                     max_halvings=6, progress=False):
    """The zero-energy path of ``tess`` with the given joints from the undeployed state
    (cos(omega) = -1) to the compatible state ``cos_omega_star`` (module docstring, SM
    Sec. VIII; the ends are the relaxed deployment, eq:supp-sp-comp).

    ``joints``: None (every hinge revolute), ``{hinge index: "revolute" | "spherical"}`` or
    the indices of ``tess.hinges()`` made spherical.  ``cos_omega_star``: a compatible state
    in (-1, 1] (None: the pattern's second compatible state; a pattern with none gives a path
    of one point that does not exist).  ``steps``: equal steps in omega, an integer from 8 to
    10000 (each is checked by two half steps; a fold between samples can only be seen when
    the steps resolve it); ``tol`` in (0, 1e-3]: joints count as closed when every hinge gap
    is at most ``tol`` times the median edge length and every revolute axis angle at most
    ``tol``;
    ``max_halvings`` (0 to 30): how often a failed step is halved before the path is declared
    not to exist.  ``progress=True``: a progress bar.  Returns a :class:`ZeroEnergyPath`.
    """
    K, kinds, steps, tol, max_halvings, progress = _options(tess, joints, steps, tol,
                                                            max_halvings, progress)
    star = _star_arg(tess, cos_omega_star)
    with _one_thread():
        return _path(tess, K, kinds, star, steps, tol, max_halvings, progress)


def _one_thread():
    """One BLAS thread: the matrices are small, and threads only contend for the cores."""
    from threadpoolctl import threadpool_limits

    return threadpool_limits(1, user_api="blas")


def _path(tess, K, kinds, star, steps, tol, max_halvings, progress):
    """:func:`zero_energy_path` on checked arguments."""
    rest = tess.corners()
    sys = _Joints(rest, tess.hinges(), kinds, K)
    spherical = tuple(i for i, k in enumerate(kinds) if k == "spherical")

    def reference(t):
        c = -1.0 if t == 0 else (star if t == 1 else math.cos(math.pi + t * (w_star - math.pi)))
        Y = tess.deploy(c).corners
        return c, Y, *_kabsch(sys.local, Y)

    rec = {k: [] for k in ("cos_omegas", "corners", "rotations", "centroids", "max_gap",
                           "max_angle", "distance", "dof")}

    def record(c, Y, R, s, info):
        X = sys.corners(R, s)
        for key, val in (("cos_omegas", c), ("corners", X), ("rotations", R),
                         ("centroids", s), ("max_gap", info["gap"]),
                         ("max_angle", info["angle"]), ("dof", info["dof"]),
                         ("distance", float(np.linalg.norm(X - Y, axis=2).max()))):
            rec[key].append(val)

    def advance(R, s, Rref, sref, t1):
        """Closed configuration nearest to the reference at ``t1``, started from ``(R, s)``
        (nearest to ``(Rref, sref)``) with the correction carried over."""
        c1, Y1, Rref1, sref1 = reference(t1)
        Q = np.einsum("pij,pkj->pik", R, Rref)
        Rs = np.einsum("pij,pjk->pik", Q, Rref1)
        ss = np.einsum("pij,pj->pi", Q, sref1 - sref) + s
        Rs[sys.fixed], ss[sys.fixed] = Rref1[sys.fixed], sref1[sys.fixed]
        return (*sys.close(Rs, ss, Y1, tol), c1, Y1, Rref1, sref1)

    reason = ""
    c0, Y0, R, s = reference(0.0)
    R, s, info = sys.close(R, s, Y0, tol)
    record(c0, Y0, R, s, info)
    if star is None:
        reason = "the pattern has no compatible state other than cos(omega) = -1"
    else:
        w_star = math.acos(star)
        t, h, base = 0.0, 1.0 / steps, 1.0 / steps
        Rref, sref = _kabsch(sys.local, Y0)
        with Progress(progress, "zero-energy path") as bar:
            while t < 1.0:
                t1 = 1.0 if 1.0 - (t + h) < 1e-12 else t + h
                # a step counts when two half steps reach the same configuration and the
                # half-way point lies near the chord (no jump to another branch)
                direct = advance(R, s, Rref, sref, t1)
                half = advance(R, s, Rref, sref, 0.5 * (t + t1))
                both = advance(*half[:2], *half[5:], t1) if half[2]["closed"] else half
                closed = direct[2]["closed"] and both[2]["closed"]
                X, Xh, X1 = (sys.corners(*z[:2]) for z in ((R, s), half, both))
                split = max(float(np.abs(sys.corners(*direct[:2]) - X1).max()),
                            float(np.abs(Xh - 0.5 * (X + X1)).max())
                            - 0.25 * float(np.abs(X1 - X).max()))
                if not (closed and split <= 1e-6 * sys.scale):
                    if h > base * 0.5 ** max_halvings * (1 + 1e-9):
                        h *= 0.5
                        continue
                    bad = direct if not direct[2]["closed"] else both
                    if closed:
                        reason = (f"the nearest closed configuration is not continuous between "
                                  f"cos(omega) = {rec['cos_omegas'][-1]:.6g} and "
                                  f"{direct[3]:.6g} (a step and two half steps disagree by "
                                  f"{split:.3g}, a length): the branch followed ends there (a "
                                  f"fold)")
                    else:
                        reason = (f"no closed configuration near the relaxed deployment at "
                                  f"cos(omega) = {bad[3]:.6g}: the joints stay open by "
                                  f"{bad[2]['gap']:.3g} (a length; axes {bad[2]['angle']:.3g} "
                                  f"rad), joint Jacobian rank {bad[2]['rank']}")
                    break
                for R, s, info, c1, Y1, Rref, sref in (half, both):
                    record(c1, Y1, R, s, info)
                t, h = t1, min(base, 2 * h)
                bar.fraction(t)
        if not reason:
            end = rec["distance"][-1]
            if end > 1e-6 * sys.scale:
                reason = (f"the closed configurations followed do not reach the compatible "
                          f"state: the last is {end:.3g} (a length) away from it (another "
                          f"branch of closed configurations, such as the undeployed state)")
    arr = {k: np.array(v, dtype=int if k == "dof" else float) for k, v in rec.items()}
    return ZeroEnergyPath(out_of_surface=out_of_surface_distance(arr["corners"], K),
                          exists=not reason, reason=reason, cos_omega_star=star,
                          spherical=spherical, joints=kinds, panel_ids=list(tess.panel_ids),
                          K=K, tol=tol, **arr)


# ----------------------------------------------------------------------------------------
# the search
# ----------------------------------------------------------------------------------------
class JointSearch:
    """A smallest set of hinges whose spherical joints permit the zero-energy path (module
    docstring).

    Attributes: ``sets`` (tuples of hinge indices of ``tess.hinges()``: every working set of
    the minimum size when ``exact``, else the greedy set), ``count`` (``len(sets)``),
    ``size`` (their size, None when none was found), ``exact``, ``lower_bound`` (no smaller
    set works: sizes below it are excluded by first-order rigidity or by the path
    construction failing for every subset), ``upper_bound`` (the size of a working set, None
    when none was found), ``paths`` ({set: :class:`ZeroEnergyPath`} for the sets found),
    ``sizes`` (per size examined: ``subsets``, ``mobile`` (not first-order rigid at the
    compatible state, spins of panels held by two ball joints not counted), ``tried`` and
    ``found``), ``failed`` ({set: reason} of the mobile sets whose path failed),
    ``cos_omega_star`` and ``reason`` (why nothing was found, else "").
    """

    def __init__(self, **fields):
        self.__dict__.update(fields)

    count = property(lambda self: len(self.sets))

    def __repr__(self):
        return (f"JointSearch(size={self.size}, count={self.count}, exact={self.exact}, "
                f"bounds=[{self.lower_bound}, {self.upper_bound}], sets={self.sets[:4]}"
                f"{' ...' if self.count > 4 else ''})")


def _mobile(corners, hinges, S, K, incident):
    """First-order internal freedom at ``corners`` with the hinges ``S`` spherical, less the
    spins of panels held only by two spherical joints (a panel turning about the line through
    them, everything else fixed: it acts as a bar between the two points)."""
    dof = mobility_of(corners, hinges, joints=S, K=K, gap_tol=1e-7)["dof"]
    spins = sum(1 for inc in incident if len(inc) == 2 and all(i in S for i in inc))
    return dof - spins


def spherical_joints_for_transition(tess, cos_omega_star=None, max_size=None, exact=None,
                                    steps=24, tol=1e-9, max_paths=400, progress=False):
    """A smallest set of hinges of ``tess`` whose replacement by spherical joints permits the
    zero-energy path from cos(omega) = -1 to ``cos_omega_star`` (SM Sec. VIII; the path of
    :func:`zero_energy_path` with ``steps`` and ``tol``).

    ``exact`` (None: True for at most 12 hinges, the 3 x 3): enumerate every subset of each
    size up to ``max_size`` (None: all hinges) and return all working sets of the smallest
    size; at most 20000 subsets in all.  ``exact=False``: sizes are enumerated while the
    number of paths tried stays within ``max_paths`` (1 to 100000; the lower bound), then a
    greedy pass (module docstring) gives a working set (the upper bound).  Returns a
    :class:`JointSearch`.
    """
    K, _, steps, tol, _, progress = _options(tess, None, steps, tol, 0, progress)
    H = tess.hinges()
    nH = len(H)
    max_size = nH if max_size is None else int_option(max_size, "max_size", 0, nH)
    if exact is None:
        exact = nH <= 12
    if not isinstance(exact, (bool, np.bool_)):
        raise ValueError(f"exact must be True, False or None, got {exact!r}")
    total = sum(math.comb(nH, k) for k in range(max_size + 1))
    if exact and total > 20000:
        raise ValueError(f"exact=True enumerates {total} subsets of the {nH} hinges (at most "
                         f"20000): lower max_size or use exact=False")
    max_paths = int_option(max_paths, "max_paths", 1, 100000)
    star = _star_arg(tess, cos_omega_star)
    out = dict(sets=[], size=None, exact=bool(exact), lower_bound=0, upper_bound=None,
               paths={}, sizes=[], failed={}, cos_omega_star=star, reason="")
    if star is None:
        out["reason"] = "the pattern has no compatible state other than cos(omega) = -1"
        return JointSearch(**out)
    corners = tess.deploy(star).corners
    incident = [[i for i, (a, b) in enumerate(H) if p in (a[0], b[0])]
                for p in range(len(corners))]

    def path(S):
        return _path(tess, K, ["spherical" if i in S else "revolute" for i in range(nH)],
                     star, steps, tol, 4, False)

    tried = 0
    with Progress(progress, "spherical joints") as bar, _one_thread():
        done = 0
        for k in range(max_size + 1):
            row = dict(size=k, subsets=math.comb(nH, k), mobile=0, tried=0, found=0)
            complete = True
            for S in itertools.combinations(range(nH), k):
                done += 1
                bar.fraction(done / total)
                if _mobile(corners, H, S, K, incident) < 1:
                    continue
                row["mobile"] += 1
                if not exact and tried >= max_paths:
                    complete = False
                    continue
                tried += 1
                row["tried"] += 1
                p = path(S)
                if p.exists:
                    row["found"] += 1
                    out["sets"].append(S)
                    out["paths"][S] = p
                else:
                    out["failed"][S] = p.reason
            out["sizes"].append(row)
            if out["sets"]:
                out.update(size=k, lower_bound=k, upper_bound=k)
                if not exact:
                    out["sets"] = out["sets"][:1]
                return JointSearch(**out)
            if not complete:
                break
            out["lower_bound"] = k + 1
    if not exact:
        greedy = _greedy(tess, H, path, corners, incident, K)
        if greedy is not None:
            S, p = greedy
            out.update(sets=[S], size=len(S), upper_bound=len(S), paths={S: p})
            return JointSearch(**out)
    out["reason"] = (f"no set of at most {max_size} spherical joints gives a path"
                     if exact else "even with every hinge spherical no path was found")
    return JointSearch(**out)


def _greedy(tess, H, path, corners, incident, K):
    """Greedy upper bound: from every hinge spherical, make hinges revolute again one at a
    time (those whose panels turn least against each other along the path first) while a
    path remains; ``(set, path)`` or None."""
    S = tuple(range(len(H)))
    p = path(S)
    if not p.exists:
        return None
    J = _Joints(tess.corners(), H, ["revolute"] * len(H), K)
    turn = np.linalg.norm(np.einsum("shij,hj->shi", p.rotations[:, J.ra] - p.rotations[:, J.rb],
                                    J.axis), axis=2).max(axis=0)
    for i in sorted(range(len(H)), key=lambda i: turn[i]):
        trial = tuple(j for j in S if j != i)
        if _mobile(corners, H, trial, K, incident) < 1:
            continue
        q = path(trial)
        if q.exists:
            S, p = trial, q
    return S, p
