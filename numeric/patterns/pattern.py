"""Undeployed M x N SQK patterns on the sphere (SM Sec. IV, eq:supp-sp-EqSys-1,
eq:supp-sp-EqSys-2, eq:supp-sp-EqSysBC; boundary eq:supp-sp-BVC, eq:supp-sp-BV).

Geometry and index convention (defined by the geometry; the SM's indices agree with it,
see /tmp/errata_E.md for the few that do not)
-----------------------------------------------------------------------------------------
Panels ``P[i,j]``, ``i = 1..M`` (columns, left to right), ``j = 1..N`` (rows, bottom to top).
*Nodes* ``(p, q)``, ``p = 0..M``, ``q = 0..N`` are the grid points; node ``(p, q)`` is the
top-right corner of ``P[p,q]``.  Every interior node ``1 <= p <= M-1, 1 <= q <= N-1`` carries
one slit ``C[p,q]``, a geodesic arc ``F2 -> F1`` divided at two vertices ``X1 = x[p,q]`` and
``X2 = x'[p,q]``:

* ``p + q`` even, *horizontal* slit: ``F2 = x[p-1,q]`` (on the slit to the left),
  ``F1 = x'[p+1,q]`` (on the slit to the right); ``X1`` is below (hinge of ``P[p,q]`` and
  ``P[p+1,q]``, where the vertical slit ``C[p,q-1]`` ends), ``X2`` above (hinge of
  ``P[p,q+1]`` and ``P[p+1,q+1]``, where ``C[p,q+1]`` starts).  The void sides
  ``a, b, c, d`` (``a = |F2 X1|, b = |X1 F1|, c = |F1 X2|, d = |X2 F2|``) belong to the panels
  ``P[p,q], P[p+1,q], P[p+1,q+1], P[p,q+1]``.
* ``p + q`` odd, *vertical* slit: the same picture turned by +90 degrees: ``F2 = x'[p,q-1]``
  (below), ``F1 = x[p,q+1]`` (above), ``X1`` on the right, ``X2`` on the left, sides
  ``a, b, c, d`` on ``P[p+1,q], P[p+1,q+1], P[p,q+1], P[p,q]``.

So ``k^b = b/(a+b)``, ``k^d = d/(c+d)`` (eq:supp-sp-EqSys-1) and the void ``F2 X1 F1 X2``
is positively oriented (counter-clockwise seen from outside the sphere).  A boundary node
has one vertex (``x = x'``, eq:supp-sp-EqSysBC).  Boundary nodes where a slit ends are hinges
(left ``(0,q)``, q odd; right ``(M,q)``, M+q odd; bottom ``(p,0)``, p even; top ``(p,N)``,
p+N even); the other boundary nodes are the ends of free cuts (not hinges).  Two panels
that are neighbours in the grid share exactly one hinge.

The pattern is determined by the boundary and the cut ratios: each division vertex is the
point at arc-length fraction ``1 - k^b`` (``X1``) or ``k^d`` (``X2``) along the geodesic
from ``F2`` to ``F1``.  This is eq:supp-sp-EqSys-1 and eq:supp-sp-EqSys-2 together (ratio of
geodesic distances and "on the great circle"), restricted to the arc between the ends.

Coordinates: each vertex is stored by *physical gnomonic coordinates* ``(U, V)``: the point is
``(1, sqrt(K) U, sqrt(K) V) / sqrt(K (1 + K (U^2 + V^2)))`` on the sphere of radius
``1/sqrt(K)`` (outward normal ~ +x, U to the right (+y), V up (+z)), and ``(U, V, 0)`` for
``K = 0``.  Geodesics are straight lines in ``(U, V)`` for every K, lengths use
``atan2(sqrt(K) |p x q|, p.q) / sqrt(K)``, so everything is continuous at ``K = 0``.

Solver: Newton's method on the residual ``X - slerp(F2, F1, t)`` with the exact (forward
mode automatic differentiation) sparse Jacobian (scipy.sparse, ``splu``), started from the
K = 0 solution (one linear solve).  ``dps=N`` polishes with mpmath residuals (private
context) and the float Jacobian (iterative refinement, ~13 digits per step).

Data contract (used by numeric.patterns.energy, helper F) -- stable
--------------------------------------------------------
* ``tess.K, tess.M, tess.N, tess.side`` (floats / ints as given).
* ``tess.panel_ids``: list of ``(i, j)``, row by row: ``j = 1..N`` outer, ``i = 1..M`` inner.
  This is the panel order of every export (``to_json``, OBJ, ``corners``).
* ``tess.corners()``: numpy ``(P, 4, 3)`` undeployed corners, corner order
  ``0 = bottom-left, 1 = bottom-right, 2 = top-right, 3 = top-left`` (counter-clockwise seen
  from outside), 3D points on the sphere of radius ``1/sqrt(K)`` centred at the origin
  (``K = 0``: plane ``z = 0``).
* ``tess.hinges()``: list of 2-tuples ``((panel_index, corner_index), (panel_index,
  corner_index))``: the corners that are one vertex (a hinge) of the connected tessellation.
  Corners that coincide in the undeployed pattern but are not hinges (ends of free cuts at
  the boundary) are not listed.
* ``tess.omega_triple()``: ``((pa, ca), (pa, cx), (pb, cb))``: corners giving ``y_{1,2}``
  (``F2`` of the slit of ``omega``), ``y_{2,2}`` (its ``X1``) and ``y'_{3,2}`` (its ``F1``)
  so that ``cos(omega) = eta(y_{1,2}, y_{2,2}, y'_{3,2})`` (SM Sec. VI.B).  ``omega`` is
  ``beta`` of slit ``C[2,2]`` (SM Sec. IV), the angle at ``X1 = x[2,2]`` between the side ``a``
  (on ``P[2,2]``) and the side ``b`` (on ``P[3,2]``); for strips the node is clamped to
  ``(min(2, M-1), min(2, N-1))``.
* ``config = tess.deploy(cos_omega)``; ``config.corners``: ``(P, 4, 3)`` deployed corners.
* ``tess.slits()``: the four :class:`numeric.slit.Slit` of the 3 x 3 loop around ``P[2,2]``
  (the same as ``tess.loop().slits``).
"""
from __future__ import annotations

import math

import numpy as np
import scipy.sparse as sps
import scipy.sparse.linalg as spla

from numeric.input.precision import check_dps, result, to_ctx, working

__all__ = ["Tessellation", "PatternError", "InfeasiblePatternError", "ConvergenceError",
           "slerp", "geodesic_distance"]


class PatternError(ValueError):
    """Base class of the pattern errors (a ValueError)."""


class InfeasiblePatternError(PatternError):
    """Cut ratios outside (0, 1) or a solved pattern with folded / overlapping panels."""


class ConvergenceError(PatternError):
    """The Newton iteration for the pattern did not converge."""


# ----------------------------------------------------------------------------------------
# arithmetic back ends: float arrays, forward-mode duals, mpmath object arrays
# ----------------------------------------------------------------------------------------
class _Dual:
    """Vectorised forward-mode dual numbers: value ``v`` (n,) and derivatives ``d`` (n, m)."""

    __slots__ = ("v", "d")
    __array_priority__ = 100

    def __init__(self, v, d):
        self.v = v
        self.d = d

    def _lift(self, o):
        if isinstance(o, _Dual):
            return o
        return _Dual(np.asarray(o, dtype=float) * np.ones_like(self.v), np.zeros_like(self.d))

    def __add__(self, o):
        o = self._lift(o)
        return _Dual(self.v + o.v, self.d + o.d)

    __radd__ = __add__

    def __sub__(self, o):
        o = self._lift(o)
        return _Dual(self.v - o.v, self.d - o.d)

    def __rsub__(self, o):
        return self._lift(o) - self

    def __neg__(self):
        return _Dual(-self.v, -self.d)

    def __mul__(self, o):
        o = self._lift(o)
        return _Dual(self.v * o.v, self.d * o.v[:, None] + o.d * self.v[:, None])

    __rmul__ = __mul__

    def __truediv__(self, o):
        o = self._lift(o)
        q = self.v / o.v
        return _Dual(q, (self.d - o.d * q[:, None]) / o.v[:, None])

    def __rtruediv__(self, o):
        return self._lift(o) / self


class _FloatLib:
    sqrt = staticmethod(np.sqrt)
    sin = staticmethod(np.sin)
    atan2 = staticmethod(np.arctan2)


class _DualLib:
    @staticmethod
    def sqrt(x):
        s = np.sqrt(x.v)
        return _Dual(s, x.d / (2 * s)[:, None])

    @staticmethod
    def sin(x):
        return _Dual(np.sin(x.v), x.d * np.cos(x.v)[:, None])

    @staticmethod
    def atan2(y, x):
        r2 = x.v * x.v + y.v * y.v
        return _Dual(np.arctan2(y.v, x.v), (y.d * x.v[:, None] - x.d * y.v[:, None]) / r2[:, None])


class _MpLib:
    def __init__(self, ctx):
        self.ctx = ctx
        self.sqrt = np.frompyfunc(ctx.sqrt, 1, 1)
        self.sin = np.frompyfunc(ctx.sin, 1, 1)
        self.atan2 = np.frompyfunc(ctx.atan2, 2, 1)


def _sinc_k(lib, z, K, rk):
    """sin(sqrt(K) z) / (sqrt(K) z), 1 for K = 0."""
    if K == 0:
        return 1
    return lib.sin(z * rk) / (z * rk)


def geodesic_distance(lib, up, vp, uq, vq, K, rk):
    """Geodesic distance of two points given by physical gnomonic coordinates (any K >= 0)."""
    du, dv = up - uq, vp - vq
    if K == 0:
        return lib.sqrt(du * du + dv * dv)
    cross = up * vq - vp * uq
    s = lib.sqrt(du * du + dv * dv + K * (cross * cross))
    return lib.atan2(rk * s, 1 + K * (up * uq + vp * vq)) / rk


def slerp(lib, up, vp, uq, vq, t, K, rk):
    """Point at arc-length fraction ``t`` from P to Q along the geodesic (gnomonic coords).

    On the unit sphere slerp is ``(sin((1-t)th) P + sin(t th) Q)/sin th``; dividing the
    gnomonic ratio y/x by th gives the weights below, which are regular at K = 0 (linear
    interpolation) and at th -> 0.
    """
    d = geodesic_distance(lib, up, vp, uq, vq, K, rk)
    w1 = (1 - t) * _sinc_k(lib, (1 - t) * d, K, rk)
    w2 = t * _sinc_k(lib, t * d, K, rk)
    if K != 0:
        w1 = w1 / lib.sqrt(1 + K * (up * up + vp * vp))
        w2 = w2 / lib.sqrt(1 + K * (uq * uq + vq * vq))
    s = w1 + w2
    return (w1 * up + w2 * uq) / s, (w1 * vp + w2 * vq) / s


def _to_point(u, v, K):
    """Gnomonic physical coordinates -> 3D point (float arrays)."""
    u = np.asarray(u, dtype=float)
    v = np.asarray(v, dtype=float)
    if K == 0:
        return np.stack([u, v, np.zeros_like(u)], axis=-1)
    rk = math.sqrt(K)
    n = np.sqrt(1 + K * (u * u + v * v))
    return np.stack([np.ones_like(u) / rk, u, v], axis=-1) / n[..., None]


# ----------------------------------------------------------------------------------------
# combinatorics
# ----------------------------------------------------------------------------------------
def _is_hinge_boundary(p, q, M, N):
    if p == 0 and 0 < q < N:
        return q % 2 == 1
    if p == M and 0 < q < N:
        return (M + q) % 2 == 1
    if q == 0 and 0 < p < M:
        return p % 2 == 0
    if q == N and 0 < p < M:
        return (p + N) % 2 == 0
    return False


class _Layout:
    """Index tables of an M x N pattern (independent of the geometry)."""

    def __init__(self, M, N):
        self.M, self.N = M, N
        self.vid = {}          # (p, q, 0|1) -> vertex id; 0 = x (X1), 1 = x' (X2)
        nv = 0
        self.boundary = []     # vertex ids of boundary nodes, with (p, q)
        for q in range(N + 1):
            for p in range(M + 1):
                if 0 < p < M and 0 < q < N:
                    self.vid[(p, q, 0)] = nv
                    self.vid[(p, q, 1)] = nv + 1
                    nv += 2
                else:
                    self.vid[(p, q, 0)] = self.vid[(p, q, 1)] = nv
                    self.boundary.append((nv, p, q))
                    nv += 1
        self.nv = nv
        self.nodes = [(p, q) for q in range(1, N) for p in range(1, M)]
        self.node_index = {n: k for k, n in enumerate(self.nodes)}
        # slit ends
        self.f2, self.f1, self.x1, self.x2 = [], [], [], []
        for p, q in self.nodes:
            if (p + q) % 2 == 0:
                self.f2.append(self.vid[(p - 1, q, 0)])
                self.f1.append(self.vid[(p + 1, q, 1)])
            else:
                self.f2.append(self.vid[(p, q - 1, 1)])
                self.f1.append(self.vid[(p, q + 1, 0)])
            self.x1.append(self.vid[(p, q, 0)])
            self.x2.append(self.vid[(p, q, 1)])
        self.f2, self.f1, self.x1, self.x2 = map(np.array, (self.f2, self.f1, self.x1, self.x2))
        # unknowns: interior vertices
        self.free = np.array(sorted(set(self.x1.tolist()) | set(self.x2.tolist())), dtype=int)
        self.unk = -np.ones(nv, dtype=int)
        self.unk[self.free] = np.arange(len(self.free))
        # panels and their corner vertex ids (BL, BR, TR, TL)
        self.panel_ids = [(i, j) for j in range(1, N + 1) for i in range(1, M + 1)]
        self.panel_index = {pid: k for k, pid in enumerate(self.panel_ids)}
        self.panel_vertices = np.array([[self._corner_vid(i - 1, j - 1, "BL"),
                                         self._corner_vid(i, j - 1, "BR"),
                                         self._corner_vid(i, j, "TR"),
                                         self._corner_vid(i - 1, j, "TL")]
                                        for (i, j) in self.panel_ids], dtype=int)
        self._build_voids()

    def _corner_vid(self, p, q, role):
        """Vertex of node (p, q) seen from the panel for which the node is corner ``role``."""
        if not (0 < p < self.M and 0 < q < self.N):
            return self.vid[(p, q, 0)]
        even = (p + q) % 2 == 0
        if even:
            which = 0 if role in ("TR", "TL") else 1
        else:
            which = 0 if role in ("TL", "BL") else 1
        return self.vid[(p, q, which)]

    def _build_voids(self):
        """Per void: the panels on sides a, b, c, d and the four vertices F2, X1, F1, X2."""
        P = self.panel_index
        self.void_panels = []
        self.void_vertices = []
        for k, (p, q) in enumerate(self.nodes):
            if (p + q) % 2 == 0:
                pan = (P[(p, q)], P[(p + 1, q)], P[(p + 1, q + 1)], P[(p, q + 1)])
            else:
                pan = (P[(p + 1, q)], P[(p + 1, q + 1)], P[(p, q + 1)], P[(p, q)])
            self.void_panels.append(pan)
            self.void_vertices.append((int(self.f2[k]), int(self.x1[k]),
                                       int(self.f1[k]), int(self.x2[k])))
        # hinges: vertex shared by two panels; for each void vertex the (next, prev) panels
        # (next holds the void edge towards the following vertex of F2 X1 F1 X2)
        self.hinge_of = {}     # frozenset(panels) -> vertex id
        self.hinge_voids = {}  # vertex id -> list of (void k, role r, next panel, prev panel)
        for k, pan in enumerate(self.void_panels):
            A, B, C, D = pan
            nxt_prev = ((A, D), (B, A), (C, B), (D, C))  # roles F2, X1, F1, X2
            for r in range(4):
                v = self.void_vertices[k][r]
                nx, pv = nxt_prev[r]
                self.hinge_voids.setdefault(v, []).append((k, r, nx, pv))
                key = frozenset((nx, pv))
                if self.hinge_of.get(key, v) != v:
                    raise AssertionError("two hinges between one pair of panels")
                self.hinge_of[key] = v
        for key, v in self.hinge_of.items():
            a, b = sorted(key)
            ca = list(self.panel_vertices[a]).index(v)
            cb = list(self.panel_vertices[b]).index(v)
            if self.panel_vertices[a][ca] != self.panel_vertices[b][cb]:
                raise AssertionError("hinge corner mismatch")
        self.hinges = sorted(self.hinge_of.values())


# ----------------------------------------------------------------------------------------
# the tessellation
# ----------------------------------------------------------------------------------------
def _real_or_pattern_error(value, name, allowed):
    """``value`` as a float; not a finite real number -> PatternError naming it."""
    from numeric.input.numbers import real_input_float

    try:
        return float(real_input_float(value, name, allowed))
    except ValueError as exc:
        raise PatternError(str(exc)) from None


def _ratio_grid(k, M, N, name):
    from numeric.input.numbers import real_input_float

    try:
        arr = real_input_float(k, f"cut ratio {name}", "(0, 1) (scalar or (M-1, N-1) array)")
    except ValueError as exc:
        raise InfeasiblePatternError(str(exc)) from None
    if arr.ndim == 0:
        arr = np.full((M - 1, N - 1), float(arr))
    if arr.shape != (M - 1, N - 1):
        raise InfeasiblePatternError(
            f"{name} must be a scalar or an array of shape (M-1, N-1) = {(M - 1, N - 1)}, "
            f"got shape {arr.shape}")
    if not np.all(np.isfinite(arr)) or np.any(arr <= 0) or np.any(arr >= 1):
        raise InfeasiblePatternError(f"cut ratios {name} must lie in the open interval (0, 1)")
    return arr


class Tessellation:
    """An undeployed M x N SQK pattern (see the module docstring for the conventions).

    Build with :meth:`square`.  Attributes: ``K, M, N, side, kb, kd`` (``(M-1, N-1)`` arrays
    indexed ``[p-1, q-1]``), ``residual`` (max abs residual of the pattern equations reached,
    a length; mpmath with ``dps``), ``dps``, ``G`` (float gnomonic coordinates of all
    vertices), ``Gmp`` (the same at ``dps`` digits, when polished).

    >>> import math
    >>> t = Tessellation.square(3, 3, math.pi / 3, 1, kb=0.4)   # main text Fig. 2(b)
    >>> t.residual < 1e-15
    True
    >>> [round(float(x), 12) for x in t.compatible_states()]
    [-1.0, 1.0]
    """

    def __init__(self, M, N, side, K, kb, kd, tB, tU, tL, tR, dps=None, guess=None,
                 raw=None):
        self.M, self.N = int(M), int(N)
        self.side = side
        self.K = K
        self.dps = check_dps(dps)
        self.kb = np.array(kb, dtype=float)
        self.kd = np.array(kd, dtype=float)
        self._kb_exact, self._kd_exact = raw if raw is not None else (kb, kd)
        self.t_boundary = {"B": tB, "U": tU, "L": tL, "R": tR}
        self.layout = _Layout(self.M, self.N)
        self._boundary_points()
        self._solve(guess)
        if self.dps is not None:
            self._polish(self.dps)
        self._check_panels()
        self._slit_cache = {}

    # ------------------------------------------------------------------ construction
    @classmethod
    def square(cls, M, N, side, K, kb=0.5, kd=None, boundary=None, dps=None):
        """The undeployed M x N pattern on the spherical square of side ``side``.

        Corners eq:supp-sp-BVC on the sphere of radius ``1/sqrt(K)`` (side ``side``, i.e.
        angular side ``side*sqrt(K)``, must satisfy ``side*sqrt(K) < pi/2``); ``K = 0`` is the
        plane square.  Boundary vertices eq:supp-sp-BV with uniform ``t`` by default, or
        ``boundary={"B": tB, "U": tU, "L": tL, "R": tR}`` (sequences ``0 = t_0 < ... < t_n =
        1`` of lengths M+1, M+1, N+1, N+1).  Cut ratios ``kb``, ``kd`` (scalars or ``(M-1,
        N-1)`` arrays, ``kd=None`` means ``kd = kb``) in (0, 1).  ``dps`` polishes the
        vertices to ``dps`` digits.
        """
        if isinstance(M, bool) or isinstance(N, bool) or int(M) != M or int(N) != N:
            raise PatternError(f"M and N must be integers >= 2, got {M!r}, {N!r}")
        M, N = int(M), int(N)
        if M < 2 or N < 2:
            raise PatternError(f"M and N must be >= 2 (M or N = 2 is a strip), got {M} x {N}")
        if M * N > 250000:
            raise PatternError(f"pattern too large: {M} x {N} (at most 250000 panels)")
        Kf = _real_or_pattern_error(K, "K", "[0, inf)")
        sf = _real_or_pattern_error(side, "side", "(0, pi/(2 sqrt(K)))")
        if not (math.isfinite(Kf) and Kf >= 0):
            raise PatternError(f"K must be a finite number >= 0, got {K!r}")
        if not (math.isfinite(sf) and sf > 0):
            raise PatternError(f"side must be a positive number, got {side!r}")
        if Kf > 0 and not sf * math.sqrt(Kf) < math.pi / 2:
            raise PatternError(
                f"side*sqrt(K) must be < pi/2 for the square of eq:supp-sp-BVC "
                f"(phi_0 = arcsin(tan(s/2))), got {sf * math.sqrt(Kf)}")
        kb_arr = _ratio_grid(kb, M, N, "kb")
        kd_arr = kb_arr.copy() if kd is None else _ratio_grid(kd, M, N, "kd")
        tB, tU, tL, tR = cls._boundary_ts(boundary, M, N)
        raw = (kb, kb if kd is None else kd)
        return cls(M, N, side, K, kb_arr, kd_arr, tB, tU, tL, tR, dps=dps, raw=raw)

    @staticmethod
    def _boundary_ts(boundary, M, N):
        uniM = [i / M for i in range(M + 1)]
        uniN = [j / N for j in range(N + 1)]
        out = {"B": uniM, "U": uniM, "L": uniN, "R": uniN}
        if boundary is not None:
            if not isinstance(boundary, dict) or not set(boundary) <= {"B", "U", "L", "R"}:
                raise PatternError("boundary must be a dict with keys among 'B', 'U', 'L', 'R'")
            for key, ts in boundary.items():
                n = M if key in "BU" else N
                ts = [float(t) for t in ts]
                if len(ts) != n + 1 or ts[0] != 0 or ts[-1] != 1 or any(
                        not b > a for a, b in zip(ts, ts[1:])):
                    raise PatternError(
                        f"boundary[{key!r}] must be {n + 1} numbers 0 = t_0 < ... < t_{n} = 1")
                out[key] = ts
        return out["B"], out["U"], out["L"], out["R"]

    def with_ratios(self, kb, kd, dps=None):
        """The pattern with the same boundary and new cut ratios."""
        kb_arr = _ratio_grid(kb, self.M, self.N, "kb")
        kd_arr = _ratio_grid(kd, self.M, self.N, "kd")
        t = self.t_boundary
        return Tessellation(self.M, self.N, self.side, self.K, kb_arr, kd_arr, t["B"], t["U"],
                            t["L"], t["R"], dps=dps, guess=self.G)

    # ------------------------------------------------------------------ boundary
    @staticmethod
    def _corners_gnomonic(m, K, rk, s):
        """Corners LB, RB, RU, LU of eq:supp-sp-BVC in gnomonic coordinates (``m`` = math or
        an mpmath context).  theta_0 = s/2, sin(phi_0) = tan(theta_0): y/x = -+tan(phi_0),
        z/x = -+tan(theta_0)/cos(phi_0); both equal tan(theta_0)/sqrt(1 - tan^2 theta_0)."""
        if K == 0:
            h = s / 2
            return {"LB": (-h, -h), "RB": (h, -h), "RU": (h, h), "LU": (-h, h)}
        tan_th = m.tan(s * rk / 2)
        u = tan_th / m.sqrt(1 - tan_th * tan_th) / rk
        return {"LB": (-u, -u), "RB": (u, -u), "RU": (u, u), "LU": (-u, u)}

    def _boundary_points(self):
        L = self.layout
        K = float(self.K)
        rk = math.sqrt(K)
        s = float(self.side)
        cor = self._corners_gnomonic(math, K, rk, s)
        self.G = np.zeros((L.nv, 2))
        for v, p, q in L.boundary:
            self.G[v] = self._boundary_point(_FloatLib, cor, p, q, K, rk)

    def _boundary_point(self, lib, cor, p, q, K, rk):
        M, N = self.M, self.N
        t = self.t_boundary
        if q == 0:
            a, b, tt = cor["LB"], cor["RB"], t["B"][p]
        elif q == N:
            a, b, tt = cor["LU"], cor["RU"], t["U"][p]
        elif p == 0:
            a, b, tt = cor["LB"], cor["LU"], t["L"][q]
        else:
            a, b, tt = cor["RB"], cor["RU"], t["R"][q]
        if tt == 0:
            return a
        if tt == 1:
            return b
        arr = lambda x: np.array([x], dtype=object)
        if lib is _FloatLib:
            u, v = slerp(lib, np.array([a[0]]), np.array([a[1]]), np.array([b[0]]),
                         np.array([b[1]]), np.array([tt]), K, rk)
            return float(u[0]), float(v[0])
        u, v = slerp(lib, arr(a[0]), arr(a[1]), arr(b[0]), arr(b[1]),
                     to_ctx(lib.ctx, tt), K, rk)
        return u[0], v[0]

    # ------------------------------------------------------------------ equations
    def _stack(self):
        L = self.layout
        tgt = np.concatenate([L.x1, L.x2])
        e2 = np.concatenate([L.f2, L.f2])
        e1 = np.concatenate([L.f1, L.f1])
        kb = np.array([self.kb[p - 1, q - 1] for p, q in L.nodes])
        kd = np.array([self.kd[p - 1, q - 1] for p, q in L.nodes])
        t = np.concatenate([1 - kb, kd])
        return tgt, e2, e1, t

    def _residual(self, G):
        tgt, e2, e1, t = self._stack()
        K = float(self.K)
        rk = math.sqrt(K)
        u, v = slerp(_FloatLib, G[e2, 0], G[e2, 1], G[e1, 0], G[e1, 1], t, K, rk)
        return np.stack([G[tgt, 0] - u, G[tgt, 1] - v], axis=1)

    def _jacobian(self, G):
        """Sparse Jacobian of the residual w.r.t. the free coordinates (exact, forward AD)."""
        L = self.layout
        tgt, e2, e1, t = self._stack()
        K = float(self.K)
        rk = math.sqrt(K)
        n = len(t)
        eye = np.eye(4)
        dv = [_Dual(G[e2, 0], np.tile(eye[0], (n, 1))), _Dual(G[e2, 1], np.tile(eye[1], (n, 1))),
              _Dual(G[e1, 0], np.tile(eye[2], (n, 1))), _Dual(G[e1, 1], np.tile(eye[3], (n, 1)))]
        u, v = slerp(_DualLib, *dv, t, K, rk)
        nf = len(L.free)
        rows, cols, vals = [], [], []
        eq = np.arange(n)
        # identity part
        for c in range(2):
            rows.append(2 * eq + c)
            cols.append(2 * L.unk[tgt] + c)
            vals.append(np.ones(n))
        for c, out in enumerate((u, v)):
            for m, (vert, coord) in enumerate(((e2, 0), (e2, 1), (e1, 0), (e1, 1))):
                ok = L.unk[vert] >= 0
                rows.append(2 * eq[ok] + c)
                cols.append(2 * L.unk[vert[ok]] + coord)
                vals.append(-out.d[ok, m])
        J = sps.csc_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                           shape=(2 * n, 2 * nf))
        return J

    def _solve(self, guess=None, maxit=60):
        L = self.layout
        free = L.free
        scale = float(self.side)
        if guess is not None:
            G = np.array(guess, dtype=float)
        else:
            G = self.G.copy()
            # bilinear guess in the chart, then the K = 0 (linear) solution as start
            M, N = self.M, self.N
            for (p, q) in L.nodes:
                for w in (0, 1):
                    G[L.vid[(p, q, w)]] = [(p / M - 0.5) * scale, (q / N - 0.5) * scale]
            K_true = self.K
            self.K = 0.0
            try:
                G = self._newton(G, maxit=3)
            finally:
                self.K = K_true
        self.G = self._newton(G, maxit=maxit)

    def _newton(self, G, maxit):
        L = self.layout
        free = L.free
        scale = float(self.side)
        tol = 4e-16 * scale * max(1, self.M, self.N)
        R = self._residual(G)
        r = np.max(np.abs(R))
        for it in range(maxit):
            if r <= tol:
                break
            J = self._jacobian(G)
            try:
                lu = spla.splu(J)
            except RuntimeError as exc:
                raise ConvergenceError(f"singular Jacobian of the pattern equations: {exc}") \
                    from None
            step = lu.solve(R.reshape(-1))
            lam = 1.0
            while True:
                Gn = G.copy()
                Gn[free] -= lam * step.reshape(-1, 2)
                with np.errstate(all="ignore"):
                    Rn = self._residual(Gn)
                rn = np.max(np.abs(Rn)) if np.all(np.isfinite(Rn)) else np.inf
                if rn < r or lam < 1e-3 or rn <= tol:
                    break
                lam /= 2
            if not np.isfinite(rn):
                raise ConvergenceError("pattern Newton iteration left the domain (non-finite "
                                       "residual); the cut ratios are probably infeasible")
            if rn >= r and r < 1e3 * tol:
                break
            G, R, r = Gn, Rn, rn
        self._lu_G = G
        self.residual = float(r)
        if not r <= 1e3 * tol:
            raise ConvergenceError(
                f"pattern equations did not converge (residual {r:.3e} after {maxit} Newton "
                f"steps); the cut ratios are probably infeasible")
        return G

    # ------------------------------------------------------------------ mp polish
    def _polish(self, dps):
        L = self.layout
        J = self._jacobian(self.G)
        lu = spla.splu(J)
        tgt, e2, e1, t = self._stack()
        free = L.free
        with working(dps) as ctx:
            lib = _MpLib(ctx)
            K = to_ctx(ctx, self.K)
            rk = ctx.sqrt(K)
            s = to_ctx(ctx, self.side)
            cor = self._corners_gnomonic(ctx, K, rk, s)
            Gm = np.empty((L.nv, 2), dtype=object)
            for i in range(L.nv):
                Gm[i, 0] = ctx.mpf(float(self.G[i, 0]))
                Gm[i, 1] = ctx.mpf(float(self.G[i, 1]))
            for v, p, q in L.boundary:
                b = self._boundary_point(lib, cor, p, q, K, rk)
                Gm[v, 0], Gm[v, 1] = b
            kbm = np.empty((self.M - 1, self.N - 1), dtype=object)
            kdm = np.empty((self.M - 1, self.N - 1), dtype=object)
            for p in range(self.M - 1):
                for q in range(self.N - 1):
                    kbm[p, q] = to_ctx(ctx, _entry(self._kb_exact, p, q))
                    kdm[p, q] = to_ctx(ctx, _entry(self._kd_exact, p, q))
            kbv = np.array([kbm[p - 1, q - 1] for p, q in L.nodes], dtype=object)
            kdv = np.array([kdm[p - 1, q - 1] for p, q in L.nodes], dtype=object)
            tm = np.concatenate([1 - kbv, kdv])
            target = ctx.mpf(10) ** (-(dps + 2)) * s
            r = None
            for it in range(dps // 8 + 8):
                u, v = slerp(lib, Gm[e2, 0], Gm[e2, 1], Gm[e1, 0], Gm[e1, 1], tm, K, rk)
                R = np.stack([Gm[tgt, 0] - u, Gm[tgt, 1] - v], axis=1)
                r_new = max(abs(x) for x in R.reshape(-1))
                if r is not None and r_new >= r and r_new > target:
                    raise ConvergenceError(f"mpmath polish stalled at residual {r_new}")
                r = r_new
                if r <= target:
                    break
                step = lu.solve(np.array([float(x) for x in R.reshape(-1)]))
                # the float step carries ~16 digits of the (tiny) correction
                Gm[free] = Gm[free] - np.array([ctx.mpf(float(x)) for x in step],
                                               dtype=object).reshape(-1, 2)
            if r > target:
                raise ConvergenceError(f"mpmath polish did not reach {dps} digits (residual {r})")
            self.residual = result(r, dps)
            self.Gmp = np.empty_like(Gm)
            for i in range(L.nv):
                for c in range(2):
                    self.Gmp[i, c] = result(Gm[i, c], dps)
            self.G = np.array([[float(x) for x in row] for row in Gm])
            self.Kmp = result(K, dps)

    # ------------------------------------------------------------------ checks
    def _check_panels(self):
        pts = self.G[self.layout.panel_vertices]          # (P, 4, 2) gnomonic: convex iff
        e = np.roll(pts, -1, axis=1) - pts                 # the spherical panel is convex
        cr = e[:, :, 0] * np.roll(e, -1, axis=1)[:, :, 1] - e[:, :, 1] * np.roll(e, -1, axis=1)[:, :, 0]
        bad = np.where(np.min(cr, axis=1) <= 0)[0]
        if len(bad):
            pid = self.layout.panel_ids[bad[0]]
            raise InfeasiblePatternError(
                f"infeasible cut ratios: panel P{list(pid)} is folded or not convex "
                f"({len(bad)} bad panels); panels must be convex quadrilaterals")

    # ------------------------------------------------------------------ data contract
    @property
    def panel_ids(self):
        return list(self.layout.panel_ids)

    def points(self, dps=None):
        """All vertices as 3D points, shape (nv, 3) (float) ."""
        return _to_point(self.G[:, 0], self.G[:, 1], float(self.K))

    def corners(self):
        """Undeployed corners, numpy (P, 4, 3), panel order ``panel_ids``, corners BL BR TR TL."""
        return self.points()[self.layout.panel_vertices]

    def hinges(self):
        """Pairs ((panel, corner), (panel, corner)) that are one hinge vertex."""
        out = []
        pv = self.layout.panel_vertices
        for key, v in sorted(self.layout.hinge_of.items(), key=lambda kv: kv[1]):
            a, b = sorted(key)
            out.append(((int(a), int(list(pv[a]).index(v))), (int(b), int(list(pv[b]).index(v)))))
        return out

    @property
    def omega_node(self):
        return (min(2, self.M - 1), min(2, self.N - 1))

    def omega_triple(self):
        """(panel, corner) of F2, X1, F1 of the omega slit: cos(omega) = eta(F2, X1, F1)."""
        L = self.layout
        k = L.node_index[self.omega_node]
        A, B, C, D = L.void_panels[k]
        f2, x1, f1, _ = L.void_vertices[k]
        pv = L.panel_vertices
        return ((int(A), int(list(pv[A]).index(f2))), (int(A), int(list(pv[A]).index(x1))),
                (int(B), int(list(pv[B]).index(f1))))

    # ------------------------------------------------------------------ slit geometry
    def slit_sides(self, node, dps=None):
        """(a, b, c, d) of the slit at interior node ``(p, q)``; a+b = c+d = |F2 F1|."""
        key = (tuple(node), dps)
        if key in self._slit_cache:
            return self._slit_cache[key]
        L = self.layout
        if tuple(node) not in L.node_index:
            raise ValueError(f"no slit at node {node}: interior nodes are 1..M-1 x 1..N-1")
        k = L.node_index[tuple(node)]
        p, q = node
        f2, f1 = L.f2[k], L.f1[k]
        if dps is None:
            K = float(self.K)
            G = self.G
            lt = float(geodesic_distance(_FloatLib, G[f2, 0], G[f2, 1], G[f1, 0], G[f1, 1], K,
                                         math.sqrt(K)))
            kb, kd = float(self.kb[p - 1, q - 1]), float(self.kd[p - 1, q - 1])
            b, d = kb * lt, kd * lt
            out = (lt - b, b, lt - d, d)
        else:
            if getattr(self, "Gmp", None) is None or self.dps < dps:
                raise ValueError(f"pattern was solved at dps={self.dps}; build it with "
                                 f"dps>={dps} for slit sides at {dps} digits")
            with working(dps) as ctx:
                K = to_ctx(ctx, self.K)
                G = self.Gmp
                c = [to_ctx(ctx, x) for x in (G[f2, 0], G[f2, 1], G[f1, 0], G[f1, 1])]
                lt = geodesic_distance(_MpLib(ctx), *c, K, ctx.sqrt(K))
                kb = to_ctx(ctx, _entry(self._kb_exact, p - 1, q - 1))
                kd = to_ctx(ctx, _entry(self._kd_exact, p - 1, q - 1))
                b, d = kb * lt, kd * lt
                out = tuple(result(x, dps) for x in (lt - b, b, lt - d, d))
        self._slit_cache[key] = out
        return out

    def cut_ratios(self, measured=False):
        """(kb, kd) arrays (M-1, N-1); ``measured=True`` measures them on the solved vertices."""
        if not measured:
            return self.kb.copy(), self.kd.copy()
        L = self.layout
        K = float(self.K)
        rk = math.sqrt(K)
        G = self.G
        dist = lambda i, j: geodesic_distance(_FloatLib, G[i, 0], G[i, 1], G[j, 0], G[j, 1], K, rk)
        kb = np.zeros((self.M - 1, self.N - 1))
        kd = np.zeros_like(kb)
        for k, (p, q) in enumerate(L.nodes):
            lt = dist(L.f2[k], L.f1[k])
            kb[p - 1, q - 1] = dist(L.x1[k], L.f1[k]) / lt
            kd[p - 1, q - 1] = dist(L.x2[k], L.f2[k]) / lt
        return kb, kd

    def great_circle_residual(self):
        """max |(F2 x X) . F1| over division vertices (eq:supp-sp-EqSys-2), unit sphere."""
        L = self.layout
        P = _to_point(self.G[:, 0], self.G[:, 1], float(self.K))
        if self.K != 0:
            P = P * math.sqrt(float(self.K))
        else:
            P = np.concatenate([P[:, :2], np.ones((len(P), 1))], axis=1)
        out = 0.0
        for X in (L.x1, L.x2):
            out = max(out, float(np.max(np.abs(np.einsum("ij,ij->i", np.cross(P[L.f2], P[X]),
                                                               P[L.f1])))))
        return out

    def sm_residuals(self):
        """The SM's equations evaluated literally with its indices, float64.

        Returns ``(f_tilde, f_hat)``: max |f~^m_{i,j}| of eq:supp-sp-EqSys-1 (scaled
        geodesic distances ``d_g = arccos(v1.v2/(|v1||v2|))`` on the unit sphere, plane
        distances for K = 0) and max |f^^m_{i,j}| of eq:supp-sp-EqSys-2 (triple products of
        unit vectors; for K = 0 of the lifted points (x, y, 1)), with the boundary
        eq:supp-sp-EqSysBC (x = x' at boundary nodes).  An independent check of the
        convention of this module against the printed system.
        """
        K = float(self.K)
        P = _to_point(self.G[:, 0], self.G[:, 1], K)
        if K > 0:
            P = P * math.sqrt(K)
        else:
            P = np.concatenate([P[:, :2], np.ones((len(P), 1))], axis=1)
        vid = self.layout.vid

        def x(i, j):
            return P[vid[(i, j, 0)]]

        def xp(i, j):
            return P[vid[(i, j, 1)]]

        def dg(u, v):
            if K == 0:
                return float(np.linalg.norm(u[:2] - v[:2]))
            return math.acos(max(-1.0, min(1.0, float(u @ v / np.linalg.norm(u) /
                                                      np.linalg.norm(v)))))

        ft = fh = 0.0
        for (i, j) in self.layout.nodes:
            kb, kd = self.kb[i - 1, j - 1], self.kd[i - 1, j - 1]
            if (i + j) % 2 == 0:
                f1 = dg(x(i, j), xp(i + 1, j)) - kb * dg(x(i - 1, j), xp(i + 1, j))
                f2 = dg(xp(i, j), x(i - 1, j)) - kd * dg(xp(i + 1, j), x(i - 1, j))
                h1 = np.cross(xp(i + 1, j), x(i, j)) @ x(i - 1, j)
                h2 = np.cross(x(i - 1, j), xp(i, j)) @ xp(i + 1, j)
            else:
                f1 = dg(x(i, j), x(i, j + 1)) - kb * dg(xp(i, j - 1), x(i, j + 1))
                f2 = dg(xp(i, j), xp(i, j - 1)) - kd * dg(x(i, j + 1), xp(i, j - 1))
                h1 = np.cross(x(i, j + 1), x(i, j)) @ xp(i, j - 1)
                h2 = np.cross(xp(i, j - 1), xp(i, j)) @ x(i, j + 1)
            ft = max(ft, abs(f1), abs(f2))
            fh = max(fh, abs(float(h1)), abs(float(h2)))
        return ft, fh

    # ------------------------------------------------------------------ delegation
    def deploy(self, cos_omega, dps=None):
        """The relaxed tessellation at ``cos(omega)`` (see :mod:`numeric.patterns.kinematics`)."""
        from numeric.patterns.kinematics import deploy

        return deploy(self, cos_omega, dps=dps)

    def loop(self, dps=None):
        """The :class:`numeric.loop.Loop` of the four slits around ``P[2,2]`` in ``cos(omega)``
        (``dps``: slit sides at that precision; needs a pattern built with ``dps``)."""
        from numeric.patterns.kinematics import loop_of

        return loop_of(self, dps)

    def slits(self, dps=None):
        """The four loop slits (``Slit`` objects), in the order of :meth:`loop`."""
        from numeric.patterns.kinematics import loop_slits

        return loop_slits(self, dps)

    def compatible_states(self, dps=None):
        """All compatible cos(omega*) (1 or 2 values, -1 always included)."""
        from numeric.patterns.kinematics import compatible_states

        return compatible_states(self, dps=dps)

    def design(self, cos_omega_star, **kw):
        """Pattern near the given cut ratios compatible at cos(omega*) (eq:supp-sp-opt-loop)."""
        from numeric.patterns.design import design

        return design(self, cos_omega_star, **kw)

    def energy_path(self, cos_omegas, model="multispring", dps=None, **kw):
        """Energy along the deployment path (SM Sec. VI): see :func:`numeric.energy.energy_path`."""
        from numeric.patterns.energy import energy_path

        return energy_path(self, cos_omegas, model=model, dps=dps, **kw)

    def to_json(self):
        from numeric.exports.export import pattern_json

        return pattern_json(self)

    def to_obj(self):
        from numeric.exports.export import obj_text

        return obj_text(self.corners(), self.panel_ids)

    def plot(self, path, view="pattern", title=None):
        """PNG of the undeployed panels (``view`` = "pattern" or "3d")."""
        from numeric.exports.export import plot

        return plot(self.corners(), self.K, path, view=view, title=title)

    def __repr__(self):
        return (f"Tessellation.square(M={self.M}, N={self.N}, side={self.side!r}, K={self.K!r}; "
                f"residual={float(self.residual):.2e})")


def _entry(k, p, q):
    """Entry of a cut-ratio argument (scalar, nested list or array), keeping exact types."""
    if np.ndim(k) == 0:
        return k.item() if isinstance(k, np.ndarray) else k
    v = k[p][q] if not isinstance(k, np.ndarray) else k[p, q]
    return v.item() if isinstance(v, np.generic) else v
