"""``ateks run``: fly one scenario, with a progress line per leg and the outputs it wrote."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from ateks.cli.common import (
    EXIT_BAD_INPUT,
    VERBOSITY,
    app,
    check_new_bag,
    err,
    out,
    parse_fault_option,
    parse_resolution,
    read_document,
    report_problems,
    say,
    warn_broken_plugins,
)
from ateks.cli.interrupts import StopRequest, stop_on_signals
from ateks.files.diagnostics import InputError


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
    bag: Annotated[Path | None, typer.Option(
        "--bag", help="also write the run as a ROS 2 bag (rosbag2, MCAP) into this new folder "
        "(docs/ros2.md; needs the ros extra)")] = None,  # fmt: skip
    bag_points: Annotated[bool, typer.Option(
        "--bag-points", help="the bag holds /camera/depth/points (PointCloud2) too")] = False,  # fmt: skip
):
    """Fly a scenario; exit 0 when the mission is accomplished, 1 when it failed, 2 for bad input,
    130 after Ctrl-C and 143 after SIGTERM (the recording and metrics are written either way).

    Without --rerun/--plots/--json, all three go to OUT/<scenario>-<seed>/.
    """
    faults = [parse_fault_option(text) for text in fault or ()]
    events = [_event(text) for text in event or ()]
    if bag is None and bag_points:
        err.print("--bag-points adds a topic to the bag of --bag DIR: give --bag too", markup=False)
        raise typer.Exit(EXIT_BAD_INPUT)
    if bag is not None:
        check_new_bag(bag)
    with stop_on_signals() as stop:
        code = _run(scenario, rerun, plots, json_file, seed, kinect, output, stop, faults, events,
                    rerun_points, profile, override or [], bag, bag_points)  # fmt: skip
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


def _run(scenario: Path, rerun: Path | None, plots: Path | None, json_file: Path | None,
         seed: int | None, kinect: str | None, output: Path, stop: StopRequest,
         faults: list, events: list, rerun_points: int = 100,
         profile: str | None = None, overrides: list[str] = (), bag: Path | None = None,
         bag_points: bool = False) -> int:  # fmt: skip
    import json
    import tempfile

    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    from ateks.chart.checks import outside_events
    from ateks.cli.warmup import run_will_compile
    from ateks.faults import fault_problems
    from ateks.overrides import with_overrides
    from ateks.profiles import PROFILES, profile_problems
    from ateks.scenario import check_scenario_document
    from ateks.session import Outputs, run_scenario

    resolution = parse_resolution(kinect)
    warn_broken_plugins()
    doc = read_document(scenario, "scenario")
    to_stdout = json_file == Path("-")
    VERBOSITY["json"] = to_stdout
    try:
        loaded = with_overrides(check_scenario_document(doc), overrides)
    except InputError as error:
        report_problems(error)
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
        say("compiling the sensor and perception kernels with numba: once on this machine, "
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
            recorders=_bag_recorder(loaded, resolution, bag, bag_points),
        )  # fmt: skip
    for path in (outputs.rerun, outputs.plots, None if to_stdout else outputs.json, bag):
        if path is not None:
            say(f"wrote {path}")
    if to_stdout and outputs.json is not None and outputs.json.exists():
        out.print(json.dumps(json.loads(outputs.json.read_text()), indent=2), markup=False)
    if scratch is not None:
        scratch.cleanup()
    if metrics is not None:
        say(f"simulated {metrics.sim_time:.1f} s in {metrics.wall_time:.1f} s "
             f"({metrics.real_time_factor:.1f}x real time), path {metrics.path_length:.1f} m, "
             f"contacts {metrics.contacts['count']}")  # fmt: skip
    if result.interrupted or stop.signal is not None:  # a signal while the figures were written too
        err.print(result.reason if result.interrupted else f"interrupted by {stop()}", markup=False)
        return stop.exit_code
    if not result.success:
        err.print(f"mission failed: {result.reason}", markup=False)
        return 1
    say("mission accomplished")
    return 0


def _bag_recorder(scenario, resolution: tuple[int, int] | None, bag: Path | None,
                  points: bool) -> list:  # fmt: skip
    """The recorder that writes ``--bag``, if asked for."""
    if bag is None:
        return []
    from ateks.ros.bag_out import BagRecorder
    from ateks.session import sim_spec

    return [BagRecorder(bag, sim_spec(scenario, resolution), scenario.world, points=points)]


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
