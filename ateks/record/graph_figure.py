"""The building graph drawn over its world (``ateks graph``) and a planned route (``ateks plan``)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import ListedColormap  # noqa: E402

from ateks.building.goals import PlannedMission  # noqa: E402
from ateks.building.graph import BuildingGraph  # noqa: E402
from ateks.record.worldmap import draw_world  # noqa: E402
from ateks.sim.world import WorldFile  # noqa: E402

#: Pale region fills, so walls and labels stay readable over them.
REGION_COLOURS = ListedColormap(plt.get_cmap("Pastel1").colors + plt.get_cmap("Pastel2").colors)


def save_graph_figure(world: WorldFile, graph: BuildingGraph, output: Path,
                      planned: PlannedMission | None = None, start: tuple[float, float] | None = None) -> Path:  # fmt: skip
    """Regions filled by colour (corridors with their centreline), doors as green bars (red:
    closed), region-door edges grey; with ``planned``, its route from ``start`` in pink and its
    nodes."""
    fig, ax = plt.subplots(figsize=(12, 8), layout="constrained")
    raster = graph.raster
    rows, cols = raster.shape
    extent = (raster.origin[0], raster.origin[0] + cols * raster.cell,
              raster.origin[1], raster.origin[1] + rows * raster.cell)  # fmt: skip
    fill = np.ma.masked_equal(graph.labels, 0)
    ax.imshow((fill - 1) % REGION_COLOURS.N, origin="lower", extent=extent, cmap=REGION_COLOURS,
              vmin=0, vmax=REGION_COLOURS.N - 1, interpolation="nearest", alpha=0.9)  # fmt: skip
    draw_world(ax, world, labels=False)
    for region in graph.regions.values():
        ax.annotate(f"{region.name}\n({region.kind})", region.centre, ha="center", fontsize=8,
                    color="tab:purple", weight="bold")  # fmt: skip
    for corridor in graph.corridors.values():
        (x0, y0), (x1, y1) = corridor.centerline
        ax.plot([x0, x1], [y0, y1], ls="--", color="tab:purple", lw=1.0)
    for door in graph.doors.values():
        tx, ty = -door.normal[1] * door.width / 2, door.normal[0] * door.width / 2
        (cx, cy) = door.center
        colour = "tab:red" if door.closed else "tab:green"
        ax.plot([cx - tx, cx + tx], [cy - ty, cy + ty], color=colour, lw=3, solid_capstyle="butt")
        ax.annotate(door.name + (" (closed)" if door.closed else ""), door.center, xytext=(4, 4),
                    textcoords="offset points", fontsize=7, color=colour)  # fmt: skip
        for name in door.regions or ():
            ax.plot(*zip(door.center, graph.regions[name].centre, strict=True), color="0.6", lw=0.6, ls=":")
    if planned is not None and start is not None:
        route = [start, *(graph.doors[name].center for name in planned.doors), planned.target]
        ax.plot(*zip(*route, strict=True), color="tab:pink", lw=2.5, alpha=0.8, label="planned route")
        for name, point in planned.nodes.items():
            ax.plot(*point, marker="*", color="tab:pink", markersize=10)
            ax.annotate(name, point, xytext=(4, -9), textcoords="offset points", fontsize=7, color="tab:pink")
        ax.plot(*start, marker="o", color="tab:green", markersize=8, label="start")
        ax.legend(loc="upper right", fontsize=8)
    ax.set_title(f"{world.name}: building graph ({len(graph.regions)} regions, {len(graph.doors)} doors)")
    output.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(output, dpi=110)
    plt.close(fig)
    return output
