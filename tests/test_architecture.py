"""The package's layout holds (docs/architecture.md): no import circles among ateks' modules,
every import of an ateks name resolves, the top level keeps to the core, no file grows past a
reader's page count, and the old names of moved modules still import."""

from __future__ import annotations

import ast
import importlib
import warnings
from pathlib import Path

import pytest

from ateks import MOVED_MODULES
from ateks.files.resources import REPO_ROOT
from tests.imports import import_circles, import_graph, module_files

PACKAGE = REPO_ROOT / "ateks"

#: The modules directly under ateks/ (docs/architecture.md says why each is there).
TOP_LEVEL = {"behavior", "faults", "geometry", "mission", "overrides", "plan", "plant", "profiles",
             "readings", "runner", "scenario", "session"}  # fmt: skip


def test_no_module_of_ateks_imports_itself_round_a_circle():
    circles = import_circles(import_graph(PACKAGE))
    assert circles == [], "import circles (a result type or protocol belongs below both users):\n" + \
        "\n".join(" -> ".join(circle) for circle in circles)  # fmt: skip


def test_the_circle_finder_sees_a_circle_through_a_type_checking_import_and_a_package(tmp_path):
    package = tmp_path / "pkg"
    (package / "sub").mkdir(parents=True)
    (package / "__init__.py").write_text("")
    (package / "sub" / "__init__.py").write_text("from pkg.sub.inner import X\n")
    (package / "sub" / "inner.py").write_text("X = 1\n")
    (package / "a.py").write_text("from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n"
                                  "    from pkg.b import B\n")  # fmt: skip
    (package / "b.py").write_text("def f():\n    from pkg.sub.inner import X\n")
    (package / "c.py").write_text("from . import a\n")
    assert import_circles(import_graph(package)) == []
    (package / "sub" / "inner.py").write_text("from pkg.c import *\nX = 1\n")  # c -> a -> b -> sub
    assert import_circles(import_graph(package)) == [["pkg.a", "pkg.b", "pkg.sub.inner", "pkg.c"]]


def _ateks_imports():
    for path in module_files(PACKAGE).values():
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and node.level == 0 and node.module and \
                    node.module.split(".")[0] == "ateks":  # fmt: skip
                yield path, node


def test_every_import_of_an_ateks_name_resolves_lazy_ones_too():
    """A command's imports run only when it runs: a module that moved must not leave one behind."""
    broken = []
    for path, node in _ateks_imports():
        module = importlib.import_module(node.module)
        for alias in node.names:
            if alias.name != "*" and not hasattr(module, alias.name):
                try:
                    importlib.import_module(f"{node.module}.{alias.name}")
                except ImportError:
                    broken.append(f"{path.relative_to(REPO_ROOT)}:{node.lineno}: "
                                  f"from {node.module} import {alias.name}")  # fmt: skip
    assert broken == []


def test_the_top_level_holds_only_the_core_contracts_and_the_run_loop():
    modules = {path.stem for path in PACKAGE.glob("*.py") if path.stem != "__init__"}
    assert modules == TOP_LEVEL
    architecture = (REPO_ROOT / "docs" / "architecture.md").read_text()
    assert [name for name in sorted(TOP_LEVEL) if f"`{name}`" not in architecture] == []
    packages = sorted(p.name for p in PACKAGE.iterdir() if p.is_dir() and not p.name.startswith("_")
                      and any(p.glob("*.py")))  # fmt: skip
    assert [name for name in packages if f"`{name}/`" not in architecture] == []


def test_only_the_ros_package_imports_rosbags():
    importers = sorted(str(path.relative_to(REPO_ROOT)) for path in module_files(PACKAGE).values()
                       for node in ast.walk(ast.parse(path.read_text()))
                       if isinstance(node, ast.Import | ast.ImportFrom)
                       and any(name.split(".")[0] == "rosbags" for name in _imported(node)))  # fmt: skip
    assert importers and all(path.startswith("ateks/ros/") for path in importers), importers


def _imported(node: ast.Import | ast.ImportFrom) -> list[str]:
    if isinstance(node, ast.ImportFrom):
        return [node.module or ""] if node.level == 0 else []
    return [alias.name for alias in node.names]


@pytest.mark.parametrize("folder", ["ateks", "behaviors"])
def test_no_source_file_is_longer_than_600_lines(folder):
    long = {str(path.relative_to(REPO_ROOT)): count for path in (REPO_ROOT / folder).rglob("*.py")
            if (count := len(path.read_text().splitlines())) > 600}  # fmt: skip
    assert long == {}


@pytest.mark.parametrize("old", sorted(MOVED_MODULES))
def test_a_moved_module_imports_under_its_old_name_as_the_same_module(old):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        module = importlib.import_module(old)
    assert module is importlib.import_module(MOVED_MODULES[old])
    assert any(issubclass(w.category, DeprecationWarning) and MOVED_MODULES[old] in str(w.message)
               for w in caught)  # fmt: skip


def test_a_name_that_never_existed_still_fails_to_import():
    with pytest.raises(ModuleNotFoundError):
        importlib.import_module("ateks.no_such_module")


def test_the_import_graph_reads_relative_imports_and_type_checking_blocks(tmp_path):
    package = tmp_path / "pkg"
    package.mkdir()
    (package / "__init__.py").write_text("")
    (package / "a.py").write_text("from . import b\nfrom .b import thing\n")
    (package / "b.py").write_text("from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n"
                                  "    import pkg.a\nthing = 1\n")  # fmt: skip
    graph = import_graph(package)
    assert graph["pkg.a"] == {"pkg.b"} and graph["pkg.b"] == {"pkg.a"}
    assert import_circles(graph) == [["pkg.a", "pkg.b"]]
    assert Path(module_files(package)["pkg"]).name == "__init__.py"
