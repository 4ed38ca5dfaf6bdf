"""Random office floors: a corridor with rooms on both sides, and a mission between two rooms.

The mission is in the idiom of the paper's Scenario 1: move in the start room to a node before its
door, pass the door, turn, follow the corridor to the goal door, turn, pass it, move in the goal
room to the goal node. Doors may sit anywhere along their room's corridor wall, right up to a
partition or the corridor's end wall; furniture keeps ``furniture_clearance`` from the route.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator

from ateks.generate.files import Generated, Range, scenario_data
from ateks.geometry import segment_distance

Point = tuple[float, float]
OUTER, INNER = 0.2, 0.1


class OfficeParams(BaseModel):
    """What an office floor is drawn from; every range is ``[low, high]``."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    corridor_width: Range = Field((1.8, 2.4), description="corridor width [m]")
    door_width: Range = Field((0.80, 1.0), description="door width [m]")
    room_width: Range = Field((3.5, 6.0), description="room width along the corridor [m]")
    room_depth: Range = Field((4.5, 6.0), description="room depth away from the corridor [m]")
    rooms_per_side: tuple[int, int] = Field((2, 4), description="rooms on each side")
    furniture_per_room: tuple[int, int] = Field((1, 4), description="tables and boxes per room")
    furniture_clearance: float = Field(1.0, ge=0, description="furniture to route distance [m]")
    door_setback: float = Field(1.5, gt=0, description="room node before its door [m]")
    time_limit: float = Field(400.0, gt=0, description="scenario time limit [s]")

    @model_validator(mode="after")
    def _ordered(self) -> OfficeParams:
        for name in ("corridor_width", "door_width", "room_width", "room_depth",
                     "rooms_per_side", "furniture_per_room"):  # fmt: skip
            low, high = getattr(self, name)
            if low > high:
                raise ValueError(f"{name}: low {low} above high {high}")
        if self.door_width[1] + 2 * (INNER + 0.1) > self.room_width[0]:
            raise ValueError("door_width must leave room for the jambs inside room_width")
        return self


@dataclass(frozen=True)
class _Room:
    name: str
    side: int  # -1: south of the corridor, +1: north
    x0: float
    x1: float
    y0: float  # the wall on the corridor
    y1: float  # the far wall
    door_x: float
    door_width: float

    def inside(self, rng: np.random.Generator, margin: float) -> Point:
        low_y, high_y = sorted((self.y0, self.y1))
        return (float(rng.uniform(self.x0 + margin, self.x1 - margin)),
                float(rng.uniform(low_y + margin, high_y - margin)))  # fmt: skip


def _side_rooms(rng, params: OfficeParams, length: float, count: int, side: int,
                y0: float, depth: float, letter: str) -> list[_Room]:  # fmt: skip
    low = params.room_width[0]
    shares = rng.dirichlet(np.ones(count))
    widths = low + (length - low * count) * shares
    edges = np.concatenate(([0.0], np.cumsum(widths)))
    rooms = []
    for i in range(count):
        x0, x1 = float(edges[i]), float(edges[i + 1])
        width = float(rng.uniform(*params.door_width))
        lo = x0 + width / 2 + (OUTER if i == 0 else INNER) / 2 + 0.1
        hi = x1 - width / 2 - (OUTER if i == count - 1 else INNER) / 2 - 0.1
        rooms.append(_Room(f"{letter}{i + 1}", side, x0, x1, y0, y0 + side * depth,
                           float(rng.uniform(lo, hi)), width))  # fmt: skip
    return rooms


def _furniture(rng, room: _Room, route: list[tuple[Point, Point]], params: OfficeParams,
               placed: list[tuple[Point, float]], index: int) -> dict | None:  # fmt: skip
    """One table or box in ``room`` clear of the route, the walls and what is placed already."""
    for _ in range(40):
        table = rng.random() < 0.5
        size = ((float(rng.uniform(1.0, 1.8)), float(rng.uniform(0.6, 0.9))) if table
                else (float(rng.uniform(0.4, 0.9)), float(rng.uniform(0.4, 0.9))))  # fmt: skip
        yaw = float(rng.choice([0.0, 90.0]))
        half = max(size) / 2
        radius = math.hypot(*size) / 2
        low_y, high_y = sorted((room.y0, room.y1))
        if room.x1 - room.x0 < 2 * half + 0.6 or high_y - low_y < 2 * half + 0.6:
            return None
        centre = (float(rng.uniform(room.x0 + half + 0.3, room.x1 - half - 0.3)),
                  float(rng.uniform(low_y + half + 0.3, high_y - half - 0.3)))  # fmt: skip
        if any(segment_distance(centre, a, b) < radius + params.furniture_clearance
               for a, b in route):  # fmt: skip
            continue
        if any(math.dist(centre, c) < radius + r + 0.3 for c, r in placed):
            continue
        placed.append((centre, radius))
        name = f"{'table' if table else 'box'}-{room.name}-{index}"
        item = {"name": name, "center": list(centre), "size": list(size), "yaw_deg": yaw}
        if not table:
            item["z"] = [0.0, round(float(rng.uniform(0.5, 2.0)), 2)]
        return {"kind": "tables" if table else "boxes", "item": item}
    return None


def generate_office(seed: int, params: OfficeParams | None = None) -> Generated:
    """An office floor and a two-room mission drawn from ``seed``."""
    params = params or OfficeParams()
    rng = np.random.default_rng(seed)
    width = float(rng.uniform(*params.corridor_width))
    south_n, north_n = (int(rng.integers(params.rooms_per_side[0], params.rooms_per_side[1] + 1))
                        for _ in range(2))  # fmt: skip
    length = float(max(south_n, north_n) * rng.uniform(*params.room_width))
    south_depth, north_depth = (float(rng.uniform(*params.room_depth)) for _ in range(2))
    rooms = (_side_rooms(rng, params, length, south_n, -1, 0.0, south_depth, "s")
             + _side_rooms(rng, params, length, north_n, 1, width, north_depth, "n"))  # fmt: skip
    first, second = (rooms[int(i)] for i in rng.choice(len(rooms), size=2, replace=False))

    mid = width / 2
    start = first.inside(rng, 0.9)
    goal = second.inside(rng, 0.9)
    setback = min(params.door_setback, abs(first.y1 - first.y0) - 0.9)
    before = (first.door_x, first.y0 + first.side * setback)
    corridor_goal = (second.door_x, mid)
    nodes = {"start": start, "before-door": before, "corridor-goal": corridor_goal, "goal": goal}
    route = [(start, before), (before, (first.door_x, first.y0)),
             ((second.door_x, second.y0), goal)]  # fmt: skip

    walls = [
        {"name": "outer", "thickness": OUTER,
         "points": [[0, -south_depth], [length, -south_depth], [length, width + north_depth],
                    [0, width + north_depth], [0, -south_depth]]},
        {"name": "corridor-south", "points": [[0, 0], [length, 0]]},
        {"name": "corridor-north", "points": [[0, width], [length, width]]},
    ]  # fmt: skip
    for room in rooms:
        if room.x1 < length - 1e-6:
            walls.append({"name": f"wall-{room.name}", "points": [[room.x1, room.y0], [room.x1, room.y1]]})
    doors = [{"name": f"door-{r.name}", "center": [r.door_x, r.y0], "width": r.door_width}
             for r in rooms]  # fmt: skip
    furniture: dict[str, list] = {"tables": [], "boxes": []}
    for room in rooms:
        placed: list[tuple[Point, float]] = []
        door_keepout = [((room.door_x, room.y0), (room.door_x, room.y0 + room.side * 1.2))]
        for index in range(int(rng.integers(params.furniture_per_room[0],
                                            params.furniture_per_room[1] + 1))):  # fmt: skip
            made = _furniture(rng, room, route + door_keepout, params, placed, index)
            if made is not None:
                furniture[made["kind"]].append(made["item"])

    toward = "end" if second.door_x >= first.door_x else "start"
    mission: list[dict] = [
        {"kind": "move_in_room", "node": "before-door"},
        {"kind": "doorway_passing", "door": f"door-{first.name}"},
    ]
    if abs(second.door_x - first.door_x) > 1.5:
        mission += [{"kind": "turn"},
                    {"kind": "follow_corridor", "corridor": "main", "node": "corridor-goal",
                     "toward": toward}]  # fmt: skip
    mission += [
        {"kind": "turn"},
        {"kind": "doorway_passing", "door": f"door-{second.name}"},
        {"kind": "move_in_room", "node": "goal"},
    ]
    narrowest = min(r.door_width for r in (first, second))
    world = {
        "name": f"office-{seed}",
        "description": f"generated office floor, seed {seed}: corridor {width:.2f} m wide, "
                       f"{len(rooms)} rooms, doors on the route {first.door_width:.2f} and "
                       f"{second.door_width:.2f} m",
        "walls": walls,
        "doors": doors,
        **{k: v for k, v in furniture.items() if v},
        "corridors": [{"name": "main", "centerline": [[0.6, mid], [length - 0.6, mid]],
                       "width": width}],
        "nodes": {k: list(v) for k, v in nodes.items()},
    }  # fmt: skip
    heading = float(rng.uniform(-180.0, 180.0))
    scenario = scenario_data(f"office-{seed}", f"room {first.name} -> room {second.name}", seed,
                             heading, params.time_limit, mission)  # fmt: skip
    return Generated(world, scenario, {"narrowest_door": round(narrowest, 3),
                                       "corridor_width": round(width, 3)})  # fmt: skip
