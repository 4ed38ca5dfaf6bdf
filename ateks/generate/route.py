"""How passable a generated world is: a clearance map of free space and its widest route.

The widest route between two points maximises the smallest clearance met along the way (a
bottleneck path), so ``2 * bottleneck`` is the narrowest gap the chair must pass on the best route.
Generators use it to report a world's difficulty and to reject worlds that are not passable.
"""

from __future__ import annotations

import heapq
import math
from dataclasses import dataclass

import numpy as np

from ateks.sim.obstacles import compile_obstacles
from ateks.sim.raycast import footprint_distance
from ateks.sim.world import WorldFile

Point = tuple[float, float]


@dataclass(frozen=True)
class ClearanceMap:
    """Distance from each cell centre to the nearest obstacle footprint (0 inside one)."""

    origin: Point
    cell: float
    clearance: np.ndarray  # (rows along y, columns along x)

    def index(self, point: Point) -> tuple[int, int]:
        col = int((point[0] - self.origin[0]) / self.cell)
        row = int((point[1] - self.origin[1]) / self.cell)
        rows, cols = self.clearance.shape
        return min(max(row, 0), rows - 1), min(max(col, 0), cols - 1)

    def centre(self, row: int, col: int) -> Point:
        return (self.origin[0] + (col + 0.5) * self.cell, self.origin[1] + (row + 0.5) * self.cell)


def clearance_map(world: WorldFile, lower: Point, upper: Point, cell: float = 0.05) -> ClearanceMap:
    """Clearance of every cell of the box ``lower``..``upper`` against every obstacle footprint."""
    obstacles = compile_obstacles(world)
    xs = lower[0] + (np.arange(math.ceil((upper[0] - lower[0]) / cell)) + 0.5) * cell
    ys = lower[1] + (np.arange(math.ceil((upper[1] - lower[1]) / cell)) + 0.5) * cell
    grid = np.stack(np.meshgrid(xs, ys), axis=-1)
    clearance = np.full(grid.shape[:2], np.inf)
    everything = np.arange(len(obstacles))
    for chunk in np.array_split(everything, max(1, len(everything) // 32)):
        if len(chunk):
            clearance = np.minimum(clearance, footprint_distance(obstacles, chunk, grid).min(-1))
    return ClearanceMap(lower, cell, clearance)


def widest_route(clearance: ClearanceMap, start: Point, goal: Point) -> tuple[float, list[Point]]:
    """The route from ``start`` to ``goal`` whose smallest clearance is largest (8-connected).

    Returns that smallest clearance and the route's cell centres; ``(0.0, [])`` when the goal
    cell cannot be reached through cells of positive clearance.
    """
    grid = clearance.clearance
    rows, cols = grid.shape
    source, target = clearance.index(start), clearance.index(goal)
    best = np.full(grid.shape, -1.0)
    parent: dict[tuple[int, int], tuple[int, int]] = {}
    best[source] = grid[source]
    queue = [(-best[source], source)]
    steps = [(-1, -1), (-1, 0), (-1, 1), (0, -1), (0, 1), (1, -1), (1, 0), (1, 1)]
    while queue:
        width, (r, c) = heapq.heappop(queue)
        width = -width
        if (r, c) == target:
            break
        if width < best[r, c]:
            continue
        for dr, dc in steps:
            nr, nc = r + dr, c + dc
            if 0 <= nr < rows and 0 <= nc < cols:
                through = min(width, grid[nr, nc])
                if through > best[nr, nc] and through > 0:
                    best[nr, nc] = through
                    parent[nr, nc] = (r, c)
                    heapq.heappush(queue, (-through, (nr, nc)))
    if best[target] <= 0:
        return 0.0, []
    route = [target]
    while route[-1] != source:
        route.append(parent[route[-1]])
    return float(best[target]), [clearance.centre(r, c) for r, c in reversed(route)]
