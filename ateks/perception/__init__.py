"""The paper's Kinect navigation algorithm (section III) on plain numpy arrays.

cloud -> occupancy grid counts (eq. 6) -> sector table (eq. 7, Table II) -> repulsive forces
(eq. 3-4) + goal attraction (eq. 5) -> (v, w). See docs/perception.md for the symbol mapping.
"""

from ateks.perception.clearance import (
    berth_margin,
    heard_past,
    into_walls,
    on_walls,
    points_after,
    sonar_bearings,
    sonar_cone_points,
    swept_clearances,
)
from ateks.perception.forces import (
    attraction,
    field_resultant,
    footprint_clearance,
    footprint_gaps,
    free_distances,
    goal_in_robot_frame,
    goal_reached,
    near_repulsion,
    point_repulsion,
    ratio_velocities,
    resultant,
    sector_repulsion,
    velocity_command,
)
from ateks.perception.grid import GridCounts, cell_centres, grid_counts, grid_key, near_points
from ateks.perception.memory import NearFieldMemory
from ateks.perception.params import PerceptionParams
from ateks.perception.pipeline import Percept, perceive
from ateks.perception.sectors import SectorTable, bisectors, sector_of_bearing, sector_table
from ateks.perception.sonar import sonar_points

__all__ = [
    "GridCounts",
    "NearFieldMemory",
    "near_points",
    "Percept",
    "PerceptionParams",
    "SectorTable",
    "attraction",
    "berth_margin",
    "heard_past",
    "into_walls",
    "bisectors",
    "cell_centres",
    "field_resultant",
    "footprint_clearance",
    "footprint_gaps",
    "free_distances",
    "goal_in_robot_frame",
    "goal_reached",
    "near_repulsion",
    "grid_counts",
    "grid_key",
    "on_walls",
    "perceive",
    "points_after",
    "point_repulsion",
    "ratio_velocities",
    "resultant",
    "sector_of_bearing",
    "sector_repulsion",
    "sector_table",
    "sonar_bearings",
    "sonar_cone_points",
    "sonar_points",
    "swept_clearances",
    "velocity_command",
]
