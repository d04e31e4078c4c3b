"""K = 0.0 (a float) is the plane, like K = 0: SymPy's Float(0.0) == 0 is False, so the
symbolic layer must test zero with ``is_zero`` (both once failed)."""
import sympy as sp

import sqk_symbolic as S
from sqk_symbolic import ellipse


def test_float_zero_curvature_is_the_plane():
    exact = S.gbar(sp.Rational(1, 2), sp.Rational(3, 5), sp.Rational(7, 10), sp.Rational(2, 5), 0,
                   sp.Rational(1, 5))
    flt = S.gbar(0.5, 0.6, 0.7, 0.4, 0.0, 0.2)
    assert abs(exact.evalf(30) - flt.evalf(30)) < 1e-15


def test_ellipse_form_at_float_zero():
    # the t^f form at K = 0.0 goes to the planar form (eq:supp-pl-ddgp), as at K = 0
    slit = (0.2697648841950564, 0.7302351158049436, 0.4957089818664244, 0.5042910181335756)
    x = -0.7020206513041897
    f, l, t1, t2 = ellipse.ellipse_from_slit(*slit, 0.0, x, dps=40)
    v0 = ellipse.gbar_second_tf(f, l, t1, t2, 0.0, dps=30)
    v1 = ellipse.gbar_second_tf(f, l, t1, t2, 0, dps=30)
    assert v0 == v1 and v0 > 0
