"""Turn, the paper's way: in place, at the ratio law's share of wmax toward the target heading.

The target is the default Turn's (a heading, a relative angle, or the bearing of the next leg's
goal: Fig. 10's heading adjustment); the paper sweeps no footprint and plans no manoeuvre, so this
one does not either: the safety region is what stops a turn that would touch.
"""

from __future__ import annotations

import math

from pydantic import BaseModel, ConfigDict, Field

from ateks.behavior import Command, Observation
from ateks.behaviors.navigation import limit
from ateks.behaviors.paper.fields import heading_rate
from ateks.behaviors.turn import Turn
from ateks.geometry import wrap_angle


class PaperTurnParams(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")

    tolerance_deg: float = Field(1.0, gt=0, description="heading error that counts as done [deg]")
    settle_rate: float = Field(
        0.03, gt=0, description="measured rate below which it has stopped [rad/s]"
    )


class PaperTurn(Turn):
    name = "paper_turn"
    profile = "paper"
    variant_of = "turn"
    Params = PaperTurnParams

    def step(self, observation: Observation) -> Command:
        if self.target is None:
            self.target = self._target(observation)
        error = float(wrap_angle(self.target - observation.pose.theta))
        if (abs(error) <= math.radians(self.params.tolerance_deg)
                and abs(observation.measured_w) <= self.params.settle_rate):  # fmt: skip
            return Command(0.0, 0.0, outcome="turn_accomplished")
        return Command(*limit(0.0, heading_rate(error, self.limits.w_max), self.limits))
