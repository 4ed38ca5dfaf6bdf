"""Walls traced from an occupancy grid: the boundary of the free space, as simplified polylines.

Everything that is not known to be free (occupied and unknown cells, and the land beyond the
image) is closed off, so the chair can only be where the map says it may. OpenCV traces the
border cells of that closed-off region (8-connected, so no diagonal gap between two obstacle cells
leaks) and simplifies each loop with Douglas-Peucker; each loop becomes one wall through the
centres of its border cells. With the default thickness of one cell the wall's faces lie on those
cells' edges, where the free space ends; a thicker wall reaches half the difference into it.

scikit-image's marching squares gave the same loops in 3.0 s on a 4000x4000 map where OpenCV
takes 0.09 s, so OpenCV it is.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ateks.maps.rosmap import OccupancyMap


@dataclass(frozen=True)
class TraceParams:
    """How walls are traced and drawn; ``None`` is a size of the map's cells."""

    simplify: float | None = None  # [m] largest offset of a wall from the traced cells (half a cell)
    thickness: float | None = None  # [m] (one cell)
    height: float = 2.5  # [m]

    def resolved(self, resolution: float) -> TraceParams:
        return TraceParams(resolution / 2 if self.simplify is None else self.simplify,
                           resolution if self.thickness is None else self.thickness, self.height)  # fmt: skip


def trace_walls(grid: OccupancyMap, params: TraceParams = TraceParams()) -> list[np.ndarray]:
    """Closed polylines ``(n, 2)`` in the map frame (first point repeated last), one per loop of
    the free space's boundary (a lone closed cell is one straight segment across it)."""
    import cv2

    params = params.resolved(grid.resolution)
    free_rows, free_cols = np.flatnonzero(grid.free.any(axis=1)), np.flatnonzero(grid.free.any(axis=0))
    if free_rows.size == 0:
        return []
    margin = 2  # closed cells round the free space: the loop against it is one cell in
    top, left = free_rows[0] - margin, free_cols[0] - margin
    inside = grid.free[free_rows[0] : free_rows[-1] + 1, free_cols[0] : free_cols[-1] + 1]
    closed = np.pad(~inside, margin, constant_values=True).view(np.uint8)
    height, width = closed.shape
    contours, _ = cv2.findContours(closed, cv2.RETR_LIST, cv2.CHAIN_APPROX_SIMPLE)
    tolerance = params.simplify / grid.resolution
    kept = []
    for contour in contours:
        cells = contour[:, 0, :]
        if np.any((cells == 0) | (cells == [width - 1, height - 1])):
            continue  # the window's own edge, in closed space
        kept.append(cv2.approxPolyDP(contour, tolerance, closed=True)[:, 0, :] if len(cells) > 2 else cells)
    if not kept:
        return []
    cells = np.concatenate(kept)  # one transform for every loop: 4,500 loops cost 0.6 s one by one
    points = np.round(grid.to_world(cells[:, 1] + top, cells[:, 0] + left), 3)
    half = np.array([grid.resolution / 2, 0.0])
    loops = []
    for loop in np.split(points, np.cumsum([len(k) for k in kept])[:-1]):
        if len(loop) == 1:  # one closed cell alone: a wall across it, one cell long
            loops.append(np.round(np.concatenate((loop - half, loop + half)), 3))
        else:
            loops.append(np.concatenate((loop, loop[:1])))
    return loops
