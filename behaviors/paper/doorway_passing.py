"""Doorway Passing, the paper's way: two control points 1 m before and after the door centre,
eq. 3-5 with perception read up to dmax-dp and the side sonars trusted most.

- ``approach``: fields to the near control point, reached inside eps -> ``at_control_point``.
- ``align``: Fig. 10's heading adjustment toward the next goal (the far control point), in place
  at the ratio law's share of wmax -> ``aligned``.
- ``pass``: fields to the far control point, reached inside eps -> ``doorway_passing_accomplished``.
- ``back_out``: the paper has none; the default one is kept, for a chart that routes a timeout
  there.
"""

from __future__ import annotations

import math

from pydantic import Field

from ateks.behavior import Command, Observation
from ateks.behaviors.doorway_passing import DoorwayParams, DoorwayPassing
from ateks.behaviors.navigation import bearing_to, limit
from ateks.behaviors.paper.fields import DOOR_TRUST, field_step, heading_rate
from ateks.geometry import wrap_angle
from ateks.perception import goal_reached


class PaperDoorwayParams(DoorwayParams):
    sonar_reliability: dict[str, float] = Field(
        default_factory=lambda: dict(DOOR_TRUST), description="reliability factor per sonar name"
    )


class PaperDoorwayPassing(DoorwayPassing):
    name = "paper_doorway_passing"
    profile = "paper"
    variant_of = "doorway_passing"
    Params = PaperDoorwayParams

    def _far_point(self) -> tuple[float, float]:
        point = self.door.centre + self.door.offset * self.door.axis
        return float(point[0]), float(point[1])

    def _fields(self, observation: Observation, goal: tuple[float, float], outcome: str) -> Command:
        if goal_reached(observation.pose, *goal, self.perception.epsilon):
            return Command(0.0, 0.0, outcome=outcome)
        law = field_step(observation, self.perception, goal, self.reach, self.reliability)
        return Command(*limit(law.v, law.w, self.perception))

    def _approach(self, observation: Observation) -> Command:
        return self._fields(observation, self.door.near_point(), "at_control_point")

    def _align(self, observation: Observation) -> Command:
        error = bearing_to(observation.pose, self._far_point())
        if (abs(error) <= math.radians(self.params.align_tolerance_deg)
                and abs(observation.measured_w) <= self.params.settle_rate):  # fmt: skip
            return Command(0.0, 0.0, outcome="aligned")
        return Command(*limit(0.0, heading_rate(float(wrap_angle(error)), self.perception.w_max),
                              self.perception))  # fmt: skip

    def _pass(self, observation: Observation) -> Command:
        return self._fields(observation, self._far_point(), "doorway_passing_accomplished")
