"""The proof document (proofs.document) and the SymPy claims (proofs.claims).

Expected structure comes from the lemma objects themselves (``runner.load(name).steps``: ids,
citations, order) and from the run's records, not from the renderer; the LaTeX is checked by
compiling it with pdflatex when that is installed.
"""
import io
import re
import shutil
import subprocess

import pytest

from proofs import claims as CL
from proofs import document as DOC
from proofs import runner
from proofs.core import StepRecord

PDFLATEX = shutil.which("pdflatex")
needs_tex = pytest.mark.skipif(PDFLATEX is None, reason="pdflatex is not installed")


def _all_step_ids():
    return [s.id for name in runner.LEMMAS for s in runner.load(name).steps]


def _run(names):
    return runner.run(names, as_json=True, times=False, out=io.StringIO())


@pytest.fixture(scope="module")
def area_mobius():
    records = _run(["area", "mobius"])
    lemmas = [runner.load("mobius"), runner.load("area")]
    return records, lemmas, DOC.render(records, lemmas, "markdown")


@pytest.fixture(scope="module")
def area_records():
    return _run(["area"])


def _compile(tmp_path, tex, runs=1):
    (tmp_path / "doc.tex").write_text(tex, encoding="utf-8")
    for _ in range(runs):
        proc = subprocess.run([PDFLATEX, "-interaction=nonstopmode", "-halt-on-error", "doc.tex"],
                              cwd=tmp_path, capture_output=True, text=True, timeout=240)
        assert proc.returncode == 0, proc.stdout[-3000:]
    assert (tmp_path / "doc.pdf").stat().st_size > 0
    return (tmp_path / "doc.log").read_text(errors="replace")


def _section(md, step_id):
    """The markdown of one step: from its anchor to the next anchor."""
    start = md.index(f'<a id="{DOC.anchor(step_id)}"></a>')
    nxt = md.find("<a id=", start + 1)
    return md[start:nxt if nxt > 0 else len(md)]


# --------------------------------------------------------------------------- markdown
def test_markdown_has_one_section_per_lemma_and_step(area_mobius):
    records, _lemmas, md = area_mobius
    # the lemma modules define which steps exist, in which order
    want = [s.id for name in ("mobius", "area") for s in runner.load(name).steps]
    assert [r.id for r in records] == want
    assert re.findall(r"^## Lemma `(\w+)`", md, flags=re.M) == ["mobius", "area"]
    headings = re.findall(r"^### `([^`]+)`$", md, flags=re.M)
    assert headings == want
    assert md.index("## Lemma `mobius`") < md.index("### `mobius.symmetric`") < md.index("## Lemma `area`")
    for name in ("mobius", "area"):
        assert runner.load(name).title in md


def test_markdown_statuses_and_cites(area_mobius):
    records, _lemmas, md = area_mobius
    shown = {r.id for r in records}
    for r in records:
        sec = _section(md, r.id)
        assert f"- **Status:** **{r.status}**" in sec
        step = next(s for s in runner.load(r.lemma).steps if s.id == r.id)
        for c in step.cites:   # every declared citation is listed, linked when it is shown
            if c in shown:
                assert f"[`{c}`](#{DOC.anchor(c)})" in sec
                assert f'<a id="{DOC.anchor(c)}"></a>' in md
            else:
                assert f"`{c}` (not in this document)" in sec
        if not step.cites:
            assert "- **Cites:** none" in sec
        if r.equation:
            assert f"- **Equation:** `{r.equation}`" in sec
        for line in r.lines[:3]:
            assert str(line).splitlines()[0] in sec
    # mobius.loop cites mobius steps (linked) and mobius.symmetric cites slit steps (not shown)
    assert "[`mobius.compose`](#step-mobius.compose)" in _section(md, "mobius.loop")
    assert "`slit.cos1` (not in this document)" in _section(md, "mobius.symmetric")
    rows = re.findall(r"^\| \[`([^`]+)`\]\(#[^)]+\) \| (\w+) \| [^|]+ \| (\w+) \|", md, flags=re.M)
    assert rows == [(r.id, r.lemma, r.status) for r in records]


def test_markdown_shows_the_own_check_when_a_citation_lowers_it():
    recs = [StepRecord("demo.a", None, "a", "numeric", "checked", 0.0, "demo", ["x"], [], "checked"),
            StepRecord("demo.b", "eq:b", "b", "exact", "checked", 0.0, "demo", ["y"], ["demo.a"],
                       "proved")]
    md = DOC.render(recs, None, "markdown")
    assert "**checked** (own check: proved)" in _section(md, "demo.b")
    assert "own check" not in _section(md, "demo.a")
    assert "| [`demo.b`](#step-demo.b) | demo | `eq:b` | checked | proved |" in md


# --------------------------------------------------------------------------- LaTeX
def test_latex_structure_of_area(area_records):
    tex = DOC.render(area_records, [runner.load("area")], "latex")
    ids = [s.id for s in runner.load("area").steps]
    assert re.findall(r"\\subsection\{\\texttt\{([^}]*)\}\}", tex) == [i.replace("_", r"\_") for i in ids]
    assert tex.count(r"\section{Lemma") == 1
    for r in area_records:
        assert rf"\hypertarget{{{DOC.anchor(r.id)}}}" in tex
        for c in r.cites:
            assert rf"\hyperlink{{{DOC.anchor(c)}}}" in tex
    verb = re.findall(r"\\begin\{Verbatim\}\[[^]]*\]\n(.*?)\n\\end\{Verbatim\}", tex, flags=re.S)
    assert len(verb) == len(area_records)
    for block, r in zip(verb, area_records):
        assert max(len(v) for v in block.splitlines()) <= DOC._VERB_WIDTH
        # wrapping keeps every word of the derivation
        assert "".join(block.split()) == "".join("".join(str(x) for x in r.lines).split())


@needs_tex
def test_latex_of_area_compiles(tmp_path, area_records):
    log = _compile(tmp_path, DOC.render(area_records, [runner.load("area")], "latex"))
    assert "Output written on doc.pdf" in log


@needs_tex
def test_latex_escapes_text_and_unicode_compiles(tmp_path):
    nasty = r"50% of a_b & {x} ~ $y$ #1 ^ \ <|>"
    lines = ["\u1e21\u2033(x) \u2265 0 for 0 < x < \u03c0, \u0394 = |a - b|",
             "g\u0304 (combining macron), \u2200 and \U0001d538 (not declared)",
             "a " * 80 + "long line", "\\end{Verbatim} inside a line"]
    recs = [StepRecord("demo.x_y", "eq:a_b", nasty, nasty, "erratum", 0.0, "demo", lines, [],
                       "erratum")]
    tex = DOC.render(recs, None, "latex")
    assert r"50\% of a\_b \& \{x\} \textasciitilde{} \$y\$ \#1 \^{} \textbackslash{} " \
           r"\textless{}\textbar{}\textgreater{}" in tex
    assert r"\DeclareUnicodeCharacter{1E21}" in tex and r"\DeclareUnicodeCharacter{2033}" in tex
    # U+2200 has no ASCII decomposition; U+1D538 (double-struck A) decomposes to A
    assert "[U+2200]" in tex and "\u2200" not in tex
    assert "A (not declared)" in tex and "\U0001d538" not in tex
    _compile(tmp_path, tex)


@needs_tex
def test_every_declared_character_compiles_in_text_and_verbatim(tmp_path):
    every = "".join(CL.UNICODE_LATEX)
    lemma = type("L", (), {"name": "demo", "title": "Title " + every, "intro": every})()
    recs = [StepRecord("demo.all", None, every, every, "proved", 0.0, "demo",
                       [every, "x " + every + " y"], [], "proved")]
    tex = DOC.render(recs, [lemma], "latex")
    assert tex.count(r"\DeclareUnicodeCharacter") == len(CL.UNICODE_LATEX)
    _compile(tmp_path, tex)


@pytest.mark.slow
@needs_tex
def test_full_document_compiles(tmp_path):
    records = _run(list(runner.LEMMAS))
    lemmas = [runner.load(n) for n in runner.LEMMAS]
    tex = DOC.render(records, lemmas, "latex")
    assert len(re.findall(r"\\subsection\{", tex)) == len(_all_step_ids())
    log = _compile(tmp_path, tex, runs=2)
    assert "undefined" not in log.lower()


# --------------------------------------------------------------------------- inputs / main
def test_render_and_main_refuse_bad_input(area_records):
    for bad in ("html", "", None, "LaTeX"):
        with pytest.raises(ValueError, match="fmt"):
            DOC.render(area_records, None, bad)
    with pytest.raises(ValueError, match="records"):
        DOC.render("area", None, "markdown")
    with pytest.raises(ValueError, match="records"):
        DOC.render([{"id": "x"}], None, "markdown")
    with pytest.raises(ValueError, match="lemmas"):
        DOC.render(area_records, 3, "markdown")
    with pytest.raises(ValueError, match="names"):
        runner.write_document(["nope"], "markdown", out=io.StringIO())
    with pytest.raises(ValueError, match="names"):
        runner.write_document("area", "markdown", out=io.StringIO())
    with pytest.raises(ValueError, match="fmt"):
        runner.write_document(["area"], "pdf", out=io.StringIO())
    with pytest.raises(ValueError, match="out"):
        runner.write_document(["area"], "markdown", out="file.md")


def test_main_writes_the_document(area_records):
    out = io.StringIO()
    records = runner.write_document(["area"], "markdown", out=out)
    assert [r.id for r in records] == [r.id for r in area_records]
    assert out.getvalue() == DOC.render(area_records, [runner.load("area")], "markdown")


def test_anchors_are_distinct():
    ids = _all_step_ids() + ["a_b", "a-b", "a.b", "a b"]
    assert len({DOC.anchor(i) for i in ids}) == len(ids)
    with pytest.raises(ValueError, match="step_id"):
        DOC.anchor("")


# --------------------------------------------------------------------------- claims
def _balanced(s):
    s = s.replace(r"\{", "").replace(r"\}", "")
    depth = 0
    for ch in s:
        depth += {"{": 1, "}": -1}.get(ch, 0)
        if depth < 0:
            return False
    return depth == 0


def test_claims_cover_real_steps():
    ids = _all_step_ids()
    assert CL.claim_errors() == {}
    assert set(CL.CLAIMS) <= set(ids)
    # every step but the numeric order-of-remainder check has a formula
    assert set(ids) - set(CL.CLAIMS) == {"spring.slopes"}


def test_claim_latex_parses_for_every_step():
    import sympy as sp

    for sid in CL.CLAIMS:
        got = CL.claim_latex(sid, "unused")
        assert got.from_sympy and got.latex.strip(), sid
        assert _balanced(got.latex), sid
        parts = CL.CLAIMS[sid] if isinstance(CL.CLAIMS[sid], tuple) else (CL.CLAIMS[sid],)
        for p in parts:
            # a relation or a logical statement, never a bare boolean that evaluated away
            assert isinstance(p, (sp.core.relational.Relational, sp.logic.boolalg.Boolean)), sid
            assert p not in (sp.true, sp.false), sid
            assert sp.latex(p) in got.latex


def test_claim_latex_transcribes_the_printed_formulas():
    # eq:supp-sp-dBeta-dAlpha as printed in the SM: d beta/d alpha = -sin(d sqrt K) sin(delta)
    # / (sin(b sqrt K) sin(gamma)); rebuilt here from the paper, not from sqk_symbolic.void
    import sympy as sp

    B, D = sp.symbols("B D", positive=True)
    beta, gamma, delta = sp.symbols("beta gamma delta", positive=True)
    alpha = sp.Symbol("alpha", positive=True)
    rel = CL.CLAIMS["slit.dbeta"]
    assert sp.simplify(rel.rhs - (-sp.sin(D) * sp.sin(delta) / (sp.sin(B) * sp.sin(gamma)))) == 0
    assert rel.lhs == sp.Derivative(sp.Function("beta")(alpha), alpha)
    # main text, shape morphing: tan(S_squa/4) = sin^2(s/2) sqrt(sec s)
    s = sp.Symbol("s", positive=True)
    g = CL.CLAIMS["area.girard"]
    assert sp.simplify(g.rhs - sp.sin(s / 2)**2 * sp.sqrt(1 / sp.cos(s))) == 0


def test_claim_latex_fallback_and_errors():
    got = CL.claim_latex("no.such.step", "50% of a_b & {x} ~ $y$ #1 ^ \\")
    assert got == (r"50\% of a\_b \& \{x\} \textasciitilde{} \$y\$ \#1 \^{} \textbackslash{}", False)
    assert CL.claim_latex("spring.slopes", "O(L^4 K^2)").from_sympy is False
    for bad in (None, 3, b"x"):
        with pytest.raises(ValueError, match="step_id"):
            CL.claim_latex(bad, "x")
        with pytest.raises(ValueError, match="fallback_text"):
            CL.claim_latex("slit.cos1", bad)


def test_transliterate():
    # NFC composes g + U+0304 into U+1E21 (gbar); unknown symbols get their code point
    assert CL.transliterate("g\u0304\u2033 \u2265 \u03c0 \u00e9 \u2200") == "gbar'' >= pi e [U+2200]"
    assert CL.transliterate("\u03c0", keep={"\u03c0"}) == "\u03c0"
