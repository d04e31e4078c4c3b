"""``sqk sweep search``: random hyperbolic 3 x 3 tessellations and their number of states.

The references are computed another way: each state of a record is checked by deploying the
pattern and measuring every hinge gap from the deployed corners as Minkowski vectors, and the
counts by the certified states of the pattern's loop (every box excluded, no lemma)."""
from __future__ import annotations

import json
import math

import pytest

from numeric.patterns.pattern import Tessellation
from numeric.tools import sweep
from numeric.tools.sweep_search import (sample_pattern, search_point, search_states,
                                        three_state_records)

#: sample 46 of seed 0 (default ranges) has three states (found by the search itself; its
#: states are re-derived below by deployment and by certification, not copied)
HIT = (0, 46)


def _mink_gap(d):
    return math.sqrt(max(0.0, d[1] ** 2 + d[2] ** 2 - d[0] ** 2))


def test_samples_are_reproducible_and_in_range():
    a, b = sample_pattern(3, 7), sample_pattern(3, 7)
    assert a == b and a != sample_pattern(3, 8)
    assert 0.5 <= a["side"] <= 4.0
    assert all(0.15 <= k <= 0.85 for row in a["kb"] + a["kd"] for k in row)
    s = sample_pattern(1, 2, K=-4.0, sides=(1.0, 2.0))
    assert 0.5 <= s["side"] <= 1.0            # side * sqrt(-K) in [1, 2]


def test_a_three_state_record_is_confirmed_by_deployment_and_certificate():
    rec = search_point(*HIT)
    assert len(rec["states"]) == 3 and rec["audited"] is True
    tess = Tessellation.square(3, 3, rec["side"], rec["K"], kb=rec["kb"], kd=rec["kd"],
                               boundary=rec["boundary"])
    for x in rec["states"]:
        C = tess.deploy(x).corners
        gaps = [_mink_gap(C[pa, ca] - C[pb, cb]) for (pa, ca), (pb, cb) in tess.hinges()]
        assert max(gaps) < 1e-8
    between = 0.5 * (rec["states"][1] + rec["states"][2])
    assert tess.deploy(between).max_residual > 1e-9
    cert = tess.compatible_states(certify=True, digits=20)
    assert len(cert) == 3 and cert.certificate["lemma"] is None
    for ball, x in zip(cert, rec["states"]):
        assert abs(float(ball.mid()) - x) < 1e-12


def test_serial_search_streams_resumes_and_orders(tmp_path, monkeypatch):
    out = tmp_path / "s.jsonl"
    first = search_states(12, out=str(out), workers=0, progress=False)
    assert [r["sample"] for r in first] == list(range(12)) and first.computed == 12
    calls = []
    again = search_states(20, out=str(out), workers=0, progress=False,
                          on_result=calls.append)
    assert again.reused == 12 and again.computed == 8 and len(calls) == 8
    lines = [json.loads(x) for x in out.read_text().splitlines()]
    assert [r["sample"] for r in lines] == list(range(20))
    hits = three_state_records(lines)
    assert all(len(r["states"]) >= 3 for r in hits)
    assert [r["margin"] for r in hits] == sorted((r["margin"] for r in hits), reverse=True)


def test_cluster_search_matches_serial(tmp_path):
    pytest.importorskip("distributed")
    serial = search_states(16, seed=5, workers=0, progress=False)
    dist = search_states(16, seed=5, out=str(tmp_path / "d.jsonl"), workers=1,
                         progress=False)
    assert [r["states"] for r in dist] == [r["states"] for r in serial]


@pytest.mark.parametrize("kw, name", [
    (dict(n=0), "n"), (dict(n=5, seed=-1), "seed"), (dict(n=5, K=1.0), "K"),
    (dict(n=5, K="x"), "K"), (dict(n=5, sides=(2, 1)), "sides"),
    (dict(n=5, sides=(1, 5)), "sides"), (dict(n=5, ratios=(0.2,)), "ratios"),
    (dict(n=5, boundary=2), "boundary"), (dict(n=5, workers=-1), "workers"),
])
def test_bad_input_names_the_argument(kw, name):
    kw = {"workers": 0, **kw}
    with pytest.raises(ValueError, match=name):
        search_states(**kw, progress=False)


def test_cli(tmp_path, capsys):
    out = tmp_path / "c.jsonl"
    assert sweep.main(["search", "--n", "50", "--workers", "0", "--quiet",
                       "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "50 samples" in text and "3: 1" in text and "sample 46" in text
    with pytest.raises(SystemExit) as exc:
        sweep.main(["search", "--n", "5", "--K", "1", "--out", str(out)])
    assert exc.value.code == 2 and "--K" in capsys.readouterr().err


def test_push_count_keeps_three_and_reports_the_gap():
    """The optimised search from the record HIT stays at three states (what the README reports
    for the most robust starts), and rejects records that are not search records."""
    from numeric.tools.sweep_search import push_count

    n, gap, z = push_count(search_point(*HIT), maxiter=20)
    assert n == 3 and 0 <= gap < 1 and len(z) == 9
    with pytest.raises(ValueError, match="rec"):
        push_count({"seed": 0})
    with pytest.raises(ValueError, match="maxiter"):
        push_count(search_point(*HIT), maxiter=0)
