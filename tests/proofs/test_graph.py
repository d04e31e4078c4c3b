"""The proof graph: statuses follow the citations, and bad graphs are refused."""
import pytest

from proofs.core import Lemma, combine, failed, proved, checked, argued
from proofs.graph import GraphError, dot, reach, tree, validate
from proofs.runner import LEMMAS, load

CONCLUSIONS = ("convexity.spherical", "mobius.loop", "convexity.planar", "spring.taylor")


def _lemma(name, steps):
    """A lemma of steps ``(id, outcome, cites)``."""
    lem = Lemma(name, name)
    for sid, out, cites in steps:
        lem.step(sid, equation=None, claim=sid, cites=cites)(lambda out=out: out)
    return lem


def test_combine_is_the_weakest_link():
    assert combine("proved", []) == "proved"
    assert combine("proved", ["proved", "erratum"]) == "proved"
    assert combine("erratum", ["proved"]) == "erratum"
    assert combine("proved", ["checked"]) == "checked"
    assert combine("checked", ["argued"]) == "argued"
    assert combine("proved", ["argued", "failed"]) == "failed"
    assert combine("failed", ["proved"]) == "failed"


def test_a_failed_citation_fails_its_citers():
    lem = _lemma("t", [("t.a", proved("x"), ()), ("t.b", failed("x"), ()),
                       ("t.c", proved("x"), ("t.a",)), ("t.d", proved("x"), ("t.b",)),
                       ("t.e", proved("x"), ("t.c", "t.d")), ("t.f", checked("x"), ("t.a",)),
                       ("t.g", proved("x"), ("t.f",)), ("t.h", argued("x"), ())])
    recs = {r.id: r for r in lem.run()}
    ids = ["t.a", "t.b", "t.c", "t.d", "t.e", "t.f", "t.g", "t.h"]
    assert [recs[i].status for i in ids] == \
        ["proved", "failed", "proved", "failed", "failed", "checked", "checked", "argued"]
    assert recs["t.e"].own_status == "proved" and recs["t.e"].cites == ["t.c", "t.d"]


@pytest.mark.parametrize("steps, message", [
    ([("t.a", proved("x"), ("t.zz",))], "unknown step"),
    ([("t.a", proved("x"), ("t.a",))], "cites itself"),
    ([("t.a", proved("x"), ("t.b",)), ("t.b", proved("x"), ("t.a",))], "cycle"),
    ([("t.a", proved("x"), ("t.b",)), ("t.b", proved("x"), ())], "runs after it"),
])
def test_bad_graphs_are_refused(steps, message):
    with pytest.raises(GraphError, match=message):
        validate([_lemma("t", steps)])


def test_duplicate_ids_across_lemmas_are_refused():
    with pytest.raises(GraphError, match="twice"):
        validate([_lemma("a", [("x.a", proved("x"), ())]), _lemma("b", [("x.a", proved("x"), ())])])


def test_the_package_graph_is_valid_and_reaches_the_cosine_rules():
    index = validate([load(n) for n in LEMMAS])
    for c in CONCLUSIONS:
        below = reach(index, c)
        assert "slit.cos1" in below and "slit.cos2" in below, c
    # the links the conclusions must rest on (each was once left out)
    spherical = reach(index, "convexity.spherical")
    for sid in ("slit.dbeta0", "slit.dbeta", "slit.gbar_prime", "convexity.endpoint",
                "convexity.t2", "convexity.prefactor"):
        assert sid in spherical, sid
    mob = reach(index, "mobius.loop")
    for sid in ("mobius.gei", "mobius.gei_para", "mobius.cosbeta", "mobius.compose"):
        assert sid in mob, sid
    tay = reach(index, "spring.taylor")
    assert "spring.betaL" in tay and "spring.c1hat" in tay


def test_tree_and_dot():
    lem = _lemma("t", [("t.a", proved("x"), ()), ("t.b", failed("x"), ("t.a",)),
                       ("t.c", proved("x"), ("t.a", "t.b"))])
    recs = list(lem.run())
    text = tree(recs)
    assert text.splitlines()[0] == "t.c [failed] (own check: proved)"
    assert "t.a [proved]" in text
    d = dot(recs)
    assert d.startswith("digraph") and '"t.c" -> "t.b";' in d and "tomato" in d


def _patched(lemma_name, step_id, outcome):
    """Context: the step ``step_id`` of lemma ``lemma_name`` returns ``outcome`` instead."""
    import contextlib

    @contextlib.contextmanager
    def ctx():
        lemma = load(lemma_name)
        i = next(k for k, s in enumerate(lemma.steps) if s.id == step_id)
        orig = lemma.steps[i]
        lemma.steps[i] = type(orig)(orig.id, orig.equation, orig.claim, lambda: outcome,
                                    orig.cites)
        try:
            yield
        finally:
            lemma.steps[i] = orig
    return ctx()


@pytest.mark.parametrize("lemma, failing, conclusion", [
    ("slit", "slit.dbeta", "convexity.spherical"),
    ("slit", "slit.gbar_prime", "convexity.spherical"),
    ("convexity", "convexity.endpoint", "convexity.spherical"),
])
def test_a_conclusion_fails_when_a_step_under_it_fails(lemma, failing, conclusion):
    import io

    from proofs.runner import run

    with _patched(lemma, failing, failed("forced failure of the test")):
        recs = {r.id: r for r in run(["convexity"], as_json=True, out=io.StringIO())}
    assert recs[conclusion].status == "failed"
    assert recs[conclusion].own_status == "proved"   # its own check passed: the graph failed it


def test_sign_calculus_uses_connected_hypotheses_and_fails_on_a_flipped_sign():
    # cos F > 0 needs F < L < pi/2: the range of F comes from the inequalities tied to it
    import sympy as sp

    from proofs import convexity as C
    from sqk_symbolic.signs import Hypotheses, sign

    hyp = Hypotheses(C.HYPOTHESES)
    assert hyp.range_of(C._F) == (0, sp.pi / 2)
    assert sign(sp.cos(C._F), hyp)[0] == "positive"
    ok, _ = C._denominator_sign()
    assert ok
    # negative control: with alpha allowed in (-pi, pi) (no convex void) the sign is undecided
    loose = Hypotheses(C.HYPOTHESES + [h for v in (C._A, C._B, C._C, C._D, C._GA)
                                       for h in (0 < v, v < sp.pi)] + [-sp.pi < C._AL, C._AL < sp.pi])
    assert sign(C.DENOMINATOR_FACTORED, loose)[0] is None
    assert sign(-C.DENOMINATOR_FACTORED, Hypotheses(
        C.HYPOTHESES + [h for v in (C._A, C._B, C._C, C._D, C._AL, C._GA)
                        for h in (0 < v, v < sp.pi)]))[0] == "negative"
