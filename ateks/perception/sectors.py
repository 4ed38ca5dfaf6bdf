"""Occupied cells to polar sectors (paper eq. 7 and Table II): one pass over the grid."""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numba
import numpy as np

from ateks.perception.grid import cell_centres
from ateks.perception.params import PerceptionParams

#: Cells whose bearing lies on a sector border (to rounding) belong to the counter-clockwise sector.
BORDER_TOLERANCE = 1e-9


@dataclass(frozen=True, slots=True)
class SectorTable:
    """One row per sector, clockwise-most (right) first.

    ``bisector`` is the sector's bisector bearing in the robot frame [rad], ``count`` how many
    occupied cells it holds and ``mean_range`` their mean distance from the centre of gravity (inf
    for an empty sector).
    """

    bisector: np.ndarray
    count: np.ndarray
    mean_range: np.ndarray


def sector_of_bearing(bearing, params: PerceptionParams):
    """Eq. 7 in our frame: sector index of bearings in [-pi/2, pi/2] (0 is the rightmost sector).

    Takes a float or an array of them, and is what ``sector_table`` bins the grid's cells with.
    """
    index = np.floor((np.asarray(bearing) + math.pi / 2) / params.sector_angle + BORDER_TOLERANCE)
    sector = np.clip(index, 0, params.sector_count - 1).astype(np.intp)
    return int(sector) if sector.ndim == 0 else sector


@lru_cache(maxsize=32)
def _cell_geometry(params: PerceptionParams) -> tuple[np.ndarray, np.ndarray]:
    centres = cell_centres(params)
    ranges = np.hypot(centres[..., 0], centres[..., 1])
    sector = sector_of_bearing(np.arctan2(centres[..., 1], centres[..., 0]), params)
    ranges.setflags(write=False)
    sector.setflags(write=False)
    return ranges, sector


def bisectors(params: PerceptionParams) -> np.ndarray:
    """Bisector bearing of every sector, rightmost first [rad] (read-only: every tick's table
    shares it)."""
    return _bisectors(params.sector_count, params.sector_angle)


@lru_cache(maxsize=32)
def _bisectors(count: int, angle: float) -> np.ndarray:
    bearings = -math.pi / 2 + (np.arange(count) + 0.5) * angle
    bearings.setflags(write=False)
    return bearings


def sector_table(counts: np.ndarray, params: PerceptionParams, reach: float) -> SectorTable:
    """Table II: occupied cells (at least alpha points) within ``reach`` binned into sectors.

    The grid is built out to RY, but only cells whose centre lies within the behavior's perception
    distance ``reach`` (dmax, or dmax-dp in a doorway) enter the sectors, as in the paper.
    """
    ranges, sector = _cell_geometry(params)
    count, mean = _sector_table(np.asarray(counts), ranges, sector, params.alpha, reach,
                                params.sector_count)  # fmt: skip
    return SectorTable(bisector=bisectors(params), count=count, mean_range=mean)


@numba.njit(cache=True, nogil=True)
def _sector_table(counts, ranges, sector, alpha, reach, n):
    """Per sector, the occupied cells within ``reach`` and their mean range (inf for none),
    summed in the grid's row order."""
    count = np.zeros(n, np.int64)
    total = np.zeros(n)
    for i in range(counts.shape[0]):
        for j in range(counts.shape[1]):
            if counts[i, j] >= alpha and ranges[i, j] <= reach:
                count[sector[i, j]] += 1
                total[sector[i, j]] += ranges[i, j]
    mean = np.full(n, np.inf)
    for k in range(n):
        if count[k] > 0:
            mean[k] = total[k] / count[k]
    return count, mean
