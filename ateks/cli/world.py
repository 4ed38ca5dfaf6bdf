"""``ateks draw``, ``graph``, ``plan`` and ``figure``: pictures of a world, its building graph, a
scenario's planned route and one perception frame."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated

import typer

from ateks.cli.common import (
    EXIT_BAD_INPUT,
    VERBOSITY,
    app,
    err,
    out,
    read_document,
    report_problems,
    say,
)
from ateks.files.diagnostics import InputError
from ateks.files.resources import DEFAULT_WORLD


@app.command()
def draw(
    world: Annotated[Path, typer.Argument(help="world file")],
    output: Annotated[Path, typer.Option("-o", "--output", help="PNG to write")] = Path("map.png"),
):
    """Render a world map (obstacles coloured by height, doors, nodes) to a PNG."""
    from ateks.record.worldmap import save_world_figure
    from ateks.sim.world import check_world_document

    try:
        loaded = check_world_document(read_document(world, "world"))
    except InputError as error:
        report_problems(error)
    say(f"wrote {save_world_figure(loaded, output)}")


@app.command()
def graph(
    world: Annotated[Path, typer.Argument(help="world file")],
    annotations: Annotated[Path | None, typer.Option(help="annotations file (room and door names, "
                                                      "nodes, closed doors)")] = None,
    output: Annotated[Path, typer.Option("-o", "--output", help="PNG to write")] = Path("graph.png"),
    as_json: Annotated[bool, typer.Option("--json", help="the graph as JSON on stdout")] = False,
):
    """Derive the building graph of a world (rooms, corridors, doors, nodes), print it and draw it."""
    import json

    VERBOSITY["json"] = as_json
    from ateks.building.annotations import load_annotations
    from ateks.building.graph import build_graph
    from ateks.record.graph_figure import save_graph_figure
    from ateks.sim.world import check_world_document

    try:
        loaded = check_world_document(read_document(world, "world"))
        doc, notes = load_annotations(annotations) if annotations is not None else (None, None)
        built, found = build_graph(loaded, notes)
        if found:
            raise InputError([doc.diagnostic(loc, message) for loc, message in found])
    except InputError as error:
        report_problems(error)
    except ValueError as error:  # a world the graph cannot be built on (no walls)
        err.print(f"{world}: {error}", markup=False)
        raise typer.Exit(EXIT_BAD_INPUT) from None
    if as_json:
        out.print(json.dumps(built.summary(), indent=2), markup=False)
    else:
        for region in built.regions.values():
            say(f"{region.kind} {region.name}: {region.area:.1f} m^2, most open at "
                 f"({region.centre[0]:.2f}, {region.centre[1]:.2f})")
        for door in built.doors.values():
            joins = " - ".join(door.regions) if door.regions else "no two regions"
            how = "declared" if door.declared else "detected"
            say(f"door {door.name} ({how}{', closed' if door.closed else ''}): {door.width:.2f} m "
                 f"at ({door.center[0]:.2f}, {door.center[1]:.2f}), {joins}")
    say(f"wrote {save_graph_figure(loaded, built, output)}")


@app.command()
def plan(
    scenario: Annotated[Path, typer.Argument(help="scenario file with a goal: (or a mission:)")],
    output: Annotated[Path | None, typer.Option("-o", "--output", help="PNG of the route")] = None,
    as_json: Annotated[bool, typer.Option("--json", help="the plan as JSON on stdout")] = False,
):
    """Print the legs a scenario flies: planned on the building graph from its goal (drawn with
    -o), or its hand-written mission."""
    import json

    VERBOSITY["json"] = as_json
    from ateks.record.graph_figure import save_graph_figure
    from ateks.scenario import check_scenario_document

    try:
        loaded = check_scenario_document(read_document(scenario, "scenario"))
    except InputError as error:
        report_problems(error)
    legs = [leg.model_dump(mode="json", exclude_defaults=True) for leg in loaded.mission.legs]
    planner = loaded.planner
    if as_json:
        out.print(json.dumps(planner.history[0] if planner else {"legs": legs}, indent=2), markup=False)
    else:
        if planner is None:
            say(f"{loaded.spec.name}: a hand-written mission of {len(legs)} legs")
        else:
            route = " -> ".join(planner.last.regions)
            say(f"{loaded.spec.name}: {len(legs)} legs planned through {route}")
            for name, (x, y) in planner.last.nodes.items():
                say(f"  node {name}: [{x}, {y}]")
        out.print("mission:", markup=False)
        for leg in legs:
            out.print("  - " + json.dumps(leg).replace('"', ""), markup=False)
    if output is not None:
        if planner is None:
            err.print("-o draws a planned route: this scenario has no goal:", markup=False)
            raise typer.Exit(EXIT_BAD_INPUT)
        start = (loaded.start.x, loaded.start.y)
        say(f"wrote {save_graph_figure(loaded.world, planner.graph, output, planner.last, start)}")


@app.command()
def figure(
    kind: Annotated[str, typer.Argument(help="which figure: perception")],
    output: Annotated[Path, typer.Option("-o", "--output", help="PNG to write")],
    world: Annotated[Path, typer.Option(help="world file",
                                        show_default="the teknopark world")] = DEFAULT_WORLD,
    pose: Annotated[str, typer.Option(help="chair pose x,y,theta_deg")] = "12.0,9.4,55",
    goal: Annotated[str, typer.Option(help="goal x,y")] = "14.3,12.9",
):
    """Draw a documentation figure (perception: one frame's grid, sectors and forces)."""
    from ateks.geometry import Pose2D
    from ateks.record.perception_figure import save_perception_figure
    from ateks.sim.world import load_world

    if kind != "perception":
        err.print(f"unknown figure {kind!r}; known: perception", markup=False)
        raise typer.Exit(EXIT_BAD_INPUT)
    try:
        x, y, theta = (float(part) for part in pose.split(","))
        gx, gy = (float(part) for part in goal.split(","))
    except ValueError:
        err.print("--pose takes x,y,theta_deg and --goal takes x,y (numbers)", markup=False)
        raise typer.Exit(EXIT_BAD_INPUT) from None
    try:
        loaded = load_world(world)
    except InputError as error:
        report_problems(error)
    written = save_perception_figure(loaded, Pose2D(x, y, math.radians(theta)), (gx, gy), output)
    out.print(f"wrote {written}", markup=False)
