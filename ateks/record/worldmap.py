"""Matplotlib drawing of a world: obstacles coloured by height, doors, corridors and nodes."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.axes import Axes  # noqa: E402
from matplotlib.collections import PatchCollection  # noqa: E402
from matplotlib.patches import Circle, Polygon  # noqa: E402

from ateks.sim.obstacles import KINECT_VISIBLE, RECT, Obstacles, compile_obstacles  # noqa: E402
from ateks.sim.world import WorldFile  # noqa: E402

HEIGHT_COLORMAP = "viridis_r"


def draw_world(ax: Axes, world: WorldFile, *, epsilon: float | None = None, labels: bool = True):
    """Draw ``world`` into ``ax``; returns the colour mappable of obstacle heights (for a colorbar).

    Colour is an obstacle's top height; hatched patches float (their band starts above the floor);
    glass (invisible to the Kinect) is drawn light and dashed.
    """
    obstacles = compile_obstacles(world)
    grounded, raised, glass = _patches(obstacles)
    collection = None
    for patches, hatch in ((grounded, None), (raised, "////")):
        if not patches:
            continue
        collection = PatchCollection([p for p, _ in patches], cmap=HEIGHT_COLORMAP, hatch=hatch,
                                     edgecolor="black", linewidth=0.4)  # fmt: skip
        collection.set_array([top for _, top in patches])
        collection.set_clim(0.0, 2.5)
        ax.add_collection(collection)
    for patch in glass:
        ax.add_patch(patch)
    for door in world.doors:
        ax.plot(*door.center, marker="|", color="tab:green", markersize=10, mew=2)
        if labels:
            ax.annotate(door.name, door.center, xytext=(3, 3), textcoords="offset points",
                        fontsize=6, color="tab:green")  # fmt: skip
    for corridor in world.corridors:
        (x0, y0), (x1, y1) = corridor.centerline
        ax.plot([x0, x1], [y0, y1], ls=":", color="tab:gray", lw=0.8)
    for name, (x, y) in world.nodes.items():
        ax.plot(x, y, marker="*", color="tab:red", markersize=8)
        if epsilon:
            ax.add_patch(Circle((x, y), epsilon, fill=False, ls="--", lw=0.6, color="tab:red"))
        if labels:
            ax.annotate(name, (x, y), xytext=(4, -8), textcoords="offset points", fontsize=7,
                        color="tab:red", weight="bold")  # fmt: skip
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    return collection


def _patches(obstacles: Obstacles) -> tuple[list, list, list]:
    """(patch, top height) pairs for grounded and raised Kinect-visible primitives, glass patches."""
    grounded, raised, glass = [], [], []
    for k in range(len(obstacles)):
        visible = bool(obstacles.flags[k] & KINECT_VISIBLE)
        style = {} if visible else {"facecolor": "lightblue", "edgecolor": "tab:blue", "ls": "--"}
        if obstacles.kind[k] == RECT:
            patch = Polygon(obstacles.rect_corners(k), closed=True, **style)
        else:
            patch = Circle(tuple(obstacles.center[k]), obstacles.half[k, 0], **style)
        if not visible:
            glass.append(patch)
        elif obstacles.z[k, 0] > 0.05:
            raised.append((patch, obstacles.z[k, 1]))
        else:
            grounded.append((patch, obstacles.z[k, 1]))
    return grounded, raised, glass


def save_world_figure(world: WorldFile, path: str | Path, *, epsilon: float | None = 0.5) -> Path:
    """Render the map of ``world`` to a PNG at ``path``."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig, ax = plt.subplots(figsize=(12, 7.5))
    mappable = draw_world(ax, world, epsilon=epsilon)
    fig.colorbar(mappable, ax=ax, shrink=0.7, label="obstacle top height [m]")
    ax.set_title(f"{world.name}: nodes (red), doors (green); hatched = raised band, blue = glass")
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path
