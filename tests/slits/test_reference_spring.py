"""The single-spring tessellation built from 3D vectors (numeric.slits.reference_spring).

Expected values and their sources:

* alpha_hat_1 measured on the placed panel P_1 against the two closed forms of eq:cosc1hatsk
  computed from numeric.slits.slit.Slit.gbar (corrected: arccos(-g2 g3 g4(x)); printed:
  arccos(g2 g3 g4(x))) -- the rules are not used by the construction;
* c_hat_1 against numeric.slits.spring.spring_state (haversine closed form of eq:cosq1sk,
  eq:cosbeta1L, eq:cosc1hat);
* at x = -1 the sheet is flat and every slit is a straight cut, so c_hat_1 = c_1 (SM Sec.
  VI.A: zero energy in the undeployed state);
* geometric identities of the construction itself (distances of the placed points, chord =
  2 R sin(c_hat / (2 R)), independence of the shape of the central panel).
"""
import random
from fractions import Fraction

import mpmath
import pytest

from numeric.slits.loop import Loop
from numeric.slits.reference_spring import alpha_hat_rules, separation_evidence, single_spring_3d
from numeric.slits.spring import spring_state

F = Fraction
#: a general loop (exact binary sides, a + b = c + d)
GENERAL = [(0.375, 0.5, 0.4375, 0.4375), (0.4375, 0.375, 0.3125, 0.5),
           (0.5, 0.3125, 0.375, 0.4375), (0.3125, 0.5, 0.4375, 0.375)]
#: a Moebius loop a_i = c_i, b_i = d_i
MOBIUS = [(F(3, 10), F(1, 2), F(3, 10), F(1, 2)), (F(2, 5), F(7, 20), F(2, 5), F(7, 20)),
          (F(1, 4), F(3, 5), F(1, 4), F(3, 5)), (F(1, 2), F(9, 20), F(1, 2), F(9, 20))]
DPS = 40
TOL = mpmath.mpf(10) ** -35


def _mp(v):
    with mpmath.workdps(80):
        return mpmath.mpf(v.numerator) / v.denominator if isinstance(v, Fraction) else mpmath.mpf(v)


def _diff(p, q):
    """|p - q| at 80 digits (inputs keep their own precision)."""
    with mpmath.workdps(80):
        return abs(_mp(p) - _mp(q))


def _random_loop(rng, mobius):
    out = []
    for _ in range(4):
        a, b = F(rng.randint(220, 620), 1000), F(rng.randint(220, 620), 1000)
        if mobius:
            out.append((a, b, a, b))
        else:
            c = F(rng.randint(int(1000 * max(F(1, 5), a + b - F(7, 10))) + 1,
                              int(1000 * min(F(7, 10), a + b - F(1, 5)))), 1000)
            out.append((a, b, c, a + b - c))
    return out


def _cases():
    """(slits, K, x): seeded random loops (general and Moebius) on K = 1 and K = 1/10, x in
    the loop's domain [-0.9, c_r) away from cos(beta_2) = 0, where the two rules coincide."""
    rng = random.Random(20240607)
    cases = [(GENERAL, F(1), F(-1, 2)), (GENERAL, F(1, 10), F(-3, 10)),
             (MOBIUS, F(1), F(-7, 10)), (MOBIUS, F(1, 10), F(1, 5))]
    while len(cases) < 16:
        K = (F(1), F(1, 10))[len(cases) % 2]
        sl = _random_loop(rng, mobius=len(cases) % 3 == 0)
        cr = Loop(sl, K=K).domain(dps=20)[1]
        if cr < -0.8:
            continue
        x = F(-9, 10) + (F(int(cr * 1000) - 1, 1000) + F(9, 10)) * F(rng.randint(0, 950), 1000)
        chain = alpha_hat_rules(sl, K, x, dps=20)["chain"]
        if abs(chain) < 0.02:
            continue
        cases.append((sl, K, x))
    return cases


CASES = _cases()


@pytest.mark.parametrize("slits, K, x", CASES)
def test_measured_alpha_hat_follows_the_corrected_rule_not_the_printed_one(slits, K, x):
    meas = single_spring_3d(slits, K, x, dps=DPS)
    rules = alpha_hat_rules(slits, K, x, dps=DPS + 10)
    assert _diff(meas["alpha_hat"], rules["corrected"]) < TOL
    assert _diff(meas["alpha_hat"], rules["printed"]) > 1e-3


@pytest.mark.parametrize("slits, K, x", CASES)
def test_measured_c_hat_matches_the_closed_form(slits, K, x):
    meas = single_spring_3d(slits, K, x, dps=DPS)
    closed = spring_state([s + (K,) for s in slits], x, dps=DPS + 10)
    assert _diff(meas["c_hat"], closed["c1hat"]) < TOL * closed["c1hat"]
    assert _diff(meas["elongation"], closed["elongation"]) < TOL


@pytest.mark.parametrize("slits", [GENERAL, MOBIUS])
@pytest.mark.parametrize("K", [F(1), F(1, 10)])
def test_undeployed_state_gives_c_hat_equal_c1(slits, K):
    meas = single_spring_3d(slits, K, -1, dps=DPS)
    c1 = slits[0][2]
    assert _diff(meas["c_hat"], c1) < TOL
    assert meas["energy"] < TOL ** 2
    # the double root of the closures at rest keeps about half of the digits of alpha_hat
    assert abs(meas["alpha_hat"]) < 1e-18
    # the printed rule puts the panel at alpha_hat = pi there (arccos(g(-1)) = arccos(-1))
    assert _diff(alpha_hat_rules(slits, K, -1, dps=DPS)["printed"], mpmath.pi) < TOL


@pytest.mark.parametrize("slits, K, x", CASES[:6])
def test_c_hat_does_not_depend_on_the_central_panel(slits, K, x):
    outs = [single_spring_3d(slits, K, x, dps=DPS, shape=sh) for sh in (F(2, 5), F(1, 2), F(3, 5))]
    # the panels really differ (else the test could not fail)
    assert _diff(outs[0]["central_angles"][0], outs[2]["central_angles"][0]) > 1e-3
    for o in outs[1:]:
        assert _diff(o["c_hat"], outs[0]["c_hat"]) < TOL
        assert _diff(o["alpha_hat"], outs[0]["alpha_hat"]) < TOL


def _geodesic(p, q, R):
    with mpmath.workdps(80):
        dot = sum(_mp(u) * _mp(v) for u, v in zip(p, q)) / R ** 2
        cr = [p[1] * q[2] - p[2] * q[1], p[2] * q[0] - p[0] * q[2], p[0] * q[1] - p[1] * q[0]]
        return R * mpmath.atan2(mpmath.sqrt(sum(_mp(c) ** 2 for c in cr)) / R ** 2, dot)


@pytest.mark.parametrize("slits, K, x", CASES[:6])
def test_placed_points_have_the_requested_lengths(slits, K, x):
    meas = single_spring_3d(slits, K, x, dps=DPS)
    with mpmath.workdps(80):
        R = 1 / mpmath.sqrt(_mp(K))
    P = meas["points"]
    for i in range(1, 5):     # sides of the central panel: a_i = |H_{i-1} H_i|
        j = (i - 2) % 4 + 1
        assert _diff(_geodesic(P[f"H{j}"], P[f"H{i}"], R), slits[i - 1][0]) < TOL
        with mpmath.workdps(80):
            assert abs(sum(_mp(v) ** 2 for v in P[f"H{i}"]) - R ** 2) < TOL
    a1, b1, c1, d1 = slits[0]
    assert _diff(_geodesic(P["H1"], P["X2_1"], R), d1) < TOL     # X2_1 on P_1
    assert _diff(_geodesic(P["H4"], P["F1_1"], R), b1) < TOL     # F1_1 on P_4
    assert _diff(_geodesic(P["F1_1"], P["X2_1"], R), meas["c_hat"]) < TOL
    assert _diff(_geodesic(P["F1_1"], P["Y"], R), c1) < TOL      # the free bar Q_1
    assert _diff(_geodesic(P["Y"], P["X2_1"], R), meas["spring_length"]) < TOL
    with mpmath.workdps(80):
        assert abs(_mp(meas["spring_length"]) - abs(_mp(meas["elongation"]))) < TOL
        chord = 2 * R * mpmath.sin(_mp(meas["c_hat"]) / (2 * R))
        assert abs(chord - meas["c_hat_chord"]) < TOL
        assert abs(_mp(meas["beta1_measured"]) - mpmath.acos(_mp(x))) < TOL
        # rigid turn at H_1: the panel angles of Z and P_1 keep their rest sum
        assert abs(_mp(meas["alpha_hat"]) + _mp(meas["beta2_measured"]) - mpmath.pi) < TOL
    assert meas["closure_residual"] < TOL
    for ang in meas["voids"].values():
        assert all(0 <= t <= mpmath.pi for t in ang)


def test_domain_end_matches_the_loop_domain():
    # GENERAL on K = 1: c_r of numeric.slits.loop is set by C_4..C_2 (alpha or gamma = pi)
    cr = Loop(GENERAL, K=1).domain(dps=30)[1]
    with mpmath.workdps(30):
        single_spring_3d(GENERAL, 1, cr - mpmath.mpf(10) ** -8, dps=20)
        with pytest.raises(ValueError, match="feasible domain"):
            single_spring_3d(GENERAL, 1, cr + mpmath.mpf(10) ** -8, dps=20)


def test_global_precision_untouched_and_low_dps():
    before = mpmath.mp.dps
    lo = single_spring_3d(GENERAL, 1, F(-1, 5), dps=15)
    hi = single_spring_3d(GENERAL, 1, F(-1, 5), dps=DPS)
    assert mpmath.mp.dps == before
    assert _diff(lo["c_hat"], hi["c_hat"]) < 1e-14


@pytest.mark.parametrize("kwargs, match", [
    (dict(slits=GENERAL, K=0, x=0), "K"),
    (dict(slits=GENERAL, K=-1, x=0), "K"),
    (dict(slits=GENERAL, K=1, x=2), "x"),
    (dict(slits=GENERAL, K=1, x="nan"), "x"),
    (dict(slits=GENERAL, K=1, x=0, dps=None), "dps"),
    (dict(slits=GENERAL, K=1, x=0, dps=1.5), "dps"),
    (dict(slits=GENERAL[:3], K=1, x=0), "four"),
    (dict(slits=[(0.3, 0.5, 0.3, 0.4)] * 4, K=1, x=0), "a \\+ b"),
    (dict(slits=GENERAL, K=None, x=0), "K"),
    (dict(slits=GENERAL, K=1, x=0, shape=1), "shape"),
    (dict(slits="abcd", K=1, x=0), "slits"),
    (dict(slits=GENERAL, K="1e-2000", x=0), "K"),
])
def test_bad_input_raises_value_error(kwargs, match):
    with pytest.raises(ValueError, match=match):
        single_spring_3d(**kwargs)


@pytest.mark.parametrize("bad", [None, True, "abc", "__import__('os')", float("nan"), 10 ** 400,
                                 [], object(), 1j, mpmath.mpf("inf")])
def test_bad_values_in_every_argument(bad):
    for kwargs in (dict(slits=bad, K=1, x=0), dict(slits=GENERAL, K=bad, x=0),
                   dict(slits=GENERAL, K=1, x=bad), dict(slits=GENERAL, K=1, x=0, dps=bad),
                   dict(slits=[(bad, 0.5, 0.4, 0.4)] + GENERAL[1:], K=1, x=0)):
        for func in (single_spring_3d, alpha_hat_rules):
            with pytest.raises(ValueError):
                func(**kwargs)


def test_separation_evidence():
    ev = separation_evidence(dps=DPS, n=6, seed=0)
    assert ev["separates"] is True
    assert len(ev["points"]) == 6
    assert ev["digits"] >= 35
    assert ev["min_sep_printed"] > 1e-3
    assert any(p["slits"][0][0] == p["slits"][0][2] and p["slits"][0][1] == p["slits"][0][3]
               for p in ev["points"])                     # a Moebius loop is among them
    assert {p["K"] for p in ev["points"]} == {F(1), F(1, 10)}
    with pytest.raises(ValueError, match="n must"):
        separation_evidence(n=0)
