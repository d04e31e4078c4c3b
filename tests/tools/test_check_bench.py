"""Library-level tests of ``sqk check`` (numeric.tools.check*) and ``sqk bench``
(numeric.tools.bench*): rows pass at small samples, a wrong closed form fails, the tree
evaluator matches SymPy's own evalf, and the benchmark report carries median and spread.

Timings are printed by the commands but never asserted; the command lines are tested with
their own modules (check_cli, bench_cli).
"""
import ast
import pathlib
import re
import subprocess
import sys
import types

import mpmath
import pytest
import sympy as sp

from numeric.input.precision import result, working
from numeric.tools import bench, bench_timing, check, check_rows, check_sym
from numeric.tools.check_expr import compile_expr

ROOT = pathlib.Path(__file__).resolve().parents[2]


# ------------------------------------------------------------------------------------------
# sqk check
# ------------------------------------------------------------------------------------------

def test_check_rows_pass_at_small_samples():
    with mpmath.workdps(17):
        rows = check.run_checks(dps=20, samples=4, seed=1)
        assert mpmath.mp.dps == 17  # the global precision is never touched
    labels = [r.label for r in rows]
    assert labels == [lab for lab, _ in check.FORMULAS]
    for r in rows:
        assert r.status(15, 20) in ("ok", "n/a"), (r.label, r.failures, r.worst)
        if r.status(15, 20) == "ok":
            assert r.samples > 0 and r.digits(cap=20) >= 15
    table = check.format_table(rows, 20, 15)
    data = check.rows_json(rows, 20, 15)
    for label in ("sp-cos-1", "eq:supp-sp-dg", "eq:supp-sp-ddg", "eq:supp-sp-ddgp",
                  "eq:sp-para-loop", "eq:supp-sp-dgi", "eq:sp-comp"):
        assert label in labels and label in table
    assert [d["label"] for d in data] == labels
    assert all(d["status"] in ("ok", "n/a") for d in data)


def test_run_checks_progress_and_bad_arguments():
    calls = []
    rows = check.run_checks(dps=16, samples=1, seed=0,
                            progress=lambda i, n, row: calls.append((i, n, row.label)))
    assert [c[2] for c in calls] == [r.label for r in rows]
    assert all(1 <= i <= n for i, n, _ in calls)
    for kw in ({"dps": 0}, {"samples": 0}, {"samples": 2.5}, {"seed": -1},
               {"progress": "yes"}):
        with pytest.raises(ValueError):
            check.run_checks(**{"dps": 16, "samples": 1, **kw})


def test_check_fails_when_a_closed_form_is_wrong(monkeypatch):
    """A deliberately wrong gbar (off by 1e-12 x) must make its row FAIL, and only through
    the sym pairs (the reference and the numeric layer still agree)."""
    import sqk_symbolic.loop as real

    import tests.strategies as S

    def wrong_gbar(a, b, c, d, K, x):
        return real.gbar(a, b, c, d, K, x) + sp.Rational(1, 10**12) * x

    fake = types.ModuleType("sqk_symbolic.loop")
    for name in ("gbar_prime", "gbar_second", "loop_function"):
        setattr(fake, name, getattr(real, name))
    fake.gbar = wrong_gbar
    monkeypatch.setitem(sys.modules, "sqk_symbolic.loop", fake)
    slit = S.SlitParams(0.5, 0.375, 0.4375, 0.4375, 1.0)
    pts = [S.SlitPoint(slit, x, f"generic/x={x}") for x in (0.25, -0.5)]
    check_sym.sym_slit.cache_clear()
    try:
        row = check_rows.slit_row("sp-cos-1", "gbar", 0, pts, 20, compact=False)
    finally:
        check_sym.sym_slit.cache_clear()
    assert row.samples == 2
    assert row.status(15, 20) == "FAIL"
    assert row.digits("sym~ref") < 13 and row.digits("sym~num") < 13
    assert row.digits("num~ref") >= 19


def test_check_reports_missing_module(monkeypatch):
    monkeypatch.setitem(sys.modules, "sqk_symbolic.ellipse", None)  # import raises ImportError
    row = check_rows.tf_row([], 20)
    assert not row.available and "ellipse" in row.unavailable_reason
    assert row.status(15, 20) == "n/a"
    assert "not available" in check.format_table([row], 20, 15)


# ------------------------------------------------------------------------------------------
# The tree evaluator (no exec): against SymPy's own evalf at 50 digits
# ------------------------------------------------------------------------------------------

x, y = sp.symbols("x y", positive=True)
z = sp.Symbol("z", real=True)

#: every node kind the evaluator handles, at points inside each function's real domain
EXPRESSIONS = [
    sp.acos(x / 3) + sp.sqrt(2) * sp.pi,
    sp.sin(x * y) ** 3 / (1 + y ** 2) ** sp.Rational(3, 2) - sp.cos(x) ** -2,
    sp.tan(x / 2) + sp.cot(y) + sp.sec(x / 3) - sp.csc(y + 1),
    sp.asin(x / 2) + sp.atan(y) + sp.acot(x + y) + sp.atan2(z, x - 2),
    sp.exp(-x) * sp.log(y + 1) + sp.sinh(x) - sp.cosh(y / 2) + sp.tanh(z),
    sp.Abs(z) * sp.sign(z) + sp.E ** x + x ** y + sp.Float("0.1", 60) * z,
    sp.Rational(1, 7) * x ** sp.Rational(1, 3) + y ** sp.Rational(-5, 2) + 1 / sp.sqrt(x),
]
POINTS = [(sp.Rational(1, 3), sp.Rational(5, 4), sp.Rational(-7, 9)),
          (sp.Rational(3, 2), sp.Rational(1, 10), sp.Rational(2, 3))]


@pytest.mark.parametrize("expr", EXPRESSIONS, ids=lambda e: str(e)[:30])
def test_compiled_expression_matches_evalf(expr):
    f = compile_expr(expr, (x, y, z))
    for pt in POINTS:
        # source: SymPy's own evaluation of the same tree at exact rational input
        ref = expr.subs(dict(zip((x, y, z), pt))).evalf(50)
        with working(50) as ctx:
            v = result(f(ctx, *(ctx.mpf(p.p) / p.q for p in pt)), 50)
        with mpmath.workdps(60):
            assert abs(v - mpmath.mpf(sp.Float(ref, 50)._mpf_)) \
                <= mpmath.mpf(10) ** -45 * max(1, abs(v))


def test_compiled_closed_form_matches_evalf():
    """The slit closed form of sqk_symbolic.loop (sp-cos-1 and gbar'), compiled, against
    evalf of the same SymPy expression at an exact point."""
    import sqk_symbolic.loop as loop

    a, b, c, d, K = sp.symbols("a b c d K", positive=True)
    X = sp.Symbol("x", real=True)
    pt = (sp.Rational(1, 2), sp.Rational(3, 8), sp.Rational(7, 16), sp.Rational(7, 16), 1,
          sp.Rational(1, 4))
    for name in ("gbar", "gbar_prime"):
        expr = getattr(loop, name)(a, b, c, d, K, X)
        f = compile_expr(expr, (a, b, c, d, K, X))
        ref = expr.subs(dict(zip((a, b, c, d, K, X), pt))).evalf(50)
        with working(50) as ctx:
            v = result(f(ctx, *(ctx.mpf(sp.Rational(p).p) / sp.Rational(p).q for p in pt)), 50)
        with mpmath.workdps(60):
            assert abs(v - mpmath.mpf(sp.Float(ref, 50)._mpf_)) <= mpmath.mpf(10) ** -45


def test_compiled_closed_form_uses_private_context():
    f = check.compile_expr(sp.acos(z) + sp.sqrt(2) * sp.pi, (z,))
    with mpmath.workdps(15):
        with working(60) as ctx:
            v = result(f(ctx, ctx.mpf("0.5")), 60)
        assert mpmath.mp.dps == 15
    with mpmath.workdps(60):
        # source: acos(1/2) = pi/3
        assert abs(v - (mpmath.pi / 3 + mpmath.sqrt(2) * mpmath.pi)) < mpmath.mpf(10) ** -58


def test_compiled_expression_shares_subexpressions():
    """A subexpression repeated in the tree is computed once: (sin x)^2 + (sin x)^3 + sin x
    needs sin x once, its square, its cube and the sum (x is an argument; integer exponents
    are part of their power's operation)."""
    f = compile_expr(sp.sin(x) ** 2 + sp.sin(x) ** 3 + sp.sin(x), (x,))
    assert f.size == 4


def test_compile_expr_rejects_what_it_cannot_evaluate():
    with pytest.raises(ValueError, match="free symbol"):
        compile_expr(x + y, (x,))
    with pytest.raises(ValueError, match="cannot evaluate"):
        compile_expr(sp.gamma(x), (x,))
    with pytest.raises(ValueError, match="SymPy expression"):
        compile_expr("x + 1", (x,))
    with pytest.raises(ValueError, match="distinct"):
        compile_expr(x, (x, x))
    f = compile_expr(x + 1, (x,))
    with working(20) as ctx, pytest.raises(ValueError, match="expected 1"):
        f(ctx, 1, 2)


_FORBIDDEN_CALLS = {"eval", "exec", "sympify", "S"}


def test_no_eval_exec_sympify_in_numeric():
    """No module of numeric/ calls eval, exec, sympify or sympy.S (AST walk of every call),
    and the text has no ``eval(``/``exec(`` call."""
    bad = []
    for path in sorted((ROOT / "numeric").rglob("*.py")):
        text = path.read_text()
        for node in ast.walk(ast.parse(text)):
            if not isinstance(node, ast.Call):
                continue
            fn = node.func
            if isinstance(fn, ast.Name) and fn.id in _FORBIDDEN_CALLS:
                bad.append(f"{path.name}:{node.lineno} {fn.id}(")
            elif isinstance(fn, ast.Attribute) and (
                    fn.attr == "sympify" or (fn.attr == "S" and isinstance(fn.value, ast.Name)
                                             and fn.value.id in ("sp", "sympy"))):
                bad.append(f"{path.name}:{node.lineno} .{fn.attr}(")
        for m in re.finditer(r"(^|[^a-zA-Z_.])(eval|exec)\(", text, re.M):
            bad.append(f"{path.name}: text {m.group(2)}(")
    assert not bad, bad


def test_samples_and_check_do_not_import_hypothesis():
    code = ("import sys, numeric.tools.samples, numeric.tools.check; "
            "sys.exit(1 if 'hypothesis' in sys.modules else 0)")
    assert subprocess.run([sys.executable, "-c", code], cwd=ROOT).returncode == 0


def test_strategies_keep_every_name():
    import tests.strategies as S
    from numeric.tools import samples

    for name in samples.__all__ + ["slits", "slit_points", "mobius_slits", "loops",
                                   "mobius_loops", "loop_points"]:
        assert hasattr(S, name), name
    # every name the tests import from tests.strategies
    used = set()
    for path in (ROOT / "tests").rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and node.module == "tests.strategies":
                used |= {a.name for a in node.names}
    assert used and all(hasattr(S, n) for n in used), sorted(used)


# ------------------------------------------------------------------------------------------
# sqk bench
# ------------------------------------------------------------------------------------------

def test_timed_reports_median_and_spread():
    calls, setups = [], []
    st, value = bench_timing.timed(lambda arg: calls.append(arg) or len(calls), repeats=4,
                                   setup=lambda: setups.append(1) or len(setups))
    assert st["repeats"] == 4 and len(calls) == 4 and calls == [1, 2, 3, 4] and value == 4
    lo, hi = st["spread"]
    assert lo <= st["median"] <= hi
    for bad in (0, 1.5, True):
        with pytest.raises(ValueError):
            bench_timing.timed(lambda: None, repeats=bad)
    with pytest.raises(ValueError):
        bench_timing.timed(lambda: None, budget=-1)


def test_fit_exponent_recovers_a_power_law():
    # source: t = 3 n^1.5 exactly, so the log-log slope is 1.5
    sizes = [100, 400, 1600]
    assert bench_timing.fit_exponent(sizes, [3 * n ** 1.5 for n in sizes]) == \
        pytest.approx(1.5, abs=1e-12)


def test_blas_is_pinned_inside_timed_sections():
    threadpoolctl = pytest.importorskip("threadpoolctl")
    with bench_timing.one_blas_thread():
        pools = [p for p in threadpoolctl.threadpool_info() if p["user_api"] == "blas"]
        assert all(p["num_threads"] == 1 for p in pools)


def _timed_fields(row):
    assert set(row) >= {"median", "spread", "repeats"}, row
    lo, hi = row["spread"]
    assert 0 < lo <= row["median"] <= hi and row["repeats"] >= 1


def test_bench_collect_quick(monkeypatch):
    """collect(quick=True): machine, loop rows, pattern rows (real), energy rows (a stand-in:
    the real quick energy rows take several seconds; see the slow test below)."""
    fake = types.SimpleNamespace(rows=lambda quick: [dict(
        task="energy path", steps=1, **bench_timing.timed(lambda: sum(range(100)), 3)[0])])
    monkeypatch.setitem(bench._GROUPS, "energy", fake)
    calls = []
    with mpmath.workdps(17):
        report = bench.collect(quick=True, progress=lambda i, n, label: calls.append((i, n)))
        assert mpmath.mp.dps == 17
    assert calls[-1][0] == calls[-1][1] == len(calls)
    info = report["machine"]
    assert info["cores"] >= 1 and info["mpmath"] == mpmath.__version__
    assert "timed_blas_threads" in info and "blas" in info
    rows = report["loop"]["rows"]
    assert [(r["mode"], r["dps"]) for r in rows] == \
        [("float64 vector", None), ("float64 scalar", None)] + \
        [("mpmath", d) for d in bench.QUICK_MP_DIGITS]
    for r in rows:
        _timed_fields(r)
        # digits achieved against the 3D-vector reference (not a timing)
        assert r["digits"] >= (11 if r["dps"] is None else r["dps"] - 1), r
    tasks = {r["task"] for r in report["pattern"]}
    assert {"pattern solve", "sparse Newton", "dense baseline", "compatible states",
            "fit"} <= tasks
    for r in report["pattern"]:
        if r["task"] == "fit":
            assert r["sizes"] == "6x6, 12x12"
            continue
        _timed_fields(r)
        if r["task"] in ("sparse Newton", "dense baseline"):
            assert r["residual"] < 1e-12
        if r["task"] == "dense baseline":
            lo, hi = r["speedup_range"]
            assert lo <= r["speedup"] <= hi
    text = bench.format_report(report)
    assert "median [min-max]" in text and "machine:" in text and "BLAS:" in text
    for r in rows:
        assert bench_timing.fmt_timing(r) in text
    import json
    json.dumps(report)  # JSON-able as returned


@pytest.mark.slow
def test_bench_energy_quick_rows_compare_the_same_steps():
    from numeric.tools import bench_energy

    out = bench_energy.rows(quick=True)
    by = {r["task"]: r for r in out if r["task"] != "energy path"}
    newton, slsqp = by["Newton, first steps"], by["SLSQP baseline"]
    assert newton["steps"] == slsqp["steps"] and newton["cos_omega"] == slsqp["cos_omega"]
    # the two solvers reach the same energies (SLSQP with FD gradients: ~1e-5 relative)
    assert slsqp["max_rel_dE"] < 1e-4
    for r in out:
        _timed_fields(r)
    assert "SLSQP baseline" in bench.format_generic_table(out)
