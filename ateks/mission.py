"""The paper's "Mission Plan": ordered legs, each a behavior kind with its target and distances.

Decide takes the legs one by one: the next leg of kind ``k`` raises the chart event ``start_k``;
when no leg is left it raises ``target_reached``. A leg's target names something in the world
(a node, a door, a corridor, an object), so a mission is checked against its world when loaded.
"""

from __future__ import annotations

import difflib
import math
from dataclasses import dataclass, field
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from ateks.files.yamlsource import Loc, validation_message
from ateks.geometry import Pose2D
from ateks.perception import PerceptionParams
from ateks.plan import BuildingPlan
from ateks.sim.world import NodeName, Point, WorldFile

#: The collision check distance of a leg that sets none, by kind (the paper: doorway passing,
#: moving in a room and following a corridor need different spaces), else ``DEFAULT_MIN_DISTANCE``.
KIND_MIN_DISTANCE = {"doorway_passing": 0.03, "parking": 0.04, "turn": 0.04, "move_in_room": 0.12}
DEFAULT_MIN_DISTANCE = 0.25

#: The behavior profiles a scenario or leg may name (``ateks.profiles`` picks their classes).
Profile = Literal["default", "paper"]


class Leg(BaseModel):
    """One step of a mission; which target fields apply depends on ``kind``."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    kind: str = Field(pattern=r"^[a-z][a-z0-9_]*$", description="behavior kind: start_<kind> event")
    node: NodeName | None = Field(None, description="goal node name")
    door: str | None = Field(None, description="door to pass")
    corridor: str | None = Field(None, description="corridor to follow")
    toward: Literal["start", "end"] = Field("end", description="which corridor end to reach")
    heading_deg: float | None = Field(None, description="absolute heading to turn to [deg]")
    turn_by_deg: float | None = Field(
        None, description="relative turn, e.g. 180 for a U-turn [deg]"
    )
    park: str | None = Field(None, description="object or wall to park beside at the node")
    park_gap: float = Field(0.3, gt=0, description="gap to leave when parking [m]")
    control_points: list[Point] = Field(default_factory=list, description="explicit waypoints")
    min_distance: float | None = Field(
        None, ge=0, description="collision check distance [m] (default: by kind, see docs)"
    )
    max_distance: float | None = Field(None, gt=0, description="perception distance override [m]")
    perception: dict[str, Any] = Field(
        default_factory=dict, description="PerceptionParams overrides"
    )
    params: dict[str, dict[str, Any]] = Field(
        default_factory=dict, description="params overrides per behavior name, for this leg only"
    )
    profile: Profile | None = Field(
        None, description="profile of this leg's behaviors: default or paper (default: the run's)"
    )
    stop: bool = Field(
        False, description="the plan means the chair to stop at this leg's end: the metrics judge the hand-over out of it by no speed ratio (the behaviors do not read it)"
    )

    @model_validator(mode="after")
    def _one_turn_spec(self) -> Leg:
        if self.heading_deg is not None and self.turn_by_deg is not None:
            raise ValueError("give heading_deg or turn_by_deg, not both")
        return self

    def perception_params(self, base: PerceptionParams) -> PerceptionParams:
        """``base`` with this leg's perception overrides applied (validated)."""
        if not self.perception:
            return base
        return PerceptionParams.model_validate({**base.model_dump(), **self.perception})

    def memory_reach(self, base: PerceptionParams) -> float:
        """How near the chair the Kinect's memory keeps what it saw however long ago on this leg:
        its ``memory_reach``, but none in a doorway leg, whose jambs, seen from every distance on
        the way in, would pile up a few centimetres into the opening. (Echoes keep their
        retention time: each sits on its cone's axis, nearer than a slanted wall, and a turn on
        the spot would leave a ring of them round the chair for good.)"""
        if self.kind == "doorway_passing":
            return 0.0
        return float(self.perception.get("memory_reach", base.memory_reach))  # checked with the file

    @property
    def safety_distance(self) -> float:
        """The gap the footprint keeps on this leg: the collision check's distance, which routes
        planned for the leg keep too (one distance per leg, so no two layers disagree)."""
        if self.min_distance is not None:
            return self.min_distance
        return KIND_MIN_DISTANCE.get(self.kind, DEFAULT_MIN_DISTANCE)

    def event(self) -> str:
        """The chart event Decide raises for this leg."""
        return f"start_{self.kind}"


def merged_params(base: dict[str, dict[str, Any]], over: dict[str, dict[str, Any]]) -> dict[str, dict[str, Any]]:
    """Params per behavior name: ``over``'s values over ``base``'s, owner by owner."""
    return {**base, **{owner: {**base.get(owner, {}), **values} for owner, values in over.items()}}


def with_params(leg: Leg, params: dict[str, dict[str, Any]]) -> Leg:
    """``leg`` with ``params`` (per behavior name) over its own: how ``--set`` reaches every leg,
    the legs a goal's replan writes too."""
    return leg.model_copy(update={"params": merged_params(leg.params, params)}) if params else leg


class MissionPlan(BaseModel):
    """The ordered legs of a mission."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    legs: list[Leg] = Field(min_length=1)

    def problems(self, world: WorldFile, perception: PerceptionParams | None = None) -> list[tuple[Loc, str]]:
        """Targets that the world does not have, and perception overrides that do not validate on
        ``perception`` (the scenario's; the defaults when that is itself invalid or not given)."""
        objects = {
            item.name
            for group in (world.walls, world.boxes, world.cylinders, world.tables, world.glass)
            for item in group
            if item.name
        }
        names = {
            "node": set(world.nodes),
            "door": {d.name for d in world.doors},
            "corridor": {c.name for c in world.corridors},
            "park": objects,
        }
        found: list[tuple[Loc, str]] = []
        for i, leg in enumerate(self.legs):
            for key, known in names.items():
                value = getattr(leg, key)
                if value is not None and value not in known:
                    listing = ", ".join(sorted(known)) or "none"
                    hint = difflib.get_close_matches(value, sorted(known), n=1)
                    did_you_mean = f"; did you mean {hint[0]!r}?" if hint else ""
                    found.append(((i, key), f"no {key} {value!r} in world {world.name!r} "
                                            f"(known: {listing}){did_you_mean}"))  # fmt: skip
            try:
                leg.perception_params(perception or PerceptionParams())
            except ValidationError as exc:
                found.append(((i, "perception"), validation_message(exc)))
        return found


@dataclass
class MissionCursor:
    """Where Decide is in the plan: the current leg, what comes next, and ``memo``: what the
    phases of one leg share (a door's side, how often it backed out), cleared for each new leg."""

    plan: MissionPlan
    index: int = -1
    memo: dict[str, Any] = field(default_factory=dict)

    @property
    def current(self) -> Leg | None:
        return self.plan.legs[self.index] if 0 <= self.index < len(self.plan.legs) else None

    @property
    def upcoming(self) -> Leg | None:
        """The leg after the current one (behaviors use it to prepare, e.g. turn toward it)."""
        nxt = self.index + 1
        return self.plan.legs[nxt] if nxt < len(self.plan.legs) else None

    def advance(self) -> Leg | None:
        """Move to the next leg; None (and stay past the end) when the plan is done."""
        self.index = min(self.index + 1, len(self.plan.legs))
        self.memo = {}
        return self.current

    def replace_rest(self, legs: list[Leg]) -> None:
        """Drop the legs after the current one and fly ``legs`` instead (the next ``advance``
        gives the first of them)."""
        kept = self.plan.legs[: max(self.index + 1, 0)]
        self.plan = MissionPlan(legs=[*kept, *legs]) if kept or legs else self.plan


def way_back(legs: list[Leg], index: int, home: NodeName) -> list[Leg]:
    """Legs that retrace legs ``0..index`` (the last one perhaps flown only in part) back to node
    ``home``: each door passed again, each corridor followed the other way to where the chair
    entered it, a turn toward the next goal before each door and corridor (the paper's idiom),
    and a last move to ``home``. The turns flown on the way out are not replayed."""
    back: list[Leg] = []
    for k in range(min(index, len(legs) - 1), -1, -1):
        leg = legs[k]
        if leg.kind == "doorway_passing":
            back += [Leg(kind="turn"), Leg(kind="doorway_passing", door=leg.door)]
        elif leg.kind == "follow_corridor":
            entered = next((earlier for earlier in reversed(legs[:k]) if earlier.kind != "turn"), None)
            end = {"door": entered.door} if entered is not None and entered.door else {
                "node": entered.node if entered is not None and entered.node else home}
            toward = "start" if leg.toward == "end" else "end"
            back += [Leg(kind="turn"), Leg(kind="follow_corridor", corridor=leg.corridor,
                                          toward=toward, **end)]  # fmt: skip
    return [*back, Leg(kind="move_in_room", node=home)]


def door_control_points(plan: BuildingPlan, door_name: str, approach_from: Point,
                        offset: float = 1.0) -> tuple[Point, Point]:  # fmt: skip
    """The paper's two control points ``offset`` before and after a door, ordered from the chair."""
    door = plan.doors[door_name]
    nx, ny = door.normal
    cx, cy = door.center
    a = (cx + offset * nx, cy + offset * ny)
    b = (cx - offset * nx, cy - offset * ny)
    da = math.hypot(a[0] - approach_from[0], a[1] - approach_from[1])
    db = math.hypot(b[0] - approach_from[0], b[1] - approach_from[1])
    return (a, b) if da <= db else (b, a)


def project_on_line(point: Point, a: Point, b: Point) -> Point:
    """The foot of the perpendicular from ``point`` onto the line through a and b."""
    ax, ay = a
    dx, dy = b[0] - ax, b[1] - ay
    t = ((point[0] - ax) * dx + (point[1] - ay) * dy) / (dx * dx + dy * dy)
    return (ax + t * dx, ay + t * dy)


def corridor_end(plan: BuildingPlan, leg: Leg) -> tuple[Point, Point]:
    """(start, end) of the stretch of corridor a leg follows: to the leg's node or door (projected
    on the centreline), or to the named end."""
    corridor = plan.corridors[leg.corridor]
    a, b = corridor.centerline
    if leg.toward == "start":
        a, b = b, a
    if leg.node is not None:
        b = project_on_line(plan.nodes[leg.node], a, b)
    elif leg.door is not None:
        b = project_on_line(plan.doors[leg.door].center, a, b)
    return a, b


def leg_goal(plan: BuildingPlan, leg: Leg, pose: Pose2D) -> Point:
    """Where a leg ends, for behaviors that turn toward it (Fig. 10's heading adjustment)."""
    if leg.control_points:
        return leg.control_points[-1]
    if leg.corridor is not None:
        return corridor_end(plan, leg)[1]
    if leg.door is not None:  # the near control point: the chair lines up before the door
        return door_control_points(plan, leg.door, (pose.x, pose.y))[0]
    if leg.node is not None:
        return plan.nodes[leg.node]
    return (pose.x + math.cos(pose.theta), pose.y + math.sin(pose.theta))
