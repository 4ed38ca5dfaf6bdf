"""``ateks import rosmap``: a ROS map_server map as a world file."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from ateks.cli.common import import_app, out, print_figures, report_problems
from ateks.files.diagnostics import InputError


@import_app.command("rosmap")
def import_rosmap_cmd(
    map_yaml: Annotated[Path, typer.Argument(help="map_server YAML file (it names the image)")],
    output: Annotated[Path, typer.Option("-o", "--output", help="folder for world.yaml")] = Path("imported"),
    name: Annotated[str | None, typer.Option(help="world name (default: the map file's name)")] = None,
    wall_height: Annotated[float, typer.Option("--wall-height", min=0.1, help="[m]")] = 2.5,
    wall_thickness: Annotated[
        float | None, typer.Option("--wall-thickness", min=0.001, help="[m] (default: one cell)")
    ] = None,
    simplify: Annotated[
        float | None, typer.Option(min=0, help="largest offset of a wall from the traced cells [m] (default: half a cell)")
    ] = None,
    max_pixels: Annotated[int, typer.Option("--max-pixels", min=1, help="largest image read")] = 64_000_000,
    schema: Annotated[str | None, typer.Option(
        help="world JSON Schema for the editor's modeline, relative to the output folder")] = None,
):
    """A ROS map_server map (YAML + PGM/PNG) as a world file: walls along the edge of the free
    space, unknown space closed off; the result is checked like any world file."""
    from ateks.maps.importer import import_rosmap
    from ateks.maps.trace import TraceParams

    params = TraceParams(simplify=simplify, thickness=wall_thickness, height=wall_height)
    try:
        done = import_rosmap(map_yaml, output, params, name=name, max_pixels=max_pixels,
                             schema=schema)  # fmt: skip
    except InputError as error:
        report_problems(error)
    out.print(f"wrote {done.world}", markup=False)
    print_figures({"walls": done.walls, "segments": done.segments, "free_area_m2": done.free_area})
