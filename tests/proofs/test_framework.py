"""The proof runner: statuses, failure propagation, JSON fields, and the CLI entry points."""
import io
import json

import pytest

from proofs import core, runner


def _fake_lemma():
    lem = core.Lemma("fake", "A fake lemma")

    @lem.step("fake.ok", equation="eq:x", claim="1 + 1 = 2")
    def _ok():
        return core.proved("arithmetic", "1 + 1 - 2 = 0")

    @lem.step("fake.num", equation=None, claim="pi > 3")
    def _num():
        return core.checked("1 point at 15 digits")

    @lem.step("fake.boom", equation="eq:y", claim="crashes")
    def _boom():
        raise RuntimeError("no")

    return lem


def test_statuses_and_exceptions(monkeypatch):
    lem = _fake_lemma()
    recs = list(lem.run())
    assert [r.status for r in recs] == ["proved", "checked", "failed"]
    assert "RuntimeError" in recs[2].method


def test_json_fields(monkeypatch):
    lem = _fake_lemma()
    monkeypatch.setattr(runner, "load", lambda name: lem)
    out = io.StringIO()
    runner.run(["fake"], as_json=True, out=out)
    data = json.loads(out.getvalue())
    assert [d["id"] for d in data] == ["fake.ok", "fake.num", "fake.boom"]
    for d in data:
        assert {"id", "equation", "claim", "method", "status", "seconds"} <= set(d)
    assert data[1]["equation"] is None


def test_text_output_and_exit_code(monkeypatch, capsys):
    lem = _fake_lemma()
    monkeypatch.setattr(runner, "load", lambda name: lem)
    assert runner.main(["fake", "--no-times"]) == 1  # a failed step makes the run fail
    text = capsys.readouterr().out
    assert "[fake.ok]  (eq:x)" in text and "status: PROVED" in text
    assert "1 proved, 1 checked, 0 argued, 0 erratum, 1 failed" in text
    assert " s)" not in text  # --no-times really removes timings


def test_invalid_status_rejected():
    with pytest.raises(ValueError):
        core.Outcome("probably", "vibes")


def test_duplicate_step_ids_rejected():
    lem = core.Lemma("d", "dup")
    lem.step("d.1", equation=None, claim="x")(lambda: None)
    with pytest.raises(ValueError):
        lem.step("d.1", equation=None, claim="y")


def test_unknown_lemma():
    with pytest.raises(SystemExit):
        runner.load("nope")


def test_sqk_cli_help(capsys):
    from numeric.tools import cli
    assert cli.main(["--help"]) == 0
    assert "prove" in capsys.readouterr().out
    assert cli.main(["frobnicate"]) == 2
