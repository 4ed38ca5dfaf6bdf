"""Turn: rotate in place to a heading, by an angle (a U-turn is 180 degrees), or toward the next goal.

Ends with ``turn_accomplished`` once the heading is within the tolerance and the chair has
stopped rotating. The rate is proportional to the remaining angle, never above wmax.
"""

from __future__ import annotations

import math

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from ateks.behavior import Behavior, Command, Observation
from ateks.geometry import wrap_angle
from ateks.perception import swept_clearances
from behaviors.navigation import bearing_to, leg_goal, leg_perception, limit, require_plan


class TurnParams(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")

    tolerance_deg: float = Field(1.0, gt=0, description="heading error that counts as done [deg]")
    gain: float = Field(1.2, gt=0, description="turn rate per radian of error [1/s]")
    min_rate: float = Field(
        0.05, ge=0, description="slowest turn while outside the tolerance [rad/s]"
    )
    settle_rate: float = Field(
        0.03, gt=0, description="measured rate below which it has stopped [rad/s]"
    )
    min_clearance: float = Field(0.05, ge=0, description="swept footprint's least gap [m]")
    horizon: float = Field(1.5, gt=0, description="how far ahead a motion is swept [s]")
    creep_speed: float = Field(0.1, gt=0, description="speed of the arcs and creeps [m/s]")


class Turn(Behavior):
    """The leg's ``heading_deg`` (absolute), ``turn_by_deg`` (relative to the heading at the start)
    or, with neither, the bearing of the upcoming leg's goal."""

    name = "turn"
    outcomes = ("turn_accomplished",)
    Params = TurnParams

    def start(self, context):
        super().start(context)
        self.limits = leg_perception(context)
        self.target: float | None = None

    def _target(self, observation: Observation) -> float:
        leg = self.context.leg
        pose = observation.pose
        if leg is not None and leg.heading_deg is not None:
            return math.radians(leg.heading_deg)
        if leg is not None and leg.turn_by_deg is not None:
            return float(wrap_angle(pose.theta + math.radians(leg.turn_by_deg)))
        upcoming = self.context.mission.upcoming
        if upcoming is None:
            raise ValueError("a turn leg needs heading_deg or turn_by_deg when no leg follows it")
        return pose.theta + bearing_to(pose, leg_goal(require_plan(self.context), upcoming, pose))

    def step(self, observation: Observation) -> Command:
        if self.target is None:
            self.target = self._target(observation)
        error = float(wrap_angle(self.target - observation.pose.theta))
        tolerance = math.radians(self.params.tolerance_deg)
        if abs(error) <= tolerance and abs(observation.measured_w) <= self.params.settle_rate:
            return Command(0.0, 0.0, outcome="turn_accomplished")
        rate = self.params.gain * error
        if abs(error) > tolerance / 2:
            rate = math.copysign(max(abs(rate), self.params.min_rate), error)
        else:
            return Command(0.0, 0.0)
        v, w = self._clear_motion(observation, *limit(0.0, rate, self.limits))
        return Command(v, w)

    def _clear_motion(self, observation: Observation, v: float, w: float) -> tuple[float, float]:
        """Turn in place where the swept footprint stays clear; else the first clear arc or creep
        (forward or back) that makes room; else stand. Near a corridor's end wall a chair cannot
        spin, but it can arc away from the wall while it turns."""
        p = self.params
        turn = math.copysign(max(abs(w), 0.15), w)
        candidates = np.array([(v, w), (p.creep_speed, turn), (-p.creep_speed, turn),
                               (p.creep_speed, 0.0), (-p.creep_speed, 0.0)])  # fmt: skip
        points = observation.sensed_points(self.limits)
        clearances = swept_clearances(points, candidates, p.horizon, self.limits)
        clear = np.flatnonzero(clearances >= p.min_clearance)
        if len(clear) == 0:
            return 0.0, 0.0
        return float(candidates[clear[0], 0]), float(candidates[clear[0], 1])
