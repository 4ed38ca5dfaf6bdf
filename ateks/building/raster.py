"""The floor as a raster: the plan's walls drawn into cells, and each cell's clearance.

Only the plan (walls, glass, declared doors) is drawn: furniture is what a chair senses, not what
its map knows, so the building graph and the routes planned on it never lean on it. An imported
map's walls include everything its robot once saw, furniture too. Declared doors are drawn shut
(the plan's walls are not cut at doors anyway), so each door divides two regions.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.ndimage import distance_transform_edt

from ateks.plan import BuildingPlan

Point = tuple[float, float]
#: Free cells round the walls' bounding box, so the outside of the building is one region.
MARGIN = 1.0
#: Most cells a raster has (about 1 GB of working memory for the graph); a larger building gets
#: coarser cells.
MAX_CELLS = 16_000_000


@dataclass(frozen=True)
class FloorRaster:
    """Cells of ``cell`` metres from ``origin`` (rows along y, columns along x): ``occupied``
    where a wall (or a shut door) is drawn, ``clearance`` from each cell centre to the nearest
    such cell [m], and ``nearest`` that cell's (row, column) for every cell."""

    origin: Point
    cell: float
    occupied: np.ndarray
    clearance: np.ndarray
    nearest: np.ndarray

    @property
    def shape(self) -> tuple[int, int]:
        return self.occupied.shape

    def index(self, point: Point) -> tuple[int, int] | None:
        """The (row, column) of the cell holding ``point``; None outside the raster."""
        col = math.floor((point[0] - self.origin[0]) / self.cell)
        row = math.floor((point[1] - self.origin[1]) / self.cell)
        rows, cols = self.shape
        return (row, col) if 0 <= row < rows and 0 <= col < cols else None

    def centre(self, row: int, col: int) -> Point:
        return (self.origin[0] + (col + 0.5) * self.cell, self.origin[1] + (row + 0.5) * self.cell)

    def clearance_at(self, point: Point) -> float:
        """The clearance at ``point``; 0 outside the raster."""
        index = self.index(point)
        return 0.0 if index is None else float(self.clearance[index])


def _pixels(points: np.ndarray, origin: Point, cell: float) -> np.ndarray:
    """World points as the fixed-point pixel coordinates OpenCV draws with (4 fractional bits)."""
    return np.round((points - np.asarray(origin)) / cell * 16 - 8).astype(np.int32)


def floor_raster(plan: BuildingPlan, cell: float = 0.05, shut: list[tuple[Point, Point]] = ()) -> FloorRaster:
    """The plan's walls (and the segments ``shut``, e.g. door openings) drawn 4-connected, so
    neither 4- nor 8-connected free space leaks through a drawn line; at least one cell thick.
    Cells are ``cell`` metres, or coarser when that would make more than ``MAX_CELLS``."""
    import cv2

    lines = [np.asarray(wall.points, dtype=float) for wall in plan.walls]
    widths = [wall.thickness for wall in plan.walls]
    lines += [np.asarray(segment, dtype=float) for segment in shut]
    widths += [cell] * len(shut)
    if not lines:
        raise ValueError(f"world {plan.name!r} has no walls: a building graph needs walls")
    every = np.concatenate(lines)
    lower = every.min(axis=0) - MARGIN
    upper = every.max(axis=0) + MARGIN
    cell = max(cell, math.sqrt(float(np.prod(upper - lower)) / MAX_CELLS))
    cols, rows = (np.ceil((upper - lower) / cell).astype(int) + 1).tolist()
    origin = (float(lower[0]), float(lower[1]))
    canvas = np.zeros((rows, cols), np.uint8)
    for line, width in zip(lines, widths, strict=True):
        thickness = max(1, round(width / cell))
        cv2.polylines(canvas, [_pixels(line, origin, cell)], False, 1, thickness, cv2.LINE_4, 4)
    occupied = canvas.astype(bool)
    distance, nearest = distance_transform_edt(~occupied, sampling=cell, return_indices=True)
    clearance = np.maximum(distance - cell / 2, 0.0)
    return FloorRaster(origin, cell, occupied, clearance, nearest)
