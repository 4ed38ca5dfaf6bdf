"""Move In Room, the paper's way: eq. 3-5 toward the node through its control points, ratio law.

Each control point and the node is reached inside its eps neighbourhood. Ends with
``start_parking`` when the leg parks there, else ``move_in_room_accomplished``; ``no_progress``
when the way left has not shrunk for a while (a bound the paper does not have: failure is a state).
"""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict, Field

from ateks.behavior import Behavior, Command, Observation
from ateks.behaviors.move_in_room import MoveInRoom
from ateks.behaviors.navigation import (
    ProgressWatch,
    leg_perception,
    limit,
    require_leg,
    require_plan,
    sonar_weights,
    way_left,
)
from ateks.behaviors.paper.fields import ROOM_TRUST, field_step
from ateks.perception import goal_reached


class PaperRoomParams(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")

    sonar_reliability: dict[str, float] = Field(
        default_factory=lambda: dict(ROOM_TRUST), description="reliability factor per sonar name"
    )
    progress_distance: float = Field(0.5, gt=0, description="progress that resets the stall clock [m]")
    progress_time: float = Field(40.0, gt=0, description="time without progress that fails the leg [s]")
    reach: float | None = Field(None, gt=0, description="how far the sectors read when the leg "
                                "gives no max_distance [m] (default: dmax)")


class PaperMoveInRoom(Behavior):
    name = "paper_move_in_room"
    profile = "paper"
    variant_of = "move_in_room"
    outcomes = MoveInRoom.outcomes
    Params = PaperRoomParams
    leg_needs = MoveInRoom.leg_needs

    def start(self, context):
        super().start(context)
        leg = require_leg(context)
        if leg.node is None:
            raise ValueError("a move_in_room leg needs a node")
        self.perception = leg_perception(context)
        self.reach = leg.max_distance or self.params.reach or self.perception.d_max
        self.waypoints = [*leg.control_points, require_plan(context).nodes[leg.node]]
        self.reliability = sonar_weights(context.sonar_names, self.params.sonar_reliability)
        self.progress = ProgressWatch(self.params.progress_distance, self.params.progress_time)

    def step(self, observation: Observation) -> Command:
        pose, eps = observation.pose, self.perception.epsilon
        while len(self.waypoints) > 1 and goal_reached(pose, *self.waypoints[0], eps):
            self.waypoints.pop(0)
        law = field_step(observation, self.perception, self.waypoints[0], self.reach, self.reliability)
        outcome = None
        if len(self.waypoints) == 1 and goal_reached(pose, *self.waypoints[0], eps):
            outcome = "start_parking" if self.context.leg.park else "move_in_room_accomplished"
        elif self.progress.stalled(observation.time, way_left(pose, self.waypoints)):
            outcome = "no_progress"
        return Command(*limit(law.v, law.w, self.perception), outcome=outcome)
