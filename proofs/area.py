"""Lemma ``area``: covering area of the spherical square and the dome ratio.

Main text (shape-morphing paragraph): tan(S_squa/4) = sin^2(s/2) sqrt(sec s) and
S_dome = 2 pi r h, ratio ~ 2.0 for s = 0.465 pi, h = 1.2, r = 1; the square's corners are
SM eq:supp-sp-BVC with theta_0 = s/2, phi_0 = arcsin(tan(s/2)).
"""
from __future__ import annotations

import mpmath
import sympy as sp

from proofs.core import Lemma, checked, failed, proved
from sqk_symbolic import area as AR

LEMMA = Lemma(
    "area",
    "Covering area of the spherical square and the dome ratio (main text, shape morphing)",
    "Unit sphere (K = 1). c_0 = cos(s/2), s_0 = sin(s/2), c_phi = cos(phi_0), s_phi = sin(phi_0); "
    "corners LB, RB, RU, LU of eq:supp-sp-BVC.",
)


@LEMMA.step("area.corners", equation="eq:supp-sp-BVC",
            claim="the printed corners span a square of side s exactly when sin(phi_0) = tan(s/2), "
                  "i.e. phi_0 = arcsin(tan(s/2)) as printed (needs s < pi/2)")
def _corners():
    d = AR.derive_sides()
    ok = d["r_vert"].is_zero and d["r_horiz"].is_zero and all(d["same_pairs"])
    if not ok:
        return failed("reduction", d["r_vert"].describe(), d["r_horiz"].describe())
    return proved(
        "exact: dot products of the corners, polynomial reduction and factorization",
        f"  LB.LU = RB.RU = {d['vertical']}",
        f"    minus cos s = c_0^2 - s_0^2 : {d['r_vert'].describe()}",
        "    -> the sides LB-LU and RB-RU equal s for every phi_0.",
        f"  LB.RB = LU.RU = {d['horizontal']}",
        f"    minus cos s, with c_phi^2 = 1 - s_phi^2, factors as {d['condition']}",
        f"    -> zero iff s_phi = {d['solution'][0]} = tan(s/2) (s_phi > 0): phi_0 = arcsin(tan(s/2)).",
        f"    with s_phi = s_0/c_0, c_phi = w, c_0^2 w^2 = c_0^2 - s_0^2: {d['r_horiz'].describe()}",
        "theta_0 = s/2 and phi_0 = arcsin(tan(s/2)) as printed: all four sides are s (no erratum).",
        "phi_0 exists iff tan(s/2) <= 1, i.e. s <= pi/2 (s = 0.465 pi is allowed).",
    )


@LEMMA.step("area.angle", equation="eq:supp-sp-BVC",
            claim="the interior angle theta of the square satisfies cos(theta) = -tan^2(s/2)")
def _angle():
    d = AR.derive_angle()
    if not (d["r_diag"].is_zero and d["r_theta"].is_zero):
        return failed("reduction", d["r_diag"].describe(), d["r_theta"].describe())
    return proved(
        "exact: spherical angle from dot products, polynomial reduction",
        f"  diagonal: RB.LU = {d['diag']}; minus (1 - 4 s_0^2): {d['r_diag'].describe()}",
        "  angle at LB between the arcs to RB and LU (both of length s):",
        "  cos(theta) = (RB.LU - (LB.RB)(LB.LU)) / sin^2 s = ((1 - 4 s_0^2) - (1 - 2 s_0^2)^2)/(1 - (1 - 2 s_0^2)^2)",
        f"             = {d['cos_theta']}",
        f"  plus s_0^2/c_0^2 : {d['r_theta'].describe()}   => cos(theta) = -tan^2(s/2).",
        "  The square lies in the open hemisphere x > 0 (c_0 c_phi > 0) and is convex, so its",
        "  interior angle at LB is this angle theta in (0, pi); cos(theta) < 0 puts it in",
        "  (pi/2, pi). The corners are symmetric under y -> -y and z -> -z, so all four angles",
        "  are equal.",
    )


@LEMMA.step("area.girard", equation=None,
            claim="tan(S_squa/4) = sin^2(s/2) sqrt(sec s) (main text, shape-morphing paragraph)")
def _girard():
    d = AR.derive_angle()
    if not d["r_area"].is_zero:
        return failed("reduction", d["r_area"].describe())
    return proved(
        "exact: Girard's theorem + polynomial reduction of the squares (both sides positive)",
        "Girard (unit sphere): S = (sum of angles) - 2 pi = 4 theta - 2 pi, S/4 = theta - pi/2 in (0, pi/2).",
        "tan(S/4) = tan(theta - pi/2) = -cot(theta) = tan^2(s/2)/sqrt(1 - tan^4(s/2))  (sin(theta) > 0).",
        f"  [tan^4/(1 - tan^4)] - [sin^4(s/2)/cos s] : {d['r_area'].describe()}",
        "Both sides are positive for 0 < s < pi/2, so tan(S/4) = sin^2(s/2) sqrt(sec s): the",
        "printed formula is correct.",
    )


def _tri_area(ctx, P, Q, R):
    """Oosterom-Strackee: tan(E/2) = |P.(Q x R)| / (1 + P.Q + Q.R + R.P)."""
    dot = lambda u, v: sum(u[i] * v[i] for i in range(3))
    cross = lambda u, v: [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
    num = abs(dot(P, cross(Q, R)))
    den = 1 + dot(P, Q) + dot(Q, R) + dot(R, P)
    return 2 * ctx.atan2(num, den)


@LEMMA.step("area.numeric", equation=None,
            claim="the formula agrees with the area of the printed corners triangulated in 3D")
def _numeric():
    worst_area = mpmath.mpf(0)
    worst_side = mpmath.mpf(0)
    ss = ["0.1", "0.3", "1/3", "0.45", "0.465", "0.49"]
    with mpmath.workdps(40):
        for sv in ss:
            s = mpmath.mpf(sp.Rational(sv).p) / sp.Rational(sv).q * mpmath.pi
            t0, p0 = s / 2, mpmath.asin(mpmath.tan(s / 2))
            X, Y, Z = mpmath.cos(t0) * mpmath.cos(p0), mpmath.cos(t0) * mpmath.sin(p0), mpmath.sin(t0)
            LB, RB, RU, LU = [X, -Y, -Z], [X, Y, -Z], [X, Y, Z], [X, -Y, Z]
            area = _tri_area(mpmath, LB, RB, RU) + _tri_area(mpmath, LB, RU, LU)
            formula = 4 * mpmath.atan(mpmath.sin(s / 2) ** 2 * mpmath.sqrt(mpmath.sec(s)))
            worst_area = max(worst_area, abs(area - formula))
            for P, Q in ((LB, RB), (RB, RU), (RU, LU), (LU, LB)):
                cr = [P[1] * Q[2] - P[2] * Q[1], P[2] * Q[0] - P[0] * Q[2], P[0] * Q[1] - P[1] * Q[0]]
                side = mpmath.atan2(mpmath.sqrt(sum(v * v for v in cr)), sum(P[i] * Q[i] for i in range(3)))
                worst_side = max(worst_side, abs(side - s))
    lines = [
        f"  max |area(corners) - 4 atan(sin^2(s/2) sqrt(sec s))| = {mpmath.nstr(worst_area, 3)}",
        f"  max |side(corners) - s| = {mpmath.nstr(worst_side, 3)}",
    ]
    # 40-digit evaluation; s/pi = 0.49 (sec s ~ 32) costs about two digits
    good = worst_area < mpmath.mpf(10) ** -35 and worst_side < mpmath.mpf(10) ** -35
    return (checked if good else failed)(
        f"numeric: {len(ss)} side lengths s/pi in {ss}, 40 digits, two-triangle Oosterom-Strackee "
        "area; agreement required to 1e-35", *lines)


@LEMMA.step("area.dome", equation=None,
            claim="S_dome/S_squa ~ 2.0 for s = 0.465 pi, h = 1.2, r = 1 (S_dome = 2 pi r h)")
def _dome():
    s = sp.Rational(93, 200) * sp.pi
    h = sp.Rational(6, 5)
    Ssq = AR.square_area(s)
    Sd = AR.dome_area(1, h)
    ratio = AR.dome_ratio(s, h)
    val = sp.N(ratio, 15)
    ok = abs(val - 2) < sp.Rational(1, 20)
    lines = [
        f"  S_squa = 4 atan(sin^2(0.2325 pi) sqrt(sec(0.465 pi))) = {sp.N(Ssq, 15)}",
        f"  S_dome = 2 pi * 1 * 1.2 = {sp.N(Sd, 15)}  (cap above the circle x = lambda_0 = -0.2, h = 1 - lambda_0)",
        f"  S_dome / S_squa = {val}",
        "The paper's 'approximately 2.0' is this ratio rounded to two significant digits.",
    ]
    if not ok:
        return failed("ratio not near 2.0", *lines)
    return checked("numeric: one point (s = 0.465 pi, h = 1.2, r = 1), the proved closed forms "
                   "evaluated at 15 digits (the paper's value is a rounded number)", *lines)


# The proof graph: the steps whose results each step uses (see proofs.graph).  A step's status
# is the weakest of its own check and of every step it cites.
for _sid, _cites in {
    "area.angle": ["area.corners"],
    "area.girard": ["area.angle"],
    "area.numeric": ["area.corners", "area.girard"],
    "area.dome": ["area.girard"],
}.items():
    LEMMA.cite(_sid, _cites)
