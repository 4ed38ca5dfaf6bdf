"""The building graph: regions, declared and detected doors, corridors, annotations."""

import math

import pytest

from ateks.building.annotations import Annotations
from ateks.building.graph import build_graph
from ateks.files.resources import REPO_ROOT
from ateks.generate.office import generate_office
from ateks.sim.world import WorldFile, load_world

TEKNOPARK = REPO_ROOT / "worlds" / "teknopark"


def two_rooms(gap: float, gap_y: float = 2.0, declared: bool = False) -> WorldFile:
    """Two 5 x 4 m rooms side by side; the wall between them has an opening ``gap`` wide at
    ``gap_y`` (a gap in the drawn wall, or a declared door in an uncut wall)."""
    walls = [{"points": [[0, 0], [10, 0], [10, 4], [0, 4], [0, 0]], "thickness": 0.2}]
    if declared:
        walls.append({"points": [[5, 0], [5, 4]]})
        doors = [{"name": "between", "center": [5, gap_y], "width": gap}]
    else:
        walls += [{"points": [[5, 0], [5, gap_y - gap / 2 - 0.05]]},  # the wall's 0.1 m thickness
                  {"points": [[5, gap_y + gap / 2 + 0.05], [5, 4]]}]  # fmt: skip
        doors = []
    return WorldFile.model_validate({"name": "two-rooms", "walls": walls, "doors": doors})


def test_teknopark_has_six_rooms_its_corridor_and_each_declared_door_between_a_room_and_it():
    graph, problems = build_graph(load_world(TEKNOPARK / "world.yaml"))
    assert not problems
    kinds = sorted(region.kind for region in graph.regions.values())
    assert kinds == ["corridor"] + ["room"] * 6
    assert graph.regions["main"].kind == "corridor"
    assert set(graph.doors) == {f"door-{c}" for c in "abcdef"}
    for door in graph.doors.values():
        assert door.declared and "main" in door.regions and len(set(door.regions)) == 2
    rooms = [name for door in graph.doors.values() for name in door.regions if name != "main"]
    assert len(set(rooms)) == 6  # each door leads to a room of its own


@pytest.mark.parametrize("gap, gap_y", [(0.8, 2.0), (1.0, 1.2), (1.2, 2.9), (0.9, 2.5)])
def test_a_gap_in_a_wall_is_a_detected_door_at_its_middle_as_wide_as_the_gap(gap, gap_y):
    graph, _ = build_graph(two_rooms(gap, gap_y))
    assert len(graph.regions) == 2
    (door,) = graph.doors.values()
    assert not door.declared and set(door.regions) == set(graph.regions)
    assert math.dist(door.center, (5.0, gap_y)) < 0.1
    assert door.width == pytest.approx(gap, abs=0.12)
    assert abs(door.normal[0]) == pytest.approx(1.0, abs=0.05)  # across the wall
    ahead = graph.region_at((door.center[0] + door.normal[0], door.center[1] + door.normal[1]))
    assert ahead == door.regions[1]  # the normal points from the first region to the second


def test_a_declared_door_wins_and_no_door_is_detected_in_its_opening():
    graph, _ = build_graph(two_rooms(0.9, declared=True))
    assert list(graph.doors) == ["between"]
    assert graph.doors["between"].declared and len(set(graph.doors["between"].regions)) == 2


@pytest.mark.parametrize("gap", [1.8, 3.0])
def test_an_opening_wider_than_any_door_joins_the_two_rooms(gap):
    graph, _ = build_graph(two_rooms(gap))
    assert len(graph.regions) == 1 and not graph.doors


def test_a_gap_the_chair_does_not_fit_through_divides_the_rooms_with_no_door():
    graph, _ = build_graph(two_rooms(0.6))
    assert len(graph.regions) == 2 and not graph.doors


def test_an_aisle_between_long_shelves_is_no_door():
    """Shelves as an imported map draws them: closed wall loops. The 1 m aisle between them is
    narrow for 4 m, no doorway a chair passes in one step."""
    shelf = lambda y: {"points": [[3, y], [7, y], [7, y + 0.5], [3, y + 0.5], [3, y]], "thickness": 0.05}  # noqa: E731
    world = WorldFile.model_validate({"name": "shop", "walls": [
        {"points": [[0, 0], [10, 0], [10, 8], [0, 8], [0, 0]], "thickness": 0.2}, shelf(3.0), shelf(4.5)]})
    graph, _ = build_graph(world)
    assert len(graph.regions) == 1 and not graph.doors


def test_a_long_straight_hall_is_a_corridor_with_a_centreline_along_it():
    world = WorldFile.model_validate({"name": "hall", "walls": [
        {"points": [[0, 0], [12, 0], [12, 1.8], [0, 1.8], [0, 0]], "thickness": 0.1}]})
    graph, _ = build_graph(world)
    (region,) = graph.regions.values()
    assert region.kind == "corridor"
    (a, b), width = graph.corridors[region.name].centerline, graph.corridors[region.name].width
    assert a[1] == pytest.approx(0.9, abs=0.05) and b[1] == pytest.approx(0.9, abs=0.05)
    assert b[0] - a[0] > 9.0 and width == pytest.approx(1.7, abs=0.2)


@pytest.mark.parametrize("seed", range(0, 40, 4))
def test_a_generated_office_has_one_region_per_room_and_every_door_between_a_room_and_the_corridor(seed):
    generated = generate_office(seed)
    graph, _ = build_graph(WorldFile.model_validate(generated.world))
    doors = generated.world["doors"]
    assert len(graph.regions) == len(doors) + 1
    assert sorted(graph.doors) == sorted(d["name"] for d in doors)
    assert all("main" in door.regions for door in graph.doors.values())


def test_annotations_name_rooms_and_doors_by_a_point_and_close_doors():
    notes = Annotations.model_validate({"rooms": {"office": [2, 2], "lab": [8, 2]},
                                        "doors": {"lab-door": [5.2, 1.8]}, "closed": ["lab-door"],
                                        "nodes": {"desk": [1, 1]}})  # fmt: skip
    graph, problems = build_graph(two_rooms(0.9), notes)
    assert not problems
    assert set(graph.regions) == {"office", "lab"}
    assert list(graph.doors) == ["lab-door"] and graph.doors["lab-door"].closed
    assert graph.nodes["desk"] == (1, 1) and graph.places == {"office": (2, 2), "lab": (8, 2)}


def test_annotations_that_name_nothing_are_problems_at_their_key():
    notes = Annotations.model_validate({"rooms": {"wall": [5, 3.5]}, "doors": {"far": [1, 1]},
                                        "closed": ["door-2"]})  # fmt: skip
    _, problems = build_graph(two_rooms(0.9), notes)
    where = {loc: message for loc, message in problems}
    assert "lies in no room" in where[("rooms", "wall")]
    assert "no door within 1.5 m" in where[("doors", "far")]
    assert "no door 'door-2'" in where[("closed", 0)] and "did you mean 'door-1'" in where[("closed", 0)]


@pytest.mark.parametrize("name", ["aws_small_house", "aws_bookstore"])
def test_an_imported_map_has_one_large_region_holding_most_of_its_free_floor(name):
    """Open-plan floors: the house and the store are each one space the chair can cross (the
    house's tables leave a nook behind a detected door); the insides of traced furniture loops
    are regions nobody can reach, with no door."""
    graph, _ = build_graph(load_world(REPO_ROOT / "worlds" / name / "world.yaml"))
    areas = sorted((region.area for region in graph.regions.values()), reverse=True)
    assert areas[0] > 0.8 * sum(areas)


def test_move_in_room_opens_a_declared_doorway_but_keeps_a_detected_doors_jambs():
    """The plan draws its walls across a declared door, so Move In Room takes them out there; a
    door the graph found is a gap whose edges are real jambs, and they stay."""
    from dataclasses import replace

    from ateks.behaviors.move_in_room import _walls_without_doors
    from ateks.plan import BuildingPlan

    plan = BuildingPlan.from_world(two_rooms(0.9, declared=True))
    assert plan.doors["between"].drawn
    assert len(_walls_without_doors(plan)) < len(plan.wall_points())
    found = replace(plan, doors={"between": replace(plan.doors["between"], drawn=False)})
    assert len(_walls_without_doors(found)) == len(plan.wall_points())
    detected, _ = build_graph(two_rooms(0.9))
    assert not any(door.drawn for door in detected.building_plan().doors.values())
