"""Collision Avoidance: the safety layer that runs in a parallel region of the chart.

In ``watch`` mode it has no opinion until a reading violates the active leg's minimum distance,
or comes closer ahead than that distance plus the chair's stopping distance at its measured speed;
then it raises ``collision_imminent``. In ``avoid`` mode it overrides every mission command (a
higher priority): it brakes, turns away from the nearest obstacles, and raises ``path_clear`` once
the readings have stayed clear for a few ticks.
"""

from __future__ import annotations

import math
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field

from ateks.behavior import Behavior, Command, Observation
from behaviors.navigation import leg_perception, limit

#: Minimum distances by leg kind where the leg does not set its own (the paper: doorway passing,
#: moving in a room and following a corridor need different spaces).
KIND_MIN_DISTANCE = {"doorway_passing": 0.05, "parking": 0.04, "turn": 0.04}


class CollisionParams(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")

    mode: Literal["watch", "avoid"] = "watch"
    min_distance: float = Field(0.25, ge=0, description="default minimum distance [m]")
    kind_min_distance: dict[str, float] = Field(
        default_factory=lambda: dict(KIND_MIN_DISTANCE),
        description="minimum distance per leg kind, when the leg sets none [m]",
    )
    deceleration: float = Field(0.8, gt=0, description="braking the chair can count on [m/s^2]")
    reaction_time: float = Field(0.2, ge=0, description="sensing and control latency [s]")
    clear_margin: float = Field(0.1, ge=0, description="extra distance before handing back [m]")
    clear_ticks: int = Field(3, ge=1, description="ticks the readings must stay clear")
    turn_rate: float = Field(0.3, ge=0, description="rate of turning away while stopped [rad/s]")


class CollisionAvoidance(Behavior):
    name = "collision_avoidance"
    Params = CollisionParams
    priority = 100

    @classmethod
    def declared_outcomes(cls, params: CollisionParams) -> tuple[str, ...]:
        return ("collision_imminent",) if params.mode == "watch" else ("path_clear",)

    def start(self, context):
        super().start(context)
        self.clear_for = 0

    def _min_distance(self) -> float:
        leg = self.context.leg
        if leg is None:
            return self.params.min_distance
        if leg.min_distance is not None:
            return leg.min_distance
        return self.params.kind_min_distance.get(leg.kind, self.params.min_distance)

    def _stopping_distance(self, speed: float) -> float:
        speed = max(speed, 0.0)
        return speed * self.params.reaction_time + speed * speed / (2 * self.params.deceleration)

    def step(self, observation: Observation) -> Command | None:
        perception = leg_perception(self.context)
        percept = observation.perceive(perception)
        minimum = self._min_distance()
        speed = observation.frame.measured_v
        if self.params.mode == "watch":
            if percept.violates(minimum, self._stopping_distance(speed)):
                return Command(0.0, 0.0, outcome="collision_imminent")
            return None
        margin = self.params.clear_margin
        clear = not percept.violates(minimum + margin, self._stopping_distance(speed))
        self.clear_for = self.clear_for + 1 if clear else 0
        push_y = float(percept.repulsion[1])
        turn = 0.0
        if abs(speed) < 0.05 and percept.clearance > minimum / 2 and abs(push_y) > 1e-6:
            turn = math.copysign(self.params.turn_rate, push_y)
        v, w = limit(0.0, turn, perception)
        outcome = "path_clear" if self.clear_for >= self.params.clear_ticks else None
        return Command(v, w, outcome=outcome)
