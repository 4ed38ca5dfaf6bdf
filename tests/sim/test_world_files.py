import textwrap

import pytest
from typer.testing import CliRunner

from ateks.cli import app
from ateks.files.diagnostics import InputError
from ateks.sim.obstacles import KINECT_VISIBLE, SONAR_VISIBLE, compile_obstacles
from ateks.sim.world import load_world
from tests.conftest import world_of


def write(tmp_path, text, name="world.yaml"):
    path = tmp_path / name
    path.write_text(textwrap.dedent(text).lstrip())
    return path


def diagnostics_of(path):
    with pytest.raises(InputError) as caught:
        load_world(path)
    return [(d.line, d.column, d.path, d.message) for d in caught.value.diagnostics]


def test_teknopark_is_valid_and_has_the_scenario_nodes(teknopark_path):
    world = load_world(teknopark_path)
    assert {str(n) for n in range(1, 14)} <= set(world.nodes)
    corridor = world.corridors[0]
    (x0, _), (x1, _) = corridor.centerline
    assert abs(x1 - x0) >= 15 and 1.8 <= corridor.width <= 2.4
    assert all(0.9 <= door.width <= 1.0 for door in world.doors)
    assert world.tables and world.glass


def test_every_error_is_reported_with_its_line_and_column(tmp_path):
    path = write(
        tmp_path,
        """
        name: bad
        walls:
          - points: [[0, 0], [5, 0]]
            thicknes: 0.1
          - points: [[0, 0]]
        boxes:
          - {center: [1, 1], size: [1, -1], z: [1.0, 0.5]}
    """,
    )
    found = diagnostics_of(path)
    assert found[0][:3] == (4, 5, "walls.0.thicknes")
    assert "unknown key" in found[0][3] and "thickness" in found[0][3]
    assert found[1][:3] == (5, 13, "walls.1.points")
    assert found[2][:3] == (7, 32, "boxes.0.size.1")
    assert found[3][:3] == (7, 40, "boxes.0.z")
    assert "z_max must be above z_min" in found[3][3]


def test_semantic_errors_point_at_the_offending_door(tmp_path):
    path = write(
        tmp_path,
        """
        name: doors
        walls:
          - points: [[0, 0], [5, 0]]
        doors:
          - {name: d1, center: [2.0, 3.0], width: 0.9}
          - {name: d2, center: [4.8, 0.0], width: 0.9}
          - {name: d2, center: [2.0, 0.0], width: 0.9}
    """,
    )
    found = diagnostics_of(path)
    assert (5, 24, "doors.0.center", "door does not lie on any wall segment") in found
    assert any(f[:3] == (6, 43, "doors.1.width") and "past the end" in f[3] for f in found)
    assert any(f[:3] == (7, 12, "doors.2.name") and "duplicate" in f[3] for f in found)


def test_yaml_syntax_and_duplicate_keys(tmp_path):
    found = diagnostics_of(write(tmp_path, "name: x\nwalls: [\n"))
    assert found[0][0] == 3 and "YAML syntax" in found[0][3]
    found = diagnostics_of(write(tmp_path, "name: x\nname: y\n"))
    assert found == [(2, 1, "name", "duplicate key")]


def test_door_cuts_its_wall():
    world = world_of(walls=[{"points": [[0, 0], [6, 0]]}],
                     doors=[{"name": "d", "center": [3, 0], "width": 1.0}])  # fmt: skip
    obstacles = compile_obstacles(world)
    assert len(obstacles) == 2
    right_end_of_left_piece = obstacles.center[0, 0] + obstacles.half[0, 0]
    left_end_of_right_piece = obstacles.center[1, 0] - obstacles.half[1, 0]
    assert right_end_of_left_piece == pytest.approx(2.5)
    assert left_end_of_right_piece == pytest.approx(3.5)


def test_glass_is_for_sonar_only_and_tables_have_legs():
    world = world_of(glass=[{"points": [[0, 0], [1, 0]]}],
                     tables=[{"name": "t", "center": [3, 3], "size": [1.0, 0.6]}])  # fmt: skip
    obstacles = compile_obstacles(world)
    assert obstacles.labels[:5] == ("table 't' top",) + tuple(
        f"table 't' leg {n}" for n in range(1, 5)
    )
    assert all(obstacles.flags[:5] == KINECT_VISIBLE | SONAR_VISIBLE)
    assert obstacles.z[0].tolist() == [0.70, 0.75]
    assert obstacles.z[1].tolist() == [0.0, 0.70]
    assert obstacles.labels[5] == "glass #0"
    assert obstacles.flags[5] == SONAR_VISIBLE


def test_cli_check_exit_codes(tmp_path, teknopark_path):
    runner = CliRunner()
    result = runner.invoke(app, ["check", str(teknopark_path)])
    assert result.exit_code == 0, result.output
    bad = write(tmp_path, "name: x\nwalls:\n  - points: [[0, 0]]\n")
    result = runner.invoke(app, ["check", str(bad)])
    assert result.exit_code == 2
    assert f"{bad}:3:13: walls.0.points:" in result.output
    assert "Traceback" not in result.output


def test_cli_draw_writes_a_png(tmp_path, teknopark_path):
    target = tmp_path / "map.png"
    result = CliRunner().invoke(app, ["draw", str(teknopark_path), "-o", str(target)])
    assert result.exit_code == 0, result.output
    assert target.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_a_misspelt_key_inside_a_list_item_lists_that_items_keys(tmp_path):
    path = tmp_path / "world.yaml"
    path.write_text("name: w\nwalls:\n  - {points: [[0, 0], [1, 0]], thikness: 0.1}\n")
    with pytest.raises(InputError) as caught:
        load_world(path)
    (problem,) = caught.value.diagnostics
    assert (problem.line, problem.column, problem.path) == (3, 32, "walls.0.thikness")
    assert problem.message == "unknown key (expected one of: name, points, thickness, z)"
