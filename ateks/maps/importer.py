"""``ateks import rosmap``: a map_server map in, an ordinary ATEKS world file out."""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ateks.maps.rosmap import MAX_PIXELS, OccupancyMap, read_rosmap
from ateks.maps.trace import TraceParams, trace_walls


@dataclass(frozen=True)
class Imported:
    world: Path
    walls: int
    segments: int
    free_area: float  # [m^2]


def import_rosmap(map_yaml: Path, output: Path, params: TraceParams | None = None, *,
                  name: str | None = None, max_pixels: int = MAX_PIXELS, check: bool = True,
                  schema: str | None = None) -> Imported:  # fmt: skip
    """Read, trace and write ``output/world.yaml``; with ``check``, the written file is loaded
    back and checked like any world file."""
    from ateks.sim.world import load_world

    grid = read_rosmap(map_yaml, max_pixels=max_pixels)
    params = (params or TraceParams()).resolved(grid.resolution)
    loops = trace_walls(grid, params)
    output.mkdir(parents=True, exist_ok=True)
    world = output / "world.yaml"
    world.write_text(world_text(grid, loops, params, name or grid.name, schema))
    if check:
        load_world(world)
    free_area = float(grid.free.sum()) * grid.resolution**2
    return Imported(world, len(loops), sum(len(loop) - 1 for loop in loops), free_area)


def world_text(grid: OccupancyMap, loops: list[np.ndarray], params: TraceParams, name: str,
               schema: str | None = None) -> str:  # fmt: skip
    """The world file: a header saying where it came from, then one wall per boundary loop;
    ``schema``: a JSON Schema path for the editor's modeline (``ateks schema`` writes them)."""
    rows, cols = grid.occupied.shape
    lines = [f"# yaml-language-server: $schema={schema}"] if schema else []
    lines += [
        f"# Imported by `ateks import rosmap` from {Path(grid.source).name}: {cols}x{rows} cells of",
        f"# {grid.resolution} m, origin {list(grid.origin)}. Walls run along the boundary of the",
        "# free space (unknown space closed off), simplified within "
        f"{params.simplify} m, {params.thickness} m thick.",
        f"name: {json.dumps(name)}",
        f"description: {json.dumps(f'{name}, imported from a ROS map_server map')}",
        "walls:" if loops else "walls: []",
    ]
    band = f"[0.0, {params.height}]"
    for loop in loops:
        points = ", ".join(f"[{x:g}, {y:g}]" for x, y in loop)
        lines.append(f"  - {{thickness: {params.thickness}, z: {band}, points: [{points}]}}")
    return "\n".join(lines) + "\n"
