import json
import textwrap

import pytest
from typer.testing import CliRunner

from ateks.cli import app
from ateks.files.diagnostics import InputError
from ateks.files.resources import REPO_ROOT
from ateks.mission import Leg, MissionCursor, MissionPlan, door_control_points
from ateks.plan import BuildingPlan
from ateks.plant import KinematicPlant
from ateks.runner import Runner
from ateks.scenario import load_scenario
from ateks.sim.world import load_world
from tests.chart.scripted import paper_registry

TEKNOPARK = REPO_ROOT / "worlds" / "teknopark" / "world.yaml"
CHART = REPO_ROOT / "statecharts" / "ateks.yaml"


def test_cursor_walks_the_legs_then_reports_the_end():
    plan = MissionPlan(legs=[Leg(kind="turn", turn_by_deg=180), Leg(kind="move_in_room", node=6)])
    cursor = MissionCursor(plan)
    assert cursor.current is None and cursor.upcoming.kind == "turn"
    assert cursor.advance().event() == "start_turn"
    assert cursor.advance().node == "6" and cursor.upcoming is None
    assert cursor.advance() is None and cursor.advance() is None


def test_leg_perception_overrides_are_validated():
    leg = Leg(kind="doorway_passing", door="door-a", perception={"d_max": 1.5, "alpha": 50})
    from ateks.perception import PerceptionParams

    params = leg.perception_params(PerceptionParams())
    assert params.d_max == 1.5 and params.alpha == 50 and params.v_max == 0.5
    with pytest.raises(ValueError):
        Leg(kind="turn", heading_deg=0, turn_by_deg=90)


def test_door_control_points_lie_one_metre_either_side_ordered_from_the_chair():
    world = load_world(TEKNOPARK)
    before, after = door_control_points(BuildingPlan.from_world(world), "door-a", approach_from=(4.0, 4.4))
    assert before == pytest.approx((4.0, 5.0)) and after == pytest.approx((4.0, 7.0))
    before, after = door_control_points(BuildingPlan.from_world(world), "door-a", approach_from=(4.0, 7.1))
    assert before == pytest.approx((4.0, 7.0))


def write_scenario(tmp_path, mission, **extra):
    lines = {"name": "s", "world": str(TEKNOPARK), "chart": str(CHART), "start": {"node": 1},
             "mission": mission, **extra}  # fmt: skip
    path = tmp_path / "scenario.yaml"
    path.write_text(json.dumps(lines, indent=2))  # JSON is YAML, and keeps line numbers exact
    return path


def test_scenario_loads_world_chart_and_mission(tmp_path):
    path = write_scenario(tmp_path, [{"kind": "move_in_room", "node": 2}], seed=4)
    scenario = load_scenario(path, paper_registry())
    assert scenario.start.x == 1.5 and scenario.spec.seed == 4
    assert scenario.chart.name == "ateks" and scenario.mission.legs[0].node == "2"


def test_scenario_errors_name_the_leg(tmp_path):
    mission = [{"kind": "move_in_room", "node": 99}, {"kind": "fly", "door": "door-z"}]
    path = write_scenario(tmp_path, mission)
    with pytest.raises(InputError) as caught:
        load_scenario(path, paper_registry())
    found = {(d.path, d.message.split(" (")[0].split(":")[0]) for d in caught.value.diagnostics}
    assert ("mission.0.node", "no node '99' in world 'teknopark'") in found
    assert ("mission.1.door", "no door 'door-z' in world 'teknopark'") in found
    assert ("mission.1.kind", "chart 'ateks' routes no 'start_fly'") in found
    lines = {d.path: d.line for d in caught.value.diagnostics}
    text = path.read_text().splitlines()
    assert '"node": 99' in text[lines["mission.0.node"] - 1]


def test_scenario_errors_name_an_unknown_corridor_and_park_object(tmp_path):
    mission = [{"kind": "follow_corridor", "corridor": "mian"},
               {"kind": "move_in_room", "node": 13, "park": "outter"}]  # fmt: skip
    path = write_scenario(tmp_path, mission)
    with pytest.raises(InputError) as caught:
        load_scenario(path, paper_registry())
    by_path = {d.path: d for d in caught.value.diagnostics}
    assert "no corridor 'mian'" in by_path["mission.0.corridor"].message
    assert "no park 'outter'" in by_path["mission.1.park"].message
    assert "did you mean 'outer'" in by_path["mission.1.park"].message
    text = path.read_text().splitlines()
    assert '"mian"' in text[by_path["mission.0.corridor"].line - 1]
    assert '"outter"' in text[by_path["mission.1.park"].line - 1]


def test_scenario_reports_problems_inside_the_files_it_names(tmp_path):
    world = tmp_path / "world.yaml"
    world.write_text("name: w\nwalls:\n  - points: [[0, 0]]\n")
    path = tmp_path / "scenario.yaml"
    path.write_text(
        textwrap.dedent(f"""
        name: s
        world: {world.name}
        chart: {CHART}
        start: {{x: 0, y: 0}}
        mission: [{{kind: turn, heading_deg: 90}}]
    """)
    )
    with pytest.raises(InputError) as caught:
        load_scenario(path, paper_registry())
    assert [(d.file, d.line) for d in caught.value.diagnostics] == [(str(world), 3)]


def test_chart_diagram_mermaid(tmp_path):
    chart = tmp_path / "c.yaml"
    chart.write_text("chart: t\nstates:\n  go:\n    behavior: start_mission\n"
                     "    outcomes: {mission_started: end}\n  end: {final: true}\n")  # fmt: skip
    result = CliRunner().invoke(app, ["chart", "diagram", str(chart), "--format", "mermaid"])
    assert result.exit_code == 0, result.output
    assert result.output.startswith("stateDiagram-v2")
    assert "go --> end : mission_started" in result.output


def test_schema_command_writes_json_schemas(tmp_path):
    result = CliRunner().invoke(app, ["schema", "-o", str(tmp_path)])
    assert result.exit_code == 0, result.output
    for kind in ("chart", "world", "scenario"):
        schema = json.loads((tmp_path / f"{kind}.schema.json").read_text())
        assert schema["title"] == f"ATEKS {kind} file"
        assert "properties" in schema
    chart_schema = json.loads((tmp_path / "chart.schema.json").read_text())
    assert {"states", "chart", "parallel"} <= set(chart_schema["properties"])


def test_leg_params_override_one_behavior_for_one_leg(tmp_path):
    mission = [{"kind": "turn", "heading_deg": 90, "params": {"turn": {"seconds": 1.5}}},
               {"kind": "turn", "heading_deg": 0}]  # fmt: skip
    scenario = load_scenario(write_scenario(tmp_path, mission), paper_registry())
    result = Runner(scenario.chart, KinematicPlant(), scenario.mission, scenario.start,
                    time_limit=30).run()  # fmt: skip
    turns = [i.end - i.start for i in result.intervals if i.state == "turn"]
    assert turns == [pytest.approx(1.5), pytest.approx(0.3)]  # the scripted default is 0.3 s


def test_leg_params_are_checked_against_the_chart_and_the_behavior(tmp_path):
    mission = [{"kind": "turn", "heading_deg": 90,
                "params": {"turn": {"seconds": "soon"}, "teleport": {"x": 1}}}]  # fmt: skip
    with pytest.raises(InputError) as caught:
        load_scenario(write_scenario(tmp_path, mission), paper_registry())
    found = {(d.path, d.message.split(" (")[0]) for d in caught.value.diagnostics}
    assert ("mission.0.params.teleport", "chart 'ateks' runs no behavior 'teleport'") in found
    assert any(path == "mission.0.params.turn.seconds" for path, _ in found)


def test_an_unknown_key_in_a_fault_lists_that_faults_keys(tmp_path):
    """Faults are a union tagged by ``kind``: the hint follows the tag to the one model meant."""
    path = write_scenario(tmp_path, [{"kind": "move_in_room", "node": 2}],
                          faults=[{"kind": "kinect_blackout", "at": 1.0, "duration": 1.0, "bogus": 3}])  # fmt: skip
    with pytest.raises(InputError) as caught:
        load_scenario(path, paper_registry())
    (problem,) = caught.value.diagnostics
    assert problem.path == "faults.0.bogus"
    assert problem.message.startswith("unknown key (expected one of: ") and "duration" in problem.message


def test_the_way_back_retraces_doors_and_corridors_with_a_turn_before_each():
    from ateks.mission import way_back

    out = [Leg(kind="move_in_room", node="2"), Leg(kind="doorway_passing", door="door-a"),
           Leg(kind="turn"), Leg(kind="follow_corridor", corridor="main", node="4"),
           Leg(kind="turn"), Leg(kind="doorway_passing", door="door-e"),
           Leg(kind="move_in_room", node="6", park="wall")]  # fmt: skip
    back = [leg.model_dump(exclude_defaults=True) for leg in way_back(out, 3, "1")]
    assert back == [{"kind": "turn"},
                    {"kind": "follow_corridor", "corridor": "main", "toward": "start", "door": "door-a"},
                    {"kind": "turn"}, {"kind": "doorway_passing", "door": "door-a"},
                    {"kind": "move_in_room", "node": "1"}]  # fmt: skip
    from_room_e = [leg.kind for leg in way_back(out, 6, "1")]
    assert from_room_e == ["turn", "doorway_passing", "turn", "follow_corridor", "turn",
                           "doorway_passing", "move_in_room"]  # fmt: skip
    assert [leg.model_dump(exclude_defaults=True) for leg in way_back(out, -1, "1")] == [
        {"kind": "move_in_room", "node": "1"}]
    corridor_first = [Leg(kind="follow_corridor", corridor="main", toward="start")]
    assert way_back(corridor_first, 0, "3")[1].model_dump(exclude_defaults=True) == {
        "kind": "follow_corridor", "corridor": "main", "node": "3"}


def test_replacing_the_rest_of_a_mission_keeps_the_legs_flown():
    plan = MissionPlan(legs=[Leg(kind="turn", heading_deg=0), Leg(kind="move_in_room", node=2),
                             Leg(kind="move_in_room", node=3)])  # fmt: skip
    cursor = MissionCursor(plan)
    cursor.advance()
    cursor.advance()
    cursor.replace_rest([Leg(kind="move_in_room", node=1)])
    assert [leg.node for leg in cursor.plan.legs] == [None, "2", "1"]
    assert cursor.current.node == "2" and cursor.advance().node == "1" and cursor.advance() is None


def refusal(path):
    """The one diagnostic ``ateks check`` gives the scenario at ``path``."""
    with pytest.raises(InputError) as caught:
        load_scenario(path, paper_registry())
    [diagnostic] = caught.value.diagnostics
    return diagnostic


@pytest.mark.parametrize(("start", "expected"), [
    ({"x": 4.0, "y": 6.0, "theta_deg": 0}, "overlaps wall 'corridor-south': the run would start in a collision"),
    ({"x": 0.6, "y": 4.5}, "overlaps wall 'outer', box 'cabinet-a'"),
    ({"x": 40.0, "y": 6.0}, "is outside the building (its walls span x 0..24, y 0..14)"),
])  # fmt: skip
def test_a_start_in_a_wall_a_box_or_outside_the_building_is_refused_where_it_is_written(tmp_path, start, expected):
    path = write_scenario(tmp_path, [{"kind": "turn", "heading_deg": 90}], start=start)
    diagnostic = refusal(path)
    assert diagnostic.path == "start" and expected in diagnostic.message
    assert '"start"' in path.read_text().splitlines()[diagnostic.line - 1]


def test_a_start_node_inside_a_box_is_refused_at_the_node_and_a_clear_one_is_not(tmp_path):
    world = tmp_path / "world.yaml"
    world.write_text(TEKNOPARK.read_text().replace("nodes:\n", "nodes:\n  in-cabinet: [0.45, 4.5]\n  beside: [1.2, 4.5]\n"))
    lines = {"name": "s", "world": str(world), "chart": str(CHART), "start": {"node": "in-cabinet"},
             "mission": [{"kind": "turn", "heading_deg": 90}]}  # fmt: skip
    path = tmp_path / "scenario.yaml"
    path.write_text(json.dumps(lines, indent=2))
    diagnostic = refusal(path)
    assert diagnostic.path == "start.node" and "box 'cabinet-a'" in diagnostic.message
    path.write_text(json.dumps({**lines, "start": {"node": "beside", "theta_deg": 90}}, indent=2))
    assert load_scenario(path, paper_registry()).start.x == 1.2


@pytest.mark.parametrize(("perception", "expected"), [
    ({"cell_ux": 0.0001, "cell_uy": 0.0001}, "the grid (grid_rx, grid_ry, cell_ux, cell_uy) has 40000 x 40000 cells"),
    ({"near_cell": 0.0001}, "the near field (near_extent_x, near_extent_y, near_cell) has 25000 x 30000 cells"),
    ({"sector_angle_deg": 0.01}, "sector_angle_deg 0.01 makes 18000 sectors, more than 3600"),
    ({"near_cell": -1, "alpha": 0}, "alpha: Input should be greater than or equal to 1; near_cell: Input should be greater than 0"),
])  # fmt: skip
def test_perception_that_would_allocate_without_end_is_refused_at_check_time(tmp_path, perception, expected):
    path = write_scenario(tmp_path, [{"kind": "turn", "heading_deg": 90}], perception=perception)
    diagnostic = refusal(path)
    assert diagnostic.path == "perception" and expected in diagnostic.message


def test_a_legs_perception_is_bounded_on_top_of_the_scenarios_own(tmp_path):
    """A leg's near field of 200 m is 4,000 x 60 cells on the defaults, but 10,000 x 150 on a
    scenario whose near cell is 2 cm: what the leg flies with is what is bounded."""
    mission = [{"kind": "turn", "heading_deg": 90, "perception": {"near_extent_x": 200}}]
    assert load_scenario(write_scenario(tmp_path, mission), paper_registry())
    path = write_scenario(tmp_path, mission, perception={"near_cell": 0.02})
    diagnostic = refusal(path)
    assert diagnostic.path == "mission.0.perception" and "10000 x 150 cells" in diagnostic.message


@pytest.mark.parametrize(("sim", "where"), [
    ({"sonar": {"mounts": []}}, "sim.sonar.mounts"),
    ({"sonar": {"mounts": [{"name": "front", "x": 1e300, "y": 0, "yaw_deg": 0}]}}, "sim.sonar.mounts.0.x"),
    ({"positioning": {"sigma_xy": 1e300}}, "sim.positioning.sigma_xy"),
    ({"positioning": {"sigma_theta_deg": 720}}, "sim.positioning.sigma_theta_deg"),
])  # fmt: skip
def test_a_sensor_spec_that_would_fail_mid_run_is_refused_at_check_time(tmp_path, sim, where):
    path = write_scenario(tmp_path, [{"kind": "turn", "heading_deg": 90}], sim=sim)
    with pytest.raises(InputError) as caught:
        load_scenario(path, paper_registry())
    assert [d.path for d in caught.value.diagnostics] == [where]


def test_a_ring_of_one_sonar_is_a_chair_that_flies(tmp_path):
    ring = {"sonar": {"mounts": [{"name": "front", "x": 0.55, "y": 0, "yaw_deg": 0}]}}
    scenario = load_scenario(write_scenario(tmp_path, [{"kind": "turn", "heading_deg": 90}], sim=ring),
                             paper_registry())  # fmt: skip
    assert [m.name for m in scenario.spec.sim.sonar.mounts] == ["front"]


def test_a_legs_memory_reach_is_its_own_override_and_none_in_a_doorway():
    from ateks.perception import PerceptionParams

    base = PerceptionParams(memory_reach=0.9)
    assert Leg(kind="turn").memory_reach(base) == 0.9
    assert Leg(kind="move_in_room", node="2", perception={"memory_reach": 0.4}).memory_reach(base) == 0.4
    assert Leg(kind="doorway_passing", door="door-a", perception={"memory_reach": 0.4}).memory_reach(base) == 0.0
