"""The footprint overlap test a scenario's start is checked with (``Obstacles.overlapped_by``)."""

import math

import numpy as np

from ateks.sim.obstacles import CIRCLE, RECT, Obstacles


def primitives(*rows) -> Obstacles:
    """Obstacles from (kind, cx, cy, hx, hy, heading_deg, z_min) rows."""
    rows = np.array(rows, float)
    return Obstacles(kind=rows[:, 0].astype(np.int8), center=rows[:, 1:3], half=rows[:, 3:5],
                     cos=np.cos(np.radians(rows[:, 5])), sin=np.sin(np.radians(rows[:, 5])),
                     z=np.column_stack((rows[:, 6], rows[:, 6] + 1.0)), flags=np.zeros(len(rows), np.uint8),
                     labels=tuple(f"p{k}" for k in range(len(rows))))  # fmt: skip


def test_a_box_turned_45_degrees_near_the_footprints_corner_is_apart_until_its_corner_enters():
    # The footprint (1.1 x 0.65 at the origin) reaches x 0.55, y 0.325; a 0.4 m box turned 45
    # degrees has its corner 0.283 m from its centre along the diagonal.
    reach = 0.2 * math.sqrt(2)
    apart = primitives((RECT, 0.55 + reach + 0.01, 0.0, 0.2, 0.2, 45, 0.0))
    into = primitives((RECT, 0.55 + reach - 0.01, 0.0, 0.2, 0.2, 45, 0.0))
    corner = primitives((RECT, 0.55 + 0.15, 0.325 + 0.15, 0.2, 0.2, 45, 0.0))  # boxes' bounds overlap
    assert len(apart.overlapped_by(0, 0, 0, 1.1, 0.65, 1.2)) == 0
    assert into.overlapped_by(0, 0, 0, 1.1, 0.65, 1.2).tolist() == [0]
    assert len(corner.overlapped_by(0, 0, 0, 1.1, 0.65, 1.2)) == 0


def test_the_footprint_turns_with_the_chairs_heading_and_touching_is_no_overlap():
    wall = primitives((RECT, 0.0, 0.6, 2.0, 0.05, 0, 0.0))  # its face at y 0.55
    assert len(wall.overlapped_by(0, 0, 0, 1.1, 0.65, 1.2)) == 0  # the side is 0.325 from the centre
    assert wall.overlapped_by(0, 0, math.pi / 2, 1.1, 0.65, 1.2).tolist() == [0]  # the front is 0.55
    assert len(wall.overlapped_by(0, -1e-9, math.pi / 2, 1.1, 0.65, 1.2)) == 0


def test_a_circle_counts_by_the_footprints_shape_and_only_what_reaches_below_the_chair():
    beside_corner = primitives((CIRCLE, 0.55 + 0.1, 0.325 + 0.1, 0.12, 0.12, 0, 0.0))  # 0.141 from the corner
    on_corner = primitives((CIRCLE, 0.55 + 0.1, 0.325 + 0.1, 0.16, 0.16, 0, 0.0))
    table_top = primitives((RECT, 0.0, 0.0, 1.0, 1.0, 0, 1.3), (CIRCLE, 0.0, 0.0, 0.1, 0.1, 0, 0.0))
    assert len(beside_corner.overlapped_by(0, 0, 0, 1.1, 0.65, 1.2)) == 0
    assert on_corner.overlapped_by(0, 0, 0, 1.1, 0.65, 1.2).tolist() == [0]
    assert table_top.overlapped_by(0, 0, 0, 1.1, 0.65, 1.2).tolist() == [1]


def test_the_overlap_agrees_with_a_dense_sampling_of_the_footprint_for_boxes_and_circles_at_any_angle():
    """Against an oracle that knows nothing of separating axes: points every centimetre over the
    footprint, and the distance of each to the obstacle (``footprint_distance``, 0 inside).
    Cases closer than 2 cm either way are left out: the sampling cannot tell them apart."""
    from ateks.sim.raycast import footprint_distance

    rng = np.random.default_rng(31)
    u, v = np.meshgrid(np.linspace(-0.55, 0.55, 111), np.linspace(-0.325, 0.325, 66))
    local = np.column_stack((u.ravel(), v.ravel()))
    compared = overlapping = 0
    for _ in range(300):
        kind = RECT if rng.random() < 0.7 else CIRCLE
        hx, hy = rng.uniform(0.05, 0.6, 2)
        obstacle = primitives((kind, *rng.uniform(-1.2, 1.2, 2), hx, hx if kind == CIRCLE else hy,
                               rng.uniform(-180, 180), 0.0))  # fmt: skip
        x, y, theta = *rng.uniform(-0.3, 0.3, 2), rng.uniform(-math.pi, math.pi)
        c, s = math.cos(theta), math.sin(theta)
        points = local @ np.array([[c, s], [-s, c]]) + (x, y)
        inside = footprint_distance(obstacle, np.array([0]), points)[:, 0]
        gap = float(inside.min())
        if kind == RECT:  # the box's own corners inside the footprint count too
            corners = obstacle.rect_corners(0) - (x, y)
            along = corners @ np.array([c, s])
            across = corners @ np.array([-s, c])
            depth = np.minimum(0.55 - np.abs(along), 0.325 - np.abs(across)).max()
        else:
            depth = -np.inf
        if 0 < gap < 0.02 or -0.02 < depth < 0:
            continue
        expected = bool(gap == 0 or depth >= 0)
        assert (len(obstacle.overlapped_by(x, y, theta, 1.1, 0.65, 1.2)) == 1) is expected, (obstacle, x, y, theta)
        compared += 1
        overlapping += expected
    assert compared > 200 and 50 < overlapping < compared - 50


def test_no_part_of_a_primitive_lies_nearer_a_point_than_its_centre_less_its_reach():
    """``Obstacles.reach``, which the crowd culls walls by: a box's corner and a circle's rim
    are exactly that far from their centres, and nothing of either is nearer a point."""
    from ateks.sim.raycast import footprint_distance

    shapes = primitives((RECT, 1.0, 2.0, 0.6, 0.2, 30, 0.0), (CIRCLE, -1.0, 0.5, 0.4, 0.4, 0, 0.0))
    assert np.allclose(shapes.reach(), (math.hypot(0.6, 0.2), 0.4))
    points = np.random.default_rng(3).uniform(-4.0, 4.0, (500, 2))
    bound = np.hypot(*(points[:, None, :] - shapes.center[None]).transpose(2, 0, 1)) - shapes.reach()
    assert (footprint_distance(shapes, np.arange(2), points) >= bound - 1e-9).all()
