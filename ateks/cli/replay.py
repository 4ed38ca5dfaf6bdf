"""``ateks replay``: a recorded ROS 2 bag through a scenario's perception, chart and behaviors."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from ateks.cli.common import (
    EXIT_BAD_INPUT,
    app,
    check_new_bag,
    err,
    read_document,
    report_problems,
    say,
    warn_broken_plugins,
)
from ateks.cli.interrupts import stop_on_signals
from ateks.files.diagnostics import InputError


@app.command()
def replay(
    bag: Annotated[Path, typer.Argument(help="a rosbag2 folder (MCAP or sqlite3 storage)")],
    scenario: Annotated[Path, typer.Option("--scenario", help="the chair, world, chart and mission "
                                           "to fly on the bag (a file or a built-in name)")],  # fmt: skip
    topics: Annotated[Path | None, typer.Option(
        "--topics", help="topic map (YAML): the bag's topic and frame names (docs/ros2.md)")] = None,  # fmt: skip
    out: Annotated[Path | None, typer.Option(
        "--out", help="folder for replay.rrd, metrics.json and commands.csv "
        "(default runs/<scenario>-replay)")] = None,  # fmt: skip
    bag_out: Annotated[Path | None, typer.Option(
        "--bag-out", help="also write the commands (/cmd_vel), states and events as a bag")] = None,  # fmt: skip
    profile: Annotated[str | None, typer.Option("--profile", help="behavior profile")] = None,
):
    """Fly a scenario's chart on a recorded bag, open loop (shadow mode): what would ATEKS have
    commanded? Exit 0 when the mission ends accomplished, 1 otherwise (the bag ended first, say),
    2 for a bad bag, topic map or scenario."""
    if bag_out is not None:
        check_new_bag(bag_out)
    with stop_on_signals() as stop:
        code = _replay(bag, scenario, topics, out, bag_out, profile, stop)
    raise typer.Exit(code)


def _replay(bag: Path, scenario: Path, topics: Path | None, out: Path | None,
            bag_out: Path | None, profile: str | None, stop) -> int:  # fmt: skip
    import importlib.util

    if importlib.util.find_spec("rosbags") is None:
        err.print("ROS 2 bags need the rosbags package: pip install 'ateks[ros]'", markup=False)
        return EXIT_BAD_INPUT
    from ateks.profiles import PROFILES
    from ateks.ros.bag_in import BagError
    from ateks.ros.replay import replay_bag
    from ateks.ros.topic_map import load_topic_map
    from ateks.scenario import check_scenario_document

    warn_broken_plugins()
    if profile is not None and profile not in PROFILES:
        err.print(f"--profile {profile}: unknown profile (known: {', '.join(PROFILES)})", markup=False)
        return EXIT_BAD_INPUT
    try:
        loaded = check_scenario_document(read_document(scenario, "scenario"))
        topic_map = load_topic_map(topics)
    except InputError as error:
        report_problems(error)
    if not bag.exists():
        err.print(f"{bag}: no such bag", markup=False)
        return EXIT_BAD_INPUT
    folder = out or Path("runs") / f"{loaded.spec.name}-replay"
    try:
        result, metrics = replay_bag(loaded, bag, folder, topics=topic_map, bag_out=bag_out,
                                     profile=profile, stop_request=stop)  # fmt: skip
    except BagError as error:
        err.print(str(error), markup=False)
        say(f"wrote what was replayed before the error to {folder}")
        return EXIT_BAD_INPUT
    for name in ("replay.rrd", "metrics.json", "commands.csv"):
        say(f"wrote {folder / name}")
    if bag_out is not None:
        say(f"wrote {bag_out}")
    if metrics is not None:
        say(f"replayed {metrics.sim_time:.1f} s of the bag in {metrics.wall_time:.1f} s")
    if result.interrupted or stop.signal is not None:
        err.print(result.reason, markup=False)
        return stop.exit_code
    if not result.success:
        err.print(f"mission not accomplished: {result.reason}", markup=False)
        return 1
    say("mission accomplished")
    return 0
