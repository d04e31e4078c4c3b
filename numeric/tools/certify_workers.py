"""The convexity certificate (SM Sec. III, eq:supp-sp-ddgp) on a dask.distributed cluster.

The top of the subdivision tree is grown here, breadth first, until 2^k boxes are left to
subdivide (the same bisections as the serial run, so the parts tile the domain exactly and
the certificate has the same boxes); each part is subdivided by :func:`numeric.tools.certify_boxes.subdivide` on a worker, and the
box lists are merged into one certificate, the same document as the serial
:func:`numeric.tools.certify_boxes.certify_convexity` gives (its boxes in another order).  The
cluster is a local one of ``workers`` processes (one thread each, no dashboard, on 127.0.0.1;
closed on exit and on error) or an existing scheduler (``scheduler="tcp://HOST:PORT"``).
"""
from __future__ import annotations

import math
import time

from collections import deque

from numeric.tools.certify_boxes import (BOUNDARY_TOL, DEFAULT_DOMAIN, DEFAULT_MARGIN,
                                         check_domain, check_options, step, subdivide,
                                         summarise)

__all__ = ["certify_on_cluster", "split_domain", "ClusterError", "MAX_SPLIT"]

#: at most 2^MAX_SPLIT top-level parts
MAX_SPLIT = 12


class ClusterError(RuntimeError):
    """The cluster could not finish the certificate (a part lost with its worker too many
    times, the work cancelled, or the workers cannot import the package)."""


def split_domain(dom, parts, margin, boundary_tol, max_depth, max_boxes):
    """The top of the serial subdivision of ``dom``, breadth first, until at least ``parts``
    boxes are still to subdivide: (records of the boxes decided on the way, [(box, depth)]
    to subdivide, evaluations done).  The same bisections as the serial run, so the
    certificate has the same boxes."""
    if isinstance(parts, bool) or not isinstance(parts, int) or not 1 <= parts <= 2 ** MAX_SPLIT:
        raise ValueError(f"parts must be an integer in [1, 2^{MAX_SPLIT}], got {parts!r}")
    todo, recs, evaluated = deque([(dict(dom), 0)]), [], 0
    while todo and len(todo) < parts:
        b, depth = todo.popleft()
        evaluated += 1
        rec, halves = step(b, depth, margin, boundary_tol, max_depth)
        if halves is None:
            recs.append(rec)
        elif len(recs) + len(todo) + 2 > max_boxes:
            raise ValueError(f"more than max_boxes = {max_boxes} boxes needed; "
                             "certify a smaller box or raise max_boxes")
        else:
            todo.extend((h, depth + 1) for h in halves)
    return recs, list(todo), evaluated


def _certify_part(part, depth, margin, boundary_tol, max_depth, max_boxes):
    """One top-level part on a worker: (box records, stats)."""
    return subdivide(part, margin, boundary_tol, max_depth, max_boxes, depth=depth)


def certify_on_cluster(box=None, workers=2, scheduler=None, split=None, max_depth=60,
                       progress=None, margin=DEFAULT_MARGIN, max_boxes=2_000_000,
                       boundary_tol=BOUNDARY_TOL):
    """The certificate of :func:`numeric.tools.certify_boxes.certify_convexity` computed on a
    dask cluster: ``workers`` >= 1 local worker processes, or the scheduler at ``scheduler``
    (then ``workers`` is ignored).  ``split``: 2^split top-level parts (default: at least 8
    per worker thread).  ``max_boxes`` bounds the boxes of each part.  ``progress(fraction)``
    gets the fraction of the parts done.  Raises :class:`ClusterError` when the cluster
    cannot finish."""
    from numeric.tools.sweep_cluster import _client

    margin = check_options(max_depth, max_boxes, progress, boundary_tol, margin)
    if scheduler is None and (isinstance(workers, bool) or not isinstance(workers, int)
                              or not 1 <= workers <= 1024):
        raise ValueError(f"workers must be an integer in [1, 1024], got {workers!r}")
    if scheduler is not None and not isinstance(scheduler, str):
        raise ValueError(f"scheduler must be an address such as 'tcp://127.0.0.1:8786', "
                         f"got {scheduler!r}")
    if split is not None and (isinstance(split, bool) or not isinstance(split, int)
                              or not 0 <= split <= MAX_SPLIT):
        raise ValueError(f"split must be an integer in [0, {MAX_SPLIT}], got {split!r}")
    dom = check_domain(DEFAULT_DOMAIN if box is None else box, margin)
    t0 = time.perf_counter()
    with _client(workers, scheduler) as client:
        nthreads = max(sum(client.nthreads().values()), 1)
        k = split if split is not None else min(MAX_SPLIT, math.ceil(math.log2(8 * nthreads)))
        boxes, parts, evaluated = split_domain(dom, 2 ** k, margin, boundary_tol, max_depth,
                                               max_boxes)
        results = _gather(client, parts, (margin, boundary_tol, max_depth, max_boxes), progress)
    stats = {"evaluated": evaluated, "max_depth": max((d for _, d in parts), default=0)}
    for recs, st in results:
        boxes.extend(recs)
        stats["evaluated"] += st["evaluated"]
        stats["max_depth"] = max(stats["max_depth"], st["max_depth"])
    stats.update(parts=len(parts), nthreads=nthreads)
    return summarise(dom, margin, boxes, stats, time.perf_counter() - t0)


def _gather(client, parts, opts, progress):
    """Results of :func:`_certify_part` for every part, in the parts' order."""
    from concurrent.futures import CancelledError

    from distributed import as_completed
    from distributed.scheduler import KilledWorker

    futs = {client.submit(_certify_part, p, d, *opts, pure=False): i
            for i, (p, d) in enumerate(parts)}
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
