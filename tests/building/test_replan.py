"""Goal missions flown in the simulator: planned legs, a blocked door replanned, the recording."""

import json

import rerun.chunk as rc

from ateks.resources import REPO_ROOT
from ateks.scenario import load_scenario
from ateks.session import Outputs, run_scenario

WORLDS = REPO_ROOT / "worlds"


def test_a_blocked_door_replans_through_the_other_rooms_and_arrives(tmp_path):
    """door-ac is the short way and the plan takes it; the crate behind it (which the plan does
    not know) makes the pass give up, the planner shuts the door and routes through room B."""
    outputs = Outputs(rerun=tmp_path / "run.rrd", json=tmp_path / "metrics.json")
    result, _ = run_scenario(load_scenario(WORLDS / "blocked_door" / "scenario.yaml"), outputs=outputs,
                             kinect=(160, 120))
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
