import dataclasses
import math

import numpy as np
import pytest

from ateks.behaviors.follow_corridor import CorridorParams, FollowCorridor
from ateks.geometry import Pose2D
from ateks.mission import Leg
from ateks.perception.movers import Mover
from tests.behaviors.conftest import assert_within_limits
from tests.behaviors.harness import fly, observation_at, started

CORRIDOR = {
    "walls": [{"points": [[-1, -1.05], [15, -1.05]]}, {"points": [[-1, 1.05], [15, 1.05]]},
              {"points": [[-1, -1.05], [-1, 1.05]]}],
    "corridors": [{"name": "c", "centerline": [[0, 0], [14, 0]], "width": 2.0}],
}  # fmt: skip


def sign_changes(w):
    nonzero = w[w != 0]
    return int(np.sum(np.sign(nonzero[1:]) != np.sign(nonzero[:-1])))


@pytest.mark.parametrize("start", [Pose2D(0.0, 0.3, 0.1), Pose2D(0.0, -0.3, -0.15)])
def test_keeps_the_centreline_without_oscillation(start):
    result, sim = fly(CORRIDOR, [{"kind": "follow_corridor", "corridor": "c"}], start,
                      "follow_corridor", safety=True)  # fmt: skip
    assert result.success, result.reason
    x, y, w = result.pose[:, 0], result.pose[:, 1], result.command[:, 1]
    measured = (x >= 2.0) & (x <= 12.0)  # 10 m after 2 m of settling
    assert np.std(y[measured]) <= 0.05
    assert sign_changes(w[measured]) <= 10.0 / 2.0  # at most one per 2 m
    assert sim.pose.x >= 14.0 - 0.5
    assert not sim.contacts
    assert_within_limits(result)


def test_toward_start_follows_the_centreline_the_other_way():
    leg = {"kind": "follow_corridor", "corridor": "c", "toward": "start"}
    result, sim = fly(CORRIDOR, [leg], Pose2D(6.0, 0.2, math.pi), "follow_corridor", safety=True)
    assert result.success, result.reason
    assert sim.pose.x <= 0.5 and abs(sim.pose.y) < 0.2
    assert not sim.contacts


def test_slows_for_something_in_its_path():
    box = {"center": [5.0, 0.0], "size": [0.4, 0.6], "z": [0, 0.9]}
    world = {**CORRIDOR, "boxes": [box]}
    result, sim = fly(world, [{"kind": "follow_corridor", "corridor": "c"}], Pose2D(0.0, 0.0, 0.0),
                      "follow_corridor", safety=True, time_limit=14)  # fmt: skip
    driving = np.array([d == "act" for d in result.drivers])
    gap = (5.0 - 0.2) - (result.pose[:, 0] + 0.55)  # box face to the chair's front
    free = driving & (gap > 3.0)
    near = driving & (gap < 0.9)
    assert result.command[free, 0].max() == pytest.approx(0.5)
    assert near.any() and result.command[near, 0].max() <= 0.35
    assert not sim.contacts


def corridor_tick(pose: Pose2D, **leg):
    """One step of follow_corridor on teknopark's main corridor ((0.6, 7.1) -> (23.4, 7.1))."""
    from ateks.behaviors.follow_corridor import CorridorParams, FollowCorridor
    from ateks.mission import Leg

    behavior = started(FollowCorridor(CorridorParams()), Leg(kind="follow_corridor", corridor="main", **leg))
    return behavior.step(observation_at(pose))


def test_pure_pursuit_of_a_carrot_lookahead_ahead_on_the_centreline():
    """0.3 m left of the centreline, facing along it: the carrot is 1.2 m on and 0.3 m right,
    w = 2 v y / (x^2 + y^2) at full speed."""
    command = corridor_tick(Pose2D(5.0, 7.4, 0.0))
    assert command.v == pytest.approx(0.5)
    assert command.w == pytest.approx(2 * 0.5 * -0.3 / (1.2**2 + 0.3**2))
    assert command.outcome is None


def test_near_the_corridor_end_the_carrot_runs_on_past_it_and_the_end_is_reached_within_eps():
    short = corridor_tick(Pose2D(22.8, 7.3, 0.0))  # 0.6 m before the end, outside eps
    assert short.v == pytest.approx(0.5) and short.w < 0 and short.outcome is None
    assert corridor_tick(Pose2D(23.0, 7.1, 0.0)).outcome == "follow_corridor_accomplished"


def test_facing_away_from_the_carrot_it_turns_in_place_toward_it():
    command = corridor_tick(Pose2D(5.0, 7.1, -math.radians(60)))  # 60 degrees right of the axis
    assert (command.v, command.w) == (0.0, pytest.approx(0.4))


def test_follows_the_walls_it_senses_not_the_plans_centreline():
    """The plan draws the centreline 0.3 m off the middle between the walls (a map a little
    wrong): the chair keeps to the middle its side sonars measure."""
    shifted = {**CORRIDOR, "corridors": [{"name": "c", "centerline": [[0, 0.3], [14, 0.3]], "width": 2.1}]}
    result, sim = fly(shifted, [{"kind": "follow_corridor", "corridor": "c"}], Pose2D(0.0, 0.0, 0.0),
                      "follow_corridor", safety=True)  # fmt: skip
    assert result.success, result.reason
    x, y = result.pose[:, 0], result.pose[:, 1]
    settled = (x >= 3.0) & (x <= 12.0)
    assert np.abs(y[settled]).max() <= 0.08
    assert not sim.contacts


def test_keeps_right_while_someone_comes_toward_it_and_for_keep_right_for_seconds_after():
    behavior = started(FollowCorridor(CorridorParams(keep_right_for=5.0)),
                       Leg(kind="follow_corridor", corridor="main"))
    pose = Pose2D(5.0, 7.1, 0.0)

    def at(time, *movers):
        return dataclasses.replace(observation_at(pose, time=time), movers=movers)

    assert behavior._right_shift(at(0.0)) == 0.0
    assert behavior._right_shift(at(0.5, Mover(1, 7.0, 7.1, 1.0, 0.0, 0.25, True))) == 0.0  # going away
    shift = (2.1 - 0.65) / 2 - 0.25 - 0.2  # teknopark's 2.1 m corridor: the leg's 0.25 m, then 0.2 m
    assert behavior._right_shift(at(1.0, Mover(2, 7.0, 7.1, -1.0, 0.0, 0.25, True))) == pytest.approx(shift)
    assert behavior._right_shift(at(5.9)) == pytest.approx(shift)  # slowed down or out of view
    assert behavior._right_shift(at(6.1)) == 0.0


def test_someone_coming_toward_it_turns_it_to_the_right_of_the_centreline():
    """On the middle the side sonars measure (teknopark's 2.1 m corridor: 0.725 m each side)."""
    behavior = started(FollowCorridor(CorridorParams()), Leg(kind="follow_corridor", corridor="main"))
    pose = Pose2D(5.0, 7.1, 0.0)
    sides = {name: 0.725 for name in ("left", "right", "rear_left_side", "rear_right_side")}
    alone = behavior.step(observation_at(pose, sonar=sides))
    coming = Mover(2, 8.0, 7.1, -1.0, 0.0, 0.25, True)
    meeting = behavior.step(dataclasses.replace(observation_at(pose, time=0.1, sonar=sides), movers=(coming,)))
    assert alone.w == 0.0 and meeting.w < 0 and meeting.v > 0


def test_keeping_right_never_brings_the_chair_inside_the_legs_safety_distance_of_the_wall():
    """Nearer the wall than the leg's min_distance the safety layer stops the chair: the shift
    leaves that distance and ``keep_right`` more, whatever the leg sets."""
    for min_distance in (0.1, 0.25, 0.5):
        behavior = started(FollowCorridor(CorridorParams()),
                           Leg(kind="follow_corridor", corridor="main", min_distance=min_distance))
        coming = Mover(2, 7.0, 7.1, -1.0, 0.0, 0.25, True)
        shift = behavior._right_shift(dataclasses.replace(observation_at(Pose2D(5.0, 7.1, 0.0)),
                                                          movers=(coming,)))  # fmt: skip
        gap_to_wall = 2.1 / 2 - shift - 0.65 / 2
        assert gap_to_wall == pytest.approx(min_distance + 0.2), min_distance


def test_stands_for_something_off_the_walls_in_its_lane_then_drives_on_after_stand_for():
    """Creeping at someone who stands in the corridor ends in the safety layer's back-and-forth,
    and an edging chair is not one a person can pass: it stands, for ``stand_for`` seconds."""
    behavior = started(FollowCorridor(CorridorParams(stand_gap=0.6, stand_for=10.0)),
                       Leg(kind="follow_corridor", corridor="main"))
    pose = Pose2D(5.0, 7.1, 0.0)

    def tick(time, *points):
        return behavior.step(observation_at(pose, time=time, remembered=np.array(points).reshape(-1, 2)))

    assert tick(0.0).v == pytest.approx(0.5)  # nothing there
    assert tick(0.1, (0.55 + 1.0, 0.1)).v > 0  # further than stand_gap: slows, drives on
    assert tick(0.2, (0.55 + 0.6, 0.35)).v > 0  # beside the lane (its half width 0.325, and 0.05)
    for time in (1.0, 5.0, 10.9):
        command = tick(time, (0.55 + 0.5, 0.3))
        assert (command.v, command.w) == (0.0, 0.0), time
    assert tick(11.1, (0.55 + 0.5, 0.3)).v > 0  # stood 10 s for it: on as without the rule
    assert tick(11.2).v == pytest.approx(0.5)
    assert (tick(11.3, (0.55 + 0.5, 0.0)).v, tick(21.2, (0.55 + 0.5, 0.0)).v) == (0.0, 0.0)  # anew


def test_a_plan_wall_in_its_lane_does_not_stop_it():
    """Angled 15 degrees toward teknopark's corridor wall (y = 8.15), 0.4 m from it, the lane
    meets the wall 1.0 m before the front: that is the wall, which the steering turns away from;
    something off the wall (0.18 m from it) nearer stops it."""
    behavior = started(FollowCorridor(CorridorParams(stand_gap=1.1)), Leg(kind="follow_corridor", corridor="main"))
    pose = Pose2D(5.0, 7.75, math.radians(15))
    ahead = (8.15 - 7.75) / math.sin(math.radians(15))
    command = behavior.step(observation_at(pose, remembered=np.array([[ahead, 0.0]])))
    assert command.v > 0 and command.w < 0
    command = behavior.step(observation_at(pose, remembered=np.array([[ahead - 0.7, 0.0]])))
    assert (command.v, command.w) == (0.0, 0.0)
