"""The proof-step machinery shared by every lemma script.

A *lemma* is an ordered list of *steps*.  Each step is a function that does the mathematics
(usually by calling a cached derivation in :mod:`sqk_symbolic`) and returns an
:class:`Outcome`: its status, the method used, and the lines of the derivation to print.

Statuses (the project's honesty rule):

``proved``
    exact: SymPy reduces the difference to zero, or an exact polynomial/rational identity
    after an algebraic substitution, or an exact sign argument;
``checked``
    numeric evidence only -- the method must say how many points at what precision;
``erratum``
    the paper's printed form is wrong; the corrected form is proved (the lines show both);
``argued``
    a human argument, printed, that no machine check computes yet (not counted as proved);
``failed``
    anything else, including an exception inside the step.

A step declares the steps whose results it uses (``cites``).  Its reported ``status`` is the
weakest of its own check (``own_status``) and of the statuses of every step it cites, in the
order ``failed`` < ``argued`` < ``checked`` < ``proved``; an ``erratum`` whose corrected form
is proved counts as ``proved`` for the steps that cite it.  So a conclusion is exactly as
strong as the weakest link under it (see :mod:`proofs.graph`).

Usage in a lemma module::

    from proofs.core import Lemma, Outcome

    LEMMA = Lemma("slit", "Geometry of a single slit (SM Sec. II)")

    @LEMMA.step("slit.cos1", equation="eq:supp-sp-cos-1",
                claim="cosine rule across the diagonal X1X2")
    def _cos1():
        ...
        return Outcome("proved", "SymPy: difference simplifies to 0", ["line", ...])
"""
from __future__ import annotations

import time
import traceback
from dataclasses import dataclass, field
from typing import Callable

__all__ = ["STATUSES", "STRENGTH", "Outcome", "StepRecord", "Lemma", "proved", "checked",
           "argued", "erratum", "failed", "combine"]

STATUSES = ("proved", "checked", "argued", "erratum", "failed")

#: how much a status supports the steps that cite it (an erratum's corrected form is proved)
STRENGTH = {"failed": 0, "argued": 1, "checked": 2, "proved": 3, "erratum": 3}


def combine(own, cited):
    """The status of a step whose own check gave ``own`` and whose cited steps have the
    statuses ``cited``: the weakest of them (an erratum stays an erratum over proved citations).

    >>> combine("proved", ["proved", "erratum"]), combine("proved", ["checked", "argued"])
    ('proved', 'argued')
    >>> combine("erratum", ["proved"]), combine("checked", ["failed"])
    ('erratum', 'failed')
    """
    weakest = min((STRENGTH[c] for c in cited), default=3)
    if weakest >= STRENGTH[own]:
        return own
    return next(name for name in ("failed", "argued", "checked") if STRENGTH[name] == weakest)


@dataclass
class Outcome:
    """What a step function returns."""

    status: str
    method: str
    lines: list[str] = field(default_factory=list)

    def __post_init__(self):
        if self.status not in STATUSES:
            raise ValueError(f"status must be one of {STATUSES}, got {self.status!r}")


def proved(method, *lines):
    return Outcome("proved", method, list(lines))


def checked(method, *lines):
    return Outcome("checked", method, list(lines))


def argued(method, *lines):
    return Outcome("argued", method, list(lines))


def erratum(method, *lines):
    return Outcome("erratum", method, list(lines))


def failed(method, *lines):
    return Outcome("failed", method, list(lines))


@dataclass
class StepRecord:
    """One executed step, as printed and as exported by ``--json``."""

    id: str
    equation: str | None
    claim: str
    method: str
    status: str
    seconds: float
    lemma: str
    lines: list[str]
    cites: list[str] = field(default_factory=list)
    own_status: str | None = None

    def __post_init__(self):
        if self.own_status is None:
            self.own_status = self.status

    def as_json(self):
        return {"id": self.id, "equation": self.equation, "claim": self.claim,
                "method": self.method, "status": self.status, "own_status": self.own_status,
                "cites": list(self.cites), "seconds": round(self.seconds, 3),
                "lemma": self.lemma}

    def _repr_latex_(self):
        """Notebook/LaTeX display: ``$$ id: claim [status] $$`` with the claim's formula from
        :func:`proofs.claims.claim_latex` (its text when the step has no expression)."""
        from numeric.exports.reprs import step_latex
        from proofs.claims import claim_latex, escape_latex

        tex = claim_latex(self.id, self.claim)
        return step_latex(escape_latex(self.id), tex.latex, tex.from_sympy, self.status)

    def _repr_html_(self):
        """Notebook display: a table of id, equation, claim, status, method, time, cites."""
        from numeric.exports.reprs import step_html
        from proofs.claims import claim_latex_parts

        parts = claim_latex_parts(self.id)
        return step_html(self.id, self.equation, self.claim, self.status, self.method,
                         self.seconds, self.cites, r",\quad ".join(parts) if parts else None,
                         self.own_status)


@dataclass
class _Step:
    id: str
    equation: str | None
    claim: str
    func: Callable[[], Outcome]
    cites: tuple[str, ...] = ()


class Lemma:
    """An ordered collection of proof steps with a name and a title."""

    def __init__(self, name: str, title: str, intro: str = ""):
        self.name = name
        self.title = title
        self.intro = intro
        self.steps: list[_Step] = []

    def step(self, step_id: str, *, equation: str | None, claim: str, cites=()):
        """Decorator registering a step; the step ids must be unique within the lemma.
        ``cites``: ids of the steps (of any lemma) whose results this step uses."""
        if any(s.id == step_id for s in self.steps):
            raise ValueError(f"duplicate step id {step_id!r} in lemma {self.name!r}")
        if isinstance(cites, str):
            raise ValueError(f"cites of {step_id!r} must be a list of step ids, not a string")

        def deco(func):
            self.steps.append(_Step(step_id, equation, claim, func, tuple(cites)))
            return func

        return deco

    def cite(self, step_id: str, cites):
        """Declare (more) citations of an already registered step."""
        for i, s in enumerate(self.steps):
            if s.id == step_id:
                self.steps[i] = _Step(s.id, s.equation, s.claim, s.func,
                                      tuple(dict.fromkeys(s.cites + tuple(cites))))
                return
        raise ValueError(f"no step {step_id!r} in lemma {self.name!r}")

    def run(self, resolved=None):
        """Run every step in order, yielding a :class:`StepRecord` as each one finishes.

        ``resolved`` maps step ids to the records of steps already run (of this and other
        lemmas); each record's ``status`` combines its own check with the statuses of the steps
        it cites (:func:`combine`).  A cited step that has not run makes the step ``failed``.
        """
        resolved = {} if resolved is None else resolved
        for s in self.steps:
            t0 = time.perf_counter()
            try:
                out = s.func()
                if not isinstance(out, Outcome):
                    out = failed("step returned no Outcome", repr(out))
            except Exception as exc:  # a crashing step is a failed step, reported as such
                tb = traceback.format_exc().strip().splitlines()
                out = failed(f"exception: {type(exc).__name__}: {exc}", *tb[-6:])
            seconds = time.perf_counter() - t0
            missing = [c for c in s.cites if c not in resolved]
            cited = [resolved[c].status for c in s.cites if c in resolved]
            status = "failed" if missing else combine(out.status, cited)
            lines = list(out.lines)
            if missing:
                lines.append(f"cites steps that have not run: {', '.join(missing)}")
            rec = StepRecord(s.id, s.equation, s.claim, out.method, status, seconds, self.name,
                             lines, list(s.cites), out.status)
            resolved[s.id] = rec
            yield rec
