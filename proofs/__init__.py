"""Runnable proof scripts: ``python -m proofs [LEMMA ...] [--json] [--no-times]``.

Every lemma of the paper is a module here (see :data:`proofs.runner.LEMMAS`); each step
prints its claim, the paper label, the method and its status (proved / checked / erratum /
failed).
"""
from proofs.core import Lemma, Outcome, StepRecord, checked, erratum, failed, proved  # noqa: F401
