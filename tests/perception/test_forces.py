import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from ateks.geometry import Pose2D
from ateks.perception import (
    PerceptionParams,
    attraction,
    goal_in_robot_frame,
    goal_reached,
    perceive,
    point_repulsion,
    resultant,
    sector_repulsion,
    sector_table,
    sonar_points,
    velocity_command,
)

P = PerceptionParams()


def block(x, y, n=400):
    """A dense obstacle cloud around (x, y) at knee height, robot frame."""
    rng = np.random.default_rng(1)
    pts = np.column_stack(
        (x + rng.uniform(-0.05, 0.05, n), y + rng.uniform(-0.05, 0.05, n), np.full(n, 0.5))
    )
    return pts.astype(np.float32)


def command_toward(goal_robot, cloud):
    percept = perceive(cloud, P)
    return velocity_command(resultant(attraction(goal_robot), percept.repulsion, P), P), percept


def test_eq3_single_sector_by_hand():
    counts = np.zeros(P.grid_shape, dtype=np.int32)
    counts[3, 5] = 100
    force = sector_repulsion(sector_table(counts, P, P.d_max), P.d_max)
    magnitude = 1 - math.hypot(1.25, 0.25) / 2.5
    bisector = math.radians(11.25)
    np.testing.assert_allclose(
        force, [-magnitude * math.cos(bisector), -magnitude * math.sin(bisector)]
    )


def test_obstacle_ahead_left_pushes_right_and_slows():
    (v, w), percept = command_toward(np.array([5.0, 0.0]), block(1.3, 0.3))
    assert percept.repulsion[1] < 0  # pushed toward the right (negative y)
    assert percept.repulsion[0] < 0  # and back
    assert w < 0  # turns right, away from the obstacle
    assert v < P.v_max


def test_force_grows_as_obstacle_approaches_and_vanishes_beyond_dmax():
    magnitudes = []
    for x in (3.4, 2.6, 2.1, 1.6, 1.1, 0.6):
        magnitudes.append(float(np.hypot(*perceive(block(x, 0.2), P).repulsion)))
    assert magnitudes[0] == 0.0 and magnitudes[1] == 0.0  # cell centres beyond dmax = 2.5 m
    assert all(b > a for a, b in zip(magnitudes[1:], magnitudes[2:], strict=False))


def test_goal_straight_ahead_without_obstacles_is_full_speed():
    (v, w), _ = command_toward(np.array([3.0, 0.0]), np.zeros((0, 3), np.float32))
    assert v == pytest.approx(P.v_max)
    assert w == 0.0


def test_goal_behind_turns_at_wmax_with_little_forward_speed():
    # Straight behind turns left (docs/perception.md); either side of it, the shorter way round.
    for goal, side in (([-3.0, 0.0], 1), ([-3.0, 0.2], 1), ([-3.0, -0.2], -1)):
        (v, w), _ = command_toward(np.array(goal), np.zeros((0, 3), np.float32))
        assert w == pytest.approx(side * P.w_max)
        assert v <= 0.05 * P.v_max


def test_eq5_goal_expressed_in_robot_frame():
    pose = Pose2D(1.0, 1.0, math.pi / 2)
    np.testing.assert_allclose(goal_in_robot_frame(pose, 1.0, 3.0), [2.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(attraction(np.array([3.0, 4.0])), [0.6, 0.8])
    np.testing.assert_allclose(attraction(np.zeros(2)), [0.0, 0.0])


def test_goal_reached_inside_epsilon():
    assert goal_reached(Pose2D(0.0, 0.0), 0.3, 0.3, P.epsilon)
    assert not goal_reached(Pose2D(0.0, 0.0), 0.4, 0.4, P.epsilon)


@given(st.floats(-10, 10), st.floats(-10, 10))
def test_velocity_command_always_within_limits(fx, fy):
    v, w = velocity_command(np.array([fx, fy]), P)
    assert 0.0 <= v <= P.v_max
    assert abs(w) <= P.w_max
    assert math.isfinite(v) and math.isfinite(w)


def test_sonar_echoes_become_weighted_points_and_nan_is_no_echo():
    mounts = np.array([[0.55, 0.0, 0.0], [0.0, 0.325, math.pi / 2], [0.0, -0.325, -math.pi / 2]])
    points, weights = sonar_points(np.array([1.0, np.nan, 0.5]), mounts, np.array([0.5, 1.0, 2.0]))
    np.testing.assert_allclose(points, [[1.55, 0.0], [0.0, -0.825]], atol=1e-12)
    np.testing.assert_allclose(weights, [0.5, 2.0])


def test_side_sonar_pushes_away_scaled_by_reliability():
    left_wall = np.array([[0.0, 0.9]])
    weak = point_repulsion(left_wall, np.array([0.5]), P.d_max)
    strong = point_repulsion(left_wall, np.array([1.0]), P.d_max)
    assert strong[1] < weak[1] < 0
    assert strong[1] == pytest.approx(-(1 - 0.9 / 2.5))


def test_collision_check_uses_the_nearest_reading():
    mounts = np.array([[0.55, 0.0, 0.0]])
    percept = perceive(np.zeros((0, 3), np.float32), P, sonar_ranges=np.array([0.25]),
                       sonar_mounts=mounts)  # fmt: skip
    assert percept.clearance == pytest.approx(0.25) and percept.ahead == pytest.approx(0.25)
    assert percept.violates(0.3) and not percept.violates(0.2)
    assert percept.violates(0.2, stopping_distance=0.1)  # too close to stop in time
    all_nan = perceive(np.zeros((0, 3), np.float32), P, sonar_ranges=np.array([np.nan]),
                       sonar_mounts=mounts)  # fmt: skip
    assert all_nan.clearance == math.inf
    assert np.all(np.isfinite(all_nan.repulsion))


def test_an_echo_at_zero_range_pushes_nowhere_rather_than_nan():
    push = point_repulsion(np.array([[0.0, 0.0], [0.5, 0.0]]), np.array([1.0, 1.0]), reach=2.5)
    assert np.isfinite(push).all()
    np.testing.assert_allclose(push, [-(1 - 0.5 / 2.5), 0.0])


def test_a_repulsion_under_unit_size_is_not_inflated():
    np.testing.assert_allclose(resultant(np.zeros(2), np.array([0.3, -0.4]), P), [0.3, -0.4])
    np.testing.assert_allclose(resultant(np.zeros(2), np.array([3.0, -4.0]), P), [0.6, -0.8])


def test_the_collision_check_is_strict_at_its_distances_and_a_percept_is_shared_read_only():
    """Closer than min_distance (plus stopping distance ahead) violates; exactly at it does not.
    Every behavior reads the same Percept in a tick, so none may change it for the others."""
    import dataclasses

    percept = perceive(np.zeros((0, 3), np.float32), P)
    at_edge = dataclasses.replace(percept, kinect_ahead=0.75, kinect_clearance=0.5)
    assert not at_edge.violates(0.5, 0.25)
    assert dataclasses.replace(at_edge, kinect_ahead=0.7499).violates(0.5, 0.25)
    assert dataclasses.replace(at_edge, kinect_clearance=0.4999).violates(0.5, 0.25)
    with pytest.raises(dataclasses.FrozenInstanceError):
        percept.reach = 1.0


def test_an_echo_beyond_reach_pushes_nothing_and_never_pulls():
    push = point_repulsion(np.array([[3.0, 0.0], [0.0, -4.0]]), np.array([1.0, 1.0]), reach=2.5)
    np.testing.assert_array_equal(push, [0.0, 0.0])


def test_footprint_clearance_measures_from_the_rectangle():
    """Beside the chair (within its length) the gap is lateral only; ahead it is longitudinal and
    also the gap ahead; off a corner it is the distance to the corner."""
    from ateks.perception.forces import footprint_clearance

    assert footprint_clearance(np.array([[0.0, 0.525]]), P) == pytest.approx((0.2, math.inf))
    assert footprint_clearance(np.array([[1.0, 0.1]]), P) == pytest.approx((0.45, 0.45))
    corner = footprint_clearance(np.array([[0.85, -0.725]]), P)
    assert corner == pytest.approx((0.5, math.inf))


def test_the_force_sums_are_numpys_sums_to_the_bit():
    """Sector forces are summed in numba the way np.sum sums (pairwise), so a speed-up cannot move
    a force by a rounding: the golden runs hold the same bits."""
    from ateks.perception.numsum import pairwise_sum

    rng = np.random.default_rng(5)
    for n in [*range(0, 140), 255, 256, 257, 511, 1000, 1031]:
        values = rng.normal(size=n) * 10.0 ** rng.uniform(-3, 3, size=n)
        assert 0.0 + pairwise_sum(values, 0, n) == np.sum(values), n
