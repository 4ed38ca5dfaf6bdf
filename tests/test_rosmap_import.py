"""`ateks import rosmap`: map_server cell rules, walls where the free space ends, located errors."""

import math

import numpy as np
import pytest
from PIL import Image
from typer.testing import CliRunner

from ateks.cli import app
from ateks.files.diagnostics import InputError
from ateks.files.resources import REPO_ROOT
from ateks.maps.importer import import_rosmap
from ateks.maps.rosmap import read_rosmap
from ateks.maps.trace import trace_walls
from ateks.sim.world import load_world

FREE, OCCUPIED, UNKNOWN = 254, 0, 205
RESOLUTION = 0.05
MAP_YAML = """image: map.pgm
resolution: {resolution}
origin: {origin}
negate: {negate}
occupied_thresh: 0.65
free_thresh: 0.196
{extra}"""


def write_map(folder, pixels, *, origin=(0.0, 0.0, 0.0), negate=0, resolution=RESOLUTION, extra=""):
    Image.fromarray(np.asarray(pixels, np.uint8)).save(folder / "map.pgm")
    path = folder / "map.yaml"
    path.write_text(MAP_YAML.format(resolution=resolution, origin=list(origin), negate=negate,
                                    extra=extra))  # fmt: skip
    return path


def room_map(rows=80, cols=120):
    """Unknown all round, a closed wall ring, a free room inside it and a 10x10-cell box."""
    pixels = np.full((rows + 20, cols + 20), UNKNOWN)
    pixels[10:-10, 10:-10] = OCCUPIED
    pixels[12:-12, 12:-12] = FREE
    pixels[40:50, 60:70] = OCCUPIED
    return pixels


def face_distance(world, x, y):
    """Distance from (x, y) to the nearest wall face (centre line minus half the thickness)."""
    best = math.inf
    for wall in world.walls:
        points = np.asarray(wall.points, float)
        for a, b in zip(points[:-1], points[1:], strict=True):
            ab = b - a
            t = np.clip(np.dot([x, y] - a, ab) / max(np.dot(ab, ab), 1e-12), 0, 1)
            best = min(best, float(np.hypot(*(a + t * ab - [x, y]))) - wall.thickness / 2)
    return best


def test_walls_lie_where_the_free_space_ends(tmp_path):
    """The room's free cells span columns 12..127 and rows 12..87 of a 100-row image: the walls'
    faces are on those cells' outer edges, and the box is walled in where it is."""
    done = import_rosmap(write_map(tmp_path, room_map()), tmp_path / "out")
    world = load_world(done.world)
    height = 100 * RESOLUTION
    left, right = 12 * RESOLUTION, 128 * RESOLUTION
    bottom, top = height - 88 * RESOLUTION, height - 12 * RESOLUTION
    y_mid = (bottom + top) / 2
    assert face_distance(world, left + 1.0, y_mid) == pytest.approx(1.0, abs=0.03)
    assert face_distance(world, right - 0.3, y_mid) == pytest.approx(0.3, abs=0.03)
    assert face_distance(world, 4.0, bottom + 0.6) == pytest.approx(0.6, abs=0.03)
    assert face_distance(world, 4.0, top - 0.2) == pytest.approx(0.2, abs=0.03)
    box_x, box_top = 65 * RESOLUTION, height - 40 * RESOLUTION  # box: columns 60-69, rows 40-49
    assert face_distance(world, box_x, box_top + 0.25) == pytest.approx(0.25, abs=0.03)
    assert done.walls == 2  # the room's edge and the box
    assert done.free_area == pytest.approx((116 * 76 - 100) * RESOLUTION**2)


def test_unknown_space_is_closed_off_like_a_wall(tmp_path):
    """Free space that runs into unknown cells (no wall drawn in the map) still ends at a wall."""
    pixels = np.full((60, 60), UNKNOWN)
    pixels[10:50, 10:50] = FREE
    world = load_world(import_rosmap(write_map(tmp_path, pixels), tmp_path / "out").world)
    assert face_distance(world, 30 * RESOLUTION, 30 * RESOLUTION) == pytest.approx(1.0, abs=0.03)


def test_free_space_touching_the_image_edge_is_closed_too(tmp_path):
    pixels = np.full((40, 40), FREE)
    world = load_world(import_rosmap(write_map(tmp_path, pixels), tmp_path / "out").world)
    assert face_distance(world, 0.5, 1.0) == pytest.approx(0.5, abs=0.03)


def test_a_diagonal_gap_between_obstacle_cells_does_not_join_two_rooms(tmp_path):
    """Two free squares that touch only at a corner are two places, not one."""
    pixels = np.full((40, 40), OCCUPIED)
    pixels[5:20, 5:20] = FREE
    pixels[20:35, 20:35] = FREE
    loops = trace_walls(read_rosmap(write_map(tmp_path, pixels)))
    assert len(loops) == 2


def test_a_one_metre_corridor_keeps_its_width(tmp_path):
    pixels = np.full((60, 200), OCCUPIED)
    pixels[20:40, 5:195] = FREE  # 20 cells = 1.0 m
    world = load_world(import_rosmap(write_map(tmp_path, pixels), tmp_path / "out").world)
    centre_y = (60 - 30) * RESOLUTION
    assert face_distance(world, 5.0, centre_y) == pytest.approx(0.5, abs=0.03)


def test_origin_and_yaw_place_the_map_in_its_frame(tmp_path):
    """Rotated by 90 degrees about an origin at (2, 1), the image's x axis points along +y."""
    pixels = np.full((40, 80), OCCUPIED)
    pixels[5:35, 5:75] = FREE
    grid = read_rosmap(write_map(tmp_path, pixels, origin=(2.0, 1.0, math.pi / 2)))
    (x, y), = grid.to_world(np.array([39.0]), np.array([0.0]))  # fmt: skip
    assert (x, y) == pytest.approx((2.0 - 0.025, 1.0 + 0.025))
    loop = trace_walls(grid)[0]
    assert loop[:, 1].max() == pytest.approx(1.0 + 75.5 * RESOLUTION, abs=1e-6)  # closed cell 75's centre


@pytest.mark.parametrize(("negate", "mode", "level", "cell"), [
    (0, "trinary", 0, "occupied"), (0, "trinary", 254, "free"), (0, "trinary", 205, "unknown"),
    (1, "trinary", 0, "free"), (1, "trinary", 254, "occupied"),
    (0, "scale", 128, "unknown"), (0, "raw", 0, "free"), (0, "raw", 100, "occupied"),
    (0, "raw", 50, "unknown"), (0, "raw", 255, "unknown"),
])  # fmt: skip
def test_cells_follow_map_servers_rules(tmp_path, negate, mode, level, cell):
    grid = read_rosmap(write_map(tmp_path, np.full((4, 4), level), negate=negate, extra=f"mode: {mode}\n"))
    kind = "occupied" if grid.occupied[0, 0] else "free" if grid.free[0, 0] else "unknown"
    assert kind == cell


def test_a_png_map_reads_like_a_pgm(tmp_path):
    pixels = np.full((30, 30), OCCUPIED, np.uint8)
    pixels[5:25, 5:25] = FREE
    Image.fromarray(np.dstack([pixels] * 3)).save(tmp_path / "map.png")
    path = tmp_path / "map.yaml"
    path.write_text("image: map.png\nresolution: 0.05\norigin: [0, 0, 0]\n")
    assert read_rosmap(path).free.sum() == 400


def errors_of(path, **options) -> list[str]:
    with pytest.raises(InputError) as raised:
        read_rosmap(path, **options)
    return [str(d) for d in raised.value.diagnostics]


def test_a_missing_image_is_located_at_the_image_key(tmp_path):
    path = tmp_path / "map.yaml"
    path.write_text("resolution: 0.05\nimage: nowhere.pgm\norigin: [0, 0, 0]\n")
    (error,) = errors_of(path)
    assert error.startswith(f"{path}:2:8: image: no such image file")


def test_a_file_that_is_no_image_is_named_with_its_first_bytes(tmp_path):
    path = write_map(tmp_path, np.zeros((4, 4)))
    (tmp_path / "map.pgm").write_bytes(b"P9\n4 4\n255\n" + bytes(16))
    (error,) = errors_of(path)
    assert error.startswith(f"{tmp_path / 'map.pgm'}:1:1: not an image") and "b'P9'" in error


def test_damaged_pixel_data_is_an_error(tmp_path):
    path = write_map(tmp_path, np.zeros((4, 4)))
    (tmp_path / "map.pgm").write_bytes(b"P5\n40 40\n255\n" + bytes(100))
    (error,) = errors_of(path)
    assert "map.pgm:1:1: image data is damaged" in error


def test_a_huge_image_is_refused_from_its_header_before_any_pixel_is_read(tmp_path):
    """A header claiming 20000x20000 (or 9000x9000) over a few bytes: if pixels were decoded, the
    error would be damage."""
    path = write_map(tmp_path, np.zeros((4, 4)))
    (tmp_path / "map.pgm").write_bytes(b"P5\n20000 20000\n255\n" + bytes(64))
    (error,) = errors_of(path)
    assert "image is 400000000 pixels, more than the 64000000" in error
    (tmp_path / "map.pgm").write_bytes(b"P5\n9000 9000\n255\n" + bytes(64))
    (error,) = errors_of(path)
    assert "image is 9000x9000 pixels, more than the 64000000" in error
    assert "more than the 1000" in errors_of(write_map(tmp_path, np.zeros((40, 40))), max_pixels=1000)[0]


@pytest.mark.parametrize(("text", "where", "message"), [
    ("image: map.pgm\nresolution: 0\norigin: [0, 0, 0]\n", "2:13: resolution", "greater than 0"),
    ("image: map.pgm\nresolution: -0.05\norigin: [0, 0, 0]\n", "2:13: resolution", "greater than 0"),
    ("image: map.pgm\nresolution: 0.05\norigin: [0, 0]\n", "3:9: origin.2", "required key is missing"),
    ("image: map.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nocupied_thresh: 0.6\n", "4:1: ocupied_thresh",
     "unknown key"),
    ("image: map.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nfree_thresh: 0.7\n", "1:1", "free_thresh must be below"),
    ("image: map.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nmode: binary\n", "4:7: mode", "trinary"),
    ("image: map.pgm\norigin: [0, 0, 0]\n", "1:1: resolution", "required key is missing"),
])  # fmt: skip
def test_bad_map_yaml_is_a_located_error(tmp_path, text, where, message):
    write_map(tmp_path, np.zeros((4, 4)))
    path = tmp_path / "map.yaml"
    path.write_text(text)
    (error,) = errors_of(path)
    assert error.startswith(f"{path}:{where}") and message in error


def test_the_cli_writes_a_world_that_checks_and_reports_bad_input_with_exit_2(tmp_path):
    path = write_map(tmp_path, room_map())
    runner = CliRunner()
    done = runner.invoke(app, ["import", "rosmap", str(path), "-o", str(tmp_path / "out"),
                               "--wall-height", "2.0", "--name", "lab"])  # fmt: skip
    assert done.exit_code == 0, done.output
    assert f"wrote {tmp_path / 'out' / 'world.yaml'}" in done.output and "walls: 2" in done.output
    world = load_world(tmp_path / "out" / "world.yaml")
    assert world.name == "lab" and {wall.z.z_max for wall in world.walls} == {2.0}
    assert runner.invoke(app, ["check", str(tmp_path / "out" / "world.yaml")]).exit_code == 0
    (tmp_path / "map.pgm").unlink()
    failed = runner.invoke(app, ["import", "rosmap", str(path), "-o", str(tmp_path / "out2")])
    assert failed.exit_code == 2 and "map.yaml:1:8: image: no such image file" in failed.output


@pytest.mark.parametrize("name", ["aws_small_house", "aws_bookstore"])
def test_shipped_imported_worlds_are_what_the_importer_makes_of_their_maps(tmp_path, name):
    """worlds/NAME/world.yaml is the output of `ateks import rosmap` on the map shipped beside it."""
    folder = REPO_ROOT / "worlds" / name
    done = import_rosmap(folder / "map" / f"{name}.yaml", tmp_path,
                         schema="../../schemas/world.schema.json")  # fmt: skip
    assert done.world.read_text() == (folder / "world.yaml").read_text()
    assert done.walls > 20 and done.free_area > 100
