"""Collision Avoidance, the paper's way: triggered by the violation of the maximum allowed
distance of the sensors, and then in charge until no reading violates it.

``watch`` raises ``collision_imminent`` when the Kinect's grid or one of the paper's four sonars
reads closer to the footprint than the leg's minimum distance (the paper's distance parameters
differ by behavior; so do the legs'). ``avoid`` stops moving on and turns away from the nearest
reading at wmax (the paper: "the robot cannot completely stop and manages to avoid the object");
``path_clear`` once the readings have stayed clear for a few ticks. ``escape`` (the paper has
none) is the default one, for the chart's timeout route.
"""

from __future__ import annotations

import math

import numpy as np
from pydantic import Field

from ateks.behavior import Command, Observation
from ateks.behaviors.collision_avoidance import CollisionAvoidance, CollisionParams
from ateks.behaviors.navigation import leg_perception, limit, sonar_weights
from ateks.behaviors.paper.fields import ROOM_TRUST
from ateks.perception import footprint_gaps


class PaperCollisionParams(CollisionParams):
    sonar_reliability: dict[str, float] = Field(
        default_factory=lambda: dict(ROOM_TRUST), description="the sonars it reads (factor > 0)"
    )


class PaperCollisionAvoidance(CollisionAvoidance):
    name = "paper_collision_avoidance"
    profile = "paper"
    variant_of = "collision_avoidance"
    Params = PaperCollisionParams

    def step(self, observation: Observation) -> Command | None:
        if self.params.mode == "escape":
            return super().step(observation)
        perception = leg_perception(self.context)
        weights = sonar_weights(self.context.sonar_names, self.params.sonar_reliability)
        percept = observation.perceive(perception, sonar_reliability=weights)
        readings = np.concatenate((percept.near_points, percept.sonar_points))
        minimum = self._min_distance()
        gaps = footprint_gaps(readings, perception)
        clearance = float(gaps.min()) if len(gaps) else math.inf
        if self.params.mode == "watch":
            return Command(0.0, 0.0, outcome="collision_imminent") if clearance < minimum else None
        self.clear_for = self.clear_for + 1 if clearance >= minimum + self.params.side_margin else 0
        if self.clear_for >= self.params.clear_ticks:
            return Command(0.0, 0.0, outcome="path_clear")
        nearest = readings[int(np.argmin(gaps))] if len(readings) else (1.0, 0.0)
        away = -math.copysign(1.0, nearest[1]) if abs(nearest[1]) > 1e-6 else 1.0
        return Command(*limit(0.0, away * perception.w_max, perception))
