"""The proof graph: which step uses which, checked before anything runs, and drawn afterwards.

Every step of every lemma declares ``cites`` (:meth:`proofs.core.Lemma.step`).  Before a run the
graph is validated: an unknown id, a step citing itself, a cycle, or a citation of a step that
runs later is refused with :class:`GraphError` (a ``ValueError``).  Steps run in the order of the
lemmas (:data:`proofs.runner.LEMMAS`, the paper's order) and, inside a lemma, in print order, so
every cited step has its status when its citer runs; that status enters the citer's
(:func:`proofs.core.combine`).

After a run, :func:`tree` prints each conclusion (a step no other step cites) with the steps it
rests on, and :func:`dot` writes the same graph in Graphviz DOT with each node coloured by status.
"""
from __future__ import annotations

__all__ = ["GraphError", "validate", "needed_lemmas", "tree", "dot", "COLOURS", "reach"]

#: node colours of the DOT graph, by status
COLOURS = {"proved": "palegreen", "erratum": "lightblue", "checked": "khaki",
           "argued": "orange", "failed": "tomato"}


class GraphError(ValueError):
    """The citations do not form a graph the runner can execute."""


def _index(lemmas):
    """``{step id: (run position, lemma name, cites)}`` over ``lemmas`` in run order."""
    out = {}
    pos = 0
    for lemma in lemmas:
        for s in lemma.steps:
            if s.id in out:
                raise GraphError(f"step id {s.id!r} is defined twice "
                                 f"(lemmas {out[s.id][1]!r} and {lemma.name!r})")
            out[s.id] = (pos, lemma.name, tuple(s.cites))
            pos += 1
    return out


def validate(lemmas):
    """Check the citations of ``lemmas`` (all of them, in run order); return the index.

    Raises :class:`GraphError` naming the offending step for an unknown id, a self-citation, a
    cycle, or a citation of a step that runs later (which would be a cycle or an ordering fault).
    """
    index = _index(lemmas)
    for sid, (pos, _lemma, cites) in index.items():
        for c in cites:
            if c == sid:
                raise GraphError(f"step {sid!r} cites itself")
            if c not in index:
                raise GraphError(f"step {sid!r} cites the unknown step {c!r}")
    # a cycle, reported as such, before the ordering rule
    state = {}

    def visit(n, path):
        state[n] = 1
        for c in index[n][2]:
            if state.get(c) == 1:
                raise GraphError("citation cycle: " + " -> ".join(path[path.index(c):] + [c]))
            if c not in state:
                visit(c, path + [c])
        state[n] = 2

    for n in index:
        if n not in state:
            visit(n, [n])
    for sid, (pos, _lemma, cites) in index.items():
        for c in cites:
            if index[c][0] > pos:
                raise GraphError(f"step {sid!r} cites {c!r}, which runs after it "
                                 f"(move {c!r} earlier or the citing step later)")
    return index


def reach(index, sid):
    """Every step ``sid`` rests on (transitively), in run order."""
    seen, stack = set(), list(index[sid][2])
    while stack:
        c = stack.pop()
        if c not in seen:
            seen.add(c)
            stack.extend(index[c][2])
    return sorted(seen, key=lambda c: index[c][0])


def needed_lemmas(index, names):
    """The lemmas that must run for ``names`` to be complete: those and every lemma holding a
    step they cite, transitively."""
    need = set(names)
    for sid, (_pos, lemma, _cites) in index.items():
        if lemma in names:
            need.update(index[c][1] for c in reach(index, sid))
    return need


def _conclusions(records):
    cited = {c for r in records for c in r.cites}
    return [r for r in records if r.id not in cited]


def tree(records):
    """A text tree: each conclusion with the steps it cites below it (a step already shown is
    marked ``(above)`` and not expanded again)."""
    by_id = {r.id: r for r in records}
    lines, shown = [], set()

    def show(rid, depth):
        r = by_id.get(rid)
        label = f"{rid} [{r.status}]" if r else f"{rid} [not run]"
        if r and r.own_status != r.status:
            label += f" (own check: {r.own_status})"
        if rid in shown and r and r.cites:
            lines.append("  " * depth + label + " (above)")
            return
        lines.append("  " * depth + label)
        shown.add(rid)
        for c in (r.cites if r else ()):
            show(c, depth + 1)

    for r in _conclusions(records):
        show(r.id, 0)
    return "\n".join(lines)


def dot(records):
    """The proof graph in Graphviz DOT: an edge from each step to every step it cites, nodes
    filled with the colour of their status (:data:`COLOURS`)."""
    out = ["digraph proofs {", "  rankdir=BT;", '  node [shape=box, style="rounded,filled", '
           'fontname="Helvetica", fontsize=10];']
    lemmas = {}
    for r in records:
        lemmas.setdefault(r.lemma, []).append(r)
    for lemma, recs in lemmas.items():
        out.append(f'  subgraph "cluster_{lemma}" {{')
        out.append(f'    label="{lemma}"; style=dashed;')
        for r in recs:
            out.append(f'    "{r.id}" [fillcolor={COLOURS.get(r.status, "white")}, '
                       f'tooltip="{r.status}"];')
        out.append("  }")
    for r in records:
        for c in r.cites:
            out.append(f'  "{r.id}" -> "{c}";')
    out.append("}")
    return "\n".join(out) + "\n"
