"""Narrow room legs: planned for the chair's footprint, flown through 1.1 m aisles without contact."""

import math

import numpy as np
import pytest

from ateks.building.goals import NARROW_LEG, Goal, GoalPlanner, PlanError
from ateks.building.graph import build_graph
from ateks.files.resources import REPO_ROOT
from ateks.scenario import load_scenario
from ateks.session import run_scenario
from ateks.sim.world import WorldFile, load_world

AISLES = REPO_ROOT / "worlds" / "aisles"


def test_a_room_leg_into_an_aisle_is_narrow_and_one_across_open_floor_is_not():
    graph, _ = build_graph(load_world(AISLES / "world.yaml"))
    into = GoalPlanner(graph, Goal(node="aisle-west-end"), 0.65).plan((1.5, 6.5))
    across = GoalPlanner(graph, Goal(node="east"), 0.65).plan((1.5, 6.5))
    assert into.legs[-1].min_distance == NARROW_LEG["min_distance"]
    assert into.legs[-1].profile == "default"  # the paper's fields plan nothing for the footprint
    assert across.legs[-1].min_distance is None and across.legs[-1].profile is None


def test_a_chair_too_long_to_swing_round_a_corner_of_two_aisles_gets_a_plan_error():
    """An L of two 1.15 m aisles: open for the chair's width (the clearance route) whatever its
    length; the 1.1 m chair swings round the corner, a 2 m one cannot."""
    world = WorldFile.model_validate({"name": "corner", "walls": [
        {"name": "outer", "thickness": 0.2, "points": [[0, 0], [8, 0], [8, 8], [0, 8], [0, 0]]},
        {"name": "west", "thickness": 0.1, "points": [[1.95, 0.0], [1.95, 4.0]]},
        {"name": "block", "thickness": 0.1,
         "points": [[3.2, 4.0], [3.2, 1.3], [7.9, 1.3], [7.9, 4.0], [3.2, 4.0]]}]})  # fmt: skip
    graph, _ = build_graph(world)
    goal = Goal(x=7.0, y=0.675)
    planned = GoalPlanner(graph, goal, 0.65).plan((1.0, 6.0))
    assert planned.legs[-1].min_distance == NARROW_LEG["min_distance"]
    with pytest.raises(PlanError, match="too narrow to turn it into"):
        GoalPlanner(graph, goal, 0.65, chair_length=2.0).plan((1.0, 6.0))


@pytest.mark.parametrize("name", ["scenario_in", "scenario_out"])
def test_the_chair_turns_into_and_backs_out_of_a_1_m_aisle_without_contact(name):
    result, _ = run_scenario(load_scenario(AISLES / f"{name}.yaml"), kinect=(160, 120))
    assert result.success, result.reason
    assert not result.contacts
    in_aisle = result.pose[:, 1] < 4.6
    headings = result.pose[in_aisle, 2]
    assert np.all(np.abs(np.cos(headings)) < math.sin(math.radians(15)))  # along the aisle
    if name == "scenario_out":  # it leaves the aisle still facing the dead end: backwards
        assert np.all(np.sin(headings) < -math.cos(math.radians(15)))
