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
from ateks.perception.grid import near_heights
from ateks.perception.memory import sonar_audible
from ateks.sim.sonar import SonarSpec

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


def test_memory_forgets_near_a_person_everything_or_only_what_a_sonar_would_hear():
    """Where someone walks now, all that was remembered there was them; where someone stands,
    only what reaches down to the sonar ring (their legs): a table top above it stays."""
    def remembered(audible_only: bool) -> np.ndarray:
        memory = NearFieldMemory(P, MountPose(), math.radians(57))
        cells = np.array([[0.3, 0.0], [0.3, 0.1], [2.0, 2.0]])  # legs, a table's edge, far off
        memory.update(0.0, Pose2D(), cells, audible=np.array([True, False, True]))
        memory.forget_near(np.array([[0.3, 0.05]]), np.array([0.2]), audible_only)
        return memory.robot_points(Pose2D())

    np.testing.assert_allclose(remembered(False), [[2.0, 2.0]], atol=0.03)
    np.testing.assert_allclose(sorted(remembered(True).tolist()), [[0.3, 0.1], [2.0, 2.0]], atol=0.03)


def test_memory_forgets_after_its_retention_time_only_what_the_chair_is_not_beside():
    """A table top 0.3 m ahead (too close to be seen again, so never carved) stays while the chair
    is beside it, however long; something 1.5 m to the side (beyond the reach) goes after
    ``memory_seconds``, and the table top goes once the chair has backed away from it."""
    memory = NearFieldMemory(P, MountPose(), math.radians(57))
    empty, reach = np.zeros((0, 2)), P.memory_reach
    memory.update(0.0, Pose2D(), np.array([[0.3, 0.0], [0.0, 1.5]]), reach)
    memory.update(P.memory_seconds - 0.1, Pose2D(), empty, reach)
    assert len(memory.points) == 2
    memory.update(P.memory_seconds + 0.1, Pose2D(), empty, reach)
    np.testing.assert_allclose(memory.robot_points(Pose2D()), [[0.3, 0.0]], atol=0.03)
    memory.update(60.0, Pose2D(), empty, reach)
    assert len(memory.points) == 1
    backed = Pose2D(0.3 - reach - 0.05, 0.0, math.pi)  # facing away: nothing is in view
    memory.update(60.1, backed, empty, reach)
    assert len(memory.points) == 0


def test_memory_forgets_after_its_retention_time():
    memory = NearFieldMemory(P, MountPose(), math.radians(57))
    memory.update(0.0, Pose2D(), np.array([[0.3, 0.0]]))  # too close to be re-seen: no carving
    memory.update(P.memory_seconds - 0.1, Pose2D(), np.zeros((0, 2)))
    assert len(memory.points) == 1
    memory.update(P.memory_seconds + 0.1, Pose2D(), np.zeros((0, 2)))
    assert len(memory.points) == 0


def test_near_repulsion_takes_the_nearest_point_of_each_30_degree_bin_and_nothing_from_nowhere():
    """Bins are 30 degrees wide, edges at multiples of 30: points at 5 and 25 degrees are one
    direction, the nearer one pushes; at 25 and 35 degrees they are two."""
    def at(bearing_deg, distance):
        b = math.radians(bearing_deg)
        return [distance * math.cos(b), distance * math.sin(b)]

    one_bin = near_repulsion(np.array([at(5, 0.9), at(25, 1.0)]), P, reach=0.5)
    nearer = near_repulsion(np.array([at(5, 0.9)]), P, reach=0.5)
    np.testing.assert_allclose(one_bin, nearer)
    two_bins = near_repulsion(np.array([at(25, 0.9), at(35, 0.9)]), P, reach=0.5)
    assert np.hypot(*two_bins) > np.hypot(*near_repulsion(np.array([at(25, 0.9)]), P, reach=0.5)) + 0.05
    nothing = near_repulsion(np.zeros((0, 2)), P, reach=0.5)
    assert nothing.shape == (2,) and not nothing.any()


def test_the_near_grid_holds_whole_cells_and_its_first_cell_counts():
    assert P.near_shape == (50, 60)  # 2.5 m ahead and 2 x 1.5 m across, in 5 cm cells
    cloud = np.repeat(np.array([[0.01, -1.49, 0.5]], np.float32), P.near_min_points, axis=0)
    np.testing.assert_allclose(near_points(grid_counts(cloud, P).near, P), [[0.025, -1.475]])


def test_memory_keeps_what_is_too_near_for_the_kinect_to_see_again():
    """Within 1 m of the camera (inside the Kinect's 0.8 m minimum range and its margin) an unseen
    cell is not carved: the Kinect could not have seen it anyway."""
    memory = NearFieldMemory(P, MountPose(x=0.35, z=1.0), math.radians(57))
    memory.update(0.0, Pose2D(), np.array([[1.2, 0.0], [2.0, 0.0]]))  # 0.85 m and 1.65 m ahead
    memory.update(0.5, Pose2D(), np.zeros((0, 2)))
    np.testing.assert_allclose(memory.robot_points(Pose2D()), [[1.2, 0.0]], atol=0.03)


def test_a_point_just_behind_the_centre_is_not_in_the_near_field_and_new_memory_is_empty():
    """The near field starts at the chair's centre: a point 2 cm behind it is nowhere in the grid
    (not wrapped round to its far end)."""
    cloud = np.repeat(np.array([[-0.02, 0.0, 0.5]], np.float32), 2 * P.near_min_points, axis=0)
    assert not grid_counts(cloud, P).near.any()
    assert len(NearFieldMemory(P, MountPose(), math.radians(57)).robot_points(Pose2D())) == 0


KINECT = MountPose(x=0.35, z=1.0, tilt=math.radians(15.0))
VFOV = math.radians(43.0)


def test_a_near_cell_keeps_the_height_of_its_lowest_and_highest_point():
    cloud = np.array([[1.02, -0.49, z] for z in (0.3, 0.9, 0.5, 0.45, 0.7)], np.float32)
    np.testing.assert_allclose(near_heights(grid_counts(cloud, P), P), [[0.3, 0.9]], atol=1e-6)


def test_a_sonar_hears_what_reaches_its_height_from_above_and_down_to_it_or_out_of_view():
    """The ring listens at 0.4 m. A person 1.6 m ahead, seen from 0.15 m to 1.3 m, is heard; so
    is a person 1.2 m ahead, seen from 0.45 m up: the bottom of the Kinect's view lies 0.37 m
    above the floor there, 0.85 m from the camera (0.47 m with the 0.1 m slack). A table top
    at 0.7-0.75 m, a box 0.35 m high, and a top at 0.55-0.6 m 1.6 m out (where the view reaches
    the floor, so only 0.1 m above the ring counts), no sonar hears."""
    points = np.array([[1.6, 0.0], [1.2, 0.0], [1.6, 0.5], [1.6, -0.5], [1.6, 0.8]])
    heights = np.array([[0.15, 1.3], [0.45, 1.3], [0.7, 0.75], [0.12, 0.35], [0.55, 0.6]])
    heard = sonar_audible(points, heights, KINECT, VFOV, 0.4, P.sonar_slack)
    assert heard.tolist() == [True, True, False, False, False]


def test_a_sonar_hears_the_whole_of_a_blob_most_of_which_it_hears_and_never_a_table_top_by_its_legs():
    """A person's blob 1.2 m ahead: its edge cell holds a few points from 0.6 m up, which alone no
    sonar hears, yet it is heard with the rest. A table top 1.6 m out (0.7-0.75 m, a leg to the
    floor at one corner) stays unheard but for the leg; cell by cell the person's edge is unheard."""
    person = np.array([[1.2, y] for y in (-0.1, -0.05, 0.0, 0.05, 0.1)])
    person_heights = np.array([[0.45, 1.2]] * 4 + [[0.6, 0.9]])
    table = np.array([[1.6 + 0.05 * i, 0.6 + 0.05 * j] for i in range(6) for j in range(6)])
    table_heights = np.tile([0.7, 0.75], (len(table), 1))
    table_heights[0] = (0.05, 0.75)  # the leg under its corner
    points, heights = np.concatenate((person, table)), np.concatenate((person_heights, table_heights))
    whole = sonar_audible(points, heights, KINECT, VFOV, 0.4, P.sonar_slack, P.audible_cell, P.audible_share)
    assert whole[:5].all() and whole[5] and not whole[6:].any()
    by_cell = sonar_audible(points, heights, KINECT, VFOV, 0.4, P.sonar_slack)
    assert not by_cell[4] and by_cell[:4].all()


def test_a_sonar_that_hears_nothing_where_a_person_stood_clears_them_but_never_what_it_cannot_hear():
    """Beside the chair (where the Kinect never looks again) the memory keeps a person who stood
    there and a table top, however long the chair stands. The left sonar, looking through both
    and hearing nothing within its reach, clears the person's cell, never the table top's; an
    echo nearer than the cell (something between) clears nothing."""
    ring = SonarSpec()
    mounts = ring.mount_array()
    left = [m.name for m in ring.mounts].index("left")
    along = mounts[left, :2] + 0.6 * np.array([math.cos(mounts[left, 2]), math.sin(mounts[left, 2])])
    cells = np.array([along, along + [0.3, 0.0]])

    def remembered(ranges):
        memory = NearFieldMemory(P, KINECT, math.radians(57))
        memory.update(0.0, Pose2D(), cells, P.memory_reach, np.array([True, False]))
        memory.update(30.0, Pose2D(), np.zeros((0, 2)), P.memory_reach)
        memory.carve_sonar(Pose2D(), mounts, ranges)
        return memory.robot_points(Pose2D())

    silent = np.full(len(mounts), np.nan)
    np.testing.assert_allclose(remembered(silent), cells[1:], atol=0.03)
    echo = silent.copy()
    echo[left] = 0.5
    assert len(remembered(echo)) == 2
    echo[left] = 0.6 + P.carve_margin + 0.06
    np.testing.assert_allclose(remembered(echo), cells[1:], atol=0.03)


def test_a_cloud_counted_in_two_partial_grids_merges_to_the_one_pass_counts():
    """Above PARALLEL_MIN_POINTS the cloud is counted in a partial grid per thread and the
    partials merged: the counts, the near field with its cells' heights and both gaps are the
    one-pass ones (two chunks, whatever number of threads runs them)."""
    from ateks.perception.grid import _count_cells, _count_cells_serial

    rng = np.random.default_rng(3)
    n = 20_000
    cloud = np.column_stack((rng.uniform(-1, 4, n), rng.uniform(-2, 2, n), rng.uniform(0, 1.6, n))).astype(np.float32)
    nx, ny = P.grid_shape
    nfx, nfy = P.near_shape
    geometry = (P.grid_rx, P.grid_ry, P.cell_ux, P.cell_uy, P.floor_cut, P.height_cut,
                P.footprint_length / 2, P.footprint_width / 2, nx, ny, P.near_cell, nfx, nfy)  # fmt: skip
    one = _count_cells_serial(cloud, np.eye(4), False, *geometry)
    two = _count_cells(cloud, np.eye(4), False, *geometry, 2)
    for a, b in zip(one[:4], two[:4], strict=True):
        np.testing.assert_array_equal(a, b)
    assert one[4:] == pytest.approx(two[4:])
    seen = one[1] > 0
    assert seen.any() and (one[2][seen] <= one[3][seen]).all() and np.isinf(one[2][~seen]).all()
