"""Replan: after a door failed, the goal's planner shuts it and the rest of the mission is planned
again from the pose estimate; a hand-written mission, a leg with no door or no route left is
``no_route``, and the mission is left as it was."""

from ateks.behavior import BehaviorContext, Command
from ateks.files.resources import REPO_ROOT
from ateks.geometry import Pose2D
from ateks.mission import Leg, MissionCursor, MissionPlan
from ateks.scenario import load_scenario
from behaviors.replan import NO_ROUTE, REPLANNED, Replan
from tests.behaviors.harness import observation_at

STANDS_NO_ROUTE = Command(0.0, 0.0, outcome=NO_ROUTE)
BLOCKED = REPO_ROOT / "worlds" / "blocked_door" / "scenario.yaml"  # a goal mission via door-ac


def replanner(legs=None, *, goal: bool = True) -> tuple[Replan, MissionCursor]:
    """Replan started on the blocked-door goal mission (or ``legs``), with its planner (none for
    a hand-written mission), at the mission's first leg."""
    scenario = load_scenario(BLOCKED)
    cursor = MissionCursor(MissionPlan(legs=list(legs or scenario.mission.legs)))
    cursor.advance()
    behavior = Replan()
    behavior.start(BehaviorContext(state="replan", start_time=0.0, mission=cursor, plan=scenario.plan,
                                   planner=scenario.planner if goal else None))  # fmt: skip
    return behavior, cursor


def on_door(cursor: MissionCursor, door: str) -> None:
    while cursor.current.door != door:
        cursor.advance()


def test_a_failed_door_of_a_goal_mission_is_shut_and_the_rest_planned_round_it():
    behavior, cursor = replanner()
    on_door(cursor, "door-ac")
    command = behavior.step(observation_at(Pose2D(4.0, 2.5, 0.0)))
    assert (command.v, command.w, command.outcome) == (0.0, 0.0, REPLANNED)
    rest = cursor.plan.legs[cursor.index + 1:]
    assert [leg.door for leg in rest if leg.kind == "doorway_passing"] == ["door-ab", "door-bc"]
    nodes = behavior.context.plan.nodes
    assert all(leg.node in nodes for leg in rest if leg.node is not None)  # their nodes joined the plan
    assert cursor.current.door == "door-ac"  # the failed leg stays current: Decide moves on


def test_no_route_for_a_hand_written_mission_a_leg_with_no_door_or_no_way_left():
    behavior, cursor = replanner(goal=False)
    on_door(cursor, "door-ac")
    before = list(cursor.plan.legs)
    assert behavior.step(observation_at(Pose2D(4.0, 2.5, 0.0))) == STANDS_NO_ROUTE
    assert cursor.plan.legs == before

    behavior, cursor = replanner([Leg(kind="turn", heading_deg=0.0)])
    assert behavior.step(observation_at(Pose2D(4.0, 2.5, 0.0))) == STANDS_NO_ROUTE

    behavior, cursor = replanner()
    on_door(cursor, "door-ac")
    assert behavior.step(observation_at(Pose2D(4.0, 2.5, 0.0))).outcome == REPLANNED
    on_door(cursor, "door-bc")
    before = list(cursor.plan.legs)
    assert behavior.step(observation_at(Pose2D(2.5, 6.0, 0.0))) == STANDS_NO_ROUTE
    assert cursor.plan.legs == before
