import os

# One numba thread per test process: with two xdist workers on two cores, two OpenMP threads each
# spin-wait against each other and the suite takes twice as long (374 s against 178 s).
# tests/sim/test_kernel_threads.py checks that two threads give the same bits as one.
os.environ["NUMBA_NUM_THREADS"] = "1"

from pathlib import Path

import pytest
from hypothesis import settings

from ateks.sim.world import WorldFile

# Property tests draw the same examples on every run, so a failure in CI reproduces on any machine;
# HYPOTHESIS_PROFILE=explore draws fresh ones (and remembers failures in .hypothesis/).
settings.register_profile("fixed", derandomize=True, database=None, print_blob=True)
settings.register_profile("explore", derandomize=False)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "fixed"))

REPO = Path(__file__).resolve().parent.parent
TEKNOPARK = REPO / "worlds" / "teknopark" / "world.yaml"


def world_of(**content) -> WorldFile:
    """A world from keyword sections, e.g. ``world_of(walls=[...])``."""
    return WorldFile.model_validate({"name": "test", **content})


@pytest.fixture
def teknopark_path() -> Path:
    return TEKNOPARK
