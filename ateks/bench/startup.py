"""How long a run takes to start flying, and what compiling the kernels costs a first run: each
measured in a fresh interpreter, as a user's ``ateks run`` meets them."""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time

#: A fresh interpreter that loads Scenario 1 at 160x120, says ``flying`` at its first tick and
#: stops there (``--to-end``: flies it to the end, then says ``done``).
_CHILD = """
import sys
from ateks.files.resources import DEFAULT_WORLD
from ateks.scenario import load_scenario
from ateks.session import run_scenario
flying = []
def tick(record):
    if not flying:
        flying.append(True)
        print("flying", flush=True)
to_end = "--to-end" in sys.argv
run_scenario(load_scenario(DEFAULT_WORLD.with_name("scenario1.yaml")), kinect=(160, 120), progress=tick,
             stop_request=None if to_end else (lambda: "bench" if flying else None))
print("done", flush=True)
"""


def _seconds_until(line: str, *args: str, env: dict[str, str] | None = None) -> float:
    """Wall time from starting the child until it prints ``line`` (it runs on to its end)."""
    start, said_at = time.perf_counter(), None
    child = subprocess.Popen([sys.executable, "-c", _CHILD, *args], stdout=subprocess.PIPE, text=True,
                             env={**os.environ, **(env or {})})  # fmt: skip
    for said in child.stdout:
        if said.strip() == line and said_at is None:
            said_at = time.perf_counter() - start
    if child.wait() != 0 or said_at is None:
        raise RuntimeError(f"the benchmark's child process ended with {child.returncode} before it said {line!r}")
    return said_at


def startup_seconds(repeats: int = 3) -> float:
    """``startup_s``: from a fresh interpreter to the first tick of Scenario 1 on a warm kernel
    cache (the least of ``repeats``: start-up has no noise that helps)."""
    _seconds_until("flying")  # the cache is warm from here on
    return min(_seconds_until("flying") for _ in range(repeats))


def first_run_compile_seconds() -> float:
    """``first_run_compile_s``: what an empty kernel cache (numba's, in a temporary folder) adds to
    flying Scenario 1 at 160x120 to its end, over the same run on a warm cache."""
    warm = _seconds_until("done", "--to-end")
    with tempfile.TemporaryDirectory(prefix="ateks-numba-") as cache:
        cold = _seconds_until("done", "--to-end", env={"NUMBA_CACHE_DIR": cache})
    return cold - warm
