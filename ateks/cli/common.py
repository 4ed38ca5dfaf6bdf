"""What every ``ateks`` command shares: the command groups, the consoles, how much to say, and
how a bad input ends a command (its problems on stderr, exit 2)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console

from ateks.files.diagnostics import InputError
from ateks.files.resources import builtin

app = typer.Typer(
    no_args_is_help=True, context_settings={"help_option_names": ["-h", "--help"]},
    help="ATEKS: wheelchair navigation on declarative state charts, in a 2.5D simulator.",
)
bench_app = typer.Typer(
    no_args_is_help=True, help="Print benchmark figures as `name: value` lines (or --json)."
)
app.add_typer(bench_app, name="bench")
chart_app = typer.Typer(no_args_is_help=True, help="Work with chart files.")
app.add_typer(chart_app, name="chart")
generate_app = typer.Typer(no_args_is_help=True, help="Generate worlds with a mission, as world + scenario files.")
app.add_typer(generate_app, name="generate")
import_app = typer.Typer(no_args_is_help=True, help="Turn maps made elsewhere into world files.")
app.add_typer(import_app, name="import")
err = Console(stderr=True, highlight=False, soft_wrap=True, emoji=False)
out = Console(highlight=False, soft_wrap=True, emoji=False)

EXIT_BAD_INPUT = 2
#: How much the commands say: -1 quiet (problems only), 0 normal, 1 verbose (each chart event too).
VERBOSITY = {"level": 0, "json": False}


def _print_version(wanted: bool) -> None:
    if wanted:
        from importlib.metadata import version

        out.print(f"ateks {version('ateks')}", markup=False)
        raise typer.Exit()


@app.callback()
def main(
    version: Annotated[bool, typer.Option("--version", callback=_print_version, is_eager=True,
                                          help="Print the installed version and exit.")] = False,  # fmt: skip
    quiet: Annotated[bool, typer.Option("--quiet", "-q", help="Say only what went wrong.")] = False,
    verbose: Annotated[bool, typer.Option("--verbose", "-v",
                                          help="Say more (a run: each chart event).")] = False,  # fmt: skip
) -> None:
    """ATEKS: wheelchair navigation on declarative state charts, in a 2.5D simulator."""
    VERBOSITY.update(level=-1 if quiet else 1 if verbose else 0, json=False)


def say(text: str) -> None:
    """A line of information on stdout, unless --quiet (or stdout carries JSON)."""
    if VERBOSITY["level"] >= 0:
        (err if VERBOSITY["json"] else out).print(text, markup=False)


def read_document(path: Path, wanted: str | tuple[str, ...]):
    """Read ``path`` once, within the bounds of the kind wanted; exit 2 when it cannot be read,
    or when it is another kind of file, naming that kind (a scenario: and the file it names)."""
    from ateks.files.inputs import kind_of
    from ateks.files.yamlsource import WORLD_MAX_BYTES, WORLD_MAX_VALUES, load_yaml

    wanted = (wanted,) if isinstance(wanted, str) else wanted
    path = builtin(path)
    try:
        doc = load_yaml(path, **({"max_bytes": WORLD_MAX_BYTES, "max_values": WORLD_MAX_VALUES}
                                 if wanted == ("world",) else {}))  # fmt: skip
    except InputError as common:  # too big for the kind wanted: perhaps a world given by mistake
        try:
            doc = load_yaml(path, max_bytes=WORLD_MAX_BYTES, max_values=WORLD_MAX_VALUES)
        except InputError:
            report_problems(common)
        if kind_of(doc) != "world":
            report_problems(common)
    kind = kind_of(doc)
    if kind is not None and kind not in wanted:
        hint = ""
        if kind == "scenario" and isinstance(doc.data, dict) and wanted[0] in ("chart", "world"):
            hint = f"; its {wanted[0]} is {doc.data.get(wanted[0])!r}"
        err.print(f"{path}: this is a {kind} file, not a {wanted[0]}{hint}", markup=False)
        raise typer.Exit(EXIT_BAD_INPUT)
    return doc


def warn_broken_plugins() -> None:
    """A plugin that does not load is a warning for every command and an error only for a chart
    that uses it (``ateks check`` locates that at the state's ``behavior:`` line)."""
    from ateks.behavior import broken_plugins

    for message in broken_plugins().values():
        err.print(f"warning: {message}", markup=False)


def report_problems(error: InputError) -> None:
    for diagnostic in error.diagnostics:
        err.print(str(diagnostic), markup=False)
    raise typer.Exit(EXIT_BAD_INPUT)


def parse_resolution(text: str | None) -> tuple[int, int] | None:
    if text is None:
        return None
    try:
        width, height = (int(part) for part in text.lower().split("x"))
    except ValueError:
        err.print(f"--kinect takes WIDTHxHEIGHT, e.g. 160x120; got {text!r}", markup=False)
        raise typer.Exit(EXIT_BAD_INPUT) from None
    return width, height


def parse_fault_option(text: str):
    """``kinect_blackout:at=10,duration=5`` as a fault (ateks.faults), or exit 2 saying why."""
    from ateks.faults import parse_fault

    try:
        return parse_fault(text)
    except ValueError as exc:
        err.print(f"--fault {exc}", markup=False)
        raise typer.Exit(EXIT_BAD_INPUT) from None


def parse_pair(text: str | None, option: str) -> tuple[float, float] | None:
    if text is None:
        return None
    try:
        low, high = (float(part) for part in text.split(","))
    except ValueError:
        err.print(f"{option} takes LOW,HIGH, e.g. 0.80,1.0; got {text!r}", markup=False)
        raise typer.Exit(EXIT_BAD_INPUT) from None
    if not 0 < low <= high:
        err.print(f"{option} needs 0 < LOW <= HIGH; got {text!r}", markup=False)
        raise typer.Exit(EXIT_BAD_INPUT)
    return low, high


def print_figures(figures: dict[str, float | str]) -> None:
    """``name: value`` lines, or with ``ateks bench --json`` one JSON object."""
    if VERBOSITY["json"]:
        import json

        out.print(json.dumps(figures, indent=2), markup=False)
        return
    for name, value in figures.items():
        whole = isinstance(value, (int, str)) and not isinstance(value, bool)
        text = str(value) if whole else f"{value:.4g}"
        out.print(f"{name}: {text}", markup=False)


def check_new_bag(path: Path) -> None:
    """A bag is written into a new folder, with rosbags installed; else exit 2 saying so."""
    import importlib.util

    if importlib.util.find_spec("rosbags") is None:
        err.print("ROS 2 bags need the rosbags package: pip install 'ateks[ros]'", markup=False)
        raise typer.Exit(EXIT_BAD_INPUT)
    if path.exists():
        err.print(f"{path} exists: a bag is written into a new folder (rosbag2 never appends)",
                  markup=False)  # fmt: skip
        raise typer.Exit(EXIT_BAD_INPUT)
