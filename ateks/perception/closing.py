"""Someone closing in where the Kinect does not look: sonar echoes that come at the chair faster
than anything standing still could.

Not in the paper. The Kinect looks ahead over 57 degrees; beside the chair only the sonar ring
hears, and it hears how near, not what. Turning on the spot where a door opens onto a corridor,
the chair swings a corner toward whoever comes along the corridor from the side it turns to, and
that person stays beside the Kinect's view while it turns (`ateks bench people --set corridor`,
seed 11). Each sonar's echo is placed on its axis, in the world frame of the pose estimate; one
that comes toward its sonar by more than ``min_speed`` per second, tick after tick for ``ticks``
ticks, within ``reach`` of it and nearer than any plan wall across its cone, is someone walking
at the chair. The chair's own motion is taken out: where the last echo point would lie from the
sonar now. Furniture can still seem to close in, as the edge of a cone driven past it side-on
meets it ever nearer: then the chair gives way to no one for a moment.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from ateks.geometry import Pose2D
from ateks.perception.movers import Mover


class ClosingParams(BaseModel):
    """When a sonar echo is someone closing in."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    min_speed: float = Field(0.5, gt=0, description="an echo coming nearer its sonar faster than this is closing in [m/s]")
    max_speed: float = Field(2.5, gt=0, description="faster than anyone walks: the echo jumped to something else [m/s]")
    ticks: int = Field(3, ge=1, description="ticks in a row an echo must close in")
    reach: float = Field(1.5, gt=0, description="farthest echo that can be someone closing in [m]")
    wall_band: float = Field(0.05, ge=0, description="an echo no nearer than a plan wall across its cone less this is the wall [m]")
    cone_deg: float = Field(20.0, gt=0, lt=180, description="a sonar's cone, across which the plan's walls are looked for [deg]")
    radius: float = Field(0.25, gt=0, description="radius given to someone heard closing in [m]")
    hold: float = Field(1.0, ge=0, description="how long someone heard closing in is kept walking on at their velocity once the echo stops closing (they walked out of the cone) [s]")


class ClosingEchoes:
    """Per sonar: its last echo point and how many ticks in a row it has closed in."""

    def __init__(self, params: ClosingParams | None = None, walls: np.ndarray | None = None):
        self.params = params or ClosingParams()
        self.walls = np.zeros((0, 4)) if walls is None else np.asarray(walls, float).reshape(-1, 4)
        self._points: np.ndarray | None = None
        self._time = 0.0
        self._runs: np.ndarray | None = None
        self._heard: dict[int, tuple[float, Mover]] = {}  # per sonar: when, and who, last heard

    def update(self, time: float, pose: Pose2D, ranges: np.ndarray, mounts: np.ndarray) -> tuple[Mover, ...]:
        """This tick's sonar ranges (S,) from ``mounts`` (S, 3: x, y, yaw, robot frame): someone
        closing in for each sonar whose echo has closed in for ``ticks`` ticks in a row, at the
        echo's point pushed ``radius`` back along the axis, walking along it toward the sonar;
        and for ``hold`` seconds after, walking on at that velocity."""
        p = self.params
        ranges = np.asarray(ranges, float)
        mounts = np.asarray(mounts, float).reshape(-1, 3)
        sensor = pose.to_parent(mounts[:, :2])
        yaw = pose.theta + mounts[:, 2]
        axis = np.column_stack((np.cos(yaw), np.sin(yaw)))
        heard = np.isfinite(ranges) & (ranges <= p.reach)
        points = np.where(heard[:, None], sensor + axis * np.where(heard, ranges, 0.0)[:, None], np.nan)
        if heard.any() and len(self.walls):
            heard[heard] = ~self._on_walls(sensor[heard], yaw[heard], ranges[heard])
        runs = np.zeros(len(ranges), np.int64)
        dt = time - self._time
        if self._points is not None and len(self._points) == len(ranges) and dt > 1e-9:
            before = np.hypot(*(self._points - sensor).T)  # where the last echo lies from the sonar now
            closing = (before - ranges) / dt
            steady = heard & np.isfinite(before) & (closing >= p.min_speed) & (closing <= p.max_speed)
            runs = np.where(steady, self._runs + 1, 0)
        self._points, self._time, self._runs = np.where(heard[:, None], points, np.nan), time, runs
        for s in np.flatnonzero(runs >= p.ticks):
            speed = float((before[s] - ranges[s]) / dt)
            centre = points[s] + axis[s] * p.radius
            self._heard[int(s)] = (time, Mover(-1 - int(s), float(centre[0]), float(centre[1]),
                                               float(-axis[s, 0] * speed), float(-axis[s, 1] * speed),
                                               p.radius, True, True, True, True))  # fmt: skip
        self._heard = {s: heard for s, heard in self._heard.items() if time - heard[0] <= p.hold}
        return tuple(replace(m, x=m.at(time - when)[0], y=m.at(time - when)[1]) for when, m in self._heard.values())

    def _on_walls(self, sensor: np.ndarray, yaw: np.ndarray, ranges: np.ndarray) -> np.ndarray:
        """Which echoes a plan wall explains: across the cone, the nearest wall lies no further
        than the echo (and ``wall_band``). Driving up to a wall side-on, the edge of a side
        sonar's cone meets it ever nearer, faster than anyone walks, while the axis point stays
        off it; someone walking by a wall is nearer than the wall."""
        half = np.radians(self.params.cone_deg) / 2
        across = yaw[:, None] + np.linspace(-half, half, 7)[None, :]
        nearest = _ray_hits(sensor, np.cos(across), np.sin(across), self.walls).min(axis=1)
        return nearest <= ranges + self.params.wall_band


def _ray_hits(origins: np.ndarray, dx: np.ndarray, dy: np.ndarray, segments: np.ndarray) -> np.ndarray:
    """Distance along each ray (S, R: from ``origins`` (S, 2) along unit (dx, dy)) to the nearest
    of ``segments`` (W, 4), inf where it meets none."""
    ax, ay, bx, by = (segments[:, k][None, None, :] for k in range(4))
    ox, oy = origins[:, 0][:, None, None], origins[:, 1][:, None, None]
    rx, ry = dx[:, :, None], dy[:, :, None]
    ex, ey = bx - ax, by - ay
    denominator = rx * ey - ry * ex
    with np.errstate(divide="ignore", invalid="ignore"):
        t = ((ax - ox) * ey - (ay - oy) * ex) / denominator  # along the ray
        u = ((ax - ox) * ry - (ay - oy) * rx) / denominator  # along the segment
    hit = (np.abs(denominator) > 1e-12) & (t >= 0) & (u >= 0) & (u <= 1)
    return np.where(hit, t, np.inf).min(axis=2)
