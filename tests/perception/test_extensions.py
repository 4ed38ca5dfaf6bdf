"""The additions to the paper's algorithm: free headings, the near field and its memory."""

import math

import numpy as np
import pytest

from ateks.geometry import MountPose, Pose2D
from ateks.perception import (
    NearFieldMemory,
    PerceptionParams,
    free_distances,
    grid_counts,
    near_points,
    near_repulsion,
)

P = PerceptionParams()


def test_free_distance_along_headings_respects_the_chairs_width():
    obstacle = np.array([[2.0, 0.3]])
    free = free_distances(obstacle, np.radians([0.0, 30.0, -30.0]), half_width=0.4, limit=3.0)
    assert free[0] == pytest.approx(2.0)  # 0.3 m off the centreline is inside the 0.4 half-width
    assert free[1] == pytest.approx(3.0) and free[2] == pytest.approx(3.0)
    assert free_distances(np.zeros((0, 2)), np.zeros(3), 0.4, 2.5).tolist() == [2.5] * 3


def test_near_repulsion_pushes_away_from_the_nearest_point_per_direction():
    left = np.array([[0.0, 0.325 + 0.1], [0.0, 0.325 + 0.3]])
    push = near_repulsion(left, P, reach=0.5)
    assert push[1] == pytest.approx(-(1 - 0.1 / 0.5), abs=0.05)  # only the nearer one counts
    assert not near_repulsion(np.array([[3.0, 0.0]]), P, reach=0.5).any()


def test_near_points_are_cell_centres_with_enough_points():
    cloud = np.repeat(np.array([[1.02, -0.49, 0.5]], np.float32), P.near_min_points, axis=0)
    grid = grid_counts(cloud, P)
    points = near_points(grid.near, P)
    np.testing.assert_allclose(points, [[1.025, -0.475]])
    assert len(near_points(grid_counts(cloud[:-1], P).near, P)) == 0


def test_memory_keeps_what_left_the_view_and_forgets_what_is_gone():
    memory = NearFieldMemory(P, MountPose(x=0.35, z=1.0), math.radians(57))
    ahead = np.array([[1.8, 0.0]])
    memory.update(0.0, Pose2D(0.0, 0.0, 0.0), ahead)
    # Turn 90 degrees left: the point is now to the right, out of view, and still remembered.
    turned = Pose2D(0.0, 0.0, math.pi / 2)
    memory.update(0.5, turned, np.zeros((0, 2)))
    np.testing.assert_allclose(memory.robot_points(turned), [[0.0, -1.8]], atol=0.03)
    # Turn back: it is in view again and not seen, so it is forgotten (free-space carving).
    memory.update(1.0, Pose2D(0.0, 0.0, 0.0), np.zeros((0, 2)))
    assert len(memory.robot_points(Pose2D())) == 0


def test_memory_forgets_after_its_retention_time():
    memory = NearFieldMemory(P, MountPose(), math.radians(57))
    memory.update(0.0, Pose2D(), np.array([[0.3, 0.0]]))  # too close to be re-seen: no carving
    memory.update(P.memory_seconds - 0.1, Pose2D(), np.zeros((0, 2)))
    assert len(memory.points) == 1
    memory.update(P.memory_seconds + 0.1, Pose2D(), np.zeros((0, 2)))
    assert len(memory.points) == 0
