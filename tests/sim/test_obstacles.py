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
