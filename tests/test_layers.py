"""The package's layering, read from its source: numba only in ``adaptleg.compiled``, and the
subpackages' imports without a cycle (every import points down)."""

from __future__ import annotations

import ast
import sys
from pathlib import Path

import pytest

import adaptleg

SOURCE = Path(adaptleg.__file__).parent


def _imports() -> dict[str, set[str]]:
    """Each module (its path under the package) → the modules it imports, anywhere in it."""
    found: dict[str, set[str]] = {}
    for path in sorted(SOURCE.rglob("*.py")):
        names: set[str] = set()
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Import):
                names.update(alias.name for alias in node.names)
            elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                names.add(node.module)
        found[path.relative_to(SOURCE).as_posix()] = names
    return found


def _layer(relative: str) -> str:
    """The subpackage a module is in, or the module for a top-level one."""
    first = relative.split("/")[0]
    return first.removesuffix(".py")


def test_only_the_compiled_package_imports_numba():
    """numba and llvmlite are the machinery's (adaptleg.compiled): laws, plants and loops use it
    by its public names."""
    outside = sorted(
        f"{module}: {name}"
        for module, names in _imports().items()
        if not module.startswith("compiled/")
        for name in names
        if name.split(".")[0] in ("numba", "llvmlite")
    )
    assert outside == []


def test_the_subpackages_import_one_another_without_a_cycle():
    graph: dict[str, set[str]] = {}
    for module, names in _imports().items():
        layer = _layer(module)
        targets = {name.split(".")[1] for name in names
                   if name.startswith("adaptleg.") and len(name.split(".")) > 1}  # fmt: skip
        graph.setdefault(layer, set()).update(targets - {layer})
    # Kahn's algorithm: what is left after removing every layer nothing else needs is a cycle.
    remaining = {layer: set(targets) & set(graph) for layer, targets in graph.items()}
    while True:
        leaves = [layer for layer, targets in remaining.items() if not targets]
        if not leaves:
            break
        for leaf in leaves:
            del remaining[leaf]
        for targets in remaining.values():
            targets.difference_update(leaves)
    assert remaining == {}, f"a cycle among {sorted(remaining)}"


def test_the_cycle_check_finds_a_cycle(monkeypatch):
    """The check above fails on a graph with a cycle (it is not vacuous)."""
    fake = {"a/x.py": {"adaptleg.b"}, "b/y.py": {"adaptleg.a.x"}, "c.py": {"adaptleg.a"}}
    monkeypatch.setattr(sys.modules[__name__], "_imports", lambda: fake)
    with pytest.raises(AssertionError, match="a cycle among"):
        test_the_subpackages_import_one_another_without_a_cycle()
