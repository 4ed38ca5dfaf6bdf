"""The learned observation's layout and a leg's targets: the numbers a policy is trained on and
flown with, and where its leg ends."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ateks.files.resources import DEFAULT_WORLD
from ateks.geometry import Pose2D
from ateks.learned.layout import SONAR_RANGE, bounds, check_layout, observe, shapes
from ateks.learned.legs import LegTarget, leg_target
from ateks.mission import Leg
from ateks.perception import PerceptionParams

P = PerceptionParams()
#: A chair at (1, 2) facing +y.
FACING_NORTH = Pose2D(1.0, 2.0, math.pi / 2)


def _seen(pose=FACING_NORTH, goal=(1.0, 5.0), points=((3.0, 2.0), (1.0, 500.0))):
    sectors = np.array([1.0, np.inf, 2.0, np.inf, 0.5, 0.7, 3.0, 1.5])
    sonar = np.array([0.4, np.nan, 6.0, *([1.0] * 7)])
    return observe(pose, sectors, 2.5, sonar, goal, points, (0.3, -0.1), P)


def test_the_observation_is_in_the_chairs_frame_and_its_units():
    seen = _seen()
    assert seen["goal"] == pytest.approx([3.0, 0.0], abs=1e-6)  # 3 m ahead of a chair facing +y
    assert seen["points"][0] == pytest.approx([0.0, -2.0], abs=1e-6)  # 2 m to its right
    assert seen["velocity"] == pytest.approx([0.3, -0.1])
    assert all(array.dtype == np.float32 for array in seen.values())


def test_empty_sectors_read_as_the_reach_and_silent_sonars_as_their_range():
    seen = _seen()
    assert seen["sectors"] == pytest.approx([1.0, 2.5, 2.0, 2.5, 0.5, 0.7, 3.0, 1.5])
    assert seen["sonar"][:3] == pytest.approx([0.4, SONAR_RANGE, SONAR_RANGE])  # 6 m is past the range


def test_every_observation_lies_in_its_bounds():
    seen, limits = _seen(), bounds(P, 10)
    assert seen["points"][1][0] == pytest.approx(100.0)  # a point 498 m ahead is clipped
    for key, (low, high) in limits.items():
        assert seen[key].shape == low.shape == shapes(8, 10)[key]
        assert (seen[key] >= low).all() and (seen[key] <= high).all()


def test_a_layout_check_names_what_is_missing_extra_or_misshapen():
    good = shapes(8, 10)
    assert check_layout(good, 8, 10) == []
    problems = check_layout({**{k: v for k, v in good.items() if k != "goal"}, "sonar": (6,), "speed": (1,)}, 8, 10)
    assert problems == ["no input 'goal' [2]", "an input 'speed' the observation does not have",
                        "input 'sonar' is [6], the observation's is [10]"]  # fmt: skip


def test_the_way_left_shrinks_along_the_leg_and_never_jumps_at_a_point():
    target = LegTarget("doorway_passing", ((0.0, 0.0), (0.0, 2.0)), (0.0, 2.0), (0.0, 1.0), (0.0, 1.0), 0.65)
    ways = [target.way_left(Pose2D(0.0, y, 0.0)) for y in np.linspace(-1.0, 2.0, 31)]
    assert ways[0] == pytest.approx(3.0) and ways[-1] == pytest.approx(0.0)
    assert np.all(np.diff(ways) < 0) and np.max(np.abs(np.diff(ways))) == pytest.approx(0.1)


def _plan():
    import yaml

    from ateks.plan import BuildingPlan
    from ateks.sim.world import WorldFile

    return BuildingPlan.from_world(WorldFile.model_validate(yaml.safe_load(DEFAULT_WORLD.read_text())))


def test_a_door_leg_ends_when_the_rear_is_past_the_doors_centre_line():
    plan = _plan()
    target = leg_target(Leg(kind="doorway_passing", door="door-a"), plan, Pose2D(4.0, 4.4, 0.0), P)
    assert target.points == ((4.0, 5.0), (4.0, 7.0))  # door A at (4, 6), entered from the south
    rear_past = 6.0 + P.footprint_length / 2 + 0.1
    assert target.reached(Pose2D(4.0, rear_past + 0.01, 0.0)) and not target.reached(Pose2D(4.0, rear_past - 0.01, 0.0))
    back = leg_target(Leg(kind="doorway_passing", door="door-a"), plan, Pose2D(4.0, 7.5, 0.0), P)
    assert back.points == ((4.0, 7.0), (4.0, 5.0))


def test_corridor_and_room_legs_end_within_eps_of_their_ends():
    plan = _plan()
    corridor = leg_target(Leg(kind="follow_corridor", corridor="main", node="4"), plan, Pose2D(4.0, 7.1, 0.0), P)
    end = corridor.goal
    assert corridor.reached(Pose2D(end[0] - P.epsilon + 0.01, end[1], 0.0))
    assert not corridor.reached(Pose2D(end[0] - P.epsilon - 0.05, end[1], 0.0))
    room = leg_target(Leg(kind="move_in_room", node="6"), plan, Pose2D(12.0, 9.4, 0.0), P)
    assert room.goal == plan.nodes["6"] and room.points == (plan.nodes["6"], plan.nodes["6"])
    assert room.reached(Pose2D(14.3 + P.epsilon - 0.01, 12.9, 0.0)) and not room.reached(Pose2D(14.3 + P.epsilon + 0.01, 12.9, 0.0))
    with pytest.raises(ValueError, match="no learned policy stands in for a 'turn' leg"):
        leg_target(Leg(kind="turn"), plan, Pose2D(0.0, 0.0, 0.0), P)


def test_misalignment_counts_the_metres_off_the_axis_and_half_the_heading_error():
    door = LegTarget("doorway_passing", ((0.0, 0.0), (0.0, 2.0)), (0.0, 2.0), (0.0, 1.0), (0.0, 1.0), 0.65)
    assert door.misalignment(Pose2D(0.0, -0.5, math.pi / 2)) == pytest.approx(0.0)
    assert door.misalignment(Pose2D(-0.2, 0.3, math.pi / 2 + 0.4)) == pytest.approx(0.2 + 0.2)
    assert door.misalignment(Pose2D(0.1, 0.3, -3 * math.pi / 2 - 0.4)) == pytest.approx(0.1 + 0.2)  # wrapped
    room = LegTarget("move_in_room", ((1.0, 1.0), (1.0, 1.0)), (1.0, 1.0), (1.0, 1.0), None, 0.5)
    assert room.misalignment(Pose2D(5.0, 5.0, 2.0)) == 0.0


def test_the_axis_comes_from_the_legs_own_control_points_in_any_direction():
    plan = _plan()
    across = Leg(kind="doorway_passing", door="door-a", control_points=[[3.0, 6.0], [5.0, 6.0]])
    target = leg_target(across, plan, Pose2D(3.0, 6.0, 0.0), P)
    assert target.axis == pytest.approx((1.0, 0.0))
    past = 4.0 + P.footprint_length / 2 + 0.1  # door A's centre is at x = 4 on this axis
    assert target.reached(Pose2D(past + 0.01, 6.3, 0.0)) and not target.reached(Pose2D(past - 0.01, 5.7, 0.0))


def test_a_corridor_leg_ends_by_how_far_along_it_is_not_how_far_off_its_line():
    plan = _plan()
    corridor = leg_target(Leg(kind="follow_corridor", corridor="main", node="4"), plan, Pose2D(4.0, 7.1, 0.0), P)
    end = corridor.goal
    for side in (-0.6, 0.6):
        assert corridor.reached(Pose2D(end[0] - P.epsilon + 0.01, end[1] + side, 0.0))
        assert not corridor.reached(Pose2D(end[0] - P.epsilon - 0.05, end[1] + side, 0.0))


def test_misalignment_on_a_slanted_axis():
    slanted = LegTarget("follow_corridor", ((0.0, 0.0), (3.0, 4.0)), (3.0, 4.0), (0.0, 0.0), (0.6, 0.8), 4.5)
    heading = math.atan2(0.8, 0.6)
    assert slanted.misalignment(Pose2D(3.0, 4.0, heading)) == pytest.approx(0.0, abs=1e-12)
    assert slanted.misalignment(Pose2D(-0.8 + 0.6, 0.6 + 0.8, heading)) == pytest.approx(1.0)  # 1 m to the left
