"""Progress bars of the long pattern computations (the Newton solve of a large pattern, the
design iterations): a tqdm bar with elapsed time and ETA on stderr, or nothing.

Iterative solvers do not know their step count in advance, so progress is measured in
decades: ``towards(start, value, target)`` puts the bar at
``log(start/value) / log(start/target)`` of the way (a residual or a step length falling
from ``start`` to ``target``), which gives tqdm a rate and hence an ETA.  The bar appears
only when the computation takes longer than :data:`DELAY` seconds, so quick calls print
nothing even with ``progress=True``.
"""
from __future__ import annotations

import math
import sys

__all__ = ["DELAY", "Progress"]

#: Seconds before a bar is drawn.
DELAY = 0.5

_FORMAT = "{desc}: {percentage:3.0f}%|{bar}| {elapsed}<{remaining}{postfix}"


class Progress:
    """A tqdm bar (``enabled=True``) from 0 to 100 %, or a silent stand-in."""

    def __init__(self, enabled, desc):
        self._bar = None
        self._best = 0.0
        self.label = ""        # the caller's current stage, for its postfix texts
        if not enabled:
            return
        try:
            from tqdm import tqdm
        except ImportError:  # a declared dependency; without it the computation runs silently
            return
        self._bar = tqdm(total=100.0, desc=desc, file=sys.stderr, delay=DELAY, leave=False,
                         bar_format=_FORMAT, dynamic_ncols=True)

    @property
    def active(self):
        return self._bar is not None

    def towards(self, start, value, target):
        """Move the bar to the fraction of decades done from ``start`` down to ``target``."""
        if self._bar is None:
            return
        try:
            frac = math.log(start / value) / math.log(start / target)
        except (ValueError, ZeroDivisionError, OverflowError, TypeError):
            frac = 1.0 if value <= target else 0.0
        self.fraction(frac)

    def fraction(self, frac):
        """Move the bar to ``frac`` (0..1) of the way; it never moves back."""
        if self._bar is None:
            return
        frac = min(1.0, max(0.0, frac if math.isfinite(frac) else 0.0))
        if frac > self._best:
            self._best = frac
            self._bar.n = round(100.0 * frac, 6)     # set, not summed: never past 100 %
            self._bar.refresh()

    def postfix(self, text):
        if self._bar is not None:
            self._bar.set_postfix_str(text, refresh=True)

    def close(self):
        if self._bar is not None:
            self._bar.close()
            self._bar = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False
