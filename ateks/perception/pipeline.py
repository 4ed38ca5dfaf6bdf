"""One perception frame: Kinect cloud and sonar ranges in, a :class:`Percept` out."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ateks.perception.forces import footprint_clearance, point_repulsion, sector_repulsion
from ateks.perception.grid import GridCounts, grid_counts, near_heights, near_points
from ateks.perception.params import PerceptionParams
from ateks.perception.sectors import SectorTable, sector_table
from ateks.perception.sonar import sonar_points


@dataclass(frozen=True, slots=True)
class Percept:
    """What the behaviors see in one tick, all in the robot frame."""

    counts: np.ndarray
    occupied: np.ndarray
    sectors: SectorTable
    sonar_points: np.ndarray
    sonar_weights: np.ndarray
    repulsion: np.ndarray
    kinect_clearance: float
    sonar_clearance: float
    kinect_ahead: float
    sonar_ahead: float
    near_points: np.ndarray
    #: For each near point, its cell's lowest and highest point [m] (``near_heights``).
    near_heights: np.ndarray
    reach: float

    @property
    def clearance(self) -> float:
        """Distance from the footprint to the nearest obstacle either sensor reports."""
        return min(self.kinect_clearance, self.sonar_clearance)

    @property
    def ahead(self) -> float:
        """Distance from the front of the footprint to the nearest obstacle in its path."""
        return min(self.kinect_ahead, self.sonar_ahead)

    def violates(self, min_distance: float, stopping_distance: float = 0.0) -> bool:
        """The collision check: a reading is closer to the footprint than ``min_distance``, or
        closer ahead than ``min_distance`` plus the distance the chair needs to stop."""
        return self.clearance < min_distance or self.ahead < min_distance + stopping_distance


def perceive(
    cloud: np.ndarray,
    params: PerceptionParams,
    *,
    to_robot: np.ndarray | None = None,
    sonar_ranges: np.ndarray | None = None,
    sonar_mounts: np.ndarray | None = None,
    sonar_reliability: np.ndarray | None = None,
    reach: float | None = None,
    grid: GridCounts | None = None,
) -> Percept:
    """Grid (eq. 6) -> sectors (eq. 7, Table II) -> repulsion (eq. 3-4), plus the sonar echoes.

    ``reach`` is the behavior's perception distance (``params.d_max`` when omitted). ``grid`` is
    the cloud's :func:`grid_counts` for the same params when a caller already has it (the grid
    does not depend on the reach or the sonars).
    """
    reach = params.d_max if reach is None else reach
    if grid is None:
        grid = grid_counts(cloud, params, to_robot)
    counts, kinect_clearance, kinect_ahead = grid.counts, grid.clearance, grid.ahead
    sectors = sector_table(counts, params, reach)
    repulsion = sector_repulsion(sectors, reach)
    if sonar_ranges is None:
        points, weights = np.zeros((0, 2)), np.zeros(0)
    else:
        if sonar_mounts is None:
            raise ValueError("sonar_ranges need sonar_mounts")
        points, weights = sonar_points(sonar_ranges, sonar_mounts, sonar_reliability)
        repulsion = repulsion + point_repulsion(points, weights, reach)
    sonar_clearance, sonar_ahead = footprint_clearance(points, params)
    return Percept(
        counts=counts,
        occupied=counts >= params.alpha,
        sectors=sectors,
        sonar_points=points,
        sonar_weights=weights,
        repulsion=repulsion,
        kinect_clearance=kinect_clearance,
        sonar_clearance=sonar_clearance,
        kinect_ahead=kinect_ahead,
        sonar_ahead=sonar_ahead,
        near_points=near_points(grid.near, params),
        near_heights=near_heights(grid, params),
        reach=reach,
    )
