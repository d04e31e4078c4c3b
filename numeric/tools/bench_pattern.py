"""Benchmark rows for ``sqk bench``: M x N pattern solve and compatible-state search.

The pattern is the n x n square of side 1.0 on K = 1 with cut ratios k^b = 0.4, k^d = 0.42
(non-parallelogram slits, SM Sec. IV); ``unknowns`` = 4 (n-1)^2 gnomonic coordinates.
``rows(quick)`` returns one dict per measurement, each timed ``repeats`` times with BLAS
pinned to one thread (:mod:`numeric.tools.bench_timing`), reported as ``median`` and
``spread = [min, max]`` in seconds (never asserted):

* ``task="pattern solve"``: :meth:`Tessellation.square` end to end (layout, boundary, the
  K = 0 start, sparse Newton with the analytic Jacobian) at n = 3, 6, 12, 25, 50, 100
  (quick: 3, 6, 12).
* ``task="sparse Newton"`` and ``task="dense baseline"`` (n <= 12; quick n <= 6): the *same*
  equations from the *same* start (the K = 0 solution) to the same residual level, solved by
  the package's sparse Newton and by ``scipy.optimize.least_squares`` with a dense 2-point
  finite-difference Jacobian; ``speedup`` = median dense / median sparse, with
  ``speedup_range`` = [min dense / max sparse, max dense / min sparse] and ``speedup_cpu``
  the ratio of the median process CPU times (less sensitive to a loaded machine).
* ``task="compatible states"``: :meth:`Tessellation.compatible_states` on a fresh pattern
  (built, untimed, before each run).
* ``task="fit"``: growth exponent ``p`` of median time ~ unknowns^p (least squares on
  log-log) over the large sizes only, 25, 50, 100 (quick: 6, 12), named in ``sizes``: at
  small sizes fixed per-call overhead flattens the curve.  ``exponent`` from the wall-clock
  medians, ``exponent_cpu`` from the process CPU medians.
"""
from __future__ import annotations

import numpy as np

from numeric.tools.bench_timing import fit_exponent, timed

__all__ = ["rows", "SIZES", "QUICK_SIZES", "FIT_SIZES", "QUICK_FIT_SIZES"]

SIZES = (3, 6, 12, 25, 50, 100)
QUICK_SIZES = (3, 6, 12)
FIT_SIZES = (25, 50, 100)
QUICK_FIT_SIZES = (6, 12)
DENSE_MAX = 12
QUICK_DENSE_MAX = 6

_SIDE, _K, _KB, _KD = 1.0, 1, 0.4, 0.42


def _square(n):
    from numeric.patterns.pattern import Tessellation

    return Tessellation.square(n, n, _SIDE, _K, kb=_KB, kd=_KD)


def _start(tess):
    """The K = 0 solution of the same pattern: the common start of both solvers."""
    from numeric.patterns.pattern import Tessellation

    flat = Tessellation(tess.M, tess.N, tess.side, 0.0, tess.kb, tess.kd,
                        *(tess.t_boundary[k] for k in "BULR"))
    G0 = tess.G.copy()
    G0[tess.layout.free] = flat.G[tess.layout.free]
    return G0


def _sparse(tess, G0):
    """The package's sparse Newton (analytic Jacobian, sparse LU) from ``G0``; its residual."""
    tess._newton(G0.copy(), maxit=60)
    return float(tess.residual)


def _dense(tess, G0):
    """Dense least_squares with a 2-point finite-difference Jacobian from ``G0``; residual."""
    from scipy.optimize import least_squares

    free = tess.layout.free

    def fun(y):
        G = G0.copy()
        G[free] = y.reshape(-1, 2)
        return tess._residual(G).reshape(-1)

    sol = least_squares(fun, G0[free].reshape(-1), jac="2-point", method="trf",
                        xtol=1e-15, ftol=1e-15, gtol=1e-15)
    return float(np.max(np.abs(sol.fun)))


def rows(quick: bool = False) -> list[dict]:
    """The pattern benchmark rows (see the module docstring)."""
    sizes = QUICK_SIZES if quick else SIZES
    fit_sizes = QUICK_FIT_SIZES if quick else FIT_SIZES
    dense_max = QUICK_DENSE_MAX if quick else DENSE_MAX
    repeats, budget = (3, 2.0) if quick else (5, 20.0)
    out = []
    medians = {"pattern solve": {}, "sparse Newton": {}, "compatible states": {}}
    cpu = {k: {} for k in medians}
    warm = _square(3)  # imports and first-call caches stay out of the first timed row
    _dense(warm, _start(warm))
    warm.compatible_states()
    for n in sizes:
        size = dict(M=n, N=n, unknowns=4 * (n - 1) ** 2)
        st, tess = timed(lambda: _square(n), repeats, budget)
        out.append(dict(task="pattern solve", **size, **st, residual=float(tess.residual)))
        medians["pattern solve"][n], cpu["pattern solve"][n] = st["median"], st["cpu_median"]

        G0 = _start(tess)
        sp_st, sp_res = timed(lambda: _sparse(tess, G0), repeats, budget)
        out.append(dict(task="sparse Newton", **size, **sp_st, residual=sp_res))
        medians["sparse Newton"][n], cpu["sparse Newton"][n] = sp_st["median"], \
            sp_st["cpu_median"]
        if n <= dense_max:
            d_st, d_res = timed(lambda: _dense(tess, G0), repeats, budget)
            out.append(dict(task="dense baseline", **size, **d_st, residual=d_res,
                            speedup=d_st["median"] / sp_st["median"],
                            speedup_cpu=d_st["cpu_median"] / sp_st["cpu_median"],
                            speedup_range=[d_st["spread"][0] / sp_st["spread"][1],
                                           d_st["spread"][1] / sp_st["spread"][0]]))

        st, found = timed(lambda fresh: fresh.compatible_states(), repeats, budget,
                          setup=lambda: _square(n))
        out.append(dict(task="compatible states", **size, **st,
                        states=[float(x) for x in found]))
        medians["compatible states"][n], cpu["compatible states"][n] = st["median"], \
            st["cpu_median"]
    for name, med in medians.items():
        sel = [n for n in fit_sizes if n in med]
        unknowns = [4 * (n - 1) ** 2 for n in sel]
        out.append(dict(task="fit", of=name,
                        exponent=fit_exponent(unknowns, [med[n] for n in sel]),
                        exponent_cpu=fit_exponent(unknowns, [cpu[name][n] for n in sel]),
                        sizes=", ".join(f"{n}x{n}" for n in sel)))
    return out


if __name__ == "__main__":  # pragma: no cover
    for r in rows(quick=True):
        print(r)
