"""Benchmark rows for ``sqk bench``: the inverse shape design (numeric.patterns.shape).

``rows(quick)``: the time of :func:`numeric.patterns.shape.design_shape` from a pattern that
is already compatible at omega* (the start design is built once, untimed), BLAS pinned to one
thread, median and spread over the repeats (:mod:`numeric.tools.bench_timing`), with the
iterations and the rim distance reached; reported, never asserted:

* ``lm``: the Levenberg-Marquardt SQP (the default), ``trust-constr``: scipy's solver, on the
  *same* start and the same number of iterations (quick: 4 x 4, 10 iterations; full: the
  Fig. S8 problem, 6 x 6, s = 0.3 pi, omega* = pi/2, x = 0.65, 40 iterations).
"""
from __future__ import annotations

import math

from numeric.tools.bench_timing import timed

__all__ = ["rows"]


def rows(quick=False):
    from numeric.patterns.pattern import Tessellation

    n, iters = (4, 10) if quick else (6, 40)
    start = Tessellation.square(n, n, 0.3 * math.pi, 1, kb=0.5).design(0.0).tess
    out = []
    for method in ("lm", "trust-constr"):
        def run(method=method):
            return start.design_shape(math.pi / 2, circle=0.65, maxiter=iters, method=method,
                                      raise_on_failure=False)

        stats, res = timed(run, repeats=3 if quick else 5, budget=20 if quick else 120)
        out.append({"task": "shape design", "method": method, "size": f"{n}x{n}",
                    "iterations": int(res.iterations), "median": stats["median"],
                    "spread": stats["spread"], "cpu_median": stats["cpu_median"],
                    "repeats": stats["repeats"],
                    "max_circle_distance": float(res.max_circle_distance),
                    "hinge_gap": float(res.hinge_gap)})
    return out
