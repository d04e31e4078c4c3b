"""The proof run as a document to read next to the paper (``python -m proofs --format ...``).

:func:`render` turns the step records of a run (:func:`proofs.runner.run`) into Markdown or a
LaTeX article (``pdflatex`` with standard packages only): a title, what the statuses mean, one
section per lemma (title, introduction), one subsection per step (id, the paper's equation
label, the claim as text and as SymPy-printed math from :mod:`proofs.claims`, method, status
-- with the step's own check when a cited step lowered it --, links to the cited steps, the
derivation lines verbatim), and a summary table.  :func:`main` runs the lemmas and writes the
document.  Timings are left out, so the document of a run is deterministic.
"""
from __future__ import annotations

import io
import re
import sys
import textwrap
from collections.abc import Mapping

from proofs.claims import UNICODE_LATEX, claim_latex_parts, escape_latex, transliterate
from proofs.core import STATUSES

__all__ = ["FORMATS", "STATUS_MEANING", "render", "main", "anchor"]

FORMATS = ("markdown", "latex")

#: what each status means (the document's legend)
STATUS_MEANING = {
    "proved": "exact: SymPy reduces the difference to zero, an exact polynomial or rational "
              "identity holds after an algebraic substitution, or an exact sign argument applies.",
    "checked": "numeric evidence only; the method says how many points at what precision.",
    "argued": "a human argument, printed in the derivation, that no machine check computes yet "
              "(not counted as proved).",
    "erratum": "the paper's printed form is wrong; the corrected form is proved and the "
               "derivation shows both.",
    "failed": "anything else, including an exception inside the step.",
}

_TITLE = "Derivations for \u201cTheorem on the Compatibility of Spherical Kirigami Tessellations\u201d"
_SOURCE = ("X. Dang, F. Feng, H. Duan, J. Wang, arXiv:2107.13744 (Phys. Rev. Lett. 2022), main "
           "text and Supplemental Material (SM)")
_RULE = ("A step's status is the weakest of its own check and of the statuses of the steps it "
         "cites (failed < argued < checked < proved; an erratum whose corrected form is proved "
         "supports its citers as proved), so a conclusion is exactly as strong as the weakest "
         "link under it. Where a cited step lowered the status, the step's own check is shown "
         "too. Equation labels are the paper's \\label names; where a label occurs in both the "
         "main text and the SM, the SM copy is meant.")
_NOTE = ("The claim is given as text (the step's wording) and, where available, as a formula "
         "printed by SymPy from a transcription of the claim (display only; the proof is the "
         "derivation below it).")

_DASH = "\u2013"
_VERB_WIDTH = 104   # characters per verbatim line in the LaTeX document (\footnotesize, A4, 2 cm)
_MATH_WIDTH = 90    # printed characters per display row of a claim


def anchor(step_id):
    """The anchor / label name of a step: ``step-`` + the id, characters other than letters,
    digits and ``.`` written as ``-XX-`` (hex), so distinct ids give distinct anchors."""
    if not isinstance(step_id, str) or not step_id:
        raise ValueError(f"step_id must be a non-empty str, got {step_id!r}")
    return "step-" + re.sub(r"[^A-Za-z0-9.]", lambda m: f"-{ord(m.group()):x}-", step_id)


# --------------------------------------------------------------------------- inputs
def _check_records(records):
    if isinstance(records, (str, bytes)) or not hasattr(records, "__iter__"):
        raise ValueError(f"records must be a list of StepRecord, got {type(records).__name__}")
    records = list(records)
    need = ("id", "equation", "claim", "method", "status", "own_status", "cites", "lemma", "lines")
    for r in records:
        missing = [n for n in need if not hasattr(r, n)]
        if missing:
            raise ValueError(f"records must hold StepRecord objects; {r!r} lacks {', '.join(missing)}")
        if r.status not in STATUSES:
            raise ValueError(f"record {r.id!r}: status must be one of {STATUSES}, got {r.status!r}")
    return records


def _lemma_table(records, lemmas):
    """{lemma name: (title, intro)} in section order: the order of ``lemmas``, then any other
    lemma of the records (in record order)."""
    if lemmas is None:
        lemmas = []
    if isinstance(lemmas, Mapping):
        lemmas = list(lemmas.values())
    elif isinstance(lemmas, (str, bytes)) or not hasattr(lemmas, "__iter__"):
        raise ValueError(f"lemmas must be a mapping or a list of Lemma objects, got "
                         f"{type(lemmas).__name__}")
    table = {}
    for lem in lemmas:
        if not all(hasattr(lem, n) for n in ("name", "title", "intro")):
            raise ValueError(f"lemmas must hold Lemma objects (name, title, intro), got {lem!r}")
        table.setdefault(lem.name, (lem.title, lem.intro or ""))
    used = list(dict.fromkeys(r.lemma for r in records))
    order = [n for n in table if n in used] + [n for n in used if n not in table]
    return {n: table.get(n, (n, "")) for n in order}


def _own(r):
    return "" if r.own_status == r.status else r.own_status


def _counts(records):
    return ", ".join(f"{sum(r.status == s for r in records)} {s}" for s in STATUSES)


# --------------------------------------------------------------------------- markdown
_MD_SPECIAL = re.compile(r"([\\`*_\[\]<>|$#~])")


def _md(text):
    return _MD_SPECIAL.sub(r"\\\1", str(text))


def _md_code(text):
    text = str(text)
    ticks = max([len(m) for m in re.findall(r"`+", text)] + [0]) + 1
    pad = " " if text.startswith("`") or text.endswith("`") else ""
    return "`" * ticks + pad + text + pad + "`" * ticks


def _md_fence(lines):
    body = "\n".join(lines)
    n = max([len(m) for m in re.findall(r"`{3,}", body)] + [2]) + 1
    return "`" * n + "text\n" + body + "\n" + "`" * n


def _lines_of(r):
    out = []
    for line in r.lines:
        out.extend(str(line).replace("\t", "    ").splitlines() or [""])
    return out


def _md_step(r, shown):
    cites = ", ".join(f"[{_md_code(c)}](#{anchor(c)})" if c in shown else f"{_md_code(c)} (not in this document)"
                      for c in r.cites) or "none"
    status = f"**{r.status}**" + (f" (own check: {r.own_status})" if _own(r) else "")
    eq = _md_code(r.equation) if r.equation else "none"
    out = [f'<a id="{anchor(r.id)}"></a>', "", f"### {_md_code(r.id)}", "",
           f"- **Equation:** {eq}", f"- **Status:** {status}", f"- **Method:** {_md(r.method)}",
           f"- **Cites:** {cites}", "", f"**Claim.** {_md(r.claim)}", ""]
    for row in _math_rows(claim_latex_parts(r.id) or []):
        out += ["$$", row, "$$", ""]
    if r.lines:
        out += ["**Derivation.**", "", _md_fence(_lines_of(r)), ""]
    return out


def _markdown(records, table):
    shown = {r.id for r in records}
    out = [f"# {_md(_TITLE)}", "", f"Companion to {_md(_SOURCE)}: every step of the package's "
           "proof scripts, with its claim, method, status, citations and derivation.", "",
           "## Statuses", ""]
    out += [f"- **{s}** \u2014 {_md(t)}" for s, t in STATUS_MEANING.items()]
    out += ["", _md(_RULE), "", _md(_NOTE), "", "Lemmas:", ""]
    out += [f"{k}. [{_md(f'Lemma {n}: {t}')}](#lemma-{n})" for k, (n, (t, _i)) in enumerate(table.items(), 1)]
    out += ["", "Summary: [table at the end](#summary).", ""]
    for name, (title, intro) in table.items():
        out += [f'<a id="lemma-{name}"></a>', "", f"## Lemma {_md_code(name)}: {_md(title)}", ""]
        if intro:
            out += [_md(intro), ""]
        for r in records:
            if r.lemma == name:
                out += _md_step(r, shown)
    out += ['<a id="summary"></a>', "", "## Summary", "",
            "| step | lemma | equation | status | own check |", "|---|---|---|---|---|"]
    for r in records:
        eq = _md_code(r.equation) if r.equation else _DASH
        own = _own(r) or _DASH
        out.append(f"| [{_md_code(r.id)}](#{anchor(r.id)}) | {_md(r.lemma)} | {eq} | {r.status} | {own} |")
    out += ["", f"{len(records)} steps: {_counts(records)}.", ""]
    return "\n".join(out)


# --------------------------------------------------------------------------- LaTeX
def _tt(text):
    return r"\texttt{" + escape_latex(str(text)) + "}"


def _verb_line(line):
    """A derivation line for Verbatim: unknown non-ASCII characters transliterated, wrapped at
    :data:`_VERB_WIDTH` (continuations indented by four more spaces)."""
    line = transliterate(line, keep=UNICODE_LATEX).replace(r"\end{Verbatim}", r"\end {Verbatim}")
    if len(line) <= _VERB_WIDTH:
        return [line]
    indent = " " * (len(line) - len(line.lstrip()) + 4)
    return textwrap.wrap(line, _VERB_WIDTH, subsequent_indent=indent, drop_whitespace=False,
                         break_on_hyphens=False, replace_whitespace=False) or [line]


def _tex_link(c, shown):
    if c in shown:
        return rf"\hyperlink{{{anchor(c)}}}{{{_tt(c)}}}"
    return _tt(c) + " (not in this document)"


def _tex_step(r, shown):
    cites = ", ".join(_tex_link(c, shown) for c in r.cites) or "none"
    status = rf"\textbf{{{r.status}}}" + (f" (own check: {r.own_status})" if _own(r) else "")
    eq = _tt(r.equation) if r.equation else "none"
    out = [rf"\subsection{{{_tt(r.id)}}}\hypertarget{{{anchor(r.id)}}}{{}}",
           r"\begin{description}",
           rf"\item[Equation] {eq}", rf"\item[Status] {status}",
           rf"\item[Method] {escape_latex(r.method)}", rf"\item[Cites] {cites}",
           rf"\item[Claim] {escape_latex(r.claim)}", r"\end{description}"]
    parts = claim_latex_parts(r.id)
    if parts:
        out.append(r"\begin{center}")
        out.append(r"\\[3pt]".join(
            r"\resizebox{\ifdim\width>\linewidth\linewidth\else\width\fi}{!}{$\displaystyle "
            + row + "$}" for row in _math_rows(parts)))
        out.append(r"\end{center}")
    if r.lines:
        out.append(r"\begin{Verbatim}[fontsize=\footnotesize]")
        for line in _lines_of(r):
            out.extend(_verb_line(line))
        out.append(r"\end{Verbatim}")
    return out


def _visible(math):
    """Rough printed width of LaTeX math, in characters (a command counts one, braces and
    spaces none)."""
    math = re.sub(r"\\(left|right)\b", "", math)
    return len(re.sub(r"[{}\s]", "", re.sub(r"\\[A-Za-z]+", "#", math)))


def _math_rows(parts, width=_MATH_WIDTH):
    """The relations of a claim packed greedily into display rows of about ``width`` printed
    characters, joined by ``,\\quad`` (a longer relation gets a row of its own and is shrunk)."""
    rows, row, used = [], [], 0
    for p in parts:
        w = _visible(p)
        if row and used + w + 3 > width:
            rows.append(row)
            row, used = [], 0
        row.append(p)
        used += w + 3
    if row:
        rows.append(row)
    return [r",\quad ".join(row) for row in rows]


def _unicode_declarations(text):
    used = sorted({ch for ch in text if ch in UNICODE_LATEX})
    return [rf"\DeclareUnicodeCharacter{{{ord(ch):04X}}}{{{UNICODE_LATEX[ch][0]}}}" for ch in used]


def _latex(records, table):
    shown = {r.id for r in records}
    body = [r"\begin{document}", r"\maketitle", "",
            r"\noindent Companion to " + escape_latex(_SOURCE) + ": every step of the package's "
            "proof scripts, with its claim, method, status, citations and derivation.", "",
            r"\section*{Statuses}", r"\begin{description}"]
    body += [rf"\item[{s}] {escape_latex(t)}" for s, t in STATUS_MEANING.items()]
    body += [r"\end{description}", escape_latex(_RULE), "", escape_latex(_NOTE), "",
             r"\setcounter{tocdepth}{1}", r"\tableofcontents", ""]
    for name, (title, intro) in table.items():
        body += [rf"\section{{Lemma {_tt(name)}: {escape_latex(title)}}}", escape_latex(intro), ""]
        for r in records:
            if r.lemma == name:
                body += _tex_step(r, shown) + [""]
    body += [r"\section{Summary}", r"{\small", r"\begin{longtable}{@{}lllll@{}}",
             r"step & lemma & equation & status & own check\\ \hline\endhead"]
    for r in records:
        eq = _tt(r.equation) if r.equation else "--"
        body.append(rf"\hyperlink{{{anchor(r.id)}}}{{{_tt(r.id)}}} & {escape_latex(r.lemma)} & {eq} & "
                    rf"{r.status} & {_own(r) or '--'}\\")
    body += [r"\end{longtable}}", "", escape_latex(f"{len(records)} steps: {_counts(records)}."),
             r"\end{document}", ""]
    text = "\n".join(body)
    head = [r"\documentclass[10pt,a4paper]{article}", r"\usepackage[utf8]{inputenc}",
            r"\usepackage[margin=2cm]{geometry}", r"\usepackage{amsmath,amssymb}",
            r"\usepackage{graphicx}", r"\usepackage{longtable}", r"\usepackage{fancyvrb}",
            r"\usepackage[hidelinks]{hyperref}", *_unicode_declarations(text + _TITLE), r"\sloppy",
            rf"\title{{{escape_latex(_TITLE)}}}", r"\author{}", r"\date{}", ""]
    return "\n".join(head) + "\n" + text


# --------------------------------------------------------------------------- public
def render(records, lemmas, fmt):
    """The document of ``records`` (a list of :class:`~proofs.core.StepRecord`, as returned by
    :func:`proofs.runner.run`) as a string.

    ``lemmas``: the :class:`~proofs.core.Lemma` objects (a list, or a mapping name -> Lemma;
    None: titles are the lemma names) giving each section's title and introduction, in section
    order.  ``fmt``: ``"markdown"`` or ``"latex"`` (a complete ``article`` for ``pdflatex``).
    Raises ValueError for any other ``fmt`` or for records / lemmas of the wrong kind."""
    if fmt not in FORMATS:
        raise ValueError(f"fmt must be one of {FORMATS}, got {fmt!r}")
    records = _check_records(records)
    table = _lemma_table(records, lemmas)
    return _markdown(records, table) if fmt == "markdown" else _latex(records, table)
