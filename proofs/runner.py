"""Run the lemma scripts and print them as derivations (``python -m proofs`` / ``sqk prove``).

Each lemma lives in its own module of this package; :data:`LEMMAS` fixes the order in which
they are printed (the order of the paper).  A lemma's derivations are imported only when it
runs, and the symbolic layer caches them, so ``python -m proofs mobius`` does not pay for
the spherical convexity proof.
"""
from __future__ import annotations

import argparse
import importlib
import importlib.util
import io
import json
import sys
import textwrap

#: lemma name -> module (in paper order)
LEMMAS = {
    "slit": "proofs.slit",            # SM Sec. II: cosine rules, areas, g, g'
    "convexity": "proofs.convexity",  # SM Sec. III: ellipse, t^f form, sign steps -> convexity.spherical
    "mobius": "proofs.mobius",        # SM Sec. III end, main Cor. 1 -> mobius.loop
    "planar": "proofs.planar",        # SM Sec. V, Cor. 2 -> convexity.planar
    "spring": "proofs.spring",        # SM Sec. VI.A -> spring.taylor
    "area": "proofs.area",            # main text, shape morphing: covering area, dome ratio
    "hyperbolic": "proofs.hyperbolic",  # beyond the paper: K < 0, the convexity lemma fails
}


def load(name):
    """Import the lemma module ``name`` and return its ``LEMMA`` object."""
    if name not in LEMMAS:
        raise SystemExit(f"unknown lemma {name!r}; choose from: {', '.join(LEMMAS)}")
    return importlib.import_module(LEMMAS[name]).LEMMA


def available():
    """Lemma names whose modules exist in this installation (in paper order)."""
    names = []
    for name, mod in LEMMAS.items():
        try:
            found = importlib.util.find_spec(mod) is not None
        except (ImportError, ValueError):
            found = False
        if found:
            names.append(name)
    return names


def _print_step(rec, times, out):
    eq = f"  ({rec.equation})" if rec.equation else ""
    out.write(f"[{rec.id}]{eq}\n")
    out.write(textwrap.fill(rec.claim, 96, initial_indent="  claim : ",
                            subsequent_indent="          ") + "\n")
    out.write(textwrap.fill(rec.method, 96, initial_indent="  method: ",
                            subsequent_indent="          ") + "\n")
    for line in rec.lines:
        for piece in str(line).splitlines() or [""]:
            out.write(f"      {piece}\n")
    if rec.cites:
        out.write(textwrap.fill(", ".join(rec.cites), 96, initial_indent="  cites : ",
                                subsequent_indent="          ") + "\n")
    t = f"   ({rec.seconds:.2f} s)" if times else ""
    own = "" if rec.own_status == rec.status else f"  (own check: {rec.own_status})"
    out.write(f"  status: {rec.status.upper()}{own}{t}\n\n")


def run(names, *, as_json=False, times=True, out=None):
    """Run the named lemmas; return the list of :class:`~proofs.core.StepRecord`.

    The proof graph is validated first (:func:`proofs.graph.validate`); lemmas that hold steps
    the named ones cite are run too, silently, so every status follows from its citations."""
    from proofs.graph import needed_lemmas, validate

    out = sys.stdout if out is None else out
    lemmas = {}
    for name in list(names) + [n for n in available() if n not in names]:
        lemma = load(name)
        lemmas.setdefault(lemma.name, lemma)
    order = [n for n in LEMMAS if n in lemmas] + [n for n in lemmas if n not in LEMMAS]
    lemmas = {n: lemmas[n] for n in order}
    index = validate(list(lemmas.values()))
    need = needed_lemmas(index, set(names))
    records, resolved = [], {}
    for name in lemmas:
        if name not in need:
            continue
        lemma = lemmas[name]
        shown = name in names
        if shown and not as_json:
            title = f"Lemma {lemma.name}: {lemma.title}"
            out.write("=" * len(title) + f"\n{title}\n" + "=" * len(title) + "\n")
            if lemma.intro:
                out.write(textwrap.fill(lemma.intro, 96) + "\n")
            out.write("\n")
        for rec in lemma.run(resolved):
            if not shown:
                continue
            records.append(rec)
            if not as_json:
                _print_step(rec, times, out)
                out.flush()
    if as_json:
        json.dump([r.as_json() for r in records], out, indent=1)
        out.write("\n")
    else:
        _summary(records, times, out)
    return records


def _summary(records, times, out):
    out.write("Summary\n-------\n")
    w = max([len(r.id) for r in records] + [4])
    we = max([len(r.equation or "-") for r in records] + [8])
    head = f"{'step':<{w}}  {'equation':<{we}}  {'status':<8}"
    out.write(head + ("  seconds" if times else "") + "\n")
    for r in records:
        line = f"{r.id:<{w}}  {(r.equation or '-'):<{we}}  {r.status:<8}"
        out.write(line + (f"  {r.seconds:7.2f}" if times else "") + "\n")
    counts = {s: sum(r.status == s for r in records)
              for s in ("proved", "checked", "argued", "erratum", "failed")}
    total = sum(r.seconds for r in records)
    out.write(", ".join(f"{n} {s}" for s, n in counts.items())
              + (f"; total {total:.1f} s" if times else "") + "\n")


def write_document(names, fmt, out=None):
    """Run the lemmas ``names`` (a list of lemma names; empty or None: every available lemma)
    through :func:`run` and write the document in format ``fmt`` to ``out`` (a
    text stream; default ``sys.stdout``).  Returns the list of step records (a caller exits
    with status 1 if one of them failed).  Raises ValueError for an unknown lemma or format."""
    from proofs.document import FORMATS, render

    if fmt not in FORMATS:
        raise ValueError(f"fmt must be one of {FORMATS}, got {fmt!r}")
    if names is None:
        names = []
    if isinstance(names, str) or not hasattr(names, "__iter__"):
        raise ValueError(f"names must be a list of lemma names, got {names!r}")
    names = list(names) or available()
    unknown = [n for n in names if n not in LEMMAS]
    if unknown:
        raise ValueError(f"names: unknown lemma(s) {', '.join(map(repr, unknown))}; choose from "
                         f"{', '.join(LEMMAS)}")
    if out is not None and not hasattr(out, "write"):
        raise ValueError(f"out must be a writable text stream or None, got {type(out).__name__}")
    records = run(names, as_json=True, times=False, out=io.StringIO())
    lemmas = [load(n) for n in LEMMAS if n in {r.lemma for r in records}]
    stream = sys.stdout if out is None else out
    stream.write(render(records, lemmas, fmt))
    stream.flush()
    return records


class _Formatter(argparse.HelpFormatter):
    """The description wrapped, the example lines of the epilog kept as written."""

    def _fill_text(self, text, width, indent):
        if text.startswith("examples:"):
            return "\n".join(indent + line for line in text.splitlines())
        return super()._fill_text(text, width, indent)


class _Parser(argparse.ArgumentParser):
    """No abbreviated options; a usage error is one line on stderr (exit status 2)."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {' '.join(message.split())}\n")


def build_parser(prog="python -m proofs"):
    """The argument parser of ``python -m proofs`` (``sqk prove``: ``prog="sqk prove"``)."""
    parser = _Parser(
        prog=prog, allow_abbrev=False, formatter_class=_Formatter,
        description="Run the SQK lemma proofs and print every derivation step (claim, method, "
                    "the lines of the derivation) with its status, then a summary table. "
                    "Exit status 1 if a step failed.",
        epilog=f"examples:\n  {prog} --list\n  {prog} area mobius --no-times\n"
               f"  {prog} --json slit\n  {prog} --graph\n  {prog} convexity --graph dot > g.dot\n"
               f"  {prog} --facts\n  {prog} --format latex --out proofs.tex\n  {prog} --mutants")
    parser.add_argument("lemmas", nargs="*", metavar="LEMMA",
                        help=f"lemmas to run (default: all). Known: {', '.join(LEMMAS)}")
    parser.add_argument("--json", action="store_true",
                        help="print a JSON list with one object per step instead of the "
                             "derivation")
    parser.add_argument("--no-times", action="store_true",
                        help="omit timings (deterministic output, used by the "
                             "golden-transcript test)")
    parser.add_argument("--list", action="store_true", help="list the lemmas and exit")
    parser.add_argument("--graph", nargs="?", const="text", choices=("text", "dot"),
                        default=None,
                        help="after the run, print the proof graph instead of the derivation: "
                             "a text tree of each conclusion and the steps it cites, or "
                             "Graphviz DOT with each node coloured by status (--graph dot)")
    parser.add_argument("--format", choices=("markdown", "latex"), default=None,
                        help="write the derivation as a document (one section per lemma, each "
                             "step with its label, claim as mathematics, method, status and "
                             "citations); the LaTeX compiles with pdflatex")
    parser.add_argument("--out", default=None, metavar="FILE",
                        help="with --format: write the document to FILE instead of stdout")
    parser.add_argument("--mutants", action="store_true",
                        help="run the registered mutant of every proved/erratum step "
                             "(proofs.mutants) and print a table (JSON with --json); exit status "
                             "1 if a mutant survives or a proved step has none")
    parser.add_argument("--facts", action="store_true",
                        help="print the table of elementary facts the sign calculus may use "
                             "and exit")
    return parser


def main(argv=None, prog="python -m proofs"):
    """``python -m proofs [LEMMA ...] [--json] [--no-times] [--list] [--graph [dot]] [--facts]``;
    returns the exit status."""
    parser = build_parser(prog)
    args = parser.parse_args(argv)
    for name in args.lemmas:  # every named lemma exists, before any of them runs
        try:
            load(name)
        except SystemExit as exc:
            parser.error(str(exc))
        except ImportError as exc:
            parser.error(f"lemma {name!r} cannot be imported: {exc}")
    if args.list:
        for name in available():
            print(f"{name:10s} {load(name).title}")
        return 0
    if args.facts:
        from sqk_symbolic.signs import facts_table

        print("Elementary facts of the sign calculus (sqk_symbolic.signs):")
        print("\n".join("  " + line for line in facts_table()))
        return 0
    if args.mutants:
        from proofs import mutants

        return mutants.main(args.lemmas or None, as_json=args.json,
                            lemmas=[load(n) for n in available()])
    names = args.lemmas or available()
    if args.out is not None and args.format is None:
        parser.error("--out goes with --format")
    if args.format:
        out = sys.stdout
        if args.out is not None:
            try:
                out = open(args.out, "w")   # checked before the lemmas run
            except OSError as exc:
                parser.error(f"argument --out: cannot write {args.out!r}: {exc.strerror}")
        try:
            records = write_document(names, args.format, out=out)
        finally:
            if out is not sys.stdout:
                out.close()
    elif args.graph:
        import io

        from proofs.graph import dot, tree

        records = run(names, as_json=True, times=False, out=io.StringIO())
        print(dot(records) if args.graph == "dot" else tree(records))
    else:
        records = run(names, as_json=args.json, times=not args.no_times)
    return 1 if any(r.status == "failed" for r in records) else 0
