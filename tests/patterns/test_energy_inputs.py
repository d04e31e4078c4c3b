"""Bad input to the energy-path entry points (numeric.patterns.energy): hypothesis draws.

Every argument of :func:`energy_path` and :func:`hessian_spectrum` is drawn from good and bad
values on small (3 x 3) patterns.  The outcome must be a ``ValueError`` (naming the argument,
when the value is certainly bad) or a valid result: finite real numbers, no NaN, no complex
numbers.  A call must not hang: ``elapsed < 20 s`` is a hang bound, not a benchmark.

Independent comparison: the exact-input polish is checked against the SM's eta with cross
products evaluated in mpmath at the polished corners (not the code's atan2 form).
"""
from __future__ import annotations

import math
import time
import types
from fractions import Fraction

import mpmath
import numpy as np
import pytest
import sympy
from hypothesis import given, settings, strategies as st

from numeric.patterns import energy as en

pattern = pytest.importorskip("numeric.patterns.pattern")

HANG_BOUND = 20.0      # seconds; a call that takes longer is treated as a hang

NAN, INF = float("nan"), float("inf")
CODE = ["__import__('os').system('true')", "open('/etc/passwd').read()", "lambda: 0",
        "().__class__.__bases__", "[x for x in ()]", "exec('1')", "9**9**9", "x", "1 +", "",
        "  ", "pi pi", "1e999", "nan", "inf", "-inf", "1.5", "-1.01", "2*pi", "sqrt(-1)"]


@pytest.fixture(scope="module")
def tess3():
    return pattern.Tessellation.square(3, 3, 1.0, 1.0, kb=0.4)


@pytest.fixture(scope="module")
def model3(tess3):
    return en.SpringModel.from_tessellation(tess3)


# ----------------------------------------------------------------------------------------
# strategies
# ----------------------------------------------------------------------------------------

def _is_good_text(text):
    """True for text that the safe grammar reads as a number in [-1, 1]."""
    from numeric.input.parse import parse_number

    try:
        return -1 <= parse_number(text) <= 1
    except ValueError:
        return False


#: one cos(omega) that is certainly not in [-1, 1] (or not a number at all)
bad_cos = st.one_of(
    st.sampled_from([None, NAN, INF, -INF, 1.5, -1.0000001, 2, -3, True, False, 1 + 0j,
                     complex(0.5, 0.1), b"0.5", object(), [0.1], {}, (0.1,), np.float64(NAN),
                     np.float32(1.5), np.int64(2), mpmath.mpf("1.5"), mpmath.mpf("nan"),
                     mpmath.mpc(0.1, 0.1), sympy.Integer(2), sympy.I, sympy.Symbol("x"),
                     sympy.nan, sympy.oo, Fraction(3, 2), Fraction(-7, 5)] + CODE),
    st.floats(allow_nan=True).filter(lambda x: not -1 <= x <= 1),
    st.integers().filter(lambda n: abs(n) > 1),
    st.text(max_size=10).filter(lambda t: not _is_good_text(t)),
)

#: one cos(omega) in [-1, 1] in every accepted form
good_cos = st.one_of(
    st.floats(-1, 1),
    st.fractions(-1, 1, max_denominator=40),
    st.sampled_from(["-1/2", "cos(pi/3)", "1/sqrt(2)", "0", "-1", np.float32(0.25),
                     np.int64(0), mpmath.mpf("0.3"), sympy.Rational(1, 3), sympy.sqrt(2) / 2,
                     -1, 1, 0]),
)


def _value(c):
    """Float value of a good cos(omega) (for sorting the drawn lists)."""
    if isinstance(c, str):
        from numeric.input.parse import parse_number

        return parse_number(c)
    return float(c)


good_cos_list = st.one_of(
    st.integers(1, 3),
    st.lists(good_cos, min_size=1, max_size=3).map(lambda v: sorted(v, key=_value)),
    st.sampled_from(["-1/2, 0", "-1, cos(2*pi/3)", np.array([-0.5, 0.25])]),
)

bad_cos_list = st.one_of(
    st.sampled_from([None, [], (), "", " , ", b"-0.5", 0, -5, en.MAX_STATES, 10 ** 12, True,
                     NAN, 0.5, {}, {0.5: 1}, object(), np.zeros((2, 2)), np.array([]),
                     np.array([NAN]), iter([]), [0.5, -0.5], "0.5, -0.5", "-1, x",
                     range(-3, 0)] + CODE),
    st.tuples(st.lists(good_cos, max_size=1), bad_cos, st.lists(good_cos, max_size=1))
    .map(lambda t: t[0] + [t[1]] + t[2]),
    st.integers(max_value=0),
    st.integers(min_value=en.MAX_STATES),
)

bad_model = st.one_of(st.sampled_from([None, "", "Multispring", "single spring", "both", 0, 1.0,
                                       ["multispring"], ("single-spring",), {"multispring"},
                                       np.array(["multispring"]), b"multispring", object()]),
                      st.text(max_size=12).filter(lambda t: t not in en.MODELS))

bad_dps = st.one_of(st.sampled_from([True, False, 0, -1, 100001, 10 ** 30, 15.0, NAN, "30", "",
                                     [30], np.float64(20), np.int64(0), np.int64(-5),
                                     np.uint64(2 ** 63), mpmath.mpf(20), Fraction(30),
                                     sympy.Integer(30), object()]),
                    st.integers(max_value=0), st.integers(min_value=100001), st.floats(),
                    st.text(max_size=6))
good_dps = st.sampled_from([None, None, 15, 20, np.int64(20), np.int32(16), np.int16(12)])

bad_polish = st.sampled_from([5, -1, 1.0, "0", b"0", [0.0], [True], [10], [-1], [None], {0: 0},
                              object(), [[0]], np.array([0.5]), [2 ** 70]])
good_polish = st.sampled_from([None, [0], [], (0,), np.array([0]), 0, np.int64(0)])

bad_progress = st.sampled_from(["yes", "", 1, 0, 1.0, [], [True], object(), b"x", np.int64(1)])
good_progress = st.sampled_from([False, None, np.False_, lambda c: None, True])

bad_flag = st.sampled_from([None, 1, 0, "True", "", [], 1.0, object(), np.int64(1)])
good_flag = st.sampled_from([True, False, np.True_, np.False_])

bad_spectrum = st.one_of(st.sampled_from([-1, 1.5, "3", None, True, False, [2], np.float64(2),
                                          object(), NAN]),
                         st.integers(max_value=-1))
good_spectrum = st.sampled_from([0, 1, 2, np.int64(1)])


def _fake_tess(tess, **broken):
    """A Tessellation-like object carrying tess's data contract with some fields broken."""
    data = dict(K=tess.K, M=tess.M, N=tess.N, side=tess.side, panel_ids=tess.panel_ids,
                corners=tess.corners, hinges=tess.hinges, omega_triple=tess.omega_triple,
                deploy=tess.deploy, slits=tess.slits)
    for key, value in broken.items():
        if key in ("corners", "hinges", "omega_triple", "deploy", "slits") and \
                not callable(value):
            value = (lambda v: (lambda *a: v))(value)
        data[key] = value
    return types.SimpleNamespace(**data)


def _bad_tess_values(tess):
    c = tess.corners()
    c_nan = c.copy()
    c_nan[0, 0, 0] = NAN
    return [
        None, 3, "tess", object(), {}, [c], c, np.zeros((9, 4, 3)),
        types.SimpleNamespace(corners=tess.corners),
        _fake_tess(tess, corners=None), _fake_tess(tess, corners="junk"),
        _fake_tess(tess, corners=np.zeros((9, 4, 3))), _fake_tess(tess, corners=2 * c),
        _fake_tess(tess, corners=c_nan), _fake_tess(tess, corners=c[:, :3]),
        _fake_tess(tess, hinges=None), _fake_tess(tess, hinges=5),
        _fake_tess(tess, hinges=[((0, 9), (1, 0))]), _fake_tess(tess, hinges=[("a", "b")]),
        _fake_tess(tess, hinges=[((0, 0), (0, 1))]),
        _fake_tess(tess, omega_triple=None), _fake_tess(tess, omega_triple=((0, 0), (1, 1))),
        _fake_tess(tess, omega_triple=((0, 0), (0, 0), (0, 0))),
        _fake_tess(tess, omega_triple=((99, 0), (0, 0), (0, 1))),
        _fake_tess(tess, omega_triple=((0, 0), (0, 1), (0, 2))),
        _fake_tess(tess, K=-1.0), _fake_tess(tess, K="x"), _fake_tess(tess, K=NAN),
        _fake_tess(tess, K=None), _fake_tess(tess, K=0.5), _fake_tess(tess, K=sympy.I),
        _fake_tess(tess, M=None), _fake_tess(tess, M="3"), _fake_tess(tess, side=None),
        _fake_tess(tess, panel_ids=None), _fake_tess(tess, panel_ids=[[0]]),
        _fake_tess(tess, panel_ids=[(1, 1)]),
    ]


def _odd_tess_values(tess):
    """Tessellation-like objects that may be valid: ValueError or a valid result."""
    return [_fake_tess(tess), _fake_tess(tess, deploy=None),
            _fake_tess(tess, deploy=lambda c: None), _fake_tess(tess, hinges=[]),
            _fake_tess(tess, hinges=tess.hinges()[: len(tess.hinges()) // 2]),
            _fake_tess(tess, K="1"), _fake_tess(tess, K=sympy.Integer(1))]


# ----------------------------------------------------------------------------------------
# checks
# ----------------------------------------------------------------------------------------

def _finite_real(x):
    if hasattr(x, "_mpc_") or isinstance(x, complex):
        return False
    if hasattr(x, "_mpf_"):
        return bool(mpmath.isfinite(x))
    return isinstance(x, (float, int, np.floating)) and math.isfinite(float(x))


def _check_records(recs, n_states):
    assert isinstance(recs, list) and len(recs) == n_states
    for r in recs:
        for value in (r.cos_omega, r.energy, r.constraint_residual, r.stationarity,
                      r.multiplier):
            assert _finite_real(value), value
        assert -1 <= r.cos_omega <= 1
        assert float(r.energy) >= -1e-12
        for key, ev in r.extra.items():
            if key == "jumps":           # the branch jumps since the previous record
                for j in ev:
                    assert -1 <= j["cos_omega"] <= r.cos_omega
                    assert 0 <= j["chosen"] < len(j["candidates"])
                    assert all(math.isfinite(c["energy"]) for c in j["candidates"])
                continue
            ev = np.asarray(ev)
            assert ev.dtype.kind == "f" and np.all(np.isfinite(ev))


def _run(call, name=None):
    """Call; return (result or None, the ValueError or None).  Only ValueError may escape,
    and only within the hang bound; a certainly bad ``name`` must raise naming itself."""
    t0 = time.perf_counter()
    try:
        out, err = call(), None
    except ValueError as exc:
        out, err = None, exc
    elapsed = time.perf_counter() - t0
    assert elapsed < HANG_BOUND, f"call took {elapsed:.1f} s"
    if name is not None:
        assert err is not None, f"bad {name} was accepted"
        assert name in str(err), f"message does not name {name}: {err}"
    return out, err


def _n_states(cos_omegas):
    if isinstance(cos_omegas, (int, np.integer)):
        return int(cos_omegas) + 1
    if isinstance(cos_omegas, str):
        return len([p for p in cos_omegas.split(",") if p.strip()])
    return len(cos_omegas)


# ----------------------------------------------------------------------------------------
# energy_path
# ----------------------------------------------------------------------------------------

ARGS = ("cos_omegas", "model", "dps", "polish", "progress", "configurations", "spectrum")
BAD = dict(cos_omegas=bad_cos_list, model=bad_model, dps=bad_dps, polish=bad_polish,
           progress=bad_progress, configurations=bad_flag, spectrum=bad_spectrum)


@settings(max_examples=40, deadline=None)
@given(data=st.data())
def test_energy_path_bad_argument_raises_value_error_naming_it(data, tess3, model3):
    """One argument certainly bad, the others good: ValueError naming that argument."""
    which = data.draw(st.sampled_from(("tess",) + ARGS))
    kw = dict(cos_omegas=data.draw(good_cos_list), model="multispring", dps=None,
              polish=None, progress=False, configurations=False, spectrum=0)
    tess = data.draw(st.sampled_from([tess3, model3]))
    if which == "tess":
        tess = data.draw(st.sampled_from(_bad_tess_values(tess3)))
    else:
        kw[which] = data.draw(BAD[which])
    _run(lambda: en.energy_path(tess, **kw), name=which)


@settings(max_examples=30, deadline=None)
@given(data=st.data())
def test_energy_path_any_mix_gives_value_error_or_a_valid_path(data, tess3, model3):
    """Good values in every accepted form (numpy integers, Fractions, text through the
    grammar, SymPy and mpmath numbers), sometimes one bad or odd value: a ValueError or a
    path of finite real records, one per state."""
    kw = dict(cos_omegas=data.draw(good_cos_list),
              model=data.draw(st.sampled_from(en.MODELS)), dps=data.draw(good_dps),
              polish=data.draw(good_polish), progress=data.draw(good_progress),
              configurations=data.draw(good_flag), spectrum=data.draw(good_spectrum))
    tess = data.draw(st.sampled_from([tess3, model3] + _odd_tess_values(tess3)))
    which = data.draw(st.sampled_from((None, None) + ARGS))
    if which is not None:
        kw[which] = data.draw(st.one_of(BAD[which], st.just(kw[which])))
    out, err = _run(lambda: en.energy_path(tess, **kw))
    if err is None:
        _check_records(out, _n_states(kw["cos_omegas"]))


def test_numpy_integers_and_exact_text_are_accepted(tess3):
    """dps as np.int64, a step count as np.int32, cos(omega) as grammar text and exact
    numbers; the polish keeps exact input: eta = 1/3 to ~dps digits, checked with the SM's
    cross-product eta in mpmath at the polished corners (a float 1/3 would be off by 1e-17)."""
    recs = en.energy_path(tess3, np.int32(2), progress=False)
    assert len(recs) == 3
    recs = en.energy_path(tess3, ["-1/2", "1/3"], dps=np.int64(40), progress=False)
    m = recs[1].configuration.model
    Ymp = recs[1].configuration.Ymp
    with mpmath.workdps(60):
        v1, v2, v3 = (mpmath.matrix(Ymp[v]) for v in (m.f2, m.x1, m.f1))

        def cross(u, v):
            return mpmath.matrix([u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
                                  u[0] * v[1] - u[1] * v[0]])
        a, b = cross(v1, v2), cross(v3, v2)
        eta = sum(a[i] * b[i] for i in range(3)) / (mpmath.norm(a) * mpmath.norm(b))
        assert abs(eta - mpmath.mpf(1) / 3) < mpmath.mpf(10) ** -36
    same = en.energy_path(tess3, [Fraction(-1, 2), sympy.Rational(1, 3)], dps=40,
                          progress=False)
    assert same[1].energy == recs[1].energy


def test_convergence_error_is_a_value_error():
    """The documented solver failure is a ValueError too (and stays a RuntimeError)."""
    assert issubclass(en.ConvergenceError, ValueError)
    assert issubclass(en.ConvergenceError, RuntimeError)


def test_messages_name_the_allowed_range(tess3):
    cases = [(dict(cos_omegas=[1.5]), "[-1, 1]"), (dict(cos_omegas=0), "[1, "),
             (dict(cos_omegas=[0.0], model="x"), "'multispring', 'single-spring'"),
             (dict(cos_omegas=[0.0], dps=0), "between 1 and 100000"),
             (dict(cos_omegas=[0.0], polish=[3]), "0 .. 0"),
             (dict(cos_omegas=[0.0], spectrum=-1), "[0, inf)")]
    for kw, text in cases:
        with pytest.raises(ValueError) as exc:
            en.energy_path(tess3, progress=False, **kw)
        assert text in str(exc.value), (kw, str(exc.value))


# ----------------------------------------------------------------------------------------
# hessian_spectrum
# ----------------------------------------------------------------------------------------

bad_k = st.one_of(st.sampled_from([0, -1, 1.5, "3", None, True, [2], np.float64(2), object()]),
                  st.integers(max_value=0))
good_k = st.one_of(st.integers(1, 8), st.sampled_from([np.int64(3), 10 ** 30]))


def _bad_states(model):
    Y = model.Y0.copy()
    Y_nan = Y.copy()
    Y_nan[0, 0] = NAN
    return [5, "state", (Y,), (Y, 0.0, 1.0), (Y[:-1], 0.0), (Y_nan, 0.0),
            (Y, NAN), (Y, INF), (Y, "x"), (Y, [1.0, 2.0]), (2 * Y, 0.0), (np.zeros_like(Y), 0.0),
            ("Y", 0.0), (Y.tolist()[:2], 0.0), (Y + 1j, 0.0)]


@settings(max_examples=30, deadline=None)
@given(data=st.data())
def test_hessian_spectrum_bad_argument_raises_value_error_naming_it(data, tess3, model3):
    which = data.draw(st.sampled_from(("tess", "cos_omega", "k", "constrained", "state")))
    tess = data.draw(st.sampled_from([tess3, model3]))
    kw = dict(cos_omega=data.draw(good_cos), k=data.draw(good_k),
              constrained=data.draw(good_flag), state=None)
    if which == "tess":
        tess = data.draw(st.sampled_from(_bad_tess_values(tess3)))
    elif which == "cos_omega":
        kw["cos_omega"] = data.draw(st.one_of(bad_cos, st.sampled_from([[0.1], (0.1, 0.2)])))
    elif which == "k":
        kw["k"] = data.draw(bad_k)
    elif which == "constrained":
        kw["constrained"] = data.draw(bad_flag)
    else:
        kw["state"] = data.draw(st.sampled_from(_bad_states(model3)))
    _run(lambda: en.hessian_spectrum(tess, **kw), name=which)


@settings(max_examples=25, deadline=None)
@given(data=st.data())
def test_hessian_spectrum_mix_gives_value_error_or_real_eigenvalues(data, tess3, model3):
    tess = data.draw(st.sampled_from([tess3, model3] + _odd_tess_values(tess3)))
    kw = dict(cos_omega=data.draw(st.one_of(good_cos, bad_cos)), k=data.draw(
        st.one_of(good_k, bad_k)), constrained=data.draw(st.one_of(good_flag, bad_flag)))
    if data.draw(st.booleans()):
        rec = en.energy_path(model3, [0.0], progress=False)[0]
        kw["state"] = data.draw(st.sampled_from(
            [(rec.configuration.Y, rec.multiplier)] + _bad_states(model3)))
    out, err = _run(lambda: en.hessian_spectrum(tess, **kw))
    if err is None:
        assert isinstance(out, np.ndarray) and out.dtype.kind == "f"
        assert 1 <= len(out) <= int(kw["k"]) and np.all(np.isfinite(out))
        assert np.all(np.diff(out) >= 0)                     # ascending


def test_spectrum_at_a_given_state_equals_the_followed_state(model3):
    """The same eigenvalues whether the state is found by continuation or passed in
    (two routes to one number: follow([target]) vs the path record at that cos(omega))."""
    rec = en.energy_path(model3, [0.0], progress=False)[0]
    a = en.hessian_spectrum(model3, 0.0, k=4)
    b = en.hessian_spectrum(model3, 0.0, k=4, state=(rec.configuration.Y, rec.multiplier))
    assert np.allclose(a, b, rtol=1e-8, atol=1e-10)


def test_panels_that_fall_apart_are_rejected(tess3):
    """Without hinges the panels are separate rigid pieces (no tessellation): ValueError
    naming tess, not a singular KKT factorisation."""
    with pytest.raises(ValueError, match="tess.*connect all panels"):
        en.energy_path(_fake_tess(tess3, hinges=[]), [0.0], progress=False)


def test_facade_keeps_every_public_name_and_composes_the_parts(model3):
    """numeric.patterns.energy still exposes the names other modules and tests import, and
    SpringModel is the composition of the four objects (same numbers through either)."""
    for name in en.__all__:
        assert getattr(en, name) is not None
    from numeric.patterns.energy_constraint import OpeningConstraint
    from numeric.patterns.energy_follow import PathFollower
    from numeric.patterns.energy_kkt import KKTSolver
    from numeric.patterns.energy_network import SpringNetwork

    m = model3
    assert isinstance(m.network, SpringNetwork) and isinstance(m.constraint, OpeningConstraint)
    assert isinstance(m.solver, KKTSolver) and isinstance(m.follower, PathFollower)
    Y = m.kinematic_start(0.3)
    assert m.energy(Y) == m.network.energy(Y) and m.theta(Y) == m.constraint.theta(Y)
    m.first_step = 0.1                       # writable, stored on the follower
    assert m.follower.first_step == 0.1
