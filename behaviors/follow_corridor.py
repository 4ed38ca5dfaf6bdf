"""Follow Corridor: along a corridor's centreline to its end (or to the leg's node on it).

Pure pursuit of a carrot ``lookahead`` ahead on the centreline gives a smooth, non-oscillating
path; small turn rates inside a dead band are dropped, so sensor noise does not make w chatter
around zero. Something in the chair's path slows it down; the safety region handles the rest. Ends with ``follow_corridor_accomplished`` within eps of the end.
"""

from __future__ import annotations

import math

from pydantic import BaseModel, ConfigDict, Field

from ateks.behavior import Behavior, Command, Observation
from ateks.mission import corridor_end
from behaviors.navigation import leg_perception, limit, require_leg, require_plan


class CorridorParams(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")

    lookahead: float = Field(1.2, gt=0, description="pure-pursuit carrot distance [m]")
    dead_band: float = Field(0.008, ge=0, description="turn rates below this are dropped [rad/s]")
    slow_distance: float = Field(
        1.5, gt=0, description="obstacle gap ahead that starts slowing [m]"
    )
    heading_gate_deg: float = Field(
        50.0, gt=0, description="turn in place beyond this heading error"
    )


class FollowCorridor(Behavior):
    name = "follow_corridor"
    outcomes = ("follow_corridor_accomplished",)
    Params = CorridorParams
    leg_needs = ("corridor",)

    def start(self, context):
        super().start(context)
        leg = require_leg(context)
        if leg.corridor is None:
            raise ValueError("a follow_corridor leg needs a corridor")
        self.start_point, self.end_point = corridor_end(require_plan(context), leg)
        dx = self.end_point[0] - self.start_point[0]
        dy = self.end_point[1] - self.start_point[1]
        self.length = math.hypot(dx, dy)
        self.ux, self.uy = dx / self.length, dy / self.length
        self.perception = leg_perception(context)

    def step(self, observation: Observation) -> Command:
        pose, p = observation.pose, self.params
        rx, ry = pose.x - self.start_point[0], pose.y - self.start_point[1]
        along = rx * self.ux + ry * self.uy
        done = along >= self.length - self.perception.epsilon
        carrot_along = min(along + p.lookahead, self.length + p.lookahead)
        cx = self.start_point[0] + self.ux * carrot_along
        cy = self.start_point[1] + self.uy * carrot_along
        c, s = math.cos(pose.theta), math.sin(pose.theta)
        fx, fy = c * (cx - pose.x) + s * (cy - pose.y), -s * (cx - pose.x) + c * (cy - pose.y)
        bearing = math.atan2(fy, fx)
        if abs(bearing) > math.radians(p.heading_gate_deg):
            v, w = 0.0, math.copysign(self.perception.w_max, bearing)
        else:
            v = self.perception.v_max * self._slowdown(observation)
            w = 2.0 * v * fy / (fx * fx + fy * fy)
            if abs(w) < p.dead_band:
                w = 0.0
        outcome = "follow_corridor_accomplished" if done else None
        return Command(*limit(v, w, self.perception), outcome=outcome)

    def _slowdown(self, observation: Observation) -> float:
        """1 on a free corridor; down to 0.2 as something in the chair's path comes closer."""
        ahead = observation.perceive(self.perception).ahead
        return min(1.0, max(0.2, ahead / self.params.slow_distance))
