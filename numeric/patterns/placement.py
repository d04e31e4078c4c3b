"""Rigid placement of the panels of a relaxed tessellation: :func:`deploy` and
:class:`Configuration` (SM Sec. IV, eq:supp-sp-trans, eq:supp-sp-deformation,
eq:supp-sp-comp).

``P[1,1]`` is fixed; panels are placed along the bottom row (left to right) and then up every
column (eq:supp-sp-trans), each by the rotation about the shared hinge
(eq:supp-sp-deformation) by the void angle found by :mod:`numeric.patterns.propagation`.
The hinges between horizontal neighbours in rows ``j >= 2`` are disconnected; their gaps are
the residuals of eq:supp-sp-comp.  Details: :mod:`numeric.patterns.kinematics`.
"""
from __future__ import annotations

import math

import numpy as np

from numeric.input.numbers import real_input_float
from numeric.input.precision import result, to_ctx, working
from numeric.patterns.errors import DeploymentDomainError
from numeric.patterns.inputs import dps_arg, pattern_arg
from numeric.patterns.overlap import InadmissibleError, deepest_overlap
from numeric.patterns.propagation import cos_input, propagate

__all__ = ["Configuration", "deploy", "feasible_top", "feasible_end", "range_text",
           "InadmissibleError"]


# ----------------------------------------------------------------------------------------
# the feasible range [-1, c_r] of the whole relaxed tessellation
# ----------------------------------------------------------------------------------------
def feasible_top(tess, tol=1e-15):
    """Upper end c_r of the feasible range ``[-1, c_r]`` of the whole relaxed tessellation:
    the largest cos(omega) (bisection to ``tol``, a float in (0, 0.1], not checked here)
    where every slit of the spanning tree has a convex void (:func:`propagate` succeeds);
    the tightest slit decides.  Cached on ``tess`` per ``tol``."""
    cache = tess.__dict__.setdefault("_feasible_top", {})
    if tol in cache:
        return cache[tol]

    def ok(x):
        try:
            propagate(tess, x)
            return True
        except ValueError:
            return False

    top = feasible_end(ok, tol)
    cache[tol] = top
    return top


def feasible_end(ok, tol):
    """The largest x in [-1, 1] with ``ok(x)`` for a predicate true on ``[-1, c]`` and false
    beyond: 1.0 when ``ok(1.0)``, else bisection to ``tol`` (or to adjacent floats)."""
    if ok(1.0):
        return 1.0
    lo, hi = -1.0, 1.0
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        if mid <= lo or mid >= hi:      # adjacent floats: nothing left to bisect
            break
        lo, hi = (mid, hi) if ok(mid) else (lo, mid)
    return lo


def range_text(tess):
    """``"[-1, c_r = ...] of this M x N pattern"`` for error messages."""
    return f"[-1, c_r = {feasible_top(tess)!r}] of this {tess.M} x {tess.N} pattern"


# ----------------------------------------------------------------------------------------
# arithmetic helpers (float / mp)
# ----------------------------------------------------------------------------------------
class _Num:
    def __init__(self, ctx=None):
        self.ctx = ctx
        if ctx is None:
            self.cos, self.sin, self.sqrt, self.pi = math.cos, math.sin, math.sqrt, math.pi
            self.conv = float
        else:
            self.cos, self.sin, self.sqrt, self.pi = ctx.cos, ctx.sin, ctx.sqrt, ctx.pi
            self.conv = lambda x: to_ctx(ctx, x)


# ----------------------------------------------------------------------------------------
# rigid placement
# ----------------------------------------------------------------------------------------
def _unit_points(tess, dps):
    """Vertices as unit vectors: on the unit sphere (K > 0), on the unit hyperboloid
    ``x^2 - y^2 - z^2 = 1`` (K < 0), or plane points ``(u, v, 1)`` (K = 0): float or mp
    object array."""
    K = tess.K
    if dps is None:
        G = tess.G
        if float(K) == 0:
            return np.stack([G[:, 0], G[:, 1], np.ones(len(G))], axis=1)
        rk = math.sqrt(abs(float(K)))
        n = np.sqrt(1 + float(K) * (G[:, 0] ** 2 + G[:, 1] ** 2))
        return np.stack([np.ones(len(G)), rk * G[:, 0], rk * G[:, 1]], axis=1) / n[:, None]
    with working(dps) as ctx:
        Kv = to_ctx(ctx, tess.Kmp if hasattr(tess, "Kmp") else K)
        rk = ctx.sqrt(abs(Kv))
        out = np.empty((tess.layout.nv, 3), dtype=object)
        for i in range(tess.layout.nv):
            u, v = to_ctx(ctx, tess.Gmp[i, 0]), to_ctx(ctx, tess.Gmp[i, 1])
            if Kv == 0:
                out[i] = [u, v, ctx.one]
            else:
                n = ctx.sqrt(1 + Kv * (u * u + v * v))
                out[i] = [1 / n, rk * u / n, rk * v / n]
        return out


def _rotation(kind, k, c, s, num):
    """Rotation by the angle with cos c, sin s (counter-clockwise seen from outside) about the
    unit axis k (``kind = "sphere"``), about the point k of the plane (``"plane"``), or the
    Lorentz rotation about the timelike unit vector k of the hyperboloid (``"hyperboloid"``:
    ``R = c I + (1 - c) k (G k)^T - s G [k]_x`` with ``G = diag(1, -1, -1)``; it keeps the
    Minkowski form ``G`` and k, and at ``k = (1, 0, 0)`` turns ``(y, z)`` by the angle)."""
    one = 1 if num.ctx is None else num.ctx.one
    zero = 0 * one
    if kind == "plane":
        x, y = k[0], k[1]
        return np.array([[c, -s, x - c * x + s * y], [s, c, y - s * x - c * y],
                         [zero, zero, one]], dtype=object if num.ctx else float)
    kx, ky, kz = k
    C = 1 - c
    if kind == "hyperboloid":
        return np.array([[c + kx * kx * C, -kx * ky * C + kz * s, -kx * kz * C - ky * s],
                         [ky * kx * C + kz * s, c - ky * ky * C, -ky * kz * C - kx * s],
                         [kz * kx * C - ky * s, -kz * ky * C + kx * s, c - kz * kz * C]],
                        dtype=object if num.ctx else float)
    return np.array([[c + kx * kx * C, kx * ky * C - kz * s, kx * kz * C + ky * s],
                     [ky * kx * C + kz * s, c + ky * ky * C, ky * kz * C - kx * s],
                     [kz * kx * C - ky * s, kz * ky * C + kx * s, c + kz * kz * C]],
                    dtype=object if num.ctx else float)


def _gap(kind, p, q, num, rk):
    """Distance measure of the two images p, q of a hinge vertex (unit vectors): the plane
    distance, or the chord ``2 sin(d/2)`` of the unit sphere / the Minkowski chord
    ``2 sinh(d/2)`` of the unit hyperboloid, scaled by ``1/sqrt(|K|)``.  Near the chart
    centre the normal component ``p0 - q0`` is second order: it is taken from the unit
    conditions, ``(p0 - q0)(p0 + q0) = -+ sum_i (p_i - q_i)(p_i + q_i)`` (i = 1, 2), so that the
    rounding of ``p0, q0`` (of size 1) does not become a gap of size eps/sqrt(|K|)."""
    d1, d2 = p[1] - q[1], p[2] - q[2]
    if kind == "plane":
        d = p - q
        return num.sqrt(d[0] * d[0] + d[1] * d[1])
    sgn = -1 if kind == "sphere" else 1
    s0 = p[0] + q[0]
    if s0 > 0.5:
        d0 = sgn * (d1 * (p[1] + q[1]) + d2 * (p[2] + q[2])) / s0
    else:
        d0 = p[0] - q[0]
    if kind == "sphere":
        return num.sqrt(d0 * d0 + d1 * d1 + d2 * d2) / rk
    g2 = d1 * d1 + d2 * d2 - d0 * d0
    return num.sqrt(g2 if g2 > 0 else 0 * g2) / rk


def _placement_plan(tess):
    """Tree hinges (parent, child, vertex, void, role, child_is_next) and disconnected ones."""
    plan = tess.__dict__.get("_placement_plan")
    if plan is not None:
        return plan
    L = tess.layout
    P = L.panel_index
    M, N = tess.M, tess.N
    order = [((i, 1), (i + 1, 1)) for i in range(1, M)]
    order += [((i, j), (i, j + 1)) for i in range(1, M + 1) for j in range(1, N)]
    tree = []
    for pa, ch in order:
        a, b = P[pa], P[ch]
        v = L.hinge_of[frozenset((a, b))]
        cands = L.hinge_voids[v]
        pref = sorted(cands, key=lambda c: {0: 0, 3: 1, 1: 2, 2: 3}[c[1]])
        k, r, nxt, prv = pref[0]
        tree.append((a, b, v, k, r, b == nxt))
    tree_pairs = {frozenset((t[0], t[1])) for t in tree}
    disc = [(v, *sorted(key)) for key, v in L.hinge_of.items() if key not in tree_pairs]
    disc.sort()
    plan = (tree, disc)
    tess.__dict__["_placement_plan"] = plan
    return plan


class Configuration:
    """A deployed (relaxed) tessellation at ``cos_omega`` (a float, or an mpf with ``dps``).

    Attributes: ``tess``, ``cos_omega``, ``dps``, ``angles`` (dict node -> (alpha, beta, gamma,
    delta)), ``transforms`` (per panel: 3x3 rotation (K > 0, unit sphere), Lorentz
    transformation (K < 0, unit hyperboloid) or homogeneous planar motion (K = 0)), ``corners``
    (numpy ``(P, 4, 3)`` deployed corners, float, same order as ``tess.corners()``),
    ``residuals`` (gaps at the disconnected hinges, lengths, eq:supp-sp-comp; mp values when ``dps`` is given), ``disconnected``,
    ``overlap`` (the largest penetration depth between any two panels, a length, 0.0 when
    none: :func:`numeric.patterns.overlap.overlap`) and ``overlap_off_gaps`` (the same
    without the pairs of panels split by a disconnected hinge, whose misfit at an
    incompatible state is the residual and may push one panel into the other; with large
    panels the misfit can also push them into their other neighbours at that vertex).
    """

    def __init__(self, tess, cos_omega, dps, angles, transforms, corners, residuals,
                 disconnected, corners_mp=None):
        self.tess = tess
        self.cos_omega = cos_omega
        self.dps = dps
        self.angles = angles
        self.transforms = transforms
        self.corners = corners
        self.corners_mp = corners_mp
        self.residuals = residuals
        self.disconnected = disconnected

    @property
    def max_residual(self):
        return max((abs(r) for r in self.residuals), default=0.0)

    @property
    def panel_ids(self):
        return self.tess.panel_ids

    def _deepest(self, off_gaps):
        key = "_overlap_off" if off_gaps else "_overlap_all"
        hit = self.__dict__.get(key)
        if hit is None:
            skip = [(a, b) for _, a, b in self.disconnected] if off_gaps else None
            hit = deepest_overlap(self.corners, float(self.tess.K), exclude=skip)
            self.__dict__[key] = hit
        return hit

    @property
    def overlap(self):
        """Largest penetration depth between two panels (a length; 0.0: admissible)."""
        return self._deepest(False)[0]

    @property
    def overlap_off_gaps(self):
        """:attr:`overlap` without the pairs split by a disconnected hinge."""
        return self._deepest(True)[0]

    def to_json(self):
        from numeric.exports.export import configuration_json

        return configuration_json(self)

    def to_obj(self):
        from numeric.exports.export import obj_text

        return obj_text(self.corners, self.panel_ids)

    def to_fold(self, frames=None, **kw):
        """The configuration as a FOLD document (:func:`numeric.exports.fold.to_fold`);
        ``frames``: cos(omega) values of further states exported as ``file_frames``."""
        from numeric.exports.fold import to_fold

        return to_fold(self, frames=frames, **kw)

    def plot(self, path, view="3d", title=None):
        """PNG of the deployed panels (``view`` = "3d" or "pattern")."""
        from numeric.exports.export import hinge_gaps, plot

        return plot(self.corners, self.tess.K, path, view=view, title=title,
                    gaps=hinge_gaps(self) if view == "3d" else None)

    def to_stl(self, thickness=0.0, path=None):
        """The deployed panels as ASCII STL text (:func:`numeric.exports.stl.to_stl`;
        ``thickness > 0``: closed slabs), also written to ``path`` when given."""
        from numeric.exports.stl import to_stl

        return to_stl(self, thickness=thickness, path=path)

    def _repr_png_(self):
        """Notebook display: the shell seen from outside, open hinges red (PNG bytes)."""
        from numeric.exports.reprs import configuration_png

        return configuration_png(self)

    def _repr_html_(self):
        """Notebook display: M, N, K, side, cos(omega), largest hinge gap and the 3D view."""
        from numeric.exports.reprs import configuration_html

        return configuration_html(self)

    def __repr__(self):
        from numeric.exports.reprs import configuration_text

        return configuration_text(self)


def deploy(tess, cos_omega, dps=None, admissible=False):
    """The relaxed tessellation ``tess`` at ``cos(omega)`` (module docstring).

    ``cos_omega`` in the feasible range ``[-1, c_r]`` (``tess.feasible_range()``; numbers
    per the package's input rule, text such as ``"-1/2"`` through the safe grammar); outside
    ``[-1, 1]`` or beyond ``c_r`` :class:`DeploymentDomainError`, whose message names the
    range.  ``dps`` (requires a pattern built with at least that ``dps``) evaluates angles,
    rotations and residuals in mpmath.  ``admissible=True``: raise
    :class:`InadmissibleError` (a ValueError) when two panels interpenetrate
    (``config.overlap > 0``).
    """
    pattern_arg(tess)
    dps = dps_arg(dps)
    if not isinstance(admissible, (bool, np.bool_)):
        raise ValueError(f"admissible must be True or False, got {admissible!r}")
    try:
        cos_omega = cos_input(cos_omega, "cos(omega)", dps)
    except DeploymentDomainError as exc:
        try:                                # a real number outside [-1, 1]: name the range
            real_input_float(cos_omega, "cos_omega", "[-1, 1]")
        except ValueError:
            raise exc from None             # not a real number at all
        raise DeploymentDomainError(f"cos_omega must be in the feasible range "
                                    f"{range_text(tess)}: {exc}") from None
    if dps is not None and (tess.dps is None or tess.dps < dps):
        raise ValueError(f"dps must be at most the pattern's dps ({tess.dps}): deploy at "
                         f"dps={dps} needs a pattern built with dps >= {dps}")
    try:
        states, _ = propagate(tess, cos_omega, dps)
    except DeploymentDomainError as exc:
        raise DeploymentDomainError(f"cos_omega must be in the feasible range "
                                    f"{range_text(tess)}, got {float(cos_omega)!r} ({exc})") \
            from None
    cfg = _place(tess, cos_omega, dps, states)
    if admissible and cfg.overlap > 0:
        depth, (i, j) = cfg._deepest(False)
        raise InadmissibleError(
            f"the configuration at cos_omega = {float(cos_omega)!r} is not admissible: panels "
            f"{tess.panel_ids[i]} and {tess.panel_ids[j]} interpenetrate by a depth of "
            f"{depth:.6g} (largest panel overlap)")
    return cfg


def _place(tess, cos_omega, dps, states):
    """Rigid placement of the panels from the slit states (steps 2 and 3)."""
    L = tess.layout
    Kf = float(tess.K)
    planar = Kf == 0
    kind = "plane" if planar else ("sphere" if Kf > 0 else "hyperboloid")
    X = _unit_points(tess, dps)
    tree, disc = _placement_plan(tess)
    ctx_mgr = working(dps) if dps is not None else None
    ctx = ctx_mgr.__enter__() if ctx_mgr is not None else None
    try:
        num = _Num(ctx)
        eye = np.eye(3) if ctx is None else np.array(
            [[ctx.one if i == j else ctx.zero for j in range(3)] for i in range(3)], dtype=object)
        R = [None] * len(L.panel_ids)
        R[0] = eye
        for a, b, v, k, r, child_next in tree:
            th = states[L.nodes[k]][r]
            th = th if ctx is None else to_ctx(ctx, th)
            # rotation of "next" relative to "prev" is theta_0 - theta
            if r in (0, 2):
                c, s = num.cos(th), -num.sin(th)
            else:
                c, s = -num.cos(th), num.sin(th)
            if not child_next:
                s = -s
            R[b] = R[a].dot(_rotation(kind, X[v], c, s, num))
        pv = L.panel_vertices
        cor = []
        for pidx in range(len(R)):
            cor.append(np.array([R[pidx].dot(X[v]) for v in pv[pidx]]))
        cor = np.array(cor)
        res = []
        rk = None if planar else num.sqrt(abs(num.conv(
            tess.Kmp if (ctx is not None and hasattr(tess, "Kmp")) else tess.K)))
        for v, a, b in disc:
            pa, pb = R[a].dot(X[v]), R[b].dot(X[v])
            res.append(_gap(kind, pa, pb, num, rk) if ctx is None
                       else result(_gap(kind, pa, pb, num, rk), dps))
        # 3D output points
        if planar:
            out = cor.astype(float).copy()
            out[:, :, 2] = 0.0
            out_mp = None
            if ctx is not None:
                out_mp = cor.copy()
                for idx in np.ndindex(out_mp.shape[:2]):
                    out_mp[idx][2] = ctx.zero
        else:
            scale = 1 / rk
            out_mp = (cor * scale) if ctx is not None else None
            out = np.array((cor * scale).tolist(), dtype=float)
        if ctx is not None:
            out_mp = np.vectorize(lambda z: result(z, dps), otypes=[object])(out_mp)
            R = [np.vectorize(lambda z: result(z, dps), otypes=[object])(m) for m in R]
            states = {n: tuple(st) for n, st in states.items()}
    finally:
        if ctx_mgr is not None:
            ctx_mgr.__exit__(None, None, None)
    resid = np.array(res, dtype=float) if dps is None else res
    return Configuration(tess, cos_omega, dps, states, R, out, resid, disc, corners_mp=out_mp)


# ----------------------------------------------------------------------------------------
