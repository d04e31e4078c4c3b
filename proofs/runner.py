"""Run the lemma scripts and print them as derivations (``python -m proofs`` / ``sqk prove``).

Each lemma lives in its own module of this package; :data:`LEMMAS` fixes the order in which
they are printed (the order of the paper).  A lemma's derivations are imported only when it
runs, and the symbolic layer caches them, so ``python -m proofs mobius`` does not pay for
the spherical convexity proof.
"""
from __future__ import annotations

import argparse
import importlib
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
}


def load(name):
    """Import the lemma module ``name`` and return its ``LEMMA`` object."""
    if name not in LEMMAS:
        raise SystemExit(f"unknown lemma {name!r}; choose from: {', '.join(LEMMAS)}")
    return importlib.import_module(LEMMAS[name]).LEMMA


def available():
    """Lemma names whose modules exist in this installation."""
    names = []
    for name, mod in LEMMAS.items():
        try:
            importlib.util.find_spec(mod)
        except ModuleNotFoundError:
            continue
        if importlib.util.find_spec(mod) is not None:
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
    t = f"   ({rec.seconds:.2f} s)" if times else ""
    out.write(f"  status: {rec.status.upper()}{t}\n\n")


def run(names, *, as_json=False, times=True, out=None):
    """Run the named lemmas; return the list of :class:`~proofs.core.StepRecord`."""
    out = sys.stdout if out is None else out
    records = []
    for name in names:
        lemma = load(name)
        if not as_json:
            title = f"Lemma {lemma.name}: {lemma.title}"
            out.write("=" * len(title) + f"\n{title}\n" + "=" * len(title) + "\n")
            if lemma.intro:
                out.write(textwrap.fill(lemma.intro, 96) + "\n")
            out.write("\n")
        for rec in lemma.run():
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
    counts = {s: sum(r.status == s for r in records) for s in ("proved", "checked", "erratum", "failed")}
    total = sum(r.seconds for r in records)
    out.write(", ".join(f"{n} {s}" for s, n in counts.items())
              + (f"; total {total:.1f} s" if times else "") + "\n")


def main(argv=None):
    parser = argparse.ArgumentParser(
        prog="python -m proofs",
        description="Run the SQK lemma proofs and print every derivation step with its status.")
    parser.add_argument("lemmas", nargs="*", metavar="LEMMA",
                        help=f"lemmas to run (default: all). Known: {', '.join(LEMMAS)}")
    parser.add_argument("--json", action="store_true",
                        help="print a JSON list with one object per step instead of the derivation")
    parser.add_argument("--no-times", action="store_true",
                        help="omit timings (deterministic output, used by the golden-transcript test)")
    parser.add_argument("--list", action="store_true", help="list the lemmas and exit")
    args = parser.parse_args(argv)
    if args.list:
        for name in available():
            print(f"{name:10s} {load(name).title}")
        return 0
    names = args.lemmas or available()
    records = run(names, as_json=args.json, times=not args.no_times)
    return 1 if any(r.status == "failed" for r in records) else 0
