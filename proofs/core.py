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
``failed``
    anything else, including an exception inside the step.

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

__all__ = ["STATUSES", "Outcome", "StepRecord", "Lemma", "proved", "checked", "erratum", "failed"]

STATUSES = ("proved", "checked", "erratum", "failed")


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

    def as_json(self):
        return {"id": self.id, "equation": self.equation, "claim": self.claim,
                "method": self.method, "status": self.status,
                "seconds": round(self.seconds, 3), "lemma": self.lemma}


@dataclass
class _Step:
    id: str
    equation: str | None
    claim: str
    func: Callable[[], Outcome]


class Lemma:
    """An ordered collection of proof steps with a name and a title."""

    def __init__(self, name: str, title: str, intro: str = ""):
        self.name = name
        self.title = title
        self.intro = intro
        self.steps: list[_Step] = []

    def step(self, step_id: str, *, equation: str | None, claim: str):
        """Decorator registering a step; the step ids must be unique within the lemma."""
        if any(s.id == step_id for s in self.steps):
            raise ValueError(f"duplicate step id {step_id!r} in lemma {self.name!r}")

        def deco(func):
            self.steps.append(_Step(step_id, equation, claim, func))
            return func

        return deco

    def run(self):
        """Run every step in order, yielding a :class:`StepRecord` as each one finishes."""
        for s in self.steps:
            t0 = time.perf_counter()
            try:
                out = s.func()
                if not isinstance(out, Outcome):
                    out = failed("step returned no Outcome", repr(out))
            except Exception as exc:  # a crashing step is a failed step, reported as such
                tb = traceback.format_exc().strip().splitlines()
                out = failed(f"exception: {type(exc).__name__}: {exc}", *tb[-6:])
            yield StepRecord(s.id, s.equation, s.claim, out.method, out.status,
                             time.perf_counter() - t0, self.name, out.lines)
