"""``sqk sweep search``: a random search, on the sweep's dask cluster, for 3 x 3 tessellations
of the hyperbolic plane (K < 0) with three or more compatible states.

On the sphere a 3 x 3 tessellation has at most two compatible states (Theorem 1, from the
convexity lemma eq:supp-sp-ddg); on a hyperbolic sheet the lemma fails (lemma
``hyperbolic``, step ``hyperbolic.not_convex``), and this search asks how many states a
pattern can then have.

Sample ``i`` of seed ``s`` is drawn from ``numpy.random.default_rng([s, i])`` (so every sample
can be recomputed alone): the side of the square with ``side*sqrt(-K)`` uniform in
``sides``; the two cut ratios ``k^b, k^d`` of each of the four slits uniform in ``ratios``;
and, with probability ``boundary``, a boundary (eq:supp-sp-BV) whose two interior division
points on each side are sorted uniform numbers in [0.1, 0.9] (else the uniform boundary).
Its record (one JSON line)::

    {"seed": 0, "sample": 17, "K": -1.0, "side": 2.25, "kb": [[..], [..]],
     "kd": [[..], [..]], "boundary": {"B": [0, t1, t2, 1], ...} or null,
     "states": [-1.0, ...], "c_r": ..., "margin": ..., "audited": true}

``states`` are the roots of g(x) = x of the loop of the four slits (for 3 x 3 the loop holds
every slit, so these are the tessellation's states; K < 0: sign changes on a grid, see
:meth:`numeric.slits.loop.Loop.compatible_states`).  For three or more states the pattern is
also audited: ``audited`` says whether :meth:`Tessellation.compatible_states` (deploy, every
hinge closes) finds the same states to 1e-9.  ``margin`` is the smallest distance between two
states, or from the last state to the domain end ``c_r`` (how robust the count is).  A
pattern that cannot be built (folded panels) has ``states: null`` and an ``error``.

The file is streamed, resumed and rewritten in sample order as for ``sqk sweep states``
(:mod:`numeric.tools.sweep_store`); the cluster options are the same.
"""
from __future__ import annotations

import math

from numeric.tools.args import (EXIT_FAILED, BadArgument, CommandError, add_quiet, fail,
                                integer, output_path, progress_bar, real)
from numeric.tools.sweep_store import Store

__all__ = ["sample_pattern", "search_point", "search_states", "three_state_records",
           "push_count", "add_parser", "run", "MAX_SAMPLES"]

#: the most samples of one search
MAX_SAMPLES = 10_000_000


def sample_pattern(seed, sample, K=-1.0, sides=(0.5, 4.0), ratios=(0.15, 0.85),
                   boundary=0.5):
    """The pattern data of sample ``sample`` of ``seed`` (module docstring): a dict with
    ``K, side, kb, kd, boundary`` (plain floats and lists)."""
    import numpy as np

    rng = np.random.default_rng([seed, sample])
    r = math.sqrt(-K)
    side = float(rng.uniform(*sides)) / r
    kb = rng.uniform(*ratios, (2, 2)).tolist()
    kd = rng.uniform(*ratios, (2, 2)).tolist()
    bnd = None
    if rng.random() < boundary:
        bnd = {k: [0.0] + sorted(rng.uniform(0.1, 0.9, 2).tolist()) + [1.0] for k in "BULR"}
    return {"K": float(K), "side": side, "kb": kb, "kd": kd, "boundary": bnd}


def search_point(seed, sample, K=-1.0, sides=(0.5, 4.0), ratios=(0.15, 0.85),
                 boundary=0.5, pin=False):
    """The record of one sample (runs on a worker; module docstring)."""
    from numeric.patterns.pattern import Tessellation
    from numeric.patterns.propagation import loop_of

    if pin:
        from numeric.tools.sweep_cluster import _pin_blas

        _pin_blas()
    rec = {"seed": seed, "sample": sample}
    rec.update(sample_pattern(seed, sample, K, sides, ratios, boundary))
    try:
        tess = Tessellation.square(3, 3, rec["side"], K, kb=rec["kb"], kd=rec["kd"],
                                   boundary=rec["boundary"])
        loop = loop_of(tess)
        states = [float(s) for s in loop.compatible_states()]
        c_r = float(loop.domain()[1])
    except ValueError as exc:
        rec.update(states=None, error=f"{type(exc).__name__}: {' '.join(str(exc).split())}")
        return rec
    gaps = [b - a for a, b in zip(states, states[1:])] + [c_r - states[-1]]
    rec.update(states=states, c_r=c_r, margin=min(gaps) if len(states) > 1 else None)
    if len(states) >= 3:
        try:
            found = [float(s) for s in tess.compatible_states(n_grid=400)]
            rec["audited"] = len(found) == len(states) and all(
                abs(a - b) < 1e-9 for a, b in zip(found, states))
        except ValueError:
            rec["audited"] = False
    return rec


def _search_points(settings, chunk, pin=False):
    """The records of a chunk of ``(seed, sample)`` points (one cluster task)."""
    return [search_point(s, i, *settings, pin=pin) for s, i in chunk]


def _key(rec):
    return (int(rec["seed"]), int(rec["sample"]))


def _valid(rec):
    ok = isinstance(rec, dict) and all(
        isinstance(rec.get(k), int) and not isinstance(rec.get(k), bool)
        for k in ("seed", "sample"))
    st = rec.get("states", 0) if ok else 0
    return ok and (st is None or (isinstance(st, list) and all(
        isinstance(x, (int, float)) and math.isfinite(x) for x in st)))


def _range(value, name, lo, hi):
    try:
        a, b = (float(v) for v in value)
    except (TypeError, ValueError, OverflowError):
        raise ValueError(f"{name} must be a pair (lo, hi) of real numbers in [{lo}, {hi}], "
                         f"got {value!r}") from None
    if not lo <= a < b <= hi:
        raise ValueError(f"{name} must be a pair lo < hi in [{lo}, {hi}], got {value!r}")
    return a, b


def search_states(n, seed=0, K=-1.0, sides=(0.5, 4.0), ratios=(0.15, 0.85), boundary=0.5,
                  out=None, workers=2, scheduler=None, progress=True, on_result=None):
    """Samples ``0 .. n-1`` of ``seed`` (module docstring), on a local dask cluster of
    ``workers`` processes (0: in this process) or the running scheduler ``scheduler``;
    returns a :class:`numeric.tools.sweep_store.SweepResult` of the records in sample order,
    streamed to and resumed from ``out`` (JSON lines; None: no file).

    ``n``: 1 to :data:`MAX_SAMPLES`; ``seed``: an integer >= 0; ``K``: a real number < 0 (only
    ``side * sqrt(-K)`` matters); ``sides``: the range of ``side * sqrt(-K)`` in (0, 4];
    ``ratios``: the range of the cut ratios in (0, 1); ``boundary``: the share of samples with
    a random boundary, in [0, 1].  ``on_result(record)`` is called after each new record.
    """
    import numpy as np

    from numeric.input.numbers import real_input_float
    from numeric.tools.sweep_cluster import SweepError, _client, _out_arg, _run_on, _tick

    for name, v, lo in (("n", n, 1), ("seed", seed, 0)):
        if isinstance(v, bool) or not isinstance(v, int) or not lo <= v <= MAX_SAMPLES:
            raise ValueError(f"{name} must be an integer from {lo} to {MAX_SAMPLES}, got {v!r}")
    K = real_input_float(K, "K", "(-inf, 0)")
    if np.ndim(K) != 0 or not (math.isfinite(float(K)) and K < 0):
        raise ValueError(f"K must be one finite real number < 0 (a hyperbolic sheet), got {K!r}")
    K = float(K)
    sides = _range(sides, "sides", 1e-6, 4.0)
    ratios = _range(ratios, "ratios", 1e-6, 1 - 1e-6)
    if isinstance(boundary, bool) or not isinstance(boundary, (int, float)) \
            or not 0 <= boundary <= 1:
        raise ValueError(f"boundary must be a number in [0, 1], got {boundary!r}")
    if isinstance(workers, bool) or not isinstance(workers, int) or not 0 <= workers <= 1024:
        raise ValueError(f"workers must be an integer from 0 to 1024, got {workers!r}")
    if not isinstance(progress, bool):
        raise ValueError(f"progress must be True or False, got {progress!r}")
    if on_result is not None and not callable(on_result):
        raise ValueError(f"on_result must be a function of one record or None, got "
                         f"{on_result!r}")
    settings = (K, sides, ratios, float(boundary))
    points = [(seed, i) for i in range(n)]
    store = Store(_out_arg(out), 3, 3, points, key=_key, valid=_valid,
                  what="a search record")
    bar = None
    try:
        if store.todo:
            bar = progress_bar(len(store.todo), "search", quiet=not progress, unit="pt")
            if workers == 0 and scheduler is None:
                for p in store.todo:
                    rec = search_point(*p, *settings)
                    store.add(rec)
                    _tick(bar, rec, on_result)
            else:
                with _client(workers, scheduler) as client:
                    _run_on(client, store, bar, on_result, _search_points, settings)
    except SweepError:
        raise
    finally:
        store.close()
        if bar is not None:
            bar.close()
    return store.finish()


def three_state_records(records):
    """The records with three or more states, the most robust (largest ``margin``) first."""
    hits = [r for r in records if r.get("states") and len(r["states"]) >= 3]
    return sorted(hits, key=lambda r: -(r.get("margin") or 0.0))


def _h_on_grid(rec, z, n=600):
    """h(t) = rho(t) - 1 of the loop of the pattern ``z = (side*sqrt(-K), kb (4), kd (4))``
    with the boundary of ``rec`` on n points of (0, t_r]; None if the pattern is not built."""
    import numpy as np

    from numeric.patterns.pattern import Tessellation
    from numeric.patterns.propagation import loop_of
    from numeric.slits import kernel as _k
    from numeric.slits.backend import FLOAT64_SCALAR

    K = float(rec["K"])
    if not (0.05 < z[0] <= 4.0 and np.all((z[1:] > 0.02) & (z[1:] < 0.98))):
        return None
    try:
        t = Tessellation.square(3, 3, z[0] / math.sqrt(-K), K, kb=z[1:5].reshape(2, 2),
                                kd=z[5:9].reshape(2, 2), boundary=rec["boundary"])
        loop = loop_of(t)
        tr = loop._cr_float() + 1.0
    except ValueError:
        return None
    ts = np.linspace(tr / n, tr, n)
    return np.array([_k.chain_rho(FLOAT64_SCALAR, loop._cf_float, float(x)) - 1 for x in ts])


def _gap_to_more(h):
    """How far the sampled h is from one more root: the smallest |h| at an interior local
    extremum that does not cross 0 (two new roots when it does) or at the two ends (one new
    root enters there), relative to max |h|; -1 when h has more sign changes already."""
    import numpy as np

    scale = float(np.abs(h).max()) or 1.0
    cand = [abs(h[0]), abs(h[-1])]
    for i in range(1, len(h) - 1):
        if (h[i] - h[i - 1]) * (h[i + 1] - h[i]) < 0:          # a local extremum
            cand.append(abs(h[i]))
    return min(cand) / scale


def push_count(rec, maxiter=300):
    """Optimised search from a record (:func:`search_point`): Nelder-Mead on ``side*sqrt(-K)``
    and the eight cut ratios (boundary fixed) keeping the number of sign changes of h(t) =
    rho(t) - 1 (the states besides -1) and driving :func:`_gap_to_more` (the distance to one
    more root, relative) to 0.  Returns ``(states found, best gap, z)``: a gap that stays
    positive means no further state was reached from this start."""
    import numpy as np
    from scipy.optimize import minimize

    if not _valid(rec) or not rec.get("states") or not all(k in rec for k in
                                                          ("K", "side", "kb", "kd", "boundary")):
        raise ValueError("rec must be a record of search_point whose pattern was built")
    if isinstance(maxiter, bool) or not isinstance(maxiter, int) or not 1 <= maxiter <= 100000:
        raise ValueError(f"maxiter must be an integer from 1 to 100000, got {maxiter!r}")
    K = float(rec["K"])
    z0 = np.array([rec["side"] * math.sqrt(-K)] + sum(rec["kb"], []) + sum(rec["kd"], []))
    h0 = _h_on_grid(rec, z0)
    if h0 is None:
        raise ValueError("rec: its pattern cannot be built")
    base = int(np.count_nonzero(np.sign(h0[1:]) != np.sign(h0[:-1])))
    best = {"n": base, "gap": _gap_to_more(h0), "z": z0}

    def score(z):
        h = _h_on_grid(rec, z)
        if h is None:
            return 10.0
        n = int(np.count_nonzero(np.sign(h[1:]) != np.sign(h[:-1])))
        if n > best["n"]:
            best.update(n=n, gap=0.0, z=z.copy())
            return -1.0
        if n < base:
            return 5.0
        g = _gap_to_more(h)
        if n == best["n"] and g < best["gap"]:
            best.update(gap=g, z=z.copy())
        return g

    minimize(score, z0, method="Nelder-Mead", options=dict(maxiter=maxiter, xatol=1e-9,
                                                          fatol=1e-12))
    return best["n"] + 1, best["gap"], best["z"]


# ---------------------------------------------------------------------------- the command
EXAMPLES = ("sqk sweep search --n 2000 --out search.jsonl",
            "sqk sweep search --n 500 --seed 3 --sides 1:4 --workers 0 --out s3.jsonl")

DESCRIPTION = (
    "Random search for 3 x 3 tessellations of the hyperbolic plane (K < 0) with three or "
    "more compatible states (on the sphere Theorem 1 allows two). Sample i of --seed is "
    "drawn from numpy.random.default_rng([seed, i]): side*sqrt(-K) in --sides, the eight "
    "cut ratios in --ratios, a random boundary with probability --boundary. One JSON line "
    "per sample {seed, sample, K, side, kb, kd, boundary, states, c_r, margin, audited}, "
    "resumable like sqk sweep states.")


def _pair(text):
    parts = str(text).split(":")
    if len(parts) != 2:
        raise BadArgument(f"expected LO:HI (two numbers), got {text!r}")
    return tuple(float(real()(p)) for p in parts)


def add_parser(sub):
    """The ``search`` sub-command of ``sqk sweep``."""
    p = sub.add_parser("search", help="random search for hyperbolic 3 x 3 tessellations with "
                       "three or more compatible states", description=DESCRIPTION,
                       examples=EXAMPLES)
    p.add_argument("--n", type=integer(1, MAX_SAMPLES), required=True, help="samples")
    p.add_argument("--seed", type=integer(0, MAX_SAMPLES), default=0, help="seed (default 0)")
    p.add_argument("--K", type=real(hi=0, hi_open=True, what="a curvature"), default=-1.0,
                   help="curvature < 0 (default -1)")
    p.add_argument("--sides", type=_pair, default=(0.5, 4.0),
                   help="range LO:HI of side*sqrt(-K), in (0, 4] (default 0.5:4)")
    p.add_argument("--ratios", type=_pair, default=(0.15, 0.85),
                   help="range LO:HI of the cut ratios, in (0, 1) (default 0.15:0.85)")
    p.add_argument("--boundary", type=real(0, 1, what="a share"), default=0.5,
                   help="share of samples with a random boundary, in [0, 1] (default 0.5)")
    p.add_argument("--workers", type=integer(0, 1024), default=None,
                   help="worker processes of the local cluster (default 2); 0: this process")
    p.add_argument("--scheduler", metavar="ADDRESS", default=None,
                   help="use the running dask scheduler at ADDRESS instead")
    p.add_argument("--out", required=True, type=output_path, metavar="FILE",
                   help="JSON-lines file of the records (resumed if it exists)")
    add_quiet(p)
    return p


def run(args, prog):
    """Run ``sqk sweep search`` from parsed arguments; returns the exit status."""
    from numeric.tools.sweep_cluster import SweepError

    if args.scheduler is not None and args.workers is not None:
        raise CommandError("--workers and --scheduler exclude each other")
    workers = 2 if args.workers is None else args.workers
    try:
        res = search_states(args.n, args.seed, float(args.K), args.sides, args.ratios,
                            float(args.boundary),
                            args.out, workers=workers, scheduler=args.scheduler,
                            progress=not args.quiet)
    except ValueError as exc:
        raise CommandError(str(exc)) from None
    except SweepError as exc:
        return fail(prog, exc, EXIT_FAILED)
    except KeyboardInterrupt:
        return fail(prog, f"interrupted; the records so far are in {args.out!r}: run the same "
                          f"command again to resume", 130)
    counts = {}
    for r in res:
        k = "failed" if r["states"] is None else len(r["states"])
        counts[k] = counts.get(k, 0) + 1
    hits = three_state_records(res)
    print(f"{args.out}: {len(res)} samples ({res.computed} computed, {res.reused} already "
          f"present); states per pattern: "
          + ", ".join(f"{k}: {v}" for k, v in sorted(counts.items(), key=str)))
    for r in hits[:5]:
        print(f"  sample {r['sample']}: states {[round(x, 6) for x in r['states']]}, "
              f"margin {r['margin']:.3g}, audited {r.get('audited')}")
    return 0
