"""The ``ateks`` command."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console

from ateks.diagnostics import InputError
from ateks.resources import DEFAULT_WORLD

app = typer.Typer(no_args_is_help=True, add_completion=False, help=__doc__)
bench_app = typer.Typer(
    no_args_is_help=True, help="Print benchmark figures as `name: value` lines."
)
app.add_typer(bench_app, name="bench")
chart_app = typer.Typer(no_args_is_help=True, help="Work with chart files.")
app.add_typer(chart_app, name="chart")
err = Console(stderr=True, highlight=False, soft_wrap=True)
out = Console(highlight=False, soft_wrap=True)

EXIT_BAD_INPUT = 2


def _report(error: InputError) -> None:
    for diagnostic in error.diagnostics:
        err.print(str(diagnostic), markup=False)
    raise typer.Exit(EXIT_BAD_INPUT)


@app.command()
def check(files: Annotated[list[Path], typer.Argument(help="world, chart or scenario files")]):
    """Validate files; print `file:line:column: key.path: message` per problem, exit 2 if any."""
    from ateks.inputs import check_file

    problems: list = []
    for path in files:
        try:
            kind = check_file(path)
            out.print(f"{path}: ok ({kind})", markup=False)
        except InputError as error:
            problems.extend(error.diagnostics)
    if problems:
        _report(InputError(problems))


@app.command()
def draw(
    world: Annotated[Path, typer.Argument(help="world file")],
    output: Annotated[Path, typer.Option("-o", "--output", help="PNG to write")] = Path("map.png"),
):
    """Render a world map (obstacles coloured by height, doors, nodes) to a PNG."""
    from ateks.record.worldmap import save_world_figure
    from ateks.sim.world import load_world

    try:
        loaded = load_world(world)
    except InputError as error:
        _report(error)
    out.print(f"wrote {save_world_figure(loaded, output)}", markup=False)


@app.command()
def figure(
    kind: Annotated[str, typer.Argument(help="which figure: perception")],
    output: Annotated[Path, typer.Option("-o", "--output", help="PNG to write")],
    world: Annotated[Path, typer.Option(help="world file")] = DEFAULT_WORLD,
    pose: Annotated[str, typer.Option(help="chair pose x,y,theta_deg")] = "12.0,9.4,55",
    goal: Annotated[str, typer.Option(help="goal x,y")] = "14.3,12.9",
):
    """Draw a documentation figure (``perception``: one frame's grid, sectors and forces)."""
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
        _report(error)
    written = save_perception_figure(loaded, Pose2D(x, y, math.radians(theta)), (gx, gy), output)
    out.print(f"wrote {written}", markup=False)


@chart_app.command("diagram")
def chart_diagram(
    chart: Annotated[Path, typer.Argument(help="chart file")],
    format: Annotated[str, typer.Option("--format", help="mermaid or dot")] = "mermaid",
    output: Annotated[
        Path | None, typer.Option("-o", "--output", help="file (default stdout)")
    ] = None,
):
    """Print the chart as a Mermaid state diagram (or Graphviz DOT where pydot is installed)."""
    from ateks.chart.loader import load_chart

    try:
        loaded = load_chart(chart)
    except InputError as error:
        _report(error)
    machine = loaded.machine()
    if format == "mermaid":
        text = f"{machine:mermaid}"
    elif format == "dot":
        try:
            text = f"{machine:dot}"
        except ImportError:
            err.print("DOT output needs pydot: pip install pydot", markup=False)
            raise typer.Exit(EXIT_BAD_INPUT) from None
    else:
        err.print(f"unknown format {format!r}; use mermaid or dot", markup=False)
        raise typer.Exit(EXIT_BAD_INPUT)
    if output is None:
        out.print(text, markup=False)
    else:
        output.write_text(text + "\n")
        out.print(f"wrote {output}", markup=False)


@app.command()
def schema(
    output: Annotated[Path, typer.Option("-o", "--output", help="directory")] = Path("schemas"),
):
    """Write JSON Schemas of the chart, world and scenario files (for editor YAML support)."""
    from ateks.schemas import write_schemas

    for path in write_schemas(output):
        out.print(f"wrote {path}", markup=False)


def _print_figures(figures: dict[str, float]) -> None:
    for name, value in figures.items():
        out.print(f"{name}: {value:.4g}", markup=False)


@bench_app.command("sensors")
def bench_sensors(repeats: Annotated[int, typer.Option(min=5)] = 200):
    """Kinect 640x480 and 160x120, a sonar scan and a physics step, in the teknopark world."""
    from ateks.bench import bench_sensors as run

    _print_figures(run(repeats=repeats))


@bench_app.command("perception")
def bench_perception(repeats: Annotated[int, typer.Option(min=5)] = 100):
    """A full 640x480 frame through the pipeline, against the Table II oracle loop."""
    from ateks.bench import bench_perception as run

    _print_figures(run(repeats=repeats))


def main() -> None:
    app()
