"""Follow Corridor, the paper's way: the corridor's end attracts, the walls repel (eq. 3-5).

The walls push through the Kinect's sectors and the four sonars (the side ones hear the walls the
Kinect's 57 degree view misses beside the chair), so the chair centres itself where the pushes
balance, with no centreline to track. Ends with ``follow_corridor_accomplished`` inside the eps
neighbourhood of the end, or once past it (so a chair pushed aside never circles back to it).
"""

from __future__ import annotations

import math

from pydantic import BaseModel, ConfigDict, Field

from ateks.behavior import Behavior, Command, Observation
from ateks.behaviors.follow_corridor import FollowCorridor
from ateks.behaviors.navigation import (
    leg_perception,
    limit,
    require_leg,
    require_plan,
    sonar_weights,
)
from ateks.behaviors.paper.fields import CORRIDOR_TRUST, field_step
from ateks.mission import corridor_end
from ateks.perception import goal_reached


class PaperCorridorParams(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")

    sonar_reliability: dict[str, float] = Field(
        default_factory=lambda: dict(CORRIDOR_TRUST), description="reliability factor per sonar name"
    )


class PaperFollowCorridor(Behavior):
    name = "paper_follow_corridor"
    profile = "paper"
    variant_of = "follow_corridor"
    outcomes = FollowCorridor.outcomes
    Params = PaperCorridorParams
    leg_needs = FollowCorridor.leg_needs

    def start(self, context):
        super().start(context)
        leg = require_leg(context)
        if leg.corridor is None:
            raise ValueError("a follow_corridor leg needs a corridor")
        self.start_point, self.end_point = corridor_end(require_plan(context), leg)
        self.perception = leg_perception(context)
        self.reach = leg.max_distance or self.perception.d_max
        self.reliability = sonar_weights(context.sonar_names, self.params.sonar_reliability)

    def step(self, observation: Observation) -> Command:
        pose = observation.pose
        law = field_step(observation, self.perception, self.end_point, self.reach, self.reliability)
        (ax, ay), (bx, by) = self.start_point, self.end_point
        length = math.hypot(bx - ax, by - ay)
        along = ((pose.x - ax) * (bx - ax) + (pose.y - ay) * (by - ay)) / length
        done = goal_reached(pose, bx, by, self.perception.epsilon) or along >= length
        return Command(*limit(law.v, law.w, self.perception),
                       outcome="follow_corridor_accomplished" if done else None)  # fmt: skip
