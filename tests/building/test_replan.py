"""Goal missions flown in the simulator: planned legs, a blocked door replanned, the recording."""

import json

import pytest
import rerun.chunk as rc

from ateks.files.resources import REPO_ROOT
from ateks.scenario import load_scenario
from ateks.session import Outputs, run_scenario

WORLDS = REPO_ROOT / "worlds"


@pytest.mark.parametrize("chart", ["ateks.yaml", "ateks_user.yaml"])
def test_a_blocked_door_replans_through_the_other_rooms_and_arrives(tmp_path, chart):
    """door-ac is the short way and the plan takes it; the crate behind it (which the plan does
    not know) makes the pass give up, the planner shuts the door and routes through room B."""
    folder = WORLDS / "blocked_door"
    scenario = tmp_path / "scenario.yaml"
    scenario.write_text((folder / "scenario.yaml").read_text()
                        .replace("world.yaml", str(folder / "world.yaml"))
                        .replace("../../statecharts/ateks.yaml", str(REPO_ROOT / "statecharts" / chart)))  # fmt: skip
    outputs = Outputs(rerun=tmp_path / "run.rrd", json=tmp_path / "metrics.json")
    result, _ = run_scenario(load_scenario(scenario), outputs=outputs, kinect=(160, 120))
    assert result.success, result.reason
    assert not result.contacts
    plans = json.loads((tmp_path / "metrics.json").read_text())["plans"]
    assert [plan["doors"] for plan in plans] == [["door-ac"], ["door-ab", "door-bc"]]
    assert plans[1]["closed"] == ["door-ac"] and plans[1]["from"][0] < 5.0  # replanned in room A
    entities = {chunk.entity_path for chunk in rc.RrdReader(str(tmp_path / "run.rrd")).stream()}
    assert {"/world/graph/doors", "/world/graph/regions", "/world/route"} <= entities


def test_the_goal_version_of_scenario_1_flies_without_contact():
    result, _ = run_scenario(load_scenario(WORLDS / "teknopark" / "scenario1_goal.yaml"))
    assert result.success, result.reason
    assert not result.contacts
