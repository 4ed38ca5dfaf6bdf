"""Helpers the built-in behaviors share: targets from the mission, limits, sonar weights."""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from ateks.behavior import BehaviorContext, Observation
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


def bearing_to(pose: Pose2D, point: Point) -> float:
    """Angle from the chair's heading to ``point`` [rad], wrapped."""
    return float(wrap_angle(math.atan2(point[1] - pose.y, point[0] - pose.x) - pose.theta))


def limit(v: float, w: float, params: PerceptionParams) -> tuple[float, float]:
    """Clip to the chair's velocity limits (Vmax, wmax); NaN never leaves a behavior."""
    if not (math.isfinite(v) and math.isfinite(w)):
        return 0.0, 0.0
    return (min(max(v, -params.v_max), params.v_max), min(max(w, -params.w_max), params.w_max))


def standing_walls(observation: Observation, plan: BuildingPlan | None) -> np.ndarray:
    """The plan's wall points (world frame) the runner's evidence leaves standing
    (``Observation.walls``: those the Kinect has not seen through; a fix that is off puts a jamb
    into a real opening), else all of the plan's, door openings left out."""
    if observation.walls is not None:
        return observation.walls
    return plan.solid_walls if plan is not None else np.zeros((0, 2))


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
