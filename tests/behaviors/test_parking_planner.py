import math

import pytest

from ateks.behaviors.parking import plan_maneuver
from ateks.geometry import Pose2D
from tests.behaviors.harness import observation_at, started


def test_straight_then_arc_lands_on_the_line_heading_along_it():
    line = Pose2D(0.0, 0.0, 0.0)  # park along the x axis, heading east
    start = Pose2D(-3.0, 2.0, -math.pi / 4)
    maneuver = plan_maneuver(start, line, radius=1.0, min_radius=0.5)
    assert maneuver is not None and maneuver.turn == 1.0 and maneuver.straight > 0
    end = maneuver.poses()[-1]
    assert end.y == pytest.approx(0.0, abs=0.02) and end.theta == pytest.approx(0.0, abs=1e-9)


def test_too_tight_or_facing_away_has_no_maneuver():
    line = Pose2D(0.0, 0.0, 0.0)
    assert plan_maneuver(Pose2D(0.0, 0.1, -math.pi / 2), line, 1.0, 0.5) is None  # needs r = 0.1
    assert plan_maneuver(Pose2D(0.0, 1.0, math.pi), line, 1.0, 0.5) is None  # facing away
    assert plan_maneuver(Pose2D(0.0, 0.5, 0.0), line, 1.0, 0.5) is None  # parallel but offset


def test_a_maneuvers_length_is_its_straight_run_plus_its_arc():
    from ateks.behaviors.parking import Maneuver

    line, start = Pose2D(0.0, 0.0, 1.0), Pose2D(0.0, -1.0, 1.5)  # 0.5 rad to turn
    assert Maneuver(line, start, 0.3, 2.0, -1.0).length == pytest.approx(0.3 + 2.0 * 0.5)


def test_within_three_degrees_and_five_centimetres_the_chair_is_already_on_the_line():
    line = Pose2D(0.0, 0.0, 0.0)
    on = plan_maneuver(Pose2D(-2.0, 0.01, math.radians(2.5)), line, 1.0, 0.5)
    assert on is not None and (on.straight, on.turn) == (0.0, 1.0)
    # 3.5 degrees off: a real (if tiny) maneuver, turning right back onto the line
    off = plan_maneuver(Pose2D(-2.0, -0.3, math.radians(3.5)), line, 1.0, 0.5)
    assert off is not None and off.turn == -1.0 and off.straight > 0
    assert plan_maneuver(Pose2D(-2.0, 0.1, math.radians(2.5)), line, 1.0, 0.5) is None  # 10 cm off


def test_the_parking_line_runs_gap_plus_half_a_width_off_the_nearest_face_on_the_nodes_side():
    """Two faces; the node (2, 1.5) is nearest the one along y = 1 (from x = 0 to 4), above it."""
    from ateks.behaviors.parking import parking_line

    faces = [((0.0, 1.0), (4.0, 1.0)), ((6.0, -3.0), (6.0, 3.0))]
    along = parking_line(faces, (2.0, 1.5), gap=0.3, width=0.64, facing=1)
    assert (along.x, along.y, along.theta) == pytest.approx((2.0, 1.0 + 0.3 + 0.32, 0.0))
    against = parking_line(faces, (2.0, 1.5), gap=0.3, width=0.64, facing=-1)
    assert (against.x, against.y, abs(against.theta)) == pytest.approx((2.0, 1.62, math.pi))
    below = parking_line([((0.0, 1.0), (4.0, 1.0))], (1.0, 0.2), gap=0.3, width=0.64, facing=1)
    assert (below.x, below.y) == pytest.approx((1.0, 1.0 - 0.62))
    # a slanted face far from the origin, the node 0.3 m above it: the side is the node's
    slanted = parking_line([((10.0, 0.0), (14.0, 4.0))], (12.0, 2.3), gap=0.3, width=0.64, facing=1)
    side = 0.62 / math.sqrt(2)
    assert (slanted.x, slanted.y) == pytest.approx((12.15 - side, 2.15 + side))


def test_a_footprint_is_free_only_with_two_centimetres_all_round():
    import numpy as np

    from ateks.behaviors.parking import footprint_is_free

    pose = Pose2D(1.0, 1.0, math.pi / 2)  # 1.10 m along y, 0.65 m along x
    assert footprint_is_free(np.array([[1.0 + 0.325 + 0.03, 1.0]]), pose, 1.10, 0.65)
    assert not footprint_is_free(np.array([[1.0 + 0.325 + 0.01, 1.0]]), pose, 1.10, 0.65)
    assert footprint_is_free(np.array([[1.0, 1.0 + 0.55 + 0.03]]), pose, 1.10, 0.65)
    assert not footprint_is_free(np.array([[1.0, 1.0 + 0.55 + 0.01]]), pose, 1.10, 0.65)
    assert footprint_is_free(np.zeros((0, 2)), pose, 1.10, 0.65)


def test_the_sensed_face_is_the_line_of_points_next_to_the_node_and_needs_eight():
    import numpy as np

    from ateks.behaviors.parking import sensed_face

    ys = np.linspace(0.0, 1.0, 8)
    wall = np.column_stack((np.full(8, 3.0), ys))
    far = np.column_stack((np.full(8, 9.0), ys))
    a, b = sensed_face(np.vstack((wall, far)), node=(2.0, 0.5), reach=2.0, spread=1.5)
    assert sorted([a, b]) == [pytest.approx((3.0, 0.0)), pytest.approx((3.0, 1.0))]
    assert sensed_face(wall[:7], node=(2.0, 0.5), reach=2.0, spread=1.5) is None  # seven points
    assert sensed_face(wall, node=(0.5, 0.5), reach=2.0, spread=1.5) is None  # out of reach
    # 0.5 m from the wall's top point: in reach (distance counts x and y, each its own)
    assert sensed_face(wall, node=(3.5, 1.0), reach=1.5, spread=1.5) is not None


def parker():
    """Parking on a leg to teknopark's node 13 beside the outer wall, started, nothing sensed."""
    from ateks.behaviors.parking import Parking, ParkingParams
    from ateks.mission import Leg

    return started(Parking(ParkingParams()), Leg(kind="move_in_room", node="13", park="outer"))


def test_the_fallback_controller_stops_on_the_spot_turns_there_and_backs_to_a_spot_behind():
    behavior = parker()
    behavior.fallback = Pose2D(5.0, 2.0, 0.0)
    done = behavior._fallback(observation_at(Pose2D(5.02, 2.0, 0.0)))
    assert (done.v, done.w, done.outcome) == (0.0, 0.0, "parking_accomplished")
    turning = behavior._fallback(observation_at(Pose2D(5.02, 2.0, 0.2)))
    assert (turning.v, turning.outcome) == (0.0, None) and turning.w == pytest.approx(-0.2)
    behind = behavior._fallback(observation_at(Pose2D(6.0, 2.0, 0.0)))  # 1 m past it, facing away
    assert behind.v == pytest.approx(-0.25) and behind.outcome is None


def test_settled_on_the_line_the_parking_ends_standing():
    from ateks.behaviors.parking import Maneuver

    behavior = parker()
    line = Pose2D(5.0, 2.0, 0.0)
    behavior.maneuver, behavior.phase = Maneuver(line, Pose2D(3.0, 2.0, 0.0), 0.0, 1.0, 1.0), "settle"
    behavior.settle_from = -2.0
    done = behavior.step(observation_at(Pose2D(5.0, 2.0, 0.0)))
    assert (done.v, done.w, done.outcome) == (0.0, 0.0, "parking_accomplished")


def test_a_maneuver_whose_settling_run_is_blocked_is_not_taken():
    """From node 12 the shortest way onto the parking line by node 13 ends heading north; an
    obstacle 1.5 cm beyond where its settling run ends rules it out (the end of the run is
    checked, not a run from where the chair starts)."""
    import numpy as np

    behavior = parker()
    start = Pose2D(20.6, 2.4, math.atan2(1.8 - 2.4, 22.9 - 20.6))
    free = parker()
    free._plan(observation_at(start))
    assert free.maneuver is not None and free.maneuver.line.theta == pytest.approx(math.pi / 2)
    post = start.to_local(np.array([[23.1587, 3.0268 + 0.3 + 0.55 + 0.015]]))
    behavior._plan(observation_at(start, remembered=post))
    assert behavior.maneuver is None or behavior.maneuver.line.theta == pytest.approx(-math.pi / 2)
