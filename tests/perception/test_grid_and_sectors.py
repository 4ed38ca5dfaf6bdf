import math

import numpy as np
import pytest

from ateks.perception import PerceptionParams, grid_counts, sector_of_bearing, sector_table

P = PerceptionParams()


def cloud(*points, repeat=1):
    return np.repeat(np.array(points, dtype=np.float32), repeat, axis=0)


@pytest.mark.parametrize(
    ("x", "y", "cell"),
    [
        (3.9, 1.9, (0, 0)),  # far left corner
        (0.1, -1.9, (7, 7)),  # near right corner
        (4.0, 2.0, (0, 0)),  # exactly on the outer borders: still inside (floor of 0)
        (1.25, 0.25, (3, 5)),  # (2 - 0.25) / 0.5 = 3.5, (4 - 1.25) / 0.5 = 5.5
        (1.5, 0.5, (3, 5)),  # exactly on inner borders: floor((2-0.5)/0.5) = 3, floor(2.5/0.5) = 5
    ],
)
def test_eq6_cell_index(x, y, cell):
    counts = grid_counts(cloud((x, y, 0.5)), P).counts
    assert counts.sum() == 1
    assert counts[cell] == 1


@pytest.mark.parametrize(("x", "y"), [(0.0, 0.0), (4.01, 0.0), (1.0, -2.0), (1.0, 2.01), (-0.5, 0)])
def test_points_outside_the_grid_are_dropped(x, y):
    counts = grid_counts(cloud((x, y, 0.5)), P).counts
    assert counts.sum() == 0


def test_floor_points_and_points_above_the_chair_are_ignored():
    points = cloud((1.0, 0.0, 0.0), (1.0, 0.0, P.floor_cut - 0.01), (1.0, 0.0, P.height_cut + 0.01))
    grid = grid_counts(points, P)
    counts, clearance = grid.counts, grid.clearance
    assert counts.sum() == 0
    assert clearance == math.inf
    counts = grid_counts(
        cloud((1.0, 0.0, P.floor_cut + 0.01), (1.0, 0.0, P.height_cut - 0.01)), P
    ).counts
    assert counts.sum() == 2


def test_non_finite_points_are_ignored():
    counts = grid_counts(
        cloud((np.nan, 0.0, 0.5), (1.0, np.nan, 0.5), (1.0, 0.0, np.inf)), P
    ).counts
    assert counts.sum() == 0


def test_transform_into_robot_frame_before_binning():
    to_robot = np.eye(4)
    to_robot[:3, 3] = (1.0, 0.0, 0.0)  # sensor 1 m ahead of the centre of gravity
    counts = grid_counts(cloud((0.25, 0.25, 0.5)), P, to_robot).counts
    assert counts[3, 5] == 1


def test_clearance_is_distance_to_footprint():
    grid = grid_counts(cloud((0.55 + 0.3, 0.2, 0.5), (0.0, 0.325 + 0.2, 0.5)), P)
    assert grid.clearance == pytest.approx(0.2, abs=1e-6)  # the point beside the chair
    assert grid.ahead == pytest.approx(0.3, abs=1e-6)  # the point in front of it


def test_cells_under_alpha_are_not_occupied():
    points = cloud((1.25, 0.25, 0.5), repeat=P.alpha - 1)
    table = sector_table(grid_counts(points, P).counts, P, P.d_max)
    assert table.count.sum() == 0
    points = cloud((1.25, 0.25, 0.5), repeat=P.alpha)
    table = sector_table(grid_counts(points, P).counts, P, P.d_max)
    assert table.count.sum() == 1


def test_sector_of_one_occupied_cell_by_hand():
    # Cell (3, 5) has its centre at x = 1.25, y = 0.25: bearing 11.31 deg, range 1.2748 m.
    counts = np.zeros(P.grid_shape, dtype=np.int32)
    counts[3, 5] = 150
    table = sector_table(counts, P, P.d_max)
    expected_sector = math.floor((math.degrees(math.atan2(0.25, 1.25)) + 90) / 22.5)
    assert expected_sector == 4
    assert table.count.tolist() == [0, 0, 0, 0, 1, 0, 0, 0]
    assert table.mean_range[4] == pytest.approx(math.hypot(1.25, 0.25))
    assert table.bisector[4] == pytest.approx(math.radians(11.25))


def test_sector_mean_range_averages_its_cells():
    counts = np.zeros(P.grid_shape, dtype=np.int32)
    counts[3, 5] = counts[3, 4] = 100  # centres (1.25, 0.25) and (1.75, 0.25): both sector 4
    table = sector_table(counts, P, P.d_max)
    assert table.count[4] == 2
    assert table.mean_range[4] == pytest.approx(
        (math.hypot(1.25, 0.25) + math.hypot(1.75, 0.25)) / 2
    )


def test_cells_beyond_reach_do_not_enter_sectors():
    counts = np.zeros(P.grid_shape, dtype=np.int32)
    counts[3, 1] = 200  # centre (3.25, 0.25): beyond dmax = 2.5 m
    assert sector_table(counts, P, P.d_max).count.sum() == 0
    assert sector_table(counts, P, 4.0).count.sum() == 1


def test_sector_borders_go_counter_clockwise():
    assert sector_of_bearing(0.0, P) == 4
    assert sector_of_bearing(-math.pi / 2, P) == 0
    assert sector_of_bearing(math.pi / 2, P) == 7
    assert sector_of_bearing(math.radians(45.0), P) == 6
    assert sector_of_bearing(math.radians(-45.0), P) == 2


@pytest.mark.parametrize(("x", "y", "sector"), [(1.25, 1.25, 6), (1.25, -1.25, 2), (2.25, 0.25, 4)])
def test_cells_on_a_sector_border_go_to_the_counter_clockwise_sector(x, y, sector):
    """Cells whose centre bearing is exactly 45 degrees (or 0, for a row on the axis) are binned
    by the table the behaviors read, not only by ``sector_of_bearing``."""
    counts = grid_counts(cloud((x, y, 0.5), repeat=P.alpha), P).counts
    table = sector_table(counts, P, 4.0)
    assert table.count.tolist() == [int(k == sector) for k in range(P.sector_count)]


def test_params_reject_partial_cells():
    with pytest.raises(ValueError, match="whole number of cells"):
        PerceptionParams(grid_rx=2.1)
    with pytest.raises(ValueError, match="divide 180"):
        PerceptionParams(sector_angle_deg=25)


def test_a_lateral_sensor_offset_moves_points_across_the_grid():
    to_robot = np.eye(4)
    to_robot[:3, 3] = (0.0, 0.5, 0.0)  # sensor 0.5 m left of the centre of gravity
    counts = grid_counts(cloud((1.25, 0.25, 0.5)), P, to_robot).counts
    assert counts[2, 5] == 1  # y = 0.75: one cell further left than without the offset


def test_a_param_that_changes_the_grid_changes_its_key():
    """The tick grids its cloud once per grid_key: a param grid_counts reads but the key left out
    would hand one behavior another's grid."""
    from ateks.perception import grid_key

    rng = np.random.default_rng(4)
    points = np.column_stack((rng.uniform(0.7, 4.5, 4000), rng.uniform(-2.5, 2.5, 4000),
                              rng.uniform(0, 1.6, 4000))).astype(np.float32)  # fmt: skip
    base = PerceptionParams()
    reference = grid_counts(points, base)
    changed = {"grid_rx": 2.5, "grid_ry": 3.5, "cell_ux": 0.25, "cell_uy": 0.25, "floor_cut": 0.3,
               "height_cut": 1.0, "footprint_length": 3.0, "footprint_width": 3.0,
               "near_cell": 0.1, "near_extent_x": 2.0, "near_extent_y": 1.0,
               "alpha": 5, "d_max": 1.0, "near_min_points": 1, "sonar_cone_deg": 40.0}  # fmt: skip
    for name, value in changed.items():
        params = base.model_copy(update={name: value})
        grid = grid_counts(points, params)
        same = (grid.counts.shape == reference.counts.shape and grid.near.shape == reference.near.shape
                and np.array_equal(grid.counts, reference.counts) and np.array_equal(grid.near, reference.near)
                and grid.clearance == reference.clearance and grid.ahead == reference.ahead)  # fmt: skip
        assert same == (grid_key(params) == grid_key(base)), name
