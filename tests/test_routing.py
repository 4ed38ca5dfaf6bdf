"""Routes through sensed obstacles: exact clearances, routes that keep them, clean refusals."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ateks.navigation.routing import ClearanceGrid, RouteCosts, carrot, plan_route


def wall(a: tuple[float, float], b: tuple[float, float], spacing: float = 0.05) -> np.ndarray:
    count = math.ceil(math.dist(a, b) / spacing) + 1
    t = np.linspace(0.0, 1.0, count)[:, None]
    return np.asarray(a) + t * (np.asarray(b) - np.asarray(a))


def wall_with_gap(gap: float) -> np.ndarray:
    """A wall across x = 3, beyond the search box, with an opening of ``gap`` centred at y = 1."""
    return np.vstack((wall((3.0, -5.0), (3.0, 1.0 - gap / 2)), wall((3.0, 1.0 + gap / 2), (3.0, 5.0))))


def point_clearance(route: np.ndarray, obstacles: np.ndarray) -> float:
    dense = np.vstack([np.linspace(a, b, 20) for a, b in zip(route[:-1], route[1:], strict=True)])
    return float(np.min(np.hypot(*(dense[:, None, :] - obstacles[None]).transpose(2, 0, 1))))


def test_clearance_is_within_a_quarter_cell_times_root_two_of_the_true_distance():
    rng = np.random.default_rng(4)
    obstacles = rng.uniform(0.0, 4.0, (40, 2))
    grid = ClearanceGrid.build(obstacles, (0.0, 0.0), (4.0, 4.0), 0.1)
    probes = rng.uniform(0.0, 4.0, (500, 2))
    rows, cols = grid.index(probes)
    centres = grid.centres(rows, cols)
    truth = np.min(np.hypot(*(centres[:, None, :] - obstacles[None]).transpose(2, 0, 1)), axis=1)
    assert np.max(np.abs(grid.at(probes) - truth)) <= 0.1 / 4 * math.sqrt(2) + 1e-9


def test_route_goes_through_the_gap_and_keeps_its_clearance():
    obstacles = wall_with_gap(1.4)
    grid = ClearanceGrid.build(obstacles, (-1.0, -4.0), (7.0, 4.0), 0.1)
    costs = RouteCosts.build(grid, (0.0, -2.0), blocked=0.45, comfort=0.7)
    route = plan_route(costs, (0.0, -2.0), (6.0, -2.0))
    assert route is not None
    assert tuple(route[0]) == (0.0, -2.0) and tuple(route[-1]) == (6.0, -2.0)
    crossing = route[np.argmin(np.abs(route[:, 0] - 3.0))]
    assert abs(crossing[1] - 1.0) < 0.15
    assert point_clearance(route, obstacles) >= 0.45 - 0.02


def test_no_route_through_a_gap_narrower_than_the_chair_needs():
    grid = ClearanceGrid.build(wall_with_gap(0.8), (-1.0, -3.0), (7.0, 3.0), 0.1)
    costs = RouteCosts.build(grid, (0.0, 0.0), blocked=0.45, comfort=0.7)
    assert plan_route(costs, (0.0, 0.0), (6.0, 0.0)) is None


def test_a_chair_already_too_close_can_still_leave():
    obstacles = wall((0.0, -2.0), (0.0, 2.0))
    grid = ClearanceGrid.build(obstacles, (-1.0, -3.0), (5.0, 3.0), 0.1)
    start = (0.3, 0.0)  # 0.3 m from the wall, under the 0.45 m a route keeps
    route = plan_route(RouteCosts.build(grid, start, 0.45, 0.7), start, (4.0, 0.0))
    assert route is not None and route[-1][0] == 4.0


def test_open_floor_costs_its_length_and_tight_floor_costs_more():
    grid = ClearanceGrid.build(wall((0.0, 0.5), (6.0, 0.5)), (-1.0, -3.0), (7.0, 3.0), 0.1)
    costs = RouteCosts.build(grid, (0.0, -2.0), blocked=0.3, comfort=0.6)
    open_floor = np.array([(0.0, -2.0), (5.0, -2.0)])
    tight = np.array([(0.0, 0.1), (5.0, 0.1)])  # 0.4 m from the wall: between blocked and comfort
    assert costs.of(open_floor) == pytest.approx(5.0)
    assert costs.of(tight) > 1.5 * costs.of(open_floor)


def test_carrot_is_the_farthest_point_in_sight_within_the_lookahead():
    route = np.array([(0.0, 0.0), (0.5, 0.0), (1.0, 0.0), (1.0, 0.5), (1.0, 1.0), (1.0, 2.0)])
    open_floor = ClearanceGrid.build(np.zeros((0, 2)), (-1.0, -1.0), (3.0, 3.0), 0.05)
    assert carrot(open_floor, route, lookahead=1.6, blocked=0.2) == (1.0, 0.5)
    # an obstacle beside the corner hides (1, 0.5) from the start, not (1, 0)
    corner = ClearanceGrid.build(np.array([(0.6, 0.45)]), (-1.0, -1.0), (3.0, 3.0), 0.05)
    assert carrot(corner, route, lookahead=1.6, blocked=0.2) == (1.0, 0.0)


def test_a_thick_walls_points_run_round_its_ends_as_the_simulator_builds_it():
    """A 0.6 m shelf drawn from (0, 0) to (0, 5) stands from y = -0.3 to 5.3 in the simulator."""
    import numpy as np

    from ateks.plan import PlanWall

    outline = PlanWall("shelf", ((0.0, 0.0), (0.0, 5.0)), 0.6).outline()
    points = np.array([point for face in outline for point in face])
    assert points[:, 1].min() == -0.3 and points[:, 1].max() == 5.3
    assert len(outline) == 4  # two faces and two ends
    closed = PlanWall("room", ((0, 0), (4, 0), (4, 4), (0, 4), (0, 0)), 0.2).outline()
    assert len(closed) == 8  # a closed polyline has no ends


def test_sensed_points_on_a_walls_face_are_the_wall_and_others_are_kept():
    import numpy as np

    from ateks.navigation.routing import KnownWalls

    walls = KnownWalls(np.array([(x, 0.0) for x in np.linspace(0.0, 5.0, 101)]))
    sensed = np.array([(1.0, 0.04), (2.0, -0.08), (3.0, 0.5)])
    merged = walls.with_sensed(sensed)
    assert len(merged) == 101 + 1 and tuple(merged[-1]) == (3.0, 0.5)
    assert walls.distance(2.5, 0.3) == 0.3


def test_segment_clearance_looks_at_the_segment_points():
    """The one-loop segment clearance reads the cells under geometry.segment_points' points."""
    from ateks.geometry import segment_points

    rng = np.random.default_rng(8)
    grid = ClearanceGrid.build(rng.uniform(-5, 5, (60, 2)), (-4, -4), (4, 4), 0.1)
    for _ in range(200):
        a, b = tuple(rng.uniform(-6, 6, 2)), tuple(rng.uniform(-6, 6, 2))
        assert grid.segment_clearance(a, b) == float(grid.at(segment_points(a, b, 0.05)).min())
