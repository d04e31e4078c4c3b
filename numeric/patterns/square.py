"""Undeployed M x N SQK patterns on the spherical square (SM Sec. IV, eq:supp-sp-EqSys-1,
eq:supp-sp-EqSys-2, eq:supp-sp-EqSysBC; boundary eq:supp-sp-BVC, eq:supp-sp-BV).

:class:`SquarePattern` is the geometry alone (vertices, panels, hinges, slit sides); the
public class :class:`numeric.patterns.pattern.Tessellation` adds deployment, design, energy
and exports on top of it.

Geometry and index convention
-----------------------------
Defined by the geometry (:mod:`numeric.patterns.layout`); the SM's printed system
eq:supp-sp-EqSys-1/2 with its own indices holds on the solved vertices
(:meth:`SquarePattern.sm_residuals`).  Panels ``P[i,j]``, ``i = 1..M`` (columns, left to
right), ``j = 1..N`` (rows, bottom to top).  *Nodes* ``(p, q)``, ``p = 0..M``, ``q = 0..N``
are the grid points; node ``(p, q)`` is the top-right corner of ``P[p,q]``.  Every interior
node ``1 <= p <= M-1, 1 <= q <= N-1`` carries one slit ``C[p,q]``, a geodesic arc ``F2 -> F1``
divided at two vertices ``X1 = x[p,q]`` and ``X2 = x'[p,q]``:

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

The pattern is determined by the boundary and the cut ratios (:mod:`numeric.patterns.solver`:
each division vertex is the point at arc-length fraction ``1 - k^b`` (``X1``) or ``k^d``
(``X2``) along the geodesic from ``F2`` to ``F1``).  Coordinates: physical gnomonic
coordinates (:mod:`numeric.patterns.geodesic`).

Data contract (stable; numeric.patterns.energy and numeric.exports rely on it)
------------------------------------------------------------------------------
* ``tess.K, tess.M, tess.N, tess.side`` (numbers as given; text is stored parsed).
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
* ``tess.slits()``: the four :class:`numeric.slits.slit.Slit` of the 3 x 3 loop around
  ``P[2,2]`` (the same as ``tess.loop().slits``).
"""
from __future__ import annotations

import math
from fractions import Fraction

import numpy as np

from numeric.input.precision import result, to_ctx, working
from numeric.patterns import checks, solver
from numeric.patterns.errors import InfeasiblePatternError, PatternError
from numeric.patterns.geodesic import FloatLib, MpLib, geodesic_distance, root_k, to_point
from numeric.patterns.inputs import (MAX_PANELS, MAX_SIDE, MIN_SIDE, dps_arg, exact_grid,
                                     exact_value, progress_arg, ratio_grid, real_arg, size_arg)
from numeric.patterns.layout import Layout
from numeric.patterns.progress import Progress

__all__ = ["SquarePattern", "MAX_HYPERBOLIC_SIDE"]

#: largest side * sqrt(-K) of a pattern on the hyperboloid (K < 0): the Klein coordinates of
#: its corners keep 1 + K (U^2 + V^2) >= 0.03, so float64 keeps its digits
MAX_HYPERBOLIC_SIDE = 4.0


class SquarePattern:
    """An undeployed M x N SQK pattern (geometry only; module docstring for conventions).

    Build with :meth:`square`.  Attributes: ``K, M, N, side, kb, kd`` (``(M-1, N-1)`` float
    arrays indexed ``[p-1, q-1]``), ``residual`` (max abs residual of the pattern equations
    reached, a length; mpmath with ``dps``), ``dps``, ``G`` (float gnomonic coordinates of all
    vertices), ``Gmp`` (the same at ``dps`` digits, when polished).

    Every argument is checked here (:mod:`numeric.patterns.inputs`): a bad one raises
    :class:`PatternError` (sizes, side, K, boundary, dps) or :class:`InfeasiblePatternError`
    (cut ratios), both ``ValueError`` subclasses naming the argument and its range.
    """

    def __init__(self, M, N, side, K, kb, kd, tB, tU, tL, tR, dps=None, guess=None,
                 raw=None, progress=False, vertices=None):
        M, N = size_arg(M, "M", PatternError), size_arg(N, "N", PatternError)
        if M * N > MAX_PANELS:
            raise PatternError(f"pattern too large: {M} x {N} (at most {MAX_PANELS} panels)")
        self.M, self.N = M, N
        self.dps = dps_arg(dps, PatternError)
        progress = progress_arg(progress, error=PatternError)
        Kf = real_arg(K, "K", "(-inf, inf)", PatternError)
        allowed = (f"[{MIN_SIDE:g}, {MAX_SIDE:g}] with side*sqrt(K) < pi/2 (K > 0) or "
                   f"side*sqrt(-K) <= {MAX_HYPERBOLIC_SIDE:g} (K < 0)")
        sf = real_arg(side, "side", allowed, PatternError)
        if not MIN_SIDE <= sf <= MAX_SIDE:
            raise PatternError(f"side must be a real number in {allowed}, got {sf!r}")
        if Kf > 0 and not sf * math.sqrt(Kf) < math.pi / 2:
            raise PatternError(
                f"side*sqrt(K) must be < pi/2 for the square of eq:supp-sp-BVC "
                f"(phi_0 = arcsin(tan(s/2))), got {sf * math.sqrt(Kf)}")
        if Kf < 0 and not sf * math.sqrt(-Kf) <= MAX_HYPERBOLIC_SIDE:
            raise PatternError(
                f"side*sqrt(-K) must be at most {MAX_HYPERBOLIC_SIDE:g} on the hyperboloid "
                f"(K < 0: the square's corners approach the rim of the Klein disc), got "
                f"{sf * math.sqrt(-Kf)}")
        self.K = Kf if isinstance(K, str) and self.dps is None else exact_value(K, "K",
                                                                                 PatternError)
        self.side = sf if isinstance(side, str) and self.dps is None else \
            exact_value(side, "side", PatternError)
        if vertices is not None:
            if dps is not None:
                raise PatternError("a pattern given by its vertices is float64 (dps=None)")
            kb, kd = self._ratios_of(M, N, Kf, vertices)
        self.kb = ratio_grid(kb, M, N, "kb", InfeasiblePatternError)
        self.kd = self.kb.copy() if kd is None else ratio_grid(kd, M, N, "kd",
                                                               InfeasiblePatternError)
        raw_b, raw_d = raw if raw is not None else (kb, kb if kd is None else kd)
        if self.dps is not None:
            self.kb_exact = exact_grid(raw_b, M, N, "kb", InfeasiblePatternError)
            self.kd_exact = exact_grid(raw_d, M, N, "kd", InfeasiblePatternError)
        else:
            self.kb_exact, self.kd_exact = self.kb.astype(object), self.kd.astype(object)
        self.t_boundary = {key: _boundary_side(ts, key, M if key in "BU" else N)
                           for key, ts in zip("BULR", (tB, tU, tL, tR))}
        self._slit_cache = {}
        with Progress(progress, f"pattern {M}x{N}") as bar:
            bar.postfix("layout")
            self.layout = Layout(M, N)
            self.G = solver.boundary_coordinates(self)
            if vertices is not None:
                self.G, self.residual = self._take_vertices(vertices)
                guess = None
            elif guess is not None:
                guess = np.asarray(guess, dtype=float)
                if guess.shape != self.G.shape:
                    guess = None
            if vertices is None:
                self.G, self.residual = solver.solve(self, self.G, guess, bar=bar)
            self._lu_G = self.G
            if self.dps is not None:
                self.Gmp, self.residual, self.G, self.Kmp = solver.polish(self, self.dps, bar)
            self._check_panels()

    # ------------------------------------------------------------------ construction
    @classmethod
    def square(cls, M, N, side, K, kb=0.5, kd=None, boundary=None, dps=None, progress=False):
        """The undeployed M x N pattern on the spherical square of side ``side``.

        Corners eq:supp-sp-BVC on the sphere of radius ``1/sqrt(K)`` (side ``side``, i.e.
        angular side ``side*sqrt(K)``, must satisfy ``side*sqrt(K) < pi/2``); ``K = 0`` is the
        plane square; ``K < 0`` the square of geodesic sides ``side`` on the hyperboloid
        (``side*sqrt(-K) <= 4``; module docstring of :mod:`numeric.patterns.geodesic`).
        Boundary vertices eq:supp-sp-BV with uniform ``t`` by default, or
        ``boundary={"B": tB, "U": tU, "L": tL, "R": tR}`` (sequences ``0 = t_0 < ... < t_n =
        1`` of lengths M+1, M+1, N+1, N+1).  Cut ratios ``kb``, ``kd`` (scalars or ``(M-1,
        N-1)`` arrays, ``kd=None`` means ``kd = kb``) in (0, 1).  ``M, N``: integers from 2 to
        1000 (at most 250000 panels); ``side`` in [1e-50, 1e50]; numbers per the package's
        input rule (text such as ``"pi/3"`` through the safe grammar).  ``dps`` (1 to 1000)
        polishes the vertices to ``dps`` digits.  ``progress=True`` shows a bar with the
        Newton iterations, the residual and an ETA on stderr (large patterns).
        """
        M, N = size_arg(M, "M", PatternError), size_arg(N, "N", PatternError)
        ts = {"B": [Fraction(i, M) for i in range(M + 1)],
              "L": [Fraction(j, N) for j in range(N + 1)]}
        ts["U"], ts["R"] = ts["B"], ts["L"]
        if boundary is not None:
            if not isinstance(boundary, dict) or not set(boundary) <= {"B", "U", "L", "R"}:
                raise PatternError("boundary must be a dict with keys among 'B', 'U', 'L', 'R'")
            ts.update(boundary)
        return cls(M, N, side, K, kb, kd, ts["B"], ts["U"], ts["L"], ts["R"], dps=dps,
                   progress=progress)

    @classmethod
    def from_vertices(cls, M, N, side, K, vertices, boundary, tol=1e-11):
        """The pattern with the given vertex positions (float64): ``vertices`` are the
        physical gnomonic coordinates ``(nv, 2)`` of every vertex (the order of
        ``tess.G``), ``boundary`` the fractions ``{"B", "U", "L", "R"}`` of eq:supp-sp-BV.

        The vertices are held as given; the cut ratios are measured on them
        (eq:supp-sp-EqSys-1) and every division vertex must lie on the great circle of its
        slit, between the ends (eq:supp-sp-EqSys-2): the largest deviation from the point
        at its measured fraction (``tess.residual``, a length) must be at most ``tol``
        times the side, else :class:`InfeasiblePatternError`; boundary vertices must be the
        points of ``boundary`` on the square's sides (same tolerance), else
        :class:`PatternError`.  ``tess.great_circle_residual()`` reports eq:supp-sp-EqSys-2
        itself.  ``tess.with_ratios`` and ``Tessellation.square(..., boundary=...)`` with the
        measured ratios give the same vertices to rounding.
        """
        if not isinstance(boundary, dict) or set(boundary) != {"B", "U", "L", "R"}:
            raise PatternError("boundary must be a dict with the keys 'B', 'U', 'L', 'R'")
        tol = real_arg(tol, "tol", "[0, 1e-3]", PatternError)
        if not 0 <= tol <= 1e-3:
            raise PatternError(f"tol must lie in [0, 1e-3], got {tol!r}")
        obj = cls.__new__(cls)
        obj._vertex_tol = tol
        obj.__init__(M, N, side, K, None, None, boundary["B"], boundary["U"], boundary["L"],
                     boundary["R"], vertices=vertices)
        return obj

    @staticmethod
    def _ratios_of(M, N, K, vertices):
        """Cut ratios measured on given vertices (before the pattern exists)."""
        G = np.asarray(vertices, dtype=float) if not isinstance(vertices, str) else None
        L = Layout(M, N)
        if G is None or G.shape != (L.nv, 2) or not np.all(np.isfinite(G)):
            raise PatternError(f"vertices must be a finite ({L.nv}, 2) array of gnomonic "
                               f"coordinates for an {M} x {N} pattern")

        class _Probe:
            pass

        probe = _Probe()
        probe.layout, probe.G, probe.K, probe.M, probe.N = L, G, K, M, N
        kb, kd = checks.measured_ratios(probe)
        return kb, kd

    def _take_vertices(self, vertices):
        G = np.asarray(vertices, dtype=float).copy()
        tol = getattr(self, "_vertex_tol", 1e-11) * float(self.side)
        B = [v for v, _, _ in self.layout.boundary]
        off = float(np.max(np.abs(G[B] - self.G[B])))
        if not off <= tol:
            raise PatternError(f"boundary vertices are {off:.3e} away from the points of "
                               f"'boundary' on the square's sides (tolerance {tol:.1e})")
        G[B] = self.G[B]
        r = float(np.max(np.abs(solver.residual(self, G))))
        if not r <= tol:
            raise InfeasiblePatternError(
                f"the vertices are not on their slits' great circles (eq:supp-sp-EqSys-2): "
                f"largest deviation {r:.3e} > {tol:.1e}")
        return G, r

    def with_ratios(self, kb, kd, dps=None, progress=False):
        """The pattern with the same boundary and new cut ratios (same class)."""
        t = self.t_boundary
        return type(self)(self.M, self.N, self.side, self.K, kb, kd, t["B"], t["U"], t["L"],
                          t["R"], dps=dps, guess=self.G, progress=progress)

    # ------------------------------------------------------------------ equations
    def _residual(self, G):
        """Residual of the pattern equations at coordinates ``G`` (:func:`solver.residual`)."""
        return solver.residual(self, G)

    def _jacobian(self, G):
        return solver.jacobian(self, G)

    def _newton(self, G, maxit=60):
        """Newton's method from coordinates ``G`` (:func:`solver.newton`); sets ``residual``
        and returns the solved coordinates (``self.G`` is left unchanged)."""
        G, self.residual = solver.newton(self, np.asarray(G, dtype=float), maxit, final=True)
        return G

    # ------------------------------------------------------------------ checks
    def _check_panels(self):
        if not np.all(np.isfinite(self.G)):
            raise InfeasiblePatternError("infeasible pattern: non-finite vertex coordinates")
        pts = self.G[self.layout.panel_vertices]          # (P, 4, 2) gnomonic: convex iff
        e = np.roll(pts, -1, axis=1) - pts                 # the spherical panel is convex
        f = np.roll(e, -1, axis=1)
        cr = e[:, :, 0] * f[:, :, 1] - e[:, :, 1] * f[:, :, 0]
        bad = np.where(~(np.min(cr, axis=1) > 0))[0]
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
        """All vertices as 3D points, shape (nv, 3) (float)."""
        return to_point(self.G[:, 0], self.G[:, 1], float(self.K))

    def corners(self):
        """Undeployed corners, numpy (P, 4, 3), panel order ``panel_ids``, corners BL BR TR TL."""
        return self.points()[self.layout.panel_vertices]

    def hinges(self):
        """Pairs ((panel, corner), (panel, corner)) that are one hinge vertex."""
        out = []
        pv = self.layout.panel_vertices.tolist()
        for key, v in sorted(self.layout.hinge_of.items(), key=lambda kv: kv[1]):
            a, b = sorted(key)
            out.append(((int(a), pv[a].index(v)), (int(b), pv[b].index(v))))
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
        """(a, b, c, d) of the slit at interior node ``(p, q)``; a+b = c+d = |F2 F1|
        (float, or mpf at ``dps`` digits for a pattern built with at least ``dps``)."""
        dps = dps_arg(dps)
        try:
            node = tuple(int(v) if isinstance(v, (int, np.integer)) and not isinstance(v, bool)
                         else v for v in node)
        except TypeError:
            node = None
        L = self.layout
        if node is None or node not in L.node_index:
            raise ValueError(f"node must be an interior node (p, q) with 1 <= p <= "
                             f"{self.M - 1}, 1 <= q <= {self.N - 1}")
        key = (node, dps)
        if key in self._slit_cache:
            return self._slit_cache[key]
        k = L.node_index[node]
        p, q = node
        f2, f1 = L.f2[k], L.f1[k]
        if dps is None:
            K = float(self.K)
            G = self.G
            lt = float(geodesic_distance(FloatLib, G[f2, 0], G[f2, 1], G[f1, 0], G[f1, 1], K,
                                         root_k(math, K)))
            kb, kd = float(self.kb[p - 1, q - 1]), float(self.kd[p - 1, q - 1])
            b, d = kb * lt, kd * lt
            out = (lt - b, b, lt - d, d)
        else:
            if getattr(self, "Gmp", None) is None or self.dps < dps:
                raise ValueError(f"dps must be at most the pattern's dps ({self.dps}); build "
                                 f"the pattern with dps >= {dps} for slit sides at {dps} digits")
            with working(dps) as ctx:
                K = to_ctx(ctx, self.K)
                G = self.Gmp
                c = [to_ctx(ctx, x) for x in (G[f2, 0], G[f2, 1], G[f1, 0], G[f1, 1])]
                lt = geodesic_distance(MpLib(ctx), *c, K, root_k(ctx, K))
                kb = to_ctx(ctx, self.kb_exact[p - 1, q - 1])
                kd = to_ctx(ctx, self.kd_exact[p - 1, q - 1])
                b, d = kb * lt, kd * lt
                out = tuple(result(x, dps) for x in (lt - b, b, lt - d, d))
        self._slit_cache[key] = out
        return out

    def cut_ratios(self, measured=False):
        """(kb, kd) arrays (M-1, N-1); ``measured=True`` measures them on the solved vertices."""
        if not measured:
            return self.kb.copy(), self.kd.copy()
        return checks.measured_ratios(self)

    def great_circle_residual(self):
        """max |(F2 x X) . F1| over division vertices (eq:supp-sp-EqSys-2), unit sphere."""
        return checks.great_circle_residual(self)

    def sm_residuals(self):
        """The SM's equations evaluated literally with its indices: ``(f_tilde, f_hat)``
        (see :func:`numeric.patterns.checks.sm_residuals`)."""
        return checks.sm_residuals(self)


def _boundary_side(ts, key, n):
    """The fractions ``0 = t_0 < ... < t_n = 1`` of one side (eq:supp-sp-BV), exact values."""
    what = f"boundary[{key!r}] must be {n + 1} numbers 0 = t_0 < ... < t_{n} = 1"
    if isinstance(ts, (str, bytes, dict)) or not hasattr(ts, "__len__"):
        raise PatternError(f"{what}, got {type(ts).__name__}")
    if len(ts) != n + 1:
        raise PatternError(f"{what}, got {len(ts)} numbers")
    vals = [real_arg(t, f"boundary[{key!r}][{i}]", "[0, 1]", PatternError)
            for i, t in enumerate(ts)]
    if vals[0] != 0 or vals[-1] != 1 or any(not b > a for a, b in zip(vals, vals[1:])):
        raise PatternError(what)
    return [exact_value(t, f"boundary[{key!r}]", PatternError) for t in ts]
