"""The whole proof run: deterministic output (golden transcript) and the required final statuses.

The transcript ``tests/proofs/golden/proofs.txt`` is ``python -m proofs --no-times`` with a first line
naming the SymPy and mpmath versions it was made with.  With the same versions the output must
match it byte for byte; with other versions (whose printers may order terms differently) the
run must at least be reproducible: a second run in a fresh process gives the same text.
Regenerate after changing a proof with::

    python -m tests.proofs.test_golden
"""
import json
import subprocess
import sys
from pathlib import Path

import mpmath
import pytest
import sympy

ROOT = Path(__file__).resolve().parents[2]
GOLDEN = Path(__file__).resolve().parent / "golden" / "proofs.txt"
HEADER = f"# python -m proofs --no-times (sympy {sympy.__version__}, mpmath {mpmath.__version__})\n"

#: final step ids required by the issues, each must be proved
FINAL = ("convexity.spherical", "mobius.loop", "convexity.planar", "spring.taylor")


def _run(*args):
    out = subprocess.run([sys.executable, "-m", "proofs", *args], cwd=ROOT, capture_output=True,
                         text=True, timeout=600)
    assert out.returncode == 0, out.stdout[-3000:] + out.stderr[-3000:]
    return out.stdout


@pytest.fixture(scope="module")
def transcript():
    return _run("--no-times")


def test_transcript_matches_golden(transcript):
    golden = GOLDEN.read_text()
    head, _, body = golden.partition("\n")
    if head + "\n" != HEADER:
        # other library versions: require reproducibility instead of the stored bytes
        assert _run("--no-times") == transcript
        pytest.skip(f"golden made with {head!r}; checked reproducibility instead")
    if body != transcript:
        import difflib
        diff = "".join(list(difflib.unified_diff(body.splitlines(True), transcript.splitlines(True),
                                                 "golden", "now"))[:80])
        pytest.fail("proof output differs from tests/proofs/golden/proofs.txt "
                    "(regenerate with `python -m tests.proofs.test_golden` if intended):\n" + diff)


def test_final_steps_proved_and_chain_honest():
    steps = json.loads(_run("--json"))
    fields = {"id", "equation", "claim", "method", "status", "seconds"}
    assert all(fields <= set(s) for s in steps)
    ids = [s["id"] for s in steps]
    assert len(ids) == len(set(ids)), "step ids must be unique"
    status = {s["id"]: s["status"] for s in steps}
    for final in FINAL:
        assert status.get(final) == "proved", (final, status.get(final))
    # every step a conclusion rests on (its cites, transitively) is proved or a proved erratum
    cites = {s["id"]: s["cites"] for s in steps}
    below, stack = set(), list(FINAL)
    while stack:
        for c in cites[stack.pop()]:
            if c not in below:
                below.add(c)
                stack.append(c)
    assert {"slit.cos1", "slit.cos2"} <= below
    weak = [(i, status[i]) for i in sorted(below) if status[i] not in ("proved", "erratum")]
    assert not weak, weak
    # steps that are only argued are named, and no conclusion rests on them
    assert all(s["own_status"] != "argued" or s["id"] not in below for s in steps)
    assert "failed" not in status.values()
    # checked steps must say how much evidence they rest on
    for s in steps:
        if s["status"] == "checked":
            assert any(ch.isdigit() for ch in s["method"]), s


if __name__ == "__main__":
    GOLDEN.write_text(HEADER + _run("--no-times"))
    print(f"wrote {GOLDEN}")
