"""``ateks check`` and ``ateks behaviors``: validate the files users write, list the installed behaviors."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from ateks.cli.common import (
    EXIT_BAD_INPUT,
    app,
    err,
    out,
    report_problems,
    say,
    warn_broken_plugins,
)
from ateks.files.diagnostics import InputError
from ateks.files.resources import builtin


@app.command()
def check(
    files: Annotated[list[Path], typer.Argument(help="world, chart or scenario files")],
    list_events: Annotated[bool, typer.Option(
        "--list-events", help="also list each chart's events (a scenario's: its chart's)")] = False,
    as_json: Annotated[bool, typer.Option("--json", help="one JSON report on stdout")] = False,
):
    """Validate files; print `file:line:column: key.path: message` per problem, exit 2 if any."""
    import json

    from ateks.files.inputs import check_file

    warn_broken_plugins()
    problems: list = []
    report = []
    for path in map(builtin, files):
        try:
            kind = check_file(path)
            report.append({"file": str(path), "kind": kind, "ok": True, "problems": []})
            if not as_json:
                say(f"{path}: ok ({kind})")
            if list_events and kind in ("chart", "scenario") and not as_json:
                _print_events(path, kind)
        except InputError as error:
            problems.extend(error.diagnostics)
            report.append({"file": str(path), "kind": None, "ok": False, "problems": [
                {"file": d.file, "line": d.line, "column": d.column, "path": d.path,
                 "message": d.message} for d in error.diagnostics]})  # fmt: skip
    if as_json:
        out.print(json.dumps(report, indent=2), markup=False)
        if problems:
            raise typer.Exit(EXIT_BAD_INPUT)
    elif problems:
        report_problems(InputError(list(dict.fromkeys(problems))))  # a chart two files share: once


@app.command()
def behaviors(
    name: Annotated[str | None, typer.Argument(help="one behavior (default: all)")] = None,
    as_json: Annotated[bool, typer.Option("--json", help="machine-readable, on stdout")] = False,
):
    """List the installed behaviors: package, outcomes, parameters (type, default, bounds)."""
    import difflib
    import json

    from rich.table import Table

    from ateks.cli.catalog import catalog

    warn_broken_plugins()
    entries = catalog()
    if name is not None:
        entries = [entry for entry in entries if entry["name"] == name]
        if not entries:
            known = [entry["name"] for entry in catalog()]
            hint = difflib.get_close_matches(name, known, n=1)
            err.print(f"no behavior {name!r} is installed (installed: {', '.join(known)})"
                      + (f"; did you mean {hint[0]!r}?" if hint else ""), markup=False)  # fmt: skip
            raise typer.Exit(EXIT_BAD_INPUT)
    if as_json:
        out.print(json.dumps(entries, indent=2, default=str), markup=False)
        return
    for entry in entries:
        source = f" ({entry['package']} {entry['version']})" if entry["package"] else ""
        out.print(f"{entry['name']}{source}: {entry['description']}", markup=False)
        out.print(f"  outcomes: {', '.join(entry['outcomes']) or 'none'}; priority "
                  f"{entry['priority']}" + (f"; leg needs {', '.join(entry['leg_needs'])}"
                                            if entry["leg_needs"] else ""), markup=False)  # fmt: skip
        if entry["parameters"]:
            table = Table("parameter", "type", "default", "valid", "description", box=None,
                          pad_edge=False, padding=(0, 2, 0, 0))  # fmt: skip
            for item in entry["parameters"]:
                table.add_row(item["name"], item["type"], "required" if item["required"] else repr(item["default"]),
                              item["bounds"] or "any", item["description"])  # fmt: skip
            out.print(table)
        out.print()


def _print_events(path: Path, kind: str) -> None:
    from ateks.chart.loader import load_chart
    from ateks.cli.catalog import chart_events
    from ateks.scenario import load_scenario

    chart = load_chart(path) if kind == "chart" else load_scenario(path).chart
    titles = {"on": "outside events (a timeline, --event, Runner.send, emit:)",
              "outcomes": "outcomes (raised by behaviors; timeout and done by the chart)"}  # fmt: skip
    for section, events in chart_events(chart).items():
        out.print(f"  {titles[section]}:", markup=False)
        for event, routes in events.items():
            where = "; ".join(f"{source} -> {target}" for source, target in routes)
            out.print(f"    {event}: {where}", markup=False)
        if not events:
            out.print("    none", markup=False)
