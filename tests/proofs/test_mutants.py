"""The mutation check of the proof steps (proofs.mutants).

The full run (every registered mutant, one normal run as baseline) takes about a minute on two
cores, so it is part of the default run.  The checks: every proved/erratum step of a normal run
has a mutant or a stated reason why none can exist, every mutant is caught and turns each
conclusion above its step failed, a null patch survives and fails the run, an exception inside a
mutated step counts as failed, and the patches and caches are restored afterwards (a normal run
gives the baseline statuses again).
"""
import io
import json

import pytest

from proofs import mutants as M
from proofs.graph import reach, validate
from proofs.runner import available, load, run


LEMMAS = [load(n) for n in available()]


def _normal_run():
    return run(available(), as_json=True, times=False, out=io.StringIO())


def _summary(records):
    # the summary line of a run, counted from its records (as proofs.runner._summary does)
    return {s: sum(r.status == s for r in records) for s in ("proved", "checked", "argued",
                                                           "erratum", "failed")}


@pytest.fixture(scope="module")
def baseline():
    return _normal_run()


@pytest.fixture(scope="module")
def printed_before():
    from sqk_symbolic.void import PRINTED

    return dict(PRINTED)


@pytest.fixture(scope="module")
def full(baseline, printed_before):
    """One full mutant run: (exit status, JSON rows)."""
    out = io.StringIO()
    code = M.main(as_json=True, out=out, lemmas=LEMMAS, baseline=baseline)
    public = json.loads(out.getvalue())
    # the JSON objects: id, how many mutants, how many caught; the details as the rows
    assert all({"id", "mutants", "caught"} <= set(r) for r in public)
    assert all(r["mutants"] == len(r["details"]) and r["caught"] <= r["mutants"] for r in public)
    rows = [dict(r, mutants=r["details"], caught=r["ok"]) for r in public]
    return code, rows


def test_every_proved_step_has_a_mutant_or_a_reason(baseline):
    ids = {m.step_id for m in M.registry()}
    strong = {r.id for r in baseline if r.own_status in ("proved", "erratum")}
    assert strong, "the baseline run has proved steps"
    assert strong - ids == set(M.UNCOVERED)
    # a mutant only for steps that exist and need one; every stated reason is for such a step
    weak = {r.id for r in baseline} - strong
    assert not (ids & weak) and not (ids - strong)
    assert set(M.UNCOVERED) <= strong


def test_every_mutant_is_caught_and_fails_its_conclusions(full):
    rows = full[1]
    survivors = [(r["id"], e["description"]) for r in rows for e in r["mutants"] if not e["caught"]]
    assert survivors == []
    for r in rows:
        for e in r["mutants"]:
            assert e["own_status"] == "failed"
            assert e["conclusions_failed"] == e["conclusions"], r["id"]
    # the conclusions of the four lemmas rest on the first cosine rule (proofs.graph.reach)
    cos1 = next(r for r in rows if r["id"] == "slit.cos1")["mutants"][0]
    assert set(cos1["conclusions"]) == set(M.CONCLUSIONS)
    # steps needing no mutant, and steps that cannot have one, are reported as such
    for r in rows:
        if r["own_status"] in ("checked", "argued"):
            assert r["caught"] is None and "no mutant needed" in r["note"]
        elif r["id"] in M.UNCOVERED:
            assert r["caught"] is False and not r["mutants"]
        else:
            assert r["caught"] is True


def test_main_exit_status_and_table(full, baseline):
    code, rows = full
    uncovered = {r["id"] for r in rows if r["caught"] is False}
    assert uncovered == set(M.UNCOVERED)
    assert code == (1 if uncovered else 0)
    assert all({"id", "mutants", "caught"} <= set(r) for r in rows)
    out = io.StringIO()
    M._table(rows, out, 0.0)
    text = out.getvalue()
    n = len(M.registry())
    assert f"{n} mutants, {n} caught, 0 survived" in text
    assert "no mutant needed" in text and "spring.delta" in text and "area.dome" in text
    # one lemma without uncovered steps, baseline made by main itself: exit status 0, rows of
    # that lemma only, with the statuses of the runner's normal run
    out = io.StringIO()
    assert M.main(["area"], as_json=True, out=out, lemmas=LEMMAS) == 0
    area = json.loads(out.getvalue())
    assert all(r["caught"] == r["mutants"] for r in area)
    assert [(r["id"], r["status"]) for r in area] == \
        [(r.id, r.status) for r in baseline if r.lemma == "area"]
    with pytest.raises(ValueError, match="lemmas must be"):
        M.main(["area"], out=io.StringIO())


def test_patches_are_restored(full, baseline, printed_before):
    from sqk_symbolic.void import PRINTED

    after = _normal_run()
    assert _summary(after) == _summary(baseline)
    assert [(r.id, r.status, r.own_status) for r in after] == \
        [(r.id, r.status, r.own_status) for r in baseline]
    assert set(PRINTED) == set(printed_before)
    for key, value in printed_before.items():
        assert PRINTED[key] == value, key


def test_null_patch_survives_and_fails_the_run(baseline):
    null = M.Mutant("area.corners", "null patch (touches nothing)", M.null_patch)
    out = io.StringIO()
    assert M.main(["area"], out=out, lemmas=LEMMAS, mutants=[null], baseline=baseline) == 1
    rows, _ = M.run_mutants(LEMMAS, ["area"], mutants=[null], baseline=baseline)
    row = next(r for r in rows if r["id"] == "area.corners")
    assert row["caught"] is False and row["mutants"][0]["own_status"] == "proved"
    assert "NO (proved)" in out.getvalue()
    # an unused key added to PRINTED is also a null patch
    unused = M.Mutant("slit.kgbar", "unused PRINTED key",
                      M.set_item("sqk_symbolic.void", "PRINTED", "unused", lambda v: 0, new=True))
    rows, _ = M.run_mutants(LEMMAS, ["slit"], mutants=[unused], baseline=baseline)
    assert next(r for r in rows if r["id"] == "slit.kgbar")["caught"] is False


def test_exception_inside_the_step_counts_as_failed(baseline):
    bad = M.Mutant("slit.kgbar", "kbar_g replaced by a non-expression",
                   M.set_item("sqk_symbolic.void", "PRINTED", "eq:kgbar", lambda v: object()))
    rows, _ = M.run_mutants(LEMMAS, ["slit"], mutants=[bad], baseline=baseline)
    entry = next(r for r in rows if r["id"] == "slit.kgbar")["mutants"][0]
    assert entry["caught"] and entry["own_status"] == "failed"


def test_set_attr_replaces_reexports_and_restores():
    from sqk_symbolic import ellipse, ellipse_tf

    orig = ellipse_tf.tf_printed
    assert ellipse.tf_printed is orig
    with M.set_attr("sqk_symbolic.ellipse_tf", "tf_printed", lambda f: (lambda: "mutated"))():
        assert ellipse_tf.tf_printed() == "mutated" and ellipse.tf_printed() == "mutated"
    assert ellipse_tf.tf_printed is orig and ellipse.tf_printed is orig


def test_dependents_reverse_reach():
    index = validate(LEMMAS)
    for t in ("slit.cos1", "convexity.ddgp", "mobius.gei", "spring.es", "area.girard"):
        users = set(M.dependents(index, t))
        assert users == {s for s in index if t in reach(index, s)}


def test_bad_names():
    with pytest.raises(ValueError, match="lemma names"):
        M.run_mutants(LEMMAS, ["nonsense"], mutants=[])


def test_clear_caches_empties_derivation_caches():
    from sqk_symbolic import slit

    slit.cos1()
    assert slit.cos1.cache_info().currsize == 1
    M.clear_caches()
    assert slit.cos1.cache_info().currsize == 0
