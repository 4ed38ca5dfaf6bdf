"""The building graph and the planned route as Rerun entities (``world/graph/*``, ``world/route``)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import rerun as rr

if TYPE_CHECKING:
    from ateks.building.goals import GoalPlanner
    from ateks.building.graph import BuildingGraph

DOOR_COLOUR, CLOSED_COLOUR, ROUTE_COLOUR = [40, 160, 40], [200, 40, 40], [250, 120, 200]
#: Just above the floor, so the graph is not hidden in it.
Z = 0.02


def log_graph(stream: rr.RecordingStream, graph: BuildingGraph) -> None:
    """Regions at their most open points, doors as lines across their openings (red when
    closed), and an edge from each door to the regions it joins; static."""
    regions = list(graph.regions.values())
    stream.log("world/graph/regions", rr.Points3D(
        [(*r.centre, Z) for r in regions], labels=[f"{r.name} ({r.kind})" for r in regions],
        radii=0.1, colors=[[120, 90, 200]]), static=True)  # fmt: skip
    doors = list(graph.doors.values())
    if not doors:
        return
    across = []
    for door in doors:
        tx, ty = -door.normal[1] * door.width / 2, door.normal[0] * door.width / 2
        (cx, cy) = door.center
        across.append([(cx - tx, cy - ty, Z), (cx + tx, cy + ty, Z)])
    stream.log("world/graph/doors", rr.LineStrips3D(
        across, labels=[d.name for d in doors], radii=0.04,
        colors=[CLOSED_COLOUR if d.closed else DOOR_COLOUR for d in doors]), static=True)  # fmt: skip
    edges = [[(*door.center, Z), (*graph.regions[name].centre, Z)]
             for door in doors if door.regions for name in door.regions]  # fmt: skip
    stream.log("world/graph/edges", rr.LineStrips3D(edges, radii=0.015, colors=[[150, 150, 150]]),
               static=True)  # fmt: skip


def log_route(stream: rr.RecordingStream, planner: GoalPlanner, plan: dict) -> None:
    """One plan of ``planner.history``: a line from where it was made through its doors to the
    goal, and a text event naming its legs (or its error)."""
    if "error" in plan:
        stream.log("events", rr.TextLog(f"replan failed: {plan['error']}", level="WARN"))
        return
    points = [plan["from"], *(planner.graph.doors[name].center for name in plan["doors"]), plan["target"]]
    stream.log("world/route", rr.LineStrips3D([[(x, y, Z) for x, y in points]], radii=0.05,
                                              colors=[ROUTE_COLOUR]))  # fmt: skip
    closed = f", doors closed: {', '.join(plan['closed'])}" if plan["closed"] else ""
    kinds = " -> ".join(leg["kind"] for leg in plan["legs"])
    stream.log("events", rr.TextLog(f"planned {len(plan['legs'])} legs{closed}: {kinds}", level="INFO"))
