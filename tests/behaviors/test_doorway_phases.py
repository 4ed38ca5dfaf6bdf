"""Doorway Passing's approach and align phases, one tick at a time at chosen poses by door-a of
teknopark (centre (4, 6), passed northward from room A; the near control point is (4, 5))."""

import math

import numpy as np
import pytest

from ateks.behaviors.doorway_passing import DoorwayParams, DoorwayPassing
from ateks.geometry import Pose2D
from ateks.mission import Leg
from tests.behaviors import harness
from tests.behaviors.harness import observation_at

NORTH = math.pi / 2


def started(phase: str) -> DoorwayPassing:
    return harness.started(DoorwayPassing(DoorwayParams(phase=phase)),
                           Leg(kind="doorway_passing", door="door-a"), phase)  # fmt: skip


def step(behavior, pose: Pose2D, **observed):
    """One tick at ``pose`` (``observed``: what :func:`observation_at` takes)."""
    return behavior.step(observation_at(pose, **observed))


def tick(phase: str, pose: Pose2D, measured_w: float = 0.0):
    """One step of a fresh behavior in ``phase`` at ``pose``, with nothing sensed."""
    return step(started(phase), pose, measured_w=measured_w)


def test_approach_counts_the_axis_between_control_point_and_door_as_arrived_but_not_the_frame():
    """On the axis 0.6 m short of the door centre the chair is past its control point: arrived.
    0.2 m short it is in the frame's mouth, which is not where the approach ends."""
    assert tick("approach", Pose2D(4.0, 5.4, NORTH)).outcome == "at_control_point"
    inside = tick("approach", Pose2D(4.0, 5.8, NORTH))
    assert inside.outcome is None
    assert tick("approach", Pose2D(4.3, 5.4, NORTH)).outcome is None  # 0.3 m off the axis


def test_approach_brakes_to_arrive_slowly_at_the_control_point():
    """At ``approach_braking``: v = sqrt(2 a d) with d the way left to the reached radius."""
    near = tick("approach", Pose2D(4.0, 4.8, NORTH))  # 0.2 m short of the control point
    params = DoorwayParams()
    left = 0.2 - params.approach_radius
    assert near.v == pytest.approx(math.sqrt(2 * params.approach_braking * left)) and near.outcome is None
    far = tick("approach", Pose2D(4.0, 2.0, NORTH))
    assert far.v == pytest.approx(DoorwayParams().approach_speed)


def test_an_approach_entered_faster_slows_to_its_speed_gently():
    """A hand-over from a 0.5 m/s leg keeps its speed: approach_speed is reached at approach_ease."""
    behavior, params = started("approach"), DoorwayParams()
    far = Pose2D(4.0, 1.0, NORTH)
    assert step(behavior, far, time=0.0, measured_v=0.5).v == pytest.approx(0.5)
    assert step(behavior, far, time=0.5, measured_v=0.5).v == pytest.approx(0.5 - 0.5 * params.approach_ease)
    assert step(behavior, far, time=5.0, measured_v=0.4).v == pytest.approx(params.approach_speed)


def test_align_turns_in_place_toward_the_opening_centre_at_turn_gain():
    """10 degrees off the axis on it: turn back at 1.2 x the error, without moving."""
    off = tick("align", Pose2D(4.0, 5.0, NORTH - math.radians(10)))
    assert (off.v, off.outcome) == (0.0, None)
    assert off.w == pytest.approx(1.2 * math.radians(10))
    # 0.1 m east of the axis, facing north: face the centre 1 m ahead, atan(0.1 / 1.0) to the left
    beside = tick("align", Pose2D(4.1, 5.0, NORTH))
    assert beside.w == pytest.approx(1.2 * math.atan2(0.1, 1.0))


def test_align_waits_while_its_turn_would_swing_a_corner_at_something_beside_the_chair():
    """Something 0.125 m off the right side by the rear (remembered, no plan wall there): the
    left turn back onto the axis would swing the rear corner to 2 cm of it within a second, so
    align stands; the same thing off the left side (which the turn swings away from) keeps
    0.14 m, beyond ``align_berth``, and align turns."""
    pose = Pose2D(4.0, 5.0, NORTH - math.radians(10))
    right = step(started("align"), pose, remembered=np.array([[-0.45, -0.45]]))
    assert (right.v, right.w, right.outcome) == (0.0, 0.0, None)
    left = step(started("align"), pose, remembered=np.array([[-0.45, 0.45]]))
    assert left.w == pytest.approx(1.2 * math.radians(10))


def test_align_moved_well_off_the_control_point_approaches_it_again_before_turning():
    """0.5 m short of the near control point (collision avoidance backed the chair off it),
    further than ``reapproach_radius``, align drives as the approach does from there, without
    its outcome; 0.25 m off it, or back on it, align turns on the spot."""
    off = Pose2D(4.0, 4.5, NORTH - math.radians(10))
    command = tick("align", off)
    approach = tick("approach", off)
    assert approach.outcome is None and approach.v > 0
    assert (command.v, command.w, command.outcome) == (approach.v, approach.w, None)
    for near in (Pose2D(3.75, 5.0, NORTH - math.radians(10)), Pose2D(4.0, 5.0, NORTH - math.radians(10))):
        turn = tick("align", near)
        assert turn.v == 0.0 and turn.w != 0.0


def test_align_never_turns_a_corner_into_a_wall_of_the_plan_that_nothing_senses():
    """A leg whose near control point is 0.45 m short of door-a's line: at 45 degrees, the turn
    onto the axis sweeps the front right corner within 1 cm of the wall beside the door, which
    no sensor sees from there. Align stands (the chart's timeout backs it out) instead."""
    leg = Leg(kind="doorway_passing", door="door-a", control_points=[(4.0, 5.55), (4.0, 6.45)])
    behavior = harness.started(DoorwayPassing(DoorwayParams(phase="align")), leg, "align")
    command = step(behavior, Pose2D(4.0, 5.55, math.radians(45)))
    assert (command.v, command.w) == (0.0, 0.0)


def test_align_ends_only_once_the_turn_has_settled():
    assert tick("align", Pose2D(4.0, 5.0, NORTH)).outcome == "aligned"
    turning = tick("align", Pose2D(4.0, 5.0, NORTH + math.radians(0.3)), measured_w=0.1)
    assert (turning.v, turning.w, turning.outcome) == (0.0, 0.0, None)


def test_in_the_frame_the_side_sonars_give_the_offset_as_half_their_difference():
    """Left 0.10 m, right 0.20 m (they add up to the 0.95 m door less the 0.65 m chair): the chair
    is 0.05 m left of the centre; it heads right by 2.5 x 0.05 rad, inside what the jambs allow,
    at heading_gain 1.5."""
    command = step(started("pass"), Pose2D(4.0, 5.9, NORTH), sonar={"left": 0.10, "right": 0.20})
    assert command.v == pytest.approx(DoorwayParams().pass_speed)
    assert command.w == pytest.approx(1.5 * -(2.5 * 0.05))


def test_a_pass_blocked_ahead_stands_and_gives_up_after_a_second():
    ahead = np.column_stack((np.full(200, 0.65), np.linspace(-0.1, 0.1, 200), np.full(200, 0.5)))
    behavior = started("pass")
    pose = Pose2D(4.0, 5.5, NORTH)
    first = step(behavior, pose, time=0.0, cloud=ahead.astype(np.float32))
    assert (first.v, first.w, first.outcome) == (0.0, 0.0, None)
    later = step(behavior, pose, time=1.0, cloud=ahead.astype(np.float32))
    assert (later.v, later.w, later.outcome) == (0.0, 0.0, "blocked")


def test_misaligned_needs_three_tight_ticks_in_a_row():
    """In the frame turned 20 degrees the corners are too close to the jambs; one square tick in
    between starts the count again."""
    skew, square = Pose2D(4.0, 5.9, NORTH + math.radians(20)), Pose2D(4.0, 5.9, NORTH)
    behavior = started("pass")
    outcomes = [step(behavior, pose, time=0.1 * k).outcome
                for k, pose in enumerate([skew, square, skew, skew])]  # fmt: skip
    assert outcomes == [None] * 4
    assert step(behavior, skew, time=0.4).outcome == "misaligned"


def jambs(shift: float) -> np.ndarray:
    """Robot-frame cloud of door-a's two jambs seen from (4.0, 4.5) facing north: the door plane
    1.5 m ahead, the opening's centre ``shift`` to the left of the plan's."""
    across = np.concatenate((np.linspace(0.48, 0.8, 12), -np.linspace(0.48, 0.8, 12))) + shift
    x = np.full(across.size, 1.5)
    return np.repeat(np.column_stack((x, across, np.full(across.size, 0.5))), 8, axis=0).astype(np.float32)


def test_the_sensed_opening_is_adopted_then_low_pass_filtered_and_jumps_are_dropped():
    """The first reading is taken whole; the next two are filtered (gain 0.2) whatever they say;
    from then on a reading more than 6 cm off the held centre is dropped as noise."""
    behavior = started("approach")
    pose = Pose2D(4.0, 4.5, NORTH)
    behavior.door = behavior._resolve_door(pose)
    held = []
    for k, shift in enumerate([0.0, 0.10, 0.10, 0.10, 0.07]):
        observation = observation_at(pose, time=0.1 * k, cloud=jambs(shift))
        held.append(-behavior._lateral(observation))  # the chair is on the plan's axis
    np.testing.assert_allclose(held, [0.0, 0.02, 0.036, 0.036, 0.0428], atol=2e-3)
