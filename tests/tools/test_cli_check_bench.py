"""Smoke tests of ``sqk check`` and ``sqk bench --quick`` (in-process, small samples).

Timings are printed by the commands but never asserted.
"""
import json
import sys
import types

import mpmath
import pytest
import sympy as sp

from numeric.tools import bench, check, cli


def test_check_passes_in_process(tmp_path, capsys):
    out = tmp_path / "check.json"
    with mpmath.workdps(17):
        code = check.main(["--samples", "4", "--dps", "20", "--seed", "1", "--quiet",
                           "--json", str(out)])
        assert mpmath.mp.dps == 17  # the global precision is never touched
    text = capsys.readouterr().out
    assert code == 0, text
    data = json.loads(out.read_text())
    assert data["passed"] is True and data["dps"] == 20
    labels = {r["label"] for r in data["rows"]}
    for label in ("sp-cos-1", "eq:supp-sp-dg", "eq:supp-sp-ddg", "eq:supp-sp-ddgp",
                  "eq:sp-para-loop", "eq:supp-sp-dgi", "eq:sp-comp"):
        assert label in labels
        assert label in text
    for r in data["rows"]:
        assert r["status"] in ("ok", "n/a"), r
        if r["status"] == "ok":
            assert r["samples"] > 0 and r["digits"] >= 15


def test_check_via_sqk_dispatcher(capsys):
    code = cli.main(["check", "--samples", "1", "--dps", "16", "--quiet"])
    assert code == 0
    assert "sqk check: dps = 16" in capsys.readouterr().out


@pytest.mark.parametrize("argv", [["--dps", "0"], ["--dps", "-5"], ["--samples", "0"]])
def test_check_rejects_bad_arguments(argv, capsys):
    assert check.main(argv) == 2
    assert "sqk check" in capsys.readouterr().err


def test_check_fails_when_a_closed_form_is_wrong(monkeypatch):
    """A deliberately wrong gbar (off by 1e-12 x) must make its row FAIL, and only through
    the sym pairs (the reference and the numeric layer still agree)."""
    import tests.strategies as S
    import sqk_symbolic.loop as real

    def wrong_gbar(a, b, c, d, K, x):
        return real.gbar(a, b, c, d, K, x) + sp.Rational(1, 10**12) * x

    fake = types.ModuleType("sqk_symbolic.loop")
    for name in ("gbar_prime", "gbar_second", "loop_function"):
        setattr(fake, name, getattr(real, name))
    fake.gbar = wrong_gbar
    monkeypatch.setitem(sys.modules, "sqk_symbolic.loop", fake)
    slit = S.SlitParams(0.5, 0.375, 0.4375, 0.4375, 1.0)
    pts = [S.SlitPoint(slit, x, f"generic/x={x}") for x in (0.25, -0.5)]
    check._sym_slit.cache_clear()
    try:
        row = check._slit_row("sp-cos-1", "gbar", 0, pts, 20, compact=False)
    finally:
        check._sym_slit.cache_clear()
    assert row.samples == 2
    assert row.status(15, 20) == "FAIL"
    assert row.digits("sym~ref") < 13 and row.digits("sym~num") < 13
    assert row.digits("num~ref") >= 19


def test_check_reports_missing_module(monkeypatch):
    monkeypatch.setitem(sys.modules, "sqk_symbolic.ellipse", None)  # import raises ImportError
    row = check._tf_row([], 20)
    assert not row.available and "ellipse" in row.unavailable_reason
    table = check.format_table([row], 20, 15)
    assert "not available" in table


def test_compiled_closed_form_uses_private_context():
    x = sp.Symbol("x", real=True)
    f = check.compile_expr(sp.acos(x) + sp.sqrt(2) * sp.pi, (x,))
    from numeric.input.precision import result, working
    with mpmath.workdps(15):
        with working(60) as ctx:
            v = result(f(ctx, ctx.mpf("0.5")), 60)
        assert mpmath.mp.dps == 15
    with mpmath.workdps(60):
        assert abs(v - (mpmath.pi / 3 + mpmath.sqrt(2) * mpmath.pi)) < mpmath.mpf(10) ** -58


def _without_optional_groups(monkeypatch):
    """The pattern / energy row groups have their own tests; keep this smoke test fast."""
    for _, module in bench.OPTIONAL_GROUPS:
        monkeypatch.setitem(sys.modules, module, None)  # import raises ImportError


def test_bench_quick_writes_json(tmp_path, capsys, monkeypatch):
    _without_optional_groups(monkeypatch)
    out = tmp_path / "bench.json"
    with mpmath.workdps(17):
        assert bench.main(["--quick", "--json", str(out), "--no-progress"]) == 0
        assert mpmath.mp.dps == 17
    text = capsys.readouterr().out
    assert "float64 vector" in text and "mpmath" in text and "machine:" in text
    data = json.loads(out.read_text())
    assert data["quick"] is True
    assert data["machine"]["cores"] >= 1 and data["machine"]["mpmath"] == mpmath.__version__
    rows = data["loop"]["rows"]
    modes = [(r["mode"], r["dps"]) for r in rows]
    assert ("float64 vector", None) in modes and ("float64 scalar", None) in modes
    assert ("mpmath", 50) in modes
    for r in rows:
        # digits achieved against the 3D-vector reference (not a timing)
        need = 11 if r["dps"] is None else r["dps"] - 1
        assert r["digits"] >= need, r
        assert r["seconds_per_eval"] > 0 and r["evals_per_second"] > 0
    assert data["pattern"] is None and data["energy"] is None
    assert "numeric.tools.bench_pattern not available" in text


def test_bench_includes_optional_groups(monkeypatch, tmp_path, capsys):
    _without_optional_groups(monkeypatch)
    fake = types.ModuleType("numeric.tools.bench_pattern")
    fake.rows = lambda quick: [{"case": "3x3", "quick": quick, "seconds": 0.5}]
    monkeypatch.setitem(sys.modules, "numeric.tools.bench_pattern", fake)
    monkeypatch.setattr(bench, "MP_DIGITS", (15,))
    monkeypatch.setattr(bench, "QUICK_MP_DIGITS", (15,))
    out = tmp_path / "b.json"
    assert bench.main(["--quick", "--json", str(out), "--no-progress"]) == 0
    text = capsys.readouterr().out
    assert "[pattern] numeric.tools.bench_pattern" in text and "3x3" in text
    data = json.loads(out.read_text())
    assert data["pattern"] == [{"case": "3x3", "quick": True, "seconds": 0.5}]
