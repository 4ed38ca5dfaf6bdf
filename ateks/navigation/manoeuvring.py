"""Where a route is too tight to swing the chair round on it, plan a manoeuvre and follow it.

Not in the paper. The glue between a clearance route (``ateks.navigation.routing``), the footprint lattice
(``ateks.navigation.lattice``) and its follower (``ateks.navigation.tracking``): where the route ahead comes nearer to
anything than ``tight_clearance`` (a way under 1.2 m), the behavior plans the footprint's way
through that tight stretch and a metre past it (in a band around the route, which keeps the search
small), and follows it until it ends, the chair strays off it, or something sensed since lies
across it; on open floor the behavior's own steering takes over again.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.ndimage import distance_transform_edt

from ateks.geometry import Pose2D, segment_points, wrap_angle
from ateks.navigation.lattice import FootprintLattice, LatticeParams, Manoeuvre
from ateks.navigation.routing import ClearanceGrid
from ateks.navigation.tracking import ManoeuvreTracker, TrackParams


@dataclass(frozen=True)
class ManoeuvreSettings:
    """What a behavior tells the manoeuvre planner: the chair, its margins, speeds and search."""

    length: float
    width: float
    safety: float  #: [m] the leg's min distance (what the collision check keeps)
    side_spare: float = 0.03  #: [m] kept beyond ``safety`` at the footprint's sides
    end_spare: float = 0.1  #: [m] kept beyond ``safety`` at its ends (the stopping distance)
    comfort: float = 0.1  #: [m] further gap a manoeuvre prefers
    speed: float = 0.3  #: [m/s] forwards
    reverse_speed: float = 0.15  #: [m/s] backwards
    turn_rate: float = 0.4  #: [rad/s] on the spot
    cell: float = 0.05  #: [m] of the lattice
    band: float = 0.8  #: [m] how far from the route the search may go
    tight_clearance: float = 0.6  #: [m] route clearance below which the route is tight
    horizon: float = 3.0  #: [m] a tight stretch starting farther along the route waits
    rejoin: float = 1.5  #: [m] open way between two tight points that ends a tight stretch
    run_out: float = 1.0  #: [m] how far past its tight stretch a manoeuvre goes
    goal_radius: float = 0.25  #: [m] a manoeuvre ends this near its target
    stray: float = 0.15  #: [m] off the manoeuvre's poses: plan again
    stray_angle: float = math.radians(25.0)  #: off every nearby pose's heading: plan again
    wide: float = 6.0  #: [m] round the chair, the search when none near the route gets through

    def lattice(self) -> LatticeParams:
        return LatticeParams(self.length, self.width, self.safety + self.side_spare,
                             self.safety + self.end_spare, self.comfort, self.speed,
                             self.reverse_speed, self.turn_rate)  # fmt: skip

    def track(self) -> TrackParams:
        return TrackParams(speed=self.speed, reverse_speed=self.reverse_speed, turn_rate=self.turn_rate)


class Manoeuvring:
    """A behavior's manoeuvre, if it has one: planned at a route's replanning, followed in between."""

    def __init__(self, settings: ManoeuvreSettings):
        self.settings = settings
        self.manoeuvre: Manoeuvre | None = None
        self.tracker: ManoeuvreTracker | None = None
        #: The route ahead is tight and no manoeuvre gets the footprint through: the behavior
        #: stands rather than steer the chair's corners round a place it does not fit.
        self.boxed_in = False
        self.plans = 0  #: manoeuvres planned so far

    @property
    def active(self) -> bool:
        return self.tracker is not None and not self.tracker.done

    def drop(self) -> None:
        self.manoeuvre = self.tracker = None
        self.boxed_in = False

    def update(self, pose: Pose2D, route: np.ndarray | None, grid: ClearanceGrid | None,
               obstacles: np.ndarray, turn_blocked: bool = False) -> None:  # fmt: skip
        """Called when the route was planned again among ``obstacles`` (world frame): keep the
        manoeuvre the chair follows while it is on it and it is open, else plan one through the
        route's tight stretch ahead, if it has one, or through its start when the route leads
        behind a chair that cannot turn where it stands (``turn_blocked``: a chair facing the
        dead end of an aisle wider than a tight one but narrower than its turn)."""
        if route is None or grid is None:
            self.drop()
            return
        if self.active:
            assert self.manoeuvre is not None
            lattice = self._lattice(np.vstack((route, self.manoeuvre.poses[:, :2])), obstacles)
            if not self._strayed(pose) and self._still_open(lattice, pose):
                return
        stretch = self.tight_stretch(grid, route)
        turning = stretch is None and turn_blocked and self._behind(pose, route)
        if turning:
            stretch = self._opening(route)
        if stretch is None:
            self.drop()
            return
        start = (pose.x, pose.y, pose.theta)
        lattice = self._lattice(stretch, obstacles)
        target = (float(stretch[-1, 0]), float(stretch[-1, 1]))
        self.manoeuvre = lattice.plan(start, target, self.settings.goal_radius, self._band(lattice.grid, stretch))
        if self.manoeuvre is None:  # the footprint's way may leave the route's: search wider, to the goal
            reach = self.settings.wide
            wide = np.vstack((stretch, route[-1:], [(pose.x - reach, pose.y - reach),
                                                    (pose.x + reach, pose.y + reach)]))  # fmt: skip
            self.manoeuvre = self._lattice(wide, obstacles, inside=True).plan(
                start, (float(route[-1, 0]), float(route[-1, 1])), self.settings.goal_radius)
        if self.manoeuvre is None and turning:  # the route is open: the fields may still get out
            self.drop()
            return
        self.tracker = ManoeuvreTracker(self.manoeuvre, self.settings.track()) if self.manoeuvre else None
        self.boxed_in = self.manoeuvre is None
        self.plans += self.manoeuvre is not None

    def tight_stretch(self, grid: ClearanceGrid, route: np.ndarray) -> np.ndarray | None:
        """The route from its start to ``run_out`` past its tight stretch (points nearer to
        anything than ``tight_clearance``, with no more than ``rejoin`` of open way between them),
        when that begins within ``horizon``; None when the way ahead is open."""
        s = self.settings
        if len(route) < 2:
            return None
        along = _along(route)
        tight = np.flatnonzero(grid.at(route) < s.tight_clearance)
        if len(tight) == 0 or along[tight[0]] > s.horizon:
            return None
        end = tight[0]
        for index in tight[1:]:
            if along[index] - along[end] > s.rejoin:
                break
            end = index
        return route[: _reached(along, along[end] + s.run_out) + 1]

    def _behind(self, pose: Pose2D, route: np.ndarray) -> bool:
        """Whether the route, a footprint's length on, lies behind the chair: a way to the side
        the chair drives onto along an arc, one behind it needs a turn on the spot or reversing."""
        ahead = route[_reached(_along(route), self.settings.length)]
        bearing = math.atan2(ahead[1] - pose.y, ahead[0] - pose.x)
        return abs(float(wrap_angle(bearing - pose.theta))) > math.pi / 2

    def _opening(self, route: np.ndarray) -> np.ndarray:
        """The route's first ``horizon`` plus ``run_out``: where a manoeuvre turns the chair."""
        return route[: _reached(_along(route), self.settings.horizon + self.settings.run_out) + 1]

    def left(self, pose: Pose2D, goal: tuple[float, float]) -> float | None:
        """The way left along the manoeuvre from the chair and on from its end to ``goal``; None
        without one."""
        if not self.active:
            return None
        assert self.manoeuvre is not None
        points = self.manoeuvre.poses[:, :2]
        nearest = int(np.argmin(np.hypot(points[:, 0] - pose.x, points[:, 1] - pose.y)))
        ahead = points[nearest:]
        along = float(np.hypot(*np.diff(ahead, axis=0).T).sum()) if len(ahead) > 1 else 0.0
        return math.dist((pose.x, pose.y), ahead[0]) + along + math.dist(ahead[-1], goal)

    def command(self, pose: Pose2D) -> tuple[float, float] | None:
        """The follower's (v, w), or None when there is no manoeuvre to follow."""
        if not self.active:
            return None
        assert self.tracker is not None
        v, w = self.tracker.command(pose)
        return None if self.tracker.done else (v, w)

    def _lattice(self, around: np.ndarray, obstacles: np.ndarray, inside: bool = False) -> FootprintLattice:
        """The lattice of a box round the points ``around`` (within the obstacles' extent when
        ``inside``: nothing to search beyond a building's outer walls)."""
        s = self.settings
        spread = s.band + math.hypot(s.length, s.width)
        lower, upper = around.min(axis=0) - spread, around.max(axis=0) + spread
        if inside and len(obstacles):
            lower = np.maximum(lower, obstacles.min(axis=0) - s.cell)
            upper = np.minimum(upper, obstacles.max(axis=0) + s.cell)
        # On the world's multiples of the cell, so each plan's states are the same points.
        lower = np.floor(lower / s.cell) * s.cell
        upper = np.ceil(upper / s.cell) * s.cell
        grid = ClearanceGrid.build(obstacles, tuple(lower), tuple(upper), s.cell)
        return FootprintLattice(obstacles, grid, s.lattice())

    def _band(self, grid: ClearanceGrid, route: np.ndarray) -> np.ndarray:
        """Cells within ``band`` of the route: the manoeuvre's search stays near it."""
        steps = [segment_points(a, b, grid.cell / 2) for a, b in zip(route[:-1], route[1:], strict=True)]
        rows, cols = grid.index(np.vstack(steps))
        off_route = np.ones(grid.clearance.shape, dtype=bool)
        off_route[rows, cols] = False
        return distance_transform_edt(off_route) * grid.cell <= self.settings.band

    def _strayed(self, pose: Pose2D) -> bool:
        """Whether the chair is off the manoeuvre: too far from its poses, or turned off it."""
        assert self.manoeuvre is not None and self.tracker is not None
        if self.tracker.lost:
            return True
        poses = self.manoeuvre.poses
        gaps = np.hypot(poses[:, 0] - pose.x, poses[:, 1] - pose.y)
        nearest = int(np.argmin(gaps))
        if gaps[nearest] > self.settings.stray:
            return True
        close = gaps <= self.settings.stray
        turned = np.abs(wrap_angle(poses[close, 2] - pose.theta))
        return bool(turned.min() > self.settings.stray_angle)

    def _still_open(self, lattice: FootprintLattice, pose: Pose2D) -> bool:
        """Whether the manoeuvre's poses from the chair on still fit among the obstacles sensed
        since it was planned."""
        assert self.manoeuvre is not None
        poses = self.manoeuvre.poses
        nearest = int(np.argmin(np.hypot(poses[:, 0] - pose.x, poses[:, 1] - pose.y)))
        return all(lattice.fits(x, y, theta) for x, y, theta in poses[nearest + 1:])


def _along(route: np.ndarray) -> np.ndarray:
    """The distance along ``route`` to each of its points."""
    return np.concatenate(([0.0], np.cumsum(np.hypot(*np.diff(route, axis=0).T))))


def _reached(along: np.ndarray, distance: float) -> int:
    """The index of the first point ``distance`` along the route (its last one, if shorter)."""
    return min(int(np.searchsorted(along, distance)), len(along) - 1)
