"""The ``ateks`` command."""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console

from ateks.diagnostics import InputError
from ateks.interrupts import StopRequest, stop_on_signals
from ateks.resources import DEFAULT_WORLD, builtin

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


def _say(text: str) -> None:
    """A line of information on stdout, unless --quiet (or stdout carries JSON)."""
    if VERBOSITY["level"] >= 0:
        (err if VERBOSITY["json"] else out).print(text, markup=False)


def _document(path: Path, wanted: str | tuple[str, ...]):
    """Read ``path`` once, within the bounds of the kind wanted; exit 2 when it cannot be read,
    or when it is another kind of file, naming that kind (a scenario: and the file it names)."""
    from ateks.inputs import kind_of
    from ateks.yamlsource import WORLD_MAX_BYTES, WORLD_MAX_VALUES, load_yaml

    wanted = (wanted,) if isinstance(wanted, str) else wanted
    path = builtin(path)
    try:
        doc = load_yaml(path, **({"max_bytes": WORLD_MAX_BYTES, "max_values": WORLD_MAX_VALUES}
                                 if wanted == ("world",) else {}))  # fmt: skip
    except InputError as common:  # too big for the kind wanted: perhaps a world given by mistake
        try:
            doc = load_yaml(path, max_bytes=WORLD_MAX_BYTES, max_values=WORLD_MAX_VALUES)
        except InputError:
            _report(common)
        if kind_of(doc) != "world":
            _report(common)
    kind = kind_of(doc)
    if kind is not None and kind not in wanted:
        hint = ""
        if kind == "scenario" and isinstance(doc.data, dict) and wanted[0] in ("chart", "world"):
            hint = f"; its {wanted[0]} is {doc.data.get(wanted[0])!r}"
        err.print(f"{path}: this is a {kind} file, not a {wanted[0]}{hint}", markup=False)
        raise typer.Exit(EXIT_BAD_INPUT)
    return doc


def _warn_broken_plugins() -> None:
    """A plugin that does not load is a warning for every command and an error only for a chart
    that uses it (``ateks check`` locates that at the state's ``behavior:`` line)."""
    from ateks.behavior import broken_plugins

    for message in broken_plugins().values():
        err.print(f"warning: {message}", markup=False)


def _report(error: InputError) -> None:
    for diagnostic in error.diagnostics:
        err.print(str(diagnostic), markup=False)
    raise typer.Exit(EXIT_BAD_INPUT)


@app.command()
def check(
    files: Annotated[list[Path], typer.Argument(help="world, chart or scenario files")],
    list_events: Annotated[bool, typer.Option(
        "--list-events", help="also list each chart's events (a scenario's: its chart's)")] = False,
    as_json: Annotated[bool, typer.Option("--json", help="one JSON report on stdout")] = False,
):
    """Validate files; print `file:line:column: key.path: message` per problem, exit 2 if any."""
    import json

    from ateks.inputs import check_file

    _warn_broken_plugins()
    problems: list = []
    report = []
    for path in map(builtin, files):
        try:
            kind = check_file(path)
            report.append({"file": str(path), "kind": kind, "ok": True, "problems": []})
            if not as_json:
                _say(f"{path}: ok ({kind})")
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
        _report(InputError(list(dict.fromkeys(problems))))  # a chart two files share: once


@app.command()
def behaviors(
    name: Annotated[str | None, typer.Argument(help="one behavior (default: all)")] = None,
    as_json: Annotated[bool, typer.Option("--json", help="machine-readable, on stdout")] = False,
):
    """List the installed behaviors: package, outcomes, parameters (type, default, bounds)."""
    import difflib
    import json

    from rich.table import Table

    from ateks.catalog import catalog

    _warn_broken_plugins()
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
                table.add_row(item["name"], item["type"], repr(item["default"]),
                              item["bounds"] or "any", item["description"])  # fmt: skip
            out.print(table)
        out.print()


def _print_events(path: Path, kind: str) -> None:
    from ateks.catalog import chart_events
    from ateks.chart.loader import load_chart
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


def _resolution(text: str | None) -> tuple[int, int] | None:
    if text is None:
        return None
    try:
        width, height = (int(part) for part in text.lower().split("x"))
    except ValueError:
        err.print(f"--kinect takes WIDTHxHEIGHT, e.g. 160x120; got {text!r}", markup=False)
        raise typer.Exit(EXIT_BAD_INPUT) from None
    return width, height


@app.command()
def run(
    scenario: Annotated[Path, typer.Argument(help="scenario file, or a built-in one by short name: teknopark/scenario1")],
    rerun: Annotated[Path | None, typer.Option("--rerun", help="Rerun recording (.rrd)")] = None,
    plots: Annotated[Path | None, typer.Option("--plots", help="directory for the figures")] = None,
    json_file: Annotated[Path | None, typer.Option(
        "--json", help="metrics file; `-` writes the metrics to stdout (and nothing else)")] = None,
    seed: Annotated[
        int | None, typer.Option("--seed", help="overrides the scenario's seed")
    ] = None,
    kinect: Annotated[str | None, typer.Option("--kinect", help="Kinect resolution WxH")] = None,
    output: Annotated[Path, typer.Option("--out", help="base folder of the defaults")] = Path(
        "runs"
    ),
    rerun_points: Annotated[int, typer.Option(
        "--rerun-points", min=1, help="keep every Nth Kinect point in the recording")] = 100,
    fault: Annotated[list[str] | None, typer.Option(
        "--fault", help="inject a fault, KIND[:key=value,...], e.g. kinect_blackout:at=10,duration=5"
    )] = None,  # fmt: skip
    event: Annotated[list[str] | None, typer.Option(
        "--event", help="send an outside event at a simulated time, SECONDS:EVENT, e.g. 20:user_stop"
    )] = None,  # fmt: skip
    profile: Annotated[str | None, typer.Option(
        "--profile", help="behavior profile: default (ours) or paper (the paper's method); "
        "overrides the scenario's, a leg's own still wins")] = None,  # fmt: skip
    override: Annotated[list[str] | None, typer.Option(
        "--set", help="change a parameter for this run, OWNER.KEY=VALUE: a behavior's param "
        "(turn.gain=1.5, on every leg) or perception.FIELD (perception.d_max=2.0)")] = None,  # fmt: skip
):
    """Fly a scenario; exit 0 when the mission is accomplished, 1 when it failed, 2 for bad input,
    130 after Ctrl-C and 143 after SIGTERM (the recording and metrics are written either way).

    Without --rerun/--plots/--json, all three go to OUT/<scenario>-<seed>/.
    """
    faults = [_fault(text) for text in fault or ()]
    events = [_event(text) for text in event or ()]
    with stop_on_signals() as stop:
        code = _run(scenario, rerun, plots, json_file, seed, kinect, output, stop, faults, events,
                    rerun_points, profile, override or [])  # fmt: skip
    raise typer.Exit(code)


def _event(text: str):
    """``20:user_stop`` as a timed event, or exit 2 saying why."""
    from pydantic import ValidationError

    from ateks.chart.schema import TimedEvent

    at, _, name = text.partition(":")
    try:
        return TimedEvent(at=float(at), event=name)
    except (ValueError, ValidationError):
        err.print(f"--event {text!r}: write SECONDS:EVENT, e.g. 20:user_stop (0 <= SECONDS)",
                  markup=False)  # fmt: skip
        raise typer.Exit(EXIT_BAD_INPUT) from None


def _fault(text: str):
    """``kinect_blackout:at=10,duration=5`` as a fault (ateks.faults), or exit 2 saying why."""
    from ateks.faults import parse_fault

    try:
        return parse_fault(text)
    except ValueError as exc:
        err.print(f"--fault {exc}", markup=False)
        raise typer.Exit(EXIT_BAD_INPUT) from None


def _run(scenario: Path, rerun: Path | None, plots: Path | None, json_file: Path | None,
         seed: int | None, kinect: str | None, output: Path, stop: StopRequest,
         faults: list, events: list, rerun_points: int = 100,
         profile: str | None = None, overrides: list[str] = ()) -> int:  # fmt: skip
    import json
    import tempfile

    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    from ateks.chart.checks import outside_events
    from ateks.faults import fault_problems
    from ateks.overrides import with_overrides
    from ateks.profiles import PROFILES, profile_problems
    from ateks.scenario import check_scenario_document
    from ateks.session import Outputs, run_scenario
    from ateks.warmup import run_will_compile

    resolution = _resolution(kinect)
    _warn_broken_plugins()
    doc = _document(scenario, "scenario")
    to_stdout = json_file == Path("-")
    VERBOSITY["json"] = to_stdout
    try:
        loaded = with_overrides(check_scenario_document(doc), overrides)
    except InputError as error:
        _report(error)
    except ValueError as exc:  # a --set
        err.print(str(exc), markup=False)
        return EXIT_BAD_INPUT
    sonars = [mount.name for mount in loaded.spec.sim.sonar.mounts]
    for index, key, message in fault_problems(faults, loaded.world, sonars):
        err.print(f"--fault {index + 1}: {key}: {message}", markup=False)
        return EXIT_BAD_INPUT
    routed = outside_events(loaded.chart.nodes)
    for timed in events:
        if timed.event not in routed:
            err.print(f"--event {timed.at:g}:{timed.event}: chart {loaded.chart.name!r} routes no "
                      f"{timed.event!r} under on: (routed: {', '.join(sorted(routed)) or 'none'})",
                      markup=False)  # fmt: skip
            return EXIT_BAD_INPUT
    if profile is not None:
        problems = [f"unknown profile (known: {', '.join(PROFILES)})"] if profile not in PROFILES \
            else profile_problems(loaded.chart, profile)  # fmt: skip
        for problem in problems:
            err.print(f"--profile {profile}: {problem}", markup=False)
        if problems:
            return EXIT_BAD_INPUT
    used_profile = profile or loaded.spec.profile
    used_seed = loaded.spec.seed if seed is None else seed
    outputs = Outputs.default(loaded, used_seed, output, used_profile)
    scratch = tempfile.TemporaryDirectory() if to_stdout else None
    if rerun or plots or json_file:
        metrics_file = Path(scratch.name) / "metrics.json" if scratch else json_file
        outputs = Outputs(rerun, plots, metrics_file)
    title = f"{loaded.spec.name} seed {used_seed}"
    if run_will_compile():
        _say("compiling the sensor and perception kernels with numba: once on this machine, "
             "20-30 s; later runs load them from its cache")
    with Progress(TextColumn("{task.description}"), BarColumn(), TextColumn("{task.fields[leg]}"),
                  TextColumn("{task.fields[sim]}"), TimeElapsedColumn(), console=err,
                  transient=True, disable=not err.is_terminal or VERBOSITY["level"] < 0) as bar:  # fmt: skip
        task = bar.add_task(title, total=len(loaded.mission.legs), leg="", sim="")
        progress = _RunProgress(title, bar, task)
        result, metrics = run_scenario(
            loaded, seed=used_seed, kinect=resolution, outputs=outputs, progress=progress.update,
            cloud_stride=rerun_points,
            stop_request=stop, faults=faults, events=events, profile=used_profile,
        )  # fmt: skip
    for path in (outputs.rerun, outputs.plots, None if to_stdout else outputs.json):
        if path is not None:
            _say(f"wrote {path}")
    if to_stdout and outputs.json is not None and outputs.json.exists():
        out.print(json.dumps(json.loads(outputs.json.read_text()), indent=2), markup=False)
    if scratch is not None:
        scratch.cleanup()
    if metrics is not None:
        _say(f"simulated {metrics.sim_time:.1f} s in {metrics.wall_time:.1f} s "
             f"({metrics.real_time_factor:.1f}x real time), path {metrics.path_length:.1f} m, "
             f"contacts {metrics.contacts['count']}")  # fmt: skip
    if result.interrupted or stop.signal is not None:  # a signal while the figures were written too
        err.print(result.reason if result.interrupted else f"interrupted by {stop()}", markup=False)
        return stop.exit_code
    if not result.success:
        err.print(f"mission failed: {result.reason}", markup=False)
        return 1
    _say("mission accomplished")
    return 0


class _RunProgress:
    """In a terminal, a bar over the mission's legs with the leg and the simulated time; without
    one, a line per leg (and with --verbose, per chart event), so a log shows how far a run got."""

    def __init__(self, title: str, bar, task):
        self.title, self.bar, self.task = title, bar, task
        self.leg = -1
        self.terminal = err.is_terminal

    def update(self, tick) -> None:
        leg = f"leg {tick.leg_index + 1}/{tick.leg_count} {tick.leg.kind}" if tick.leg else ""
        if self.terminal:
            self.bar.update(self.task, completed=max(tick.leg_index, 0), total=tick.leg_count,
                            leg=leg, sim=f"{tick.time:6.1f} s simulated")  # fmt: skip
        elif tick.leg_index != self.leg and tick.leg and VERBOSITY["level"] >= 0:
            err.print(f"{self.title}: {leg} at {tick.time:.1f} s", markup=False)
        self.leg = tick.leg_index
        if VERBOSITY["level"] > 0:
            for event in tick.events:
                where = event.origin or event.source
                err.print(f"{tick.time:8.2f} s  {event.event}  ({where})", markup=False)


def _generated_worlds(text: str):
    """``--generate FAMILY:WORLDS`` as the sweep's world axis value; a bad one exits 2."""
    from ateks.generate.families import FAMILIES
    from ateks.sweep.plan import GeneratedWorlds, parse_seeds

    family, _, worlds = text.partition(":")
    if family not in FAMILIES or not worlds:
        err.print(f"--generate {text!r}: FAMILY:WORLDS, FAMILY one of {', '.join(FAMILIES)} "
                  "(e.g. office:0-49)", markup=False)  # fmt: skip
        raise typer.Exit(EXIT_BAD_INPUT)
    try:
        return GeneratedWorlds(family, tuple(parse_seeds(worlds)))
    except ValueError as exc:
        err.print(f"--generate {text!r}: {exc}", markup=False)
        raise typer.Exit(EXIT_BAD_INPUT) from None


@app.command()
def sweep(
    output: Annotated[Path, typer.Option("--out", help="folder for rows, table, summary, figure")],
    scenarios: Annotated[list[Path] | None, typer.Argument(
        help="scenario files, or one sweep file")] = None,  # fmt: skip
    generate: Annotated[list[str] | None, typer.Option(
        "--generate", help="generated worlds FAMILY:WORLDS (office, clutter, shop; e.g. office:0-49), "
        "each flown over the seeds; repeat for more")] = None,  # fmt: skip
    seeds: Annotated[str, typer.Option(help="N, A-B, or a comma list of those")] = "0-9",
    kinect: Annotated[list[str] | None, typer.Option(
        "--kinect", help="Kinect resolution WxH; repeat it for a grid (default: each scenario's)")] = None,
    fault: Annotated[list[str] | None, typer.Option(
        "--fault", help="a fault for every run, KIND[:key=value,...]; repeat for more")] = None,
    profile: Annotated[list[str] | None, typer.Option(
        "--profile", help="behavior profile, default or paper; repeat it for a grid (default: each "
        "scenario's)")] = None,  # fmt: skip
    override: Annotated[list[str] | None, typer.Option(
        "--set", help="a parameter changed for every run, OWNER.KEY=VALUE (as ateks run --set); "
        "repeat for more")] = None,  # fmt: skip
    jobs: Annotated[int | None, typer.Option(min=1, help="worker processes (default: the cores)")] = None,
    resume: Annotated[bool, typer.Option(help="fly only the runs OUT has no row for")] = False,
    backend: Annotated[str, typer.Option(help="local (a process pool) or ray (Ray tasks; pip install "
                                         "'ateks[ray]')")] = "local",
    address: Annotated[str | None, typer.Option(help="the Ray cluster to join (default: start one "
                                                "on this machine)")] = None,
):
    """Fly every scenario (and generated world) x resolution over the seeds on a warm process pool
    (or the grid a sweep file writes down); write OUT/runs.parquet (a row per run), OUT/summary.csv (success with a
    95 % interval, contacts) and OUT/success.png. A failed run's row carries the command that
    flies it again."""
    import importlib.util
    import os

    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeRemainingColumn,
    )

    from ateks.faults import fault_problems
    from ateks.inputs import kind_of
    from ateks.overrides import parse_set
    from ateks.profiles import PROFILES
    from ateks.scenario import check_scenario_document
    from ateks.sweep.command import BACKENDS, SweepOutputs, missing_runs
    from ateks.sweep.command import sweep as run_sweep
    from ateks.sweep.local import saved_keys
    from ateks.sweep.plan import grid, parse_seeds
    from ateks.sweep.spec import check_sweep_document

    _warn_broken_plugins()
    scenarios = [builtin(path) for path in scenarios or ()]
    if not scenarios and not generate:
        err.print("name scenario files, a sweep file or --generate FAMILY:WORLDS", markup=False)
        raise typer.Exit(EXIT_BAD_INPUT)
    generated = [_generated_worlds(text) for text in generate or ()]
    docs = [_document(path, ("scenario", "sweep")) for path in scenarios]
    if len(docs) == 1 and kind_of(docs[0]) == "sweep":
        given = [name for name, value in (("--seeds", seeds != "0-9"), ("--kinect", kinect),
                                          ("--fault", fault), ("--profile", profile),
                                          ("--set", override), ("--generate", generate)) if value]  # fmt: skip
        if given:
            err.print(f"{scenarios[0]} is a sweep file: write {', '.join(given)} in it", markup=False)
            raise typer.Exit(EXIT_BAD_INPUT)
        try:
            runs = check_sweep_document(docs[0]).runs
        except InputError as error:
            _report(error)
    else:
        try:
            chosen_seeds = parse_seeds(seeds)
        except ValueError as exc:
            err.print(f"--seeds {seeds!r}: {exc}", markup=False)
            raise typer.Exit(EXIT_BAD_INPUT) from None
        resolutions = [_resolution(text) for text in kinect] if kinect else [None]
        faults = [_fault(text) for text in fault or ()]
        for text in override or ():
            try:
                parse_set(text)
            except ValueError as exc:
                err.print(str(exc), markup=False)
                raise typer.Exit(EXIT_BAD_INPUT) from None
        for name in profile or ():
            if name not in PROFILES:
                err.print(f"--profile {name}: unknown profile (known: {', '.join(PROFILES)})",
                          markup=False)  # fmt: skip
                raise typer.Exit(EXIT_BAD_INPUT)
        problems = []
        for path, doc in zip(scenarios, docs, strict=True):
            if kind_of(doc) == "sweep":
                err.print(f"{path}: a sweep file is swept alone", markup=False)
                raise typer.Exit(EXIT_BAD_INPUT)
            try:
                loaded = check_scenario_document(doc)
            except InputError as error:
                problems.extend(error.diagnostics)
                continue
            sonars = [mount.name for mount in loaded.spec.sim.sonar.mounts]
            for index, key, message in fault_problems(faults, loaded.world, sonars):
                err.print(f"--fault {index + 1}: {key}: {message} (in {path})", markup=False)
                raise typer.Exit(EXIT_BAD_INPUT)
        if problems:
            _report(InputError(problems))
        runs = grid([str(path) for path in scenarios], chosen_seeds, resolutions, [tuple(fault or ())],
                    list(profile) if profile else [None], [tuple(override or ())], generated)
    if backend not in BACKENDS:
        err.print(f"--backend {backend}: choose {' or '.join(BACKENDS)}", markup=False)
        raise typer.Exit(EXIT_BAD_INPUT)
    if backend == "ray" and importlib.util.find_spec("ray") is None:
        err.print("--backend ray needs Ray: pip install 'ateks[ray]'", markup=False)
        raise typer.Exit(EXIT_BAD_INPUT)
    outputs = SweepOutputs(output)
    if saved_keys(outputs.rows) and not resume:
        err.print(f"{output} holds rows of a sweep already: add --resume to complete it, or choose "
                  "another --out", markup=False)  # fmt: skip
        raise typer.Exit(EXIT_BAD_INPUT)
    todo = len(missing_runs(runs, outputs))
    workers = jobs or os.cpu_count() or 1
    where = f"Ray ({address or 'a cluster started here'})" if backend == "ray" else f"{workers} worker(s)"
    _say(f"{len(runs)} runs, {todo} to fly on {where}")
    with Progress(TextColumn("sweep"), BarColumn(), MofNCompleteColumn(), TimeRemainingColumn(),
                  console=err, transient=True,
                  disable=not err.is_terminal or VERBOSITY["level"] < 0) as bar:  # fmt: skip
        task = bar.add_task("sweep", total=todo)

        def done(row) -> None:
            bar.advance(task)
            if not err.is_terminal and VERBOSITY["level"] >= 0:
                verdict = "ok" if row["success"] else row["reason"]
                world = "" if row.get("world") is None else f" world {row['world']}"
                err.print(f"[{bar.tasks[0].completed:.0f}/{todo}] {row['label']}{world} seed "
                          f"{row['seed']}: {verdict}", markup=False)  # fmt: skip

        summary = run_sweep(runs, outputs, workers, done, backend, address)
    for entry in summary:
        _say(f"{entry['label']}: {entry['successes']}/{entry['runs']} accomplished "
             f"({entry['success_low95']:.2f}-{entry['success_high95']:.2f}), contacts in "
             f"{entry['contact_rate'] * entry['runs']:.0f}, errors {entry['errors']}")  # fmt: skip
    for path in (outputs.parquet, outputs.summary, outputs.figure):
        if path.exists():
            _say(f"wrote {path}")


@app.command()
def compare(
    scenarios: Annotated[list[Path], typer.Argument(help="scenario files")],
    output: Annotated[Path, typer.Option("--out", help="folder for the sweep rows and compare.md")],
    profiles: Annotated[str, typer.Option(help="comma list of profiles")] = "paper,default",
    seeds: Annotated[str, typer.Option(help="N, A-B, or a comma list of those")] = "0-9",
    kinect: Annotated[str | None, typer.Option("--kinect", help="Kinect resolution WxH")] = None,
    jobs: Annotated[int | None, typer.Option(min=1, help="worker processes (default: the cores)")] = None,
):
    """Fly every scenario under each profile over the same seeds and print the comparison table
    (success, time, path, clearance, corridor deviation, oscillation, speed kept at hand-overs)
    as Markdown; OUT/compare.md keeps it. Rows already in OUT are reused."""
    import os

    from ateks.profiles import PROFILES
    from ateks.scenario import check_scenario_document
    from ateks.sweep.command import SweepOutputs, missing_runs
    from ateks.sweep.command import sweep as run_sweep
    from ateks.sweep.compare import comparison, markdown
    from ateks.sweep.local import load_rows
    from ateks.sweep.plan import grid, parse_seeds

    chosen = [name.strip() for name in profiles.split(",") if name.strip()]
    unknown = [name for name in chosen if name not in PROFILES]
    if unknown or not chosen:
        err.print(f"--profiles {profiles!r}: known profiles are {', '.join(PROFILES)}", markup=False)
        raise typer.Exit(EXIT_BAD_INPUT)
    try:
        chosen_seeds = parse_seeds(seeds)
    except ValueError as exc:
        err.print(f"--seeds {seeds!r}: {exc}", markup=False)
        raise typer.Exit(EXIT_BAD_INPUT) from None
    problems = []
    scenarios = [builtin(path) for path in scenarios]
    for path in scenarios:
        try:
            check_scenario_document(_document(path, "scenario"))
        except InputError as error:
            problems.extend(error.diagnostics)
    if problems:
        _report(InputError(problems))
    runs = grid([str(path) for path in scenarios], chosen_seeds, [_resolution(kinect)], [()], chosen)
    outputs = SweepOutputs(output)
    workers = jobs or os.cpu_count() or 1
    _say(f"{len(runs)} runs, {len(missing_runs(runs, outputs))} to fly on {workers} worker(s)")
    run_sweep(runs, outputs, workers)
    saved = load_rows(outputs.rows)
    table = markdown(comparison(saved[run.key] for run in runs if run.key in saved))
    output.mkdir(parents=True, exist_ok=True)
    (output / "compare.md").write_text(table)
    out.print(table, markup=False, end="")


@app.command()
def draw(
    world: Annotated[Path, typer.Argument(help="world file")],
    output: Annotated[Path, typer.Option("-o", "--output", help="PNG to write")] = Path("map.png"),
):
    """Render a world map (obstacles coloured by height, doors, nodes) to a PNG."""
    from ateks.record.worldmap import save_world_figure
    from ateks.sim.world import check_world_document

    try:
        loaded = check_world_document(_document(world, "world"))
    except InputError as error:
        _report(error)
    _say(f"wrote {save_world_figure(loaded, output)}")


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
        loaded = check_world_document(_document(world, "world"))
        doc, notes = load_annotations(annotations) if annotations is not None else (None, None)
        built, found = build_graph(loaded, notes)
        if found:
            raise InputError([doc.diagnostic(loc, message) for loc, message in found])
    except InputError as error:
        _report(error)
    except ValueError as error:  # a world the graph cannot be built on (no walls)
        err.print(f"{world}: {error}", markup=False)
        raise typer.Exit(EXIT_BAD_INPUT) from None
    if as_json:
        out.print(json.dumps(built.summary(), indent=2), markup=False)
    else:
        for region in built.regions.values():
            _say(f"{region.kind} {region.name}: {region.area:.1f} m^2, most open at "
                 f"({region.centre[0]:.2f}, {region.centre[1]:.2f})")
        for door in built.doors.values():
            joins = " - ".join(door.regions) if door.regions else "no two regions"
            how = "declared" if door.declared else "detected"
            _say(f"door {door.name} ({how}{', closed' if door.closed else ''}): {door.width:.2f} m "
                 f"at ({door.center[0]:.2f}, {door.center[1]:.2f}), {joins}")
    _say(f"wrote {save_graph_figure(loaded, built, output)}")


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
        loaded = check_scenario_document(_document(scenario, "scenario"))
    except InputError as error:
        _report(error)
    legs = [leg.model_dump(mode="json", exclude_defaults=True) for leg in loaded.mission.legs]
    planner = loaded.planner
    if as_json:
        out.print(json.dumps(planner.history[0] if planner else {"legs": legs}, indent=2), markup=False)
    else:
        if planner is None:
            _say(f"{loaded.spec.name}: a hand-written mission of {len(legs)} legs")
        else:
            route = " -> ".join(planner.last.regions)
            _say(f"{loaded.spec.name}: {len(legs)} legs planned through {route}")
            for name, (x, y) in planner.last.nodes.items():
                _say(f"  node {name}: [{x}, {y}]")
        out.print("mission:", markup=False)
        for leg in legs:
            out.print("  - " + json.dumps(leg).replace('"', ""), markup=False)
    if output is not None:
        if planner is None:
            err.print("-o draws a planned route: this scenario has no goal:", markup=False)
            raise typer.Exit(EXIT_BAD_INPUT)
        start = (loaded.start.x, loaded.start.y)
        _say(f"wrote {save_graph_figure(loaded.world, planner.graph, output, planner.last, start)}")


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
        loaded = check_chart_document(_document(chart, "chart"))
    except InputError as error:
        _report(error)
    text = make(loaded, fmt)
    if output is None:
        out.print(text, markup=False, end="")
    else:
        output.write_text(text)
        _say(f"wrote {output}")


@app.command()
def schema(
    output: Annotated[Path, typer.Option("-o", "--output", help="directory")] = Path("schemas"),
):
    """Write JSON Schemas of the chart, world and scenario files (for editor YAML support)."""
    from ateks.schemas import write_schemas

    for path in write_schemas(output):
        out.print(f"wrote {path}", markup=False)


def _print_figures(figures: dict[str, float]) -> None:
    """``name: value`` lines, or with ``ateks bench --json`` one JSON object."""
    if VERBOSITY["json"]:
        import json

        out.print(json.dumps(figures, indent=2), markup=False)
        return
    for name, value in figures.items():
        text = str(value) if isinstance(value, int) and not isinstance(value, bool) else f"{value:.4g}"
        out.print(f"{name}: {text}", markup=False)


@bench_app.callback()
def bench_main(
    as_json: Annotated[bool, typer.Option("--json", help="the figures as one JSON object")] = False,
) -> None:
    """Print benchmark figures as `name: value` lines (or --json)."""
    VERBOSITY["json"] = as_json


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


@bench_app.command("scenario")
def bench_scenario(repeats: Annotated[int, typer.Option(min=1)] = 3):
    """Real-time factor of Scenario 1 at 640x480, with the Rerun recording, and at 160x120
    (medians over --repeats runs)."""
    from ateks.bench import bench_scenario as run

    _print_figures(run(repeats=repeats))


def _pair(text: str | None, option: str) -> tuple[float, float] | None:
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


@bench_app.command("sweep")
def bench_sweep(
    seeds: Annotated[int, typer.Option(min=1, help="runs per resolution (pool start-up included)")] = 32,
    jobs: Annotated[int | None, typer.Option(min=1, help="workers (default: the cores)")] = None,
):
    """Runs per hour of Scenario 1 swept on the local pool at 160x120 and 640x480 (start-up,
    worker imports and the table included), and on Ray when it is installed."""
    from ateks.bench import bench_sweep as run

    _print_figures(run(seeds=seeds, jobs=jobs))


@bench_app.command("nav")
def bench_nav(
    set_name: Annotated[str, typer.Option("--set", help="office, clutter or shop")] = "office",
    count: Annotated[int, typer.Option(min=1, help="missions to fly")] = 20,
    seed: Annotated[int, typer.Option(min=0, help="seed of the first mission")] = 0,
    pose_noise: Annotated[
        bool, typer.Option("--pose-noise", help="positioning noise of 10 cm and 3 degrees")
    ] = False,
    kinect: Annotated[str | None, typer.Option("--kinect", help="Kinect resolution WxH")] = None,
    door_width: Annotated[
        str | None, typer.Option("--door-width", help="office door widths LOW,HIGH [m]")
    ] = None,
    density: Annotated[
        float | None, typer.Option("--density", min=0, help="clutter obstacles per m^2")
    ] = None,
    min_side_margin: Annotated[
        float | None, typer.Option("--min-side-margin", help="clutter: least free width per side [m]")
    ] = None,
    jobs: Annotated[int | None, typer.Option("--jobs", min=1, help="worker processes")] = None,
):
    """Fly COUNT generated missions; print success, contact and stuck rates, then each failure
    with its reason and the command that re-flies it."""
    from ateks.navbench import NavCase, run_bench, summarise

    if set_name not in ("office", "clutter", "shop"):
        err.print(f"--set takes office, clutter or shop; got {set_name!r}", markup=False)
        raise typer.Exit(EXIT_BAD_INPUT)
    cases = [NavCase(set_name, seed + i, pose_noise, _resolution(kinect),
                     _pair(door_width, "--door-width"), density, min_side_margin)
             for i in range(count)]  # fmt: skip
    done = []

    def report(outcome) -> None:
        done.append(outcome)
        verdict = "ok" if outcome.success else ("CONTACT" if outcome.contact else "failed")
        why = "" if outcome.success else f": {outcome.reason}"  # kept if the bench is stopped
        err.print(f"[{len(done)}/{count}] seed {outcome.case.seed}: {verdict} "
                  f"{outcome.sim_time:.1f} s{why}", markup=False)  # fmt: skip

    outcomes = run_bench(cases, jobs, report)
    _print_figures(summarise(outcomes))
    for outcome in outcomes:
        if not outcome.success:
            out.print(f"failure: seed {outcome.case.seed}: {outcome.reason}", markup=False)
            out.print(f"  re-fly: {outcome.case.command()}", markup=False)


@bench_app.command("goals")
def bench_goals(
    world: Annotated[Path, typer.Argument(help="world file (built-in short names work)")],
    annotations: Annotated[Path | None, typer.Option(help="annotations file of the world")] = None,
    count: Annotated[int, typer.Option(min=1, help="missions to fly")] = 10,
    seed: Annotated[int, typer.Option(min=0, help="seed of the first mission")] = 0,
    min_distance: Annotated[float, typer.Option("--min-distance", min=0, help="least start-goal "
                                                "distance [m]")] = 8.0,
    jobs: Annotated[int | None, typer.Option("--jobs", min=1, help="worker processes")] = None,
):
    """Fly COUNT goal missions between random reachable points of a world (planned on its
    building graph); print success and contact rates, then each failure with its reason and the
    command that re-flies it."""
    from ateks.building.goalbench import GoalCase, run_goals

    cases = [GoalCase(str(world), seed + i, str(annotations) if annotations else None, min_distance)
             for i in range(count)]  # fmt: skip
    done = []

    def report(outcome) -> None:
        done.append(outcome)
        verdict = "ok" if outcome.success else ("CONTACT" if outcome.contact else "failed")
        why = "" if outcome.success else f": {outcome.reason}"
        err.print(f"[{len(done)}/{count}] seed {outcome.case.seed}: {verdict} {outcome.distance:.1f} m "
                  f"in {outcome.sim_time:.1f} s{why}", markup=False)  # fmt: skip

    outcomes = run_goals(cases, jobs, report)
    successes = [o for o in outcomes if o.success]
    _print_figures({"missions": len(outcomes), "success_rate": len(successes) / len(outcomes),
                    "contact_rate": sum(o.contact for o in outcomes) / len(outcomes),
                    "mean_distance_m": sum(o.distance for o in outcomes) / len(outcomes),
                    "mean_time_s": (sum(o.sim_time for o in successes) / len(successes)
                                    if successes else 0.0)})  # fmt: skip
    for outcome in outcomes:
        if not outcome.success:
            out.print(f"failure: seed {outcome.case.seed}: {outcome.reason}", markup=False)
            out.print(f"  re-fly: {outcome.case.command()}", markup=False)


generate_app = typer.Typer(no_args_is_help=True, help="Generate worlds with a mission, as world + scenario files.")
app.add_typer(generate_app, name="generate")


def _write_generated(generated, output: Path) -> None:
    world_path, scenario_path = generated.write(output)
    for path in (world_path, scenario_path):
        out.print(f"wrote {path}", markup=False)
    for key, value in generated.stats.items():
        out.print(f"{key}: {value}", markup=False)


@generate_app.command("office")
def generate_office_cmd(
    seed: Annotated[int, typer.Option(min=0, help="seed of the floor and its mission")] = 0,
    output: Annotated[Path, typer.Option("-o", "--output", help="folder to write")] = Path("office"),
    door_width: Annotated[str, typer.Option("--door-width", help="door widths LOW,HIGH [m]")] = "0.80,1.0",
    corridor_width: Annotated[
        str, typer.Option("--corridor-width", help="corridor widths LOW,HIGH [m]")
    ] = "1.8,2.4",
):
    """An office floor (corridor, rooms both sides, furniture) and a two-room mission."""
    from pydantic import ValidationError

    from ateks.generate import OfficeParams, generate_office

    try:
        params = OfficeParams(door_width=_pair(door_width, "--door-width"),
                              corridor_width=_pair(corridor_width, "--corridor-width"))  # fmt: skip
    except ValidationError as exc:
        err.print(f"bad generator options: {exc.errors()[0]['msg']}", markup=False)
        raise typer.Exit(EXIT_BAD_INPUT) from None
    _write_generated(generate_office(seed, params), output)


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


import_app = typer.Typer(no_args_is_help=True, help="Turn maps made elsewhere into world files.")
app.add_typer(import_app, name="import")


@import_app.command("rosmap")
def import_rosmap_cmd(
    map_yaml: Annotated[Path, typer.Argument(help="map_server YAML file (it names the image)")],
    output: Annotated[Path, typer.Option("-o", "--output", help="folder for world.yaml")] = Path("imported"),
    name: Annotated[str | None, typer.Option(help="world name (default: the map file's name)")] = None,
    wall_height: Annotated[float, typer.Option("--wall-height", min=0.1, help="[m]")] = 2.5,
    wall_thickness: Annotated[
        float | None, typer.Option("--wall-thickness", min=0.001, help="[m] (default: one cell)")
    ] = None,
    simplify: Annotated[
        float | None, typer.Option(min=0, help="largest offset of a wall from the traced cells [m] (default: half a cell)")
    ] = None,
    max_pixels: Annotated[int, typer.Option("--max-pixels", min=1, help="largest image read")] = 64_000_000,
    schema: Annotated[str | None, typer.Option(
        help="world JSON Schema for the editor's modeline, relative to the output folder")] = None,
):
    """A ROS map_server map (YAML + PGM/PNG) as a world file: walls along the edge of the free
    space, unknown space closed off; the result is checked like any world file."""
    from ateks.maps.importer import import_rosmap
    from ateks.maps.trace import TraceParams

    params = TraceParams(simplify=simplify, thickness=wall_thickness, height=wall_height)
    try:
        done = import_rosmap(map_yaml, output, params, name=name, max_pixels=max_pixels,
                             schema=schema)  # fmt: skip
    except InputError as error:
        _report(error)
    out.print(f"wrote {done.world}", markup=False)
    _print_figures({"walls": done.walls, "segments": done.segments, "free_area_m2": done.free_area})


@bench_app.command("import")
def bench_import_cmd(
    cells: Annotated[int, typer.Option(min=100, max=8000, help="side of the synthetic map [cells]")] = 4000,
):
    """Import a synthetic CELLSxCELLS map_server map (5 m rooms, 1 m doors, furniture specks) in a
    fresh process; print its import time, peak memory and the time to load the world it wrote."""
    from ateks.maps.importbench import bench_import

    _print_figures(bench_import(cells))


@bench_app.command("teknopark")
def bench_teknopark(
    seeds: Annotated[int, typer.Option(min=1, help="seeds 0..N-1 of each scenario")] = 20,
    pose_noise: Annotated[
        bool, typer.Option("--pose-noise", help="positioning noise of 10 cm and 3 degrees")
    ] = False,
    jobs: Annotated[int | None, typer.Option("--jobs", min=1, help="worker processes")] = None,
):
    """Fly Scenarios 1 and 2 over many seeds; print accomplished and contact rates per scenario."""
    from ateks.navbench import teknopark_rates

    rows = teknopark_rates(seeds, pose_noise, jobs)
    for name in ("scenario1", "scenario2"):
        runs = [row for row in rows if row[0] == name]
        _print_figures({f"{name}_accomplished_rate": sum(r[3] for r in runs) / len(runs),
                        f"{name}_contact_rate": sum(r[4] for r in runs) / len(runs)})  # fmt: skip
    for name, seed, _, success, _, reason in rows:
        if not success:
            out.print(f"failure: {name} seed {seed}: {reason}", markup=False)


@bench_app.command("faults")
def bench_faults(
    seeds: Annotated[int, typer.Option(min=1, help="seeds 0..N-1 of each scenario")] = 3,
    fault: Annotated[list[str] | None, typer.Option("--fault", help="only these faults")] = None,
    jobs: Annotated[int | None, typer.Option("--jobs", min=1, help="worker processes")] = None,
):
    """Fly Scenarios 1 and 2 with every built-in fault; print runs, contacts and accomplished
    missions, then one row per fault."""
    from ateks.faultbench import BENCH_FAULTS, fault_runs

    unknown = sorted(set(fault or ()) - set(BENCH_FAULTS))
    if unknown:
        err.print(f"unknown fault {unknown[0]!r} (known: {', '.join(BENCH_FAULTS)})", markup=False)
        raise typer.Exit(EXIT_BAD_INPUT)
    runs = fault_runs(seeds, fault, jobs)
    _print_figures({"fault_runs": len(runs), "fault_contacts": sum(r.contact for r in runs),
                    "fault_accomplished": sum(r.accomplished for r in runs)})  # fmt: skip
    out.print(f"{'fault':<16} {'runs':>5} {'contacts':>9} {'accomplished':>13}", markup=False)
    for name in dict.fromkeys(r.fault for r in runs):
        rows = [r for r in runs if r.fault == name]
        out.print(f"{name:<16} {len(rows):>5} {sum(r.contact for r in rows):>9} "
                  f"{sum(r.accomplished for r in rows):>13}", markup=False)  # fmt: skip
    for r in runs:
        if not r.accomplished:
            out.print(f"failure: {r.fault} {r.scenario} seed {r.seed}: {r.reason}", markup=False)
