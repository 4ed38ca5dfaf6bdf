"""Parking, the sub-state of Move In Room: an arc that ends parallel to an object at a set gap.

The target pose lies beside the face of the leg's ``park`` object nearest to the leg's node:
parallel to it (whichever of the two directions is closer to the current heading), with the chair's
side ``park_gap`` from the face. A polar pose controller (Siegwart et al., *Autonomous Mobile
Robots*, 3.6) drives smooth arcs to it, backing up when the target lies behind; the last degrees are
turned in place. Ends with ``parking_accomplished``.
"""

from __future__ import annotations

import math

from pydantic import BaseModel, ConfigDict, Field

from ateks.behavior import Behavior, Command, Observation
from ateks.geometry import Pose2D, wrap_angle
from ateks.sim.world import object_faces
from behaviors.navigation import leg_perception, limit, project_on_line, require_leg, require_world


class ParkingParams(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")

    heading_tolerance_deg: float = Field(
        3.0, gt=0, description="heading error that counts as parked"
    )
    position_tolerance: float = Field(0.05, gt=0, description="distance to the target pose [m]")
    speed: float = Field(0.25, gt=0, description="top parking speed [m/s]")
    k_rho: float = Field(0.4, gt=0, description="speed per metre to go [1/s]")
    k_alpha: float = Field(1.0, gt=0, description="turn rate per radian of bearing error [1/s]")
    k_beta: float = Field(
        -0.3, lt=0, description="turn rate per radian of final-heading error [1/s]"
    )
    settle_rate: float = Field(
        0.03, gt=0, description="measured rate below which the chair is still"
    )


def parking_pose(
    faces, node: tuple[float, float], gap: float, width: float, heading: float
) -> Pose2D:
    """Beside the face nearest ``node``: parallel to it, the chair's side ``gap`` away."""

    def distance(face):
        foot = project_on_line(node, *face)
        (ax, ay), (bx, by) = face
        t = ((foot[0] - ax) * (bx - ax) + (foot[1] - ay) * (by - ay)) / (
            (bx - ax) ** 2 + (by - ay) ** 2
        )
        t = min(max(t, 0.0), 1.0)
        return math.hypot(node[0] - ax - t * (bx - ax), node[1] - ay - t * (by - ay))

    a, b = min(faces, key=distance)
    foot = project_on_line(node, a, b)
    length = math.hypot(b[0] - a[0], b[1] - a[1])
    dx, dy = (b[0] - a[0]) / length, (b[1] - a[1]) / length
    nx, ny = -dy, dx
    if (node[0] - foot[0]) * nx + (node[1] - foot[1]) * ny < 0:
        nx, ny = -nx, -ny
    offset = gap + width / 2
    along = math.atan2(dy, dx)
    facing = min((along, along + math.pi), key=lambda h: abs(float(wrap_angle(h - heading))))
    return Pose2D(foot[0] + nx * offset, foot[1] + ny * offset, float(wrap_angle(facing)))


class Parking(Behavior):
    name = "parking"
    outcomes = ("parking_accomplished",)
    Params = ParkingParams

    def start(self, context):
        super().start(context)
        leg = require_leg(context)
        if leg.park is None or leg.node is None:
            raise ValueError("a parking leg needs `node` and `park` (the object to park beside)")
        self.world = require_world(context)
        self.faces = object_faces(self.world, leg.park)
        self.limits = leg_perception(context)
        self.target: Pose2D | None = None

    def step(self, observation: Observation) -> Command:
        pose = observation.pose
        if self.target is None:
            leg = self.context.leg
            self.target = parking_pose(self.faces, self.world.nodes[leg.node], leg.park_gap,
                                       self.limits.footprint_width, pose.theta)  # fmt: skip
        p = self.params
        target = self.target
        rho = pose.distance_to(target.x, target.y)
        heading_error = float(wrap_angle(target.theta - pose.theta))
        if rho <= p.position_tolerance:
            if (abs(heading_error) <= math.radians(p.heading_tolerance_deg)
                    and abs(observation.frame.measured_w) <= p.settle_rate):  # fmt: skip
                return Command(0.0, 0.0, outcome="parking_accomplished")
            return Command(*limit(0.0, p.k_alpha * heading_error, self.limits))
        towards = math.atan2(target.y - pose.y, target.x - pose.x)
        alpha = float(wrap_angle(towards - pose.theta))
        direction = 1.0
        if abs(alpha) > math.pi / 2:  # the target is behind: back up into it
            direction = -1.0
            towards += math.pi
            alpha = float(wrap_angle(towards - pose.theta))
        beta = float(wrap_angle(target.theta - towards))
        v = direction * min(p.k_rho * rho, p.speed)
        w = p.k_alpha * alpha + p.k_beta * beta
        return Command(*limit(v, w, self.limits))
