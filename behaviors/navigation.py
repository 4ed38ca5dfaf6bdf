"""Helpers the built-in behaviors share: targets from the mission, limits, sonar weights."""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from ateks.behavior import BehaviorContext, Observation
from ateks.geometry import Pose2D, wrap_angle
from ateks.mission import Leg, leg_goal
from ateks.perception import PerceptionParams, points_after, swept_clearances
from ateks.plan import BuildingPlan

Point = tuple[float, float]

#: How far from the chair the plan's walls count for an arc [m]: its footprint's reach and the arc's.
ARC_REACH = 2.5
#: Seconds from a command to the wheels' taking it up (one tick), and the turn rate they gain a
#: second after that [rad/s^2]: the simulated chair ramps at 1.6 behind its wheels' PI, which
#: took the 0.4 rad/s of an arc up in half a second out of door A.
COMMAND_LAG = 0.1
TURN_UPTAKE = 1.0
#: The shares of its speed a chair tries an arc at, fastest first (``arc_speed``).
ARC_SHARES = (1.0, 0.9, 0.8, 0.7, 0.6)


def leg_perception(context: BehaviorContext) -> PerceptionParams:
    """The scenario's perception params with the current leg's overrides."""
    leg = context.leg
    return leg.perception_params(context.perception) if leg is not None else context.perception


def require_plan(context: BehaviorContext) -> BuildingPlan:
    if context.plan is None:
        raise ValueError(f"state {context.state!r} needs a building plan to resolve its mission targets")
    return context.plan


def require_leg(context: BehaviorContext) -> Leg:
    if context.leg is None:
        raise ValueError(f"state {context.state!r} runs before Decide picked a mission leg")
    return context.leg


def bearing_to(pose: Pose2D, point: Point) -> float:
    """Angle from the chair's heading to ``point`` [rad], wrapped."""
    return float(wrap_angle(math.atan2(point[1] - pose.y, point[0] - pose.x) - pose.theta))


def limit(v: float, w: float, params: PerceptionParams) -> tuple[float, float]:
    """Clip to the chair's velocity limits (Vmax, wmax); NaN never leaves a behavior."""
    if not (math.isfinite(v) and math.isfinite(w)):
        return 0.0, 0.0
    return (min(max(v, -params.v_max), params.v_max), min(max(w, -params.w_max), params.w_max))


def turn_heading(plan: BuildingPlan, turn: Leg | None, after: Leg | None, pose: Pose2D) -> float:
    """The heading a turn leg ends at, seen from ``pose``: its ``heading_deg``; its ``turn_by_deg``
    from the heading now; else (or with no leg) facing the goal of the leg ``after`` it (Fig.
    10's heading adjustment toward the next goal)."""
    if turn is not None and turn.heading_deg is not None:
        return math.radians(turn.heading_deg)
    if turn is not None and turn.turn_by_deg is not None:
        return float(wrap_angle(pose.theta + math.radians(turn.turn_by_deg)))
    if after is None:
        raise ValueError("a turn leg needs heading_deg or turn_by_deg when no leg follows it")
    return pose.theta + bearing_to(pose, leg_goal(plan, after, pose))


def plan_walls_near(observation: Observation, plan: BuildingPlan, reach: float) -> np.ndarray:
    """The plan's wall points within ``reach`` of the chair, robot frame: those the runner's
    evidence leaves standing (``Observation.walls``), else the whole plan's. What the sensors
    cannot see beside and behind the chair (a jamb it just came through)."""
    walls = observation.walls if observation.walls is not None else plan.solid_walls
    local = observation.pose.to_local(walls)
    return local[np.hypot(*local.T) < reach]


def arc_gap(points: np.ndarray, speed: float, rate: float, error: float, params: PerceptionParams,
            turning: float) -> float:  # fmt: skip
    """Least gap of the footprint swept along the rest of a turn on an arc at (``speed``,
    ``rate``) through a heading ``error`` [rad], to ``points`` (robot frame), the chair turning
    at ``turning`` now. The wheels take the new rate up over a ramp (``COMMAND_LAG``, then
    ``TURN_UPTAKE``): the chair runs on at the rate it turns now for the lag and half the ramp (a
    linear ramp's delay), wide of the arc, then on the arc. The one judgement of room for an arc,
    for a turn and for the leg that hands over to one."""
    lead = COMMAND_LAG + abs(rate - turning) / (2 * TURN_UPTAKE)
    first = (speed, turning)
    seconds = max((abs(error) - abs(turning) * lead) / params.w_max, 0.2)
    gaps = (swept_clearances(points, np.array([first]), lead, params, 3)[0],
            swept_clearances(points_after(points, *first, lead), np.array([(speed, rate)]), seconds, params, 8)[0])  # fmt: skip
    return float(min(gaps))


def arc_speed(points: np.ndarray, speed: float, rate: float, error: float, params: PerceptionParams,
              turning: float, clearance: float, slowest: float) -> float | None:  # fmt: skip
    """The fastest of ``speed`` and each tenth less (no slower than ``slowest``) whose arc at
    ``rate`` keeps ``clearance`` (``arc_gap``): a tighter arc a little slower, where the wide one
    has no room. None: no arc has room."""
    for share in ARC_SHARES:
        if speed * share >= slowest and arc_gap(points, speed * share, rate, error, params, turning) >= clearance:
            return speed * share
    return None


def circle_speed(pose: Pose2D, goal: Point, w_max: float) -> float:
    """The fastest arc at ``w_max`` whose turning circle leaves ``goal`` outside it: 0.8 of the
    speed on the circle through the goal tangent to the heading (r = d^2 / 2|y|); inf where the
    goal is straight ahead."""
    local = pose.to_local(np.array([goal], float))[0]
    lateral = abs(float(local[1]))
    return math.inf if lateral <= 1e-6 else 0.8 * w_max * float(local @ local) / (2 * lateral)


def turn_entry_speed(context: BehaviorContext, pose: Pose2D, points: np.ndarray, speed: float,
                     clearance: float, slowest: float) -> float | None:  # fmt: skip
    """The speed the mission's next leg, a turn, would begin its arc at from ``pose`` (at most
    ``speed``; ``points`` robot frame, as seen from there): no faster than its goal's circle
    (``circle_speed``) and, at wmax, keeping ``clearance`` (``arc_speed``); 0 where it has no
    room (it turns in place), None where the next leg is no turn. The leg before a turn hands
    over at this speed, so the hand-over loses none."""
    mission, plan = context.mission, context.plan
    turn, index = mission.upcoming, mission.index + 2
    after = mission.plan.legs[index] if index < len(mission.plan.legs) else None
    if turn is None or turn.kind != "turn" or plan is None:
        return None
    faced = turn.heading_deg is None and turn.turn_by_deg is None
    if faced and after is None:
        return None  # the turn itself says it has nowhere to face
    limits = turn.perception_params(context.perception)
    error = float(wrap_angle(turn_heading(plan, turn, after, pose) - pose.theta))
    if faced:
        speed = min(speed, circle_speed(pose, leg_goal(plan, after, pose), limits.w_max))
    entry = arc_speed(points, min(speed, limits.v_max), math.copysign(limits.w_max, error), error, limits, 0.0,
                      clearance, slowest)  # fmt: skip
    return 0.0 if entry is None else entry


def sonar_weights(names: tuple[str, ...], weights: Mapping[str, float]) -> np.ndarray:
    """Per-sonar reliability factors in ring order; sonars not named get 0 (ignored)."""
    return np.array([float(weights.get(name, 0.0)) for name in names])


def way_left(pose: Pose2D, points: list[Point]) -> float:
    """Distance from the chair through the waypoints still ahead to the last one."""
    return pose.distance_to(*points[0]) + sum(
        math.dist(a, b) for a, b in zip(points, points[1:], strict=False)
    )


class ProgressWatch:
    """A leg fails when the way left has not shrunk by ``distance`` in ``seconds``: a pocket or a
    gap narrower than the chair, which no amount of waiting opens."""

    def __init__(self, distance: float, seconds: float):
        self.distance, self.seconds = distance, seconds
        self.best: tuple[float, float] | None = None  # (time, way left) of the last progress

    def rebase(self, left: float) -> None:
        """Measure on from ``left`` (the way left by a new plan), the clock running on: the way
        a manoeuvre takes round the shelves is longer than the straight one it replaces."""
        if self.best is not None:
            self.best = (self.best[0], left)

    def stalled(self, time: float, left: float) -> bool:
        if self.best is None or left <= self.best[1] - self.distance:
            self.best = (time, left)
        return time - self.best[0] >= self.seconds
