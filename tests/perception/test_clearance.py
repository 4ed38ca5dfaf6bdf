"""The one clearance model: the footprint swept along a command, and sonar echoes as cones."""

import math

import numpy as np
import pytest

from ateks.perception import (
    PerceptionParams,
    berth_margin,
    heard_past,
    into_walls,
    sonar_bearings,
    sonar_cone_points,
    swept_clearances,
)
from ateks.perception.clearance import points_after

P = PerceptionParams()  # footprint 1.10 x 0.65 m


def test_driving_at_a_point_ahead_uses_up_the_gap():
    ahead = np.array([[1.55, 0.0]])  # 1.0 m in front of the chair's front
    straight, back = swept_clearances(ahead, [(0.5, 0.0), (-0.5, 0.0)], 1.0, P)
    assert straight == pytest.approx(0.5)
    # moving away, the least gap is at the first instant sampled (1/6 of the horizon)
    assert back == pytest.approx(1.0 + 0.5 / 6)


def test_turning_in_place_sweeps_the_corners_into_a_point_beside_the_chair():
    beside = np.array([[0.45, -0.45]])  # just outside the right side, near the front corner
    still, spin = swept_clearances(beside, [(0.0, 0.0), (0.0, -0.4)], 1.0, P)
    assert still == pytest.approx(0.125)
    assert spin < 0.01  # the front right corner swings through it (sampled at 6 instants)


def test_a_turn_on_the_spot_keeps_the_leg_minimum_from_a_plan_wall_and_the_berth_from_the_rest():
    """A point 0.16 m off the right side near the rear: a left turn for 0.5 s swings the rear
    corner to 0.06 m of it. On a plan wall it keeps the 0.03 m minimum (room 0.03 m to spare);
    off every wall it must keep the 0.1 m berth (0.04 m short); a right turn swings away."""
    point = np.array([[-0.45, -0.325 - 0.16]])
    turn = (0.0, 0.4)
    gap = swept_clearances(point, [turn], 0.5, P)[0]
    assert 0.04 < gap < 0.08
    on_wall = np.array([[-0.45, -0.325 - 0.16 - 0.1], [-0.40, -0.325 - 0.16 - 0.05]])
    assert berth_margin(point, on_wall, turn, 0.5, P, 0.03, 0.1) == pytest.approx(gap - 0.03)
    assert berth_margin(point, np.zeros((0, 2)), turn, 0.5, P, 0.03, 0.1) == pytest.approx(gap - 0.1)
    far_wall = on_wall - [0.0, 0.1]  # 0.15 m and more from the point: not the point's wall
    assert berth_margin(point, far_wall, turn, 0.5, P, 0.03, 0.1) == pytest.approx(gap - 0.1)
    assert berth_margin(point, np.zeros((0, 2)), (0.0, -0.4), 0.5, P, 0.03, 0.1) > 0.05
    # A berth below the minimum is the minimum; nothing sensed leaves all the room there is.
    assert berth_margin(point, np.zeros((0, 2)), turn, 0.5, P, 0.05, 0.0) == pytest.approx(gap - 0.05)
    assert berth_margin(np.zeros((0, 2)), on_wall, turn, 0.5, P, 0.03, 0.1) == math.inf


def test_nothing_sensed_is_clear_for_every_command():
    assert np.isinf(swept_clearances(np.zeros((0, 2)), [(0.3, 0.1), (0.0, 0.0)], 1.0, P)).all()


def test_an_echo_spreads_across_its_cone_at_its_range():
    mounts = np.array([[0.3, 0.325, math.pi / 2], [0.55, 0.0, 0.0]])
    points = sonar_cone_points(np.array([0.5, np.nan]), mounts, cone_deg=20.0, spread=5)
    assert points.shape == (5, 2)  # the silent sonar adds nothing
    ranges = np.hypot(points[:, 0] - 0.3, points[:, 1] - 0.325)
    np.testing.assert_allclose(ranges, 0.5)
    bearings = np.degrees(np.arctan2(points[:, 1] - 0.325, points[:, 0] - 0.3))
    np.testing.assert_allclose(bearings, [80, 85, 90, 95, 100])


def test_a_left_turn_sweeps_closer_to_a_point_ahead_left_than_to_its_mirror():
    left, right = np.array([[1.6, 0.7]]), np.array([[1.6, -0.7]])
    command = [(0.5, 0.4)]
    assert swept_clearances(left, command, 1.5, P)[0] < swept_clearances(right, command, 1.5, P)[0] - 0.1


def test_points_after_a_straight_drive_and_a_quarter_circle():
    ahead = np.array([[2.0, 0.5]])
    np.testing.assert_allclose(points_after(ahead, 0.5, 0.0, 2.0), [[1.0, 0.5]])
    # v / w = 1 m for a quarter turn left: the chair ends at (1, 1) facing +y.
    seen = np.array([[1.0, 2.0], [3.0, 1.0]])
    np.testing.assert_allclose(points_after(seen, 0.5, 0.5, math.pi), [[1.0, 0.0], [0.0, -2.0]],
                               atol=1e-12)  # fmt: skip


def test_an_echo_spreads_across_five_points_by_default():
    points = sonar_cone_points(np.array([1.0]), np.array([[0.0, 0.0, 0.0]]), cone_deg=20.0)
    np.testing.assert_allclose(np.degrees(np.arctan2(points[:, 1], points[:, 0])), [-10, -5, 0, 5, 10])


def reference_gap(points, v, w, times):
    """The swept gap by the definition: integrate the unicycle, move each point into the chair's
    frame at each instant, measure its distance from the footprint rectangle."""
    best = math.inf
    for t in times:
        theta = w * t
        if abs(w) < 1e-12:
            x, y = v * t, 0.0
        else:
            x, y = v / w * math.sin(theta), v / w * (1 - math.cos(theta))
        for px, py in points:
            dx, dy = px - x, py - y
            lx = math.cos(theta) * dx + math.sin(theta) * dy
            ly = -math.sin(theta) * dx + math.cos(theta) * dy
            best = min(best, math.hypot(max(abs(lx) - 0.55, 0.0), max(abs(ly) - 0.325, 0.0)))
    return best


def test_swept_clearances_and_points_after_match_the_definition_on_random_motions():
    rng = np.random.default_rng(7)
    for _ in range(200):
        points = rng.uniform(-2.5, 2.5, (3, 2))
        v, w = rng.uniform(-0.5, 0.5), rng.choice([0.0, rng.uniform(-0.8, 0.8)])
        horizon = rng.uniform(0.3, 2.0)
        (swept,) = swept_clearances(points, [(v, w)], horizon, P)
        assert swept == pytest.approx(reference_gap(points, v, w, np.linspace(0, horizon, 7)[1:]), abs=1e-9)
        moved = points_after(points, v, w, horizon)
        for (px, py), (mx, my) in zip(points, moved, strict=True):
            theta = w * horizon
            x, y = (v * horizon, 0.0) if w == 0 else (v / w * math.sin(theta), v / w * (1 - math.cos(theta)))
            expected = (math.cos(theta) * (px - x) + math.sin(theta) * (py - y),
                        -math.sin(theta) * (px - x) + math.cos(theta) * (py - y))  # fmt: skip
            assert (mx, my) == pytest.approx(expected, abs=1e-9)


def test_sonar_bearings_are_each_points_distance_and_angle_off_each_sonars_axis():
    """A point 0.5 m straight out of a front sonar is on its axis; the same point seen from a sonar
    facing back lies 180 degrees off (the wrap keeps it within [0, pi]); 0.5 m at 30 degrees off."""
    mounts = np.array([[0.55, 0.0, 0.0], [-0.55, 0.0, math.pi]])
    points = np.array([[1.05, 0.0], [0.55 + 0.5 * math.cos(math.radians(-30)), 0.5 * math.sin(math.radians(-30))]])
    distance, off_axis = sonar_bearings(points, mounts)
    assert distance[:, 0] == pytest.approx([0.5, 0.5])
    assert distance[0, 1] == pytest.approx(1.6)
    assert off_axis[:, 0] == pytest.approx([0.0, math.radians(30)])
    assert off_axis[0, 1] == pytest.approx(math.pi)


def test_a_motion_is_into_a_wall_where_it_comes_within_the_berth_and_nearer_than_now():
    """A wall across the way 0.3 m before the front: driving at it for a second comes within a
    0.1 m berth; backing off does not; alongside a wall 2 cm off the side, already inside the
    berth, driving straight on keeps the gap (a pose error put it there: not into it), but a
    turn either way is into it: toward it the front corner swings in, away from it the rear."""
    across = np.column_stack((np.full(41, 0.85), np.linspace(-1, 1, 41)))
    assert into_walls(across, np.array([(0.5, 0.0), (-0.5, 0.0)]), 1.0, P, 0.1, 0.001).tolist() == [True, False]
    beside = np.column_stack((np.linspace(-2, 2, 81), np.full(81, -0.345)))
    motions = np.array([(0.2, 0.0), (0.2, -0.3), (0.2, 0.3)])
    assert into_walls(beside, motions, 0.5, P, 0.1, 0.001).tolist() == [False, True, True]
    assert into_walls(np.zeros((0, 2)), motions, 0.5, P, 0.1, 0.001).tolist() == [False, False, False]


def test_a_point_is_heard_past_only_on_a_sonar_axis_and_short_of_its_echo():
    """The front sonar (0.55, 0), yaw 0: a point 0.15 m ahead of it is heard past by an echo at
    0.21 m with 5 cm to spare, not at 0.19 m, and not by a sonar that heard nothing; 10 degrees
    off its axis a 10 degree band does not reach it."""
    mounts = np.array([[0.55, 0.0, 0.0]])
    on_axis = np.array([[0.70, 0.0]])
    off_axis = np.array([[0.55 + 0.15 * math.cos(math.radians(10)), 0.15 * math.sin(math.radians(10))]])
    heard = [heard_past(on_axis, np.array([echo]), mounts, 10.0, 0.05)[0] for echo in (0.21, 0.19, np.nan)]
    assert heard == [True, False, False]
    assert not heard_past(off_axis, np.array([2.0]), mounts, 10.0, 0.05)[0]
    assert heard_past(np.zeros((0, 2)), np.array([2.0]), mounts, 10.0, 0.05).shape == (0,)

