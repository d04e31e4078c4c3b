"""Timing for ``sqk bench``: repeated wall-clock timings reported as median and spread, BLAS
pinned to one thread, growth exponents, and the machine the numbers come from.

* :func:`timed` runs a task several times (``repeats``, fewer when a per-row time ``budget``
  is spent, never fewer than ``min_repeats``) with an untimed ``setup`` before each run, and
  returns the median, the spread ``[min, max]`` and the number of runs.  Timings are
  reported, never asserted.
* :func:`one_blas_thread` pins the BLAS/OpenMP thread pools to one thread (threadpoolctl)
  for the timed sections, so a dense solver is not timed on a different number of threads
  than a sparse one, and a loaded machine does not make two threads fight over one core.
  Without threadpoolctl the pools are left as they are and the report says so.
* :func:`fit_exponent` is the least-squares slope ``p`` of ``log t = p log n + c``.
* :func:`machine_info` records CPU, cores, load, BLAS library and threads, and versions.
"""
from __future__ import annotations

import importlib.metadata

import contextlib
import math
import os
import platform
import statistics
import time

import mpmath
import numpy as np

__all__ = ["timed", "per_unit", "one_blas_thread", "blas_pinning", "fit_exponent",
           "machine_info", "fmt_time", "fmt_timing"]


def blas_pinning():
    """How timed sections are pinned: ``"1 thread (threadpoolctl)"`` or the reason they are
    not."""
    try:
        import threadpoolctl  # noqa: F401
    except ImportError:
        return "not pinned (threadpoolctl is not installed)"
    return "1 thread (threadpoolctl)"


@contextlib.contextmanager
def one_blas_thread():
    """Context: BLAS and OpenMP pools limited to one thread (no-op without threadpoolctl)."""
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:
        yield
        return
    with threadpool_limits(limits=1):
        yield


def timed(fn, repeats=5, budget=None, min_repeats=3, setup=None):
    """Time ``fn`` (``fn()``, or ``fn(setup())`` with an untimed ``setup``) ``repeats`` times.

    Stops early once ``budget`` seconds of timed runs are spent, but after at least
    ``min(min_repeats, repeats)`` runs.  BLAS is pinned to one thread throughout.  Returns
    ``(stats, value)``: ``stats = {"median", "spread": [min, max], "repeats", "cpu_median"}``
    in seconds (wall clock; ``cpu_median``: process CPU time, which a loaded machine inflates
    less), ``value`` the last run's return value.
    """
    if isinstance(repeats, bool) or not isinstance(repeats, int) or repeats < 1:
        raise ValueError(f"repeats must be an integer >= 1, got {repeats!r}")
    if budget is not None and not (isinstance(budget, (int, float)) and budget > 0):
        raise ValueError(f"budget must be None or a positive number of seconds, got {budget!r}")
    times, cpu, value = [], [], None
    with one_blas_thread():
        while len(times) < repeats:
            arg = setup() if setup is not None else None
            c0, t0 = time.process_time(), time.perf_counter()
            value = fn(arg) if setup is not None else fn()
            times.append(time.perf_counter() - t0)
            cpu.append(time.process_time() - c0)
            if budget is not None and len(times) >= min(min_repeats, repeats) \
                    and sum(times) >= budget:
                break
    stats = {"median": statistics.median(times), "spread": [min(times), max(times)],
             "repeats": len(times), "cpu_median": statistics.median(cpu)}
    return stats, value


def per_unit(stats, n):
    """``stats`` of a run of ``n`` units divided by ``n`` (time per evaluation or step)."""
    if isinstance(n, bool) or not isinstance(n, int) or n < 1:
        raise ValueError(f"n must be an integer >= 1, got {n!r}")
    return {"median": stats["median"] / n, "spread": [t / n for t in stats["spread"]],
            "repeats": stats["repeats"], "cpu_median": stats["cpu_median"] / n}



def fit_exponent(sizes, seconds):
    """Slope ``p`` of the least-squares line ``log t = p log n + c`` (NaN with < 2 points).

    ``sizes`` and ``seconds``: sequences of the same length of positive finite numbers."""
    try:
        n, s = np.asarray(sizes, float), np.asarray(seconds, float)
    except (TypeError, ValueError):
        raise ValueError("sizes and seconds must be sequences of numbers") from None
    if n.ndim != 1 or n.shape != s.shape:
        raise ValueError(f"sizes and seconds must be 1-D of the same length, got {n.shape} "
                         f"and {s.shape}")
    if not (np.all(np.isfinite(n)) and np.all(np.isfinite(s)) and np.all(n > 0)
            and np.all(s > 0)):
        raise ValueError("sizes and seconds must be positive finite numbers")
    if len(n) < 2:
        return float("nan")
    x, y = np.log(n), np.log(s)
    return float(np.polyfit(x, y, 1)[0])


def _cpu_model():
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                if line.lower().startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def _version(module):
    try:
        return importlib.metadata.version(module)
    except importlib.metadata.PackageNotFoundError:
        return None


def _blas():
    try:
        from threadpoolctl import threadpool_info
    except ImportError:
        return []
    return [{"api": p.get("user_api"), "library": p.get("internal_api"),
             "version": p.get("version"), "threads": p.get("num_threads")}
            for p in threadpool_info()]


def machine_info():
    """CPU model, cores, load average, BLAS pools (library, default threads), the threads
    used while timing, and library versions (a JSON-able dict)."""
    try:
        load = [round(v, 2) for v in os.getloadavg()]
    except OSError:  # pragma: no cover
        load = None
    return {
        "cpu": _cpu_model(),
        "cores": os.cpu_count(),
        "load_average": load,
        "platform": platform.platform(),
        "python": platform.python_version(),
        "numpy": np.__version__,
        "scipy": _version("scipy"),
        "mpmath": mpmath.__version__,
        "mpmath_backend": mpmath.libmp.BACKEND,
        "sympy": _version("sympy"),
        "threadpoolctl": _version("threadpoolctl"),
        "blas": _blas(),
        "timed_blas_threads": blas_pinning(),
    }


def fmt_time(s):
    """Seconds as ``'12.3 ms'`` (3 significant digits)."""
    if s is None or (isinstance(s, float) and not math.isfinite(s)):
        return "-"
    for unit, scale in (("s", 1.0), ("ms", 1e-3), ("us", 1e-6), ("ns", 1e-9)):
        if s >= scale:
            return f"{s / scale:.3g} {unit}"
    return f"{s:.3g} s"


def fmt_timing(row):
    """``'median [min-max] xN'`` of a row with ``median``, ``spread``, ``repeats``."""
    lo, hi = row["spread"]
    return f"{fmt_time(row['median'])} [{fmt_time(lo)}-{fmt_time(hi)}] x{row['repeats']}"
