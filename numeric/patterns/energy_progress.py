"""Progress reporting of the energy path: a tqdm bar with ETA, or the caller's callback.

``progress=True``: a tqdm bar on stderr counting the requested states (total = number of
states), advanced continuously inside a gap in proportion to the opening angle reached, with
the elapsed time and the estimated time remaining; it appears only when the path takes more
than one second.  A callable is called with ``cos(omega)`` after every continuation step.
``False`` / ``None``: nothing.
"""
from __future__ import annotations

import math
import sys

import numpy as np

__all__ = ["PathProgress", "path_progress"]

#: the bar: percentage, elapsed < remaining (the ETA), states done / total, current cos(omega)
BAR_FORMAT = "{desc}: {percentage:3.0f}%|{bar}| [{elapsed}<{remaining}{postfix}]"


class PathProgress:
    """Feeds a progress bar (anything with ``update``, ``set_postfix_str``, ``close``) with
    the states done along a path through the ascending openings ``thetas``."""

    def __init__(self, bar, thetas):
        self.bar = bar
        self.thetas = list(thetas)
        self.done = 0
        self.pos = 0.0

    def _move(self, pos, theta):
        n = len(self.thetas)
        pos = min(max(pos, self.pos), float(n))
        self.bar.set_postfix_str(f"state {self.done}/{n}, cos(omega) {-math.cos(theta):+.3f}",
                                 refresh=False)
        self.bar.update(pos - self.pos)
        self.pos = pos

    def opening(self, theta):
        """Continuation step reached opening ``theta`` (inside the gap to the next state)."""
        if self.done >= len(self.thetas):
            return
        t0 = self.thetas[self.done - 1] if self.done else 0.0
        t1 = self.thetas[self.done]
        frac = 1.0 if t1 <= t0 else min(1.0, max(0.0, (theta - t0) / (t1 - t0)))
        self._move(self.done + frac, theta)

    def state_done(self):
        """One more requested state is finished."""
        theta = self.thetas[min(self.done, len(self.thetas) - 1)]
        self.done += 1
        self._move(float(self.done), theta)

    def close(self):
        self.bar.close()


def path_progress(progress, thetas):
    """``(opening_callback(theta) or None, PathProgress or None)`` for ``progress``.

    ``progress`` must be True, False, None or a callable ``f(cos_omega)``.
    """
    if progress is None or (isinstance(progress, (bool, np.bool_)) and not progress):
        return None, None
    if isinstance(progress, (bool, np.bool_)):
        try:
            from tqdm import tqdm
        except ImportError:       # a declared dependency; without it the path runs silently
            return None, None
        bar = tqdm(total=len(thetas), delay=1.0, leave=False, file=sys.stderr,
                   desc="energy path", unit="state", bar_format=BAR_FORMAT)
        prog = PathProgress(bar, thetas)
        return prog.opening, prog
    if callable(progress):
        return (lambda th: progress(-math.cos(th))), None
    raise ValueError(f"progress must be True, False, None or a callable f(cos_omega), "
                     f"got {progress!r}")
