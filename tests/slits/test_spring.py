"""Single-spring model: numeric/spring.py against a 3D-vector construction, series orders."""
import math

import mpmath
import pytest
from hypothesis import given, settings

from numeric.slits.spring import alpha1_hat, single_spring_energy, spring_elongation, spring_state
from proofs.spring import GENERAL, MOBIUS, _printed_c1hat, _slope, taylor_errors, vector_elongation
from tests.strategies import loop_points

MOB = [(a, b, a, b) for a, b in MOBIUS]
#: another general loop (a + b = c + d exactly in binary)
GENERAL2 = [(0.625, 0.5, 0.5625, 0.5625), (0.5, 0.625, 0.6875, 0.4375),
            (0.6875, 0.4375, 0.5, 0.625), (0.5625, 0.5625, 0.5, 0.625)]


def _with_K(slits, K):
    return [s + (K,) for s in slits]


@pytest.mark.parametrize("slits, K", [(GENERAL, "1"), (GENERAL, "1e-4"), (GENERAL2, "0.5"),
                                      (MOB, "2"), (MOB, "1e-8")])
@pytest.mark.parametrize("x", ["-0.95", "-0.5", "-0.1"])
def test_energy_matches_vector_construction_to_40_digits(slits, K, x):
    K, xv = mpmath.mpf(K), mpmath.mpf(x)
    with mpmath.workdps(60):
        E = single_spring_energy(_with_K(slits, K), xv, dps=50)
        ref_el = vector_elongation(slits, K, xv, dps=50)
        ref = ref_el**2 / 2
        assert abs(E - ref) <= mpmath.mpf(10) ** -40 * abs(ref)


def test_k_s_scales_energy():
    e1 = single_spring_energy(_with_K(GENERAL, 1.0), -0.4)
    e3 = single_spring_energy(_with_K(GENERAL, 1.0), -0.4, k_s=3)
    assert e3 == pytest.approx(3 * e1, rel=1e-14)


def test_float64_agrees_with_mpmath():
    for slits, K in ((GENERAL, 1.0), (GENERAL2, 0.3), (MOB, 1e-3)):
        for x in (-0.999, -0.6, -0.2):
            f = spring_elongation(_with_K(slits, K), x)
            m = spring_elongation(_with_K(slits, K), x, dps=30)
            assert abs(f - float(m)) < 1e-14


def test_undeployed_state_has_zero_energy_and_printed_rule_does_not():
    # correct rule: cos(alpha_hat_1) = -g2 g3 g4(x); at x = -1 every void is closed
    for slits in (GENERAL, MOB):
        assert single_spring_energy(_with_K(slits, 1), -1, dps=30) < mpmath.mpf(10) ** -50
        assert abs(alpha1_hat(_with_K(slits, 1), -1, dps=30)) < mpmath.mpf(10) ** -25
    # printed rule alpha_hat_1 = arccos(g2 g3 g4(-1)) = pi gives c_hat_1 = a1 + b1 + d1
    a1, b1, c1, d1 = MOB[0]
    with mpmath.workdps(40):
        chat = _printed_c1hat(MOB[0], 1, mpmath.pi, mpmath.pi)
        assert abs(chat - (mpmath.mpf(a1) + mpmath.mpf(b1) + mpmath.mpf(d1))) < 1e-30


def test_energy_vanishes_at_compatible_states():
    from numeric.slits.loop import Loop
    from numeric.slits.slit import Slit
    for slits in (GENERAL, GENERAL2, MOB):
        roots = Loop([Slit(*s, 1.0) for s in slits]).compatible_states(dps=30)
        assert len(roots) == 2
        for r in roots:
            assert single_spring_energy(_with_K(slits, 1.0), r, dps=30) < mpmath.mpf(10) ** -28
        # and not in between: E_S > 0 at the midpoint of the two states
        mid = (mpmath.mpf(roots[0]) + mpmath.mpf(roots[1])) / 2
        assert single_spring_energy(_with_K(slits, 1.0), mid, dps=30) > mpmath.mpf(10) ** -8


def test_planar_parallelograms_are_floppy_and_K_continuous():
    # K = 0 exactly: Moebius (parallelogram) slits close for every x
    for x in (-0.7, 0.0, 0.6):
        assert single_spring_energy(_with_K(MOB, 0), x, dps=40) < mpmath.mpf(10) ** -70
    # general slits: E_S(K) -> E_S(0) continuously
    e0 = single_spring_energy(_with_K(GENERAL, 0), -0.5, dps=30)
    e1 = single_spring_energy(_with_K(GENERAL, mpmath.mpf(10) ** -20), -0.5, dps=30)
    assert abs(e0 - e1) < mpmath.mpf(10) ** -18 and e0 > 1e-4


def test_leading_term_of_esSeries():
    # eq:es leading term from the exact numeric energy, independent of the series code
    K, x = mpmath.mpf(10) ** -6, mpmath.mpf("0.2")
    E = single_spring_energy(_with_K(MOB, K), x, dps=40)
    sab = sum(mpmath.mpf(a) * mpmath.mpf(b) for a, b in MOBIUS)
    lead = mpmath.mpf(MOBIUS[0][1]) ** 2 * sab**2 * K**2 * (1 - x * x) ** 2 / 8
    assert abs(E / lead - 1) < 1e-5


@pytest.mark.parametrize("key, order", [("hatc1b1", 2), ("gcosbeta1", 2), ("es", 3), ("supl58", 3)])
def test_remainder_orders_by_slope(key, order):
    Ks = [mpmath.mpf(10) ** -k for k in (2, 3, 4)]
    Ks, errs = taylor_errors(xv="0.45", Ks=Ks, dps=35)
    assert abs(_slope(Ks, errs[key]) - order) < 0.05


@settings(max_examples=10, deadline=None)
@given(loop_points(kinds=("zero", "tiny", "small", "moderate", "near_max"),
                   x_kinds=("interior", "compact", "near_compact")))
def test_hypothesis_energy_float_vs_mp(lp):
    slits = [s.args for s in lp.loop.slits]
    L = max(max(s[:4]) for s in slits)
    f = spring_elongation(slits, lp.x)
    m = spring_elongation(slits, lp.x, dps=30)
    assert math.isfinite(f)
    sx = math.sqrt(max(1 - lp.x * lp.x, 0.0))
    cond = 1e-14 / sx if sx > 0 else 0.0   # acos(x) is ill-conditioned at x = +-1
    assert abs(f - float(m)) <= (1e-10 + cond) * L
    assert single_spring_energy(slits, lp.x) >= 0


def test_state_matches_printed_triangle_relations_and_3d_chain():
    """spring_state's haversine forms vs the printed cosine/sine rules eq:cosq1sk,
    eq:cosbeta1L, and alpha_hat_1 vs beta_2 measured on a chain of 3D reference slits."""
    from numeric.slits.reference import reference_angles
    xv = mpmath.mpf("-0.3")
    st = spring_state(_with_K(GENERAL, 1.0), xv, dps=40)
    a1, b1, c1, d1 = GENERAL[0]
    with mpmath.workdps(50):
        A, D, ah, q = mpmath.mpf(a1), mpmath.mpf(d1), st["alpha_hat"], st["q1"]   # K = 1
        tol = mpmath.mpf(10) ** -35
        cos_q = mpmath.cos(A) * mpmath.cos(D) + mpmath.sin(A) * mpmath.sin(D) * mpmath.cos(ah)
        assert abs(mpmath.cos(q) - cos_q) < tol                                    # eq:cosq1sk
        sin_l = mpmath.sin(ah) * mpmath.sin(D) / mpmath.sin(q)
        cos_l = (mpmath.cos(D) - mpmath.cos(A) * mpmath.cos(q)) / (mpmath.sin(A) * mpmath.sin(q))
        assert abs(mpmath.sin(st["beta1L"]) - sin_l) < tol                         # eq:cosbeta1L
        assert abs(mpmath.cos(st["beta1L"]) - cos_l) < tol
        beta = mpmath.acos(xv)
        for s in (GENERAL[3], GENERAL[2], GENERAL[1]):   # alpha_i = pi - beta_{i+1}
            beta = reference_angles(*s, 1, mpmath.pi - beta, dps=50)[1]
        assert abs(st["beta2"] - beta) < tol
        assert abs(st["alpha_hat"] - (mpmath.pi - beta)) < tol


@pytest.mark.parametrize("slits, x, kw, msg", [
    (GENERAL[:3], 0, {"K": 1}, "four slits"),
    ([(0.5, 0.5, 0.5, 0.5)] * 4, 0, {}, "without K"),
    ([(0.5, 0.5, 0.5)] * 4, 0, {"K": 1}, "expected"),
    ([(0.5, 0.5, 0.4, 0.5)] * 4, 0, {"K": 1}, "a \\+ b = c \\+ d"),
    ([(-0.5, 1.5, 0.5, 0.5)] * 4, 0, {"K": 1}, "> 0"),
    ([(2.0, 2.0, 2.0, 2.0)] * 4, 0, {"K": 1}, "minor-arc"),
    ([(0.5, 0.5, 0.5, 0.5, 1)] * 3 + [(0.5, 0.5, 0.5, 0.5, 2)], 0, {}, "share one curvature"),
    ([(0.5, 0.5, 0.5, 0.5)] * 4, 1.5, {"K": 1}, "\\[-1, 1\\]"),
    ([(0.5, 0.5, 0.5, 0.5)] * 4, 0, {"K": -1}, "K must be"),
    (GENERAL2, 0.9, {"K": 1}, "feasible domain"),
    ([(0.5, 0.5, 0.5, 0.5)] * 4, 0, {"K": 1, "k_s": 0}, "k_s"),
    ([(0.5, 0.5, 0.5, 0.5)] * 4, 0, {"K": 1, "dps": 0}, "dps"),
])
def test_bad_input(slits, x, kw, msg):
    with pytest.raises(ValueError, match=msg):
        single_spring_energy(slits, x, **kw)


def test_symbolic_energy_matches_vector_construction():
    # sqk_symbolic.spring.spring_energy (closed form, corrected alpha_hat_1) vs 3D vectors;
    # 60-digit Floats keep the nested gbar expressions numeric (exact rationals build a
    # 15000-operation expression)
    import sympy as sp
    from sqk_symbolic.spring import spring_energy
    args = [tuple(sp.Float(v, 60) for v in s) for s in GENERAL]
    E = spring_energy(args, sp.Float(1, 60), sp.Float("-0.4", 60))
    with mpmath.workdps(60):
        val = mpmath.mpf(str(sp.N(E, 55)))
        ref = vector_elongation(GENERAL, 1, mpmath.mpf("-0.4"), dps=50) ** 2 / 2
        assert abs(val - ref) <= mpmath.mpf(10) ** -40 * ref


def test_accepts_slit_objects():
    from numeric.slits.slit import Slit
    objs = [Slit(*s, 1) for s in GENERAL]
    for dps in (None, 30):
        a = single_spring_energy(objs, -0.3, dps=dps)
        b = single_spring_energy(GENERAL, -0.3, dps=dps, K=1)
        assert abs(a - b) <= 1e-15 * abs(b)


def test_full_digits_at_default_global_precision():
    # the result carries dps digits even when the caller's mpmath.mp.dps is 15
    assert mpmath.mp.dps == 15
    E = single_spring_energy(_with_K(GENERAL, 1), mpmath.mpf(-1) / 2, dps=50)
    with mpmath.workdps(60):
        ref = vector_elongation(GENERAL, 1, mpmath.mpf(-1) / 2, dps=50) ** 2 / 2
        assert abs(E - ref) <= mpmath.mpf(10) ** -40 * ref


def _check_shown(msg, x, shown):
    """The message ends with what was given; text that fails the safe grammar
    (numeric.input.parse) instead quotes the text and the grammar's reason."""
    if isinstance(x, str):
        assert repr(x) in msg and "only numbers" in msg, msg
    else:
        assert msg.endswith(shown), msg


@pytest.mark.parametrize("dps", [None, 30])
@pytest.mark.parametrize("x, shown", [(None, "got None"), ("abc", "got the text 'abc'"),
                                      (1j, "got 1j (a complex)")])
def test_non_number_x_is_a_clear_value_error(x, shown, dps):
    # used to be TypeError (None, complex) or "could not convert string to float"
    with pytest.raises(ValueError, match=r"x = cos\(beta_1\) must be a finite real number in "
                                         r"\[-1, 1\]") as err:
        single_spring_energy(GENERAL, x, dps=dps, K=1)
    _check_shown(str(err.value), x, shown)
