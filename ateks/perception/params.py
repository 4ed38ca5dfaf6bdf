"""Behavior constants of the navigation algorithm (paper Table III plus what the paper leaves implicit)."""

from __future__ import annotations

import math

from pydantic import BaseModel, ConfigDict, Field, model_validator

#: The most cells a perception grid (the paper's occupancy grid, the near field) may have, and
#: the most sectors: each is rebuilt every tick, so a typo in a cell size must not become an
#: allocation that never ends.
MAX_GRID_CELLS = 1_000_000
MAX_SECTORS = 3600


class PerceptionParams(BaseModel):
    """Frozen, overridable per behavior from a mission file; defaults are the paper's Table III."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    d_max: float = Field(2.5, gt=0, description="default maximum perception distance dmax [m]")
    d_max_doorway: float = Field(
        1.5, gt=0, description="maximum perception distance while passing a doorway, dmax-dp [m]"
    )
    v_max: float = Field(0.5, gt=0, description="maximum linear velocity Vmax [m/s]")
    w_max: float = Field(0.4, gt=0, description="maximum angular velocity wmax [rad/s]")
    epsilon: float = Field(0.5, gt=0, description="control point neighbourhood eps [m]")
    sector_angle_deg: float = Field(22.5, gt=0, le=180, description="sector angle theta_s [deg]")
    grid_rx: float = Field(2.0, gt=0, description="grid half-width, lateral boundary RX [m]")
    grid_ry: float = Field(4.0, gt=0, description="grid depth, forward boundary RY [m]")
    cell_ux: float = Field(0.5, gt=0, description="cell size across (lateral) UX [m]")
    cell_uy: float = Field(0.5, gt=0, description="cell size along (forward) UY [m]")
    alpha: int = Field(100, ge=1, description="points a cell needs to count as occupied")
    floor_cut: float = Field(
        0.10, description="points at or below this height are floor, not obstacles [m]"
    )
    height_cut: float = Field(1.40, description="points above this height clear the chair [m]")
    attraction_weight: float = Field(1.0, ge=0, description="scale of the goal force (eq. 5)")
    repulsion_weight: float = Field(1.0, ge=0, description="scale of the obstacle forces (eq. 3)")
    turn_saturation_deg: float = Field(
        45.0, gt=0, le=180, description="resultant bearing that commands the full wmax [deg]"
    )
    near_cell: float = Field(0.05, gt=0, description="cell of the near-field obstacle grid [m]")
    near_extent_x: float = Field(2.5, gt=0, description="near-field grid depth ahead [m]")
    near_extent_y: float = Field(1.5, gt=0, description="near-field grid half-width [m]")
    near_min_points: int = Field(5, ge=1, description="points a near-field cell needs")
    memory_seconds: float = Field(
        4.0, ge=0, description="how long unseen obstacles are remembered [s]"
    )
    memory_reach: float = Field(
        1.2, ge=0, description="remembered cells this near the chair's centre are kept however old, until seen free (not in doorway legs) [m]"
    )
    map_seconds: float = Field(
        60.0, ge=0, description="how long unseen obstacles stay in the route map [s]"
    )
    sonar_cone_deg: float = Field(
        20.0, gt=0, lt=180, description="sonar cone the clearance model spreads an echo across [deg]"
    )
    sonar_slack: float = Field(
        0.1, ge=0, description="a near-field cell whose lowest point is this near the ring's height, or the bottom of the Kinect's view, reaches down to the sonar ring [m]"
    )
    audible_cell: float = Field(
        0.1, ge=0, description="near-field cells this near join a blob that a sonar hears whole when enough of it is heard (0: cell by cell) [m]"
    )
    audible_share: float = Field(
        0.5, gt=0, le=1, description="share of a blob's cells a sonar must hear for it to hear all of them that reach its height"
    )
    carve_cone_deg: float = Field(
        10.0, ge=0, lt=180, description="band round a sonar's axis that clears remembered cells it hears nothing at [deg]"
    )
    carve_margin: float = Field(
        0.15, ge=0, description="a remembered cell is cleared only this much nearer than the echo [m]"
    )
    carve_reach: float = Field(
        2.0, ge=0, description="how far along a sonar's axis with no echo remembered cells are cleared [m]"
    )
    footprint_length: float = Field(1.10, gt=0, description="chair footprint along x [m]")
    footprint_width: float = Field(0.65, gt=0, description="chair footprint along y [m]")

    @model_validator(mode="after")
    def _whole_cells_and_sectors(self) -> PerceptionParams:
        for name, extent, cell in (
            ("grid_rx", 2 * self.grid_rx, self.cell_ux),
            ("grid_ry", self.grid_ry, self.cell_uy),
        ):
            if abs(extent / cell - round(extent / cell)) > 1e-9:
                raise ValueError(f"{name} must span a whole number of cells")
        if abs(180.0 / self.sector_angle_deg - round(180.0 / self.sector_angle_deg)) > 1e-9:
            raise ValueError("sector_angle_deg must divide 180 degrees")
        if self.sector_count > MAX_SECTORS:
            raise ValueError(f"sector_angle_deg {self.sector_angle_deg:g} makes {self.sector_count} "
                             f"sectors, more than {MAX_SECTORS}")  # fmt: skip
        for name, (a, b) in (("grid (grid_rx, grid_ry, cell_ux, cell_uy)", self.grid_shape),
                             ("near field (near_extent_x, near_extent_y, near_cell)", self.near_shape)):
            if a * b > MAX_GRID_CELLS:
                raise ValueError(f"the {name} has {a} x {b} cells, more than {MAX_GRID_CELLS:,}")
        if self.height_cut <= self.floor_cut:
            raise ValueError("height_cut must be above floor_cut")
        return self

    @property
    def grid_shape(self) -> tuple[int, int]:
        """(lateral cells, forward cells): 8 x 8 with Table III."""
        return round(2 * self.grid_rx / self.cell_ux), round(self.grid_ry / self.cell_uy)

    @property
    def near_shape(self) -> tuple[int, int]:
        """(forward cells, lateral cells) of the near-field grid."""
        return (math.ceil(self.near_extent_x / self.near_cell - 1e-9),
                math.ceil(2 * self.near_extent_y / self.near_cell - 1e-9))  # fmt: skip

    @property
    def sector_count(self) -> int:
        """Sectors over the front half-plane: 8 with Table III."""
        return round(180.0 / self.sector_angle_deg)

    @property
    def sector_angle(self) -> float:
        """theta_s in radians."""
        return math.radians(self.sector_angle_deg)
