"""A direct, readable port of the paper's algorithm, one point and one cell at a time.

It is slow on purpose: the test suite checks the vectorised pipeline against it, and
``ateks bench perception`` times it as ``table2_loop_ms``.
"""

from __future__ import annotations

import math

from ateks.perception.params import PerceptionParams

#: Its own copy of the border rule (a bearing on a border, to rounding, goes counter-clockwise), so a
#: change to the pipeline's tolerance is caught rather than followed.
BORDER_TOLERANCE = 1e-9


def grid_matrix(points_robot, params: PerceptionParams) -> list[list[int]]:
    """Eq. 6 point by point on a robot-frame cloud (any iterable of (x, y, z))."""
    nx, ny = params.grid_shape
    grid = [[0] * ny for _ in range(nx)]
    for x, y, z in points_robot:
        x, y, z = float(x), float(y), float(z)
        if not (z > params.floor_cut and z <= params.height_cut):
            continue
        i = math.floor((params.grid_rx - y) / params.cell_ux)
        j = math.floor((params.grid_ry - x) / params.cell_uy)
        if 0 <= i < nx and 0 <= j < ny:
            grid[i][j] += 1
    return grid


def find_sector_num(t_gx: float, params: PerceptionParams) -> int:
    """Eq. 7's FindSectorNum, for a cell bearing ``t_gx`` measured from the forward axis."""
    t_i = -math.pi / 2
    index = math.floor((t_gx - t_i) / params.sector_angle + BORDER_TOLERANCE)
    return min(max(index, 0), params.sector_count - 1)


def sector_matrix(grid, params: PerceptionParams, reach: float) -> list[list[float]]:
    """Table II: row k holds [count, R_1, R_2, ...] for sector k."""
    sectors: list[list[float]] = [[0.0] for _ in range(params.sector_count)]
    for i, row in enumerate(grid):
        for j, cell in enumerate(row):
            if cell >= params.alpha:
                x = params.grid_ry - (j + 0.5) * params.cell_uy
                y = params.grid_rx - (i + 0.5) * params.cell_ux
                r = math.hypot(x, y)
                if r > reach:
                    continue
                sector_num = find_sector_num(math.atan2(y, x), params)
                sectors[sector_num][0] += 1.0
                sectors[sector_num].append(r)
    return sectors


def repulsion(sectors, params: PerceptionParams, reach: float) -> tuple[float, float]:
    """Eq. 3-4 summed over the sectors of :func:`sector_matrix`."""
    fx = fy = 0.0
    for k, row in enumerate(sectors):
        if row[0] == 0:
            continue
        mean_range = sum(row[1:]) / row[0]
        if mean_range >= reach:
            continue
        bisector = -math.pi / 2 + (k + 0.5) * params.sector_angle
        fx -= (1.0 - mean_range / reach) * math.cos(bisector)
        fy -= (1.0 - mean_range / reach) * math.sin(bisector)
    return fx, fy
