"""Run the docstring examples of every module (they are documentation and must stay true)."""
import doctest
import importlib
import pkgutil

import pytest

PACKAGES = ("numeric", "sqk_symbolic", "proofs")
SKIP = {"proofs.__main__", "numeric.figures.make_figures"}


def _modules():
    for pkg in PACKAGES:
        mod = importlib.import_module(pkg)
        yield pkg
        for info in pkgutil.walk_packages(mod.__path__, pkg + "."):
            if info.name not in SKIP:
                yield info.name


@pytest.mark.parametrize("name", sorted(_modules()))
def test_doctests(name):
    mod = importlib.import_module(name)
    result = doctest.testmod(mod, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert result.failed == 0, f"{result.failed} doctest failures in {name}"
