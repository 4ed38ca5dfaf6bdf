"""Occupied cells to polar sectors (paper eq. 7 and Table II), vectorised over the grid."""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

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
    """Bisector bearing of every sector, rightmost first [rad]."""
    return -math.pi / 2 + (np.arange(params.sector_count) + 0.5) * params.sector_angle


def sector_table(counts: np.ndarray, params: PerceptionParams, reach: float) -> SectorTable:
    """Table II: occupied cells (at least alpha points) within ``reach`` binned into sectors.

    The grid is built out to RY, but only cells whose centre lies within the behavior's perception
    distance ``reach`` (dmax, or dmax-dp in a doorway) enter the sectors, as in the paper.
    """
    ranges, sector = _cell_geometry(params)
    used = (counts >= params.alpha) & (ranges <= reach)
    n = params.sector_count
    count = np.bincount(sector[used], minlength=n)
    total = np.bincount(sector[used], weights=ranges[used], minlength=n)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = np.where(count > 0, total / np.maximum(count, 1), np.inf)
    return SectorTable(bisector=bisectors(params), count=count, mean_range=mean)
