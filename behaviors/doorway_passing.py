"""Doorway Passing, one phase per chart state: approach, align, pass, back out.

The paper's two control points sit ``control_offset`` before and after the door centre on the door
normal; perception reads only up to dmax-dp. Each phase is a control law, and the chart
(``statecharts/ateks.yaml``) says what follows it, so a user can time a phase out or route a
recovery in YAML:

- ``approach``: potential fields to the near control point, outside the frame -> ``at_control_point``.
- ``align``: turn in place there to face the opening's centre -> ``aligned``.
- ``pass``: follow the door axis, never rotating in place; the jambs are measured from sensing
  (the Kinect's near field, held in the odometry frame), so an error of the pose estimate does not move
  the line the chair follows -> ``doorway_passing_accomplished`` once the rear clears the door;
  ``misaligned`` when the chair's corners would reach a jamb, ``blocked`` when something stands in
  the frame.
- ``back_out``: reverse along the axis to the near control point -> ``backed_out``, or
  ``gave_up`` after ``max_attempts`` back-outs on one leg.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from ateks.behavior import Behavior, Command, Observation
from ateks.behaviors.navigation import (
    leg_perception,
    limit,
    require_leg,
    require_plan,
    sonar_weights,
    standing_walls,
)
from ateks.geometry import Pose2D, wrap_angle
from ateks.mission import door_control_points
from ateks.perception import (
    attraction,
    berth_margin,
    goal_in_robot_frame,
    resultant,
    velocity_command,
)

SIDE_TRUST = {"left": 1.0, "right": 1.0, "rear_left_side": 1.0, "rear_right_side": 1.0,
              "front_left": 0.6, "front_right": 0.6, "front": 0.3}  # fmt: skip
#: Sonars facing left and right at one point of the chair: inside a frame both hear the jambs.
SIDE_PAIRS = (("left", "right"), ("rear_left_side", "rear_right_side"))
#: How far from the chair the plan's walls count for align's turn on the spot [m]: its corners
#: swing 0.64 m round its centre.
ALIGN_REACH = 1.5
PHASE_OUTCOMES = {
    "approach": ("at_control_point",),
    "align": ("aligned",),
    "pass": ("doorway_passing_accomplished", "misaligned", "blocked"),
    "back_out": ("backed_out", "gave_up"),
}


class DoorwayParams(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")

    phase: Literal["approach", "align", "pass", "back_out"] = Field(
        "approach", description="the phase this chart state runs"
    )
    control_offset: float = Field(1.0, gt=0, description="control points before/after the door [m]")
    approach_radius: float = Field(0.12, gt=0, description="the near control point is reached [m]")
    reapproach_radius: float = Field(0.3, gt=0, description="aligning further than this off the near control point approaches it again [m]")
    approach_speed: float = Field(0.35, gt=0, description="fastest approach [m/s]")
    approach_ease: float = Field(0.15, gt=0, description="how fast a faster arrival slows to "
                                 "approach_speed [m/s^2]")
    approach_braking: float = Field(0.3, gt=0, description="deceleration that stops it at the "
                                    "control point [m/s^2]")
    align_tolerance_deg: float = Field(1.5, gt=0, description="heading error that counts as aligned")
    settle_rate: float = Field(0.04, gt=0, description="turn rate that counts as stopped [rad/s]")
    turn_gain: float = Field(1.2, gt=0, description="turn rate per radian while aligning [1/s]")
    align_horizon: float = Field(1.0, gt=0, description="how far ahead the aligning turn is swept [s]")
    align_berth: float = Field(0.1, ge=0, description="the aligning turn's least gap to what no plan wall explains [m]")
    pass_speed: float = Field(0.25, gt=0, description="speed along the door axis [m/s]")
    lateral_gain: float = Field(2.5, ge=0, description="heading wanted per metre off the axis")
    max_correction: float = Field(0.3, gt=0, description="largest heading off the axis [rad]")
    heading_gain: float = Field(1.5, gt=0, description="turn rate per radian of heading error")
    jamb_margin: float = Field(0.01, ge=0, description="least corner-to-jamb gap when passing [m]")
    pair_tolerance: float = Field(0.04, gt=0, description="how far a side sonar pair's ranges may "
                                  "add up off the opening less the chair's width [m]")
    misaligned_ticks: int = Field(3, ge=1, description="ticks the corners must be too close")
    steer_zone: float = Field(0.15, ge=0, description="front's distance to the door plane from "
                              "which the heading is bounded by the jambs [m]")
    blocked_distance: float = Field(0.15, gt=0, description="obstacle ahead that blocks [m]")
    sensed_gain: float = Field(0.2, gt=0, le=1, description="low-pass gain of the sensed centre")
    sensed_jump: float = Field(0.06, gt=0, description="sensed centre change dropped as noise [m]")
    sense_until: float = Field(0.25, description="front's distance to the door plane where "
                               "measuring the opening stops [m]")
    rear_clearance: float = Field(0.45, ge=0, description="rear's distance past the door when done [m]")
    back_speed: float = Field(0.15, gt=0, description="reverse speed when backing out [m/s]")
    max_attempts: int = Field(3, ge=1, description="back-outs on one leg before giving up")
    sonar_reliability: dict[str, float] = Field(
        default_factory=lambda: dict(SIDE_TRUST), description="reliability per sonar name"
    )


@dataclass(frozen=True)
class DoorAxis:
    """The door from the building plan: centre, width, and the axis from the near side."""

    centre: np.ndarray
    width: float
    axis: np.ndarray  # unit, from the near control point to the far one
    offset: float  # control points' distance from the centre

    @property
    def across(self) -> np.ndarray:
        return np.array([-self.axis[1], self.axis[0]])

    def along(self, pose: Pose2D) -> float:
        """Signed distance of the chair's centre past the door centre along the axis."""
        return float(np.dot([pose.x, pose.y] - self.centre, self.axis))

    def lateral(self, pose: Pose2D) -> float:
        return float(np.dot([pose.x, pose.y] - self.centre, self.across))

    def heading_error(self, pose: Pose2D) -> float:
        return float(wrap_angle(pose.theta - math.atan2(self.axis[1], self.axis[0])))

    def near_point(self) -> tuple[float, float]:
        point = self.centre - self.offset * self.axis
        return float(point[0]), float(point[1])


def door_axis(context, pose: Pose2D, offset: float) -> DoorAxis:
    """The current leg's door, oriented from the side the chair is on (or the leg's points)."""
    leg = require_leg(context)
    if leg.door is None:
        raise ValueError("a doorway_passing leg needs a door")
    plan = require_plan(context)
    door = plan.doors[leg.door]
    if len(leg.control_points) >= 2:
        near, far = np.array(leg.control_points[0]), np.array(leg.control_points[-1])
    else:
        near, far = (np.array(p) for p in door_control_points(plan, leg.door, (pose.x, pose.y), offset))
    axis = (far - near) / np.linalg.norm(far - near)
    return DoorAxis(np.array(door.center, float), door.width, axis, float(np.linalg.norm(far - near) / 2))


def sensed_centre_offset(points: np.ndarray, pose: Pose2D, door: DoorAxis,
                         width_tolerance: float = 0.08) -> float | None:  # fmt: skip
    """How far the sensed opening's centre lies across the axis from the plan's door centre.

    ``points`` are robot-frame obstacle points. Those in a slab around the door plane are wall;
    the nearest on each side of the centre bound the opening. It counts only when both sides are
    seen and the gap between them is the plan's width: the nearest wall point in view on one side
    is not its jamb when the jamb itself is out of view. None when it does not count.
    """
    if len(points) == 0:
        return None
    world = pose.to_parent(points) - door.centre
    along, across = world @ door.axis, world @ door.across
    near_plane = (np.abs(along) < 0.1) & (np.abs(across) < door.width / 2 + 0.4)
    left = across[near_plane & (across > 0.05)]
    right = across[near_plane & (across < -0.05)]
    if not (len(left) and len(right)):
        return None
    if abs(left.min() - right.max() - door.width) > width_tolerance:
        return None
    return float((left.min() + right.max()) / 2)


class DoorwayPassing(Behavior):
    name = "doorway_passing"
    outcomes = tuple(o for group in PHASE_OUTCOMES.values() for o in group)
    Params = DoorwayParams
    leg_needs = ("door",)

    @classmethod
    def declared_outcomes(cls, params: DoorwayParams) -> tuple[str, ...]:
        return PHASE_OUTCOMES[params.phase]

    def start(self, context):
        super().start(context)
        require_leg(context)
        self.perception = leg_perception(context)
        self.reach = context.leg.max_distance or self.perception.d_max_doorway
        self.reliability = sonar_weights(context.sonar_names, self.params.sonar_reliability)
        self.door: DoorAxis | None = None
        self.blocked_since: float | None = None
        self.arrival: tuple[float, float] | None = None  # (time, measured speed) at the first step
        self.tight_ticks = 0
        names = context.sonar_names
        self.side_pairs = [(names.index(a), names.index(b)) for a, b in SIDE_PAIRS
                           if a in names and b in names]  # fmt: skip

    def step(self, observation: Observation) -> Command:
        pose = observation.pose
        if self.door is None:
            self.door = self._resolve_door(pose)
        phase = self.params.phase
        if phase == "approach":
            return self._approach(observation)
        if phase == "align":
            return self._align(observation)
        if phase == "pass":
            return self._pass(observation)
        return self._back_out(observation)

    def _resolve_door(self, pose: Pose2D) -> DoorAxis:
        """The axis as the leg first met it: later phases keep the side the leg started on."""
        memo = self.context.mission.memo
        if "door_near_side" not in memo:
            memo["door_near_side"] = door_axis(self.context, pose, self.params.control_offset)
        return memo["door_near_side"]

    def _jamb_points(self, observation: Observation) -> np.ndarray:
        """This frame's Kinect near field: it says where an edge is, in the frame of the pose
        estimate it is read with. The near-field memory does not: a cell registered with an
        earlier estimate is off by however far the estimate has moved since (5 cm and more with
        a 10 cm fix: a jamb 15 cm inside door-f's opening in scenario 2), and a sonar echo is
        placed on its cone's axis, inside the opening."""
        return observation.perceive(self.perception, self.reach, self.reliability).near_points

    def _lateral(self, observation: Observation) -> float:
        """The chair's offset from the sensed opening's centre line.

        The opening is measured while the chair's front is still ``sense_until`` short of the door
        plane (the Kinect sees both jambs up to there), low-pass filtered with
        readings far off the running value dropped; inside the frame the measurement is held.
        The sensed centre is held in the odometry frame: a fix that moves the estimate between the
        measurement and the frame does not move the opening relative to the chair.
        """
        memo = self.context.mission.memo
        pose, odometry, door, p = observation.pose, observation.odometry, self.door, self.params
        held = memo.get("door_centre_odometry")
        offset = 0.0 if held is None else self._offset_of(held, observation)
        front_to_plane = -(door.along(pose) + self.perception.footprint_length / 2)
        if front_to_plane > p.sense_until:
            sensed = sensed_centre_offset(self._jamb_points(observation), pose, door)
            seen = memo.get("door_centre_seen", 0)
            if sensed is not None and (seen < 3 or abs(sensed - offset) < p.sensed_jump):
                offset += (1.0 if seen == 0 else p.sensed_gain) * (sensed - offset)
                memo["door_centre_seen"] = seen + 1
            centre = (door.centre + offset * door.across)[None]
            memo["door_centre_odometry"] = odometry.to_parent(pose.to_local(centre))
        return door.lateral(pose) - offset

    def _offset_of(self, held: np.ndarray, observation: Observation) -> float:
        """How far a centre held in the odometry frame lies across the axis from the plan's."""
        centre = observation.pose.to_parent(observation.odometry.to_local(held))[0]
        return float(np.dot(centre - self.door.centre, self.door.across))

    # approach ----------------------------------------------------------------------------------
    def _approach(self, observation: Observation) -> Command:
        pose, door, p = observation.pose, self.door, self.params
        goal = door.near_point()
        distance = pose.distance_to(*goal)
        if self._at_control_point(pose, p.approach_radius):
            return Command(0.0, 0.0, outcome="at_control_point")
        if distance < 1.5:
            self._lateral(observation)
        percept = observation.perceive(self.perception, self.reach, self.reliability)
        pull = attraction(goal_in_robot_frame(pose, *goal))
        force = resultant(pull, percept.repulsion, self.perception)
        v, w = velocity_command(force, self.perception)
        braking = math.sqrt(2 * p.approach_braking * max(distance - p.approach_radius, 0.0))
        v = min(v, self._arrival_cap(observation), max(0.08, braking))
        return Command(*limit(v, w, self.perception))

    def _at_control_point(self, pose: Pose2D, radius: float) -> bool:
        """Within ``radius`` of the near control point, or within it of the axis between that
        point and half a metre short of the door."""
        door = self.door
        on_axis = door.along(pose) >= -door.offset and abs(door.lateral(pose)) <= radius
        return pose.distance_to(*door.near_point()) <= radius or (on_axis and door.along(pose) < -0.5)

    def _arrival_cap(self, observation: Observation) -> float:
        """``approach_speed``, reached gently from the speed the chair arrived at: a hand-over
        from a faster leg keeps its speed (the paper's Fig. 10: no velocity loss at a transition)."""
        if self.arrival is None:
            self.arrival = (observation.time, observation.measured_v)
        since, speed = observation.time - self.arrival[0], self.arrival[1]
        return max(self.params.approach_speed, speed - self.params.approach_ease * since)

    # align -------------------------------------------------------------------------------------
    def _align(self, observation: Observation) -> Command:
        pose, p = observation.pose, self.params
        if not self._at_control_point(pose, p.reapproach_radius):
            # Moved well off it (collision avoidance backed the chair away): faced from there,
            # the opening is met askew, its jambs within reach of a front corner. Approach it
            # again (from just off it, the approach drove at the wall beside the door instead,
            # and avoidance backed the chair off it again, for a minute: corridor seed 6).
            approach = self._approach(observation)
            return Command(approach.v, approach.w)
        lateral = self._lateral(observation)
        # Face the opening's centre: driving straight at it takes the offset out by the plane.
        wanted = -math.atan2(lateral, max(-self.door.along(pose), 0.3))
        error = float(wrap_angle(self.door.heading_error(pose) - wanted))
        if (abs(error) <= math.radians(p.align_tolerance_deg)
                and abs(observation.measured_w) <= p.settle_rate):  # fmt: skip
            return Command(0.0, 0.0, outcome="aligned")
        rate = -p.turn_gain * error
        rate = math.copysign(max(abs(rate), 0.05), rate) if abs(error) > math.radians(0.5) else 0.0
        turn = limit(0.0, rate, self.perception)
        if rate and self._turn_too_near(observation, turn):
            return Command(0.0, 0.0)  # someone beside a corner, maybe: wait (the chart times out)
        return Command(*turn)

    def _turn_too_near(self, observation: Observation, turn: tuple[float, float]) -> bool:
        """The turn on the spot, swept for ``align_horizon`` seconds against everything sensed and
        the plan's walls, comes nearer those walls than the leg's minimum or nearer anything else
        than ``align_berth`` (``berth_margin``): a corner swings wide of the sides the sensors
        watch, and a wall is where the plan has it, sensed or not (with the walls only labelling
        what was sensed, a corner beside which nothing was sensed turned into one)."""
        p, pose = self.params, observation.pose
        walls = pose.to_local(standing_walls(observation, self.context.plan))
        walls = walls[np.hypot(*walls.T) < ALIGN_REACH]
        points = np.concatenate((observation.sensed_points(self.perception), walls))
        return berth_margin(points, walls, turn, p.align_horizon, self.perception, self.context.leg.safety_distance,
                            p.align_berth) < 0  # fmt: skip

    # pass --------------------------------------------------------------------------------------
    def _corner_gap(self, lateral: float, heading: float) -> float:
        """Gap between the chair's widest corner and a jamb, were the chair in the frame now."""
        half_l = self.perception.footprint_length / 2
        half_w = self.perception.footprint_width / 2
        extent = abs(lateral) + half_w * math.cos(heading) + half_l * abs(math.sin(heading))
        return self.door.width / 2 - extent

    def _pass(self, observation: Observation) -> Command:
        pose, door, p = observation.pose, self.door, self.params
        along = door.along(pose)
        half_l = self.perception.footprint_length / 2
        if along - half_l >= p.rear_clearance:
            return Command(0.0, 0.0, outcome="doorway_passing_accomplished")
        lateral = self._offset_now(observation)
        heading = door.heading_error(pose)
        front_to_plane = -(along + half_l)
        in_frame = front_to_plane < 0.15 and along - half_l < 0.05
        tight = in_frame and self._corner_gap(lateral, heading) < p.jamb_margin
        self.tight_ticks = self.tight_ticks + 1 if tight else 0
        if self.tight_ticks >= p.misaligned_ticks:
            return Command(0.0, 0.0, outcome="misaligned")
        percept = observation.perceive(self.perception, self.reach, self.reliability)
        if percept.kinect_ahead < p.blocked_distance or percept.sonar_ahead < p.blocked_distance:
            self.blocked_since = self.blocked_since if self.blocked_since is not None else observation.time
            if observation.time - self.blocked_since >= 1.0:
                return Command(0.0, 0.0, outcome="blocked")
            return Command(0.0, 0.0)
        self.blocked_since = None
        wanted = -self._correction(lateral, front_to_plane)
        w = p.heading_gain * (wanted - heading)
        return Command(*limit(p.pass_speed, w, self.perception))

    def _offset_now(self, observation: Observation) -> float:
        """The offset from the opening's centre: the side sonars' where they hear both jambs
        square on, else the measured opening carried by the pose estimate."""
        in_frame = self._in_frame_lateral(observation)
        return in_frame if in_frame is not None else self._lateral(observation)

    def _correction(self, lateral: float, front_to_plane: float) -> float:
        """How far off the axis to head to take out ``lateral`` (driving forward), no further
        than ``max_correction``, and in the frame no further than the jambs allow."""
        p = self.params
        bound = self._heading_bound(lateral) if front_to_plane < p.steer_zone else p.max_correction
        return max(min(p.lateral_gain * lateral, bound), -bound)

    def _heading_bound(self, lateral: float) -> float:
        """The largest heading off the axis that keeps the corners ``jamb_margin`` from the jambs
        at this offset: in the frame, correcting the offset must not swing a corner in."""
        half_l = self.perception.footprint_length / 2
        room = self.door.width / 2 - self.params.jamb_margin - abs(lateral)
        room -= self.perception.footprint_width / 2
        return math.asin(min(max(room / half_l, 0.0), 1.0))

    def _in_frame_lateral(self, observation: Observation) -> float | None:
        """Inside the frame a left and a right sonar both hear a jamb: half the difference of
        their ranges is the chair's offset from the opening's centre, whatever the pose estimate
        says (the paper's side sonars, the most reliable readings in a doorway). The pair counts
        only when its two ranges add up to the opening less the chair's width, i.e. both hear the
        jambs square on, not the wall beside the door at a slant."""
        sonar = observation.readings.sonar
        expected = self.door.width - self.perception.footprint_width
        for left, right in self.side_pairs:
            a, b = sonar[left], sonar[right]
            if np.isfinite(a) and np.isfinite(b) and abs(a + b - expected) < self.params.pair_tolerance:
                return float((b - a) / 2)
        return None

    # back out ----------------------------------------------------------------------------------
    def _back_out(self, observation: Observation) -> Command:
        pose, door, p = observation.pose, self.door, self.params
        if door.along(pose) <= -door.offset:
            memo = self.context.mission.memo
            memo["door_back_outs"] = memo.get("door_back_outs", 0) + 1
            outcome = "gave_up" if memo["door_back_outs"] >= p.max_attempts else "backed_out"
            return Command(0.0, 0.0, outcome=outcome)
        heading = door.heading_error(pose)
        front_to_plane = -(door.along(pose) + self.perception.footprint_length / 2)
        # Reversing, a turn to the left swings the rear right: the heading that takes the offset
        # out is the forward one mirrored, within what the jambs allow.
        wanted = self._correction(self._offset_now(observation), front_to_plane)
        w = 0.5 * p.heading_gain * (wanted - heading)
        return Command(*limit(-p.back_speed, w, self.perception))
