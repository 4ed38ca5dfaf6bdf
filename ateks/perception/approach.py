"""Sonar echoes that come at the chair: someone walking at it where the Kinect does not look.

A moving track (:mod:`ateks.perception.movers`) needs a few Kinect frames and half a metre of
travel before it counts as moving, and the Kinect sees 57 degrees ahead. Someone who steps out
beside a doorway the chair leaves is heard first by a sonar at the front corner, a metre off,
and reaches the chair in under a second: too late for a track. An echo, though, says at once how
fast it closes. An echo of something standing still closes no faster than the chair's own motion
explains (its speed, and its turn rate times the echo's distance from the centre); one that closes
``approach_speed`` faster than that for ``ticks`` ticks in a row, nearer than ``reach``, is
something coming at the chair. A range that drops by more than ``max_closing`` allows in one tick
is something else entering the cone (the edge of a door jamb), not a walker's step, and so is a
sonar that lost its echo: either starts the count again.
"""

from __future__ import annotations

import math

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from ateks.geometry import Pose2D
from ateks.perception.movers import near_segments
from ateks.perception.sonar import sonar_points


class ApproachParams(BaseModel):
    """When a sonar's echo comes at the chair."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    approach_speed: float = Field(0.5, gt=0, description="closing beyond what the chair's own motion explains [m/s]")
    ticks: int = Field(2, ge=1, description="readings in a row that must close that fast")
    reach: float = Field(2.0, gt=0, description="an echo farther than this is not coming at the chair yet [m]")
    max_closing: float = Field(4.0, gt=0, description="faster than this a range drop is something entering the cone [m/s]")
    known_band: float = Field(0.25, ge=0, description="an echo this near a plan wall or a Kinect map cell is that [m]")


class SonarApproach:
    """Which sonars hear something coming at the chair; :meth:`update` once per tick."""

    def __init__(self, mounts: np.ndarray, cone_deg: float, walls: np.ndarray | None = None,
                 params: ApproachParams | None = None):  # fmt: skip
        """``mounts``: the ring (S, 3), each sonar's x, y and yaw in the robot frame; ``cone_deg``:
        the cones' full angle; ``walls``: the plan's wall faces (W, 4), world frame."""
        self.params = params or ApproachParams()
        self._spread = math.tan(math.radians(cone_deg) / 2)
        self.walls = np.zeros((0, 4)) if walls is None else np.asarray(walls, float).reshape(-1, 4)
        self.mounts = np.asarray(mounts, float).reshape(-1, 3)
        self._offset = np.hypot(self.mounts[:, 0], self.mounts[:, 1])
        self._ranges = np.full(len(self.mounts), np.nan)
        self._time: float | None = None
        self._closing_for = np.zeros(len(self.mounts), int)
        self.coming = np.zeros(len(self.mounts), bool)

    def update(self, time: float, pose: Pose2D, ranges: np.ndarray, measured_v: float, measured_w: float,
               mapped: np.ndarray) -> np.ndarray:  # fmt: skip
        """The mask (S,) of sonars whose echo has come at the chair for ``ticks`` readings;
        ``mapped``: the Kinect map's cells, robot frame."""
        p = self.params
        ranges = np.asarray(ranges, float)
        if ranges.shape != self._ranges.shape:
            raise ValueError(f"expected {len(self._ranges)} sonar ranges, got shape {ranges.shape}")
        if self._time is not None and time > self._time + 1e-9:
            dt = time - self._time
            with np.errstate(invalid="ignore"):
                closing = (self._ranges - ranges) / dt
                explained = abs(measured_v) + abs(measured_w) * (self._offset + ranges)
                comes = (closing > explained + p.approach_speed) & (closing <= p.max_closing) & (ranges < p.reach)
            self._closing_for = np.where(comes, self._closing_for + 1, 0)
        self._ranges, self._time = ranges.copy(), time
        self.coming = self._closing_for >= p.ticks
        if self.coming.any():
            self.coming[self.coming] = ~self._known(pose, ranges[self.coming], self.mounts[self.coming], mapped)
        return self.coming

    def _known(self, pose: Pose2D, ranges: np.ndarray, mounts: np.ndarray, mapped: np.ndarray) -> np.ndarray:
        """Whether each echo lies near a plan wall or a Kinect map cell (``known_band`` plus the
        cone's half width at its range)."""
        bands = self.params.known_band + ranges * self._spread
        echoes = sonar_points(ranges, mounts)[0]
        world = pose.to_parent(echoes)
        known = np.array([near_segments(world[k:k + 1], self.walls, bands[k])[0] for k in range(len(echoes))], bool)
        mapped = np.asarray(mapped, float).reshape(-1, 2)
        if len(mapped):
            nearest = np.hypot(echoes[:, None, 0] - mapped[None, :, 0], echoes[:, None, 1] - mapped[None, :, 1])
            known |= nearest.min(axis=1) < bands
        return known
