"""Follow Corridor: along the corridor the chair senses, to the end the plan gives.

The plan says where the corridor ends and how wide it is (a goal, as the paper's mission plan
has it); the line the chair follows is measured. Where the left and right sonars of a pair both
hear a wall and their ranges add up to the corridor's width less the chair's, half their
difference is how far that point of the chair is off the corridor's middle; the front and rear
pairs together also give the chair's heading against the walls. The measured centreline is held
in the odometry frame, so across a door or an opening (where a pair does not add up) the chair
carries on along the line it last measured, and a fix that moves the pose estimate does not move
the line under the chair. Until a pair has measured it, the plan's centreline stands in.

Pure pursuit of a carrot ``lookahead`` ahead on that line gives a smooth, non-oscillating path;
small turn rates inside a dead band are dropped, so sensor noise does not make w chatter around
zero. While someone sensed ahead walks toward the chair (``Observation.movers``), the carrot moves
to the right, leaving the leg's safety distance and ``keep_right`` more to the wall, for ``keep_right_for`` seconds after it last saw them: people pass on the right. Something in the chair's path slows it down; something off the plan's walls
within ``stand_gap`` ahead in its lane stops it for up to ``stand_for`` seconds (someone in the
corridor gets past a chair that stands); the safety region handles the rest. Ends with
``follow_corridor_accomplished`` within eps of the end.
"""

from __future__ import annotations

import math

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from ateks.behavior import Behavior, Command, Observation
from ateks.behaviors.navigation import leg_perception, limit, require_leg, require_plan
from ateks.mission import corridor_end
from ateks.perception.movers import MoverParams, near_segments

#: Points this near a plan wall are the wall: the tracker's band [m].
WALL_BAND = MoverParams().wall_band

#: (left, right) sonars facing either side at one point of the chair, front pair first.
SIDE_PAIRS = (("left", "right"), ("rear_left_side", "rear_right_side"))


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
    width_tolerance: float = Field(
        0.12, gt=0, description="how far a side pair's ranges may add up off the corridor's width [m]"
    )
    offset_gain: float = Field(
        0.3, gt=0, le=1, description="low-pass gain of the measured offset from the middle"
    )
    angle_gain: float = Field(
        0.05, gt=0, le=1, description="low-pass gain of the measured angle to the walls"
    )
    keep_right: float = Field(
        0.2, ge=0, description="room kept to the right wall beyond the leg's safety distance while someone comes toward the chair [m]"
    )
    keep_right_for: float = Field(
        5.0, ge=0, description="how long it keeps right after it last saw someone coming [s]"
    )
    stand_gap: float = Field(
        0.6, ge=0, description="something off the plan's walls nearer than this ahead in the chair's lane stops it [m]"
    )
    stand_for: float = Field(
        10.0, ge=0, description="how long it stands for something in its lane to move away before it drives on as without [s]"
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
        plan = require_plan(context)
        self.start_point, self.end_point = corridor_end(plan, leg)
        dx = self.end_point[0] - self.start_point[0]
        dy = self.end_point[1] - self.start_point[1]
        self.length = math.hypot(dx, dy)
        self.ux, self.uy = dx / self.length, dy / self.length
        self.width = plan.corridors[leg.corridor].width
        self.perception = leg_perception(context)
        # Nearer the wall than the leg's safety distance the safety layer stops the chair.
        self.right_lane = max(0.0, (self.width - self.perception.footprint_width) / 2
                              - self.params.keep_right - leg.safety_distance)  # fmt: skip
        names = context.sonar_names
        self.pairs = [(names.index(a), names.index(b)) for a, b in SIDE_PAIRS
                      if a in names and b in names]  # fmt: skip
        self.line: np.ndarray | None = None  # two points of the measured centreline, odometry frame
        self.someone_coming = -math.inf  # when someone ahead last walked toward the chair
        self.walls = plan.wall_segments()
        self.standing_since: float | None = None

    def step(self, observation: Observation) -> Command:
        pose, p = observation.pose, self.params
        rx, ry = pose.x - self.start_point[0], pose.y - self.start_point[1]
        along = rx * self.ux + ry * self.uy
        done = along >= self.length - self.perception.epsilon
        fx, fy = self._carrot(observation, along)
        bearing = math.atan2(fy, fx)
        if abs(bearing) > math.radians(p.heading_gate_deg):
            v, w = 0.0, math.copysign(self.perception.w_max, bearing)
        elif self._stands_for_something(observation):
            v, w = 0.0, 0.0
        else:
            v = self.perception.v_max * self._slowdown(observation)
            w = 2.0 * v * fy / (fx * fx + fy * fy)
            if abs(w) < p.dead_band:
                w = 0.0
        outcome = "follow_corridor_accomplished" if done else None
        return Command(*limit(v, w, self.perception), outcome=outcome)

    def _carrot(self, observation: Observation, along: float) -> tuple[float, float]:
        """The carrot in the robot frame: ``lookahead`` ahead on the measured centreline (the
        plan's until one is measured), never past the corridor's end plus the lookahead."""
        pose = observation.pose
        ahead = min(self.params.lookahead, self.length + self.params.lookahead - along)
        axis = pose.to_local(np.array([[pose.x + self.ux, pose.y + self.uy]]))[0]
        self._measure(observation, math.atan2(axis[1], axis[0]))
        if self.line is None:
            cx = self.start_point[0] + self.ux * (along + ahead)
            cy = self.start_point[1] + self.uy * (along + ahead)
            return tuple(pose.to_local(np.array([[cx, cy]]))[0])
        offset, angle = self._held(observation)
        direction = np.array([math.cos(angle), math.sin(angle)])
        point = np.array([0.0, offset])
        foot = point - float(point @ direction) * direction  # the line's point nearest the chair
        right = np.array([direction[1], -direction[0]]) * self._right_shift(observation)
        return tuple(foot + ahead * direction + right)

    def _right_shift(self, observation: Observation) -> float:
        """How far right of the middle to drive: as far as leaves the leg's safety distance (the
        safety layer stops the chair nearer the wall) and ``keep_right`` to the wall
        while someone ahead walks toward the chair and for ``keep_right_for`` after (people pass
        on the right; one who slows down to pass still has to), else 0."""
        pose = observation.pose
        for mover in observation.movers:
            ahead = (mover.x - pose.x) * self.ux + (mover.y - pose.y) * self.uy
            if mover.moving and ahead > 0 and mover.vx * self.ux + mover.vy * self.uy < -0.3:
                self.someone_coming = observation.time
        if observation.time - self.someone_coming > self.params.keep_right_for:
            return 0.0
        return self.right_lane

    def _held(self, observation: Observation) -> tuple[float, float]:
        """The held centreline in this robot frame: its offset across the chair's centre and its
        angle to the chair's heading."""
        a, b = observation.odometry.to_local(self.line)
        angle = math.atan2(b[1] - a[1], b[0] - a[0])
        return float(a[1] - a[0] * math.tan(angle)), angle

    def _measure(self, observation: Observation, axis_angle: float) -> None:
        """Update the held centreline from the side pairs that hear both walls of the corridor:
        a pair at x along the chair whose ranges a (left) and b (right) add up to the width less
        the chair's sees the middle (b - a) / 2 to its right."""
        sonar = observation.readings.sonar
        mounts = observation.percepts.sonar_mounts
        expected = self.width - self.perception.footprint_width
        seen = []
        for left, right in self.pairs:
            a, b = sonar[left], sonar[right]
            if np.isfinite(a) and np.isfinite(b) and abs(a + b - expected) < self.params.width_tolerance:
                seen.append(((mounts[left, 0] + mounts[right, 0]) / 2, -(b - a) / 2))
        if not seen:
            return
        angle = axis_angle  # one pair: its offset, and the heading the plan and the estimate give
        if len(seen) == 2 and abs(seen[0][0] - seen[1][0]) > 0.1:
            (x0, y0), (x1, y1) = sorted(seen, reverse=True)
            angle = math.atan2(y0 - y1, x0 - x1)
        x, y = seen[0]
        offset = y - x * math.tan(angle)
        if self.line is not None:
            held_offset, held_angle = self._held(observation)
            p = self.params
            offset = held_offset + p.offset_gain * (offset - held_offset)
            angle = held_angle + p.angle_gain * math.remainder(angle - held_angle, 2 * math.pi)
        points = np.array([(0.0, offset), (math.cos(angle), offset + math.sin(angle))])
        self.line = observation.odometry.to_parent(points)

    def _stands_for_something(self, observation: Observation) -> bool:
        """Something off the plan's walls (someone standing, someone coming, a box) lies nearer
        than ``stand_gap`` ahead in the chair's lane: stand still for up to ``stand_for`` seconds.
        Creeping at it ends in the safety layer's back-and-forth, and a chair that stands is one a
        person can pass (a wheelchair that edges on blocks a corridor for good)."""
        points = np.concatenate((observation.remembered, observation.perceive(self.perception).near_points))
        half_length, half_width = self.perception.footprint_length / 2, self.perception.footprint_width / 2
        lane = points[(points[:, 0] > half_length) & (np.abs(points[:, 1]) < half_width + 0.05)
                      & (points[:, 0] < half_length + self.params.stand_gap)]  # fmt: skip
        if len(lane) and len(self.walls):
            lane = lane[~near_segments(observation.pose.to_parent(lane), self.walls, WALL_BAND)]
        if not len(lane):
            self.standing_since = None
            return False
        if self.standing_since is None:
            self.standing_since = observation.time
        return observation.time - self.standing_since < self.params.stand_for

    def _slowdown(self, observation: Observation) -> float:
        """1 on a free corridor; down to 0.2 as something in the chair's path comes closer."""
        ahead = observation.perceive(self.perception).ahead
        return min(1.0, max(0.2, ahead / self.params.slow_distance))
