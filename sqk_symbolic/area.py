"""Covering area of the spherical square and the dome ratio (main text, shape morphing).

The square of side ``s`` on the unit sphere has the corners of SM eq:supp-sp-BVC,
``(cos t0 cos p0, -+cos t0 sin p0, -+sin t0)`` with ``t0 = s/2`` and ``p0 = arcsin(tan(s/2))``.
Derivations (exact, cached): the four sides equal ``s`` exactly when ``sin p0 = tan t0``; the
interior angle ``theta`` has ``cos(theta) = -tan^2(s/2)``; by Girard's theorem
``S = 4 theta - 2 pi``, hence ``tan(S/4) = -cot(theta) = sin^2(s/2) sqrt(sec s)``.
Domain: ``0 < s < pi/2`` (``tan(s/2) < 1`` so that ``p0`` exists).

>>> import sympy as sp
>>> square_area(sp.pi / 3)
4*atan(sqrt(2)/4)
>>> round(float(dome_ratio(sp.Rational(93, 200) * sp.pi, sp.Rational(6, 5))), 3)
2.025
"""
from __future__ import annotations

import functools

import sympy as sp

from .algebra import reduce_to_zero
from .inputs import as_exact

__all__ = ["square_corners", "square_area", "dome_area", "dome_ratio", "PRINTED"]


def _check_side(s):
    s = as_exact(s, "side s", "(0, pi/2) on the unit sphere")
    if not s.free_symbols:
        if not (bool(s > 0) and bool(s < sp.pi / 2)):
            raise ValueError(f"side s must lie in (0, pi/2) on the unit sphere, got {s}")
    return s


def square_corners(s):
    """Corners (LB, RB, RU, LU) of eq:supp-sp-BVC as SymPy 3-vectors (unit sphere)."""
    s = _check_side(s)
    t0 = s / 2
    p0 = sp.asin(sp.tan(s / 2))
    X = sp.cos(t0) * sp.cos(p0)
    Y = sp.cos(t0) * sp.sin(p0)
    Z = sp.sin(t0)
    return (sp.Matrix([X, -Y, -Z]), sp.Matrix([X, Y, -Z]), sp.Matrix([X, Y, Z]),
            sp.Matrix([X, -Y, Z]))


def square_area(s):
    """Area of the spherical square of side ``s`` (unit sphere): ``4 atan(sin^2(s/2) sqrt(sec s))``."""
    s = _check_side(s)
    return 4 * sp.atan(sp.sin(s / 2) ** 2 * sp.sqrt(sp.sec(s)))


def dome_area(r, h):
    """Area ``2 pi r h`` of a spherical cap of height ``h`` on a sphere of radius ``r``."""
    r, h = as_exact(r, "r", "(0, inf)"), as_exact(h, "h", "0 < h <= 2r")
    if not (r.free_symbols or h.free_symbols):
        if not (bool(r > 0) and bool(h > 0) and bool(h <= 2 * r)):
            raise ValueError(f"need r > 0 and 0 < h <= 2r, got r = {r}, h = {h}")
    return 2 * sp.pi * r * h


def dome_ratio(s, h, r=1):
    """Expansion ratio ``S_dome / S_square`` (unit sphere for the square, K = 1)."""
    return dome_area(r, h) / square_area(s)


# ----------------------------------------------------------------------------------------
# Derivations
# ----------------------------------------------------------------------------------------

c0, s0 = sp.symbols("c_0 s_0", positive=True)          # cos(s/2), sin(s/2)
cp, sphi = sp.symbols("c_phi s_phi", positive=True)   # cos(phi0), sin(phi0)


#: printed results: cos(theta) = -tan^2(s/2), and tan^2(S/4) = sin^4(s/2) sec s (main text)
PRINTED = {"cos_theta": -s0**2 / c0**2, "tan^2(S/4)": s0**4 / (c0**2 - s0**2)}


def _corners_alg():
    X, Y, Z = c0 * cp, c0 * sphi, s0
    return (sp.Matrix([X, -Y, -Z]), sp.Matrix([X, Y, -Z]), sp.Matrix([X, Y, Z]),
            sp.Matrix([X, -Y, Z]))


@functools.lru_cache(maxsize=None)
def derive_sides():
    """Sides of the printed corners; the condition on phi0 that makes all four equal s."""
    LB, RB, RU, LU = _corners_alg()
    rel = (c0**2 + s0**2 - 1, cp**2 + sphi**2 - 1)
    cos_s = c0**2 - s0**2                               # cos(2 t0) = cos s
    vert = sp.expand(LB.dot(LU))                        # LB-LU and RB-RU
    horiz = sp.expand(LB.dot(RB))                       # LB-RB and LU-RU
    r_vert = reduce_to_zero(vert - cos_s, rel, (c0, s0, cp, sphi)[::-1])
    # horizontal: c0^2 (cp^2 - sphi^2) + s0^2 = c0^2 - s0^2  <=>  sphi^2 c0^2 = s0^2
    cond = sp.factor(sp.expand((horiz - cos_s).subs(cp**2, 1 - sphi**2)))
    sol = sp.solve(sp.Eq(cond, 0), sphi)
    # with sin(phi0) = tan(t0) = s0/c0 the horizontal side is s:
    w = sp.Symbol("w", positive=True)                   # cos(phi0) = w, w^2 = 1 - s0^2/c0^2
    sub = {sphi: s0 / c0, cp: w}
    r_horiz = reduce_to_zero((horiz - cos_s).subs(sub), (c0**2 + s0**2 - 1, c0**2 * w**2 - c0**2 + s0**2),
                             (w, s0, c0))
    return {"vertical": vert, "horizontal": horiz, "r_vert": r_vert, "condition": cond,
            "solution": sol, "r_horiz": r_horiz, "same_pairs": (sp.expand(RB.dot(RU) - vert) == 0,
                                                                sp.expand(LU.dot(RU) - horiz) == 0)}


@functools.lru_cache(maxsize=None)
def derive_angle():
    """Interior angle at LB and the Girard form of tan(S/4)."""
    LB, RB, RU, LU = _corners_alg()
    w = sp.Symbol("w", positive=True)
    sub = {sphi: s0 / c0, cp: w}
    rel = (c0**2 + s0**2 - 1, c0**2 * w**2 - c0**2 + s0**2)
    gens = (w, s0, c0)
    diag = sp.expand(RB.dot(LU).subs(sub))
    r_diag = reduce_to_zero(diag - (1 - 4 * s0**2), rel, gens)
    # cos(theta) = (RB.LU - cos^2 s)/sin^2 s  with the diagonal 1 - 4 s0^2, cos s = 1 - 2 s0^2
    cos_theta = ((1 - 4 * s0**2) - (1 - 2 * s0**2) ** 2) / (1 - (1 - 2 * s0**2) ** 2)
    r_theta = reduce_to_zero(cos_theta - PRINTED["cos_theta"], rel[:1], (s0, c0))
    # orientation: det(LB, RB, LU) > 0 tells the angle is measured inside the convex square
    det = sp.factor(sp.Matrix.hstack(LB, RB, LU).det().subs(sub))
    # tan(S/4) = -cot(theta) = tan^2(t0)/sqrt(1 - tan^4 t0); compare squares with the printed
    # sin^2(t0) sqrt(sec s): both positive, equal squares => equal
    lhs2 = (s0**4 / c0**4) / (1 - s0**4 / c0**4)
    rhs2 = PRINTED["tan^2(S/4)"]
    r_area = reduce_to_zero(lhs2 - rhs2, rel[:1], (s0, c0))
    return {"diag": diag, "r_diag": r_diag, "cos_theta": sp.factor(cos_theta), "r_theta": r_theta,
            "det": det, "r_area": r_area}
