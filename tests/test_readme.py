"""The README's two commands and its code examples stay true."""
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
README = (ROOT / "README.md").read_text()


def test_readme_opens_with_the_two_commands():
    blocks = re.findall(r"```bash\n(.*?)```", README, re.S)
    assert blocks[0].strip() == "python -m pip install . && python -m proofs"
    assert blocks[1].strip() == "python -m pip install '.[test]' && python -m pytest -q"
    ci = (ROOT / ".ci" / "run").read_text()
    assert blocks[1].strip() in ci  # CI runs exactly the README's test command


def test_python_examples_run(capsys):
    blocks = re.findall(r"```python\n(.*?)```", README, re.S)
    assert len(blocks) >= 3
    for code in blocks:
        exec(compile(code, "README.md", "exec"), {})
    out = capsys.readouterr().out
    assert "[-1.0, 1.0]" in out  # Fig. 2(b): compatible at cos(omega) = +-1 only


def _command_lines():
    """Every ``sqk ...`` and ``python -m ...`` line of the README's code blocks (continuations
    with a trailing backslash joined), except the two opening install commands."""
    lines, blocks, current, lang = [], [], None, None
    for raw in README.splitlines():
        if raw.startswith("```"):
            if current is None:
                current, lang = [], raw[3:].strip()
            else:
                if lang in ("", "bash", "console"):
                    blocks.append("\n".join(current))
                current = None
        elif current is not None:
            current.append(raw)
    for block in blocks:
        text = block.replace("\\\n", " ")
        for line in text.splitlines():
            line = line.strip()
            if line.startswith(("sqk ", "python -m ")) and "pip install" not in line:
                lines.append(line)
    # inline commands of the prose, except usage summaries ([OPTIONAL], LEMMA ..., /)
    for span in re.findall(r"`((?:sqk|python -m) [^`]+)`", README):
        if not re.search(r"[\[\]…]|\.\.\.| / |[A-Z]{3,}", span) and span not in lines:
            lines.append(span)
    return lines


COMMANDS = _command_lines()
#: commands that take more than a few seconds run only with -m slow
SLOW = ("sqk check", "python -m proofs", "sqk prove", "sqk bench", "sqk sweep", "sqk certify",
        "sqk shape --M 6")
#: regenerates the README's own figures in the checkout: tested with an output folder in
#: tests/tools/test_figures.py instead
EXCLUDED = ("python -m numeric.figures.make_figures",
            # checks the file the certify command writes: tests/tools/test_certify.py runs both
            "python -m proofs.certificate")


def test_readme_has_commands():
    assert any(c.startswith("sqk pattern") for c in COMMANDS)
    assert any(c.startswith("sqk energy") for c in COMMANDS)


@pytest.mark.parametrize("command", [
    pytest.param(c, marks=pytest.mark.slow) if c.startswith(SLOW) else c for c in COMMANDS
    if not c.startswith(EXCLUDED)])
def test_readme_command_runs(command, tmp_path):
    """Each command line of the README runs as written, through the installed ``sqk``."""
    exe = shutil.which("sqk")
    if exe is None:
        pytest.skip("the sqk console script is not installed")
    argv = shlex.split(command)
    if argv[0] == "python":
        argv[0] = sys.executable
    proc = subprocess.run(argv, cwd=tmp_path, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, f"{command!r} failed:\n{proc.stderr[-2000:]}"
    assert "Traceback" not in proc.stderr
    for token in argv:  # every output file the command names was written
        if token.endswith((".json", ".png", ".obj", ".csv", ".fold", ".html", ".jsonl", ".tex"))\
                and not token.startswith("-"):
            path = tmp_path / token.split("=")[-1]
            assert path.exists() and path.stat().st_size > 0, f"{command!r} did not write {token}"
