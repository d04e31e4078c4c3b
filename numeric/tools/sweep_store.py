"""The file of a ``sqk sweep states`` run: one JSON record per line, appended and flushed
as each grid point completes, read back to resume an interrupted sweep, and rewritten in
grid order (temp file + ``os.replace``) when the sweep is complete.
"""
from __future__ import annotations

import json
import os
import tempfile

from numeric.tools.sweep_map import RECORD_FIELDS, valid_record

__all__ = ["read_records", "Store", "SweepResult", "point_key"]


class SweepResult(list):
    """The records of the grid points, in grid order (a ``list`` of dicts), with the counts
    ``computed`` (by this call) and ``reused`` (already in the output file)."""

    def __init__(self, records, computed, reused):
        super().__init__(records)
        self.computed = computed
        self.reused = reused


def point_key(rec):
    """The grid point ``(kb, kd, K, side)`` of a record, as floats (-0.0 read as 0.0)."""
    return (float(rec["kb"]) + 0.0, float(rec["kd"]) + 0.0, float(rec["K"]) + 0.0,
            float(rec["side"]) + 0.0)


def read_records(path, M=None, N=None, valid=valid_record, what="a sweep record"):
    """The records of a sweep file (one JSON object per line) as ``(records, good_bytes)``:
    ``good_bytes`` is the length of the file up to its last complete record (a torn last
    line, from an interrupted write, is not counted).  Raises ``ValueError`` naming the file
    for a line that is not a sweep record or a record of another pattern size than
    ``M`` x ``N`` (when given); a missing file has no records."""
    if path is None:
        return [], 0
    if not isinstance(path, (str, os.PathLike)) or isinstance(path, bytes):
        raise ValueError(f"path must be a file path or None, got {path!r}")
    for name, want in (("M", M), ("N", N)):
        if want is not None and (isinstance(want, bool) or not isinstance(want, int)):
            raise ValueError(f"{name} must be an integer or None, got {want!r}")
    if not os.path.exists(path):
        return [], 0
    with open(path, "rb") as fh:
        data = fh.read()
    recs, pos, lineno = [], 0, 0
    while pos < len(data):
        end = data.find(b"\n", pos)
        last = end < 0
        stop = len(data) if last else end + 1
        lineno += 1
        line = data[pos:stop].strip()
        if line:
            try:
                rec = json.loads(line)
            except (ValueError, UnicodeDecodeError):
                rec = None
            if not valid(rec):
                if last:  # torn write at the end: dropped, recomputed
                    break
                fields = ", ".join(RECORD_FIELDS) if valid is valid_record else what
                raise ValueError(f"out: {path!r} line {lineno} is not {what} "
                                 f"(expected JSON with {fields}); choose another file")
            for name, want in (("M", M), ("N", N)):
                if want is not None and name in rec and rec[name] != want:
                    raise ValueError(f"out: {path!r} holds a sweep of {rec.get('M')} x "
                                     f"{rec.get('N')} patterns (line {lineno}), this is "
                                     f"{M} x {N}; choose another file")
            recs.append(rec)
        pos = stop
    return recs, pos


class Store:
    """The records of one sweep: those already in the file, and new ones appended (and
    flushed) one JSON line each; :meth:`finish` rewrites the file in grid order.  ``key``
    maps a record to its point (default :func:`point_key`), ``valid`` tells records of this
    kind of sweep (default :func:`valid_record`)."""

    def __init__(self, path, M, N, points, key=point_key, valid=valid_record,
                 what="a sweep record"):
        self.path, self.M, self.N, self.points = path, M, N, points
        self.key = key
        self.have = {}
        recs, good = read_records(path, M, N, valid, what)
        for rec in recs:
            self.have.setdefault(key(rec), rec)
        self.reused = sum(1 for p in points if p in self.have)
        self.todo = [p for p in points if p not in self.have]
        self.computed = 0
        self.fh = None
        if path is not None:
            self.fh = open(path, "r+b" if os.path.exists(path) else "wb")
            self.fh.truncate(good)
            self.fh.seek(good)
            if good:
                self.fh.seek(good - 1)
                if self.fh.read(1) != b"\n":
                    self.fh.write(b"\n")

    def add(self, rec):
        if self.key(rec) in self.have:    # a point computed twice (a resubmitted task)
            return False
        self.have[self.key(rec)] = rec
        self.computed += 1
        if self.fh is not None:
            self.fh.write((json.dumps(rec) + "\n").encode())
            self.fh.flush()
        return True

    def close(self):
        if self.fh is not None:
            self.fh.close()
            self.fh = None

    def finish(self):
        """Every grid point done: the file rewritten in grid order (atomically)."""
        self.close()
        grid = [self.have[p] for p in self.points]
        if self.path is not None:
            inside = set(self.points)
            extra = sorted((k for k in self.have if k not in inside),
                           key=lambda k: (k[3], k[2], k[0], k[1]) if len(k) == 4 else k)
            _atomic_write(self.path, grid + [self.have[k] for k in extra])
        return SweepResult(grid, self.computed, self.reused)


def _atomic_write(path, records):
    folder = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix="." + os.path.basename(path) + ".", suffix=".tmp",
                               dir=folder)
    try:
        with os.fdopen(fd, "w") as fh:
            for rec in records:
                fh.write(json.dumps(rec) + "\n")
            fh.flush()
            os.fsync(fh.fileno())
        if os.path.exists(path):
            os.chmod(tmp, os.stat(path).st_mode & 0o7777)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise
