"""Missions planned from a goal: the route through the building graph, then the paper's legs.

The route is the shortest chain of open doors (each at least the chair's width and ``door_margin``
wide) from the start's region to the goal's, measured door centre to door centre. It becomes the
leg idiom of the paper's hand-written plans (and of ours):

- in a room, Move In Room to a node ``setback`` before the next door, then Doorway Passing;
- out of a door into a corridor, Turn (toward the next goal), then Follow Corridor to the level of
  the next door (left out when that door is within ``level`` metres along the corridor), Turn to
  face it (Fig. 10) and Doorway Passing;
- in the goal's region, Move In Room to the goal (parking when the goal asks for it) or Follow
  Corridor to it, and a last Turn when the goal gives a heading.

Nodes the legs need (before each door, the goal) are added to the plan the behaviors see.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any

import networkx as nx
from pydantic import BaseModel, ConfigDict, Field, model_validator

from ateks.building.graph import BuildingGraph, GraphDoor
from ateks.files.yamlsource import Loc
from ateks.mission import Leg, project_on_line, with_params
from ateks.navigation.manoeuvring import ManoeuvreSettings
from ateks.sim.world import Coordinate, NodeName

Point = tuple[float, float]
#: What the paper profile needs of a mission plan (measured on teknopark, docs/perception.md): door
#: legs reach their goals within 0.1 m, room legs read 1.2 m (at 2.5 m the summed pushes stop the
#: chair in front of clutter). The room legs say it to the paper's behavior alone: our Move In
#: Room, reading 1.2 m, takes 15 % longer in the AWS house. A leg that parks keeps the full 2.5 m:
#: the hand-written parking leg's 1 m comes after a waypoint round table C, and without it the
#: paper's fields at 1 m run the chair into the table's top.
DOOR_LEG = {"perception": {"epsilon": 0.1}}
ROOM_LEG = {"params": {"paper_move_in_room": {"reach": 1.2}}}
#: A room leg whose way is narrower than ``PlanningParams.roomy_clearance`` (a bookshop's 1 m
#: aisles) keeps 6 cm instead of a room's 12 cm, as a doorway leg keeps 3 cm: a 0.65 m chair with
#: 12 cm either side and the margin its manoeuvre keeps over that does not fit a 1 m aisle. It is
#: flown by the default profile whatever the run's: the paper's fields and collision avoidance
#: plan nothing for the footprint, and at 6 cm they touched the shelves in 3 of 3 bookstore
#: missions tried (1 of 3 at 12 cm).
NARROW_LEG = {"min_distance": 0.06, "profile": "default"}


class Goal(BaseModel):
    """Where a mission goes: a node, a room, or a point with an optional heading and parking."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    node: NodeName | None = Field(None, description="a node of the world or the annotations")
    room: str | None = Field(None, description="a room of the building graph (or an annotated place)")
    x: Coordinate | None = Field(None, description="goal x [m]")
    y: Coordinate | None = Field(None, description="goal y [m]")
    theta_deg: float | None = Field(None, description="heading to turn to at the goal [deg]")
    park: str | None = Field(None, description="object or wall to park beside at the goal; "
                             "'wall': the wall nearest the goal")
    park_gap: float = Field(0.3, gt=0, description="gap to leave when parking [m]")

    @model_validator(mode="after")
    def _one_target(self) -> Goal:
        given = [self.node is not None, self.room is not None,
                 self.x is not None or self.y is not None]  # fmt: skip
        if sum(given) != 1:
            raise ValueError("give one of node, room, or x and y")
        if given[2] and (self.x is None or self.y is None):
            raise ValueError("give both x and y")
        return self


class PlanError(ValueError):
    """A goal that cannot be planned; ``key`` is where in the goal the problem lies."""

    def __init__(self, key: Loc, message: str):
        super().__init__(message)
        self.key = key


@dataclass(frozen=True)
class PlanningParams:
    setback: float = 1.5  # [m] a room node before its door (the office generator's door_setback)
    level: float = 1.5  # [m] doors closer than this along a corridor need no Follow Corridor leg
    door_margin: float = 0.1  # [m] a door must be this much wider than the chair
    goal_clearance: float = 0.45  # [m] the least clearance of a goal (the chair's centre)
    door_cost: float = 1.0  # [m] what passing a door costs on top of its distance (fewer doors win)
    #: [m] the clearance Move In Room's route keeps on a narrow leg (half the chair's width, the
    #: leg's 0.06 m min distance and 0.03 m route gap) and a cell for the raster: two points of a
    #: room are joined for a room leg only where a way between them keeps it.
    room_clearance: float = 0.45
    #: [m] a room leg whose way keeps less clearance than this is narrow (``NARROW_LEG``)
    roomy_clearance: float = 0.6


@dataclass(frozen=True)
class PlannedMission:
    """The legs, the nodes they add, and the route: regions and doors in order."""

    legs: list[Leg]
    nodes: dict[str, Point]
    regions: list[str]
    doors: list[str]
    target: Point

    def summary(self) -> dict[str, Any]:
        return {"regions": self.regions, "doors": self.doors, "target": list(self.target),
                "legs": [leg.model_dump(exclude_defaults=True) for leg in self.legs]}


@dataclass
class GoalPlanner:
    """Plans a goal on a graph, and plans again with a door closed when a leg fails there, up to
    ``max_replans`` times; ``history`` lists every plan made."""

    graph: BuildingGraph
    goal: Goal
    chair_width: float
    params: PlanningParams = field(default_factory=PlanningParams)
    chair_length: float = 1.10
    max_replans: int = 3
    closed: set[str] = field(default_factory=set)
    history: list[dict[str, Any]] = field(default_factory=list)
    last: PlannedMission | None = None
    #: Behavior params over every leg it plans (``--set``), so a replan's legs keep them.
    leg_params: dict[str, dict[str, Any]] = field(default_factory=dict)

    def foothold(self, point: Point, reach: float = 0.5, clearance: float | None = None) -> int:
        """Which component of the floor with ``clearance`` (a room leg's by default) holds
        ``point`` (or lies within ``reach``); 0: none."""
        index = self.graph.raster.index(point)
        if index is None:
            return 0
        labels, distance, nearest = self.graph.floor_components(clearance or self.params.room_clearance)
        if labels[index]:
            return int(labels[index])
        return int(labels[tuple(nearest[:, index[0], index[1]])]) if distance[index] <= reach else 0

    def fresh(self) -> GoalPlanner:
        """A planner for one run: the same graph, goal and first plan, nothing closed since."""
        return replace(self, closed=set(), history=self.history[:1])

    def target(self) -> tuple[Point, str]:
        """The goal's point and region; a PlanError when it is unknown or unreachable."""
        graph, goal = self.graph, self.goal
        if goal.node is not None:
            if goal.node not in graph.nodes:
                raise PlanError(("goal", "node"), f"no node {goal.node!r} in the world or its annotations "
                                f"(nodes: {', '.join(sorted(map(str, graph.nodes))) or 'none'})")  # fmt: skip
            point = graph.nodes[goal.node]
            key: Loc = ("goal", "node")
        elif goal.room is not None:
            if goal.room in graph.places:
                point = graph.places[goal.room]
            elif goal.room in graph.regions and graph.regions[goal.room].kind == "room":
                point = graph.regions[goal.room].centre
            else:
                rooms = sorted({*graph.places, *(r.name for r in graph.regions.values() if r.kind == "room")})
                raise PlanError(("goal", "room"), f"no room {goal.room!r} in the building graph "
                                f"(rooms: {', '.join(rooms) or 'none'})")  # fmt: skip
            key = ("goal", "room")
        else:
            point, key = (float(goal.x), float(goal.y)), ("goal", "x")
        clearance = graph.raster.clearance_at(point)
        if clearance < self.params.goal_clearance:
            raise PlanError(key, f"the goal ({point[0]:.2f}, {point[1]:.2f}) is {clearance:.2f} m from "
                            f"a wall: the chair's centre needs {self.params.goal_clearance:.2f} m "
                            "(inside a wall, outside the building, or too tight a spot)")  # fmt: skip
        region = graph.region_at(point, reach=0.0)
        if region is None:
            raise PlanError(key, f"the goal ({point[0]:.2f}, {point[1]:.2f}) lies in no room or "
                            "corridor of the building graph")  # fmt: skip
        return point, region

    def passable(self, door: GraphDoor) -> bool:
        return (door.regions is not None and not door.closed and door.name not in self.closed
                and door.width >= self.chair_width + self.params.door_margin)  # fmt: skip

    def plan(self, start: Point) -> PlannedMission:
        """Legs from ``start`` to the goal; a PlanError when no open route leads there."""
        point, target_region = self.target()
        start_region = self.graph.region_at(start)
        if start_region is None:
            raise PlanError(("start",), f"the start ({start[0]:.2f}, {start[1]:.2f}) lies in no room or "
                            "corridor of the building graph")  # fmt: skip
        doors = self._route(start, start_region, point, target_region)
        legs, nodes, regions = self._legs(start, start_region, doors, point)
        legs = [with_params(leg, self.leg_params) for leg in legs]
        planned = PlannedMission(legs, nodes, regions, [door.name for door in doors],
                                 (round(point[0], 3), round(point[1], 3)))  # fmt: skip
        self.history.append({"from": [round(start[0], 3), round(start[1], 3)],
                             "closed": sorted(self.closed), **planned.summary()})  # fmt: skip
        self.last = planned
        return planned

    @property
    def replans_left(self) -> int:
        return max(self.max_replans - (len(self.history) - 1), 0)

    def replan(self, start: Point, closing: str) -> PlannedMission | None:
        """A new plan from ``start`` with door ``closing`` shut; None when the bound is reached
        or no open route is left (the reason is in ``history``)."""
        start = (round(start[0], 3), round(start[1], 3))
        if self.replans_left == 0:
            self.history.append({"from": list(start), "closed": sorted({*self.closed, closing}),
                                 "error": f"gave up after {self.max_replans} replans"})  # fmt: skip
            return None
        self.closed.add(closing)
        try:
            return self.plan(start)
        except PlanError as error:
            self.history.append({"from": list(start), "closed": sorted(self.closed), "error": str(error)})
            return None

    def _route(self, start: Point, start_region: str, goal: Point, goal_region: str) -> list[GraphDoor]:
        """The doors of the shortest route. Its vertices are a door seen from one of its regions,
        arriving (``in``) or leaving (``out``), so a route crosses every door it reaches: it never
        passes a door's centre as a mere waypoint on its way along a corridor."""
        if start_region == goal_region and self._joined(start_region, start, goal):
            return []
        routes = nx.DiGraph()
        doors_of: dict[str, list[GraphDoor]] = {}
        for door in self.graph.doors.values():
            if self.passable(door):
                a, b = door.regions
                routes.add_edge((door.name, a, "out"), (door.name, b, "in"), weight=self.params.door_cost)
                routes.add_edge((door.name, b, "out"), (door.name, a, "in"), weight=self.params.door_cost)
                doors_of.setdefault(a, []).append(door)
                doors_of.setdefault(b, []).append(door)
        before = {(door.name, region): self._before(door, region)
                  for region, doors in doors_of.items() for door in doors}  # fmt: skip
        for region, doors in doors_of.items():
            for entry in doors:
                for leave in doors:
                    if leave is not entry and self._joined(region, before[entry.name, region],
                                                           before[leave.name, region]):  # fmt: skip
                        routes.add_edge((entry.name, region, "in"), (leave.name, region, "out"),
                                        weight=math.dist(entry.center, leave.center))  # fmt: skip
        for door in doors_of.get(start_region, ()):
            if self._joined(start_region, start, before[door.name, start_region]):
                routes.add_edge("start", (door.name, start_region, "out"), weight=math.dist(start, door.center))
        for door in doors_of.get(goal_region, ()):
            if self._joined(goal_region, before[door.name, goal_region], goal):
                routes.add_edge((door.name, goal_region, "in"), "goal", weight=math.dist(door.center, goal))
        try:
            path = nx.shortest_path(routes, "start", "goal", weight="weight")
        except (nx.NetworkXNoPath, nx.NodeNotFound):
            shut = sorted(d.name for d in self.graph.doors.values() if d.regions and not self.passable(d))
            why = (f"closed or too narrow for the chair: {', '.join(shut)}" if shut else
                   f"no way keeps the {self.params.room_clearance:.2f} m clearance a room leg needs"
                   " and no door leads around")  # fmt: skip
            raise PlanError(("goal",), f"no open route from {start_region!r} to {goal_region!r} ({why})") from None
        return [self.graph.doors[vertex[0]] for vertex in path[1:-1] if vertex[2] == "out"]

    def _joined(self, region: str, a: Point, b: Point) -> bool:
        """Whether a leg in ``region`` gets from a to b: along a corridor always (Follow Corridor
        keeps to its middle), in a room where one room-leg component holds both."""
        if self.graph.regions[region].kind == "corridor":
            return True
        here = self.foothold(a)
        return here != 0 and here == self.foothold(b)

    def _room_leg(self, region: str, a: Point, b: Point) -> dict[str, Any]:
        """The fields of a room leg from a to b: narrow unless one piece of the floor that keeps
        ``roomy_clearance`` holds both ends (or lies within a metre of each). A narrow leg is
        planned for the chair's whole footprint too (turns on the spot, reversing); a PlanError
        when that does not fit."""
        ends = [self.foothold(point, reach=1.0, clearance=self.params.roomy_clearance) for point in (a, b)]
        if ends[0] != 0 and ends[0] == ends[1]:
            return dict(ROOM_LEG)
        settings = ManoeuvreSettings(self.chair_length, self.chair_width, NARROW_LEG["min_distance"])
        footprint = self.graph.footprint(settings, region)
        if footprint is None:  # too large a region to search: the leg is flown unchecked
            return {**ROOM_LEG, **NARROW_LEG}
        lattice, inside = footprint
        if lattice.plan((*a, 0.0), b, settings.goal_radius, inside, any_heading=True) is None:
            raise PlanError(("goal",), f"the chair ({self.chair_length:.2f} x {self.chair_width:.2f} m) "
                            f"cannot get from ({a[0]:.2f}, {a[1]:.2f}) to ({b[0]:.2f}, {b[1]:.2f}) in "
                            f"{region!r}: the way is open for its width but too narrow to turn it into")  # fmt: skip
        return {**ROOM_LEG, **NARROW_LEG}

    def _before(self, door: GraphDoor, region: str) -> Point:
        """A node ``setback`` before ``door`` on ``region``'s side, nearer where it is too tight."""
        sign = 1.0 if self._side(door, region) > 0 else -1.0
        cx, cy = door.center
        nx_, ny_ = door.normal
        point = (cx + sign * nx_, cy + sign * ny_)
        for step in (self.params.setback, 1.4, 1.3, 1.2, 1.1):
            candidate = (cx + sign * step * nx_, cy + sign * step * ny_)
            if (self.graph.raster.clearance_at(candidate) >= self.params.goal_clearance
                    and self.graph.region_at(candidate, reach=0.0) == region):  # fmt: skip
                point = candidate
                break
        return (round(point[0], 3), round(point[1], 3))

    def _side(self, door: GraphDoor, region: str) -> float:
        """+1 when ``region`` lies on the side the door's normal points to, else -1."""
        cx, cy = door.center
        ahead = self.graph.region_at((cx + 0.8 * door.normal[0], cy + 0.8 * door.normal[1]))
        return 1.0 if ahead == region else -1.0

    def _legs(self, start: Point, region: str, doors: list[GraphDoor],
              goal: Point) -> tuple[list[Leg], dict[str, Point], list[str]]:  # fmt: skip
        legs: list[Leg] = []
        nodes: dict[str, Point] = {}
        regions = [region]
        here = inside = start
        for door in doors:
            corridor = self.graph.corridors.get(region) if self.graph.regions[region].kind == "corridor" else None
            if corridor is not None:
                if not legs:
                    legs.append(Leg(kind="turn"))
                legs += self._along(corridor, here, door.center, door=door.name)
                legs.append(Leg(kind="turn"))
            else:
                name = f"before-{door.name}"
                nodes[name] = self._before(door, region)
                legs.append(Leg(kind="move_in_room", node=name, **self._room_leg(region, inside, nodes[name])))
            legs.append(Leg(kind="doorway_passing", door=door.name, **DOOR_LEG))
            region = next(r for r in door.regions if r != region)
            regions.append(region)
            here = door.center
            inside = self._before(door, region)  # where the next room leg is judged narrow from
            if self.graph.regions[region].kind == "corridor":
                legs.append(Leg(kind="turn"))
        goal_name = self.goal.node
        if goal_name is None:  # a room or a point: a node of its own, named apart from the world's
            goal_name = next(name for name in ("goal", "planned-goal", "planned-goal-2")
                             if name not in self.graph.nodes)  # fmt: skip
            nodes[goal_name] = (round(goal[0], 3), round(goal[1], 3))
        if self.graph.regions[region].kind == "corridor":
            if not legs:
                legs.append(Leg(kind="turn"))
            legs += self._along(self.graph.corridors[region], here, goal, node=goal_name)
        else:
            park = self._park(goal)
            room_leg = self._room_leg(region, inside, goal)
            if park:
                room_leg.pop("params")
            legs.append(Leg(kind="move_in_room", node=goal_name, **room_leg, **park))
        if self.goal.theta_deg is not None:
            legs.append(Leg(kind="turn", heading_deg=self.goal.theta_deg))
        return _without_double_turns(legs), nodes, regions

    def _along(self, corridor, here: Point, there: Point, **end: str) -> list[Leg]:
        """A Follow Corridor leg from ``here`` to the level of ``there``; none when that is
        within ``level`` metres along the corridor."""
        a, b = corridor.centerline
        length = math.dist(a, b)
        ux, uy = (b[0] - a[0]) / length, (b[1] - a[1]) / length
        t_here = (here[0] - a[0]) * ux + (here[1] - a[1]) * uy
        foot = project_on_line(there, a, b)
        t_there = (foot[0] - a[0]) * ux + (foot[1] - a[1]) * uy
        if abs(t_there - t_here) < self.params.level:
            return []
        toward = "end" if t_there > t_here else "start"
        return [Leg(kind="follow_corridor", corridor=corridor.name, toward=toward, **end)]

    def _park(self, goal: Point) -> dict[str, Any]:
        if self.goal.park is None:
            return {}
        park = self.goal.park
        if park == "wall":
            park = self.graph.nearest_wall(goal)
            if park is None:
                raise PlanError(("goal", "park"), "no wall to park beside near the goal")
        elif park not in {wall.name for wall in self.graph.walls}:
            raise PlanError(("goal", "park"), f"no wall {park!r} to park beside (give a wall's "
                            "name, or 'wall' for the one nearest the goal)")  # fmt: skip
        return {"park": park, "park_gap": self.goal.park_gap}


def _without_double_turns(legs: list[Leg]) -> list[Leg]:
    """Two turns in a row with no target are one."""
    kept: list[Leg] = []
    for leg in legs:
        if kept and leg.kind == "turn" and kept[-1] == Leg(kind="turn"):
            kept[-1] = leg
        else:
            kept.append(leg)
    return kept
