"""Geodesic primitives of the pattern solver, written once for three arithmetic back ends.

Points are stored by *physical gnomonic coordinates* ``(U, V)``: with ``r = sqrt(|K|)`` the
point is ``(1, r U, r V) / (r sqrt(1 + K (U^2 + V^2)))``, on the sphere of radius ``1/r``
(``K > 0``; outward normal ~ +x, U to the right (+y), V up (+z)), on the upper sheet of the
hyperboloid ``x^2 - y^2 - z^2 = 1/r^2`` of Minkowski space (``K < 0``; Beltrami-Klein
coordinates on the disc ``1 + K (U^2 + V^2) > 0``), and ``(U, V, 0)`` for ``K = 0``.
Geodesics are straight lines in ``(U, V)`` for every K.  With ``c = 1 + K (U U' + V V')`` and
``s^2 = |dU|^2 + K (U V' - V U')^2`` (so that ``c^2 + K s^2 = n n'``, Lagrange's identity)
the geodesic distance is ``atan2(r s, c) / r`` on the sphere and ``atanh(r s / c) / r`` on
the hyperboloid: one formula in ``K``, continuous through ``K = 0`` (plane) from both
sides.

Back ends (``lib`` argument): :data:`FloatLib` (numpy float64 arrays), :data:`DualLib`
(vectorised forward-mode dual numbers :class:`Dual`, for the exact Jacobian of
eq:supp-sp-EqSys-1/2) and :class:`MpLib` (numpy object arrays of mpmath numbers of one
private context).  Nothing here imports anything of the package.
"""
from __future__ import annotations

import math

import numpy as np

__all__ = ["Dual", "FloatLib", "DualLib", "MpLib", "geodesic_distance", "root_k", "slerp",
           "to_point"]


class Dual:
    """Vectorised forward-mode dual numbers: value ``v`` (n,) and derivatives ``d`` (n, m)."""

    __slots__ = ("v", "d")
    __array_priority__ = 100

    def __init__(self, v, d):
        self.v = v
        self.d = d

    def _lift(self, o):
        if isinstance(o, Dual):
            return o
        return Dual(np.asarray(o, dtype=float) * np.ones_like(self.v), np.zeros_like(self.d))

    def __add__(self, o):
        o = self._lift(o)
        return Dual(self.v + o.v, self.d + o.d)

    __radd__ = __add__

    def __sub__(self, o):
        o = self._lift(o)
        return Dual(self.v - o.v, self.d - o.d)

    def __rsub__(self, o):
        return self._lift(o) - self

    def __neg__(self):
        return Dual(-self.v, -self.d)

    def __mul__(self, o):
        o = self._lift(o)
        return Dual(self.v * o.v, self.d * o.v[:, None] + o.d * self.v[:, None])

    __rmul__ = __mul__

    def __truediv__(self, o):
        o = self._lift(o)
        q = self.v / o.v
        return Dual(q, (self.d - o.d * q[:, None]) / o.v[:, None])

    def __rtruediv__(self, o):
        return self._lift(o) / self


class FloatLib:
    """float64 back end (numpy ufuncs)."""

    sqrt = staticmethod(np.sqrt)
    sin = staticmethod(np.sin)
    sinh = staticmethod(np.sinh)
    atan2 = staticmethod(np.arctan2)
    atanh = staticmethod(np.arctanh)


class DualLib:
    """Forward-mode back end on :class:`Dual` values."""

    @staticmethod
    def sqrt(x):
        s = np.sqrt(x.v)
        return Dual(s, x.d / (2 * s)[:, None])

    @staticmethod
    def sin(x):
        return Dual(np.sin(x.v), x.d * np.cos(x.v)[:, None])

    @staticmethod
    def sinh(x):
        return Dual(np.sinh(x.v), x.d * np.cosh(x.v)[:, None])

    @staticmethod
    def atan2(y, x):
        r2 = x.v * x.v + y.v * y.v
        return Dual(np.arctan2(y.v, x.v), (y.d * x.v[:, None] - x.d * y.v[:, None]) / r2[:, None])

    @staticmethod
    def atanh(x):
        return Dual(np.arctanh(x.v), x.d / (1 - x.v * x.v)[:, None])


class MpLib:
    """mpmath back end: element-wise functions of the private context ``ctx``."""

    def __init__(self, ctx):
        self.ctx = ctx
        self.sqrt = np.frompyfunc(ctx.sqrt, 1, 1)
        self.sin = np.frompyfunc(ctx.sin, 1, 1)
        self.sinh = np.frompyfunc(ctx.sinh, 1, 1)
        self.atan2 = np.frompyfunc(ctx.atan2, 2, 1)
        self.atanh = np.frompyfunc(ctx.atanh, 1, 1)


def root_k(m, K):
    """``sqrt(|K|)`` (``m`` = math or an mpmath context): the scale of every formula here."""
    return m.sqrt(abs(K))


def _sinc_k(lib, z, K, rk):
    """sin(r z) / (r z) for K > 0, sinh(r z) / (r z) for K < 0 (``r = sqrt(|K|)``), 1 for
    K = 0."""
    if K == 0:
        return 1
    return (lib.sin(z * rk) if K > 0 else lib.sinh(z * rk)) / (z * rk)


def geodesic_distance(lib, up, vp, uq, vq, K, rk):
    """Geodesic distance of two points given by physical gnomonic coordinates (any real K,
    ``rk = sqrt(|K|)``): ``atan2(r s, c) / r`` (K > 0), ``atanh(r s / c) / r`` (K < 0), the
    plane distance at K = 0 (``s, c``: module docstring)."""
    du, dv = up - uq, vp - vq
    if K == 0:
        return lib.sqrt(du * du + dv * dv)
    cross = up * vq - vp * uq
    s = lib.sqrt(du * du + dv * dv + K * (cross * cross))
    c = 1 + K * (up * uq + vp * vq)
    if K > 0:
        return lib.atan2(rk * s, c) / rk
    return lib.atanh(rk * s / c) / rk


def slerp(lib, up, vp, uq, vq, t, K, rk):
    """Point at arc-length fraction ``t`` from P to Q along the geodesic (gnomonic coords).

    On the unit sphere slerp is ``(sin((1-t)th) P + sin(t th) Q)/sin th``; dividing the
    gnomonic ratio y/x by th gives the weights below, which are regular at K = 0 (linear
    interpolation) and at th -> 0.  This is the division of a slit by its cut ratio
    (eq:supp-sp-EqSys-1 with eq:supp-sp-EqSys-2, restricted to the arc between the ends).
    """
    d = geodesic_distance(lib, up, vp, uq, vq, K, rk)
    w1 = (1 - t) * _sinc_k(lib, (1 - t) * d, K, rk)
    w2 = t * _sinc_k(lib, t * d, K, rk)
    if K != 0:
        w1 = w1 / lib.sqrt(1 + K * (up * up + vp * vp))
        w2 = w2 / lib.sqrt(1 + K * (uq * uq + vq * vq))
    s = w1 + w2
    return (w1 * up + w2 * uq) / s, (w1 * vp + w2 * vq) / s


def to_point(u, v, K):
    """Gnomonic physical coordinates -> 3D points (float arrays) on the sphere of radius
    ``1/sqrt(K)`` centred at the origin (K > 0), on the upper sheet of the hyperboloid
    ``x^2 - y^2 - z^2 = 1/|K|`` (K < 0, Minkowski coordinates), or the plane ``z = 0`` for
    ``K = 0``."""
    u = np.asarray(u, dtype=float)
    v = np.asarray(v, dtype=float)
    if K == 0:
        return np.stack([u, v, np.zeros_like(u)], axis=-1)
    rk = math.sqrt(abs(K))
    n = np.sqrt(1 + K * (u * u + v * v))
    return np.stack([np.ones_like(u) / rk, u, v], axis=-1) / n[..., None]
