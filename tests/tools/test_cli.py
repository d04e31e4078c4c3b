"""The ``sqk`` command line, run through the installed console script in a subprocess.

Every entry point (``sqk --help``, ``--version``, ``prove``, ``check``, ``bench``, ``pattern``,
``deploy``, ``design``, ``energy``; ``python -m proofs``) is run as a user runs it: a fresh
process, the working directory a temporary folder.  Results are compared with something
computed another way (the geodesic side of the square from the exported corners, the
stress-free compatible states of the energy curve, the package metadata, the proof runner
under its other name); errors must be one line on stderr with a non-zero exit status and no
traceback, before any work is done.  Timings are never asserted (``timeout`` is a hang
bound only).
"""
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tomllib
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

ROOT = Path(__file__).resolve().parents[2]
SQK = shutil.which("sqk")
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"  # PNG specification, section 5.2 (file signature)
TIMEOUT = 60  # seconds: a hang bound, not a benchmark

needs_sqk = pytest.mark.skipif(SQK is None, reason="the sqk console script is not installed "
                                                    "(pip install -e . puts it on PATH)")


def _run(argv, cwd):
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"} | {"MPLBACKEND": "Agg"}
    return subprocess.run(argv, cwd=cwd, capture_output=True, text=True, timeout=TIMEOUT,
                          env=env)


def sqk(*args, cwd):
    """Run ``sqk ARGS`` in ``cwd``; returns the CompletedProcess (text mode)."""
    return _run([SQK, *args], cwd)


def python_m(*args, cwd):
    return _run([sys.executable, "-m", *args], cwd)


def assert_ok(proc):
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert "Traceback" not in proc.stderr, proc.stderr[-3000:]


def assert_error(proc, cmd, code=2, mentions=()):
    """A CLI error: exit ``code``, one line ``sqk CMD: error: ...`` on stderr, no traceback."""
    err = proc.stderr
    assert proc.returncode == code, (proc.returncode, err[-3000:], proc.stdout[-1000:])
    assert "Traceback" not in err, err[-3000:]
    lines = [line for line in err.splitlines() if line.strip()]
    assert len(lines) == 1, err
    assert lines[0].startswith(f"{cmd}: error: "), err
    for word in mentions:
        assert word in lines[0], (word, err)
    return lines[0]


def assert_png(path):
    data = Path(path).read_bytes()
    assert len(data) > len(PNG_MAGIC) and data.startswith(PNG_MAGIC), path


# --- sqk, sqk --help, sqk --version

@needs_sqk
def test_help_lists_every_command(tmp_path):
    proc = sqk("--help", cwd=tmp_path)
    assert_ok(proc)
    for cmd in ("prove", "check", "bench", "pattern", "deploy", "design", "energy"):
        assert re.search(rf"^\s+{cmd}\s", proc.stdout, re.M), cmd
    assert "--version" in proc.stdout
    assert_error(sqk("frobnicate", cwd=tmp_path), "sqk", mentions=("frobnicate",))
    assert list(tmp_path.iterdir()) == []


@needs_sqk
@pytest.mark.parametrize("flag", ["--version", "-V"])
def test_version_from_package_metadata(flag, tmp_path):
    # source of the expected value: the version declared in pyproject.toml
    declared = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["version"]
    proc = sqk(flag, cwd=tmp_path)
    assert_ok(proc)
    assert proc.stdout == f"sqk {declared}\n"


# --- sqk prove == python -m proofs

@needs_sqk
def test_prove_list_is_python_m_proofs_list(tmp_path):
    proc = sqk("prove", "--list", cwd=tmp_path)
    assert_ok(proc)
    names = [line.split()[0] for line in proc.stdout.splitlines()]
    # source: the lemma modules of the proofs package, in paper order, then beyond the paper
    assert names == ["slit", "convexity", "mobius", "planar", "spring", "area", "hyperbolic"]
    other = python_m("proofs", "--list", cwd=tmp_path)
    assert_ok(other)
    assert other.stdout == proc.stdout


@needs_sqk
def test_prove_area_same_output_as_python_m_proofs(tmp_path):
    proc = sqk("prove", "area", "--no-times", cwd=tmp_path)
    assert_ok(proc)
    other = python_m("proofs", "area", "--no-times", cwd=tmp_path)
    assert_ok(other)
    assert proc.stdout == other.stdout
    assert "Lemma area" in proc.stdout and "Summary" in proc.stdout
    assert ", 0 failed" in proc.stdout.splitlines()[-1]  # the summary's count line


@needs_sqk
def test_prove_json_area(tmp_path):
    proc = sqk("prove", "--json", "area", cwd=tmp_path)
    assert_ok(proc)
    steps = json.loads(proc.stdout)
    assert steps and all(s["id"].startswith("area.") for s in steps)
    assert {s["status"] for s in steps} <= {"proved", "checked", "argued", "erratum"}
    other = python_m("proofs", "--json", "area", cwd=tmp_path)
    # same steps and statuses (the JSON holds timings, which differ between runs)
    assert [(s["id"], s["status"]) for s in json.loads(other.stdout)] == \
        [(s["id"], s["status"]) for s in steps]


@needs_sqk
def test_prove_help_names_sqk_prove(tmp_path):
    proc = sqk("prove", "--help", cwd=tmp_path)
    assert_ok(proc)
    assert proc.stdout.startswith("usage: sqk prove")
    assert "python -m proofs" not in proc.stdout.splitlines()[0]
    other = python_m("proofs", "--help", cwd=tmp_path)
    assert other.stdout.startswith("usage: python -m proofs")
    # the same options under both names
    opts = sorted(set(re.findall(r"--[a-z-]+", proc.stdout)))
    assert opts == sorted(set(re.findall(r"--[a-z-]+", other.stdout)))
    assert_error(sqk("prove", "nolemma", cwd=tmp_path), "sqk prove", mentions=("nolemma",))


def test_available_lists_every_lemma():
    # importlib.util is imported by the runner itself (it used to rely on someone else)
    from proofs import runner

    assert runner.available() == list(runner.LEMMAS)


# --- sqk check, sqk bench

@needs_sqk
def test_check_small_run(tmp_path):
    out = tmp_path / "check.json"
    proc = sqk("check", "--samples", "1", "--dps", "16", "--quiet", "--json", str(out),
               cwd=tmp_path)
    assert_ok(proc)
    assert proc.stderr == ""  # --quiet: no progress bar
    assert "sqk check: dps = 16" in proc.stdout
    data = json.loads(out.read_text())
    assert data["dps"] == 16 and data["passed"] is True
    assert all(r["status"] in ("ok", "n/a") for r in data["rows"])


@needs_sqk
def test_check_dps_cap(tmp_path):
    # MAX_DPS = 100000 (numeric.input.precision): 100001 is refused before any work ...
    line = assert_error(sqk("check", "--dps", "100001", cwd=tmp_path), "sqk check",
                        mentions=("--dps", "100000"))
    assert "100001" in line
    # ... while 100000 passes validation: the error is then about the next argument
    line = assert_error(sqk("check", "--dps", "100000", "--samples", "0", cwd=tmp_path),
                        "sqk check", mentions=("--samples",))
    assert "--dps" not in line


def test_check_parser_accepts_the_advertised_maximum():
    from numeric.input.precision import MAX_DPS
    from numeric.tools import check_cli

    assert check_cli.parse_args(["--dps", str(MAX_DPS)]).dps == MAX_DPS == 100000
    with pytest.raises(SystemExit) as exc:
        check_cli.parse_args(["--dps", str(MAX_DPS + 1)])
    assert exc.value.code == 2


@needs_sqk
def test_bench_help(tmp_path):
    proc = sqk("bench", "--help", cwd=tmp_path)
    assert_ok(proc)
    assert proc.stdout.startswith("usage: sqk bench")
    assert "--quick" in proc.stdout and "--json" in proc.stdout and "--quiet" in proc.stdout
    assert list(tmp_path.iterdir()) == []


@needs_sqk
@pytest.mark.slow
def test_bench_quick_writes_only_when_asked(tmp_path):
    proc = sqk("bench", "--quick", "--quiet", cwd=tmp_path)
    assert_ok(proc)
    assert "float64 vector" in proc.stdout
    assert list(tmp_path.iterdir()) == []  # no sqk-bench.json without --json
    out = tmp_path / "b.json"
    proc = sqk("bench", "--quick", "--quiet", "--json", str(out), cwd=tmp_path)
    assert_ok(proc)
    data = json.loads(out.read_text())
    assert data["quick"] is True and data["loop"]["rows"]


# --- sqk pattern / deploy / design / energy

def _square_corners(doc):
    """The four corners of the spherical square: the panel corners farthest from the centre
    direction (the mean of all corners), in order around it."""
    pts = np.array([c for p in doc["panels"] for c in p["corners"]])
    centre = pts.mean(axis=0)
    centre /= np.linalg.norm(centre)
    pts = np.unique(np.round(pts, 12), axis=0)
    far = pts[np.argsort(pts @ centre)[:4]]
    assert (far @ centre).max() < np.sort(pts @ centre)[4] - 1e-6  # four distinct extremes
    e1 = far[0] - (far[0] @ centre) * centre
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(centre, e1)
    ang = np.arctan2(far @ e2, far @ e1)
    return far[np.argsort(ang)]


def _obj_vertices(text):
    return np.array([[float(v) for v in line.split()[1:]] for line in text.splitlines()
                     if line.startswith("v ")])


@needs_sqk
def test_pattern_writes_every_output(tmp_path):
    proc = sqk("pattern", "--M", "3", "--N", "3", "--side", "pi/3", "--K", "1", "--kb", "0.4",
               "--out", "p.json", "--png", "p.png", "--obj", "p.obj", "--quiet", cwd=tmp_path)
    assert_ok(proc)
    info = json.loads(proc.stdout)
    assert info["command"] == "pattern" and (info["M"], info["N"]) == (3, 3)
    from numeric.exports.export import validate_json

    doc = validate_json((tmp_path / "p.json").read_text())
    assert doc["cos_omega"] is None and len(doc["panels"]) == 9
    # the square of side pi/3 on the unit sphere (eq:supp-sp-BVC): consecutive corners are
    # pi/3 apart along great circles, measured here as arccos of the dot product
    sq = _square_corners(doc)
    for i in range(4):
        assert math.acos(np.clip(sq[i] @ sq[(i + 1) % 4], -1, 1)) == pytest.approx(math.pi / 3,
                                                                                  abs=1e-12)
    # the OBJ holds the same corners as the JSON (4 per panel) and one face per panel
    obj = (tmp_path / "p.obj").read_text()
    verts = _obj_vertices(obj)
    assert np.allclose(verts, [c for p in doc["panels"] for c in p["corners"]], atol=1e-15)
    assert sum(line.startswith("f ") for line in obj.splitlines()) == 9
    assert_png(tmp_path / "p.png")


@needs_sqk
def test_deploy_writes_every_output(tmp_path):
    proc = sqk("deploy", "--M", "3", "--N", "3", "--side", "pi/3", "--kb", "0.4",
               "--cos-omega=0", "--states", "--out", "d.json", "--png", "d.png", "--obj",
               "d.obj", "--quiet", cwd=tmp_path)
    assert_ok(proc)
    info = json.loads(proc.stdout)
    from numeric.exports.export import validate_json

    doc = validate_json((tmp_path / "d.json").read_text())
    assert doc["cos_omega"] == 0.0 == info["cos_omega"]
    assert doc["residual"] == pytest.approx(info["max_gap"], rel=1e-12)
    # README, Fig. 2(b): the uniform 3 x 3 pattern (k = 0.4) is compatible at cos = -1, 1 only
    assert info["compatible_states"] == pytest.approx([-1.0, 1.0], abs=1e-9)
    assert info["max_gap"] > 1e-3  # so cos(omega) = 0 leaves a hinge open
    assert len(_obj_vertices((tmp_path / "d.obj").read_text())) == 36
    assert_png(tmp_path / "d.png")


@needs_sqk
def test_design_out_holds_everything_the_run_found(tmp_path):
    proc = sqk("design", "--M", "3", "--N", "3", "--side", "pi/3", "--kb", "0.4",
               "--cos-omega-star=0", "--states", "--out", "s.json", "--png", "s.png", "--obj",
               "s.obj", "--quiet", cwd=tmp_path)
    assert_ok(proc)
    info = json.loads(proc.stdout)
    from numeric.exports.export import validate_json

    doc = validate_json((tmp_path / "s.json").read_text(), extensions=True)
    for key in ("cos_omega_star", "kb", "kd", "objective", "constraint_residual", "iterations",
                "compatible_states"):
        assert key in doc and doc[key] == info[key], key
    assert doc["cos_omega_star"] == 0.0
    assert np.shape(doc["kb"]) == np.shape(doc["kd"]) == (2, 2)
    # the design is compatible at cos(omega*) = 0: a deployed state there besides -1
    assert min(abs(s) for s in doc["compatible_states"]) < 1e-6
    assert doc["constraint_residual"] < 1e-8
    # objective = sum (k - 0.4)^2 over the kb and kd entries (eq:supp-sp-opt-loop)
    dev = np.concatenate([np.ravel(doc["kb"]), np.ravel(doc["kd"])]) - 0.4
    assert doc["objective"] == pytest.approx(float(dev @ dev), rel=1e-9)
    assert len(_obj_vertices((tmp_path / "s.obj").read_text())) == 36
    assert_png(tmp_path / "s.png")


@needs_sqk
def test_energy_writes_every_output(tmp_path):
    proc = sqk("energy", "--M", "3", "--N", "3", "--side", "pi/3", "--K", "1", "--kb", "0.4",
               "--steps", "4", "--csv", "e.csv", "--json", "e.json", "--png", "e.png",
               "--quiet", cwd=tmp_path)
    assert_ok(proc)
    assert proc.stderr == ""
    import csv

    rows = list(csv.DictReader((tmp_path / "e.csv").read_text().splitlines()))
    xs = [float(r["cos_omega"]) for r in rows]
    assert xs == pytest.approx([-1, -0.5, 0, 0.5, 1], abs=1e-15)
    E = [float(r["energy"]) for r in rows]
    # compatible states (-1 and 1 for this pattern, README Fig. 2(b)) are stress-free;
    # in between the hinges cannot all close, so the energy is positive (SM Sec. VI)
    assert abs(E[0]) < 1e-12 and abs(E[-1]) < 1e-12
    assert min(E[1:-1]) > 1e-6
    doc = json.loads((tmp_path / "e.json").read_text())
    assert [r["cos_omega"] for r in doc["curves"][0]["records"]] == pytest.approx(xs)
    assert_png(tmp_path / "e.png")


@needs_sqk
def test_energy_kb_list_and_M_like_pattern(tmp_path):
    kb = "0.4,0.42,0.44,0.4"
    proc = sqk("energy", "--M", "3", "--N", "3", "--kb", kb, "--steps", "2", "--json", "e.json",
               "--quiet", cwd=tmp_path)
    assert_ok(proc)
    curve = json.loads((tmp_path / "e.json").read_text())["curves"][0]
    pat = sqk("pattern", "--M", "3", "--N", "3", "--side", "pi/3", "--kb", kb, "--out",
              "p.json", "--quiet", cwd=tmp_path)
    assert_ok(pat)
    # row by row, q = 1 first (p = 1..M-1 inside): entry [p-1][q-1]
    assert curve["kb"] == [[0.4, 0.44], [0.42, 0.4]]
    # M parses like pattern's M: an integer written in the grammar is an integer
    for cmd in (["energy", "--steps", "1"], ["pattern", "--N", "3", "--side", "1"]):
        proc = sqk(*cmd, "--M", "2+1", "--quiet", cwd=tmp_path)
        assert_ok(proc)
        proc = sqk(*cmd, "--M", "2.5", cwd=tmp_path)
        assert_error(proc, f"sqk {cmd[0]}", mentions=("--M", "integer"))


@needs_sqk
def test_energy_smallest_pattern_is_2_by_2(tmp_path):
    # M = N = 2 runs (one panel row of slits); M = 1 is rejected with the true minimum
    assert_ok(sqk("energy", "--M", "2", "--N", "2", "--steps", "1", "--quiet", cwd=tmp_path))
    assert_error(sqk("energy", "--M", "1", cwd=tmp_path), "sqk energy", mentions=("[2, 500]",))
    proc = sqk("energy", "--help", cwd=tmp_path)
    assert "panel columns, 2 to 500" in " ".join(proc.stdout.split())


# --- output paths, library errors, vocabulary

_SMALL = {
    "pattern": ["pattern", "--M", "3", "--N", "3", "--side", "pi/3"],
    "deploy": ["deploy", "--M", "3", "--N", "3", "--side", "pi/3", "--cos-omega=0"],
    "design": ["design", "--M", "3", "--N", "3", "--side", "pi/3", "--cos-omega-star=0"],
    "energy": ["energy", "--M", "3", "--N", "3", "--steps", "2"],
    "check": ["check", "--samples", "1", "--dps", "16"],
    "bench": ["bench", "--quick"],
}
_OUTPUTS = [("pattern", "--out"), ("pattern", "--png"), ("pattern", "--obj"),
            ("deploy", "--out"), ("design", "--png"), ("energy", "--csv"), ("energy", "--json"),
            ("energy", "--png"), ("check", "--json"), ("bench", "--json")]


@needs_sqk
@pytest.mark.parametrize("cmd,opt", _OUTPUTS)
def test_unwritable_output_fails_before_the_work(cmd, opt, tmp_path):
    missing = str(tmp_path / "no-such-folder" / "x.out")
    for target, word in ((missing, "does not exist"), (str(tmp_path), "folder")):
        proc = sqk(*_SMALL[cmd], opt, target, cwd=tmp_path)
        assert_error(proc, f"sqk {cmd}", mentions=(opt, word))
        assert proc.stdout == ""  # nothing was computed (results would be printed)
    assert list(tmp_path.iterdir()) == []


@needs_sqk
def test_library_value_error_is_one_line(tmp_path):
    # side*sqrt(K) >= pi/2 has no square (eq:supp-sp-BVC): the library's ValueError
    proc = sqk("pattern", "--M", "3", "--N", "3", "--side", "2", cwd=tmp_path)
    assert_error(proc, "sqk pattern", mentions=("side",))
    # a cut-ratio list of the wrong length for M, N
    proc = sqk("pattern", "--M", "3", "--N", "3", "--side", "1", "--kb", "0.1,0.2", cwd=tmp_path)
    assert_error(proc, "sqk pattern", mentions=("--kb", "4"))
    # empty list items
    assert_error(sqk("energy", "--K", "1,,", cwd=tmp_path), "sqk energy", mentions=("--K",))
    assert_error(sqk(*_SMALL["pattern"], "--kb", "0.4,,", cwd=tmp_path), "sqk pattern",
                 mentions=("--kb",))


@needs_sqk
def test_no_prefix_matching(tmp_path):
    # the README's "--cos-omega=0" for design worked only as a prefix of --cos-omega-star
    proc = sqk(*_SMALL["design"][:-1], "--cos-omega=0", cwd=tmp_path)
    assert_error(proc, "sqk design", mentions=("--cos-omega",))
    proc = sqk("pattern", "--M", "3", "--N", "3", "--si", "pi/3", cwd=tmp_path)
    assert_error(proc, "sqk pattern")


@needs_sqk
def test_every_help_has_description_defaults_and_examples(tmp_path):
    seen = set()
    for cmd in ("pattern", "deploy", "design", "energy", "check", "bench"):
        proc = sqk(cmd, "--help", cwd=tmp_path)
        assert_ok(proc)
        text = proc.stdout
        assert text.startswith(f"usage: sqk {cmd}")
        description = text.split("\n\n")[1]
        assert description not in seen  # each command its own description
        seen.add(description)
        assert "``" not in text and ":mod:" not in text  # plain text, no RST markup
        assert f"examples:\n  sqk {cmd} " in text
        if cmd != "bench":
            assert "(default:" in text
    assert list(tmp_path.iterdir()) == []


def test_every_help_example_parses(tmp_path, monkeypatch):
    """The example lines of each --help are accepted by that command's parser."""
    import shlex

    from numeric.tools import bench_cli, check_cli, energy_cli, pattern_cli

    monkeypatch.chdir(tmp_path)
    parsers = {cmd: pattern_cli.build_parser(cmd) for cmd in pattern_cli.COMMANDS}
    parsers.update(energy=energy_cli.build_parser(), check=check_cli.build_parser(),
                   bench=bench_cli.build_parser())
    for cmd, parser in parsers.items():
        lines = parser.epilog.splitlines()[1:]
        assert lines, cmd
        for line in lines:
            argv = shlex.split(line)
            assert argv[:2] == ["sqk", cmd], line
            parser.parse_args(argv[2:])
    assert list(tmp_path.iterdir()) == []


@needs_sqk
def test_quiet_keeps_stderr_empty_and_stdout_results_only(tmp_path):
    proc = sqk(*_SMALL["design"], "--quiet", cwd=tmp_path)
    assert_ok(proc)
    assert proc.stderr == ""
    json.loads(proc.stdout)  # stdout is exactly the result


# --- the dispatcher in-process: ValueError -> one line, other exceptions are bugs

def _fake_command(monkeypatch, exc):
    import types

    from numeric.tools import cli

    mod = types.ModuleType("tests_fake_sqk_command")

    def main(argv, prog):
        raise exc

    mod.main = main
    monkeypatch.setitem(sys.modules, mod.__name__, mod)
    monkeypatch.setitem(cli.COMMANDS, "fake", (mod.__name__, "a fake command"))
    return cli


def test_dispatch_turns_value_error_into_one_line(monkeypatch, capsys):
    cli = _fake_command(monkeypatch, ValueError("bad\ninput"))
    assert cli.main(["fake"]) == 2
    assert capsys.readouterr().err == "sqk fake: error: bad input\n"


def test_dispatch_keeps_the_traceback_of_a_bug(monkeypatch):
    cli = _fake_command(monkeypatch, ZeroDivisionError("a bug"))
    with pytest.raises(ZeroDivisionError):
        cli.main(["fake"])


# --- the argument types in-process

def test_integer_real_and_list_types():
    import argparse

    from numeric.tools.args import integer, real, real_list

    conv = integer(2, 500)
    assert conv("5") == 5 and conv("2**3") == 8 and conv("3.0") == 3
    for bad in ("5.5", "abc", "nan", "inf", "1e400", "", "1,2", "501", "1",
                "__import__('os').system('touch PWNED')"):
        with pytest.raises(argparse.ArgumentTypeError):
            conv(bad)
    assert real()("pi/3") == pytest.approx(math.pi / 3, rel=1e-15)
    assert real()("1/sqrt(2)") == pytest.approx(math.sqrt(0.5), rel=1e-15)
    assert real_list(0, 1, True, True)("0.4, 1/2") == [0.4, 0.5]
    for bad in ("1,,", ",", "", "0.4,,0.5", "0", "1", "nan", "x"):
        with pytest.raises(argparse.ArgumentTypeError):
            real_list(0, 1, True, True)(bad)
    with pytest.raises(argparse.ArgumentTypeError):
        real(-1, 1)("1.0000001")


@settings(max_examples=60, deadline=None)
@given(st.text(max_size=40))
def test_types_accept_or_reject_any_text(text):
    """Any text is a value or an ArgumentTypeError; nothing else escapes."""
    import argparse

    from numeric.tools.args import dps, integer, real, real_list

    for conv in (integer(), dps, real(), real_list()):
        try:
            v = conv(text)
        except argparse.ArgumentTypeError:
            continue
        assert all(math.isfinite(x) for x in (v if isinstance(v, list) else [v]))


# --- bad values to every option of every command (property test)

MARKER = "PWNED"
BAD_VALUES = ["", " ", "abc", "nan", "inf", "-inf", "1e999", "10**400", "9" * 30, "1e308",
              "-1", "-0.5", "0", "5.5", "1,,", ",", "1,2,3", "pi/0", "sqrt(-1)", "1" * 300,
              f"__import__('os').system('touch {MARKER}')", "().__class__", "lambda: 1",
              f"0.5; touch {MARKER}", f"$(touch {MARKER})", "x" * 5000]
BAD_PATHS = ["", ".", "no-such-folder/x.out", "/"]

#: command -> (small valid arguments, options taking a number, output options, flags)
OPTIONS = {
    "pattern": (_SMALL["pattern"], ["--M", "--N", "--side", "--K", "--kb", "--kd", "--dps",
                                    "--view"], ["--out", "--png", "--obj"], ["--states"]),
    "deploy": (_SMALL["deploy"], ["--M", "--side", "--kb", "--cos-omega"], ["--out", "--png"],
               ["--states"]),
    "design": (_SMALL["design"], ["--N", "--K", "--kd", "--cos-omega-star"], ["--obj"], []),
    "energy": (_SMALL["energy"], ["--M", "--N", "--side", "--K", "--kb", "--kd", "--design",
                                  "--steps", "--model", "--dps"], ["--csv", "--json", "--png"],
               ["--quiet"]),
    "check": (_SMALL["check"], ["--dps", "--samples", "--seed", "--min-digits"], ["--json"],
              ["--quiet"]),
    "bench": (["bench", "--quick"], [], ["--json"], ["--quick"]),
    "prove": (["prove", "--list"], [], [], ["--json", "--no-times", "--list"]),
}


def _cases():
    cmds = sorted(OPTIONS)

    @st.composite
    def case(draw):
        cmd = draw(st.sampled_from(cmds))
        base, numbers, outputs, flags = OPTIONS[cmd]
        kinds = [k for k, opts in (("number", numbers), ("output", outputs), ("flag", flags),
                                   ("positional", ["LEMMA"] if cmd == "prove" else []))
                 if opts]
        kind = draw(st.sampled_from(kinds))
        if kind == "number":
            opt = draw(st.sampled_from(numbers))
            return cmd, base + [f"{opt}={draw(st.sampled_from(BAD_VALUES))}"]
        if kind == "output":
            opt = draw(st.sampled_from(outputs))
            return cmd, base + [f"{opt}={draw(st.sampled_from(BAD_PATHS))}"]
        if kind == "flag":
            opt = draw(st.sampled_from(flags))
            return cmd, base + [f"{opt}={draw(st.sampled_from(BAD_VALUES[:8]))}"]
        return cmd, ["prove", draw(st.sampled_from(BAD_VALUES))]
    return case()


def _check_case(cmd, argv, tmp):
    if cmd == "prove" and argv[-1] == "":
        argv = argv[:-1] + ["--list"]  # an empty lemma name is no argument at all
    proc = sqk(*argv, cwd=tmp)
    assert "Traceback" not in proc.stderr, (argv, proc.stderr[-3000:])
    if proc.returncode == 0:
        assert proc.stdout.strip(), argv  # a valid result
    else:
        lines = [line for line in proc.stderr.splitlines() if line.strip()]
        assert lines and lines[-1].startswith(f"sqk {cmd}: error: "), (argv, proc.stderr)
    assert list(Path(tmp).iterdir()) == [], (argv, list(Path(tmp).iterdir()))
    assert not (ROOT / MARKER).exists() and not (Path.cwd() / MARKER).exists()


def _property(cmd_argv):
    import tempfile

    cmd, argv = cmd_argv
    with tempfile.TemporaryDirectory() as tmp:
        _check_case(cmd, argv, tmp)


@needs_sqk
@settings(max_examples=20, deadline=None)
@given(_cases())
def test_bad_values_fail_cleanly(cmd_argv):
    _property(cmd_argv)


@needs_sqk
@pytest.mark.slow
@settings(max_examples=400, deadline=None)
@given(_cases())
def test_bad_values_fail_cleanly_many(cmd_argv):
    _property(cmd_argv)
