"""The footprint lattice: manoeuvres that turn before a 1 m aisle, back out of a dead end, keep
their margins exactly, and none through a gap the chair does not fit."""

import math

import numpy as np
import pytest

from ateks.files.resources import REPO_ROOT
from ateks.navigation.lattice import (
    FORWARD,
    REVERSE,
    TURN,
    FootprintLattice,
    LatticeParams,
    heading_index,
)
from ateks.navigation.routing import ClearanceGrid
from ateks.plan import BuildingPlan
from ateks.sim.world import load_world

PARAMS = LatticeParams(length=1.1, width=0.65, side_margin=0.09, end_margin=0.16, comfort=0.1,
                       speed=0.3, reverse_speed=0.15, turn_rate=0.4)  # fmt: skip


def lattice_of(points: np.ndarray, params: LatticeParams = PARAMS) -> FootprintLattice:
    lower, upper = points.min(axis=0) - 0.1, points.max(axis=0) + 0.1
    return FootprintLattice(points, ClearanceGrid.build(points, tuple(lower), tuple(upper), 0.05), params)


@pytest.fixture(scope="module")
def aisles() -> np.ndarray:
    """Wall points of worlds/aisles: three shelves, two 1.1 m dead-end aisles."""
    return BuildingPlan.from_world(load_world(REPO_ROOT / "worlds" / "aisles" / "world.yaml")).wall_points()


def gaps(points: np.ndarray, poses: np.ndarray, params: LatticeParams = PARAMS) -> np.ndarray:
    """Each pose's least gap from its rounded rectangle (side margin all round, the end margin
    along its length) to the points, by brute force: the rectangle's own gap less the margin."""
    half_l = params.length / 2 + params.end_margin - params.side_margin
    out = []
    for x, y, theta in poses:
        dx, dy = points[:, 0] - x, points[:, 1] - y
        u = np.abs(math.cos(theta) * dx + math.sin(theta) * dy) - half_l
        v = np.abs(-math.sin(theta) * dx + math.cos(theta) * dy) - params.width / 2
        out.append(np.hypot(np.maximum(u, 0), np.maximum(v, 0)).min())
    return np.array(out)


def test_a_manoeuvre_turns_on_the_open_floor_and_drives_straight_into_a_1_m_aisle(aisles):
    manoeuvre = lattice_of(aisles).plan((1.5, 6.5, math.pi), (3.85, 1.2), 0.25)
    assert manoeuvre is not None
    assert gaps(aisles, manoeuvre.poses).min() >= PARAMS.side_margin - 1e-9
    in_aisle = manoeuvre.poses[:, 1] < 4.6
    assert in_aisle.any()
    assert set(manoeuvre.moves[in_aisle]) == {FORWARD}  # no turn inside the aisle
    assert np.allclose(np.cos(manoeuvre.poses[in_aisle, 2]), 0.0, atol=1e-9)  # along it
    assert math.dist(manoeuvre.poses[-1, :2], (3.85, 1.2)) <= 0.25


def test_a_chair_facing_a_dead_end_backs_out_before_it_turns(aisles):
    manoeuvre = lattice_of(aisles).plan((5.55, 1.2, -math.pi / 2), (8.3, 6.5), 0.25)
    assert manoeuvre is not None
    assert gaps(aisles, manoeuvre.poses).min() >= PARAMS.side_margin - 1e-9
    in_aisle = manoeuvre.poses[1:, 1] < 4.6
    assert set(manoeuvre.moves[1:][in_aisle]) == {REVERSE}
    assert TURN in manoeuvre.moves[1:][~in_aisle]


def test_no_manoeuvre_through_a_gap_narrower_than_the_footprint_and_its_margins():
    wall = np.array([(x, 0.0) for x in np.linspace(-3.0, 3.0, 121) if abs(x) >= 0.4 - 1e-9])  # 0.8 m gap
    box = np.vstack((wall, [(x, y) for x in (-3.0, 3.0) for y in np.arange(-3.0, 3.01, 0.05)],
                     [(x, y) for y in (-3.0, 3.0) for x in np.arange(-3.0, 3.01, 0.05)]))  # fmt: skip
    assert lattice_of(box).plan((0.0, -1.5, math.pi / 2), (0.0, 1.5), 0.25) is None
    narrow_chair = LatticeParams(1.1, 0.5, 0.05, 0.1, 0.1, 0.3, 0.15, 0.4)
    assert lattice_of(box, narrow_chair).plan((0.0, -1.5, math.pi / 2), (0.0, 1.5), 0.25) is not None


def test_fits_agrees_with_the_brute_force_gap_at_lattice_states(aisles):
    lattice = lattice_of(aisles)
    rng = np.random.default_rng(3)
    rows, cols = lattice.shape
    for _ in range(300):
        row, col, heading = rng.integers(rows), rng.integers(cols), rng.integers(16)
        x, y = lattice.grid.centres(np.array([row]), np.array([col]))[0]
        theta = heading * 2 * math.pi / 16
        assert heading_index(theta) == heading
        expected = gaps(aisles, np.array([(x, y, theta)]))[0] >= PARAMS.side_margin
        assert lattice.fits(x, y, theta) == expected


def test_a_tight_route_with_no_way_for_the_footprint_leaves_the_chair_boxed_in():
    """A route through a 0.8 m gap (open for a point, not for the chair and its margins): no
    manoeuvre, near the route or searched wider, so the behavior stands instead of steering."""
    from ateks.geometry import Pose2D
    from ateks.navigation.manoeuvring import ManoeuvreSettings, Manoeuvring

    wall = np.array([(x, 0.0) for x in np.linspace(-3.0, 3.0, 121) if abs(x) >= 0.4 - 1e-9])
    route = np.array([(0.0, -1.5 + 0.1 * i) for i in range(31)])
    grid = ClearanceGrid.build(wall, (-3.5, -3.5), (3.5, 3.5), 0.1)
    manoeuvring = Manoeuvring(ManoeuvreSettings(1.1, 0.65, 0.06))
    manoeuvring.update(Pose2D(0.0, -1.5, math.pi / 2), route, grid, wall)
    assert manoeuvring.boxed_in and manoeuvring.command(Pose2D(0.0, -1.5, math.pi / 2)) is None
    wide_route = route + (3.5, 0.0)  # past the wall's end: the way is open
    manoeuvring.update(Pose2D(3.5, -1.5, math.pi / 2), wide_route, grid, wall)
    assert not manoeuvring.boxed_in
