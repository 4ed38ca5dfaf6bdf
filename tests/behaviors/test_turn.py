import math

import numpy as np
import pytest

from ateks.files.resources import REPO_ROOT
from ateks.geometry import Pose2D
from tests.behaviors.conftest import assert_within_limits
from tests.behaviors.harness import fly

PAPER_CHART = REPO_ROOT / "statecharts" / "ateks.yaml"
ROOM = {"walls": [{"points": [[-3, -3], [3, -3], [3, 3], [-3, 3], [-3, -3]]}],
        "nodes": {"east": [2.0, 0.0], "north": [0.0, 2.0]}}  # fmt: skip


@pytest.mark.parametrize(
    ("leg", "start_heading", "expected_deg"),
    [
        ({"kind": "turn", "heading_deg": 90}, 0.3, 90.0),
        ({"kind": "turn", "turn_by_deg": 180}, 0.3, math.degrees(0.3) + 180 - 360),  # U-turn
        ({"kind": "turn", "heading_deg": -135}, 0.3, -135.0),
    ],
)
def test_turn_ends_within_two_degrees_and_never_exceeds_wmax(leg, start_heading, expected_deg):
    result, sim = fly(ROOM, [leg], Pose2D(0.0, 0.0, start_heading), "turn")
    assert result.success, result.reason
    error = math.degrees(math.remainder(sim.pose.theta - math.radians(expected_deg), 2 * math.pi))
    assert abs(error) <= 2.0
    assert_within_limits(result)
    assert sim.pose.distance_to(0.0, 0.0) < 0.05  # in place
    assert not sim.contacts


@pytest.mark.parametrize("seed", [0, 1])
def test_turn_beside_a_corridor_end_wall_manoeuvres_without_contact(seed):
    # The chair has just come through a door in the corridor's south wall, 0.11 m from the end
    # wall: its centre is 0.56 m from that wall, under the 0.69 m a spin in place sweeps.
    corridor = {"walls": [{"thickness": 0.2, "points": [[-6, 0], [1.66, 0], [1.66, 2.2], [-6, 2.2]]}],
                "nodes": {"west": [-5.0, 1.1]}}  # fmt: skip
    start = Pose2D(1.1 - 0.1, 1.1, math.pi / 2)
    result, sim = fly(corridor, [{"kind": "turn", "heading_deg": 180}], start, "turn", seed=seed)
    assert result.success, result.reason
    error = math.degrees(math.remainder(sim.pose.theta - math.pi, 2 * math.pi))
    assert abs(error) <= 2.0
    assert not sim.contacts
    assert_within_limits(result)


def test_turn_with_neither_heading_nor_turn_by_faces_the_next_legs_goal():
    """As Fig. 10 shows the chair lining up before the next leg: here a node up and to the left."""
    legs = [{"kind": "turn"}, {"kind": "move_in_room", "node": "north"}]
    result, sim = fly(ROOM, legs, Pose2D(0.0, 0.0, -0.5), chart=PAPER_CHART, time_limit=40)
    assert result.success, result.reason
    turn = next(i for i in result.intervals if i.state == "turn")
    k = int(np.searchsorted(result.time, turn.end - 1e-9))
    heading = math.degrees(result.pose[k, 2])
    assert abs(math.remainder(heading - 90.0, 360.0)) <= 3.0
    assert not sim.contacts


def test_a_manoeuvre_under_way_is_dropped_once_it_is_no_longer_clear():
    """The chair was creeping forward to make room for its turn; now a wall stands 3 cm ahead of
    its front: that creep is not kept, whatever time it had left."""
    import numpy as np

    from ateks.behaviors.turn import Turn, TurnParams
    from ateks.mission import Leg
    from tests.behaviors.harness import observation_at, started

    behavior = started(Turn(TurnParams()), Leg(kind="turn", turn_by_deg=90))
    behavior.move, behavior.move_until = (behavior.params.creep_speed, 0.0), 10.0
    ys = np.linspace(-1.0, 1.0, 101)
    walls = np.vstack((np.column_stack((np.full(101, 0.58), ys)),  # 3 cm ahead of the front
                       np.column_stack((ys * 0.5, np.full(101, 0.36))),  # 3.5 cm beside, left
                       np.column_stack((ys * 0.5, np.full(101, -0.36)))))  # and right
    observation = observation_at(Pose2D(), time=1.0, remembered=walls)
    v, w = behavior._clear_motion(observation, 0.0, 0.4, math.radians(90))
    assert v <= 0.0  # not the blocked creep: a reverse, or standing


def test_a_chair_arriving_on_the_move_turns_on_an_arc_where_it_has_room_and_in_place_where_not():
    """Fig. 10: the heading is adjusted while moving; beside a wall the arc would touch, in place."""
    from ateks.behaviors.turn import Turn, TurnParams
    from ateks.mission import Leg
    from tests.behaviors.harness import observation_at, started

    leg = Leg(kind="turn", turn_by_deg=90)
    arcing = started(Turn(TurnParams()), leg)
    command = arcing.step(observation_at(Pose2D(), measured_v=0.3))
    assert command.v == pytest.approx(0.3) and command.w == pytest.approx(0.4) and command.outcome is None
    xs = np.linspace(-1.0, 1.5, 126)
    wall = np.column_stack((xs, np.full(126, 0.9)))  # clear of a spin (0.64 m), not of the arc
    boxed = started(Turn(TurnParams()), leg)
    assert boxed.step(observation_at(Pose2D(), measured_v=0.3, remembered=wall)).v == 0.0
    standing = started(Turn(TurnParams()), leg)
    assert standing.step(observation_at(Pose2D(), measured_v=0.0)).v == 0.0
    in_place = started(Turn(TurnParams(arc=False)), leg)
    assert in_place.step(observation_at(Pose2D(), measured_v=0.3)).v == 0.0


def test_an_arc_ends_the_turn_still_moving_once_the_heading_is_within_the_tolerance():
    from ateks.behaviors.turn import Turn, TurnParams
    from ateks.mission import Leg
    from tests.behaviors.harness import observation_at, started

    behavior = started(Turn(TurnParams()), Leg(kind="turn", heading_deg=0.5))
    command = behavior.step(observation_at(Pose2D(), measured_v=0.3))
    assert command.outcome == "turn_accomplished" and command.v == pytest.approx(0.3) and command.w == 0.0


def test_an_arc_once_begun_goes_on_at_its_speed():
    """A second tick of the arc keeps the speed it began at (judged against the leg's own safety
    gap plus 2 cm from then on), still turning toward the heading."""
    from ateks.behaviors.turn import Turn, TurnParams
    from ateks.mission import Leg
    from tests.behaviors.harness import observation_at, started

    behavior = started(Turn(TurnParams()), Leg(kind="turn", turn_by_deg=90))
    first = behavior.step(observation_at(Pose2D(4.0, 3.0, 0.0), measured_v=0.3))
    second = behavior.step(observation_at(Pose2D(4.03, 3.0, 0.04), time=0.1, measured_v=0.3, measured_w=0.3))
    assert (first.v, second.v) == (pytest.approx(0.3), pytest.approx(0.3)) and second.w > 0


def test_a_turn_toward_a_near_goal_arcs_no_faster_than_its_circle_allows():
    """Facing door-e's near control point (12, 7.2) from (11.5, 7.1), heading east at 0.5 m/s:
    the circle through it tangent to the heading has r = 0.26 / 0.2 = 1.3 m, and the arc goes no
    faster than 0.8 of wmax on it (0.416 m/s), so its goal stays outside the turning circle."""
    import dataclasses

    from ateks.behaviors.turn import Turn, TurnParams
    from ateks.mission import Leg, MissionCursor, MissionPlan
    from tests.behaviors.harness import observation_at, started

    turn = Leg(kind="turn")
    behavior = started(Turn(TurnParams()), turn)
    mission = MissionCursor(MissionPlan(legs=[turn, Leg(kind="doorway_passing", door="door-e")]), 0)
    behavior.context = dataclasses.replace(behavior.context, mission=mission)
    command = behavior.step(observation_at(Pose2D(11.5, 7.1, 0.0), measured_v=0.5))
    assert 0.1 <= command.v <= 0.8 * 0.4 * 0.26 / 0.2 + 1e-9 and command.w > 0


def test_a_turn_with_no_clear_motion_stands():
    """Boxed in 3 cm all round (nothing clears the turn's 5 cm, no manoeuvre either): it stands."""
    from ateks.behaviors.turn import Turn, TurnParams
    from ateks.mission import Leg
    from tests.behaviors.harness import observation_at, started

    behavior = started(Turn(TurnParams()), Leg(kind="turn", turn_by_deg=90))
    xs, ys = np.linspace(-0.6, 0.6, 61), np.linspace(-0.4, 0.4, 41)
    box = np.vstack((np.column_stack((np.full(41, 0.58), ys)), np.column_stack((np.full(41, -0.58), ys)),
                     np.column_stack((xs, np.full(61, 0.355))), np.column_stack((xs, np.full(61, -0.355)))))
    command = behavior.step(observation_at(Pose2D(4.0, 3.0, 0.0), remembered=box))
    assert (command.v, command.w) == (0.0, 0.0)
