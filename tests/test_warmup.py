"""`ateks run` knows when numba's cache lacks the sensor kernels (a first run compiles them)."""

import os
import subprocess
import sys

from ateks.files.resources import REPO_ROOT

SCRIPT = """
import numpy as np
from ateks.cli.warmup import run_will_compile, uncached_kernels
before, first = uncached_kernels(), run_will_compile()
from ateks.sim import kinect
kinect._row_offsets(np.zeros(3, np.int64))  # compiles one small kernel into the cache
after = uncached_kernels()
print(len(before), "ateks.sim.kinect._render_serial" in before, "ateks.sim.kinect._row_offsets" in after,
      first)
"""


def test_an_empty_numba_cache_lists_every_kernel_and_a_compiled_one_leaves_the_list(tmp_path):
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path), "PYTHONPATH": str(REPO_ROOT)}
    done = subprocess.run([sys.executable, "-c", SCRIPT], env=env, capture_output=True, text=True,
                          cwd=tmp_path, check=False)  # fmt: skip
    assert done.returncode == 0, done.stderr
    count, render_listed, compiled_listed, first = done.stdout.split()
    assert int(count) >= 8 and render_listed == "True" and compiled_listed == "False" and first == "True"


WARM_SCRIPT = """
import numpy as np
from ateks.geometry import Pose2D
from ateks.files.resources import WORLDS
from ateks.sim.kinect import Kinect, KinectSpec
from ateks.sim.obstacles import compile_obstacles
from ateks.sim.world import load_world
from ateks.cli.warmup import run_will_compile, uncached_kernels
world = compile_obstacles(load_world(WORLDS / "teknopark" / "world.yaml"))
Kinect(KinectSpec(width=16, height=12), world, np.random.default_rng(0)).render(Pose2D(2.0, 2.0, 0.0))
print(run_will_compile(), "ateks.sim.kinect._render_parallel" in uncached_kernels())
"""


def test_a_cache_that_served_a_frame_does_not_announce_compiling_though_kernels_are_left(tmp_path):
    """A one-thread run never calls the threaded kernels, so they stay uncompiled: the compile
    message is for a first run (it used to show on every run for them)."""
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path), "PYTHONPATH": str(REPO_ROOT)}
    done = subprocess.run([sys.executable, "-c", WARM_SCRIPT], env=env, capture_output=True,
                          text=True, cwd=tmp_path, check=False)  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == ["False", "True"]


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
    from ateks.cli.warmup import KERNEL_MODULES

    cached = {".".join(path.relative_to(REPO_ROOT).with_suffix("").parts)
              for path in (REPO_ROOT / "ateks").rglob("*.py") if "njit(cache=True" in path.read_text()}
    assert cached == set(KERNEL_MODULES)
