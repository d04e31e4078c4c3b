"""The convexity certificate (SM Sec. III, eq:supp-sp-ddgp) on a dask.distributed cluster.

The domain is cut into 2^k top-level sub-boxes (bisections at the rounded midpoint, each along
the coordinate widest relative to the lemma's domain, so the parts tile the domain exactly);
each part is subdivided by :func:`numeric.tools.certify_boxes.subdivide` on a worker, and the
box lists are merged into one certificate, the same document as the serial
:func:`numeric.tools.certify_boxes.certify_convexity` gives (its boxes in another order).  The
cluster is a local one of ``workers`` processes (one thread each, no dashboard, on 127.0.0.1;
closed on exit and on error) or an existing scheduler (``scheduler="tcp://HOST:PORT"``).
"""
from __future__ import annotations

import math
import time

from numeric.tools.certify_boxes import (_DOMAIN_WIDTH, BOUNDARY_TOL, DEFAULT_DOMAIN,
                                         DEFAULT_MARGIN, NAMES, _bisect, check_domain,
                                         check_options, subdivide, summarise)

__all__ = ["certify_on_cluster", "split_domain", "ClusterError", "MAX_SPLIT"]

#: at most 2^MAX_SPLIT top-level parts
MAX_SPLIT = 12


class ClusterError(RuntimeError):
    """The cluster could not finish the certificate (a part lost with its worker too many
    times, the work cancelled, or the workers cannot import the package)."""


def split_domain(dom, k):
    """2^k boxes tiling ``dom`` ({name: (lo, hi)} of floats) exactly: k rounds of bisection
    of every part, each along its coordinate widest relative to the lemma's domain (a part
    too narrow to halve is kept whole, so fewer parts may come back)."""
    if isinstance(k, bool) or not isinstance(k, int) or not 0 <= k <= MAX_SPLIT:
        raise ValueError(f"split must be an integer in [0, {MAX_SPLIT}], got {k!r}")
    parts = [dict(dom)]
    for _ in range(k):
        nxt = []
        for b in parts:
            axis = max(NAMES, key=lambda n: (b[n][1] - b[n][0]) / _DOMAIN_WIDTH[n])
            halves = _bisect(b, axis)
            nxt.extend(halves if halves is not None else [b])
        parts = nxt
    return parts


def _certify_part(part, margin, boundary_tol, max_depth, max_boxes):
    """One top-level part on a worker: (box records, stats)."""
    return subdivide(part, margin, boundary_tol, max_depth, max_boxes)


def certify_on_cluster(box=None, workers=2, scheduler=None, split=None, max_depth=60,
                       progress=None, margin=DEFAULT_MARGIN, max_boxes=2_000_000,
                       boundary_tol=BOUNDARY_TOL):
    """The certificate of :func:`numeric.tools.certify_boxes.certify_convexity` computed on a
    dask cluster: ``workers`` >= 1 local worker processes, or the scheduler at ``scheduler``
    (then ``workers`` is ignored).  ``split``: 2^split top-level parts (default: at least 8
    per worker thread).  ``max_boxes`` bounds the boxes of each part.  ``progress(fraction)``
    gets the fraction of the parts done.  Raises :class:`ClusterError` when the cluster
    cannot finish."""
    from numeric.tools.sweep import _client

    margin = check_options(max_depth, max_boxes, progress, boundary_tol, margin)
    if scheduler is None and (isinstance(workers, bool) or not isinstance(workers, int)
                              or not 1 <= workers <= 1024):
        raise ValueError(f"workers must be an integer in [1, 1024], got {workers!r}")
    if scheduler is not None and not isinstance(scheduler, str):
        raise ValueError(f"scheduler must be an address such as 'tcp://127.0.0.1:8786', "
                         f"got {scheduler!r}")
    if split is not None:
        split_domain(DEFAULT_DOMAIN, split)          # checks split
    dom = check_domain(DEFAULT_DOMAIN if box is None else box, margin)
    t0 = time.perf_counter()
    with _client(workers, scheduler) as client:
        nthreads = max(sum(client.nthreads().values()), 1)
        k = split if split is not None else min(MAX_SPLIT, math.ceil(math.log2(8 * nthreads)))
        parts = split_domain(dom, k)
        results = _gather(client, parts, (margin, boundary_tol, max_depth, max_boxes), progress)
    boxes, stats = [], {"evaluated": 0, "max_depth": 0}
    for recs, st in results:
        boxes.extend(recs)
        stats["evaluated"] += st["evaluated"]
        stats["max_depth"] = max(stats["max_depth"], st["max_depth"] + k)
    stats.update(parts=len(parts), nthreads=nthreads)
    return summarise(dom, margin, boxes, stats, time.perf_counter() - t0)


def _gather(client, parts, opts, progress):
    """Results of :func:`_certify_part` for every part, in the parts' order."""
    from concurrent.futures import CancelledError

    from distributed import as_completed
    from distributed.scheduler import KilledWorker

    futs = {client.submit(_certify_part, p, *opts, pure=False): i for i, p in enumerate(parts)}
    out = [None] * len(parts)
    done = 0
    try:
        for fut in as_completed(list(futs), loop=client.loop):
            try:
                out[futs[fut]] = fut.result()
            except KilledWorker as exc:
                raise ClusterError(f"a part of the domain was lost with its worker too many "
                                   f"times ({exc})") from None
            except CancelledError:
                raise ClusterError("the cluster cancelled the work (scheduler restarted?)"
                                   ) from None
            except ImportError as exc:
                raise ClusterError(f"the workers cannot run the certificate ({exc}); install "
                                   f"this package on every worker") from None
            done += 1
            if progress is not None:
                progress(done / len(parts))
    finally:
        for fut in futs:
            fut.cancel()
    return out
