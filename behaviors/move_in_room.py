"""Move In Room: potential fields toward the leg's node through its control points.

Attraction to the next waypoint (eq. 5), repulsion from the Kinect sectors within dmax and from the
front sonars (eq. 3-4), velocities by ratios of Vmax and wmax. Two additions to the paper keep it
out of trouble: a circulation force round an obstacle that blocks the goal (no local minimum), and a
push from the near-field memory of obstacles beside the chair that the Kinect no longer sees. Ends inside the eps neighbourhood
of the node: ``start_parking`` when the leg asks to park there, else ``move_in_room_accomplished``.
"""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict, Field

from ateks.behavior import Behavior, Command, Observation
from ateks.perception import (
    attraction,
    circulation,
    circulation_side,
    goal_in_robot_frame,
    goal_reached,
    near_repulsion,
    resultant,
    velocity_command,
)
from behaviors.navigation import leg_perception, limit, require_leg, require_world, sonar_weights

FRONT_SONARS = {"front": 0.5, "front_left": 0.5, "front_right": 0.5, "left": 0.3, "right": 0.3}


class MoveInRoomParams(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")

    sonar_reliability: dict[str, float] = Field(
        default_factory=lambda: dict(FRONT_SONARS),
        description="reliability factor per sonar name in the force sum (others are ignored)",
    )
    waypoint_radius: float = Field(
        0.4, gt=0, description="when an intermediate point counts as passed [m]"
    )
    circulation_weight: float = Field(1.0, ge=0, description="scale of the go-round force (0: off)")
    near_reach: float = Field(
        0.5, gt=0, description="footprint gap at which remembered obstacles push [m]"
    )
    near_weight: float = Field(1.0, ge=0, description="scale of the near-field push (0: off)")


class MoveInRoom(Behavior):
    name = "move_in_room"
    outcomes = ("move_in_room_accomplished", "start_parking")
    Params = MoveInRoomParams

    def start(self, context):
        super().start(context)
        leg = require_leg(context)
        world = require_world(context)
        if leg.node is None:
            raise ValueError("a move_in_room leg needs a node")
        self.perception = leg_perception(context)
        self.reach = leg.max_distance or self.perception.d_max
        self.waypoints = [*leg.control_points, world.nodes[leg.node]]
        self.reliability = sonar_weights(context.sonar_names, self.params.sonar_reliability)
        self.side: float | None = None

    def step(self, observation: Observation) -> Command:
        pose = observation.pose
        while len(self.waypoints) > 1 and goal_reached(
            pose, *self.waypoints[0], self.params.waypoint_radius
        ):
            self.waypoints.pop(0)
        goal = self.waypoints[0]
        percept = observation.perceive(self.perception, self.reach, self.reliability)
        pull = attraction(goal_in_robot_frame(pose, *goal))
        near = near_repulsion(observation.remembered, self.perception, self.params.near_reach)
        push = percept.repulsion + self.params.near_weight * near
        force = resultant(pull, push, self.perception) + self._around(pull, percept)
        v, w = limit(*velocity_command(force, self.perception), self.perception)
        outcome = None
        if len(self.waypoints) == 1 and goal_reached(pose, *goal, self.perception.epsilon):
            outcome = "start_parking" if self.context.leg.park else "move_in_room_accomplished"
        return Command(v, w, outcome=outcome)

    def _around(self, pull, percept):
        """Circulation round an obstacle in the way; the side is kept until the way is free."""
        tangent = circulation(pull, percept.repulsion, self.side or 1.0)
        if not tangent.any():
            self.side = None
            return tangent
        if self.side is None:
            self.side = circulation_side(pull, percept.repulsion, percept.sectors)
            tangent = circulation(pull, percept.repulsion, self.side)
        return self.params.circulation_weight * tangent
