"""``ateks bench ...``: each bench's options and printing; the benches themselves are ``ateks.bench``."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Annotated

import typer

from ateks.cli.common import (
    EXIT_BAD_INPUT,
    VERBOSITY,
    bench_app,
    err,
    out,
    parse_pair,
    parse_resolution,
    print_figures,
)

#: Options several benches share (nav, people, goals, teknopark).
Missions = Annotated[int, typer.Option(min=1, help="missions to fly")]
FirstSeed = Annotated[int, typer.Option(min=0, help="seed of the first mission")]
PoseNoise = Annotated[bool, typer.Option("--pose-noise", help="positioning noise of 10 cm and 3 degrees")]
Resolution = Annotated[str | None, typer.Option("--kinect", help="Kinect resolution WxH")]


@bench_app.callback()
def bench_main(
    as_json: Annotated[bool, typer.Option("--json", help="the figures as one JSON object")] = False,
) -> None:
    """Print benchmark figures as `name: value` lines (or --json)."""
    VERBOSITY["json"] = as_json


@bench_app.command("sensors")
def bench_sensors(repeats: Annotated[int, typer.Option(min=5)] = 200):
    """Kinect 640x480 and 160x120, a sonar scan and a physics step, in the teknopark world."""
    from ateks.bench.sensors import bench_sensors as run

    print_figures(run(repeats=repeats))


@bench_app.command("perception")
def bench_perception(repeats: Annotated[int, typer.Option(min=5)] = 100):
    """A full 640x480 frame through the pipeline, against the Table II oracle loop."""
    from ateks.bench.perception import bench_perception as run

    print_figures(run(repeats=repeats))


@bench_app.command("scenario")
def bench_scenario(repeats: Annotated[int, typer.Option(min=1)] = 3):
    """Real-time factor of Scenario 1 at 640x480, with the Rerun recording, and at 160x120
    (medians over --repeats runs)."""
    from ateks.bench.scenario import bench_scenario as run

    print_figures(run(repeats=repeats))


@bench_app.command("sweep")
def bench_sweep(
    seeds: Annotated[int, typer.Option(min=1, help="runs per resolution (pool start-up included)")] = 32,
    jobs: Annotated[int | None, typer.Option(min=1, help="workers (default: the cores)")] = None,
):
    """Runs per hour of Scenario 1 swept on the local pool at 160x120 and 640x480 (start-up,
    worker imports and the table included), and on Ray when it is installed."""
    from ateks.bench.sweep import bench_sweep as run

    print_figures(run(seeds=seeds, jobs=jobs))


@bench_app.command("nav")
def bench_nav(
    set_name: Annotated[str, typer.Option("--set", help="office, clutter or shop")] = "office",
    count: Missions = 20,
    seed: FirstSeed = 0,
    pose_noise: PoseNoise = False,
    kinect: Resolution = None,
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
    from ateks.bench.nav import NavCase, run_bench, summarise

    if set_name not in ("office", "clutter", "shop"):
        err.print(f"--set takes office, clutter or shop; got {set_name!r}", markup=False)
        raise typer.Exit(EXIT_BAD_INPUT)
    cases = [NavCase(set_name, seed + i, pose_noise, parse_resolution(kinect),
                     parse_pair(door_width, "--door-width"), density, min_side_margin)
             for i in range(count)]  # fmt: skip
    _fly_missions(cases, jobs, run_bench, summarise,
                  lambda o: ("CONTACT" if o.contact else "failed", f"{o.sim_time:.1f} s"))


@bench_app.command("learned")
def bench_learned(
    model: Annotated[Path, typer.Option("--model", help="ONNX model of a learned policy (ateks.gym)")],
    leg: Annotated[str, typer.Option("--leg", help="the leg kind it flies")] = "doorway_passing",
    set_name: Annotated[str, typer.Option("--set", help="office, clutter or shop")] = "office",
    count: Missions = 20,
    seed: FirstSeed = 0,
    pose_noise: PoseNoise = False,
    kinect: Resolution = None,
    jobs: Annotated[int | None, typer.Option("--jobs", min=1, help="worker processes")] = None,
):
    """Fly COUNT missions of `ateks bench nav` twice, with the learned policy in the leg's state
    and with the built-in behavior; print both sides' rates and the share of those legs passed."""
    from ateks.bench.learned import cases, fly, summarise
    from ateks.bench.nav import NavCase, run_bench
    from ateks.learned.legs import LEG_KINDS
    from ateks.learned.onnx_policy import load_policy

    if set_name not in ("office", "clutter", "shop") or leg not in LEG_KINDS:
        err.print(f"--set takes office, clutter or shop and --leg one of {', '.join(LEG_KINDS)}; "
                  f"got {set_name!r}, {leg!r}", markup=False)  # fmt: skip
        raise typer.Exit(EXIT_BAD_INPUT)
    try:
        load_policy(model)
    except ValueError as exc:
        err.print(f"--model: {exc}", markup=False)
        raise typer.Exit(EXIT_BAD_INPUT) from None
    nav = [NavCase(set_name, seed + i, pose_noise, parse_resolution(kinect)) for i in range(count)]
    _fly_missions(cases(nav, model, leg), jobs, lambda c, j, p: run_bench(c, j, p, flyer=fly), summarise,
                  lambda o: ("CONTACT" if o.contact else "failed",
                             f"{'learned' if o.case.learned else 'built-in'} {o.sim_time:.1f} s, {o.passed}/{o.legs} legs"))  # fmt: skip


@bench_app.command("gym")
def bench_gym(
    env_id: Annotated[str, typer.Option("--id", help="a registered ateks.gym id")] = "ateks/Doorway-v0",
    envs: Annotated[int, typer.Option(min=1, help="environments stepping in subprocesses")] = 8,
    seconds: Annotated[float, typer.Option(min=1, help="how long to step them")] = 20.0,
    kinect: Resolution = "160x120",
):
    """Environment steps per second of ENVS environments in subprocesses, random actions."""
    from ateks.bench.gym import bench_gym as run
    from ateks.gym import ENVIRONMENTS

    if env_id not in ENVIRONMENTS:
        err.print(f"--id takes one of {', '.join(ENVIRONMENTS)}; got {env_id!r}", markup=False)
        raise typer.Exit(EXIT_BAD_INPUT)
    print_figures(run(env_id, envs, seconds, parse_resolution(kinect)))


@bench_app.command("people")
def bench_people(
    set_name: Annotated[str, typer.Option("--set", help="corridor, crowd, office or scenario5")] = "corridor",
    count: Missions = 20,
    seed: FirstSeed = 0,
    pose_noise: PoseNoise = False,
    kinect: Resolution = None,
    people: Annotated[int, typer.Option("--people", min=1, max=100,
                                        help="office: people walking about each floor")] = 6,  # fmt: skip
    jobs: Annotated[int | None, typer.Option("--jobs", min=1, help="worker processes")] = None,
):
    """Fly COUNT generated missions among people; print success and chair-contact rates, the
    share of the flown time spent inside someone's intimate space, then each failure with its
    reason and the command that re-flies it."""
    from ateks.bench.people import PEOPLE_SETS, PeopleCase, run_bench, summarise

    if set_name not in PEOPLE_SETS:
        err.print(f"--set takes {', '.join(PEOPLE_SETS)}; got {set_name!r}", markup=False)
        raise typer.Exit(EXIT_BAD_INPUT)
    cases = [PeopleCase(set_name, seed + i, pose_noise, parse_resolution(kinect), people)
             for i in range(count)]  # fmt: skip
    _fly_missions(cases, jobs, run_bench, summarise,
                  lambda o: ("CONTACT" if o.chair_contact else "failed",
                             f"{o.sim_time:.1f} s, intimate {o.intimate_s:.1f} s"))  # fmt: skip


def _fly_missions(cases: list, jobs: int | None, run_bench: Callable, summarise: Callable,
                  describe: Callable) -> None:  # fmt: skip
    """Fly a bench's missions with a line per mission as it lands (its reason kept if the
    bench is stopped), then the figures, then each failure with the command that re-flies it.
    ``describe(outcome)`` gives the word for a failure and what the line says of the mission."""
    done = []

    def report(outcome) -> None:
        done.append(outcome)
        failed, facts = describe(outcome)
        verdict = "ok" if outcome.success else failed
        why = "" if outcome.success else f": {outcome.reason}"
        err.print(f"[{len(done)}/{len(cases)}] seed {outcome.case.seed}: {verdict} {facts}{why}",
                  markup=False)  # fmt: skip

    outcomes = run_bench(cases, jobs, report)
    print_figures(summarise(outcomes))
    for outcome in outcomes:
        if not outcome.success:
            out.print(f"failure: seed {outcome.case.seed}: {outcome.reason}", markup=False)
            out.print(f"  re-fly: {outcome.case.command()}", markup=False)


@bench_app.command("goals")
def bench_goals(
    world: Annotated[Path, typer.Argument(help="world file (built-in short names work)")],
    annotations: Annotated[Path | None, typer.Option(help="annotations file of the world")] = None,
    count: Annotated[int, typer.Option(min=1, help="missions to fly")] = 10,
    seed: FirstSeed = 0,
    min_distance: Annotated[float, typer.Option("--min-distance", min=0, help="least start-goal "
                                                "distance [m]")] = 8.0,
    jobs: Annotated[int | None, typer.Option("--jobs", min=1, help="worker processes")] = None,
):
    """Fly COUNT goal missions between random reachable points of a world (planned on its
    building graph); print success and contact rates, then each failure with its reason and the
    command that re-flies it."""
    from ateks.bench.goals import GoalCase, run_goals

    cases = [GoalCase(str(world), seed + i, str(annotations) if annotations else None, min_distance)
             for i in range(count)]  # fmt: skip
    _fly_missions(cases, jobs, run_goals, _goal_figures,
                  lambda o: ("CONTACT" if o.contact else "failed",
                             f"{o.distance:.1f} m in {o.sim_time:.1f} s"))  # fmt: skip


def _goal_figures(outcomes: list) -> dict[str, float]:
    successes = [o for o in outcomes if o.success]
    return {"missions": len(outcomes), "success_rate": len(successes) / len(outcomes),
            "contact_rate": sum(o.contact for o in outcomes) / len(outcomes),
            "mean_distance_m": sum(o.distance for o in outcomes) / len(outcomes),
            "mean_time_s": sum(o.sim_time for o in successes) / len(successes) if successes else 0.0}  # fmt: skip


@bench_app.command("import")
def bench_import_cmd(
    cells: Annotated[int, typer.Option(min=100, max=8000, help="side of the synthetic map [cells]")] = 4000,
):
    """Import a synthetic CELLSxCELLS map_server map (5 m rooms, 1 m doors, furniture specks) in a
    fresh process; print its import time, peak memory and the time to load the world it wrote."""
    from ateks.bench.mapimport import bench_import

    print_figures(bench_import(cells))


@bench_app.command("teknopark")
def bench_teknopark(
    seeds: Annotated[int, typer.Option(min=1, help="seeds 0..N-1 of each scenario")] = 20,
    pose_noise: PoseNoise = False,
    jobs: Annotated[int | None, typer.Option("--jobs", min=1, help="worker processes")] = None,
):
    """Fly Scenarios 1 and 2 over many seeds; print accomplished and contact rates per scenario."""
    from ateks.bench.teknopark import teknopark_rates

    rows = teknopark_rates(seeds, pose_noise, jobs)
    for name in ("scenario1", "scenario2"):
        runs = [row for row in rows if row[0] == name]
        print_figures({f"{name}_accomplished_rate": sum(r[3] for r in runs) / len(runs),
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
    from ateks.bench.faults import BENCH_FAULTS, fault_runs

    unknown = sorted(set(fault or ()) - set(BENCH_FAULTS))
    if unknown:
        err.print(f"unknown fault {unknown[0]!r} (known: {', '.join(BENCH_FAULTS)})", markup=False)
        raise typer.Exit(EXIT_BAD_INPUT)
    runs = fault_runs(seeds, fault, jobs)
    print_figures({"fault_runs": len(runs), "fault_contacts": sum(r.contact for r in runs),
                    "fault_accomplished": sum(r.accomplished for r in runs)})  # fmt: skip
    out.print(f"{'fault':<16} {'runs':>5} {'contacts':>9} {'accomplished':>13}", markup=False)
    for name in dict.fromkeys(r.fault for r in runs):
        rows = [r for r in runs if r.fault == name]
        out.print(f"{name:<16} {len(rows):>5} {sum(r.contact for r in rows):>9} "
                  f"{sum(r.accomplished for r in rows):>13}", markup=False)  # fmt: skip
    for r in runs:
        if not r.accomplished:
            out.print(f"failure: {r.fault} {r.scenario} seed {r.seed}: {r.reason}", markup=False)
