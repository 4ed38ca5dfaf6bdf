"""Episodes of one leg kind: a generated world, one of its mission's legs of that kind, and a start
pose where the legs before it would have left the chair, jittered so a policy learns to recover.

- a door leg starts before the door's near control point (the side the mission comes from),
  up to ``DOOR_BACK`` behind it and ``DOOR_SIDE`` off the axis, heading within ``DOOR_HEADING`` of
  the axis;
- a corridor leg starts on the corridor's centre line where the mission's previous door let it
  out, up to ``CORRIDOR_SIDE`` off it, heading within ``CORRIDOR_HEADING`` along it;
- a room leg starts at the previous door's far control point (or the mission's start), heading
  within ``ROOM_HEADING`` of its goal.

Each start keeps the footprint ``START_CLEARANCE`` clear of everything, where one of
``START_DRAWS`` draws does (else the clearest of them).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from ateks.generate.families import generate_world
from ateks.generate.files import Generated
from ateks.geometry import Pose2D, footprint_outline
from ateks.mission import Leg, corridor_end, door_control_points, project_on_line
from ateks.perception import PerceptionParams
from ateks.plan import BuildingPlan
from ateks.sim.obstacles import compile_obstacles
from ateks.sim.raycast import footprint_distance
from ateks.sim.world import WorldFile

DOOR_BACK, DOOR_SIDE, DOOR_HEADING = 1.0, 0.35, math.radians(60)
CORRIDOR_SIDE, CORRIDOR_HEADING = 0.3, math.radians(20)
ROOM_HEADING = math.radians(45)
#: The least gap from the start footprint to anything [m], and how many starts are drawn for it.
START_CLEARANCE, START_DRAWS = 0.15, 50


@dataclass(frozen=True)
class Episode:
    """A world and a one-leg scenario (``generated``: ``Generated.write`` writes both), and where
    they came from: the generated world and mission (``source``), its seed, the leg's index."""

    generated: Generated
    source: Generated
    world_seed: int
    leg_index: int


def draw_episode(kind: str, family: str, options: tuple[str, ...], rng: np.random.Generator,
                 time_limit: float, world_seed: int | None = None) -> Episode:  # fmt: skip
    """An episode of ``kind`` from a world of ``family`` drawn by ``rng`` (world ``world_seed``
    when given); RuntimeError when 20 worlds in a row (or that one) have no leg of that kind."""
    for _ in range(20 if world_seed is None else 1):
        seed = int(rng.integers(0, 2**31 - 1)) if world_seed is None else world_seed
        source = generate_world(family, seed, options)
        indices = [i for i, leg in enumerate(source.scenario["mission"]) if leg["kind"] == kind]
        if indices:
            return with_start(Episode(source, source, seed, int(rng.choice(indices))), kind, rng, time_limit)
    worlds = f"20 {family} worlds in a row have" if world_seed is None else f"{family} world {world_seed} has"
    raise RuntimeError(f"{worlds} no {kind} leg")


def with_start(episode: Episode, kind: str, rng: np.random.Generator, time_limit: float) -> Episode:
    """``episode``'s world and leg, from a start drawn afresh by ``rng`` with the footprint at
    least ``START_CLEARANCE`` from everything (the nearest such draw of ``START_DRAWS``)."""
    source, index = episode.source, episode.leg_index
    legs = [Leg.model_validate(leg) for leg in source.scenario["mission"]]
    world = WorldFile.model_validate(source.world)
    plan, obstacles = BuildingPlan.from_world(world), compile_obstacles(world)
    outline = footprint_outline(PerceptionParams().footprint_length, PerceptionParams().footprint_width)
    best, best_gap = None, -math.inf
    for _ in range(START_DRAWS):
        start = _start(kind, legs, index, plan, source.scenario["start"], rng)
        gap = float(footprint_distance(obstacles, np.arange(len(obstacles)), Pose2D(*start).to_parent(outline)).min())
        if gap > best_gap:
            best, best_gap = start, gap
        if gap >= START_CLEARANCE:
            break
    start = best
    scenario = {**source.scenario, "name": f"{source.scenario['name']}-{kind}-{index}",
                "start": {"x": round(start[0], 4), "y": round(start[1], 4),
                          "theta_deg": round(math.degrees(start[2]), 3)},
                "mission": [source.scenario["mission"][index]], "time_limit": time_limit}  # fmt: skip
    return replace(episode, generated=Generated(source.world, scenario, source.stats))


def _start(kind: str, legs: list[Leg], index: int, plan: BuildingPlan, start: dict,
           rng: np.random.Generator) -> tuple[float, float, float]:  # fmt: skip
    """The jittered start pose (x, y, theta) of leg ``index``."""
    leg = legs[index]
    came_from = _reached_before(legs, index, plan, start)
    if kind == "doorway_passing":
        near, far = (np.array(p) for p in door_control_points(plan, leg.door, came_from))
        axis = (far - near) / np.linalg.norm(far - near)
        across = np.array([-axis[1], axis[0]])
        point = near - rng.uniform(0.0, DOOR_BACK) * axis + rng.uniform(-DOOR_SIDE, DOOR_SIDE) * across
        return float(point[0]), float(point[1]), math.atan2(axis[1], axis[0]) + rng.uniform(-DOOR_HEADING, DOOR_HEADING)
    if kind == "follow_corridor":
        a, b = corridor_end(plan, leg)
        foot = np.array(project_on_line(came_from, a, b))
        axis = (np.array(b) - np.array(a)) / math.dist(a, b)
        point = foot + rng.uniform(-CORRIDOR_SIDE, CORRIDOR_SIDE) * np.array([-axis[1], axis[0]])
        return float(point[0]), float(point[1]), math.atan2(axis[1], axis[0]) + rng.uniform(-CORRIDOR_HEADING, CORRIDOR_HEADING)
    goal = plan.nodes[leg.node]
    heading = math.atan2(goal[1] - came_from[1], goal[0] - came_from[0])
    return came_from[0], came_from[1], heading + rng.uniform(-ROOM_HEADING, ROOM_HEADING)


def _reached_before(legs: list[Leg], index: int, plan: BuildingPlan, start: dict) -> tuple[float, float]:
    """Where the legs before ``index`` leave the chair: the node of a room leg, the end of a
    corridor leg, the far control point of a door leg (turns stay where they are)."""
    here = plan.nodes[start["node"]] if "node" in start else (start["x"], start["y"])
    for leg in legs[:index]:
        if leg.kind == "move_in_room" and leg.node is not None:
            here = plan.nodes[leg.node]
        elif leg.kind == "follow_corridor" and leg.corridor is not None:
            here = corridor_end(plan, leg)[1]
        elif leg.kind == "doorway_passing" and leg.door is not None:
            here = door_control_points(plan, leg.door, here)[1]
    return float(here[0]), float(here[1])
