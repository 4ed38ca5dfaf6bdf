"""Parking, the sub-state of Move In Room: an arc that ends parallel to an object at a set gap.

The parking line runs beside the face of the leg's ``park`` object nearest to the leg's node, the
chair's side ``park_gap`` from the face. The planner looks for the shortest straight run plus one
circular arc that ends on that line heading along it (either way), checked against what the chair
knows: the building plan's walls and what it has sensed. The face is the plan's where ``park``
names a wall; any other object is found from sensing, the line through the sensed points nearest
the node (until it is seen, the chair drives toward the node and looks round). The chair drives the
path, settles along the line and, if needed, turns the last degrees in place. Where no such path exists it falls back to a polar pose controller (Siegwart et al.,
*Autonomous Mobile Robots*, 3.6) toward the spot beside the node. Ends with ``parking_accomplished``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from ateks.behavior import Behavior, Command, Observation
from ateks.behaviors.navigation import leg_perception, limit, require_leg, require_plan
from ateks.geometry import Pose2D, segment_distance, wrap_angle
from ateks.mission import project_on_line

Segment = tuple[tuple[float, float], tuple[float, float]]


class ParkingParams(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")

    heading_tolerance_deg: float = Field(
        3.0, gt=0, description="heading error that counts as parked"
    )
    position_tolerance: float = Field(0.05, gt=0, description="distance to the fallback target [m]")
    speed: float = Field(0.25, gt=0, description="parking speed [m/s]")
    radius: float = Field(1.0, gt=0, description="preferred radius of the parking arc [m]")
    min_radius: float = Field(0.5, gt=0, description="tightest arc the planner accepts [m]")
    settle_length: float = Field(
        0.3, ge=0, description="straight run along the face after the arc [m]"
    )
    back_beyond: float = Field(
        0.4, gt=0, description="how far past the node it may end before it backs up to it [m]"
    )
    lookahead: float = Field(0.6, gt=0, description="pure-pursuit carrot on the parking line [m]")
    k_rho: float = Field(0.4, gt=0, description="fallback controller: speed per metre [1/s]")
    k_alpha: float = Field(1.0, gt=0, description="fallback controller: rate per radian of bearing")
    k_beta: float = Field(-0.3, lt=0, description="fallback controller: rate per radian of heading")
    settle_rate: float = Field(0.03, gt=0, description="measured rate below which it is still")
    sense_reach: float = Field(2.0, gt=0, description="how far from the node a sensed face may be [m]")
    sense_spread: float = Field(0.6, gt=0, description="sensed points that make one face [m]")
    scan_rate: float = Field(0.2, gt=0, description="turn rate while looking for the object [rad/s]")


@dataclass(frozen=True)
class Maneuver:
    """Straight ahead for ``straight`` metres, then an arc of ``radius`` turning ``turn`` (+1 left)
    onto the parking line (origin, heading)."""

    line: Pose2D
    start: Pose2D
    straight: float
    radius: float
    turn: float

    @property
    def length(self) -> float:
        return self.straight + self.radius * abs(
            float(wrap_angle(self.line.theta - self.start.theta))
        )

    def poses(self, step: float = 0.15) -> list[Pose2D]:
        """Poses along the maneuver, for the obstacle check."""
        out, pose = [], self.start
        for d in np.arange(0.0, self.straight + 1e-9, step):
            out.append(
                Pose2D(
                    pose.x + d * math.cos(pose.theta), pose.y + d * math.sin(pose.theta), pose.theta
                )
            )
        pose = out[-1] if out else pose
        sweep = float(wrap_angle(self.line.theta - pose.theta))
        cx = pose.x - self.turn * self.radius * math.sin(pose.theta)
        cy = pose.y + self.turn * self.radius * math.cos(pose.theta)
        for a in np.linspace(0.0, sweep, max(2, int(abs(sweep) * self.radius / step) + 1)):
            heading = pose.theta + a
            out.append(Pose2D(cx + self.turn * self.radius * math.sin(heading),
                              cy - self.turn * self.radius * math.cos(heading), heading))  # fmt: skip
        return out


def plan_maneuver(pose: Pose2D, line: Pose2D, radius: float, min_radius: float) -> Maneuver | None:
    """A straight run plus one arc from ``pose`` onto ``line`` (None when no such path exists)."""
    local = line.to_local(np.array([[pose.x, pose.y]]))[0]
    phi = float(wrap_angle(pose.theta - line.theta))
    if abs(phi) < math.radians(3):
        return Maneuver(line, pose, 0.0, radius, 1.0) if abs(local[1]) < 0.05 else None
    if abs(phi) > math.radians(150):
        return None
    turn = -math.copysign(1.0, phi)  # pointing right of the line: turn left onto it
    lateral = turn * local[1]  # how far the chair is on the side the turn comes from
    bend = 1.0 - math.cos(phi)
    straight = (lateral - radius * bend) / abs(math.sin(phi))
    if straight < 0:
        radius, straight = lateral / bend, 0.0
        if radius < min_radius:
            return None
    return Maneuver(line, pose, straight, radius, turn)


def parking_line(faces, node: tuple[float, float], gap: float, width: float,
                 facing: int) -> Pose2D:  # fmt: skip
    """Where the chair's centre runs when parked beside the face nearest ``node``: ``gap`` plus half
    the chair's width off the face, heading along it (``facing`` = +1) or against it (-1)."""

    a, b = min(faces, key=lambda face: segment_distance(node, *face))
    foot = project_on_line(node, a, b)
    length = math.hypot(b[0] - a[0], b[1] - a[1])
    dx, dy = (b[0] - a[0]) / length, (b[1] - a[1]) / length
    nx, ny = -dy, dx
    if (node[0] - foot[0]) * nx + (node[1] - foot[1]) * ny < 0:
        nx, ny = -nx, -ny
    offset = gap + width / 2
    heading = math.atan2(dy, dx) + (0.0 if facing > 0 else math.pi)
    return Pose2D(foot[0] + nx * offset, foot[1] + ny * offset, float(wrap_angle(heading)))


def footprint_is_free(points: np.ndarray, pose: Pose2D, length: float, width: float) -> bool:
    """No world-frame obstacle point comes within 2 cm of the chair's footprint at ``pose``."""
    if len(points) == 0:
        return True
    local = pose.to_local(points)
    gap = np.hypot(np.maximum(np.abs(local[:, 0]) - length / 2, 0.0),
                   np.maximum(np.abs(local[:, 1]) - width / 2, 0.0))  # fmt: skip
    return bool(gap.min() > 0.02)


def sensed_face(points: np.ndarray, node: tuple[float, float], reach: float,
                spread: float, min_points: int = 8) -> Segment | None:  # fmt: skip
    """The face an object shows the node, from world-frame sensed points: the principal line of
    the points within ``spread`` of the point nearest the node (None when too few are seen)."""
    if len(points) == 0:
        return None
    distance = np.hypot(points[:, 0] - node[0], points[:, 1] - node[1])
    if distance.min() > reach:
        return None
    nearest = points[int(np.argmin(distance))]
    face = points[np.hypot(*(points - nearest).T) <= spread]
    if len(face) < min_points:
        return None
    centre = face.mean(axis=0)
    _, vectors = np.linalg.eigh(np.cov((face - centre).T))
    direction = vectors[:, -1]
    along = (face - centre) @ direction
    across = float((nearest - centre) @ np.array([-direction[1], direction[0]]))
    base = centre + across * np.array([-direction[1], direction[0]])  # through the nearest point
    a, b = base + along.min() * direction, base + along.max() * direction
    return (float(a[0]), float(a[1])), (float(b[0]), float(b[1]))


class Parking(Behavior):
    name = "parking"
    outcomes = ("parking_accomplished",)
    Params = ParkingParams
    leg_needs = ("node", "park")

    def start(self, context):
        super().start(context)
        leg = require_leg(context)
        if leg.park is None or leg.node is None:
            raise ValueError("a parking leg needs `node` and `park` (the object to park beside)")
        self.plan = require_plan(context)
        self.faces = self.plan.wall_faces(leg.park)
        self.limits = leg_perception(context)
        self.maneuver: Maneuver | None = None
        self.fallback: Pose2D | None = None
        self.phase = "plan"
        self.backing = False  # reversing along the line to beside the node

    def _known_points(self, observation: Observation) -> np.ndarray:
        """What the chair knows is there, world frame, within 5 m: the plan's walls and what the
        Kinect has seen. Sonar echoes are left out: spread over its cone, an oblique echo off the
        very wall the chair parks by lies in front of that wall and would block every path."""
        pose = observation.pose
        near = observation.perceive(self.limits).near_points
        sensed = pose.to_parent(np.concatenate((observation.remembered, near)))
        walls = self.plan.wall_points()
        known = np.vstack((sensed, walls))
        return known[np.hypot(known[:, 0] - pose.x, known[:, 1] - pose.y) < 5.0]

    def _plan(self, observation: Observation) -> None:
        """The shortest collision-free straight-plus-arc onto either facing of the parking line;
        when there is none, the pose controller toward the spot beside the node."""
        leg, p, limits, pose = self.context.leg, self.params, self.limits, observation.pose
        obstacles = self._known_points(observation)
        node = self.plan.nodes[leg.node]
        options = []
        for facing in (1, -1):
            line = parking_line(self.faces, node, leg.park_gap, limits.footprint_width, facing)
            maneuver = plan_maneuver(pose, line, p.radius, p.min_radius)
            if maneuver is None:
                continue
            path = maneuver.poses()
            end = path[-1]
            # On along the line to beside the node (the line's origin) when the arc lands short
            # of it, else for settle_length; a landing past the node costs the way back to it.
            landed = float(line.to_local(np.array([[end.x, end.y]]))[0][0])
            run = max(p.settle_length, -landed)
            path.extend(Pose2D(end.x + d * math.cos(end.theta), end.y + d * math.sin(end.theta),
                               end.theta) for d in np.arange(0.15, run + 1e-9, 0.15))  # fmt: skip
            path.extend(line.compose(Pose2D(d, 0.0, 0.0))  # the way back beside the node
                        for d in np.arange(0.0, landed + run, 0.15))  # fmt: skip
            if all(footprint_is_free(obstacles, q, limits.footprint_length, limits.footprint_width)
                   for q in path[1:]):  # fmt: skip
                options.append((maneuver.length + run + 2 * max(landed, 0.0), maneuver))
        if options:
            self.maneuver = min(options, key=lambda option: option[0])[1]
            self.phase = "straight" if self.maneuver.straight > 0 else "arc"
            return
        lines = [
            parking_line(self.faces, node, leg.park_gap, limits.footprint_width, f) for f in (1, -1)
        ]
        line = min(lines, key=lambda q: abs(float(wrap_angle(q.theta - pose.theta))))
        foot = line.to_local(np.array([node]))[0]
        self.fallback = line.compose(Pose2D(foot[0], 0.0, 0.0))
        self.phase = "fallback"

    def step(self, observation: Observation) -> Command:
        pose = observation.pose
        if not self.faces:
            face = sensed_face(pose.to_parent(observation.sensed_points(self.limits)),
                               self.plan.nodes[self.context.leg.node], self.params.sense_reach,
                               self.params.sense_spread)  # fmt: skip
            if face is None:
                return self._seek(observation)
            self.faces = [face]
        if self.phase == "plan":
            self._plan(observation)
        if self.phase == "fallback":
            return self._fallback(observation)
        m, p = self.maneuver, self.params
        if self.phase == "straight":
            travelled = m.start.to_local(np.array([[pose.x, pose.y]]))[0][0]
            if travelled >= m.straight:
                self.phase = "arc"
            else:
                carrot = m.start.compose(Pose2D(travelled + p.lookahead, 0.0, 0.0))
                return Command(*self._pursue(pose, carrot))
        if self.phase == "arc":
            if abs(float(wrap_angle(m.line.theta - pose.theta))) > math.radians(5):
                return Command(*limit(p.speed, m.turn * p.speed / m.radius, self.limits))
            self.phase = "settle"
            self.settle_from = m.line.to_local(np.array([[pose.x, pose.y]]))[0][0]
        along = m.line.to_local(np.array([[pose.x, pose.y]]))[0][0]
        heading_error = float(wrap_angle(m.line.theta - pose.theta))
        if along < max(self.settle_from + p.settle_length, 0.0) and not self.backing:
            carrot = m.line.compose(Pose2D(along + p.lookahead, 0.0, 0.0))  # on to beside the node
            return Command(*self._pursue(pose, carrot))
        if along > p.back_beyond or (self.backing and along > 0.05):  # ended past it: back up
            self.backing = True
            return Command(*limit(-p.speed / 2, p.k_alpha * heading_error, self.limits))
        if (
            abs(heading_error) <= math.radians(p.heading_tolerance_deg)
            and abs(observation.measured_w) <= p.settle_rate
        ):
            return Command(0.0, 0.0, outcome="parking_accomplished")
        return Command(*limit(0.0, p.k_alpha * heading_error, self.limits))

    def _seek(self, observation: Observation) -> Command:
        """Not seen the object yet: drive toward the node, and look round once there."""
        pose, p = observation.pose, self.params
        node = self.plan.nodes[self.context.leg.node]
        if pose.distance_to(*node) > self.limits.epsilon:
            return Command(*self._pursue(pose, Pose2D(*node, 0.0)))
        return Command(*limit(0.0, p.scan_rate, self.limits))

    def _pursue(self, pose: Pose2D, carrot: Pose2D) -> tuple[float, float]:
        local = pose.to_local(np.array([[carrot.x, carrot.y]]))[0]
        distance_sq = float(local @ local)
        speed = self.params.speed
        return limit(speed, 2.0 * speed * local[1] / max(distance_sq, 1e-6), self.limits)

    def _fallback(self, observation: Observation) -> Command:
        """The polar pose controller (Siegwart et al.) toward the spot, backing up if behind."""
        pose, p, target = observation.pose, self.params, self.fallback
        rho = pose.distance_to(target.x, target.y)
        heading_error = float(wrap_angle(target.theta - pose.theta))
        if rho <= p.position_tolerance:
            if (
                abs(heading_error) <= math.radians(p.heading_tolerance_deg)
                and abs(observation.measured_w) <= p.settle_rate
            ):
                return Command(0.0, 0.0, outcome="parking_accomplished")
            return Command(*limit(0.0, p.k_alpha * heading_error, self.limits))
        towards = math.atan2(target.y - pose.y, target.x - pose.x)
        alpha = float(wrap_angle(towards - pose.theta))
        direction = 1.0
        if abs(alpha) > math.pi / 2:
            direction, towards = -1.0, towards + math.pi
            alpha = float(wrap_angle(towards - pose.theta))
        beta = float(wrap_angle(target.theta - towards))
        v = direction * min(p.k_rho * rho, p.speed)
        return Command(*limit(v, p.k_alpha * alpha + p.k_beta * beta, self.limits))
