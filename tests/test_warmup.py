"""`ateks run` knows when numba's cache lacks the sensor kernels (a first run compiles them)."""

import os
import subprocess
import sys

from ateks.resources import REPO_ROOT

SCRIPT = """
import numpy as np
from ateks.warmup import uncached_kernels
before = uncached_kernels()
from ateks.sim import kinect
kinect._row_offsets(np.zeros(3, np.int64))  # compiles one small kernel into the cache
after = uncached_kernels()
print(len(before), "ateks.sim.kinect._render_serial" in before, "ateks.sim.kinect._row_offsets" in after)
"""


def test_an_empty_numba_cache_lists_every_kernel_and_a_compiled_one_leaves_the_list(tmp_path):
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path), "PYTHONPATH": str(REPO_ROOT)}
    done = subprocess.run([sys.executable, "-c", SCRIPT], env=env, capture_output=True, text=True,
                          cwd=tmp_path, check=False)  # fmt: skip
    assert done.returncode == 0, done.stderr
    count, render_listed, compiled_listed = done.stdout.split()
    assert int(count) >= 8 and render_listed == "True" and compiled_listed == "False"


def test_a_run_without_recording_or_figures_imports_neither_rerun_nor_matplotlib():
    """Sweep workers start without the recording and plotting stacks
    (about a second of imports): they load when a run asks for them."""
    script = ("import sys, ateks.scenario, ateks.session, ateks.sweep.fly\n"
              "print(sorted(m for m in ('rerun', 'matplotlib') if m in sys.modules))")  # fmt: skip
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                          cwd=REPO_ROOT, check=False)  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "[]"


def test_the_warm_up_check_looks_at_every_module_with_cached_kernels():
    """A module whose kernels it skipped would compile silently on a first run."""
    from ateks.warmup import KERNEL_MODULES

    cached = {".".join(path.relative_to(REPO_ROOT).with_suffix("").parts)
              for path in (REPO_ROOT / "ateks").rglob("*.py") if "njit(cache=True" in path.read_text()}
    assert cached == set(KERNEL_MODULES)
