"""Hypothesis strategies and seeded generators for the tests (they live in numeric.tools.samples,
so that the installed ``sqk check`` draws the same corner-covering samples)."""
from numeric.tools.samples import *  # noqa: F401,F403
from numeric.tools.samples import __all__  # noqa: F401
