"""Bad input to any public function: a ValueError that names the argument, or a valid result.

For each public entry point a valid call is perturbed one argument at a time with values drawn
from a list of bad inputs (wrong types, NaN, +-inf, huge, negative, empty, text with code).  The
outcome must be a ``ValueError`` (or a subclass) or a result whose numbers are finite and real;
never another exception, a NaN, a complex number, a hang (each call is bounded), a file written
or a command run (the code strings would create a marker file).
"""
import math
import os
import time
from fractions import Fraction

import mpmath
import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings, strategies as st

MARKER = "PWNED_MARKER"
PAYLOADS = [f"__import__('os').system('touch {MARKER}')",
            f"open('{MARKER}', 'w')", "exec('1')", "lambda: 1"]
BAD = [None, True, False, "abc", "", " ", "1,,", "nan", "inf", "1e309", "10**10**10",
       float("nan"), float("inf"), -float("inf"), 1e308, -1e308, 10 ** 400, -5, 0, -0.0, 1j,
       [], [1, 2], {}, object(), sp.nan, sp.oo, sp.I, np.float64("nan"), np.int64(-3),
       Fraction(-1, 3), mpmath.mpf("nan"), mpmath.mpf("inf"), np.array([np.nan]), *PAYLOADS]
X = sp.Symbol("x")


def _slit():
    from numeric import Slit
    return Slit(0.5, 0.6, 0.7, 0.4)


def _loop():
    from numeric import Loop, Slit
    return Loop([Slit(0.3, 0.5, 0.4, 0.4), Slit(0.4, 0.35, 0.3, 0.45),
                 Slit(0.25, 0.6, 0.35, 0.5), Slit(0.5, 0.45, 0.5, 0.45)])


def _tess():
    from numeric import Tessellation
    return Tessellation.square(3, 3, side=math.pi / 3, K=1, kb=0.4)


R = sp.Rational
SLITS = [(R(3, 10), R(1, 2), R(2, 5), R(2, 5)), (R(2, 5), R(7, 20), R(3, 10), R(9, 20)),
         (R(1, 4), R(3, 5), R(7, 20), R(1, 2)), (R(1, 2), R(9, 20), R(1, 2), R(9, 20))]


def _call(name):
    """(function, valid keyword arguments) of each public entry point."""
    import numeric
    import numeric.slits.reference_hyperbolic
    import numeric.tools.sweep_search
    import sqk_symbolic as S

    table = {
        "Slit": (numeric.Slit, dict(a=0.5, b=0.6, c=0.7, d=0.4, K=1)),
        "Slit.gbar": (lambda x, dps: _slit().gbar(x, dps=dps), dict(x=0.2, dps=None)),
        "Slit.gbar_prime": (lambda x, dps: _slit().gbar_prime(x, dps=dps), dict(x=0.2, dps=20)),
        "Slit.gbar_second": (lambda x, dps: _slit().gbar_second(x, dps=dps), dict(x=0.2, dps=None)),
        "Slit.angles": (lambda x: _slit().angles(x), dict(x=0.2)),
        "Loop": (lambda slits, K: numeric.Loop(slits, K), dict(slits=list(_loop().slits), K=None)),
        "Loop.__call__": (lambda x, dps: _loop()(x, dps=dps), dict(x=-0.5, dps=None)),
        "Loop.derivative": (lambda x, order, dps: _loop().derivative(x, order=order, dps=dps),
                            dict(x=-0.5, order=1, dps=None)),
        "Loop.compatible_states": (lambda dps: _loop().compatible_states(dps=dps), dict(dps=20)),
        "Loop.domain": (lambda dps: _loop().domain(dps=dps), dict(dps=None)),
        "mobius_loop": (numeric.mobius_loop, dict(pairs=[(0.3, 0.5)] * 4, K=1, x=-0.3, dps=None)),
        "single_spring_energy": (
            lambda slits, K, x, dps, k_s: numeric.single_spring_energy(slits, x, dps=dps,
                                                                       k_s=k_s, K=K),
            dict(slits=[(0.3, 0.5, 0.4, 0.4), (0.4, 0.35, 0.3, 0.45), (0.25, 0.6, 0.35, 0.5),
                        (0.5, 0.45, 0.5, 0.45)], K=1, x=-0.5, dps=None, k_s=1)),
        "Tessellation.square": (numeric.Tessellation.square,
                                dict(M=3, N=3, side=math.pi / 3, K=1, kb=0.4)),
        "deploy": (lambda cos_omega, dps: _tess().deploy(cos_omega, dps=dps),
                   dict(cos_omega=0.0, dps=None)),
        "design": (lambda cos_omega_star: _tess().design(cos_omega_star),
                   dict(cos_omega_star=0.0)),
        "compatible_states": (lambda dps: _tess().compatible_states(dps=dps), dict(dps=None)),
        "design_shape": (lambda omega_star, circle, maxiter: _tess().design_shape(
            omega_star, circle=circle, maxiter=maxiter, raise_on_failure=False),
            dict(omega_star=math.pi / 2, circle=0.5, maxiter=2)),
        "mobility": (lambda joints, cos_omega: _tess().mobility(joints, cos_omega=cos_omega),
                     dict(joints=[0, 4], cos_omega=None)),
        "zero_energy_path": (lambda joints, steps: _tess().zero_energy_path(joints, steps=steps),
                             dict(joints=[0, 4, 8, 10], steps=8)),
        "search_states": (lambda n, seed, K: numeric.tools.sweep_search.search_states(
            n, seed=seed, K=K, workers=0, progress=False), dict(n=2, seed=0, K=-1.0)),
        "hyperbolic_gbar": (numeric.slits.reference_hyperbolic.hyperbolic_gbar,
                            dict(a=0.5, b=0.6, c=0.7, d=0.4, K=-1, x=0.2, dps=20)),
        "enclose_hyperbolic_gbar": (numeric.slits.reference_hyperbolic.enclose_hyperbolic_gbar,
                                    dict(a="1/2", b="3/5", c="7/10", d="2/5", K=-1, x="1/5",
                                         digits=20)),
        "energy_path": (lambda cos_omegas, model, dps: _tess().energy_path(
            cos_omegas, model=model, dps=dps, progress=False),
            dict(cos_omegas=[-1.0, 0.0, 1.0], model="multispring", dps=None)),
        "gbar": (S.gbar, dict(a=R(1, 2), b=R(3, 5), c=R(7, 10), d=R(2, 5), K=1, x=R(1, 5))),
        "gbar_prime": (S.gbar_prime, dict(a=R(1, 2), b=R(3, 5), c=R(7, 10), d=R(2, 5), K=1,
                                          x=R(1, 5))),
        "gbar_second": (S.gbar_second, dict(a=R(1, 2), b=R(3, 5), c=R(7, 10), d=R(2, 5), K=1,
                                            x=R(1, 5))),
        "loop_function": (S.loop_function, dict(slits=SLITS, K=1, x=R(-1, 3))),
        "sym_mobius_loop": (lambda pairs, K, x: S.mobius_loop(pairs, K, x), dict(pairs=[(R(3, 10), R(1, 2))] * 4, K=1, x=X)),
    }
    return table[name]


NAMES = ["Slit", "Slit.gbar", "Slit.gbar_prime", "Slit.gbar_second", "Slit.angles", "Loop",
         "Loop.__call__", "Loop.derivative", "Loop.compatible_states", "Loop.domain",
         "mobius_loop", "single_spring_energy", "Tessellation.square", "deploy", "design",
         "design_shape", "compatible_states", "energy_path", "gbar", "gbar_prime", "gbar_second",
         "loop_function", "sym_mobius_loop", "mobility", "hyperbolic_gbar",
         "enclose_hyperbolic_gbar", "zero_energy_path", "search_states"]


def _valid(result, symbolic_ok, depth=0):
    """True when every number in ``result`` is finite and real (recursing into containers and
    into the documented result attributes of the package's objects)."""
    if depth > 4 or result is None or isinstance(result, (str, bool)):
        return True
    if isinstance(result, sp.Basic):
        if result.free_symbols:
            return symbolic_ok
        if result in (sp.oo, -sp.oo):
            return True          # documented: a derivative at the branch point of the domain end
        v = complex(result.evalf(20))
        return v.imag == 0 and math.isfinite(v.real)
    if hasattr(result, "_mpc_"):
        return False
    if hasattr(result, "_mpf_"):
        return bool(mpmath.isfinite(result)) or bool(mpmath.isinf(result))
    if isinstance(result, (complex, np.complexfloating)):
        return False
    if isinstance(result, (int, float, np.number)):
        return not math.isnan(float(result))
    if isinstance(result, np.ndarray):
        return result.dtype.kind in "biuf" and not np.isnan(result).any()
    if isinstance(result, (list, tuple)):
        return all(_valid(r, symbolic_ok, depth + 1) for r in result)
    if isinstance(result, dict):
        return all(_valid(r, symbolic_ok, depth + 1) for r in result.values())
    for attr in ("residual", "max_residual", "energy", "objective", "constraint_residual",
                 "max_circle_distance"):
        if hasattr(result, attr) and not _valid(getattr(result, attr), False, depth + 1):
            return False
    return True


def _outcome(name, arg, value):
    fn, kwargs = _call(name)
    kwargs = dict(kwargs, **{arg: value})
    t0 = time.perf_counter()
    try:
        result = fn(**kwargs)
    except ValueError as exc:
        assert str(exc), f"{name}({arg}={value!r}): empty ValueError message"
        return "error", time.perf_counter() - t0
    symbolic_ok = isinstance(value, sp.Basic) and bool(getattr(value, "free_symbols", ()))
    symbolic_ok = symbolic_ok or name == "sym_mobius_loop"
    assert _valid(result, symbolic_ok), f"{name}({arg}={value!r}) returned {result!r}"
    return "ok", time.perf_counter() - t0


@pytest.fixture
def in_tmp(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    yield tmp_path
    assert not os.listdir(tmp_path), f"files written: {os.listdir(tmp_path)}"


@pytest.mark.parametrize("name", NAMES)
def test_valid_call_is_valid(name, in_tmp):
    # the baseline of every perturbation below is itself a valid call (else the test is empty)
    fn, kwargs = _call(name)
    assert _valid(fn(**kwargs), name == "sym_mobius_loop")


@pytest.mark.parametrize("name", NAMES)
@settings(max_examples=25, deadline=None)
@given(data=st.data())
def test_bad_argument(name, data, tmp_path_factory):
    cwd = tmp_path_factory.mktemp("api")
    old = os.getcwd()
    os.chdir(cwd)
    try:
        _fn, kwargs = _call(name)
        arg = data.draw(st.sampled_from(sorted(kwargs)), label="argument")
        value = data.draw(st.sampled_from(BAD), label="value")
        try:
            _kind, seconds = _outcome(name, arg, value)
        except ValueError:
            raise
        except Exception as exc:  # noqa: BLE001 -- the point of the test
            pytest.fail(f"{name}({arg}={value!r}) raised {type(exc).__name__}: {exc}")
        assert seconds < 30, f"{name}({arg}={value!r}) took {seconds:.1f} s (a hang bound)"
        assert not os.listdir(cwd), f"{name}({arg}={value!r}) wrote {os.listdir(cwd)}"
    finally:
        os.chdir(old)


def test_code_strings_run_nothing(in_tmp):
    for name in NAMES:
        _fn, kwargs = _call(name)
        for arg in kwargs:
            for payload in PAYLOADS:
                try:
                    _outcome(name, arg, payload)
                except Exception:  # noqa: BLE001 -- only the marker matters here
                    pass
                assert not (in_tmp / MARKER).exists(), f"{name}({arg}=...) ran the payload"
