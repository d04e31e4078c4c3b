"""Benchmark rows for ``sqk bench``: M x N pattern solve and compatible-state search.

``rows(quick)`` returns one dict per measurement:

* ``task="pattern solve"``: :meth:`Tessellation.square` (sparse Newton with the analytic
  Jacobian) at n x n = 3, 6, 12, 25, 50 (quick: 3, 6, 12), side 1.0, K = 1, cut ratios
  0.4 / 0.42 (non-parallelogram slits); ``unknowns`` = 4 (n-1)^2 coordinates.
* ``task="dense baseline"`` (n <= 12; quick: n <= 6): the same equations from the same start (the K = 0
  solution) solved by ``scipy.optimize.least_squares`` with a dense 2-point finite-difference
  Jacobian; ``speedup`` = baseline time / sparse time.
* ``task="compatible states"``: :meth:`Tessellation.compatible_states` on the pattern (it
  builds the slits, brackets the 3 x 3 loop root and deploys the whole relaxed tessellation
  at each candidate).
* ``task="fit"``: growth exponent ``p`` of time ~ unknowns^p (least squares on log-log, sizes
  >= 6) for each task.

Times are wall-clock seconds, best of ``repeat`` runs; they are reported, never asserted.
"""
from __future__ import annotations

import math
import time

import numpy as np

__all__ = ["rows"]

SIZES = (3, 6, 12, 25, 50)
QUICK_SIZES = (3, 6, 12)


def _best(fn, repeat):
    best, out = math.inf, None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def _dense_baseline(tess):
    """Solve the pattern equations with dense least_squares + FD Jacobian; (time, residual)."""
    from scipy.optimize import least_squares

    from numeric.patterns.pattern import Tessellation

    L = tess.layout
    free = L.free
    # the same start as the sparse solver: the K = 0 solution
    start = Tessellation(tess.M, tess.N, tess.side, 0.0, tess.kb, tess.kd,
                         *(tess.t_boundary[k] for k in "BULR"))
    G0 = tess.G.copy()
    G0[free] = start.G[free]

    def fun(y):
        G = G0.copy()
        G[free] = y.reshape(-1, 2)
        return tess._residual(G).reshape(-1)

    t0 = time.perf_counter()
    sol = least_squares(fun, G0[free].reshape(-1), jac="2-point", method="trf",
                        xtol=1e-15, ftol=1e-15, gtol=1e-15)
    return time.perf_counter() - t0, float(np.max(np.abs(sol.fun)))


def _fit(xs, ts):
    xs, ts = np.log(np.asarray(xs, float)), np.log(np.asarray(ts, float))
    if len(xs) < 2:
        return float("nan")
    return float(np.polyfit(xs, ts, 1)[0])


def rows(quick: bool = False) -> list[dict]:
    from numeric.patterns.pattern import Tessellation

    sizes = QUICK_SIZES if quick else SIZES
    repeat = 1 if quick else 3
    out = []
    solve, states = [], []
    for n in sizes:
        unknowns = 4 * (n - 1) ** 2
        t_solve, tess = _best(lambda: Tessellation.square(n, n, 1.0, 1, kb=0.4, kd=0.42),
                              repeat)
        out.append(dict(task="pattern solve", M=n, N=n, unknowns=unknowns, seconds=t_solve,
                        residual=float(tess.residual)))
        solve.append((unknowns, t_solve))
        if n <= (6 if quick else 12):
            t_dense, r_dense = _dense_baseline(tess)
            out.append(dict(task="dense baseline", M=n, N=n, unknowns=unknowns,
                            seconds=t_dense, residual=r_dense, speedup=t_dense / t_solve))
        # compatible states on a fresh pattern (slit construction included)
        fresh = Tessellation.square(n, n, 1.0, 1, kb=0.4, kd=0.42)
        t0 = time.perf_counter()
        found = fresh.compatible_states()
        t_states = time.perf_counter() - t0
        out.append(dict(task="compatible states", M=n, N=n, unknowns=unknowns,
                        seconds=t_states, states=[float(x) for x in found]))
        states.append((unknowns, t_states))
    for name, data in (("pattern solve", solve), ("compatible states", states)):
        sel = [(u, t) for u, t in data if u >= 4 * 25]
        out.append(dict(task="fit", of=name, exponent=_fit(*zip(*sel)) if len(sel) >= 2
                        else float("nan"), sizes=[int(math.isqrt(u // 4)) + 1 for u, _ in sel]))
    return out


if __name__ == "__main__":  # pragma: no cover
    for r in rows(quick=False):
        print(r)
