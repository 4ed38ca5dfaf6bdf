"""The plan's solid wall points: what the safety layer counts where no sensor looks."""

import math

import numpy as np

from ateks.files.resources import DEFAULT_WORLD
from ateks.plan import BuildingPlan
from ateks.sim.world import door_wall_cuts, load_world

WORLD = load_world(DEFAULT_WORLD)
PLAN = BuildingPlan.from_world(WORLD)


def opening_corners():
    """Each door's four jamb corners, with the opening's frame: (corners, centre, along, across,
    half width, half thickness), from the wall segment the door cuts (as the simulator cuts it)."""
    cuts, _ = door_wall_cuts(WORLD)
    for d, places in cuts.items():
        for w, s, along in places:
            wall = WORLD.walls[w]
            a, b = np.array(wall.points[s], float), np.array(wall.points[s + 1], float)
            u = (b - a) / np.hypot(*(b - a))
            n = np.array((-u[1], u[0]))
            centre, half, depth = a + u * along, WORLD.doors[d].width / 2, wall.thickness / 2
            corners = [centre + u * i * half + n * j * depth for i in (-1, 1) for j in (-1, 1)]
            yield corners, centre, u, n, half, depth


def test_every_jamb_corner_is_a_wall_point():
    """A front corner leaving a door meets the wall at the opening's edge: the points along the
    faces alone stop up to 5 cm short of it, so the jambs are in the plan corner to corner."""
    count = 0
    for corners, *_ in opening_corners():
        for corner in corners:
            assert np.hypot(*(PLAN.solid_walls - corner).T).min() < 1e-9, corner
            count += 1
    assert count == 4 * len(WORLD.doors)


def test_no_wall_point_lies_in_a_door_opening():
    for _, centre, u, n, half, depth in opening_corners():
        offset = PLAN.solid_walls - centre
        inside = (np.abs(offset @ u) < half - 0.003) & (np.abs(offset @ n) <= depth + 1e-9)
        assert not inside.any(), PLAN.solid_walls[inside]


def test_the_glass_mask_marks_the_points_on_glass_partitions_and_no_others():
    """The Kinect sees through glass: the plan says which of its points lie on it."""
    glass = PLAN.solid_walls[PLAN.solid_glass]
    assert len(glass) and len(PLAN.solid_glass) == len(PLAN.solid_walls)
    for point, on_glass in zip(PLAN.solid_walls, PLAN.solid_glass, strict=True):
        near_glass = any(_on_outline(point, pane.points, pane.thickness) for pane in WORLD.glass)
        if on_glass:
            assert near_glass, point
        else:
            assert not near_glass or _on_a_wall(point), point  # where a pane meets a wall


def _on_a_wall(point) -> bool:
    return any(_on_outline(point, wall.points, wall.thickness) for wall in WORLD.walls)


def _on_outline(point, points, thickness) -> bool:
    """``point`` lies on the outline of the thick polyline ``points`` (within 1 mm)."""
    for a, b in zip(points, points[1:], strict=False):
        a, b = np.array(a, float), np.array(b, float)
        u = (b - a) / np.hypot(*(b - a))
        offset = np.asarray(point) - a
        along, across = offset @ u, abs(offset @ np.array((-u[1], u[0])))
        length, half = math.hypot(*(b - a)), thickness / 2
        if -half - 1e-3 <= along <= length + half + 1e-3 and abs(across - half) < 1e-3:
            return True
        if abs(across) <= half + 1e-3 and (abs(along + half) < 1e-3 or abs(along - length - half) < 1e-3):
            return True
    return False


def test_the_jambs_follow_a_door_on_a_wall_at_any_place_and_angle():
    """A door on a slanted wall that starts away from the origin: each jamb runs across the
    wall's thickness at the opening's edge, half the door's width from its centre."""
    from ateks.sim.world import WorldFile

    a, b = np.array([2.0, 1.0]), np.array([6.0, 4.0])  # 5 m long, along (0.8, 0.6)
    centre = a + 0.5 * (b - a)
    world = WorldFile.model_validate({"name": "slant", "walls": [{"points": [a.tolist(), b.tolist()], "thickness": 0.2}],
                                      "doors": [{"name": "d", "center": centre.tolist(), "width": 0.9}]})  # fmt: skip
    plan = BuildingPlan.from_world(world)
    u, n = np.array([0.8, 0.6]), np.array([-0.6, 0.8])
    expected = sorted(tuple(np.round(centre + u * i * 0.45 + n * j * 0.1, 6)) for i in (-1, 1) for j in (-1, 1))
    got = sorted(tuple(np.round(end, 6)) for jamb in plan.jambs for end in jamb)
    assert got == expected


def test_a_plan_without_walls_has_no_wall_points():
    plan = BuildingPlan("empty", (), {}, {}, {})
    assert plan.solid_walls.shape == (0, 2) and plan.solid_glass.shape == (0,)
