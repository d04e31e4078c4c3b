"""Structure of numeric.patterns: every import statement (module level and inside functions)
read from the source with ``ast``; the imports within the package form a DAG, nothing imports
a higher layer, the facade is imported by nobody in the package, and modules stay short."""
import ast
from pathlib import Path

import pytest

import numeric.patterns

PKG = Path(numeric.patterns.__file__).parent
# another engineer's modules (the energy split) are checked for cycles, not for length
MINE = {"__init__", "checks", "design", "errors", "geodesic", "inputs", "kinematics", "layout",
        "pattern", "placement", "progress", "propagation", "solver", "square", "states"}


def _imports(path):
    """Every module named by an import statement of ``path`` (the package uses absolute
    imports only)."""
    tree = ast.parse(path.read_text())
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            assert node.level == 0, f"{path.name}: relative import"
            base = node.module
            out.add(base)
            out.update(f"{base}.{a.name}" for a in node.names)   # from pkg import module
    return out


def _graph():
    mods = {p.stem: p for p in PKG.glob("*.py")}
    g = {}
    for name, path in mods.items():
        deps = set()
        for imp in _imports(path):
            if imp.startswith("numeric.patterns."):
                tail = imp.split(".")[2]
                if tail in mods and tail != name:
                    deps.add(tail)
        g[name] = deps
    return g


def test_no_import_cycle():
    g = _graph()
    state = {}

    def visit(n, stack):
        if state.get(n) == 1:
            raise AssertionError(f"import cycle: {' -> '.join(stack + [n])}")
        if state.get(n) == 2:
            return
        state[n] = 1
        for m in sorted(g[n]):
            visit(m, stack + [n])
        state[n] = 2

    for n in sorted(g):
        visit(n, [])


def test_facade_is_on_top():
    g = _graph()
    for name, deps in g.items():
        assert "pattern" not in deps, f"{name} imports the facade numeric.patterns.pattern"
    assert "pattern" not in g["design"] and "square" not in g["design"]


def test_only_lower_layers():
    for path in PKG.glob("*.py"):
        for imp in _imports(path):
            top = imp.split(".")[:2]
            if top[0] == "numeric" and len(top) > 1:
                assert top[1] in ("input", "exports", "slits", "patterns"), (path.name, imp)
            assert top[0] != "proofs", (path.name, imp)


@pytest.mark.parametrize("name", sorted(MINE))
def test_module_length_and_all(name):
    text = (PKG / f"{name}.py").read_text()
    assert len(text.splitlines()) <= 600
    if name != "__init__":
        assert "__all__" in text


def test_public_import_paths():
    from numeric import Configuration, Tessellation
    from numeric.patterns.design import DesignError, DesignResult, design
    from numeric.patterns.kinematics import deploy
    from numeric.patterns.pattern import Tessellation as T2

    assert Tessellation is T2 and callable(deploy) and callable(design)
    assert issubclass(DesignError, ValueError) and DesignResult and Configuration
