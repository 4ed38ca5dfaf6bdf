"""``ateks generate office|clutter|shop``: generated worlds with their missions, as files."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from ateks.cli.common import EXIT_BAD_INPUT, err, generate_app, out, parse_pair


def _write_generated(generated, output: Path) -> None:
    world_path, scenario_path = generated.write(output)
    for path in (world_path, scenario_path):
        out.print(f"wrote {path}", markup=False)
    for key, value in generated.stats.items():
        out.print(f"{key}: {value}", markup=False)


#: The office floor's options, for ``generate office`` and ``generate corridor-traffic``.
DoorWidths = Annotated[str, typer.Option("--door-width", help="door widths LOW,HIGH [m]")]
CorridorWidths = Annotated[str, typer.Option("--corridor-width", help="corridor widths LOW,HIGH [m]")]


def _floor_options(params: type, door_width: str, corridor_width: str, **more):
    """An office floor's parameters from the flags, or exit 2 saying what is wrong."""
    from pydantic import ValidationError

    try:
        return params(door_width=parse_pair(door_width, "--door-width"),
                      corridor_width=parse_pair(corridor_width, "--corridor-width"), **more)  # fmt: skip
    except ValidationError as exc:
        err.print(f"bad generator options: {exc.errors()[0]['msg']}", markup=False)
        raise typer.Exit(EXIT_BAD_INPUT) from None


@generate_app.command("office")
def generate_office_cmd(
    seed: Annotated[int, typer.Option(min=0, help="seed of the floor and its mission")] = 0,
    output: Annotated[Path, typer.Option("-o", "--output", help="folder to write")] = Path("office"),
    door_width: DoorWidths = "0.80,1.0",
    corridor_width: CorridorWidths = "1.8,2.4",
    people: Annotated[int, typer.Option("--people", min=0, max=100,
                                        help="people walking about the floor")] = 0,  # fmt: skip
):
    """An office floor (corridor, rooms both sides, furniture) and a two-room mission."""
    from ateks.generate.traffic import OfficePeopleParams, generate_office_floor

    params = _floor_options(OfficePeopleParams, door_width, corridor_width, people=people)
    _write_generated(generate_office_floor(seed, params), output)


@generate_app.command("clutter")
def generate_clutter_cmd(
    seed: Annotated[int, typer.Option(min=0, help="seed of the room and its mission")] = 0,
    output: Annotated[Path, typer.Option("-o", "--output", help="folder to write")] = Path("clutter"),
    density: Annotated[float, typer.Option(min=0, help="obstacles per m^2")] = 0.15,
    min_side_margin: Annotated[
        float, typer.Option("--min-side-margin", help="least free width per side on the best route [m]")
    ] = 0.2,
):
    """A cluttered room (cylinders, boxes) with a 15 m move_in_room leg; the narrowest gap of its
    best route is printed and written into the files."""
    from ateks.generate import ClutterParams, NotPassable, generate_clutter

    try:
        generated = generate_clutter(seed, ClutterParams(density=density, min_side_margin=min_side_margin))
    except NotPassable as exc:
        err.print(str(exc), markup=False)
        raise typer.Exit(EXIT_BAD_INPUT) from None
    _write_generated(generated, output)


@generate_app.command("shop")
def generate_shop_cmd(
    seed: Annotated[int, typer.Option(min=0, help="seed of the shop floor and its mission")] = 0,
    output: Annotated[Path, typer.Option("-o", "--output", help="folder to write")] = Path("shop"),
):
    """A shop floor (rows of shelves with 1.0-1.3 m aisles, some dead ends, display tables) with
    a goal mission into, out of or between its aisles."""
    from ateks.generate import NoShopMission, generate_shop

    try:
        generated = generate_shop(seed)
    except NoShopMission as exc:
        err.print(str(exc), markup=False)
        raise typer.Exit(EXIT_BAD_INPUT) from None
    _write_generated(generated, output)


@generate_app.command("corridor-traffic")
def generate_corridor_traffic_cmd(
    seed: Annotated[int, typer.Option(min=0, help="seed of the floor, its mission and its people")] = 0,
    output: Annotated[Path, typer.Option("-o", "--output", help="folder to write")] = Path("corridor-traffic"),
    door_width: DoorWidths = "0.80,1.0",
    corridor_width: CorridorWidths = "1.8,2.4",
):
    """An office floor whose corridor has traffic: people coming toward the chair, people walking
    its way ahead of it, someone stepping out of a door on its way (docs/people.md)."""
    from ateks.generate.traffic import CorridorTrafficParams, generate_corridor_traffic

    params = _floor_options(CorridorTrafficParams, door_width, corridor_width)
    _write_generated(generate_corridor_traffic(seed, params), output)


@generate_app.command("crowd")
def generate_crowd_cmd(
    seed: Annotated[int, typer.Option(min=0, help="seed of the hall, its mission and its people")] = 0,
    output: Annotated[Path, typer.Option("-o", "--output", help="folder to write")] = Path("crowd"),
):
    """A hall with 6-12 reactive people crossing between the doors of its long walls while the
    chair crosses it end to end (docs/people.md)."""
    from ateks.generate.traffic import generate_crowd

    _write_generated(generate_crowd(seed), output)
