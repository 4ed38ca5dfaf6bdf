"""Corridor, turn and door at one go: Follow Corridor ends where a Turn's quarter arc onto a
door's axis begins, braked to that arc's speed; the Turn arcs onto the axis facing through; Doorway
Passing takes a chair rolling on its axis as arrived and aligned; a door pass that a Turn follows
ends with the rear just out of the frame. Stepped by hand at poses by teknopark's door-e (centre
(12, 8.2) in the corridor's north wall; the corridor's middle is y 7.1) and door-a (centre (4, 6))."""

import dataclasses
import math

import numpy as np
import pytest

from ateks.behaviors.collision_avoidance import CollisionAvoidance, CollisionParams
from ateks.behaviors.doorway_passing import DoorwayParams, DoorwayPassing
from ateks.behaviors.follow_corridor import CorridorParams, FollowCorridor
from ateks.behaviors.navigation import DOOR_ARC_SHORT, arc_onto_door, in_openings
from ateks.behaviors.turn import Turn, TurnParams
from ateks.geometry import Pose2D
from ateks.mission import Leg
from tests.behaviors.harness import TEKNOPARK_PLAN, observation_at, started

NORTH = math.pi / 2
TURN = Leg(kind="turn")
DOOR_E = Leg(kind="doorway_passing", door="door-e")
CORRIDOR = Leg(kind="follow_corridor", corridor="main", node=4)
#: The leg ending 0.1 m short of node 4, past where the arc onto door-e begins.
TO_NODE_4 = Leg(kind="follow_corridor", corridor="main", node=4, perception={"epsilon": 0.1})


def test_the_arc_onto_a_door_beside_the_corridor_ends_short_of_its_line_on_its_axis():
    arc = arc_onto_door(TEKNOPARK_PLAN, (TURN, DOOR_E), Pose2D(11.0, 7.1, 0.0))
    assert arc.radius == pytest.approx(1.1 - DOOR_ARC_SHORT)
    assert arc.to_start == pytest.approx(1.0 - arc.radius)
    assert arc.heading == pytest.approx(NORTH)  # facing through the door, away from the corridor
    from_the_east = arc_onto_door(TEKNOPARK_PLAN, (TURN, DOOR_E), Pose2D(13.0, 7.1, math.pi))
    assert from_the_east.to_start == pytest.approx(1.0 - arc.radius) and from_the_east.heading == pytest.approx(NORTH)


@pytest.mark.parametrize("legs, pose", [
    ((Leg(kind="turn", heading_deg=90), DOOR_E), Pose2D(11.0, 7.1, 0.0)),  # a turn to a heading of its own
    ((TURN, Leg(kind="doorway_passing", door="door-e", control_points=[(12.0, 7.0), (12.0, 9.4)])),
     Pose2D(11.0, 7.1, 0.0)),  # a door leg with its own control points
    ((TURN, CORRIDOR), Pose2D(11.0, 7.1, 0.0)),  # no door after the turn
    ((TURN, DOOR_E), Pose2D(11.0, 7.1, math.radians(45))),  # not along the door's wall
    ((TURN, DOOR_E), Pose2D(12.5, 7.1, 0.0)),  # the door is behind
    ((TURN, DOOR_E), Pose2D(11.0, 7.6, 0.0)),  # too near the door's line for the tightest arc
])  # fmt: skip
def test_there_is_no_arc_where_the_plan_or_the_geometry_does_not_allow_one(legs, pose):
    assert arc_onto_door(TEKNOPARK_PLAN, legs, pose) is None


def test_follow_corridor_ends_where_the_arc_begins_braked_to_its_speed():
    radius = 1.1 - DOOR_ARC_SHORT
    followed = started(FollowCorridor(CorridorParams()), TO_NODE_4, then=(TURN, DOOR_E))
    alone = started(FollowCorridor(CorridorParams()), TO_NODE_4)
    before = Pose2D(11.2, 7.1, 0.0)  # 0.35 m short of the arc's start
    slowed = followed.step(observation_at(before, measured_v=0.4))
    assert slowed.outcome is None
    assert slowed.v == pytest.approx(math.sqrt((radius * 0.4) ** 2 + 2 * 0.3 * (12.0 - radius - 11.2)), abs=1e-6)
    assert alone.step(observation_at(before, measured_v=0.4)).v > slowed.v
    at_the_start = Pose2D(12.0 - radius + 0.01, 7.1, 0.0)
    assert followed.step(observation_at(at_the_start, time=0.1, measured_v=0.18)).outcome == "follow_corridor_accomplished"
    assert alone.step(observation_at(at_the_start, time=0.1, measured_v=0.18)).outcome is None


def test_the_turn_arcs_onto_the_doors_axis_at_the_arcs_speed_and_hands_over_rolling():
    radius = 1.1 - DOOR_ARC_SHORT
    turn = started(Turn(TurnParams()), TURN, then=(DOOR_E,))
    first = turn.step(observation_at(Pose2D(12.0 - radius, 7.1, 0.0), measured_v=0.25))
    assert first.v == pytest.approx(radius * 0.4) and first.w == pytest.approx(0.4)  # left, onto the axis
    last = turn.step(observation_at(Pose2D(12.0, 7.1 + radius, math.radians(89.5)), time=4.0, measured_v=0.18))
    assert last.outcome == "turn_accomplished" and last.v == pytest.approx(first.v)
    standing = started(Turn(TurnParams()), TURN, then=(DOOR_E,))
    assert standing.step(observation_at(Pose2D(12.0 - radius, 7.1, 0.0), measured_v=0.0)).v == 0.0


def test_doorway_passing_takes_a_chair_rolling_on_its_axis_as_arrived_and_aligned():
    """On the axis 0.45 m short of door-e's centre, 3 degrees off facing through it: too near the
    frame for a standing approach's arrival, and not aligned for one that stands; rolling at
    0.18 m/s it is both, and the pass goes on from there."""
    pose = Pose2D(12.0, 7.75, NORTH + math.radians(3))

    def phase(name: str, speed: float):
        behavior = started(DoorwayPassing(DoorwayParams(phase=name)), DOOR_E, name)
        return behavior.step(observation_at(pose, measured_v=speed))

    assert phase("approach", 0.18).outcome == "at_control_point"
    assert phase("approach", 0.05).outcome is None
    assert phase("align", 0.18).outcome == "aligned"
    assert phase("align", 0.0).outcome is None
    askew = Pose2D(12.0, 7.75, NORTH + math.radians(8))
    behavior = started(DoorwayPassing(DoorwayParams(phase="approach")), DOOR_E, "approach")
    assert behavior.step(observation_at(askew, measured_v=0.18)).outcome is None


def test_the_pass_ends_with_the_rear_just_out_of_the_frame_where_a_turn_follows():
    """The rear 0.2 m past door-a's line: a Turn that follows arcs on from there at the pass
    speed, so the pass is done; a room or corridor leg takes over once the rear is 0.45 m past."""
    door_a = Leg(kind="doorway_passing", door="door-a")
    for legs, done in (((), None), ((TURN, CORRIDOR), "doorway_passing_accomplished")):
        behavior = started(DoorwayPassing(DoorwayParams(phase="pass")), door_a, "pass", legs)
        behavior.step(observation_at(Pose2D(4.0, 5.9, NORTH), measured_v=0.25))  # in the frame: from the south
        assert behavior.step(observation_at(Pose2D(4.0, 6.75, NORTH), time=0.1, measured_v=0.25)).outcome == done
        out = behavior.step(observation_at(Pose2D(4.0, 7.05, NORTH), time=0.2, measured_v=0.25))
        assert out.outcome == "doorway_passing_accomplished"


def test_a_remembered_echo_in_a_doors_opening_is_its_jamb_not_something_in_the_way():
    """Echoes remembered 5 cm ahead of the front, across door-e's opening (the side sonars
    heard its jambs at their cones' edges, and an echo is placed on the cone's axis): the safety
    layer lets the chair roll on into the door. The same echoes off any opening stop it."""
    row = np.column_stack((np.full(7, 0.6), np.linspace(-0.3, 0.3, 7)))  # robot frame

    def watch(pose: Pose2D):
        behavior = started(CollisionAvoidance(CollisionParams()), TURN, "watching")
        observation = dataclasses.replace(observation_at(pose, measured_v=0.18), echoes=row)
        return behavior.step(observation)

    in_the_mouth = Pose2D(12.0, 8.2 - 0.6, NORTH)
    assert in_openings(TEKNOPARK_PLAN, in_the_mouth.to_parent(row)).all()
    assert watch(in_the_mouth) is None
    assert watch(Pose2D(10.0, 7.1, 0.0)).outcome == "collision_imminent"
