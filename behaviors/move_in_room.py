"""Move In Room: potential fields toward the leg's node through its control points.

Attraction to the next waypoint (eq. 5), repulsion from the Kinect sectors within dmax and from the
front sonars (eq. 3-4), w by the ratio of wmax. Additions to the paper keep it
out of local minima in clutter: where the straight way to the goal is not free of what was sensed,
the attraction points at a route searched through the obstacles seen during the leg
(``ateks.navigation.routing``), else along the free heading nearest the goal (a VFH-style profile of the
near-field obstacle memory, which also covers what the Kinect no longer sees); remembered obstacles
beside the chair push it away, and the speed is Vmax times the resultant's
forward share, cut only by what blocks the way straight ahead. Ends inside the eps neighbourhood of
the node: ``start_parking`` when the leg asks to park there, else ``move_in_room_accomplished``;
``no_progress`` when the way left has not shrunk by ``progress_distance`` in ``progress_time``.
"""

from __future__ import annotations

import math

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from ateks.behavior import Behavior, Command, Observation
from ateks.behaviors.navigation import (
    ProgressWatch,
    leg_perception,
    limit,
    require_leg,
    require_plan,
    sonar_weights,
    way_left,
)
from ateks.geometry import Pose2D, wrap_angle
from ateks.navigation.manoeuvring import ManoeuvreSettings, Manoeuvring
from ateks.navigation.routing import ClearanceGrid, KnownWalls, RouteCosts, carrot, plan_route
from ateks.perception import (
    free_distances,
    goal_in_robot_frame,
    goal_reached,
    near_repulsion,
    resultant,
    velocity_command,
)
from ateks.plan import BuildingPlan

FRONT_SONARS = {"front": 0.5, "front_left": 0.5, "front_right": 0.5, "left": 0.3, "right": 0.3}
HEADINGS = np.radians(np.arange(-90.0, 90.1, 5.0))


class MoveInRoomParams(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")

    sonar_reliability: dict[str, float] = Field(
        default_factory=lambda: dict(FRONT_SONARS),
        description="reliability factor per sonar name in the force sum (others are ignored)",
    )
    waypoint_radius: float = Field(0.4, gt=0, description="an intermediate point is passed [m]")
    lookahead: float = Field(
        2.0, gt=0, description="free way that makes a heading count as open [m]"
    )
    margin: float = Field(0.15, ge=0, description="extra half-width kept free along a heading [m]")
    turn_penalty: float = Field(0.6, ge=0, description="metres of free way a radian off costs")
    hold_penalty: float = Field(0.3, ge=0, description="metres a radian off the last heading costs")
    min_speed_share: float = Field(0.2, ge=0, le=1, description="slowest share of Vmax moving")
    slow_distance: float = Field(1.0, gt=0, description="free way ahead below which it slows [m]")
    ease_off: float = Field(0.3, gt=0, description="gentlest braking while the way is free [m/s^2]")
    field_weight: float = Field(0.5, ge=0, description="paper's sector repulsion scale (1: paper)")
    near_reach: float = Field(0.5, gt=0, description="gap at which remembered obstacles push [m]")
    near_weight: float = Field(1.0, ge=0, description="scale of the near-field push (0: off)")
    arrive_margin: float = Field(
        0.05, ge=0, description="how far inside eps the estimate ends the leg (the chair's error) [m]"
    )
    progress_distance: float = Field(0.5, gt=0, description="progress that resets the stall clock [m]")
    progress_time: float = Field(40.0, gt=0, description="time without progress that fails the leg [s]")
    route: bool = Field(True, description="plan a route through what was sensed (False: headings only)")
    route_cell: float = Field(0.1, gt=0, description="cell of the route search grid [m]")
    route_gap: float = Field(0.03, ge=0, description="gap a route keeps beyond the leg's min distance [m]")
    route_comfort: float = Field(0.25, ge=0, description="further gap a route prefers [m]")
    route_lookahead: float = Field(1.5, gt=0, description="how far along the route it steers [m]")
    route_margin: float = Field(
        10.0, ge=0, description="search area beyond the chair and node, inside the plan's walls [m]"
    )
    route_hold: float = Field(
        1.25, ge=1, description="how much dearer the route followed may be than the best before it switches"
    )
    replan_period: float = Field(1.0, gt=0, description="time between route searches [s]")
    park_speed: float = Field(
        0.25, gt=0, description="speed it reaches a node it parks at with (parking's speed) [m/s]"
    )
    manoeuvre: bool = Field(
        True, description="plan the footprint's turns and reversing where the route is tight"
    )
    tight_clearance: float = Field(
        0.6, gt=0, description="route clearance below which it plans the footprint's way [m]"
    )
    manoeuvre_speed: float = Field(0.3, gt=0, description="speed along a manoeuvre [m/s]")


class MoveInRoom(Behavior):
    name = "move_in_room"
    outcomes = ("move_in_room_accomplished", "start_parking", "no_progress")
    Params = MoveInRoomParams
    leg_needs = ("node",)

    def start(self, context):
        super().start(context)
        leg = require_leg(context)
        plan = require_plan(context)
        if leg.node is None:
            raise ValueError("a move_in_room leg needs a node")
        self.perception = leg_perception(context)
        self.reach = leg.max_distance or self.perception.d_max
        self.waypoints = [*leg.control_points, plan.nodes[leg.node]]
        self.reliability = sonar_weights(context.sonar_names, self.params.sonar_reliability)
        self.heading: float | None = None
        self.last: tuple[float, float] | None = None  # (time, v) of the previous command
        self.progress = ProgressWatch(self.params.progress_distance, self.params.progress_time)
        self.walls = KnownWalls(_walls_without_doors(plan))
        self.route: np.ndarray | None = None
        self.grid: ClearanceGrid | None = None
        self.planned_at = -math.inf
        self.manoeuvring = Manoeuvring(ManoeuvreSettings(
            self.perception.footprint_length, self.perception.footprint_width, leg.safety_distance,
            speed=self.params.manoeuvre_speed, turn_rate=self.perception.w_max,
            tight_clearance=self.params.tight_clearance))  # fmt: skip
        self.measured_plans = 0

    def step(self, observation: Observation) -> Command:
        pose = observation.pose
        while len(self.waypoints) > 1 and goal_reached(
            pose, *self.waypoints[0], self.params.waypoint_radius
        ):
            self.waypoints.pop(0)
        goal = self.waypoints[0]
        goal_robot = goal_in_robot_frame(pose, *goal)
        # What lies beyond the goal does not push: a node 0.7 m before a wall is reached, not a
        # balance point between the wall's repulsion and the goal's attraction.
        reach = min(self.reach, float(np.hypot(*goal_robot)) + self.perception.footprint_length / 2)
        percept = observation.perceive(self.perception, reach, self.reliability)
        obstacles = np.concatenate((observation.remembered, percept.sonar_points, observation.echoes))
        heading = self._route_heading(observation, goal, goal_robot, percept.near_points, obstacles)
        manoeuvre = self.manoeuvring.command(pose)
        if manoeuvre is not None:
            v, w = manoeuvre
        elif self.manoeuvring.boxed_in:  # stand; the stall clock ends the leg if nothing opens
            v, w = 0.0, 0.0
        else:
            v, w = self._field_command(observation, percept, heading, goal_robot, obstacles)
        if self.context.leg.park and len(self.waypoints) == 1:
            v = min(v, self._parking_cap(pose.distance_to(*goal)))
        v, w = limit(v, w, self.perception)
        self.last = (observation.time, v)
        outcome = None
        arrived = max(self.perception.epsilon - self.params.arrive_margin, self.perception.epsilon / 2)
        if len(self.waypoints) == 1 and goal_reached(pose, *goal, arrived):
            outcome = "start_parking" if self.context.leg.park else "move_in_room_accomplished"
        elif self.progress.stalled(observation.time, self._way_left(pose)):
            outcome = "no_progress"
        return Command(v, w, outcome=outcome)

    def _way_left(self, pose: Pose2D) -> float:
        """Along the manoeuvre while one is flown (measured on from each new one), else straight
        through the waypoints left."""
        left = self.manoeuvring.left(pose, self.waypoints[-1])
        if self.manoeuvring.plans != self.measured_plans:
            self.measured_plans = self.manoeuvring.plans
            if left is not None:
                self.progress.rebase(left)
        return way_left(pose, self.waypoints) if left is None else left

    def _field_command(self, observation: Observation, percept, heading: float | None,
                       goal_robot: np.ndarray, obstacles: np.ndarray) -> tuple[float, float]:  # fmt: skip
        """Potential fields: the pull along ``heading`` (the free heading nearest the goal when
        None), pushed off what was sensed, at the speed the way ahead allows."""
        if heading is None:
            heading = self._free_heading(goal_robot, obstacles)
        pull = np.array([math.cos(heading), math.sin(heading)])
        remembered = np.concatenate((observation.remembered, observation.echoes))
        near = near_repulsion(remembered, self.perception, self.params.near_reach)
        push = self.params.field_weight * percept.repulsion + self.params.near_weight * near
        force = resultant(pull, push, self.perception)
        _, w = velocity_command(force, self.perception)
        v, ahead = self._speed(force, obstacles)
        if self.last is not None and ahead >= self.params.slow_distance:  # ease off, do not brake
            last_time, last_v = self.last
            v = max(v, last_v - self.params.ease_off * (observation.time - last_time))
        return v, w

    def _parking_cap(self, distance: float) -> float:
        """Braking at ``ease_off`` to ``park_speed`` by the node: parking begins at the speed the
        leg ends with, so the hand-over loses none."""
        left = max(distance - self.perception.epsilon, 0.0)
        return math.sqrt(self.params.park_speed**2 + 2 * self.params.ease_off * left)

    def _speed(self, force: np.ndarray, obstacles: np.ndarray) -> tuple[float, float]:
        """Vmax times the resultant's forward share, slowed as the free way straight ahead shrinks;
        also returns that free way.

        Unlike the paper's plain ratio (v from the forward force alone), obstacles beside the path
        steer the chair without stalling it: only what blocks the way ahead slows it down.
        """
        norm = float(np.hypot(*force))
        if norm < 1e-9:
            return 0.0, 0.0
        half_width = self.perception.footprint_width / 2 + self.params.margin
        ahead = free_distances(obstacles, np.zeros(1), half_width, self.params.slow_distance)[0]
        forward = max(float(force[0]) / norm, 0.0)
        share = max(self.params.min_speed_share, ahead / self.params.slow_distance)
        return self.perception.v_max * forward * min(1.0, share), ahead

    def _route_heading(self, observation: Observation, goal: tuple[float, float],
                       goal_robot: np.ndarray, near: np.ndarray,
                       obstacles: np.ndarray) -> float | None:  # fmt: skip
        """The bearing of the route's carrot, or None when the way to the goal is straight and
        free of everything sensed (no search needed) or no route is known."""
        p = self.params
        if not p.route:
            return None
        pose = observation.pose
        distance = float(np.hypot(*goal_robot))
        bearing = np.array([math.atan2(goal_robot[1], goal_robot[0])])
        sensed = np.concatenate((observation.mapped, near, obstacles))  # obstacles: memory, sonar
        # A straight way wide enough to turn the chair anywhere on it needs no search, when the
        # chair can turn where it stands too; a straight way through a tight place gets one, and
        # a manoeuvre along it. A manoeuvre under way is flown to its end.
        free_width = max(self._blocked(), p.tight_clearance) if p.manoeuvre else self._blocked()
        if ((not p.manoeuvre or (not self.manoeuvring.active and self._can_turn(pose, sensed)))
                and free_distances(sensed, bearing, free_width, distance)[0] >= distance):  # fmt: skip
            self.route, self.planned_at = None, -math.inf
            self.manoeuvring.drop()
            return None
        if observation.time >= self.planned_at + p.replan_period:
            sensed_world = pose.to_parent(np.concatenate((observation.mapped, observation.remembered, near)))
            obstacles = self.walls.with_sensed(sensed_world)
            self._plan(pose, goal, obstacles)
            self.planned_at = observation.time
            if p.manoeuvre:
                self.manoeuvring.update(pose, self.route, self.grid, obstacles,
                                        turn_blocked=not self._can_turn(pose, sensed))  # fmt: skip
        if self.route is None or self.grid is None:
            return None
        ahead = self._route_ahead(pose)
        if len(ahead) < 2:
            return None
        target = carrot(self.grid, ahead, p.route_lookahead, self._blocked())
        return float(wrap_angle(math.atan2(target[1] - pose.y, target[0] - pose.x) - pose.theta))

    def _can_turn(self, pose: Pose2D, sensed: np.ndarray) -> bool:
        """Whether the footprint, turned on the spot, keeps the leg's min distance from the plan's
        walls and what was sensed (robot frame): a turn beside a shelf's end the Kinect no longer
        sees sweeps a corner into it."""
        reach = math.hypot(self.perception.footprint_length, self.perception.footprint_width) / 2
        needed = reach + require_leg(self.context).safety_distance
        near_sensed = float(np.hypot(*sensed.T).min()) if len(sensed) else math.inf
        return min(near_sensed, self.walls.distance(pose.x, pose.y)) >= needed

    def _blocked(self) -> float:
        """Least clearance of the chair's centre on a route: half its width, the leg's min distance
        (what the collision check keeps) and ``route_gap``."""
        leg = require_leg(self.context)
        return self.perception.footprint_width / 2 + leg.safety_distance + self.params.route_gap

    def _route_ahead(self, pose: Pose2D) -> np.ndarray:
        """The route from the chair on: its points past the nearest one, after the chair's own."""
        if self.route is None:
            return np.zeros((0, 2))
        nearest = int(np.argmin(np.hypot(*(self.route - (pose.x, pose.y)).T)))
        return np.vstack(((pose.x, pose.y), self.route[nearest + 1:]))

    def _plan(self, pose: Pose2D, goal: tuple[float, float], obstacles: np.ndarray) -> None:
        """Search a route from the chair to ``goal`` among ``obstacles`` (world frame: the plan's
        walls and what was sensed); keep the route it follows while that is still open and not
        much dearer (switching between two near-equal ways around an obstacle leaves the chair in
        front of it)."""
        p = self.params
        walls = self.walls.walls
        corners = np.array([(pose.x, pose.y), goal])
        lower, upper = corners.min(axis=0) - p.route_margin, corners.max(axis=0) + p.route_margin
        if len(walls):  # nothing to search beyond the building's outer walls
            lower = np.maximum(lower, np.minimum(walls.min(axis=0) - p.route_cell, corners.min(axis=0)))
            upper = np.minimum(upper, np.maximum(walls.max(axis=0) + p.route_cell, corners.max(axis=0)))
        self.grid = ClearanceGrid.build(obstacles, tuple(lower), tuple(upper), p.route_cell)
        blocked = self._blocked()
        costs = RouteCosts.build(self.grid, (pose.x, pose.y), blocked, blocked + p.route_comfort)
        route = plan_route(costs, (pose.x, pose.y), goal)
        kept = self._route_ahead(pose)
        if (route is not None and len(kept) >= 2 and math.dist(kept[-1], goal) < 1e-9
                and costs.of(kept) <= p.route_hold * costs.of(route)):  # fmt: skip
            route = kept
        self.route = route

    def _free_heading(self, goal_robot: np.ndarray, obstacles: np.ndarray) -> float:
        """The goal's bearing if the way there is free, else the best open heading near it."""
        p = self.params
        bearing = math.atan2(goal_robot[1], goal_robot[0])
        distance = float(np.hypot(*goal_robot))
        half_width = self.perception.footprint_width / 2 + p.margin
        needed = min(distance, p.lookahead)
        if abs(bearing) >= math.pi / 2 or free_distances(obstacles, np.array([bearing]), half_width,
                                                         needed)[0] >= needed:  # fmt: skip
            self.heading = None
            return bearing
        free = free_distances(obstacles, HEADINGS, half_width, needed)
        score = free - p.turn_penalty * np.abs(wrap_angle(HEADINGS - bearing))
        if self.heading is not None:
            score -= p.hold_penalty * np.abs(wrap_angle(HEADINGS - self.heading))
        best = float(HEADINGS[int(np.argmax(score))])
        self.heading = best
        return best


def _walls_without_doors(plan: BuildingPlan) -> np.ndarray:
    """Points along the plan's wall faces, doorways left open (the plan draws walls across its
    declared doors; a door the building graph found is a gap, its jambs are real)."""
    points = plan.wall_points()
    for door in plan.doors.values():
        if len(points) and door.drawn:
            points = points[np.hypot(*(points - door.center).T) > door.width / 2 + 0.05]
    return points
