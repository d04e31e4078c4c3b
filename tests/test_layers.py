"""The package's shape: imports go one way, down the layers; modules stay small; no text is
ever evaluated.

The layer ranks are the map of the README's "How the code is organised".  Every ``import``
statement of every module is read with :mod:`ast` (also those inside functions, which run
lazily), so a cycle through a lazy import is found too.
"""
import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("numeric", "sqk_symbolic", "proofs")

#: layer rank of each package prefix (the longest matching prefix wins)
RANKS = {
    "numeric.input": 0,
    "numeric.exports": 0,
    "numeric.slits": 1,
    "sqk_symbolic": 1,
    "numeric.patterns": 2,
    "proofs": 3,
    "numeric.tools": 3,
    "numeric.figures": 4,
    "numeric": 5,          # the package's own __init__: re-exports only
}
MAX_LINES = 600


def _modules():
    mods = {}
    for pkg in PACKAGES:
        for path in sorted((ROOT / pkg).rglob("*.py")):
            rel = path.relative_to(ROOT).with_suffix("")
            parts = list(rel.parts)
            if parts[-1] == "__init__":
                parts = parts[:-1]
            mods[".".join(parts)] = path
    return mods


MODULES = _modules()


def _rank(module):
    best = max((p for p in RANKS if module == p or module.startswith(p + ".")), key=len,
               default=None)
    return None if best is None else RANKS[best]


def _imports(module, path):
    """Package modules imported by ``module`` (absolute names), with line numbers."""
    tree = ast.parse(path.read_text(), str(path))
    is_pkg = path.name == "__init__.py"
    base = module.split(".") if is_pkg else module.split(".")[:-1]
    out = []
    for node in ast.walk(tree):
        names = []
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                anchor = base[:len(base) - node.level + 1]
                prefix = ".".join(anchor + ([node.module] if node.module else []))
            else:
                prefix = node.module or ""
            names = [prefix] + [f"{prefix}.{a.name}" for a in node.names]
        elif (isinstance(node, ast.Call) and getattr(node.func, "attr", None) == "import_module"
              and node.args and isinstance(node.args[0], ast.Constant)
              and isinstance(node.args[0].value, str)):
            names = [node.args[0].value]
        for name in names:
            if name in MODULES and name != module:
                out.append((name, node.lineno))
    # "from numeric.slits import slit" names both the package and the module; keep the module
    return sorted(set(out))


GRAPH = {m: _imports(m, p) for m, p in MODULES.items()}


def test_graph_is_not_empty():
    # guards the walker itself: the facade imports the slit layer, the CLI imports the proofs
    assert ("numeric.input.precision" in {m for m, _ in GRAPH["numeric.slits.slit"]})
    assert len(MODULES) > 30


def test_imports_go_down_the_layers():
    bad = []
    for mod, deps in GRAPH.items():
        r = _rank(mod)
        for dep, line in deps:
            rd = _rank(dep)
            if r is None or rd is None or rd > r:
                bad.append(f"{MODULES[mod].relative_to(ROOT)}:{line} imports {dep} "
                           f"(layer {rd} above {r})")
    assert not bad, "upward imports:\n" + "\n".join(bad)


def test_no_import_cycle():
    # package __init__ modules are skipped as targets: importing a subpackage runs its
    # __init__, but the package docstrings import nothing, and numeric/__init__ is lazy
    graph = {m: [d for d, _ in deps if not MODULES[d].name == "__init__.py"]
             for m, deps in GRAPH.items()}
    state, stack, cycles = {}, [], []

    def visit(m):
        state[m] = 1
        stack.append(m)
        for d in graph.get(m, ()):
            if state.get(d) == 1:
                cycles.append(" -> ".join(stack[stack.index(d):] + [d]))
            elif d not in state:
                visit(d)
        stack.pop()
        state[m] = 2

    for m in sorted(graph):
        if m not in state:
            visit(m)
    assert not cycles, "import cycles:\n" + "\n".join(cycles)


def test_the_walker_sees_lazy_imports():
    # negative control: an import inside a function body is an edge of the graph
    assert any(d == "numeric.patterns.energy" for d, _ in GRAPH["numeric.tools.energy_cli"])


@pytest.mark.parametrize("module", sorted(MODULES))
def test_module_size(module):
    n = len(MODULES[module].read_text().splitlines())
    assert n <= MAX_LINES, f"{MODULES[module].relative_to(ROOT)} has {n} lines (at most {MAX_LINES})"


BUILTINS = ("eval", "exec", "compile", "__import__")
SYMPY_MODULES = ("sp", "sympy")


def _text_evaluations(source, label):
    """Calls that can evaluate text: the builtins eval/exec/compile/__import__, SymPy's
    sympify/S/parse_expr in any spelling (``sp.S``, ``sympy.sympify``, ``from sympy import S``)."""
    tree = ast.parse(source, label)
    from_sympy = {a.asname or a.name for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)
                  and (n.module or "").split(".")[0] == "sympy" for a in n.names}
    hits = []
    for node in ast.walk(tree):
        if not isinstance(node, ast.Call):
            continue
        f = node.func
        if isinstance(f, ast.Name):
            bad = f.id in BUILTINS or f.id in ("sympify", "parse_expr") or (
                f.id == "S" and "S" in from_sympy)
            name = f.id
        elif isinstance(f, ast.Attribute):
            owner = f.value.id if isinstance(f.value, ast.Name) else None
            bad = (owner in SYMPY_MODULES and f.attr in ("S", "sympify", "parse_expr")) or (
                owner == "builtins" and f.attr in BUILTINS)
            name = f"{owner}.{f.attr}"
        else:
            continue
        if bad:
            hits.append(f"{label}:{node.lineno}: {name}(...)")
    return hits


def test_nothing_evaluates_text():
    hits = [h for p in MODULES.values()
            for h in _text_evaluations(p.read_text(), str(p.relative_to(ROOT)))]
    assert not hits, "calls that can evaluate text:\n" + "\n".join(hits)


def test_the_text_evaluation_scan_finds_each_form():
    # negative control: every spelling is reported, a local helper named S is not
    probe = ("import sympy as sp\nfrom sympy import S\nimport builtins\n"
             "a = sp.sympify(t)\nb = eval(t)\nc = S(t)\nd = sp.S(t)\ne = builtins.exec(t)\n"
             "f = sympy.parse_expr(t)\n")
    assert len(_text_evaluations(probe, "probe")) == 6
    assert _text_evaluations("S = math.sin\nx = S(1)\nimport re\nre.compile('a')\n", "ok") == []


def test_commands_dispatch_down_the_layers():
    # the sqk dispatcher imports its commands by name (not an import statement): each command
    # module is in the layer of the tools or below, and exists
    from numeric.tools.cli import COMMANDS

    rank = _rank("numeric.tools.cli")
    for name, (module, _help) in COMMANDS.items():
        assert module in MODULES, f"sqk {name}: no module {module}"
        assert _rank(module) <= rank, f"sqk {name}: {module} is above the tools layer"


def test_repository_top_level_holds_only_the_layout():
    """The design card's top level: no stray files (e.g. outputs of a test run) committed
    beside the package folders."""
    import shutil
    import subprocess

    root = Path(__file__).resolve().parents[1]
    if shutil.which("git") is None or not (root / ".git").exists():
        pytest.skip("not a git checkout")
    names = subprocess.run(["git", "ls-files"], cwd=root, capture_output=True, text=True,
                           check=True).stdout.splitlines()
    top = {n.split("/")[0] for n in names}
    allowed = {".ci", ".gitignore", "ERRATA.md", "README.md", "pyproject.toml", "numeric",
               "sqk_symbolic", "proofs", "tests"}
    assert top <= allowed, sorted(top - allowed)
