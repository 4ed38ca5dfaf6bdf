"""Doorway Passing: through a named door via control points 1 m before and after its centre.

Three phases, as in the paper: approach the first control point with potential fields read only up
to dmax-dp; turn in place toward the door axis (Fig. 10's heading adjustment); pass,
pulled along the door axis while the walls and jambs push only across it, the side sonars weighted
as the most reliable readings. Ends with ``doorway_passing_accomplished`` at the second point.
"""

from __future__ import annotations

import math

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from ateks.behavior import Behavior, Command, Observation
from ateks.geometry import Pose2D
from ateks.mission import door_control_points
from ateks.perception import attraction, goal_in_robot_frame, resultant, velocity_command
from behaviors.navigation import (
    bearing_to,
    leg_perception,
    limit,
    require_leg,
    require_world,
    sonar_weights,
)

SIDE_TRUST = {"left": 1.0, "right": 1.0, "rear_left_side": 1.0, "rear_right_side": 1.0,
              "front_left": 0.6, "front_right": 0.6, "front": 0.3}  # fmt: skip


class DoorwayParams(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")

    control_offset: float = Field(1.0, gt=0, description="control points before/after the door [m]")
    approach_radius: float = Field(0.2, gt=0, description="the first control point is reached [m]")
    align_tolerance_deg: float = Field(8.0, gt=0, description="heading error allowed when passing")
    lookahead: float = Field(0.6, gt=0, description="pure-pursuit carrot along the door axis [m]")
    pass_speed: float = Field(0.35, gt=0, description="speed through the door [m/s]")
    rear_clearance: float = Field(
        0.45, ge=0, description="how far the chair's rear must clear the door before it is done [m]"
    )
    turn_gain: float = Field(1.2, gt=0, description="turn rate per radian while aligning [1/s]")
    sonar_reliability: dict[str, float] = Field(
        default_factory=lambda: dict(SIDE_TRUST), description="reliability per sonar name"
    )


class DoorwayPassing(Behavior):
    name = "doorway_passing"
    outcomes = ("doorway_passing_accomplished",)
    Params = DoorwayParams

    def start(self, context):
        super().start(context)
        leg = require_leg(context)
        if leg.door is None:
            raise ValueError("a doorway_passing leg needs a door")
        self.world = require_world(context)
        self.perception = leg_perception(context)
        self.reach = leg.max_distance or self.perception.d_max_doorway
        self.reliability = sonar_weights(context.sonar_names, self.params.sonar_reliability)
        self.points: tuple | None = None
        self.phase = "approach"

    def _setup(self, pose: Pose2D) -> None:
        leg = self.context.leg
        if len(leg.control_points) >= 2:
            self.points = (tuple(leg.control_points[0]), tuple(leg.control_points[-1]))
        else:
            self.points = door_control_points(self.world, leg.door, (pose.x, pose.y),
                                              self.params.control_offset)  # fmt: skip
        (ax, ay), (bx, by) = self.points
        length = math.hypot(bx - ax, by - ay)
        self.axis = np.array([(bx - ax) / length, (by - ay) / length])
        self.length = length
        rear_out = length / 2 + self.perception.footprint_length / 2 + self.params.rear_clearance
        self.finish = max(length - self.perception.epsilon, rear_out)

    def step(self, observation: Observation) -> Command:
        pose = observation.pose
        if self.points is None:
            self._setup(pose)
        first = self.points[0]
        along = float(np.dot([pose.x - first[0], pose.y - first[1]], self.axis))
        if along >= self.finish:
            return Command(*self._pass(observation, along), outcome="doorway_passing_accomplished")
        if self.phase == "approach":
            close = pose.distance_to(*first) <= self.params.approach_radius
            lateral = float(
                np.dot([pose.x - first[0], pose.y - first[1]], [-self.axis[1], self.axis[0]])
            )
            if close or (along >= 0 and abs(lateral) <= self.params.approach_radius / 2):
                self.phase = "align"
            else:
                return Command(*self._approach(observation, first))
        if (
            self.phase == "pass"
            and along < 0.3
            and abs(bearing_to(pose, self._carrot(along)))
            > math.radians(3 * self.params.align_tolerance_deg)
        ):  # knocked off course before the frame (by the safety layer, say): align again
            self.phase = "align"
        if self.phase == "align":
            error = bearing_to(pose, self._carrot(along))
            if abs(error) > math.radians(self.params.align_tolerance_deg):
                return Command(*limit(0.0, self.params.turn_gain * error, self.perception))
            self.phase = "pass"
        return Command(*self._pass(observation, along))

    def _carrot(self, along: float) -> tuple[float, float]:
        """The pure-pursuit target: ``lookahead`` further along the door axis."""
        first = self.points[0]
        ahead = min(max(along, 0.0) + self.params.lookahead, self.length + self.params.lookahead)
        return (first[0] + self.axis[0] * ahead, first[1] + self.axis[1] * ahead)

    def _approach(self, observation: Observation, goal) -> tuple[float, float]:
        percept = observation.perceive(self.perception, self.reach, self.reliability)
        pull = attraction(goal_in_robot_frame(observation.pose, *goal))
        force = resultant(pull, percept.repulsion, self.perception)
        return limit(*velocity_command(force, self.perception), self.perception)

    def _pass(self, observation: Observation, along: float) -> tuple[float, float]:
        """Pure pursuit of a carrot on the door axis; repulsion kept only across the axis."""
        pose = observation.pose
        carrot = self._carrot(along)
        percept = observation.perceive(self.perception, self.reach, self.reliability)
        c, s = math.cos(pose.theta), math.sin(pose.theta)
        across_world = np.array([-self.axis[1], self.axis[0]])
        across_robot = np.array([across_world[0] * c + across_world[1] * s,
                                 -across_world[0] * s + across_world[1] * c])  # fmt: skip
        sideways = float(np.dot(percept.repulsion, across_robot)) * across_robot
        force = resultant(attraction(goal_in_robot_frame(pose, *carrot)), sideways, self.perception)
        v, w = velocity_command(force, self.perception)
        return limit(min(v, self.params.pass_speed), w, self.perception)
