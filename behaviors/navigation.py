"""Helpers the built-in behaviors share: targets from the mission, limits, sonar weights."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from ateks.behavior import BehaviorContext
from ateks.geometry import Pose2D, wrap_angle
from ateks.mission import Leg
from ateks.perception import PerceptionParams
from ateks.plan import BuildingPlan

Point = tuple[float, float]


def leg_perception(context: BehaviorContext) -> PerceptionParams:
    """The scenario's perception params with the current leg's overrides."""
    leg = context.leg
    return leg.perception_params(context.perception) if leg is not None else context.perception


def require_plan(context: BehaviorContext) -> BuildingPlan:
    if context.plan is None:
        raise ValueError(f"state {context.state!r} needs a building plan to resolve its mission targets")
    return context.plan


def require_leg(context: BehaviorContext) -> Leg:
    if context.leg is None:
        raise ValueError(f"state {context.state!r} runs before Decide picked a mission leg")
    return context.leg


def walls_near(plan: BuildingPlan | None, pose: Pose2D, reach: float) -> np.ndarray:
    """The plan's solid walls within ``reach`` of the chair's centre, in its frame: what is there
    whether sensed or not (the jambs behind a chair that has just come through a door)."""
    if plan is None or not len(plan.solid_walls):
        return np.zeros((0, 2))
    walls = plan.solid_walls
    return pose.to_local(walls[np.hypot(*(walls - (pose.x, pose.y)).T) < reach])


#: A quarter arc from a corridor onto a door's axis ends this far short of the door's line, on
#: the axis, facing through (Doorway Passing's approach counts the axis from 0.5 m short) [m].
DOOR_ARC_SHORT = 0.65
#: The tightest such arc; tighter, the chair turns in place as before [m].
DOOR_ARC_MIN_RADIUS = 0.35
#: A leg ends for the arc while the chair is at most this far past where it begins [m].
DOOR_ARC_LATE = 0.1
#: The chair's heading may be this far off square to the door's axis for the arc [deg].
DOOR_ARC_SQUARE_DEG = 20.0


@dataclass(frozen=True)
class DoorArc:
    """A quarter arc of ``radius`` from the chair's line of travel onto a door's axis: it begins
    ``to_start`` metres ahead (negative: passed) and ends facing ``heading`` through the door."""

    radius: float
    to_start: float
    heading: float


def arc_onto_door(plan: BuildingPlan, legs: tuple[Leg | None, Leg | None], pose: Pose2D) -> DoorArc | None:
    """The arc onto the door of ``legs`` (a Turn, then a Doorway Passing through a door of the
    plan's, with no control points of its own) where the door is beside the chair's way ahead:
    its axis across the heading (``DOOR_ARC_SQUARE_DEG``), its centre ahead, and room for a radius
    of at least ``DOOR_ARC_MIN_RADIUS`` before ``DOOR_ARC_SHORT``. None elsewhere: the Turn then
    faces the door's near control point, as the paper's Fig. 10 does."""
    turn, door_leg = legs
    if (turn is None or turn.kind != "turn" or turn.heading_deg is not None or turn.turn_by_deg is not None
            or door_leg is None or door_leg.kind != "doorway_passing" or door_leg.door is None
            or door_leg.control_points):  # fmt: skip
        return None
    door = plan.doors[door_leg.door]
    to_centre = np.asarray(door.center, float) - (pose.x, pose.y)
    across = float(to_centre @ door.normal)
    axis = np.sign(across) * np.asarray(door.normal, float)
    heading = np.array([math.cos(pose.theta), math.sin(pose.theta)])
    radius = abs(across) - DOOR_ARC_SHORT
    ahead = float(to_centre @ heading)
    if abs(float(heading @ axis)) > math.sin(math.radians(DOOR_ARC_SQUARE_DEG)) or ahead <= 0 \
            or radius < DOOR_ARC_MIN_RADIUS:  # fmt: skip
        return None
    return DoorArc(radius, ahead - radius, math.atan2(axis[1], axis[0]))


#: How far either side of a door's line its opening reaches: a wall's half thickness, and the
#: sonar's range error on an echo off a jamb's corner [m].
OPENING_DEPTH = 0.3


def in_openings(plan: BuildingPlan | None, points: np.ndarray) -> np.ndarray:
    """Which of ``points`` (world frame) lie in a door's opening, between its jambs: where a
    remembered sonar echo is the jamb beside the opening, placed on its cone's axis."""
    inside = np.zeros(len(points), bool)
    for door in plan.doors.values() if plan is not None else ():
        relative = points - door.center
        across = np.abs(relative @ np.asarray(door.normal, float))
        along = np.abs(relative @ np.array([-door.normal[1], door.normal[0]], float))
        inside |= (across < OPENING_DEPTH) & (along < door.width / 2)
    return inside


def bearing_to(pose: Pose2D, point: Point) -> float:
    """Angle from the chair's heading to ``point`` [rad], wrapped."""
    return float(wrap_angle(math.atan2(point[1] - pose.y, point[0] - pose.x) - pose.theta))


def limit(v: float, w: float, params: PerceptionParams) -> tuple[float, float]:
    """Clip to the chair's velocity limits (Vmax, wmax); NaN never leaves a behavior."""
    if not (math.isfinite(v) and math.isfinite(w)):
        return 0.0, 0.0
    return (min(max(v, -params.v_max), params.v_max), min(max(w, -params.w_max), params.w_max))


def sonar_weights(names: tuple[str, ...], weights: Mapping[str, float]) -> np.ndarray:
    """Per-sonar reliability factors in ring order; sonars not named get 0 (ignored)."""
    return np.array([float(weights.get(name, 0.0)) for name in names])


def way_left(pose: Pose2D, points: list[Point]) -> float:
    """Distance from the chair through the waypoints still ahead to the last one."""
    return pose.distance_to(*points[0]) + sum(
        math.dist(a, b) for a, b in zip(points, points[1:], strict=False)
    )


class ProgressWatch:
    """A leg fails when the way left has not shrunk by ``distance`` in ``seconds``: a pocket or a
    gap narrower than the chair, which no amount of waiting opens."""

    def __init__(self, distance: float, seconds: float):
        self.distance, self.seconds = distance, seconds
        self.best: tuple[float, float] | None = None  # (time, way left) of the last progress

    def rebase(self, left: float) -> None:
        """Measure on from ``left`` (the way left by a new plan), the clock running on: the way
        a manoeuvre takes round the shelves is longer than the straight one it replaces."""
        if self.best is not None:
            self.best = (self.best[0], left)

    def stalled(self, time: float, left: float) -> bool:
        if self.best is None or left <= self.best[1] - self.distance:
            self.best = (time, left)
        return time - self.best[0] >= self.seconds
