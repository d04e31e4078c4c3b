"""``sqk sweep states``: the compatible states of M x N patterns over a grid of cut ratios,
computed serially or on a dask.distributed cluster, streamed to disk and resumable.

Example (the (kb, kd) map of 3 x 3 patterns on the unit sphere, square of side pi/3)::

    sqk sweep states --M 3 --N 3 --kb 0.3:0.7:41 --kd 0.3:0.7:41 --out states.jsonl \\
                     --png states.png

Each grid point ``(kb, kd, K, side)`` is the pattern ``Tessellation.square(M, N, side, K,
kb=kb, kd=kd)`` with uniform cut ratios, and its compatible states are the cos(omega*) of
Theorem 1 (SM eq:supp-sp-comp): -1 and at most one more
(:func:`numeric.patterns.states.compatible_states`).  One JSON line per point::

    {"kb": 0.4, "kd": 0.5, "K": 1.0, "side": 1.0471975511965976,
     "states": [-1.0, 0.81...], "M": 3, "N": 3}

A point whose pattern cannot be built or whose states cannot be found (a ``ValueError`` of
the library, e.g. ``side*sqrt(K) >= pi/2`` or folded panels, or an
``IncompatibleCountError``) is recorded with ``"states": null, "error": "ErrorName:
message"``; it does not stop the sweep.

Streaming and resuming: each record is appended to ``--out`` and flushed as soon as it
arrives, in completion order.  On start the existing ``--out`` is read and the points
already present (exact float match of kb, kd, K and side) are skipped, so an interrupted
sweep (Ctrl-C, a lost cluster) continues where it stopped; a torn last line is dropped.
When every point is done the file is rewritten atomically (temp file + ``os.replace``) in
grid order: ``side`` outermost, then ``K``, ``kb``, and ``kd`` fastest, each in the order
given; records of the file outside the grid (an earlier, different sweep of the same
M x N) are kept after them, in numeric order.  Each grid point is in the file exactly once.

Grids: ``LO:HI:N`` (N equally spaced values, ends included: with rational ends each value
is the exact grid point rounded once, so ``0.3:0.7:41`` contains the float 0.4; with
irrational ends ``numpy.linspace``), a comma list, or one number; each number in the safe
grammar of :mod:`numeric.input.parse` (``pi/3``); repeated values count once.

Cluster: ``--workers N`` starts a local cluster of N single-threaded worker processes on the
loopback interface (no dashboard) and stops it at the end, on error and on Ctrl-C;
``--workers 0`` computes in this process; ``--scheduler ADDRESS`` uses a running cluster
(its workers must have this package installed).  A worker that dies is replaced and its
points are recomputed elsewhere (dask reschedules them); BLAS runs single-threaded in the
workers.
"""
from __future__ import annotations

import os
import sys

from numeric.tools.args import (EXIT_FAILED, BadArgument, CommandError, Parser, add_quiet,
                                fail, guard, integer, output_path, progress_bar, real, real_list)
from numeric.tools.sweep_cluster import (SweepError, _client, _host_port, _out_arg,
                                         _pin_blas, _run_on, _tick)
from numeric.tools.sweep_map import MAX_MAP_ROWS, plot_states
from numeric.tools.sweep_store import Store, SweepResult, read_records

__all__ = ["sweep_states", "serial_states", "grid_points", "grid_values", "read_records",
           "plot_states", "SweepResult", "SweepError", "build_parser", "main", "MAX_POINTS"]

#: the most grid points of one sweep (and the most values of one axis)
MAX_POINTS = 1_000_000
# ---------------------------------------------------------------------------- grids
def grid_values(text, lo=None, hi=None, lo_open=False, hi_open=False, what="a number"):
    """The values of one grid axis from ``text``: ``LO:HI:N`` (``N`` equally spaced values
    from LO to HI, ends included; N = 1 needs LO = HI), a comma list or one number; every
    number in the safe grammar and inside the interval given by ``lo``, ``hi`` (``None``:
    unbounded; ``*_open`` excludes the end).  Repeated values are kept once.  Raises
    :class:`numeric.tools.args.BadArgument` (a ``ValueError``) naming the text."""
    import numpy as np

    text = str(text)
    parts = text.split(":")
    one = real(lo, hi, lo_open, hi_open, what)
    if len(parts) == 1:
        vals = real_list(lo, hi, lo_open, hi_open, what)(text)
    elif len(parts) == 3:
        if any(not p.strip() for p in parts):
            raise BadArgument(f"expected a range LO:HI:N with three non-empty parts, got "
                              f"{text!r}")
        a, b = one(parts[0]), one(parts[1])
        try:
            n = integer(1, MAX_POINTS, what="a number of points N")(parts[2])
        except BadArgument as exc:
            raise BadArgument(f"in the range {text!r}: {exc}") from None
        if n == 1 and a != b:
            raise BadArgument(f"the range {text!r} has one point but LO != HI; use N >= 2 or "
                              f"a single number")
        vals = _exact_steps(parts[0], parts[1], n)
        if vals is None:
            vals = np.linspace(a, b, n).tolist()
    else:
        raise BadArgument(f"expected a range LO:HI:N (three parts), a comma list or a number, "
                          f"got {text!r}")
    return _distinct(float(v) for v in vals)


def _exact_steps(lo_text, hi_text, n):
    """The ``n`` equally spaced values from LO to HI rounded once to the nearest float when
    both ends are rational (``0.3:0.7:41`` has the value 0.4 a user types); ``None`` for
    irrational ends (``pi/6``: numpy.linspace of the floats instead)."""
    from fractions import Fraction

    from numeric.input.numbers import exact_number

    lo, _ = exact_number(lo_text, "LO")
    hi, _ = exact_number(hi_text, "HI")
    if not (isinstance(lo, Fraction) and isinstance(hi, Fraction)):
        return None
    if n == 1:
        return [float(lo)]
    # lo + (hi - lo) i / (n - 1) over one common denominator; int / int rounds correctly
    den = lo.denominator * hi.denominator * (n - 1)
    a = lo.numerator * hi.denominator
    b = hi.numerator * lo.denominator
    return [(a * (n - 1 - i) + b * i) / den for i in range(n)]


def _distinct(vals):
    """The values in their order, each once (-0.0 read as 0.0: one grid point per value)."""
    out, seen = [], set()
    for v in vals:
        v = v + 0.0
        if v not in seen:
            seen.add(v)
            out.append(v)
    return out


def _grid_type(lo=None, hi=None, lo_open=False, hi_open=False, what="a number"):
    def convert(text):
        return grid_values(text, lo, hi, lo_open, hi_open, what)

    convert.__name__ = "grid"
    return convert


def _axis(values, name, allowed, lo, hi, lo_open, hi_open):
    """A non-empty list of distinct floats (the input rule) inside the interval."""
    from numeric.input.numbers import real_input_float

    if isinstance(values, (str, bytes)) or not hasattr(values, "__len__"):
        values = [values]
    arr = real_input_float(list(values) if not hasattr(values, "ndim") else values, name,
                           allowed)
    if arr.ndim != 1 or arr.size == 0 or arr.size > MAX_POINTS:
        raise ValueError(f"{name} must be a non-empty list of at most {MAX_POINTS} numbers in "
                         f"{allowed}, got {values!r:.80}")
    vals = arr.tolist()
    for v in vals:
        bad = (lo is not None and (v < lo or (lo_open and v == lo))) or \
              (hi is not None and (v > hi or (hi_open and v == hi)))
        if bad:
            raise ValueError(f"{name}: every value must lie in {allowed}, got {v!r}")
    return _distinct(vals)


def grid_points(kbs, kds, Ks, sides):
    """The grid ``(kb, kd, K, side)`` as a list of float tuples in grid order: ``side``
    outermost, then ``K``, ``kb``, ``kd`` fastest.  ``kbs``, ``kds`` in (0, 1), ``Ks`` in
    [-1e12, 1e12] (K < 0: the hyperbolic plane), ``sides`` in (0, 1e50] (numbers per the
    input rule; repeated values count once); at most :data:`MAX_POINTS` points."""
    kbs = _axis(kbs, "kbs", "(0, 1)", 0.0, 1.0, True, True)
    kds = _axis(kds, "kds", "(0, 1)", 0.0, 1.0, True, True)
    Ks = _axis(Ks, "Ks", "[-1e12, 1e12]", -1e12, 1e12, False, False)
    sides = _axis(sides, "sides", "(0, 1e50]", 0.0, 1e50, True, False)
    n = len(kbs) * len(kds) * len(Ks) * len(sides)
    if n > MAX_POINTS:
        raise ValueError(f"the grid has {n} points, at most {MAX_POINTS} are allowed")
    return [(kb, kd, K, s) for s in sides for K in Ks for kb in kbs for kd in kds]


def _size(v, name):
    import numpy as np

    if isinstance(v, (bool, np.bool_)) or not isinstance(v, (int, np.integer)) \
            or not 3 <= v <= 1000:
        raise ValueError(f"{name} must be an integer from 3 to 1000 (a 3 x 3 loop is needed "
                         f"for compatible states), got {v!r}")
    return int(v)


# ---------------------------------------------------------------------------- one point
def _state_point(M, N, kb, kd, K, side, pin=False):
    """The record of one grid point (runs on a worker): the compatible states of the
    uniform M x N pattern, or ``states = None`` and the library's error (a ``ValueError``,
    or ``IncompatibleCountError``: a count of states other than 1 or 2)."""
    from numeric.patterns.errors import IncompatibleCountError
    from numeric.patterns.pattern import Tessellation

    if pin:
        _pin_blas()
    rec = {"kb": kb, "kd": kd, "K": K, "side": side}
    try:
        states = Tessellation.square(M, N, side, K, kb=kb, kd=kd).compatible_states()
        rec["states"] = [float(s) for s in states]
    except (ValueError, IncompatibleCountError) as exc:
        rec["states"] = None
        rec["error"] = f"{type(exc).__name__}: {' '.join(str(exc).split())}"
    rec["M"], rec["N"] = M, N
    return rec


def _state_points(M, N, points, pin=False):
    """The records of a chunk of grid points (one task)."""
    return [_state_point(M, N, *p, pin=pin) for p in points]


# ---------------------------------------------------------------------------- runners
def _prepare(M, N, kbs, kds, Ks, sides, progress, on_result):
    M, N = _size(M, "M"), _size(N, "N")
    points = grid_points(kbs, kds, Ks, sides)
    if not isinstance(progress, bool):
        raise ValueError(f"progress must be True or False, got {progress!r}")
    if on_result is not None and not callable(on_result):
        raise ValueError(f"on_result must be a function of one record or None, got "
                         f"{on_result!r}")
    return M, N, points


def serial_states(M, N, kbs, kds, Ks, sides, out, progress=True, on_result=None):
    """The sweep of :func:`sweep_states` computed in this process, one point after another
    (same records, same file, same resuming)."""
    M, N, points = _prepare(M, N, kbs, kds, Ks, sides, progress, on_result)
    store = Store(_out_arg(out), M, N, points)
    bar = progress_bar(len(store.todo), "sweep", quiet=not progress or not store.todo,
                       unit="pt")
    try:
        for p in store.todo:
            rec = _state_point(M, N, *p)
            store.add(rec)
            _tick(bar, rec, on_result)
    finally:
        store.close()
        if bar is not None:
            bar.close()
    return store.finish()


def sweep_states(M, N, kbs, kds, Ks, sides, out, workers=2, scheduler=None, progress=True,
                 on_result=None):
    """The compatible states (Theorem 1, SM eq:supp-sp-comp) of the uniform M x N patterns
    ``Tessellation.square(M, N, side, K, kb=kb, kd=kd)`` over the grid of
    :func:`grid_points`; returns a :class:`SweepResult` (records in grid order).

    ``out``: the JSON-lines file the records are streamed to (appended and flushed one by
    one, completion order) and resumed from (points already there are not recomputed); at
    the end it is rewritten in grid order, atomically.  ``None``: no file.  ``workers``:
    worker processes of a local dask cluster started and stopped here (single-threaded,
    loopback only, no dashboard), 1 to 1024; 0 computes in this process
    (:func:`serial_states`).  ``scheduler``: the address of a running dask scheduler
    (``tcp://host:port``) to use instead; its workers need this package.  ``progress``: a
    tqdm bar with ETA on stderr.  ``on_result(record)`` is called after each new record is
    written.  ``M``, ``N``: integers from 3 to 1000.  Raises :class:`SweepError` when the
    cluster cannot finish (the records so far stay in ``out``).
    """
    if isinstance(workers, bool) or not isinstance(workers, int) or not 0 <= workers <= 1024:
        raise ValueError(f"workers must be an integer from 0 to 1024, got {workers!r}")
    if scheduler is not None and (not isinstance(scheduler, str) or not scheduler.strip()
                                  or any(c.isspace() for c in scheduler)):
        raise ValueError(f"scheduler must be a scheduler address such as "
                         f"'tcp://127.0.0.1:8786', got {scheduler!r}")
    if scheduler is not None:
        _host_port(scheduler)
    if workers == 0 and scheduler is None:
        return serial_states(M, N, kbs, kds, Ks, sides, out, progress, on_result)
    M, N, points = _prepare(M, N, kbs, kds, Ks, sides, progress, on_result)
    store = Store(_out_arg(out), M, N, points)
    bar = None
    try:
        if store.todo:
            with _client(workers, scheduler) as client:
                bar = progress_bar(len(store.todo), "sweep", quiet=not progress, unit="pt")
                _run_on(client, store, bar, on_result, _state_points, M, N)
    finally:
        store.close()
        if bar is not None:
            bar.close()
    return store.finish()


# ---------------------------------------------------------------------------- the command
EXAMPLES = (
    "sqk sweep states --M 3 --N 3 --kb 0.3:0.7:41 --kd 0.3:0.7:41 --out states.jsonl "
    "--png states.png",
    "sqk sweep states --M 3 --N 3 --kb 0.4 --kd 0.3:0.7:21 --K 0,1/2,1 --workers 0 "
    "--out k.jsonl",
    "sqk sweep states --M 4 --N 4 --kb 0.3:0.7:11 --kd 0.3:0.7:11 "
    "--scheduler tcp://127.0.0.1:8786 --out s.jsonl",
)

_DESCRIPTION = (
    "Compatible states (Theorem 1, SM eq:supp-sp-comp) of the uniform M x N patterns over a "
    "grid of cut ratios (kb, kd), curvatures K and sides. One JSON line per grid point "
    "{kb, kd, K, side, states, M, N} (states null and an error where the pattern cannot be "
    "built), appended to --out as each point completes; running the command again resumes "
    "an interrupted sweep (points already in --out are skipped). At the end --out is "
    "rewritten in grid order (side, K, kb, kd fastest) through a temporary file.\n\n"
    "Grids: LO:HI:N (N equal steps, ends included), a comma list, or one number; numbers "
    "in the safe grammar (pi/3, 1/sqrt(2)).")


def build_parser(prog="sqk sweep"):
    """The argument parser of ``sqk sweep`` (sub-commands ``states`` and ``search``,
    :mod:`numeric.tools.sweep_search`)."""
    top = Parser(prog, "Sweeps over grids of patterns, on a local dask cluster or an existing "
                 "one.", ())
    sub = top.add_subparsers(dest="what", metavar="SWEEP", required=True)
    p = sub.add_parser("states", help="compatible states over a (kb, kd, K, side) grid",
                       description=_DESCRIPTION, examples=EXAMPLES)
    p.add_argument("--M", type=integer(3, 1000), default=3,
                   help="panel columns, 3 to 1000 (a 3 x 3 loop is needed)")
    p.add_argument("--N", type=integer(3, 1000), default=3, help="panel rows, 3 to 1000")
    p.add_argument("--kb", required=True, type=_grid_type(0, 1, True, True, "a cut ratio"),
                   help="cut ratios k^b in (0, 1): LO:HI:N, a comma list or a number")
    p.add_argument("--kd", required=True, type=_grid_type(0, 1, True, True, "a cut ratio"),
                   help="cut ratios k^d in (0, 1), like --kb")
    p.add_argument("--K", type=_grid_type(-1e12, 1e12, what="a curvature"), default="1",
                   help="Gaussian curvature(s) in [-1e12, 1e12], like --kb (K < 0: the "
                        "hyperbolic plane, any number of states)")
    p.add_argument("--side", type=_grid_type(0, 1e50, lo_open=True, what="a side"),
                   default="pi/3", help="side(s) of the square, > 0 with side*sqrt(K) < pi/2, "
                                        "like --kb")
    p.add_argument("--workers", type=integer(0, 1024), default=None,
                   help="worker processes of the local cluster (default 2); 0: compute in "
                        "this process")
    p.add_argument("--scheduler", metavar="ADDRESS", default=None,
                   help="use the running dask scheduler at ADDRESS (tcp://HOST:PORT) instead "
                        "of a local cluster")
    p.add_argument("--out", required=True, type=output_path, metavar="FILE",
                   help="JSON-lines file of the records (resumed if it exists)")
    p.add_argument("--png", type=output_path, metavar="FILE",
                   help="map of the number of states and of the second state over (kb, kd)")
    add_quiet(p)
    from numeric.tools.sweep_search import add_parser

    add_parser(sub)
    return top


def _check(args):
    if args.scheduler is not None and args.workers is not None:
        raise CommandError("--workers and --scheduler exclude each other (the cluster at "
                           "--scheduler has its own workers)")
    if args.scheduler is not None and (not args.scheduler.strip()
                                       or any(c.isspace() for c in args.scheduler)):
        raise CommandError(f"--scheduler: expected an address such as tcp://127.0.0.1:8786, "
                           f"got {args.scheduler!r}")
    n = len(args.kb) * len(args.kd) * len(args.K) * len(args.side)
    if n > MAX_POINTS:
        raise CommandError(f"the grid has {n} points, at most {MAX_POINTS} are allowed")
    if args.png and len(args.K) * len(args.side) > MAX_MAP_ROWS:
        raise CommandError(f"--png draws one row per (side, K): at most {MAX_MAP_ROWS}, got "
                           f"{len(args.K) * len(args.side)}")
    if args.png and os.path.abspath(args.png) == os.path.abspath(args.out):
        raise CommandError("--png and --out name the same file")


def _summary(out, res):
    counts = {}
    for r in res:
        k = "failed" if r["states"] is None else f"{len(r['states'])} state" + \
            ("s" if len(r["states"]) != 1 else "")
        counts[k] = counts.get(k, 0) + 1
    parts = ", ".join(f"{k}: {v}" for k, v in sorted(counts.items()))
    return (f"{out}: {len(res)} grid points ({res.computed} computed, {res.reused} already "
            f"present); {parts}")


def _run(args, prog):
    if args.what == "search":
        from numeric.tools.sweep_search import run

        return run(args, prog)
    _check(args)
    workers = 2 if args.workers is None else args.workers
    try:
        res = sweep_states(args.M, args.N, args.kb, args.kd, args.K, args.side, args.out,
                           workers=workers, scheduler=args.scheduler,
                           progress=not args.quiet)
    except SweepError as exc:
        return fail(prog, exc, EXIT_FAILED)
    except KeyboardInterrupt:
        return fail(prog, f"interrupted; the records so far are in {args.out!r}: run the same "
                          f"command again to resume", 130)
    print(_summary(args.out, res))
    if args.png:
        plot_states(res, args.png, title=f"{args.M} x {args.N} patterns: compatible states")
        print(f"{args.png}: map of the number of states and of the second state")
    return 0


def main(argv=None, prog="sqk sweep"):
    """``sqk sweep states ARGS``; returns the exit status."""
    args = build_parser(prog).parse_args(argv)
    return guard(f"{prog} {args.what}", _run, args, f"{prog} {args.what}")


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
