"""Numeric evidence printed beside the exact steps of the convexity lemma (SM Sec. III): the
examples that separate the paper's strict sign claims from the true ones, and the finite-difference
check of gbar'' against kbar_g times the bracket of eq:supp-sp-ddg.  None of it enters a status
as a proof; it is shown next to the exact argument."""
from __future__ import annotations

from functools import lru_cache

import sympy as sp

__all__ = ["t2_zero_example", "t1_eq_t2_example", "numeric_ddg_evidence"]


def _E():
    from sqk_symbolic import ellipse
    return ellipse


@lru_cache(maxsize=None)
def t2_zero_example():
    """t2 at F = 0.6, th1 = 1.2, th2 = 1.2 - pi (exact) and convexity there at L = 0.7 (30 digits)."""
    E = _E()
    t2 = E.tf_trig()[1].subs({E.T.F: sp.Rational(3, 5), E.T.th1: sp.Rational(6, 5),
                               E.T.th2: sp.Rational(6, 5) - sp.pi})
    ang = E.ellipse_angles("0.6", "0.7", "1.2", sp.Rational(6, 5) - sp.pi, 1, dps=30)
    return sp.simplify(t2), max(ang) < 3.14159


@lru_cache(maxsize=None)
def t1_eq_t2_example():
    """A convex point with t1 = t2 (so N is constant in L): root in th2 at F = 0.6, th1 = 1.2 (30 digits)."""
    import mpmath
    E = _E()
    with mpmath.workdps(30):
        g = lambda th2: (lambda t: t[0] - t[1])(E.tf_values("0.6", "0.7", "1.2", th2, 1, dps=30))
        th2 = mpmath.findroot(g, mpmath.mpf(-2))
        t = E.tf_values("0.6", "0.7", "1.2", th2, 1, dps=30)
        Ns = []
        for L in ("0.7", "1.0"):
            E.ellipse_angles("0.6", L, "1.2", th2, 1, dps=30)     # raises if not convex
            Ls = mpmath.mpf(L)
            Ns.append(t[0] * mpmath.cos(Ls)**2 + t[1] * mpmath.sin(Ls)**2)
        NF = t[0] * mpmath.cos(mpmath.mpf("0.6"))**2 + t[1] * mpmath.sin(mpmath.mpf("0.6"))**2
        tiny = mpmath.mpf(10) ** -25
        separates = abs(t[0] - t[1]) < tiny and all(abs(n - NF) < tiny for n in Ns)
        return (mpmath.nstr(th2, 15), mpmath.nstr(t[0], 15), mpmath.nstr(t[1], 15),
                [mpmath.nstr(n, 15) for n in Ns], mpmath.nstr(NF, 15), separates)


@lru_cache(maxsize=None)
def numeric_ddg_evidence():
    """gbar'' by 50-digit finite differences of numeric.slits.reference vs kbar_g * bracket (eq:supp-sp-ddg)."""
    import mpmath
    from numeric.slits.reference import reference_angles, reference_gbar
    cases = [((0.7, 0.9, 0.5, 1.1), 1, -0.2), ((0.3, 0.5, 0.6, 0.2), 1, 0.4), ((1.0, 0.4, 0.8, 0.6), 1, 0.1)]
    worst = 0
    with mpmath.workdps(50):
        for sides, K, x0 in cases:
            g = lambda x: reference_gbar(*sides, K, x, dps=90)
            fd = mpmath.diff(g, mpmath.mpf(x0), 2, h=mpmath.mpf("1e-12"))
            al, be, ga, de = reference_angles(*sides, K, mpmath.acos(mpmath.mpf(x0)), dps=60)
            a, b, c, d = (mpmath.sin(mpmath.mpf(s)) for s in sides)
            sn = mpmath.sin
            kg = sn(be) * sn(de) * d / (sn(al)**2 * sn(ga)**2 * b**2 * c)
            br = -(a * d * sn(al) * mpmath.cot(ga) + b * c * sn(ga) * mpmath.cot(al)
                   + a * b * sn(be) * mpmath.cot(de) + c * d * sn(de) * mpmath.cot(be))
            worst = max(worst, abs(fd - kg * br) / abs(fd))
    return len(cases), worst < mpmath.mpf("1e-15")
