from pathlib import Path

import pytest

from ateks.sim.world import WorldFile

REPO = Path(__file__).resolve().parent.parent
TEKNOPARK = REPO / "worlds" / "teknopark" / "world.yaml"


def world_of(**content) -> WorldFile:
    """A world from keyword sections, e.g. ``world_of(walls=[...])``."""
    return WorldFile.model_validate({"name": "test", **content})


@pytest.fixture
def teknopark_path() -> Path:
    return TEKNOPARK
