"""``python -m numeric.figures.make_figures`` from the installed package (not the checkout).

The command runs in a fresh process whose working directory is a temporary folder outside
the source tree, with ``PYTHONPATH`` unset, so ``numeric`` is imported from the installed
distribution; the figures must land in ``--out``.
"""
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"  # PNG specification, section 5.2 (file signature)
FILES = ("loop_fig2d.png", "pattern_5x5.png", "deploy_5x5_cos0.png", "energy_fig3a.png",
         "combined_3x3.png", "hysteresis_12x12.png")


def _run(*args, cwd):
    env = dict(os.environ)
    env.pop("PYTHONPATH", None)
    env["MPLBACKEND"] = "Agg"
    return subprocess.run([sys.executable, "-m", "numeric.figures.make_figures", *args],
                          cwd=cwd, env=env, capture_output=True, text=True, timeout=300)


@pytest.fixture
def outside(tmp_path):
    """A temporary working folder outside the checkout; skips if the package is not
    installed (then ``numeric`` cannot be imported from there)."""
    assert ROOT not in tmp_path.parents  # really outside the checkout
    env = dict(os.environ)
    env.pop("PYTHONPATH", None)
    proc = subprocess.run([sys.executable, "-c", "import numeric.figures.make_figures"],
                          cwd=tmp_path, env=env, capture_output=True, text=True, timeout=60)
    if proc.returncode != 0:
        pytest.skip("the sqk package is not installed (pip install -e .): "
                    + proc.stderr.strip()[-200:])
    return tmp_path


def _assert_png(path):
    data = path.read_bytes()
    assert len(data) > len(PNG_MAGIC) and data.startswith(PNG_MAGIC), path


def test_loop_figure_only(outside):
    out = outside / "figs"
    proc = _run("--out", str(out), "--only", "loop", cwd=outside)
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert sorted(p.name for p in out.iterdir()) == ["loop_fig2d.png"]
    _assert_png(out / "loop_fig2d.png")
    assert sorted(p.name for p in outside.iterdir()) == ["figs"]  # nothing else written


def test_all_four_figures(outside):
    out = outside / "figs"
    proc = _run("--out", str(out), cwd=outside)
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert "Traceback" not in proc.stderr
    assert sorted(p.name for p in out.iterdir()) == sorted(FILES)
    for name in FILES:
        _assert_png(out / name)
    assert sorted(p.name for p in outside.iterdir()) == ["figs"]


def test_bad_out_is_one_line(outside):
    f = outside / "a-file"
    f.write_text("x")
    for target in (f, outside / "missing" / "deeper"):
        proc = _run("--out", str(target), "--only", "loop", cwd=outside)
        assert proc.returncode == 2
        lines = proc.stderr.strip().splitlines()
        assert len(lines) == 1 and "error" in lines[0] and "Traceback" not in proc.stderr
