"""Private copies of the checkout, one per worker, where a mutant is written and tested."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

#: pytest's exit codes: 0 all passed, 1 some failed, 2 interrupted (a collection error: the
#: mutant does not import), 4 usage error (also: a named test whose module no longer imports),
#: 5 no tests collected.
PASSED, FAILED, INTERRUPTED, USAGE = 0, 1, 2, 4


@dataclass(frozen=True)
class TestRun:
    code: int | None  # None: timed out
    seconds: float
    failed: tuple[str, ...]
    stdout: str = ""


class Workspace:
    """A copy of the files git tracks (as they are now, edits included) with its own numba cache."""

    def __init__(self, root: Path, parent: Path):
        self.root = Path(tempfile.mkdtemp(prefix="ws-", dir=parent))
        tracked = subprocess.run(["git", "ls-files", "-co", "--exclude-standard"], cwd=root,
                                 check=True, capture_output=True, text=True).stdout.split()  # fmt: skip
        for name in tracked:
            source = root / name
            if source.is_file():
                target = self.root / name
                target.parent.mkdir(parents=True, exist_ok=True)
                shutil.copy2(source, target)
        self.env = {**os.environ, "PYTHONPATH": str(self.root), "PYTHONDONTWRITEBYTECODE": "1",
                    "NUMBA_CACHE_DIR": str(self.root / ".numba"), "NUMBA_NUM_THREADS": "1",
                    "OMP_NUM_THREADS": "1"}  # fmt: skip

    def pytest(self, tests: list[str], *, first_failure: bool, timeout: float,
               options: tuple[str, ...] = (), env: dict[str, str] | None = None) -> TestRun:  # fmt: skip
        """Run ``tests`` here; the failed test ids come from pytest's short summary."""
        command = [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "--tb=no",
                   "-rf", "-n", "0", "--dist", "no", *(["-x"] if first_failure else []), *options, *tests]  # fmt: skip
        began = time.perf_counter()
        try:
            done = subprocess.run(command, cwd=self.root, env={**self.env, **(env or {})},
                                  capture_output=True, text=True, timeout=timeout)  # fmt: skip
        except subprocess.TimeoutExpired:
            return TestRun(None, time.perf_counter() - began, ())
        failed = tuple(line.split()[1] for line in done.stdout.splitlines()
                       if line.startswith("FAILED "))  # fmt: skip
        return TestRun(done.returncode, time.perf_counter() - began, failed, done.stdout + done.stderr)

    def patched(self, path: str, text: str) -> _Patch:
        return _Patch(self.root / path, text)


class _Patch:
    """Writes ``text`` over a file for the duration of a with-block, then puts the original back."""

    def __init__(self, path: Path, text: str):
        self.path, self.text = path, text

    def __enter__(self) -> None:
        self.original = self.path.read_text()
        self.path.write_text(self.text)

    def __exit__(self, *_) -> None:
        self.path.write_text(self.original)
