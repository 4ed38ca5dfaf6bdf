"""Routes through what the chair has sensed: a clearance grid and a least-cost search on it.

Not in the paper. Potential fields and free-heading choice only look a few metres ahead, so in a
cluttered room they lead the chair into pockets it cannot leave (local minima). A grid search over
the obstacles seen so far (and the plan's walls) finds the way around them: the route keeps the
chair's centre at least ``blocked`` from every obstacle and prefers ``comfort``. Unseen space counts
as free, so the route is optimistic and is planned again as the chair sees more.

Built on scipy's Euclidean distance transform and scikit-image's minimum-cost-path search (MCP), in
the pose estimate's world frame.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np
from scipy.ndimage import distance_transform_edt
from scipy.spatial import cKDTree
from skimage.graph import MCP_Geometric

from ateks.perception.numsum import pairwise_sum

Point = tuple[float, float]
#: Cost per metre of a cell with no clearance to spare, relative to open floor.
TIGHT_COST = 8.0


@dataclass(frozen=True)
class ClearanceGrid:
    """Distance from each cell centre to the nearest obstacle [m], rows along y, columns along x."""

    origin: tuple[float, float]
    cell: float
    clearance: np.ndarray

    @classmethod
    def build(cls, obstacles: np.ndarray, lower: Point, upper: Point, cell: float) -> ClearanceGrid:
        """The clearance of every cell centre of the box ``lower``..``upper`` to world-frame
        ``obstacles`` (N, 2), inf when there are none.

        The distance transform runs on a raster of half the cell whose centres include the
        cells' centres, so a figure is off the true distance to a point by at most a quarter
        cell times the square root of two (3.5 cm for 0.1 m cells).
        """
        cols = max(1, math.ceil((upper[0] - lower[0]) / cell))
        rows = max(1, math.ceil((upper[1] - lower[1]) / cell))
        fine = cell / 2
        free = np.ones((2 * rows + 1, 2 * cols + 1), dtype=bool)
        if len(obstacles):
            col = np.floor((obstacles[:, 0] - lower[0] + fine / 2) / fine).astype(np.int64)
            row = np.floor((obstacles[:, 1] - lower[1] + fine / 2) / fine).astype(np.int64)
            inside = (col >= 0) & (col < free.shape[1]) & (row >= 0) & (row < free.shape[0])
            free[row[inside], col[inside]] = False
        if free.all():
            clearance = np.full((rows, cols), np.inf)
        else:
            clearance = distance_transform_edt(free)[1::2, 1::2] * fine
        return cls((float(lower[0]), float(lower[1])), float(cell), clearance)

    def index(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(rows, cols) of world-frame points (N, 2), clipped into the grid."""
        rows, cols = self.clearance.shape
        points = np.asarray(points, float).reshape(-1, 2)
        return _cell_index(points, self.origin[0], self.origin[1], self.cell, rows, cols)

    def centres(self, rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
        """World-frame centres of cells, (N, 2)."""
        return np.column_stack((self.origin[0] + (cols + 0.5) * self.cell,
                                self.origin[1] + (rows + 0.5) * self.cell))  # fmt: skip

    def at(self, points: np.ndarray) -> np.ndarray:
        """Clearance at world-frame points (N, 2)."""
        return self.clearance[self.index(points)]

    def segment_clearance(self, a: Point, b: Point) -> float:
        """Smallest clearance met on the straight way from ``a`` to ``b``, looked up at the
        :func:`~ateks.geometry.segment_points` half a cell apart (one loop: routes ask it for
        every point they look ahead to, every tick)."""
        spacing = self.cell / 2
        count = max(2, math.ceil(math.dist(a, b) / spacing) + 1)
        return float(_segment_clearance(self.clearance, self.origin[0], self.origin[1], self.cell,
                                        float(a[0]), float(a[1]), float(b[0]), float(b[1]),
                                        count))  # fmt: skip


@numba.njit(cache=True, nogil=True, inline="always")
def _cell(x, y, origin_x, origin_y, cell, rows, cols):
    """(row, col) of a point, clipped into a rows x cols grid."""
    col = min(max(math.floor((x - origin_x) / cell), 0), cols - 1)
    row = min(max(math.floor((y - origin_y) / cell), 0), rows - 1)
    return row, col


@numba.njit(cache=True, nogil=True, inline="always")
def _segment_point(ax, ay, bx, by, i, count):
    """Point ``i`` of ``count`` evenly spaced from a to b, both ends included: np.linspace's
    fractions, so the points of :func:`~ateks.geometry.segment_points`."""
    t = 1.0 if i == count - 1 else i * (1.0 / (count - 1))
    return ax + t * (bx - ax), ay + t * (by - ay)


@numba.njit(cache=True, nogil=True)
def _segment_clearance(clearance, origin_x, origin_y, cell, ax, ay, bx, by, count):
    """The least clearance of the cells under ``count`` evenly spaced points from a to b."""
    rows, cols = clearance.shape
    least = math.inf
    for i in range(count):
        x, y = _segment_point(ax, ay, bx, by, i, count)
        least = min(least, clearance[_cell(x, y, origin_x, origin_y, cell, rows, cols)])
    return least


@numba.njit(cache=True, nogil=True)
def _cell_index(points, origin_x, origin_y, cell, rows, cols):
    """(rows, cols) of points, clipped into a rows x cols grid (:meth:`ClearanceGrid.index`)."""
    row = np.empty(points.shape[0], np.int64)
    col = np.empty(points.shape[0], np.int64)
    for n in range(points.shape[0]):
        row[n], col[n] = _cell(points[n, 0], points[n, 1], origin_x, origin_y, cell, rows, cols)
    return row, col


@numba.njit(cache=True, nogil=True)
def _route_cost(costs, origin_x, origin_y, cell, route):
    """:meth:`RouteCosts.of` in one loop: each leg's length times the mean cost of the cells under
    its points half a cell apart (the mean summed in np.mean's order)."""
    rows, cols = costs.shape
    total = 0.0
    for k in range(route.shape[0] - 1):
        ax, ay, bx, by = route[k, 0], route[k, 1], route[k + 1, 0], route[k + 1, 1]
        length = math.hypot(bx - ax, by - ay)
        steps = max(2, math.ceil(length / (cell / 2)) + 1)
        values = np.empty(steps)
        for i in range(steps):
            x, y = _segment_point(ax, ay, bx, by, i, steps)
            values[i] = costs[_cell(x, y, origin_x, origin_y, cell, rows, cols)]
        total += length * (pairwise_sum(values, 0, steps) / steps)
    return total


class KnownWalls:
    """The plan's wall points, and what a search adds to them of what was sensed.

    A sensed cell on a wall's face is that wall, drawn a few centimetres off by the cell size and
    the pose estimate; in a 1 m aisle those centimetres are all the chair has to spare, so a search
    takes the wall from the plan and only what was sensed away from every wall (``explained``).
    """

    def __init__(self, walls: np.ndarray, explained: float = 0.1):
        self.walls = np.asarray(walls, float).reshape(-1, 2)
        self.explained = explained
        self.tree = cKDTree(self.walls) if len(self.walls) else None

    def distance(self, x: float, y: float) -> float:
        """How far the nearest wall point is from (x, y); inf without walls."""
        return math.inf if self.tree is None else float(self.tree.query((x, y))[0])

    def with_sensed(self, sensed: np.ndarray) -> np.ndarray:
        """The walls and the sensed points (world frame, (N, 2)) no wall explains."""
        sensed = np.asarray(sensed, float).reshape(-1, 2)
        if self.tree is None or len(sensed) == 0:
            return np.concatenate((self.walls, sensed))
        gaps, _ = self.tree.query(sensed, distance_upper_bound=self.explained)
        return np.concatenate((self.walls, sensed[gaps > self.explained]))


@dataclass(frozen=True)
class RouteCosts:
    """Cost per metre of each cell of a grid for a chair that needs ``blocked`` clearance and
    prefers ``comfort``: inf nearer than ``blocked``, up to ``TIGHT_COST`` at ``blocked``, 1 from
    ``comfort`` on. Cells within ``blocked`` of ``start`` are never walls (the chair may already
    stand closer than it should; it must be able to get out)."""

    grid: ClearanceGrid
    costs: np.ndarray

    @classmethod
    def build(cls, grid: ClearanceGrid, start: Point, blocked: float, comfort: float) -> RouteCosts:
        clearance = grid.clearance
        tight = np.clip((comfort - clearance) / max(comfort - blocked, 1e-9), 0.0, 1.0)
        costs = 1.0 + (TIGHT_COST - 1.0) * tight**2
        walls = clearance < blocked
        (start_row,), (start_col,) = grid.index(np.array([start]))
        rows, cols = np.ogrid[: clearance.shape[0], : clearance.shape[1]]
        reach = math.ceil(blocked / grid.cell)
        around_start = (rows - start_row) ** 2 + (cols - start_col) ** 2 <= reach**2
        walls &= ~(around_start & (clearance > 0))
        costs[walls] = np.inf
        return cls(grid, costs)

    def of(self, route: np.ndarray) -> float:
        """What driving along ``route`` (M, 2) costs: metres weighted by the cells crossed."""
        if len(route) < 2:
            return 0.0
        grid = self.grid
        return float(_route_cost(self.costs, grid.origin[0], grid.origin[1], grid.cell,
                                 np.asarray(route, float)))  # fmt: skip


def plan_route(costs: RouteCosts, start: Point, goal: Point) -> np.ndarray | None:
    """The least-cost route from ``start`` to ``goal`` as world-frame points (M, 2), or None when
    the goal cannot be reached through cells that are not walls."""
    grid = costs.grid
    (start_row,), (start_col,) = grid.index(np.array([start]))
    (goal_row,), (goal_col,) = grid.index(np.array([goal]))
    if not math.isfinite(costs.costs[goal_row, goal_col]):
        return None
    search = MCP_Geometric(costs.costs, fully_connected=True)
    cumulative, _ = search.find_costs([(start_row, start_col)], [(goal_row, goal_col)],
                                      find_all_ends=False)  # fmt: skip
    if not math.isfinite(cumulative[goal_row, goal_col]):
        return None
    cells = np.array(search.traceback((goal_row, goal_col)))
    route = grid.centres(cells[:, 0], cells[:, 1])
    route[0], route[-1] = start, goal
    return route


def carrot(grid: ClearanceGrid, route: np.ndarray, lookahead: float, blocked: float) -> Point:
    """The farthest route point within ``lookahead`` (along the route) that the chair's centre
    reaches in a straight line keeping ``blocked`` clearance; the route's second point if none."""
    start = (float(route[0, 0]), float(route[0, 1]))
    along = np.concatenate(([0.0], np.cumsum(np.hypot(*np.diff(route, axis=0).T))))
    best = route[min(1, len(route) - 1)]
    needed = min(blocked, float(grid.at(route[:1])[0]))  # a chair already closer may move off
    for point in route[1:][along[1:] <= lookahead]:
        if grid.segment_clearance(start, (float(point[0]), float(point[1]))) >= needed:
            best = point
    return float(best[0]), float(best[1])
