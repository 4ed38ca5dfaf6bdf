"""People for generated worlds: corridor traffic on office floors, a crowd crossing a hall, and
walkers for ``ateks generate office --people N``.

Every walker is an ordinary ``people:`` entry of the scenario (docs/people.md), so a generated
world with people is flown, checked and edited like a hand-written one. Routes run through
points a person fits at (clear of walls and furniture by the walker's radius plus 0.1 m), through
doorways on their axis; a route between two such points may still pass furniture, which a
reactive walker walks round and one that does not react stops at.
"""

from __future__ import annotations

import math

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator

from ateks.generate.files import Generated, Range, scenario_data
from ateks.generate.office import OfficeParams, generate_office
from ateks.sim.obstacles import compile_obstacles
from ateks.sim.raycast import footprint_distance
from ateks.sim.world import WorldFile

Point = tuple[float, float]
RADIUS = 0.25
#: How far a walker's place in a room keeps from the chair's mission nodes (where it starts, the
#: point before its door, where it parks): someone who stands there, until their start time or
#: for good at their route's end, blocks the mission, or sets off into the chair beside them.
CHAIR_ROOM = 1.5
#: The pace the chair's time to a place is guessed at, for timing who steps out in front of it.
CHAIR_PACE = 0.4


class _Floor:
    """What a walker's route needs of an office floor: its corridor, its doors and room sides."""

    def __init__(self, generated: Generated):
        world = generated.world
        corridor = world["corridors"][0]
        (self.x0, self.mid), (self.x1, _) = corridor["centerline"]
        self.width = corridor["width"]
        self.doors = [(door["name"], tuple(door["center"]), 1 if door["center"][1] > self.mid else -1)
                      for door in world["doors"]]  # fmt: skip
        parsed = WorldFile.model_validate(world)
        self.obstacles = compile_obstacles(parsed)
        self.chair_places = [tuple(point) for point in world["nodes"].values()]

    def fits(self, point: Point) -> bool:
        """A person stands at ``point`` clear of every wall and obstacle."""
        return bool(footprint_distance(self.obstacles, np.arange(len(self.obstacles)),
                                       np.asarray(point, float)).min() >= RADIUS + 0.1)  # fmt: skip

    def lane(self, rng: np.random.Generator) -> float:
        """A walking line along the corridor, off its centre by up to a third of its width."""
        return self.mid + float(rng.uniform(-1, 1)) * self.width / 3

    def clear(self, point: Point) -> bool:
        """``point`` keeps ``CHAIR_ROOM`` from every mission node of the chair."""
        return all(math.dist(point, place) >= CHAIR_ROOM for place in self.chair_places)

    def walk(self, y: float, start_x: float, end_x: float) -> list[Point]:
        """A walk along lane ``y`` from ``start_x`` to ``end_x``, each end moved toward the
        other in quarter metres until it keeps clear of the chair's nodes: there a walker waits
        for its start time, and stands for good at the end of a walk it does not repeat. (Corridor
        traffic walks to and fro to the corridor's ends: it only turns there.)"""
        ends = []
        for x, other in ((start_x, end_x), (end_x, start_x)):
            step = math.copysign(0.25, other - x)
            while not self.clear((x, y)) and abs(other - x) > 1.0:
                x += step
            ends.append((x, y))
        return ends

    def room_point(self, rng: np.random.Generator, door: tuple[str, Point, int]) -> Point | None:
        """A place in the room behind ``door`` a person fits at, away from the chair's mission
        nodes, or None after 30 tries."""
        _, (x, y), side = door
        for _ in range(30):
            point = (x + float(rng.uniform(-1.2, 1.2)), y + side * float(rng.uniform(1.3, 3.0)))
            if self.fits(point) and self.clear(point):
                return point
        return None

    def through(self, door: tuple[str, Point, int], outward: bool) -> list[Point]:
        """The two points on a door's axis either side of it, room side first when ``outward``."""
        _, (x, y), side = door
        points = [(x, y + side * 0.8), (x, self.mid)]
        return points if outward else points[::-1]


def _person(name: str, route: list[Point], speed: float, start: float, **more) -> dict:
    return {"name": name, "route": [[round(x, 3), round(y, 3)] for x, y in route],
            "speed": round(speed, 2), "start_time": round(start, 1), **more}  # fmt: skip


def _chair_route(generated: Generated, floor: _Floor) -> tuple[float, float, float]:
    """Where the chair enters the corridor, where it leaves it, and when it enters (a guess)."""
    nodes = generated.world["nodes"]
    mission = generated.scenario["mission"]
    doors = {name: centre for name, centre, _ in floor.doors}
    first = doors[mission[1]["door"]]
    last = nodes["corridor-goal"]
    entering = math.dist(nodes["start"], nodes["before-door"]) / CHAIR_PACE + 12.0
    return first[0], last[0], entering


def corridor_walkers(generated: Generated, rng: np.random.Generator, oncoming: int, along: int) -> list[dict]:
    """People coming toward the chair along the corridor, people walking its way who pass its
    door about when it comes out, and one who steps out of a door on its way as it comes by; all
    walk their routes to and fro for the whole run (nobody stands in the corridor for good)."""
    floor = _Floor(generated)
    enter_x, leave_x, entering = _chair_route(generated, floor)
    heading = 1.0 if leave_x >= enter_x else -1.0
    near_end = floor.x0 if heading > 0 else floor.x1
    far_end = floor.x1 if heading > 0 else floor.x0
    people = []
    for index in range(oncoming):
        start = entering + float(rng.uniform(-15.0, 10.0))
        y = floor.lane(rng)
        people.append(_person(f"oncoming-{index + 1}", [(far_end, y), (near_end, y)],
                              float(rng.uniform(0.8, 1.4)), max(start, 0.0), loop=True))  # fmt: skip
    for index in range(along):
        y = floor.lane(rng)
        behind = enter_x - heading * float(rng.uniform(1.5, 4.0))
        behind = min(max(behind, min(floor.x0, floor.x1)), max(floor.x0, floor.x1))
        speed = float(rng.uniform(0.5, 1.0))
        passes = entering - abs(enter_x - behind) / speed + float(rng.uniform(-3.0, 3.0))
        people.append(_person(f"ahead-{index + 1}", [(behind, y), (far_end, y)], speed,
                              max(passes, 0.0), loop=True))  # fmt: skip
    on_the_way = [d for d in floor.doors if (d[1][0] - enter_x) * heading > 1.5
                  and (leave_x - d[1][0]) * heading > -0.5]  # fmt: skip
    if on_the_way:
        door = on_the_way[int(rng.integers(len(on_the_way)))]
        inside = floor.room_point(rng, door)
        if inside is not None:
            passes = entering + abs(door[1][0] - enter_x) / CHAIR_PACE
            walk = math.dist(inside, door[1]) + 1.0
            y = floor.lane(rng)
            route = [inside, *floor.through(door, outward=True), (door[1][0], y), (near_end, y)]
            people.append(_person("out-of-door", route, 1.1,
                                  max(passes - walk / 1.1 + float(rng.uniform(-4.0, 2.0)), 0.0),
                                  loop=True, reacts=bool(rng.random() < 0.5)))  # fmt: skip
    return people


def office_walkers(generated: Generated, rng: np.random.Generator, count: int) -> list[dict]:
    """``count`` people walking between rooms and along the corridor of an office floor, some of
    them to and fro for the whole run; one in five does not look where it goes."""
    floor = _Floor(generated)
    people = []
    for index in range(count):
        start = float(rng.uniform(0.0, 60.0))
        speed = float(rng.uniform(0.7, 1.4))
        reacts = bool(rng.random() >= 0.2)
        loop = bool(rng.random() < 0.3)
        a, b = (floor.doors[int(i)] for i in rng.choice(len(floor.doors), 2, replace=False))
        inside_a, inside_b = floor.room_point(rng, a), floor.room_point(rng, b)
        if inside_a is None or inside_b is None or rng.random() < 0.3:
            y = floor.lane(rng)
            ends = sorted((floor.x0, floor.x1), key=lambda _: rng.random())
            route = floor.walk(y, *ends)
        else:
            route = [inside_a, *floor.through(a, outward=True), *floor.through(b, outward=False), inside_b]
        people.append(_person(f"walker-{index + 1}", route, speed, start, loop=loop, reacts=reacts))
    return people


class OfficePeopleParams(OfficeParams):
    """An office floor (its options) and how many people walk about it."""

    people: int = Field(0, ge=0, le=100, description="people walking about the floor")


def generate_office_floor(seed: int, params: OfficePeopleParams | None = None) -> Generated:
    """``ateks generate office``: the office floor of ``seed``, with ``params.people`` walkers
    (drawn from their own stream, so the floor is the one without them)."""
    params = params or OfficePeopleParams()
    office = generate_office(seed, OfficeParams(**params.model_dump(exclude={"people"})))
    if not params.people:
        return office
    people = office_walkers(office, np.random.default_rng([seed, 31]), params.people)
    return Generated(office.world, {**office.scenario, "people": people},
                     {**office.stats, "people": len(people)})  # fmt: skip


class CorridorTrafficParams(OfficeParams):
    """An office floor (its options) and the traffic in its corridor."""

    oncoming: tuple[int, int] = Field((1, 3), description="people coming toward the chair")
    along: tuple[int, int] = Field((0, 2), description="people walking its way ahead of it")


def generate_corridor_traffic(seed: int, params: CorridorTrafficParams | None = None) -> Generated:
    """An office floor with people coming down the corridor toward the chair, people walking
    ahead of it, and someone stepping out of a door on its way."""
    params = params or CorridorTrafficParams()
    office = generate_office(seed, OfficeParams(**params.model_dump(exclude={"oncoming", "along"})))
    rng = np.random.default_rng([seed, 31])
    people = corridor_walkers(office, rng, int(rng.integers(params.oncoming[0], params.oncoming[1] + 1)),
                              int(rng.integers(params.along[0], params.along[1] + 1)))  # fmt: skip
    scenario = {**office.scenario, "name": f"corridor-traffic-{seed}",
                "description": f"{office.scenario['description']}, {len(people)} people in the corridor",
                "people": people}  # fmt: skip
    world = {**office.world, "name": f"corridor-traffic-{seed}"}
    return Generated(world, scenario, {**office.stats, "people": len(people)})


class CrowdParams(BaseModel):
    """A hall with doors in its long walls and people crossing it between them."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    length: Range = Field((10.0, 14.0), description="hall length, the chair's way across [m]")
    width: Range = Field((7.0, 10.0), description="hall width [m]")
    people: tuple[int, int] = Field((6, 12), description="people crossing")
    speed: Range = Field((0.8, 1.4), description="their walking speeds [m/s]")
    time_limit: float = Field(300.0, gt=0, description="scenario time limit [s]")

    @model_validator(mode="after")
    def _ordered(self) -> CrowdParams:
        for name in ("length", "width", "people", "speed"):
            low, high = getattr(self, name)
            if low > high:
                raise ValueError(f"{name}: low {low} above high {high}")
        return self


def generate_crowd(seed: int, params: CrowdParams | None = None) -> Generated:
    """A hall with three doors in each long wall; 6-12 reactive people walk to and fro between a
    door in one long wall and a door in the other, across the chair's way, while the chair
    crosses the hall from one end to the other."""
    params = params or CrowdParams()
    rng = np.random.default_rng(seed)
    length, width = float(rng.uniform(*params.length)), float(rng.uniform(*params.width))
    doors = []  # three on the south wall and three on the north, facing into the hall
    for wall, y, inward in ((0, 0.0, 1.0), (1, width, -1.0)):
        for share in (0.25, 0.5, 0.75):
            doors.append((wall, (length * share, y), (0.0, inward)))
    start = (1.2, width / 2 + float(rng.uniform(-1.0, 1.0)))
    goal = (length - 1.2, width / 2 + float(rng.uniform(-1.0, 1.0)))
    people = []
    for index in range(int(rng.integers(params.people[0], params.people[1] + 1))):
        a, b = rng.choice(len(doors), 2, replace=False)
        while doors[a][0] == doors[b][0]:
            b = int(rng.integers(len(doors)))
        (_, pa, na), (_, pb, nb) = doors[a], doors[b]
        route = [(pa[0] + na[0] * 0.6, pa[1] + na[1] * 0.6), (pb[0] + nb[0] * 0.6, pb[1] + nb[1] * 0.6)]
        people.append(_person(f"walker-{index + 1}", route, float(rng.uniform(*params.speed)),
                              float(rng.uniform(0.0, 10.0)), loop=True))  # fmt: skip
    world = {
        "name": f"crowd-{seed}",
        "description": f"generated hall, seed {seed}: {length:.1f} x {width:.1f} m, "
                       f"{len(people)} people crossing between its {len(doors)} doors",
        "walls": [{"name": "hall", "thickness": 0.2,
                   "points": [[0, 0], [length, 0], [length, width], [0, width], [0, 0]]}],
        "doors": [{"name": f"door-{i + 1}", "center": [round(p[0], 3), round(p[1], 3)], "width": 1.2}
                  for i, (_, p, _) in enumerate(doors)],
        "nodes": {"start": list(start), "goal": list(goal)},
    }  # fmt: skip
    heading = math.degrees(math.atan2(goal[1] - start[1], goal[0] - start[0]))
    scenario = {**scenario_data(f"crowd-{seed}", f"across a hall with {len(people)} people", seed,
                                heading, params.time_limit, [{"kind": "move_in_room", "node": "goal"}]),
                "people": people}  # fmt: skip
    return Generated(world, scenario, {"people": len(people), "hall_length": round(length, 2)})
