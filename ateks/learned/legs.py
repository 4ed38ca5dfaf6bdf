"""Where a learned leg goes and when it is done, from the mission leg and the building plan.

The same geometry as the built-in behaviors of each kind: a door's control points from the leg
or ``ateks.mission.door_control_points`` (done when the rear clears the door), a corridor's stretch from
``ateks.mission.corridor_end`` (done within eps of its end), a room leg's waypoints and node
(done within eps of the node).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ateks.geometry import Pose2D
from ateks.mission import Leg, corridor_end, door_control_points
from ateks.perception import PerceptionParams
from ateks.plan import BuildingPlan

Point = tuple[float, float]
#: The leg kinds a policy can stand in for.
LEG_KINDS = ("doorway_passing", "follow_corridor", "move_in_room")
#: A door leg is done when the chair's rear is this far past the door's centre line [m].
REAR_CLEARANCE = 0.1
#: A door's control points lie this far before and after its centre [m] (doorway_passing's).
CONTROL_OFFSET = 1.0


@dataclass(frozen=True)
class LegTarget:
    """A leg's two control points and its goal (world frame), and its end condition:
    ``along`` counted from ``origin`` along ``axis`` must reach ``finish`` (a door, a corridor),
    or the centre must come within ``finish`` of the goal (a room)."""

    kind: str
    points: tuple[Point, Point]
    goal: Point
    origin: Point
    axis: Point | None
    finish: float

    def reached(self, pose: Pose2D) -> bool:
        """The leg is done at ``pose``."""
        if self.axis is None:
            return math.dist((pose.x, pose.y), self.goal) <= self.finish
        along = (pose.x - self.origin[0]) * self.axis[0] + (pose.y - self.origin[1]) * self.axis[1]
        return along >= self.finish

    def misalignment(self, pose: Pose2D) -> float:
        """How far the chair is off the leg's axis [m] plus half its heading error to it [rad]:
        0 for a room leg, which has no axis."""
        if self.axis is None:
            return 0.0
        dx, dy = pose.x - self.origin[0], pose.y - self.origin[1]
        lateral = dx * -self.axis[1] + dy * self.axis[0]
        error = math.remainder(pose.theta - math.atan2(self.axis[1], self.axis[0]), math.tau)
        return abs(lateral) + 0.5 * abs(error)

    def way_left(self, pose: Pose2D) -> float:
        """The shortest way from ``pose`` to the goal through a tail of the leg's points [m]:
        shrinks by what the chair gains and never jumps when it passes a point."""
        chain = [*self.points, self.goal]
        segments = [math.dist(a, b) for a, b in zip(chain, chain[1:], strict=False)]
        return min(math.dist((pose.x, pose.y), p) + sum(segments[i:]) for i, p in enumerate(chain))


def leg_target(leg: Leg, plan: BuildingPlan, pose: Pose2D, perception: PerceptionParams) -> LegTarget:
    """The target of ``leg`` for a chair at ``pose``; ValueError for a kind no policy stands in
    for, or a leg without what its kind needs."""
    if leg.kind == "doorway_passing":
        if leg.door is None:
            raise ValueError("a doorway_passing leg needs a door")
        if len(leg.control_points) >= 2:
            near, far = tuple(leg.control_points[0]), tuple(leg.control_points[-1])
        else:
            near, far = door_control_points(plan, leg.door, (pose.x, pose.y), CONTROL_OFFSET)
        length = math.dist(near, far)
        axis = ((far[0] - near[0]) / length, (far[1] - near[1]) / length)
        finish = perception.footprint_length / 2 + REAR_CLEARANCE
        return LegTarget(leg.kind, (_point(near), _point(far)), _point(far), _point(plan.doors[leg.door].center),
                         axis, finish)  # fmt: skip
    if leg.kind == "follow_corridor":
        if leg.corridor is None:
            raise ValueError("a follow_corridor leg needs a corridor")
        start, end = corridor_end(plan, leg)
        length = math.dist(start, end)
        axis = ((end[0] - start[0]) / length, (end[1] - start[1]) / length)
        return LegTarget(leg.kind, (start, end), end, start, axis, length - perception.epsilon)
    if leg.kind == "move_in_room":
        if leg.node is None:
            raise ValueError("a move_in_room leg needs a node")
        goal = plan.nodes[leg.node]
        first = tuple(leg.control_points[0]) if leg.control_points else goal
        return LegTarget(leg.kind, (first, goal), goal, goal, None, perception.epsilon)
    raise ValueError(f"no learned policy stands in for a {leg.kind!r} leg (kinds: {', '.join(LEG_KINDS)})")


def _point(value) -> Point:
    return float(value[0]), float(value[1])
