"""``sqk check`` bookkeeping: one :class:`Row` per formula, the pairwise comparison of the three
sources (``sym`` closed form, ``ref`` independent reference, ``num`` numeric layer) and the
printed table / JSON rows.

The error of a pair is ``|u - v| / max(|ref|, floor)`` (``floor = 1`` for quantities that are
cosines, so a value near 0 is compared on the scale 1); a row's digits are ``-log10`` of its
worst error, capped at ``dps``.  An exception while evaluating a sample marks the row FAIL
with the reason (it is reported, never swallowed); at K = 0 a 0/0 of a spherical closed form
in the scaled lengths is counted as a skip.
"""
from __future__ import annotations

import importlib
import math
from dataclasses import dataclass, field

import mpmath

from numeric.input.precision import result, to_ctx, working

__all__ = ["PAIRS", "Row", "compare", "attempt", "sym_attempt", "available", "sym_num_row",
           "format_table", "rows_json"]


PAIRS = ("sym~ref", "num~ref", "sym~num")


@dataclass
class Row:
    """One formula's outcome."""

    label: str
    what: str
    samples: int = 0
    skipped: int = 0
    worst: dict = field(default_factory=dict)    # pair -> worst relative error (mpf)
    worst_tag: dict = field(default_factory=dict)
    notes: list = field(default_factory=list)
    available: bool = True
    unavailable_reason: str = ""
    failures: list = field(default_factory=list)  # exceptions while evaluating
    seconds: float = 0.0                           # wall time spent on the row

    def record(self, pair, err, tag):
        """Keep the worst relative error of ``pair`` and the sample ``tag`` where it occurred."""
        if pair not in self.worst or err > self.worst[pair]:
            self.worst[pair] = err
            self.worst_tag[pair] = tag

    def digits(self, pair=None, cap=None):
        """Digits agreeing (``-log10`` of the worst error) of one pair or of all pairs; None
        when nothing was compared; ``cap`` bounds the result (an error of 0 gives ``cap``)."""
        errs = [self.worst[p] for p in (self.worst if pair is None else [pair]) if p in self.worst]
        if not errs:
            return None
        e = max(errs)
        if e == 0:
            return cap if cap is not None else math.inf
        d = -float(mpmath.log10(e))
        return min(d, cap) if cap is not None else d

    def worst_error(self):
        """The worst relative error over all pairs (None when nothing was compared)."""
        return max(self.worst.values()) if self.worst else None

    def status(self, min_digits, dps):
        """``"ok"`` (at least ``min_digits`` digits, no error), ``"FAIL"`` or ``"n/a"``."""
        if not self.available:
            return "n/a"
        if self.failures:
            return "FAIL"
        d = self.digits(cap=dps)
        if d is None:
            return "n/a"
        return "ok" if d >= min_digits else "FAIL"


def _digits_of(*vals):
    """Decimal digits carried by mpf values (their mantissa length)."""
    bc = [v._mpf_[3] for v in vals if hasattr(v, "_mpf_")]
    return max(30, int(max(bc, default=100) / 3.32) + 10)


def _rel(u, v, scale_floor, ref):
    with working(_digits_of(u, v, ref)) as ctx:
        u, v, r = to_ctx(ctx, u), to_ctx(ctx, v), to_ctx(ctx, ref)
        den = max(abs(r), ctx.mpf(scale_floor)) if scale_floor else abs(r)
        if den == 0:
            den = ctx.one
        return result(abs(u - v) / den, 20)


def compare(row, vals, floor, tag):
    """Record the pairwise errors among the available values ``{"sym", "ref", "num"}``."""
    ref = vals.get("ref")
    base = ref if ref is not None else next(iter(v for v in vals.values() if v is not None))
    for pair in PAIRS:
        p, q = pair.split("~")
        if vals.get(p) is not None and vals.get(q) is not None:
            row.record(pair, _rel(vals[p], vals[q], floor, base), tag)


def attempt(row, fn, tag, what):
    """Run one evaluation; an exception marks the row as failed (with the reason)."""
    try:
        return fn()
    except ImportError:
        raise
    except Exception as exc:  # noqa: BLE001 -- reported in the table, never swallowed
        row.failures.append(f"{what} at {tag}: {type(exc).__name__}: {exc}")
        return None


def sym_attempt(row, fn, tag, K):
    """Symbolic evaluation; at K = 0 the spherical closed forms are 0/0 in the scaled
    lengths, so a failure there is a skip (counted), not an error."""
    if K != 0:
        return attempt(row, fn, tag, "sym")
    try:
        v = fn()
    except Exception:  # noqa: BLE001 -- 0/0 at K = 0, counted as skipped
        v = None
    if v is None or mpmath.isnan(v) or mpmath.isinf(v):
        row.skipped += 1
        return None
    return v


def available(module, attr=None):
    """``(True, "")`` when ``module`` imports (and has ``attr``), else ``(False, reason)``."""
    try:
        mod = importlib.import_module(module)
    except ImportError as exc:
        return False, f"{module} not importable ({exc})"
    if attr and not hasattr(mod, attr):
        return False, f"{module}.{attr} missing"
    return True, ""


def sym_num_row(label, what, sym, num):
    """A :class:`Row` and whether its symbolic and numeric sides are importable; ``sym`` and
    ``num`` are ``(module, attribute)``.  A missing side is noted; both missing: unavailable."""
    row = Row(label, what)
    sym_ok, sym_why = available(*sym)
    num_ok, num_why = available(*num)
    if not (sym_ok or num_ok):
        row.available, row.unavailable_reason = False, f"{sym_why}; {num_why}"
    else:
        if not sym_ok:
            row.notes.append(f"sym: {sym_why}")
        if not num_ok:
            row.notes.append(f"num: {num_why}")
    return row, sym_ok, num_ok


def _fmt_err(e):
    return "-" if e is None else mpmath.nstr(e, 2)


def _fmt_digits(d):
    if d is None:
        return "-"
    return "inf" if d == math.inf else f"{d:.1f}"


def format_table(rows, dps, min_digits):
    """The table ``sqk check`` prints: one line per row, then notes, errors and the sample
    where a failing row is worst."""
    head = (f"{'formula':26s} {'samples':>7s} {'skip':>4s} "
            + " ".join(f"{p:>8s}" for p in PAIRS)
            + f" {'worst err':>9s} {'digits':>6s}  status")
    lines = [head, "-" * len(head)]
    for r in rows:
        if not r.available:
            lines.append(f"{r.label:26s} {'-':>7s} {'-':>4s} " + " ".join(f"{'-':>8s}" for _ in PAIRS)
                         + f" {'-':>9s} {'-':>6s}  not available: {r.unavailable_reason}")
            continue
        per = " ".join(f"{_fmt_digits(r.digits(p, cap=dps)):>8s}" for p in PAIRS)
        lines.append(f"{r.label:26s} {r.samples:7d} {r.skipped:4d} {per} "
                     f"{_fmt_err(r.worst_error()):>9s} {_fmt_digits(r.digits(cap=dps)):>6s}  "
                     f"{r.status(min_digits, dps)}")
    lines.append("")
    lines.append(f"pair columns: digits agreeing (capped at dps = {dps}); pass: >= {min_digits}.")
    lines.append("sym = sqk_symbolic closed form, ref = numeric.slits.reference (3D vectors, mpmath.diff),"
                 " num = numeric layer at dps.")
    for r in rows:
        for note in r.notes:
            lines.append(f"  {r.label}: {note}")
        for f in r.failures[:5]:
            lines.append(f"  {r.label}: ERROR {f}")
        if len(r.failures) > 5:
            lines.append(f"  {r.label}: ... {len(r.failures) - 5} more errors")
        if r.available and r.status(min_digits, dps) == "FAIL" and r.worst:
            pair = max(r.worst, key=lambda p: r.worst[p])
            lines.append(f"  {r.label}: worst {pair} at {r.worst_tag[pair]}")
    return "\n".join(lines)


def rows_json(rows, dps, min_digits):
    """The rows as JSON-able dicts (label, samples, digits per pair, status, errors, notes)."""
    out = []
    for r in rows:
        out.append({
            "label": r.label, "what": r.what, "available": r.available,
            "unavailable_reason": r.unavailable_reason, "samples": r.samples,
            "skipped": r.skipped,
            "worst_relative_error": None if r.worst_error() is None else float(r.worst_error()),
            "digits": r.digits(cap=dps),
            "pairs": {p: {"digits": r.digits(p, cap=dps), "worst_at": r.worst_tag.get(p)}
                      for p in r.worst},
            "status": r.status(min_digits, dps), "errors": r.failures, "notes": r.notes,
            "seconds": round(getattr(r, "seconds", 0.0), 3),
        })
    return out
