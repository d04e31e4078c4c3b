"""Shared pytest configuration.

Hypothesis runs derandomized (a fixed, reproducible sequence of examples) so that CI on a
clean clone sees the same corners every time; set HYPOTHESIS_PROFILE=explore for fresh
random examples locally.
"""
import os
import sys
from pathlib import Path

import mpmath
import pytest
from hypothesis import HealthCheck, settings

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

settings.register_profile(
    "ci", derandomize=True, deadline=None, print_blob=True,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
)
settings.register_profile(
    "explore", deadline=None, print_blob=True,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))


@pytest.fixture(autouse=True)
def _global_precision_unchanged():
    """Every test leaves ``mpmath.mp`` as it found it: the package never assigns the global
    precision (a leak here shows up later as a wrong digit count in an unrelated test)."""
    before = mpmath.mp.prec
    yield
    after = mpmath.mp.prec
    if after != before:
        mpmath.mp.prec = before
        pytest.fail(f"the test left mpmath.mp.prec = {after} (it was {before})")
