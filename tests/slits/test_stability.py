"""Robustness of the numeric layer: bad input, untouched global precision, threads, corners.

* every public function of numeric.slits.slit / numeric.slits.loop / numeric.slits.mobius raises ValueError
  naming the problem for each kind of bad input;
* ``mpmath.mp.dps`` / ``mp.prec`` are the caller's after every public call (also after an
  error inside a private precision context);
* threads evaluating at 15 and 100 digits at the same time get exactly the sequential
  results;
* K -> 0 is continuous with the planar K = 0 input; compact states are exact.
"""
import math
import threading

import mpmath
import numpy as np
import pytest
from hypothesis import given, settings

import tests.strategies as S
from numeric.tools.check import ref_slit
from numeric.slits.loop import Loop
from numeric.slits.mobius import mobius_loop
from numeric.slits.slit import Slit

GOOD = (0.5, 0.375, 0.4375, 0.4375)      # a + b = c + d exactly in binary
KITE = (0.5, 0.125, 0.125, 0.5)          # feasible cos(alpha) only near 1
BAD_DPS = [0, -3, 1.5, "50", True, 10**7]


def _slit():
    return Slit(*GOOD, K=1)


def _loop():
    return Loop([Slit(*GOOD, K=1)] * 4)


# ---------------------------------------------------------------------------- bad input
@pytest.mark.parametrize("args, match", [
    ((0.5, 0.375, 0.4375, 0.5, 1), r"a \+ b = c \+ d"),            # closure
    ((0.0, 0.375, 0.4375, -0.0625, 1), r"positive"),                # zero length
    ((-0.5, 0.375, -0.5, 0.375, 1), r"positive"),                   # negative length
    ((2.0, 2.0, 2.0, 2.0, 1), r"pi/sqrt\(K\)"),                     # every length >= pi/sqrt K
    ((3.0, 0.25, 3.0, 0.25, 1), r"pi/sqrt\(K\)"),                   # a + b >= pi/sqrt K
    ((float("nan"), 0.375, 0.4375, 0.4375, 1), r"finite"),
    ((0.5, 0.375, 0.4375, 0.4375, float("inf")), r"finite"),
])
def test_slit_rejects_bad_geometry(args, match):
    with pytest.raises(ValueError, match=match):
        Slit(*args[:4], K=args[4])


@pytest.mark.parametrize("method", ["gbar", "gbar_prime", "gbar_second", "angles"])
@pytest.mark.parametrize("x", [1.5, -1.5, 1 + 1e-12, float("nan"), float("inf")])
def test_slit_methods_reject_x_outside_minus1_1(method, x):
    with pytest.raises(ValueError, match=r"x = cos\(alpha\)"):
        getattr(_slit(), method)(x)
    with pytest.raises(ValueError, match=r"x = cos\(alpha\)"):
        getattr(_slit(), method)(x if math.isfinite(x) else 2.0, dps=30)


@pytest.mark.parametrize("method", ["gbar", "gbar_prime", "gbar_second", "angles"])
def test_slit_methods_reject_x_outside_feasible_domain(method):
    s = Slit(*KITE, K=1)
    lo, _ = s.domain()
    assert lo > -0.5  # gamma reaches pi early: [-1, lo) has no convex void
    for x, dps in ((-0.9, None), (lo - 1e-6, None), (-0.9, 40)):
        with pytest.raises(ValueError, match="feasible domain"):
            getattr(s, method)(x, dps=dps)


@pytest.mark.parametrize("method", ["gbar", "gbar_prime", "gbar_second", "angles"])
@pytest.mark.parametrize("dps", BAD_DPS)
def test_slit_methods_reject_bad_dps(method, dps):
    with pytest.raises(ValueError, match="dps"):
        getattr(_slit(), method)(0.25, dps=dps)


@pytest.mark.parametrize("y", [1.5, -1.5, 0.99, float("nan")])
@pytest.mark.parametrize("dps", [None, 30])
def test_gbar_inverse_rejects_y_outside_range(y, dps):
    # gbar maps the domain onto [-1, gbar(x_min)] = [-1, 0.8685...] for this slit
    with pytest.raises(ValueError, match=r"y = cos\(beta\)"):
        _slit().gbar_inverse(y, dps=dps)


@pytest.mark.parametrize("dps", BAD_DPS)
def test_other_slit_and_loop_methods_reject_bad_dps(dps):
    s, loop = _slit(), _loop()
    for call in (lambda: s.slope_at_compact(dps=dps), lambda: s.values(dps=dps),
                 lambda: s.gbar_inverse(-0.5, dps=dps),
                 lambda: loop.slope_at_compact(dps=dps),
                 lambda: __import__("numeric.slits.mobius", fromlist=["x"]).mobius_pq(
                     [(0.5, 0.375)] * 4, 1, dps=dps)):
        with pytest.raises(ValueError, match="dps"):
            call()


def test_slit_coefficients_rejects_bad_dps():
    for dps in BAD_DPS:
        with pytest.raises(ValueError, match="dps"):
            _slit().coefficients(dps=dps)


@pytest.mark.parametrize("dps", BAD_DPS)
def test_domains_reject_bad_dps(dps):
    with pytest.raises(ValueError, match="dps"):
        _slit().domain(dps=dps)
    with pytest.raises(ValueError, match="dps"):
        _loop().domain(dps=dps)
    with pytest.raises(ValueError, match="dps"):
        _loop().compatible_states(dps=dps)


def test_loop_rejects_bad_construction():
    s = _slit()
    with pytest.raises(ValueError, match="4 slits"):
        Loop([s] * 3)
    with pytest.raises(ValueError, match="4 slits"):
        Loop([s] * 5)
    with pytest.raises(ValueError, match="same curvature"):
        Loop([s, s, s, Slit(*GOOD, K=2)])
    with pytest.raises(ValueError, match=r"a \+ b = c \+ d"):
        Loop([GOOD, GOOD, GOOD, (0.5, 0.375, 0.5, 0.5)], K=1)


@pytest.mark.parametrize("dps", [None, 30])
def test_loop_rejects_x_outside_domain(dps):
    loop = _loop()
    _, cr = loop.domain()
    assert -1 < cr < 1
    for x in (-1.5, -1 - 1e-12, 2.0, cr + 1e-6, 0.5 * (cr + 1), float("nan")):
        if x <= cr and x >= -1:
            continue
        with pytest.raises(ValueError, match=r"cos\(beta_1\)"):
            loop(x, dps=dps)
        with pytest.raises(ValueError, match=r"cos\(beta_1\)"):
            loop.derivative(x, 1, dps=dps)


def _check_shown(msg, x, shown):
    """The message ends with what was given; text that fails the safe grammar
    (numeric.input.parse) instead quotes the text and the grammar's reason."""
    if isinstance(x, str):
        assert repr(x) in msg and "only numbers" in msg, msg
    else:
        assert msg.endswith(shown), msg


@pytest.mark.parametrize("dps", [None, 30])
@pytest.mark.parametrize("x, shown", [(None, "got None"), ("abc", "got the text 'abc'"),
                                      (1j, "got 1j (a complex)"), (float("nan"), "got nan"),
                                      (True, "got True")])
def test_non_numbers_get_a_clear_message(x, dps, shown):
    """Not a number: ValueError saying what was given and the allowed range (C2's report:
    TypeError for None, 'could not convert string to float' for text, np.float64 reprs)."""
    calls = [(lambda: _slit().gbar(x, dps=dps), r"x = cos\(alpha\) must be a finite real "
              r"number in the feasible domain \[-?[0-9.]+, 1\]"),
             (lambda: _slit().gbar_inverse(x, dps=dps), r"y = cos\(beta\) must be a finite "
              r"real number in the range \[-1, "),
             (lambda: _loop()(x, dps=dps), r"x = cos\(beta_1\) must be a finite real number "
              r"in the feasible domain \[-1, c_r = "),
             (lambda: mobius_loop([(0.5, 0.375)] * 4, 1, x, dps=dps),
              r"x = cos\(beta_1\) must be a finite real number in \[-1, 1\]")]
    for call, match in calls:
        with pytest.raises(ValueError, match=match) as err:
            call()
        _check_shown(str(err.value), x, shown)


@pytest.mark.parametrize("dps", [None, 30])
def test_out_of_range_message_has_no_numpy_repr(dps):
    for call in (lambda: _slit().gbar(np.float64(1.5), dps=dps),
                 lambda: _slit().gbar(np.array([0.5, 1.5])) if dps is None else
                 _slit().gbar(np.float64(1.5), dps=dps),
                 lambda: _loop()(np.float64(1.5), dps=dps),
                 lambda: mobius_loop([(0.5, 0.375)] * 4, 1, np.float64(1.5), dps=dps)):
        with pytest.raises(ValueError, match="1.5") as err:
            call()
        assert "np." not in str(err.value)


@pytest.mark.parametrize("order", [0, 3, 1.5, "1"])
def test_loop_derivative_rejects_bad_order(order):
    with pytest.raises(ValueError, match="order"):
        _loop().derivative(0.0, order)


@pytest.mark.parametrize("dps", BAD_DPS)
def test_loop_calls_reject_bad_dps(dps):
    with pytest.raises(ValueError, match="dps"):
        _loop()(0.0, dps=dps)
    with pytest.raises(ValueError, match="dps"):
        _loop().derivative(0.0, 1, dps=dps)


@pytest.mark.parametrize("pairs, K, x, dps, match", [
    ([(0.5, 0.375)] * 3, 1, 0.0, None, "4"),
    ([(0.5, 0.375)] * 5, 1, 0.0, None, "4"),
    ([(0.5,)] * 4, 1, 0.0, None, "pair"),
    ([(30.0, 30.0)] * 4, -1, 0.0, None, r"\(a \+ b\) sqrt\(-K\)"),
    ([(2.0, 2.0)] * 4, 1, 0.0, None, r"pi/sqrt\(K\)"),
    ([(0.0, 0.375)] * 4, 1, 0.0, None, "positive"),
    ([(0.5, 0.375)] * 4, 1, 1.5, None, r"\[-1, 1\]"),
    ([(0.5, 0.375)] * 4, 1, -1.5, 40, r"\[-1, 1\]"),
    ([(0.5, 0.375)] * 4, 1, 0.0, 0, "dps"),
    ([(0.5, 0.375)] * 4, 1, 0.0, 2.5, "dps"),
])
def test_mobius_loop_rejects_bad_input(pairs, K, x, dps, match):
    with pytest.raises(ValueError, match=match):
        mobius_loop(pairs, K, x, dps=dps)


# ---------------------------------------------------------------------------- precision
def _every_public_call():
    """(name, thunk) for every public numeric entry point, float64 and mpmath."""
    s, loop = _slit(), _loop()
    calls = []
    for dps in (None, 50):
        calls += [
            (f"Slit.gbar dps={dps}", lambda d=dps: s.gbar(0.25, dps=d)),
            (f"Slit.gbar_prime dps={dps}", lambda d=dps: s.gbar_prime(1.0, dps=d)),
            (f"Slit.gbar_second dps={dps}", lambda d=dps: s.gbar_second(-0.5, dps=d)),
            (f"Slit.angles dps={dps}", lambda d=dps: s.angles(0.25, dps=d)),
            (f"Slit.domain dps={dps}", lambda d=dps: s.domain(dps=d)),
            (f"Slit.gbar_inverse dps={dps}", lambda d=dps: s.gbar_inverse(-0.5, dps=d)),
            (f"Slit.slope_at_compact dps={dps}", lambda d=dps: s.slope_at_compact(dps=d)),
            (f"Slit.values dps={dps}", lambda d=dps: s.values(dps=d)),
            (f"Loop.slope_at_compact dps={dps}", lambda d=dps: loop.slope_at_compact(dps=d)),
            (f"Loop() dps={dps}", lambda d=dps: loop(0.1, dps=d)),
            (f"Loop.derivative dps={dps}", lambda d=dps: loop.derivative(-1.0, 2, dps=d)),
            (f"Loop.domain dps={dps}", lambda d=dps: loop.domain(dps=d)),
            (f"Loop.compatible_states dps={dps}", lambda d=dps: loop.compatible_states(dps=d)),
            (f"mobius_loop dps={dps}",
             lambda d=dps: mobius_loop([(0.5, 0.375)] * 4, 1, 0.3, dps=d)),
            (f"Slit() error dps={dps}", lambda d=dps: s.gbar(5.0, dps=d)),
            (f"Loop() error dps={dps}", lambda d=dps: loop(5.0, dps=d)),
        ]
    calls.append(("Slit(...) construction", lambda: Slit(*GOOD, K=mpmath.mpf(1) / 3)))
    return calls


@pytest.mark.parametrize("name, call", _every_public_call(), ids=lambda v: v if isinstance(v, str) else "")
def test_global_mpmath_precision_untouched(name, call):
    with mpmath.workdps(23):
        prec = mpmath.mp.prec
        try:
            call()
        except ValueError:
            pass  # the error cases: precision must be restored on the way out too
        assert mpmath.mp.dps == 23 and mpmath.mp.prec == prec, name


def test_results_carry_their_digits_at_low_global_precision():
    """A 100-digit result is not rounded to the caller's 15 digits."""
    with mpmath.workdps(15):
        v = _slit().gbar(0.25, dps=100)
    r = ref_slit(S.SlitParams(*GOOD, 1.0), 0.25, 0, 110)
    with mpmath.workdps(110):
        assert abs(v - r) < mpmath.mpf(10) ** -98


def test_threads_at_15_and_100_digits_get_sequential_results():
    loop = _loop()
    s = Slit(0.5, 0.25, 0.375, 0.375, K=2)
    _, cr = loop.domain()
    xs = [float(v) for v in np.linspace(-1, cr, 9)]

    def work(dps):
        return ([loop(x, dps=dps) for x in xs], [loop.derivative(x, 1, dps=dps) for x in xs[:-1]],
                [s.gbar(0.5 - x / 2, dps=dps) for x in xs])

    sequential = {d: work(d) for d in (15, 100)}
    got, errors = {}, []

    def job(key, dps):
        try:
            for _ in range(3):
                got.setdefault(key, []).append(work(dps))
        except Exception as exc:  # noqa: BLE001 -- reported below
            errors.append((key, exc))

    threads = [threading.Thread(target=job, args=(k, d))
               for k, d in ((0, 15), (1, 100), (2, 15), (3, 100))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors
    for key, dps in ((0, 15), (1, 100), (2, 15), (3, 100)):
        for res in got[key]:
            assert res == sequential[dps]  # bit-identical mpf values
    # and the 100-digit values are right (independent reference)
    r = ref_slit(S.SlitParams(0.5, 0.25, 0.375, 0.375, 2.0), 0.5 - xs[3] / 2, 0, 110)
    with mpmath.workdps(110):
        assert abs(sequential[100][2][3] - r) < mpmath.mpf(10) ** -98


# ---------------------------------------------------------------------------- corners
@settings(max_examples=25, deadline=None)
@given(S.slit_points(kinds=("zero",), shapes=[k for k in S.SHAPE_KINDS if k != "near_pi"]))
def test_K_to_zero_is_continuous_with_planar_input(p):
    """gbar at K = 1e-30/(a+b)^2 differs from K = 0 by O(K (a+b)^2) = 1e-30."""
    planar = Slit(*p.slit.sides, K=0)
    tiny = Slit(*p.slit.sides, K=1e-30 / (p.slit.a + p.slit.b) ** 2)
    lo_p, _ = planar.domain(dps=40)
    lo_t, _ = tiny.domain(dps=40)
    with mpmath.workdps(40):
        assert abs(lo_p - lo_t) < mpmath.mpf(10) ** -25
        x = max(mpmath.mpf(p.x), lo_p, lo_t)
    assert p.slit.K == 0
    for m in ("gbar", "gbar_prime"):
        if m == "gbar_prime" and x == max(lo_p, lo_t):
            continue  # gbar' is infinite at the gamma = pi end
        vp = getattr(planar, m)(x, dps=40)
        vt = getattr(tiny, m)(x, dps=40)
        with mpmath.workdps(40):
            scale = max(1, abs(vp))
            # close to the gamma = pi end the branch point amplifies the O(K) change
            gap = max(x - max(lo_p, lo_t), mpmath.mpf(10) ** -30)
            assert abs(vp - vt) <= mpmath.mpf(10) ** -24 * scale / gap, (m, p)


@settings(max_examples=20, deadline=None)
@given(S.slits())
def test_compact_state_is_exact(slit):
    s = Slit(*slit.sides, K=slit.K)
    assert s.gbar(1.0) == -1.0
    with mpmath.workdps(50):
        assert s.gbar(1, dps=50) == -1
        a = s.angles(1, dps=50)
        assert a[0] == 0 and a[2] == 0
        assert abs(a[1] - mpmath.pi) < mpmath.mpf(10) ** -48
        assert abs(a[3] - mpmath.pi) < mpmath.mpf(10) ** -48
    g1 = s.gbar_prime(1.0)
    assert math.isfinite(g1) and g1 < 0


@settings(max_examples=15, deadline=None)
@given(S.loops())
def test_loop_compact_state_and_finite_slope(lc):
    loop = Loop([Slit(*s.sides, K=s.K) for s in lc.slits])
    assert loop(-1.0) == -1.0
    with mpmath.workdps(40):
        assert loop(-1, dps=40) == -1
    slope = loop.derivative(-1.0, 1)
    assert math.isfinite(slope) and slope > 0
    assert math.isclose(slope, loop.slope_at_compact(), rel_tol=1e-12)


def test_near_the_curvature_bound_values_are_finite():
    """(a + b) sqrt(K) = pi (1 - 1e-12): still a valid slit with finite closed forms."""
    a, b, c = 0.5, 0.25, 0.375
    K = (math.pi * (1 - 1e-12) / (a + b)) ** 2
    s = Slit(a, b, c, a + b - c, K=K)
    lo, _ = s.domain()
    for x in (1.0, 0.5 * (lo + 1), lo + 1e-6 * (1 - lo)):
        for m in ("gbar", "gbar_prime", "gbar_second"):
            v = getattr(s, m)(x)
            assert math.isfinite(v), (m, x)


# ---------------------------------------------------------------------------- generators
def test_generators_reach_every_corner_with_valid_slits():
    """tests/strategies.py: exact closure, (a+b) sqrt K < pi, x feasible, every corner tag."""
    pts = S.random_slit_points(90, seed=0)
    tags = [p.tag.split("/") for p in pts]
    assert {t[0] for t in tags} == set(S.SHAPE_KINDS)
    assert {t[1] for t in tags} == {f"K-{k}" for k in S.K_KINDS}
    assert {t[2] for t in tags} == {f"x-{k}" for k in S.X_KINDS}
    # scaled perimeter (a+b) sqrt(K) down to 1e-15, and within 1e-12 (relative) of pi
    scaled = [(p.slit.a + p.slit.b) * math.sqrt(p.slit.K) for p in pts if p.slit.K]
    assert min(scaled) <= 1.01e-15 and max(scaled) >= math.pi * (1 - 1e-10)
    for p in pts:
        a, b, c, d, K = p.slit.args
        assert a + b == c + d and min(a, b, c, d) > 0
        s = Slit(a, b, c, d, K=K)
        assert not s.snapped
        lo, hi = s.domain(dps=40)
        with mpmath.workdps(40):
            assert lo <= p.x <= hi, p
        if K:
            assert (a + b) * math.sqrt(K) < math.pi
    # Moebius / kite / rhombus shapes really are what they say
    for p in pts:
        sh, (a, b, c, d) = p.tag.split("/")[0], p.slit.sides
        if sh == "mobius":
            assert (a, b) == (c, d)
        if sh == "kite":
            assert (a, b) == (d, c)
        if sh == "rhombus":
            assert a == b == c == d


def test_loop_generators_give_feasible_points_and_two_state_loops():
    for lp in S.random_loop_points(6, seed=1):
        assert len({s.K for s in lp.loop.slits}) == 1
        cr = S.loop_cr(lp.loop.slits)
        with mpmath.workdps(40):
            assert -1 <= lp.x <= cr
        assert S.feasible_loop(lp.loop.slits, lp.x)
    for lc in S.random_compatible_loops(2, seed=0):
        states = Loop([Slit(*s.sides, K=s.K) for s in lc.slits]).compatible_states()
        assert len(states) == 2 and states[0] == -1.0
