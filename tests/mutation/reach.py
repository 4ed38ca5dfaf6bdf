"""Which tests run each mutated line, and how long each test takes, from one coverage run.

A mutant can only be killed by a test that runs its line, so each mutant runs those tests only,
fastest first (``-x`` stops at the first failure). Lines run at import time (constants, defaults,
class bodies) run every test of the module's test set (any of them may read a constant, as the
docs tests read parameter bounds); a line run while a fixture is set up also runs every test of
that test's file (coverage credits a shared fixture to the first test that asked for it, though
the file's other tests check what it built: a recorded run, say); lines inside numba kernels
(which coverage cannot see) run every test that uses their module. A line no test runs survives
without a run.
"""

from __future__ import annotations

import ast
import re
from collections import defaultdict
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path

#: ``--durations=0`` lines: "1.23s call     tests/x.py::test_y[a]".
_DURATION = re.compile(r"^\s*([\d.]+)s\s+(setup|call|teardown)\s+(\S.*)$")

RCFILE = """\
[run]
relative_files = True
source = ateks, behaviors
patch = subprocess
"""


def durations(pytest_stdout: str) -> dict[str, float]:
    """Seconds per test id (setup + call + teardown) from pytest's ``--durations=0`` report."""
    seconds: dict[str, float] = defaultdict(float)
    for line in pytest_stdout.splitlines():
        found = _DURATION.match(line)
        if found:
            seconds[found[3].strip()] += float(found[1])
    return dict(seconds)


@dataclass
class Reach:
    """Tests by source line, from coverage data with pytest-cov's ``--cov-context=test``."""

    root: Path
    lines: dict[str, dict[int, set[str]]] = field(default_factory=dict)  # path -> line -> test ids
    imported: dict[str, set[int]] = field(default_factory=dict)  # path -> lines run outside tests
    #: path -> line -> test files one of whose tests ran the line while its fixtures were set up
    in_setup: dict[str, dict[int, set[str]]] = field(default_factory=dict)
    seconds: dict[str, float] = field(default_factory=dict)

    def add(self, data_file: Path, pytest_stdout: str) -> None:
        from coverage import CoverageData

        data = CoverageData(basename=str(data_file))
        data.read()
        for measured in data.measured_files():
            relative = _under_root(measured)
            by_line = self.lines.setdefault(relative, defaultdict(set))
            imports = self.imported.setdefault(relative, set())
            in_setup = self.in_setup.setdefault(relative, defaultdict(set))
            for line, contexts in data.contexts_by_lineno(measured).items():
                for context in contexts:
                    if context:
                        test, _, phase = context.partition("|")
                        by_line[line].add(test)
                        if phase == "setup":
                            in_setup[line].add(test.split("::")[0])
                    else:
                        imports.add(line)
        self.seconds.update(durations(pytest_stdout))

    def tests_for(self, path: str, line: int, allowed: set[str]) -> list[str]:
        """Test ids that can kill a mutant at ``path:line``, fastest first; [] when none runs it.

        ``allowed`` are the test files (or folders) the mutant's module is judged by."""
        span = _statement_span(self.root, path, line)
        by_line = self.lines.get(path, {})
        ids = set().union(*(by_line.get(k, set()) for k in span))
        at_import = any(k in self.imported.get(path, set()) for k in span)
        fixture_files = set().union(*(self.in_setup.get(path, {}).get(k, set()) for k in span))
        ids |= {i for i in self.seconds if i.split("::")[0] in fixture_files}
        if at_import:  # run outside any test (at import, or in a subprocess): any test may read it
            ids = set(self.seconds)
        elif not ids and line in _kernel_lines(self.root, path):
            ids = set().union(*by_line.values())
        chosen = [i for i in ids if any(_inside(i, a) for a in allowed)]
        return sorted(chosen, key=lambda i: (self.seconds.get(i, 0.0), i))

    def cost(self, ids: list[str]) -> float:
        return sum(self.seconds.get(i, 0.0) for i in ids)


def _under_root(measured: str) -> str:
    """A measured file's path from its package folder on (so every workspace's paths agree)."""
    parts = Path(measured).parts
    for k, part in enumerate(parts):
        if part in ("ateks", "behaviors"):
            return str(Path(*parts[k:]))
    return measured


def _inside(test_id: str, allowed: str) -> bool:
    file = test_id.split("::")[0]
    return file == allowed or file.startswith(allowed.rstrip("/") + "/")


@cache
def _tree(root: Path, path: str) -> ast.Module:
    return ast.parse((root / path).read_text())


def _statement_span(root: Path, path: str, line: int) -> range:
    """Lines of the innermost statement holding ``line`` (a compound statement's header only)."""
    best: tuple[int, int] | None = None
    for node in ast.walk(_tree(root, path)):
        if not isinstance(node, ast.stmt):
            continue
        first = min([node.lineno] + [d.lineno for d in getattr(node, "decorator_list", [])])
        body = getattr(node, "body", None)
        last = max(node.lineno, body[0].lineno - 1) if body and isinstance(body, list) else node.end_lineno
        if first <= line <= last and (best is None or last - first < best[1] - best[0]):
            best = (first, last)
    return range(best[0], best[1] + 1) if best else range(line, line + 1)


@cache
def _kernel_lines(root: Path, path: str) -> frozenset[int]:
    """Lines inside functions compiled by numba, which coverage never sees run."""
    lines = set()
    for node in ast.walk(_tree(root, path)):
        if isinstance(node, ast.FunctionDef) and any("njit" in ast.unparse(d) for d in node.decorator_list):
            lines.update(range(node.lineno, node.end_lineno + 1))
    return frozenset(lines)
