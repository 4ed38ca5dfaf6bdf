import os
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
