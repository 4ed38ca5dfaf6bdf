"""Random shop floors: rows of shelves with 1 m aisles, some of them dead ends, and display tables.

The footprint's test (``ateks.navigation.lattice``): the aisles are wide enough for the chair's 0.65 m but
too narrow to turn its 1.1 m in, so a mission into one must turn before it, and one that starts
facing an aisle's dead end must back out. The shelves are walls (the plan knows them, as an
imported map does); the display tables in the lobby are obstacles only the sensors see. The
mission is a goal (planned on the building graph): from the lobby deep into an aisle, out of one
into the lobby, or from one aisle to another. A mission the planner cannot plan for the chair's
footprint is drawn again.
"""

from __future__ import annotations

import math

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator

from ateks.generate.files import Generated, Range
from ateks.sim.world import WorldFile

#: [m] the least distance of a start or goal from a display table's centre (the plan knows no
#: tables): the chair (reaching 0.64 m from its centre) turns clear of the table's 0.57 m corners
TABLE_CLEAR = 1.4


class ShopParams(BaseModel):
    """What a shop floor is drawn from; every range is ``[low, high]``."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    aisle_width: Range = Field((1.0, 1.3), description="free width of an aisle [m]")
    shelf_depth: Range = Field((0.4, 0.8), description="shelf depth across the aisle [m]")
    shelf_length: Range = Field((3.0, 6.0), description="shelf length along the aisle [m]")
    shelves: tuple[int, int] = Field((4, 7), description="shelves in the row")
    lobby_depth: Range = Field((2.6, 3.6), description="open floor in front of the shelves [m]")
    dead_end_share: float = Field(0.5, ge=0, le=1, description="share of shelves against the back wall")
    back_aisle: Range = Field((1.1, 1.5), description="aisle behind free-standing shelves [m]")
    tables: tuple[int, int] = Field((0, 2), description="display tables in the lobby")
    attempts: int = Field(50, ge=1, description="missions drawn before giving up")
    time_limit: float = Field(240.0, gt=0, description="scenario time limit [s]")

    @model_validator(mode="after")
    def _ordered(self) -> ShopParams:
        for name in ("aisle_width", "shelf_depth", "shelf_length", "shelves", "lobby_depth",
                     "back_aisle", "tables"):  # fmt: skip
            low, high = getattr(self, name)
            if low > high:
                raise ValueError(f"{name}: low {low} above high {high}")
        return self


class NoShopMission(RuntimeError):
    """No mission drawn from the seed could be planned within ``attempts``."""


def _floor(rng: np.random.Generator, params: ShopParams, seed: int) -> tuple[dict, list, float, float]:
    """The world's data, its aisles as (x centre, y bottom, y top, width) and the lobby's bottom
    and top."""
    count = int(rng.integers(params.shelves[0], params.shelves[1] + 1))
    depths = [float(d) for d in rng.uniform(*params.shelf_depth, size=count)]
    widths = [float(w) for w in rng.uniform(*params.aisle_width, size=count + 1)]
    length = float(rng.uniform(*params.shelf_length))
    back = float(rng.uniform(*params.back_aisle))
    lobby = float(rng.uniform(*params.lobby_depth))
    dead = rng.random(count) < params.dead_end_share
    bottom = 0.1  # the back wall's face
    floor_top = bottom + back + length + lobby
    x = 0.1 + widths[0]
    walls, aisles = [], []
    for index in range(count):
        # A wall runs on half its thickness past its ends: the centre line stops short by that
        # much, so the shelf spans exactly [low, top].
        low = (bottom if dead[index] else bottom + back) + depths[index] / 2
        top = bottom + back + length - depths[index] / 2
        centre = round(x + depths[index] / 2, 3)
        walls.append({"name": f"shelf-{index}", "thickness": round(depths[index], 3),
                      "points": [[centre, round(low, 3)], [centre, round(top, 3)]]})  # fmt: skip
        x += depths[index]
        x += widths[index + 1]
    total = x + 0.1
    x = 0.1
    for index in range(count + 1):  # the aisle left of shelf ``index`` (the last: right of all)
        aisles.append((x + widths[index] / 2, bottom, bottom + back + length, widths[index]))
        x += widths[index] + (depths[index] if index < count else 0.0)
    world = {"name": f"shop-{seed}", "description": "",
             "walls": [{"name": "outer", "thickness": 0.2,
                        "points": [[0, 0], [round(total, 3), 0], [round(total, 3), round(floor_top + 0.1, 3)],
                                   [0, round(floor_top + 0.1, 3)], [0, 0]]}, *walls]}  # fmt: skip
    lobby_low = bottom + back + length
    tables = []
    for index in range(int(rng.integers(params.tables[0], params.tables[1] + 1))):
        centre = (float(rng.uniform(1.5, total - 1.5)), float(rng.uniform(lobby_low + 1.4, floor_top - 1.2)))
        if all(math.dist(centre, other["center"]) > 2.5 for other in tables):
            tables.append({"name": f"table-{index}", "center": [round(centre[0], 3), round(centre[1], 3)],
                           "size": [0.8, 0.8], "z": [0.0, 0.75]})  # fmt: skip
    if tables:
        world["boxes"] = tables
    return world, aisles, lobby_low, floor_top


def generate_shop(seed: int, params: ShopParams | None = None) -> Generated:
    """A shop floor and a goal mission through its aisles, drawn from ``seed``."""
    from ateks.building.goals import Goal, GoalPlanner, PlanError
    from ateks.building.graph import build_graph

    params = params or ShopParams()
    rng = np.random.default_rng(seed)
    world, aisles, lobby_low, lobby_top = _floor(rng, params, seed)
    graph, _ = build_graph(WorldFile.model_validate(world))
    total = world["walls"][0]["points"][1][0]
    for _ in range(params.attempts):
        kind = str(rng.choice(["into", "out of", "across"]))
        aisle = aisles[int(rng.integers(len(aisles)))]
        in_aisle = (round(aisle[0], 3), round(float(rng.uniform(aisle[1] + 0.9, aisle[1] + 2.0)), 3))
        in_lobby = (round(float(rng.uniform(1.2, total - 1.2)), 3),
                    round(float(rng.uniform(lobby_low + 1.0, lobby_top - 0.9)), 3))  # fmt: skip
        if kind == "into":
            start, goal, heading = in_lobby, in_aisle, float(rng.uniform(-180, 180))
        elif kind == "out of":
            start, goal, heading = in_aisle, in_lobby, -90.0  # facing the aisle's far end
        else:
            other = aisles[int(rng.integers(len(aisles)))]
            start, heading = in_aisle, float(rng.choice([90.0, -90.0]))
            goal = (round(other[0], 3), round(float(rng.uniform(other[1] + 0.9, other[2] - 0.5)), 3))
        if (math.dist(start, goal) < 3.0 or graph.raster.clearance_at(start) < 0.45
                or any(math.dist(point, table["center"]) < TABLE_CLEAR for point in (start, goal)
                       for table in world.get("boxes", []))):  # fmt: skip
            continue
        try:
            GoalPlanner(graph, Goal(x=goal[0], y=goal[1]), 0.65).plan(start)
        except PlanError:
            continue
        break
    else:
        raise NoShopMission(f"no mission from seed {seed} could be planned in {params.attempts} draws")
    narrowest = min(aisle[3] for aisle in aisles)
    world["description"] = (f"generated shop floor, seed {seed}: {len(aisles) - 1} shelves, aisles "
                            f"{narrowest:.2f}-{max(a[3] for a in aisles):.2f} m wide")  # fmt: skip
    world["nodes"] = {"start": list(start), "goal": list(goal)}
    scenario = {"name": f"shop-{seed}", "description": f"{kind} an aisle of a shop floor",
                "seed": seed, "start": {"node": "start", "theta_deg": round(heading, 1)},
                "time_limit": params.time_limit, "goal": {"node": "goal"}}  # fmt: skip
    return Generated(world, scenario, {"narrowest_aisle": round(narrowest, 3)})
