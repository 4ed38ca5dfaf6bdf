"""The parallel numba kernels give the same bits on two threads as on one.

The suite runs each xdist worker with one numba thread (tests/conftest.py), so a race in a
``prange`` loop would not show anywhere else; here each thread count renders Kinect frames along a
path through teknopark and grids them (each frame, and the last three together: a cloud big enough
to be split), in a process of its own. One thread takes the kernels' serial versions
(``_render_serial``, ``_count_cells_serial``), so this also holds them to the parallel ones bit
for bit.
"""

import os
import subprocess
import sys

from ateks.files.resources import REPO_ROOT

FRAMES = """
import hashlib, numpy as np
from ateks.geometry import Pose2D
from ateks.perception.grid import PARALLEL_MIN_POINTS, grid_counts
from ateks.perception.params import PerceptionParams
from ateks.files.resources import DEFAULT_WORLD
from ateks.sim import Simulation, load_world
sim = Simulation(load_world(DEFAULT_WORLD), seed=3)
frame = sim.reset(Pose2D(1.0, 1.0, 0.3))
digest = hashlib.sha256()
recent, split = [], 0
for tick in range(20):
    recent = [*recent[-2:], frame.cloud]
    # three frames together pass PARALLEL_MIN_POINTS, so two threads split them
    for cloud in (frame.cloud, np.concatenate(recent)):
        split += len(cloud) >= PARALLEL_MIN_POINTS
        grid = grid_counts(cloud, PerceptionParams(), sim.kinect.to_robot)
        digest.update(np.ascontiguousarray(grid.counts).tobytes())
        digest.update(np.float64([grid.clearance, grid.ahead]).tobytes())
    digest.update(np.ascontiguousarray(frame.cloud).tobytes())
    frame = sim.step(0.4, 0.2)
print(len(frame.cloud), split, digest.hexdigest())
"""


def frames_digest(threads: int) -> str:
    env = {**os.environ, "NUMBA_NUM_THREADS": str(threads), "PYTHONPATH": str(REPO_ROOT)}
    done = subprocess.run([sys.executable, "-c", FRAMES], env=env, capture_output=True, text=True,
                          cwd=REPO_ROOT, check=False)  # fmt: skip
    assert done.returncode == 0, done.stderr
    return done.stdout.strip()


def test_the_suite_computes_with_one_numba_thread():
    import numba

    assert numba.config.NUMBA_NUM_THREADS == 1


def test_two_threads_render_and_grid_the_same_bits_as_one():
    one, two = frames_digest(1), frames_digest(2)
    assert int(one.split()[0]) > 1000  # the frames saw something
    assert int(one.split()[1]) > 0  # some clouds were big enough to be split over two threads
    assert one == two
