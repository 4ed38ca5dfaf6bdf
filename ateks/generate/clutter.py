"""Random cluttered rooms in the style of the BARN benchmark, scaled for the wheelchair.

A walled room holds cylinders and boxes at a density you set; the mission is one move_in_room leg
from one end to the other. A room is kept only when its widest route leaves at least
``min_side_margin`` beside the chair's width all the way; the narrowest gap of that route is written
into the files (``narrowest_gap``, ``side_margin``), so a bench can sort results by difficulty.
"""

from __future__ import annotations

import math

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator

from ateks.generate.files import Generated, Range, scenario_data
from ateks.generate.route import clearance_map, widest_route
from ateks.sim.world import WorldFile


class ClutterParams(BaseModel):
    """What a cluttered room is drawn from; every range is ``[low, high]``."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    leg_length: float = Field(15.0, gt=2, description="start to goal distance [m]")
    room_width: Range = Field((5.0, 8.0), description="room width across the leg [m]")
    density: float = Field(0.15, ge=0, description="obstacles per square metre of the room")
    box_share: float = Field(0.3, ge=0, le=1, description="share of the obstacles that are boxes")
    cylinder_radius: Range = Field((0.11, 0.3), description="cylinder radius [m]")
    box_size: Range = Field((0.3, 0.8), description="box side [m]")
    height: Range = Field((0.5, 1.2), description="obstacle height [m]")
    keep_clear: float = Field(1.0, ge=0, description="free radius around start and goal [m]")
    chair_width: float = Field(0.65, gt=0, description="chair width the margin is measured from [m]")
    min_side_margin: float = Field(0.2, description="least free width beside the chair [m]")
    attempts: int = Field(200, ge=1, description="rooms drawn before giving up")
    time_limit: float = Field(150.0, gt=0, description="scenario time limit [s]")

    @model_validator(mode="after")
    def _ordered(self) -> ClutterParams:
        for name in ("room_width", "cylinder_radius", "box_size", "height"):
            low, high = getattr(self, name)
            if low > high:
                raise ValueError(f"{name}: low {low} above high {high}")
        return self


class NotPassable(RuntimeError):
    """No room drawn from the seed met ``min_side_margin`` within ``attempts``."""


def _draw(rng: np.random.Generator, params: ClutterParams, seed: int) -> dict:
    width = float(rng.uniform(*params.room_width))
    length = params.leg_length + 2.0
    start = (1.0, float(rng.uniform(1.0, width - 1.0)))
    goal_y = float(rng.uniform(1.0, width - 1.0))
    goal = (start[0] + math.sqrt(params.leg_length**2 - (goal_y - start[1]) ** 2), goal_y)
    count = int(round(params.density * length * width))
    cylinders, boxes = [], []
    for index in range(count):
        centre = (float(rng.uniform(0.2, length - 0.2)), float(rng.uniform(0.2, width - 0.2)))
        if min(math.dist(centre, start), math.dist(centre, goal)) < params.keep_clear + 0.4:
            continue
        top = round(float(rng.uniform(*params.height)), 2)
        if rng.random() < params.box_share:
            size = [float(rng.uniform(*params.box_size)) for _ in range(2)]
            boxes.append({"name": f"box-{index}", "center": list(centre), "size": size,
                          "yaw_deg": round(float(rng.uniform(0, 90)), 1), "z": [0.0, top]})  # fmt: skip
        else:
            cylinders.append({"name": f"cylinder-{index}", "center": list(centre),
                              "radius": float(rng.uniform(*params.cylinder_radius)),
                              "z": [0.0, top]})  # fmt: skip
    world = {
        "name": f"clutter-{seed}",
        "description": "",
        "walls": [{"name": "room", "thickness": 0.2,
                   "points": [[0, 0], [length, 0], [length, width], [0, width], [0, 0]]}],
        "nodes": {"start": list(start), "goal": list(goal)},
    }  # fmt: skip
    if cylinders:
        world["cylinders"] = cylinders
    if boxes:
        world["boxes"] = boxes
    return world


def generate_clutter(seed: int, params: ClutterParams | None = None) -> Generated:
    """A cluttered room and a one-leg mission across it, drawn from ``seed``."""
    params = params or ClutterParams()
    rng = np.random.default_rng(seed)
    for _ in range(params.attempts):
        world = _draw(rng, params, seed)
        parsed = WorldFile.model_validate(world)
        (x0, y0), (x1, y1) = world["walls"][0]["points"][0], world["walls"][0]["points"][2]
        clearance = clearance_map(parsed, (x0, y0), (x1, y1))
        bottleneck, _ = widest_route(clearance, world["nodes"]["start"], world["nodes"]["goal"])
        margin = bottleneck - params.chair_width / 2
        if margin >= params.min_side_margin:
            break
    else:
        raise NotPassable(f"no room from seed {seed} left {params.min_side_margin} m per side in "
                          f"{params.attempts} attempts; lower density or min_side_margin")  # fmt: skip
    gap = 2 * bottleneck
    obstacles = len(world.get("cylinders", [])) + len(world.get("boxes", []))
    world["description"] = (f"generated cluttered room, seed {seed}: {obstacles} obstacles, "
                            f"narrowest gap of the best route {gap:.2f} m ({margin:.2f} m per side)")  # fmt: skip
    start, goal = world["nodes"]["start"], world["nodes"]["goal"]
    heading = math.degrees(math.atan2(goal[1] - start[1], goal[0] - start[0]))
    scenario = scenario_data(f"clutter-{seed}", f"across a cluttered room: narrowest gap {gap:.2f} m",
                             seed, heading, params.time_limit,
                             [{"kind": "move_in_room", "node": "goal"}])  # fmt: skip
    return Generated(world, scenario, {"narrowest_gap": round(gap, 3),
                                       "side_margin": round(margin, 3)})  # fmt: skip
