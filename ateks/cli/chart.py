"""``ateks chart diagram|export`` and ``ateks schema``: a chart in other formats, JSON Schemas for editors."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Annotated

import typer

from ateks.cli.common import (
    EXIT_BAD_INPUT,
    app,
    chart_app,
    err,
    out,
    read_document,
    report_problems,
    say,
)
from ateks.files.diagnostics import InputError


@chart_app.command("diagram")
def chart_diagram(
    chart: Annotated[Path, typer.Argument(help="chart file")],
    format: Annotated[str, typer.Option("--format", help="mermaid or dot")] = "mermaid",
    output: Annotated[
        Path | None, typer.Option("-o", "--output", help="file (default stdout)")
    ] = None,
):
    """Print the chart as a Mermaid state diagram or as Graphviz DOT (render it with `dot -Tpng`)."""
    from ateks.chart.diagram import FORMATS, render

    _write_chart_as(chart, format, FORMATS, output, render)


@chart_app.command("export")
def chart_export(
    chart: Annotated[Path, typer.Argument(help="chart file")],
    format: Annotated[str, typer.Option("--format", help="scxml")] = "scxml",
    output: Annotated[
        Path | None, typer.Option("-o", "--output", help="file (default stdout)")
    ] = None,
):
    """Write the chart as W3C SCXML, for other statechart tools (docs/charts.md, SCXML)."""
    from ateks.chart.scxml import export_scxml

    _write_chart_as(chart, format, ("scxml",), output, lambda loaded, _: export_scxml(loaded))


def _write_chart_as(chart: Path, fmt: str, formats: tuple[str, ...], output: Path | None,
                    make: Callable) -> None:  # fmt: skip
    """Load a chart and write ``make(chart, fmt)`` to ``output`` (stdout without one)."""
    from ateks.chart.loader import check_chart_document

    if fmt not in formats:
        err.print(f"unknown format {fmt!r}; use {' or '.join(formats)}", markup=False)
        raise typer.Exit(EXIT_BAD_INPUT)
    try:
        loaded = check_chart_document(read_document(chart, "chart"))
    except InputError as error:
        report_problems(error)
    text = make(loaded, fmt)
    if output is None:
        out.print(text, markup=False, end="")
    else:
        output.write_text(text)
        say(f"wrote {output}")


@app.command()
def schema(
    output: Annotated[Path, typer.Option("-o", "--output", help="directory")] = Path("schemas"),
):
    """Write JSON Schemas of the chart, world and scenario files (for editor YAML support)."""
    from ateks.files.schemas import write_schemas

    for path in write_schemas(output):
        out.print(f"wrote {path}", markup=False)
