"""``sqk sweep states`` (:mod:`numeric.tools.sweep`): grids, streaming, resuming, clusters.

The records of a sweep are compared with the patterns built one by one through the public
API (``Tessellation.square(...).compatible_states()``), with the compatible states known for
uniform cut ratios (kb = kd: -1 and 1, the ``Tessellation`` doctest, main text Fig. 2(b))
and with the side bound of the square (side*sqrt(K) < pi/2, SM eq:supp-sp-BVC); a sweep on
a dask cluster that loses a worker, an interrupted sweep and a resumed one must give the
same file as the serial sweep.  Timings are never asserted.
"""
import json
import math
import os
import signal
import time

import pytest

from numeric.tools import sweep
from numeric.tools.sweep import grid_values, main, read_records, serial_states, sweep_states

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"  # PNG specification, section 5.2 (file signature)
SIDE = math.pi / 3
# the 3 x 3 grid of the CLI ranges 0.35:0.45:3 (its values are checked in test_grid_values)
KB = grid_values("0.35:0.45:3")
KD = grid_values("0.35:0.45:3")
ARGS = ["states", "--M", "3", "--N", "3", "--kb", "0.35:0.45:3", "--kd", "0.35:0.45:3",
        "--quiet"]


def _lines(path):
    with open(path) as fh:
        return fh.read().splitlines()


@pytest.fixture(scope="module")
def serial_file(tmp_path_factory):
    """The serial sweep of the 3 x 3 grid: its file's lines."""
    out = tmp_path_factory.mktemp("serial") / "serial.jsonl"
    assert main(ARGS + ["--workers", "0", "--out", str(out)]) == 0
    return _lines(out)


@pytest.fixture(scope="module")
def cluster():
    """A local cluster of two single-threaded worker processes (loopback, no dashboard)."""
    distributed = pytest.importorskip("distributed")
    import logging

    cl = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None, host="127.0.0.1",
                                  silence_logs=logging.CRITICAL)
    yield cl
    cl.close()


def _children():
    psutil = pytest.importorskip("psutil")
    return {p.pid for p in psutil.Process().children(recursive=True)}


def _no_new_children(before, timeout=20.0):
    """Every process started since ``before`` (a set of pids) has ended: the sweep's own
    cluster was stopped."""
    t0 = time.monotonic()
    while _children() - before and time.monotonic() - t0 < timeout:
        time.sleep(0.2)
    return not _children() - before


# ---------------------------------------------------------------------------- grids
def test_grid_values():
    # LO:HI:N with decimal ends: the exact grid points (hand-computed steps), each the float
    # nearest to it, i.e. the float of its decimal literal
    assert grid_values("0.3:0.7:5") == [0.3, 0.4, 0.5, 0.6, 0.7]
    vals = grid_values("0.3:0.7:41")
    assert vals == [float(f"0.{30 + i}") for i in range(41)]  # steps of 0.01
    assert grid_values("1:0:5") == [1, 0.75, 0.5, 0.25, 0]
    assert grid_values("1/3:2/3:3") == [1 / 3, 0.5, 2 / 3]
    # irrational ends: equal steps between the floats of the ends
    assert grid_values("pi/6:pi/3:3") == pytest.approx([math.pi / 6, math.pi / 4,
                                                        math.pi / 3], rel=1e-15)
    assert grid_values("pi/3") == [math.pi / 3]
    assert grid_values("pi/6:pi/6:1") == [math.pi / 6]
    assert grid_values("0.4, 1/2, 0.4") == [0.4, 0.5]          # repeated values once
    assert grid_values("-0.0,0") == [0.0]
    assert KB == [0.35, 0.4, 0.45]


@pytest.mark.parametrize("bad", ["0.3:0.7", "a:b:c", "0.3:0.7:0", "0.3:0.7:2.5", "1:0:5",
                                 "0.3:0.7:5:1", "0.3::5", "0.3:0.7:1", "0.3:0.7:-3",
                                 "0.3,,0.5", "", "nan:0.7:3", "0.3:0.7:10**10",
                                 "__import__('os').system('touch PWNED'):0.7:3"])
def test_bad_range_is_a_usage_error(bad, tmp_path, capsys):
    out = tmp_path / "s.jsonl"
    with pytest.raises(SystemExit) as exc:
        main(["states", "--kb", bad, "--kd", "0.4", "--workers", "0", "--out", str(out)])
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("sqk sweep states: error:"), err
    assert not out.exists() and not (tmp_path / "PWNED").exists()


@pytest.mark.parametrize("extra", [["--workers", "2", "--scheduler", "tcp://127.0.0.1:1"],
                                   ["--K", ",".join(str(k / 10) for k in range(13)),
                                    "--png", "m.png"],
                                   ["--png", "s.jsonl"]])
def test_conflicting_options(extra, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code = main(["states", "--kb", "0.4", "--kd", "0.4", "--out", "s.jsonl"] + extra)
    assert code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("sqk sweep states: error:"), err
    assert not (tmp_path / "s.jsonl").exists()


@pytest.mark.parametrize("kw", [dict(M=2), dict(M=True), dict(N=3.5), dict(kbs=[1.5]),
                                dict(kbs=[]), dict(kds="nan"), dict(Ks=[-1e13]),
                                dict(sides=[0]), dict(workers=-1), dict(workers=True),
                                dict(scheduler=""), dict(scheduler="tcp://a b"),
                                dict(progress="yes"), dict(out=3), dict(on_result=5)])
def test_library_rejects_bad_input(kw, tmp_path):
    args = dict(M=3, N=3, kbs=[0.4], kds=[0.4], Ks=[1], sides=[SIDE],
                out=str(tmp_path / "s.jsonl"), workers=0, progress=False)
    args.update(kw)
    with pytest.raises(ValueError):
        sweep_states(**args)


# ---------------------------------------------------------------------------- records
def test_serial_records(tmp_path):
    """Each record is the pattern built through the public API; kb = kd gives -1 and 1;
    a side beyond pi/2 is recorded as an error, not raised."""
    from numeric import Tessellation

    out = tmp_path / "s.jsonl"
    res = serial_states(3, 3, KB, KD, [1], ["pi/3", 1.6], str(out), progress=False)
    assert res.computed == 18 and res.reused == 0
    assert [json.loads(line) for line in _lines(out)] == list(res)
    order = [(r["side"], r["kb"], r["kd"]) for r in res]
    assert order == [(s, b, d) for s in (SIDE, 1.6) for b in KB for d in KD]  # grid order
    for r in res[:9]:
        direct = Tessellation.square(3, 3, SIDE, 1, kb=r["kb"], kd=r["kd"]).compatible_states()
        assert r["states"] == [float(x) for x in direct] and r["M"] == r["N"] == 3
        if r["kb"] == r["kd"]:
            assert r["states"] == pytest.approx([-1.0, 1.0], abs=1e-9)
    for r in res[9:]:  # 1.6 > pi/2 = 1.5707...: no square (SM eq:supp-sp-BVC)
        assert r["states"] is None and "pi/2" in r["error"]


def test_resume_skips_present_points(tmp_path, serial_file, monkeypatch):
    """A partial file (first 4 records and a torn fifth line): only the other 5 points are
    computed and the final file equals the full serial sweep."""
    out = tmp_path / "s.jsonl"
    out.write_text("\n".join(serial_file[:4]) + "\n" + serial_file[4][:17])
    calls = []
    real_point = sweep._state_point

    def counted(*a, **kw):
        calls.append(a)
        return real_point(*a, **kw)

    monkeypatch.setattr(sweep, "_state_point", counted)
    res = serial_states(3, 3, KB, KD, [1], [SIDE], str(out), progress=False)
    assert len(calls) == 5 and res.computed == 5 and res.reused == 4
    present = {(json.loads(s)["kb"], json.loads(s)["kd"]) for s in serial_file[:4]}
    assert not present & {(a[2], a[3]) for a in calls}
    assert _lines(out) == serial_file
    # a second run computes nothing and leaves the file as it is
    res = serial_states(3, 3, KB, KD, [1], [SIDE], str(out), progress=False)
    assert len(calls) == 5 and res.computed == 0 and res.reused == 9
    assert _lines(out) == serial_file


def test_resume_keeps_points_of_another_grid(tmp_path, serial_file):
    out = tmp_path / "s.jsonl"
    out.write_text("\n".join(serial_file) + "\n")
    res = serial_states(3, 3, KB[:1], KD, [1], [SIDE], str(out), progress=False)
    assert res.computed == 0 and res.reused == 3 and len(res) == 3
    assert sorted(_lines(out)) == sorted(serial_file)   # nothing lost, nothing repeated


@pytest.mark.parametrize("content", [b'{"kb": 0.4}\n{"kb": 0.5}\n', b"hello\nworld\n",
                                     PNG_MAGIC + b"\n\n"])
def test_foreign_file_is_refused(content, tmp_path, capsys):
    out = tmp_path / "s.jsonl"
    out.write_bytes(content)
    code = main(ARGS + ["--workers", "0", "--out", str(out)])
    assert code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "not a sweep record" in err[0], err
    assert out.read_bytes() == content


def test_file_of_another_size_is_refused(tmp_path, serial_file, capsys):
    out = tmp_path / "s.jsonl"
    out.write_text(serial_file[0] + "\n")
    assert main(ARGS[:2] + ["4"] + ARGS[3:] + ["--workers", "0", "--out", str(out)]) == 2
    assert "3 x 3" in capsys.readouterr().err
    with pytest.raises(ValueError, match="3 x 3"):
        read_records(str(out), 4, 3)


# ---------------------------------------------------------------------------- clusters
def _free_port():
    import socket

    with socket.socket() as sk:
        sk.bind(("127.0.0.1", 0))
        return sk.getsockname()[1]


@pytest.mark.parametrize("address, code, says", [
    ("tcp://localhost:abc", 2, "scheduler must be a scheduler address"),
    ("tcp://[::1", 2, "scheduler must be a scheduler address"),
    (None, 1, "cannot reach the scheduler"),          # a port nobody listens on
])
def test_bad_scheduler(address, code, says, tmp_path, capsys):
    address = address or f"tcp://127.0.0.1:{_free_port()}"
    out = tmp_path / "s.jsonl"
    assert main(ARGS + ["--scheduler", address, "--out", str(out)]) == code
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and says in err[0], err
    assert not out.exists() or out.read_text() == ""


def test_worker_killed_mid_run(tmp_path, serial_file, cluster):
    """One of two workers is killed (SIGKILL) when the first record arrives: dask reruns its
    points on the other worker and the file equals the serial sweep."""
    from distributed import Client

    with Client(cluster.scheduler_address, set_as_default=False) as client:
        pids = client.run(os.getpid)
    assert len(pids) == 2
    address, victim = min(pids.items(), key=lambda kv: kv[1])
    seen, running = [], []

    def kill_once(rec):
        if not seen:
            # the points the scheduler has sent to the victim: lost with it, run again
            running.append(len(cluster.scheduler.workers[address].processing))
            os.kill(victim, signal.SIGKILL)
        seen.append(rec)

    out = tmp_path / "s.jsonl"
    res = sweep_states(3, 3, KB, KD, [1], [SIDE], str(out), scheduler=cluster.scheduler_address,
                       progress=False, on_result=kill_once)
    assert running[0] >= 1                          # the kill interrupted work
    assert len(seen) == 9 and res.computed == 9     # the sweep went on after the kill
    assert _lines(out) == serial_file
    with Client(cluster.scheduler_address, set_as_default=False) as client:
        assert victim not in client.run(os.getpid).values()


def test_lost_cluster_is_reported_and_resumed(tmp_path, serial_file, cluster):
    """A scheduler that gives up on a point at the first lost worker (allowed_failures 0):
    the sweep stops with SweepError, the records so far stay on disk, a rerun completes."""
    from distributed import Client

    with Client(cluster.scheduler_address, set_as_default=False) as client:
        victim = sorted(client.run(os.getpid).values())[0]
    seen = []

    def kill_once(rec):
        if not seen:
            os.kill(victim, signal.SIGKILL)
        seen.append(rec)

    out = tmp_path / "s.jsonl"
    before = cluster.scheduler.allowed_failures
    cluster.scheduler.allowed_failures = 0
    try:
        with pytest.raises(sweep.SweepError, match="run again to resume"):
            sweep_states(3, 3, KB, KD, [1], [SIDE], str(out),
                         scheduler=cluster.scheduler_address, progress=False,
                         on_result=kill_once)
    finally:
        cluster.scheduler.allowed_failures = before
    partial = _lines(out)
    assert 1 <= len(partial) < 9 and set(partial) <= set(serial_file)
    res = sweep_states(3, 3, KB, KD, [1], [SIDE], str(out), scheduler=cluster.scheduler_address,
                       progress=False)
    assert res.computed == 9 - len(partial) and _lines(out) == serial_file


def test_interrupted_cluster_sweep_resumes(tmp_path, serial_file):
    """Ctrl-C after 3 records: the command's own cluster is stopped, the 3 records are on
    disk; the serial resume computes the other 6."""
    out = tmp_path / "s.jsonl"
    seen = []

    def interrupt(rec):
        seen.append(rec)
        if len(seen) == 3:
            raise KeyboardInterrupt

    before = _children()
    with pytest.raises(KeyboardInterrupt):
        sweep_states(3, 3, KB, KD, [1], [SIDE], str(out), workers=2, progress=False,
                     on_result=interrupt)
    assert _no_new_children(before)
    partial = _lines(out)
    assert len(partial) == 3 and set(partial) <= set(serial_file)
    res = sweep_states(3, 3, KB, KD, [1], [SIDE], str(out), workers=0, progress=False)
    assert res.computed == 6 and res.reused == 3
    assert _lines(out) == serial_file


def test_cli_local_cluster_with_png(tmp_path, serial_file, capsys):
    out, png = tmp_path / "s.jsonl", tmp_path / "s.png"
    before = _children()
    assert main(ARGS + ["--workers", "2", "--out", str(out), "--png", str(png)]) == 0
    assert _no_new_children(before)
    assert _lines(out) == serial_file
    stdout = capsys.readouterr().out
    assert "9 grid points (9 computed, 0 already present)" in stdout
    with open(png, "rb") as fh:
        assert fh.read(8) == PNG_MAGIC
    import matplotlib.image

    img = matplotlib.image.imread(png)
    assert img.ndim == 3 and img.shape[0] > 100 and img.shape[1] > 100
