"""The dask machinery of the sweeps (``sqk sweep states``, ``sqk sweep search``): a local
cluster of single-threaded worker processes or a running scheduler, chunked submission with a
window of tasks in flight, records stored as they complete, and the errors a lost cluster
gives.  Nothing here knows what a grid point computes.
"""
from __future__ import annotations

import os
import sys
from contextlib import contextmanager

from numeric.tools.args import output_path

__all__ = ["SweepError", "CONNECT_TIMEOUT", "MAX_CHUNK", "_client", "_run_on", "_pin_blas",
           "_out_arg", "_tick", "_host_port", "_probe"]

#: seconds to wait for the scheduler of ``--scheduler``
CONNECT_TIMEOUT = 20
#: the most grid points of one cluster task (a task costs milliseconds of scheduling)
MAX_CHUNK = 16


class SweepError(RuntimeError):
    """The cluster could not finish the sweep (workers lost again and again, the package
    missing on the workers); the records computed so far are in the output file."""


_PINNED = []


def _pin_blas():
    """Single-threaded BLAS in this (worker) process, once."""
    if not _PINNED:
        from threadpoolctl import threadpool_limits

        threadpool_limits(1)
        _PINNED.append(True)


def _out_arg(out):
    if out is None:
        return None
    if not isinstance(out, (str, os.PathLike)):
        raise ValueError(f"out must be a file path or None, got {out!r}")
    return output_path(os.fspath(out))


def _tick(bar, rec, on_result):
    if bar is not None:
        bar.update(1)
    if on_result is not None:
        on_result(rec)


def _ignore_interrupt():
    """A worker plugin: the worker process ignores SIGINT (set in its main thread).  The
    class is made here, so that importing this module does not import dask; dask sends it
    to the workers by value."""
    from distributed.diagnostics.plugin import WorkerPlugin

    class IgnoreInterrupt(WorkerPlugin):
        def setup(self, worker):
            import signal
            import threading

            if threading.current_thread() is threading.main_thread():
                signal.signal(signal.SIGINT, signal.SIG_IGN)

    return IgnoreInterrupt()


def _host_port(address):
    """``(host, port)`` of a TCP scheduler address (``None`` for other protocols), or
    ValueError naming ``scheduler``."""
    from distributed.comm import parse_address
    from distributed.comm.addressing import parse_host_port

    try:
        protocol, loc = parse_address(address)
        if protocol != "tcp":
            return None
        host, port = parse_host_port(loc)
    except ValueError as exc:
        raise ValueError(f"scheduler must be a scheduler address such as "
                         f"'tcp://127.0.0.1:8786', got {address!r} ({exc})") from None
    return host, port


def _probe(address):
    """A TCP scheduler address must accept a connection within :data:`CONNECT_TIMEOUT`
    (else ``SweepError``), before a client is built on it (a client whose connection failed
    blocks the interpreter again when it is collected)."""
    import socket

    hp = _host_port(address)
    if hp is None:
        return
    try:
        socket.create_connection(hp, timeout=CONNECT_TIMEOUT).close()
    except OSError as exc:
        raise SweepError(f"cannot reach the scheduler at {address}: "
                         f"{exc.strerror or exc}") from None


@contextmanager
def _client(workers, scheduler):
    """A dask client on the given scheduler, or on a local cluster started (and always
    stopped) here."""
    import logging
    import warnings

    from distributed import Client, LocalCluster

    if scheduler is not None:
        _probe(scheduler)
        client = Client(scheduler, timeout=CONNECT_TIMEOUT, set_as_default=False)
        try:
            yield client
        finally:
            client.close()
        return
    with warnings.catch_warnings():
        # the scheduler's HTTP routes (health, metrics; no dashboard) move off a busy port
        warnings.filterwarnings("ignore", message="Port .* is already in use")
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                               dashboard_address=None, host="127.0.0.1",
                               silence_logs=logging.ERROR)
    try:
        client = Client(cluster, set_as_default=False)
        try:
            # Ctrl-C reaches every process of the terminal: the workers leave it to this
            # process, which stops the cluster in order (also workers restarted later)
            client.register_plugin(_ignore_interrupt(), name="sqk-ignore-sigint")
            yield client
        finally:
            client.close()
    finally:
        cluster.close()


def _run_on(client, store, bar, on_result, task, *args):
    """Submit the points still to do in chunks of at most :data:`MAX_CHUNK` (at least 8
    chunks per worker thread; a window of them in flight) as ``task(*args, chunk,
    pin=True)`` and store the records of each chunk as it completes."""
    from concurrent.futures import CancelledError

    from distributed import as_completed
    from distributed.scheduler import KilledWorker

    nthreads = sum(client.nthreads().values())
    if nthreads == 0 and bar is not None:
        bar.write("the cluster has no workers yet: waiting for them", file=sys.stderr)
    nthreads = max(nthreads, 1)
    todo = store.todo
    size = max(1, min(MAX_CHUNK, len(todo) // (8 * nthreads)))
    pending = iter([todo[i:i + size] for i in range(0, len(todo), size)])
    done = as_completed(loop=client.loop)

    def submit_next():
        chunk = next(pending, None)
        if chunk is not None:
            done.add(client.submit(task, *args, chunk, pin=True))

    for _ in range(4 * nthreads + 4):
        submit_next()
    for fut in done:
        try:
            recs = fut.result()
        except KilledWorker as exc:
            raise SweepError(f"a grid point was lost with its worker too many times ({exc}); "
                             f"{store.computed} new records saved, run again to resume"
                             ) from None
        except CancelledError:
            raise SweepError(f"the cluster cancelled the sweep (scheduler restarted?); "
                             f"{store.computed} new records saved, run again to resume"
                             ) from None
        except ImportError as exc:
            raise SweepError(f"the workers cannot run the sweep ({exc}); install this package "
                             f"on every worker") from None
        fut.release()
        submit_next()
        for rec in recs:
            if store.add(rec):
                _tick(bar, rec, on_result)
