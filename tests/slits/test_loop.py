"""numeric.slits.loop / numeric.slits.mobius: the loop function g = g1 o g2 o g3 o g4 (eq:sp-comp)
against a chain of 3D-vector reference slits, mpmath.diff, the Moebius closed form, and its
compatible states and feasible domain."""
from fractions import Fraction

import mpmath
import numpy as np
import pytest

from numeric.slits.loop import FloppyLoopError, Loop
from numeric.slits.mobius import mobius_loop, mobius_pq
from numeric.slits.reference import reference_angles, reference_gbar
from numeric.slits.slit import Slit

# Slit tuples (a, b, c, d) found by a small random search (seeded script, kept here as data):
# each loop exhibits one case of SM Fig. S3 / main-text Fig. 2(d).
LOOPS = {
    # g'(-1) < 1 and a second compatible state inside (-1, c_r)
    "two-states": (1, [(0.34, 0.62, 0.32, 0.64), (0.47, 0.41, 0.4, 0.48),
                       (0.56, 0.59, 0.55, 0.6), (0.42, 0.3, 0.35, 0.37)]),
    # g'(-1) > 1: only the compact state
    "steep": (1, [(0.78, 0.33, 0.48, 0.63), (0.45, 0.25, 0.22, 0.48),
                  (0.6, 0.54, 0.47, 0.67), (0.46, 0.27, 0.35, 0.38)]),
    # g'(-1) < 1 but g(c_r) < c_r: only the compact state; c_r = 1
    "shallow": (1, [(0.37, 0.74, 0.55, 0.56), (0.34, 0.45, 0.44, 0.35),
                    (0.53, 0.46, 0.55, 0.44), (0.31, 0.4, 0.46, 0.25)]),
    # planar, second state close to c_r
    "planar-two": (0, [(0.29, 0.66, 0.38, 0.57), (0.3, 0.4, 0.3, 0.4),
                       (0.43, 0.48, 0.29, 0.62), (0.42, 0.55, 0.58, 0.39)]),
    # contains a kite (a = d) and a parallelogram
    "mixed": (1, [(0.45, 0.4, 0.5, 0.35), (0.5, 0.3, 0.42, 0.38),
                  (0.4, 0.45, 0.4, 0.45), (0.6, 0.3, 0.3, 0.6)]),
}


def make(name, K=None):
    k, sl = LOOPS[name]
    return Loop([Slit(*s, K=k if K is None else K) for s in sl])


def ref_loop(loop, x, dps=40):
    """g(x) by chaining the 3D reference: cos(beta_i) = gbar_i(-cos(beta_{i+1}))."""
    with mpmath.workdps(dps + 20):  # even negation rounds to the working precision
        y = +x
        for s in loop.slits[::-1]:
            y = reference_gbar(*s.values(dps + 20), -y, dps=dps + 5)
        return y


def grid(loop, n=5, dps=40):
    with mpmath.workdps(dps + 10):
        cr = loop.domain(dps + 10)[1]
        fr = [mpmath.mpf(v) for v in ("1e-20", "1e-6", "0.3", "0.6", "0.9", "0.99999")][:n + 1]
        return [-1 + f * (cr + 1) for f in fr]


@pytest.mark.parametrize("name", sorted(LOOPS))
def test_loop_matches_reference_chain_40_digits(name):
    loop = make(name)
    for x in grid(loop):
        got = loop(x, dps=50)
        ref = ref_loop(loop, x, 45)
        assert abs(got - ref) < mpmath.mpf(10) ** -40, (name, x, got, ref)


@pytest.mark.parametrize("name", ["two-states", "steep", "planar-two", "mixed"])
def test_loop_derivatives_vs_mpmath_diff(name):
    loop = make(name)
    for x in grid(loop, dps=30)[2:4]:
        with mpmath.workdps(30):
            f = lambda y: ref_loop(loop, y, mpmath.mp.dps)  # noqa: E731
            d1, d2 = mpmath.diff(f, x, 1), mpmath.diff(f, x, 2)
        assert abs(loop.derivative(x, 1, dps=30) - d1) < 1e-20 * (1 + abs(d1))
        assert abs(loop.derivative(x, 2, dps=30) - d2) < 1e-18 * (1 + abs(d2))


@pytest.mark.parametrize("name", ["two-states", "steep", "mixed"])
def test_slope_at_compact_state(name):
    """g'(-1): closed-form limit vs one-sided mpmath.diff of the reference chain."""
    loop = make(name)
    with mpmath.workdps(30):
        x0 = -1 + mpmath.mpf("1e-15")
        f = lambda y: ref_loop(loop, y, mpmath.mp.dps)  # noqa: E731
        d_ref = mpmath.diff(f, x0, 1, direction=1)
    lim = loop.slope_at_compact(30)
    assert abs(loop.derivative(x0, 1, 30) - d_ref) < 1e-20
    assert abs(lim - d_ref) < 1e-12  # the slope changes by O(1e-15) over the offset
    assert abs(loop.derivative(-1, 1, 30) - lim) < mpmath.mpf(10) ** -28
    assert abs(loop.slope_at_compact() - float(lim)) < 1e-14


def test_float64_vectorised_digits():
    """>= 12 digits of the vectorised float64 loop (and derivatives) vs 60 digits."""
    for name in sorted(LOOPS):
        loop = make(name)
        cr = loop.domain()[1]
        # interior points, then one 1e-6 (relative) below the branch point c_r
        xs = np.array([-1.0, -1 + 1e-12, -1 + 0.25 * (cr + 1), -1 + 0.75 * (cr + 1),
                       cr - 1e-6 * (1 + cr)])
        vals = loop(xs)
        d1 = loop.derivative(xs, 1)
        d2 = loop.derivative(xs, 2)
        for i, x in enumerate(xs):
            x = float(x)
            near = i == 4 and cr < 1
            tol0, tol12 = (1e-12, 1e-8) if near else (1e-13, 1e-12)
            assert abs(vals[i] - float(loop(x, 60))) < tol0, (name, x)
            r1, r2 = float(loop.derivative(x, 1, 60)), float(loop.derivative(x, 2, 60))
            assert abs(d1[i] - r1) < tol12 * abs(r1), (name, x)
            assert abs(d2[i] - r2) < tol12 * abs(r2), (name, x)
        grid2 = np.linspace(-1, cr, 6).reshape(2, 3)
        out = loop(grid2)
        assert out.shape == (2, 3)
        assert out[0, 0] == -1.0


@pytest.mark.parametrize("name", sorted(LOOPS))
def test_domain_end_is_where_an_angle_reaches_pi(name):
    """At c_r some alpha_i or gamma_i = pi (reference angles along the chain); c_r = 1
    means alpha_4 = pi."""
    loop = make(name)
    cr = loop.domain(40)[1]
    if cr == 1:
        return
    with mpmath.workdps(50):
        x = cr - mpmath.mpf("1e-30")  # just inside: the reference needs a void
        worst = mpmath.mpf(0)
        y = x
        for s in loop.slits[::-1]:
            alpha = mpmath.acos(-y)
            ang = reference_angles(*s.values(60), alpha, dps=45)
            worst = max(worst, ang[0], ang[2])
            y = mpmath.cos(ang[1])
        assert abs(worst - mpmath.pi) < 1e-13  # sqrt branch: 1e-30 in x ~ 1e-15 in angle
    with pytest.raises(ValueError, match="domain"):
        loop(float(cr) + 1e-9)
    assert loop.domain()[1] == pytest.approx(float(cr), abs=1e-15)


@pytest.mark.parametrize("name", sorted(LOOPS))
def test_compatible_states(name):
    loop = make(name)
    st = loop.compatible_states(dps=50)
    stf = loop.compatible_states()
    assert st[0] == -1 and stf[0] == -1.0
    assert len(st) == len(stf)
    slope = loop.slope_at_compact(40)
    cr = loop.domain(50)[1]
    if len(st) == 2:
        x = st[1]
        assert -1 < x <= cr
        assert abs(loop(x, 50) - x) < mpmath.mpf(10) ** -48
        # independent: the reference chain also closes there
        assert abs(ref_loop(loop, x, 45) - x) < mpmath.mpf(10) ** -40
        assert abs(stf[1] - float(x)) < 1e-12
        assert slope < 1
    else:
        # no second root: either g'(-1) >= 1 or g(c_r) < c_r (convexity, SM Fig. S3)
        assert slope >= 1 or ref_loop(loop, cr - mpmath.mpf("1e-30"), 40) < cr


def test_second_state_very_close_to_compact():
    """Interpolating the lengths between "two-states" (g'(-1) < 1) and "steep" (> 1) and
    bisecting for g'(-1) = 1 gives a loop whose second state is within ~1e-9 of -1; it is
    found through rho(t) = (1 + g)/(1 + x) = 1 without cancellation."""
    A = [s.lengths for s in make("two-states").slits]  # exact (snapped) Fractions
    B = [s.lengths for s in make("steep").slits]

    def loop_for(lam):  # exact: the combination keeps a + b = c + d
        return Loop([Slit(*[(1 - lam) * p + lam * q for p, q in zip(sa, sb)], K=1)
                     for sa, sb in zip(A, B)])
    lo, hi = Fraction(0), Fraction(1)
    assert loop_for(lo).slope_at_compact() < 1 < loop_for(hi).slope_at_compact()
    for _ in range(30):
        mid = (lo + hi) / 2
        if loop_for(mid).slope_at_compact(30) < 1:
            lo = mid
        else:
            hi = mid
    loop = loop_for(lo)
    slope = loop.slope_at_compact(40)
    assert 0 < 1 - slope < 1e-7
    st = loop.compatible_states(40)
    assert len(st) == 2 and 0 < st[1] + 1 < 1e-5
    x = st[1]
    with mpmath.workdps(60):
        # g(x) - x = 0 relative to (1 + x): (1 + g)/(1 + x) = 1 to 35 digits
        assert abs((loop(x, 60) + 1) / (1 + x) - 1) < 1e-35
    stf = loop.compatible_states()
    # rho(t) - 1 has relative error ~1e-16 and slope O(1): t* to ~1e-16 absolute
    assert len(stf) == 2 and abs(stf[1] - float(x)) < 2e-15


def test_mobius_loop_closed_form_and_states():
    pairs = [(0.5, 0.3), (0.4, 0.45), (0.6, 0.2), (0.35, 0.5)]
    K = 1
    loop = Loop([Slit(a, b, a, b, K=K) for a, b in pairs])
    assert loop.is_mobius and not loop.is_floppy
    assert loop.domain() == (-1.0, 1.0)
    assert loop.compatible_states() == [-1.0, 1.0]
    st = loop.compatible_states(30)
    assert st == [-1, 1]
    general = Loop([Slit(a, b, a, b, K=K) for a, b in pairs])
    for s in general.slits:
        s._force_general = True
    P, Q, D = mobius_pq(pairs, K, 40)
    with mpmath.workdps(40):
        assert abs((P - Q) - D) < 1e-38
    for x in ("-0.99", "-0.4", "0.1", "0.7", "0.9999"):
        xv = mpmath.mpf(x)
        m = mobius_loop(pairs, K, xv, 40)
        assert abs(loop(xv, 40) - m) < mpmath.mpf(10) ** -36
        assert abs(general(xv, 40) - m) < mpmath.mpf(10) ** -36
        assert abs(ref_loop(loop, xv, 40) - m) < mpmath.mpf(10) ** -36
        with mpmath.workdps(40):
            direct = ((P + Q) * xv + (P - Q)) / ((P + Q) + (P - Q) * xv)  # eq:sp-para-loop
        assert abs(m - direct) < mpmath.mpf(10) ** -36
    xs = np.linspace(-1, 1, 9)
    assert np.max(np.abs(mobius_loop(pairs, K, xs) - loop(xs))) < 1e-14
    # g'(-1) = P/Q
    with mpmath.workdps(40):
        assert abs(loop.slope_at_compact(30) - P / Q) < 1e-28


def test_planar_parallelograms_are_floppy():
    pairs = [(0.5, 0.3), (0.4, 0.45), (0.6, 0.2), (0.35, 0.5)]
    loop = Loop([Slit(a, b, a, b, K=0) for a, b in pairs])
    assert loop.is_floppy
    xs = np.linspace(-1, 1, 7)
    assert np.max(np.abs(loop(xs) - xs)) < 1e-15
    assert mobius_loop(pairs, 0, 0.25) == 0.25
    with pytest.raises(FloppyLoopError):
        loop.compatible_states()
    with pytest.raises(ValueError):
        loop.compatible_states(30)


def test_loop_small_K_tends_to_planar():
    planar = make("two-states", K=0)
    x = mpmath.mpf("-0.6")
    g0 = planar(x, 50)
    errs = [abs(make("two-states", K=k)(x, 50) - g0) for k in ("1e-12", "1e-8", "1e-4")]
    slope = np.polyfit([-12, -8, -4], [float(mpmath.log10(e)) for e in errs], 1)[0]
    assert 0.95 < slope < 1.05
    assert abs(make("two-states", K=1e-30)(float(x)) - float(g0)) < 1e-15


def test_bad_loop_input():
    k, sl = LOOPS["two-states"]
    slits = [Slit(*s, K=1) for s in sl]
    with pytest.raises(ValueError, match="4 slits"):
        Loop(slits[:3])
    with pytest.raises(ValueError, match="same curvature"):
        Loop(slits[:3] + [Slit(*sl[3], K=0.5)])
    loop = Loop(slits)
    with pytest.raises(ValueError, match="domain"):
        loop(-1.0 - 1e-12)
    with pytest.raises(ValueError, match="domain"):
        loop(np.array([0.0, 2.0]))
    with pytest.raises(ValueError, match="domain"):
        loop(float("nan"))
    with pytest.raises(ValueError, match="domain"):
        loop(mpmath.mpf(-2), dps=30)
    with pytest.raises(ValueError, match="order"):
        loop.derivative(0.0, order=3)
    with pytest.raises(ValueError, match="pairs|pair"):
        mobius_loop([(0.5, 0.3)] * 3, 1, 0.0)
    with pytest.raises(ValueError, match=r"\[-1, 1\]"):
        mobius_loop([(0.5, 0.3)] * 4, 1, 1.5)
    # tuples with K are accepted
    assert Loop(sl, K=1)(0.0) == loop(0.0)


def test_derivative_infinite_at_branch_point():
    loop = make("two-states")
    cr = loop.domain()[1]
    # float(c_r) is within half an ulp of c_r: g' ~ (c_r - x)^(-1/2) is huge or +inf there
    assert loop.derivative(cr) > 1e6
    assert loop.derivative(loop.domain(30)[1], 1, dps=30) > 1e12
    # points beyond c_r by an ulp are clamped to it: large, never NaN
    assert loop.derivative(np.array([np.nextafter(cr, 2.0), cr]))[0] > 1e6


def test_nearly_hemispherical_rhombus_loop():
    """Regression (case of tests/strategies.random_loops(60, seed=5)): K near its maximum for
    the long rhombus (a + b = pi/sqrt(K) (1 - 1e-9)), c_r = 1 - 2.8e-26, and g rises steeply
    just below c_r.  float(c_r) = 1.0 lies past c_r: the chain clamps to the slit ends
    instead of extrapolating (g(1.0) stayed > 1 otherwise), and the float decision on the
    second state agrees with 40 digits."""
    K = 1.3365049964082603
    slits = [(0.5000069828692473, 0.4999930171307527, 0.4999999999798441, 0.5000000000201559),
             (1.3587344401044834,) * 4, (0.5,) * 4, (0.08689315601219959,) * 4]
    loop = Loop(slits, K=K)
    cr = loop.domain(40)[1]
    assert 0 < 1 - cr < 1e-20
    assert loop.domain()[1] == 1.0
    with mpmath.workdps(50):
        g_cr = loop(cr, 40)
        assert g_cr < cr  # no second state: g(c_r) < c_r (value about c_r - 1.8e-5)
        assert abs(loop(1.0) - float(g_cr)) < 1e-12
    assert loop.compatible_states() == [-1.0]
    assert len(loop.compatible_states(40)) == 1
