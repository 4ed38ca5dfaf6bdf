"""Goal missions: the legs planned on the building graph, their errors, and ateks plan."""

import json
import math

import pytest
import yaml

from ateks.building.goals import Goal, GoalPlanner, PlanError
from ateks.building.graph import build_graph
from ateks.files.diagnostics import InputError
from ateks.files.resources import REPO_ROOT
from ateks.generate.office import generate_office
from ateks.mission import corridor_end
from ateks.scenario import load_scenario
from ateks.sim.world import WorldFile
from tests.building.test_graph import two_rooms


def run_cli(*args):
    from typer.testing import CliRunner

    from ateks.cli import app

    return CliRunner().invoke(app, list(args))

TEKNOPARK = REPO_ROOT / "worlds" / "teknopark"


def route_of(legs) -> list[tuple]:
    """What a mission does, leaving out where a room leg ends: kinds, doors, corridors, ways."""
    return [(leg.kind, leg.door if leg.kind == "doorway_passing" else None, leg.corridor,
             leg.toward if leg.kind == "follow_corridor" else None, leg.park) for leg in legs]  # fmt: skip


@pytest.mark.parametrize("number", [1, 2])
def test_the_goal_versions_of_scenarios_1_and_2_plan_the_hand_written_legs(number):
    written = load_scenario(TEKNOPARK / f"scenario{number}.yaml")
    planned = load_scenario(TEKNOPARK / f"scenario{number}_goal.yaml")
    mine, theirs = planned.mission.legs, [leg for leg in written.mission.legs]
    if number == 2:  # the hand-written plan adds a waypoint (node 12) past table C's leg
        theirs = [leg for leg in theirs if leg.node != "12"]
    assert route_of(mine) == route_of(theirs)
    first_room = planned.plan.nodes[mine[0].node]
    assert math.dist(first_room, written.world.nodes[theirs[0].node]) < 0.2  # node 2, node 8
    corridor = next(i for i, leg in enumerate(mine) if leg.kind == "follow_corridor")
    assert math.dist(corridor_end(planned.plan, mine[corridor])[1],
                     corridor_end(written.plan or _plan(written), theirs[corridor])[1]) < 0.05  # fmt: skip
    assert mine[-1].node == theirs[-1].node


def _plan(scenario):
    from ateks.plan import BuildingPlan

    return BuildingPlan.from_world(scenario.world)


@pytest.mark.parametrize("seed", range(40))
def test_a_goal_in_a_generated_office_plans_the_generators_own_legs(seed):
    """The office generator writes each mission in the paper's idiom by hand; planned from the
    goal node alone, on worlds nobody tuned the planner for, the legs are the same."""
    generated = generate_office(seed)
    world = WorldFile.model_validate(generated.world)
    graph, _ = build_graph(world)
    planned = GoalPlanner(graph, Goal(node="goal"), 0.65).plan(world.nodes["start"])
    written = [type(planned.legs[0]).model_validate(leg) for leg in generated.scenario["mission"]]
    assert route_of(planned.legs) == route_of(written)
    assert math.dist(planned.nodes[planned.legs[0].node], world.nodes["before-door"]) < 0.2


def test_a_point_goal_with_a_heading_ends_with_a_turn_to_it():
    graph, _ = build_graph(two_rooms(0.9))
    planned = GoalPlanner(graph, Goal(x=8.0, y=2.0, theta_deg=90), 0.65).plan((2.0, 2.0))
    assert [leg.kind for leg in planned.legs] == ["move_in_room", "doorway_passing", "move_in_room", "turn"]
    assert planned.legs[-1].heading_deg == 90 and planned.nodes["goal"] == (8.0, 2.0)


def test_a_route_prefers_the_shorter_way_and_a_closed_door_takes_the_other():
    graph, _ = build_graph(WorldFile.model_validate(yaml.safe_load(
        (REPO_ROOT / "worlds" / "blocked_door" / "world.yaml").read_text())))
    planner = GoalPlanner(graph, Goal(node="goal"), 0.65)
    assert planner.plan((1.5, 2.5)).doors == ["door-ac"]
    again = planner.replan((4.0, 2.5), "door-ac")
    assert again.doors == ["door-ab", "door-bc"]
    assert [leg.kind for leg in again.legs] == ["move_in_room", "doorway_passing"] * 2 + ["move_in_room"]
    assert planner.replan((2.5, 6.0), "door-bc") is None  # no open way left
    assert "no open route" in planner.history[-1]["error"]


def test_replans_stop_at_the_planners_bound():
    graph, _ = build_graph(two_rooms(0.9))
    planner = GoalPlanner(graph, Goal(x=8.0, y=2.0), 0.65, max_replans=0)
    planner.plan((2.0, 2.0))
    assert planner.replans_left == 0 and planner.replan((2.0, 2.0), "door-1") is None
    assert "gave up after 0 replans" in planner.history[-1]["error"]


@pytest.mark.parametrize("goal, fragment", [
    ({"x": 5.0, "y": 3.0}, "0.00 m from a wall"),  # on the wall between the rooms
    ({"x": 20.0, "y": 2.0}, "0.00 m from a wall"),  # outside the building
    ({"node": "nowhere"}, "no node 'nowhere'"),
    ({"room": "kitchen"}, "no room 'kitchen' in the building graph (rooms: room-1, room-2)"),
    ({"x": 8.0, "y": 2.0, "park": "fridge"}, "no wall 'fridge' to park beside"),
])  # fmt: skip
def test_a_goal_that_cannot_be_planned_is_a_plan_error(goal, fragment):
    graph, _ = build_graph(two_rooms(0.9))
    with pytest.raises(PlanError) as caught:
        GoalPlanner(graph, Goal(**goal), 0.65).plan((2.0, 2.0))
    assert fragment in str(caught.value)


def test_a_door_narrower_than_the_chair_leaves_no_route():
    graph, _ = build_graph(two_rooms(0.7, declared=True))
    with pytest.raises(PlanError, match="closed or too narrow for the chair: between"):
        GoalPlanner(graph, Goal(x=8.0, y=2.0), 0.65).plan((2.0, 2.0))


def write_goal_scenario(tmp_path, goal, annotations=None, **extra):
    (tmp_path / "world.yaml").write_text((TEKNOPARK / "world.yaml").read_text())
    data = {"name": "goal", "world": "world.yaml", "chart": str(REPO_ROOT / "statecharts" / "ateks.yaml"),
            "start": {"node": 1, "theta_deg": 45}, "goal": goal, **extra}  # fmt: skip
    if annotations is not None:
        (tmp_path / "notes.yaml").write_text(yaml.safe_dump(annotations))
        data["annotations"] = "notes.yaml"
    path = tmp_path / "scenario.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def test_a_room_behind_a_closed_door_is_an_error_at_the_goal_line(tmp_path):
    path = write_goal_scenario(tmp_path, {"node": 6}, {"closed": ["door-e"]})
    with pytest.raises(InputError) as caught:
        load_scenario(path)
    (problem,) = caught.value.diagnostics
    goal_line = path.read_text().splitlines().index("  node: 6") + 1  # the goal's value
    assert (problem.file, problem.line, problem.path) == (str(path), goal_line, "goal")
    assert "no open route from 'room-1' to 'room-" in problem.message
    assert "closed or too narrow for the chair: door-e" in problem.message


def test_an_annotation_that_names_nothing_is_an_error_in_the_annotations_file(tmp_path):
    path = write_goal_scenario(tmp_path, {"room": "kitchen"}, {"rooms": {"kitchen": [8.0, 6.0]}})
    with pytest.raises(InputError) as caught:
        load_scenario(path)
    (problem,) = caught.value.diagnostics
    lines = (tmp_path / "notes.yaml").read_text().splitlines()
    assert problem.file.endswith("notes.yaml") and problem.path == "rooms.kitchen"
    assert lines[problem.line - 1].strip().startswith("- 8.0") or "kitchen" in lines[problem.line - 1]
    assert "lies in no room" in problem.message


def test_a_scenario_gives_a_mission_or_a_goal_not_both(tmp_path):
    path = write_goal_scenario(tmp_path, {"node": 6}, mission=[{"kind": "turn"}])
    with pytest.raises(InputError, match="give either mission:"):
        load_scenario(path)


def test_a_room_goal_goes_to_its_annotated_place(tmp_path):
    path = write_goal_scenario(tmp_path, {"room": "lab"}, {"rooms": {"lab": [13.0, 3.0]}})
    scenario = load_scenario(path)
    assert scenario.plan.nodes["goal"] == (13.0, 3.0)
    assert [leg.door for leg in scenario.mission.legs if leg.kind == "doorway_passing"] == ["door-a", "door-b"]


def test_ateks_plan_prints_the_legs_as_a_mission_and_draws_the_route(tmp_path):
    done = run_cli("plan", "teknopark/scenario1_goal", "-o", str(tmp_path / "route.png"))
    assert done.exit_code == 0, done.output
    text = done.stdout
    assert "7 legs planned through room-a -> main -> room-e" in text
    mission = yaml.safe_load(text[text.index("mission:"):text.index("wrote")])["mission"]
    assert mission[1] == {"kind": "doorway_passing", "door": "door-a", "perception": {"epsilon": 0.1}}
    assert (tmp_path / "route.png").stat().st_size > 10_000
    as_json = json.loads(run_cli("plan", "teknopark/scenario1_goal", "--json").stdout)
    assert as_json["doors"] == ["door-a", "door-e"] and len(as_json["legs"]) == 7


def test_ateks_graph_prints_and_draws_the_graph(tmp_path):
    done = run_cli("graph", "teknopark/world.yaml", "--annotations", str(TEKNOPARK / "annotations.yaml"),
                   "--json", "-o", str(tmp_path / "graph.png"))  # fmt: skip
    assert done.exit_code == 0, done.output
    graph = json.loads(done.stdout)
    assert {r["name"] for r in graph["regions"]} == {"main", *(f"room-{c}" for c in "abcdef")}
    assert (tmp_path / "graph.png").stat().st_size > 10_000


def test_a_goal_in_a_world_with_no_walls_is_an_error_at_the_goal(tmp_path):
    (tmp_path / "world.yaml").write_text("name: open\nnodes: {a: [0, 0], b: [5, 0]}\n")
    path = tmp_path / "scenario.yaml"
    path.write_text(yaml.safe_dump({"name": "open", "world": "world.yaml",
                                    "chart": str(REPO_ROOT / "statecharts" / "ateks.yaml"),
                                    "start": {"node": "a"}, "goal": {"node": "b"}}))  # fmt: skip
    with pytest.raises(InputError, match="cannot plan a goal: world 'open' has no walls"):
        load_scenario(path)


def test_a_large_building_gets_coarser_cells_not_a_huge_raster(monkeypatch):
    monkeypatch.setattr("ateks.building.raster.MAX_CELLS", 200_000)
    from ateks.building.raster import MAX_CELLS

    world = WorldFile.model_validate({"name": "hangar", "walls": [
        {"points": [[0, 0], [400, 0], [400, 300], [0, 300], [0, 0]], "thickness": 0.2}]})
    graph, _ = build_graph(world)
    assert graph.raster.occupied.size <= MAX_CELLS * 1.01 and graph.raster.cell > 0.05
    assert len(graph.regions) == 1


def test_annotations_on_a_hand_written_mission_are_an_error_not_ignored(tmp_path):
    path = write_goal_scenario(tmp_path, {"node": 6}, {"closed": ["door-e"]})
    text = path.read_text().replace("goal:\n  node: 6\n", "mission:\n- kind: turn\n")
    path.write_text(text)
    with pytest.raises(InputError, match="annotations: name places for a goal: mission"):
        load_scenario(path)


def test_park_wall_parks_beside_the_wall_nearest_the_goal():
    graph, _ = build_graph(two_rooms(0.9))
    planned = GoalPlanner(graph, Goal(x=8.0, y=0.6, park="wall"), 0.65).plan((2.0, 2.0))
    assert planned.legs[-1].park == "wall-0"  # the outer wall (unnamed: named by its index)
    assert planned.legs[-1].park_gap == 0.3


def test_a_point_goal_does_not_take_the_name_of_a_world_node():
    world = WorldFile.model_validate(yaml.safe_load(
        (REPO_ROOT / "worlds" / "blocked_door" / "world.yaml").read_text()))  # it has a node "goal"
    graph, _ = build_graph(world)
    planned = GoalPlanner(graph, Goal(x=8.0, y=3.0), 0.65).plan((1.5, 2.5))
    assert planned.legs[-1].node == "planned-goal" and planned.nodes == {
        "before-door-ac": planned.nodes["before-door-ac"], "planned-goal": (8.0, 3.0)}
    assert graph.building_plan(planned.nodes).nodes["goal"] == (8.5, 2.5)


def test_a_bench_mission_is_drawn_far_apart_with_room_to_turn_and_an_open_route():
    from ateks.bench.goals import GOAL_CLEARANCE, START_CLEARANCE, draw_mission

    graph, _ = build_graph(WorldFile.model_validate(yaml.safe_load(
        (REPO_ROOT / "worlds" / "blocked_door" / "world.yaml").read_text())))
    for seed in range(5):
        (x, y, heading), goal = draw_mission(graph, seed, 6.0, 0.65)
        assert math.dist((x, y), goal) >= 6.0 and -180 <= heading <= 180
        assert graph.raster.clearance_at((x, y)) >= START_CLEARANCE
        assert graph.raster.clearance_at(goal) >= GOAL_CLEARANCE
        GoalPlanner(graph, Goal(x=goal[0], y=goal[1]), 0.65).plan((x, y))  # raises if no route
    with pytest.raises(ValueError, match="no two reachable points 30 m apart"):
        draw_mission(graph, 0, 30.0, 0.65)
