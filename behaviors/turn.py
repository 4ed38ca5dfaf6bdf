"""Turn: rotate in place to a heading, by an angle (a U-turn is 180 degrees), or toward the next goal.

A chair that arrives moving keeps moving: it turns on an arc at its speed (Fig. 10's heading
adjusted toward the next goal at a constant w, with no stop before the door) where the footprint
swept along the arc stays ``arc_clearance`` from everything sensed and the arc leaves the goal
reachable; it ends with ``turn_accomplished`` once the heading is within the tolerance. Otherwise
it turns in place and ends once the heading is within the tolerance and the chair has stopped
rotating. The rate is proportional to the remaining angle, never above wmax. Where the swept
footprint would touch something, it manoeuvres (arcs and creeps, forward and back, found by a
small search) until the rest of the turn can be spun.
"""

from __future__ import annotations

import math

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from ateks.behavior import Behavior, Command, Observation
from ateks.behaviors.navigation import bearing_to, leg_perception, limit, require_plan
from ateks.geometry import wrap_angle
from ateks.mission import Leg, leg_goal
from ateks.perception import points_after, swept_clearances


class TurnParams(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")

    tolerance_deg: float = Field(1.0, gt=0, description="heading error that counts as done [deg]")
    gain: float = Field(1.2, gt=0, description="turn rate per radian of error [1/s]")
    min_rate: float = Field(
        0.05, ge=0, description="slowest turn while outside the tolerance [rad/s]"
    )
    settle_rate: float = Field(
        0.03, gt=0, description="measured rate below which it has stopped [rad/s]"
    )
    min_clearance: float = Field(0.05, ge=0, description="swept footprint's least gap [m]")
    horizon: float = Field(1.5, gt=0, description="how far ahead a motion is swept [s]")
    creep_speed: float = Field(0.1, gt=0, description="speed of the arcs and creeps [m/s]")
    manoeuvre_depth: int = Field(3, ge=1, description="motions in a series where it cannot spin")
    manoeuvre_beam: int = Field(8, ge=1, description="series kept per depth of that search")
    arc: bool = Field(True, description="turn on an arc where a moving chair has room (False: in place)")
    arc_min_speed: float = Field(0.1, ge=0, description="slowest arrival that turns on an arc [m/s]")
    arc_clearance: float = Field(0.08, ge=0, description="swept footprint's least gap on an arc [m]")


class Turn(Behavior):
    """Turns in place to the leg's ``heading_deg`` (absolute), by its ``turn_by_deg`` (relative to
    the heading at the start) or, with neither, to the bearing of the upcoming leg's goal."""

    name = "turn"
    outcomes = ("turn_accomplished",)
    Params = TurnParams

    def start(self, context):
        super().start(context)
        self.limits = leg_perception(context)
        self.target: float | None = None
        self.move: tuple[float, float] | None = None  # the manoeuvre under way when it cannot spin
        self.move_until = -math.inf
        self.arcing: bool | None = None  # decided at the first step, from the arrival speed
        self.speed = 0.0
        self.arc_speed: float | None = None  # the speed of the arc once begun

    def _target(self, observation: Observation) -> float:
        leg = self.context.leg
        pose = observation.pose
        if leg is not None and leg.heading_deg is not None:
            return math.radians(leg.heading_deg)
        if leg is not None and leg.turn_by_deg is not None:
            return float(wrap_angle(pose.theta + math.radians(leg.turn_by_deg)))
        upcoming = self.context.mission.upcoming
        if upcoming is None:
            raise ValueError("a turn leg needs heading_deg or turn_by_deg when no leg follows it")
        return pose.theta + bearing_to(pose, leg_goal(require_plan(self.context), upcoming, pose))

    def step(self, observation: Observation) -> Command:
        if self.arcing is None:
            self.speed = min(observation.measured_v, self.limits.v_max)
            self.arcing = self.params.arc and self.speed >= self.params.arc_min_speed
        if self.arcing:
            command = self._arc(observation)
            if command is not None:
                return command
            self.arcing, self.target = False, None  # no room: the rest of the turn in place
        if self.target is None:
            self.target = self._target(observation)
        error = float(wrap_angle(self.target - observation.pose.theta))
        tolerance = math.radians(self.params.tolerance_deg)
        if abs(error) <= tolerance and abs(observation.measured_w) <= self.params.settle_rate:
            return Command(0.0, 0.0, outcome="turn_accomplished")
        rate = self.params.gain * error
        if abs(error) > tolerance / 2:
            rate = math.copysign(max(abs(rate), self.params.min_rate), error)
        else:
            return Command(0.0, 0.0)
        v, w = self._clear_motion(observation, *limit(0.0, rate, self.limits), error)
        return Command(v, w)

    def _faced_leg(self) -> Leg | None:
        """The upcoming leg when the turn faces its goal (no heading or angle of its own)."""
        leg = self.context.leg
        if leg is not None and (leg.heading_deg is not None or leg.turn_by_deg is not None):
            return None
        return self.context.mission.upcoming

    def _arc(self, observation: Observation) -> Command | None:
        """One tick on the arc, or None where there is no room for it. A turn toward a goal
        re-reads the goal's bearing each tick (it moves as the chair does) and slows the arc,
        never below ``arc_min_speed``, until its turning circle leaves the goal outside it."""
        p, pose = self.params, observation.pose
        upcoming = self._faced_leg()
        if self.target is None or upcoming is not None:
            self.target = self._target(observation)
        error = float(wrap_angle(self.target - pose.theta))
        if abs(error) <= math.radians(p.tolerance_deg):
            return Command(*limit(self.speed, 0.0, self.limits), outcome="turn_accomplished")
        w = math.copysign(min(self.limits.w_max, p.gain * abs(error)), error)
        v = self.speed
        if upcoming is not None:
            goal = pose.to_local(np.array([leg_goal(require_plan(self.context), upcoming, pose)]))[0]
            lateral = abs(float(goal[1]))
            if lateral > 1e-6:  # the circle through the goal tangent to the heading: r = d^2 / 2|y|
                v = min(v, 0.8 * self.limits.w_max * float(goal @ goal) / (2 * lateral))
        points = observation.sensed_points(self.limits)
        sweep = max(abs(error) / self.limits.w_max, 0.2)  # the rest of the arc
        # Begun, an arc goes on while it keeps the leg's own safety gap: the swept footprint's
        # least gap falls as the arc closes in on the wall it turns along.
        needed = p.arc_clearance
        if self.arc_speed is not None and self.context.leg is not None:
            needed = min(needed, self.context.leg.safety_distance + 0.02)
        speeds = (v, 0.8 * v) if self.arc_speed is None else (min(v, self.arc_speed),)
        for speed in speeds:  # a tighter arc a little slower, where the wide one has no room
            if speed >= p.arc_min_speed and swept_clearances(
                    points, np.array([(speed, w)]), sweep, self.limits, 8)[0] >= needed:  # fmt: skip
                self.arc_speed = speed
                return Command(*limit(speed, w, self.limits))
        return None

    def _clear_motion(self, observation: Observation, v: float, w: float,
                      error: float) -> tuple[float, float]:  # fmt: skip
        """Turn in place where the swept footprint stays clear. Where it cannot (a corridor's end
        wall beside a door, furniture), manoeuvre: the first motion of the shortest clear series of
        arcs and creeps, forward and back, after which the rest of the turn can be spun (else of
        the series that turns most); a motion once begun is kept while it stays clear."""
        p = self.params
        points = observation.sensed_points(self.limits)
        if self._clear(points, [(v, w)], p.horizon)[0]:
            self.move = None
            return v, w
        if (self.move is not None and observation.time < self.move_until
                and self._clear(points, [self.move], p.horizon)[0]):  # fmt: skip
            return self.move
        self.move = self._manoeuvre(points, error)
        self.move_until = observation.time + p.horizon
        return self.move if self.move is not None else (0.0, 0.0)

    def _manoeuvre(self, points: np.ndarray, error: float) -> tuple[float, float] | None:
        """A breadth-first search over series of up to ``manoeuvre_depth`` motions of ``horizon``
        each; returns the first motion of the best series, None when no motion is clear."""
        p = self.params
        sign = math.copysign(1.0, error)
        rates = (self.limits.w_max, self.limits.w_max / 2, 0.0, -self.limits.w_max / 2)
        moves = [(speed, sign * rate) for speed in (p.creep_speed, -p.creep_speed) for rate in rates]
        spin = [(0.0, sign * self.limits.w_max)]
        frontier = [(None, points, 0.0)]  # (first motion, points seen from there, turned so far)
        best: tuple[float, tuple[float, float]] | None = None
        for _ in range(p.manoeuvre_depth):
            grown = []
            for first, seen, turned in frontier:
                for move, ok in zip(moves, self._clear(seen, moves, p.horizon), strict=True):
                    if not ok:
                        continue
                    start = first or move
                    done = turned + sign * move[1] * p.horizon
                    after = points_after(seen, *move, p.horizon)
                    left = abs(error) - done
                    if left <= 0 or self._clear(after, spin, left / self.limits.w_max,
                                                steps=max(2, math.ceil(left / 0.1)))[0]:  # fmt: skip
                        return start
                    if best is None or done > best[0]:
                        best = (done, start)
                    grown.append((start, after, done))
            grown.sort(key=lambda node: -node[2])
            frontier = grown[: p.manoeuvre_beam]
        return None if best is None else best[1]

    def _clear(self, points: np.ndarray, commands, horizon: float, steps: int = 6) -> np.ndarray:
        gaps = swept_clearances(points, np.array(commands, float), horizon, self.limits, steps)
        return gaps >= self.params.min_clearance
