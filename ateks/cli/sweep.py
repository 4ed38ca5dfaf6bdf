"""``ateks sweep`` and ``ateks compare``: many seeded runs on a pool (or Ray), and the profile table."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from ateks.cli.common import (
    EXIT_BAD_INPUT,
    VERBOSITY,
    app,
    err,
    out,
    parse_fault_option,
    parse_resolution,
    read_document,
    report_problems,
    say,
    warn_broken_plugins,
)
from ateks.files.diagnostics import InputError
from ateks.files.resources import builtin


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
    from ateks.files.inputs import kind_of
    from ateks.overrides import parse_set
    from ateks.profiles import PROFILES
    from ateks.scenario import check_scenario_document
    from ateks.sweep.command import BACKENDS, SweepOutputs, missing_runs
    from ateks.sweep.command import sweep as run_sweep
    from ateks.sweep.local import saved_keys
    from ateks.sweep.plan import grid, parse_seeds
    from ateks.sweep.spec import check_sweep_document

    warn_broken_plugins()
    scenarios = [builtin(path) for path in scenarios or ()]
    if not scenarios and not generate:
        err.print("name scenario files, a sweep file or --generate FAMILY:WORLDS", markup=False)
        raise typer.Exit(EXIT_BAD_INPUT)
    generated = [_generated_worlds(text) for text in generate or ()]
    docs = [read_document(path, ("scenario", "sweep")) for path in scenarios]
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
            report_problems(error)
    else:
        try:
            chosen_seeds = parse_seeds(seeds)
        except ValueError as exc:
            err.print(f"--seeds {seeds!r}: {exc}", markup=False)
            raise typer.Exit(EXIT_BAD_INPUT) from None
        resolutions = [parse_resolution(text) for text in kinect] if kinect else [None]
        faults = [parse_fault_option(text) for text in fault or ()]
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
            report_problems(InputError(problems))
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
    say(f"{len(runs)} runs, {todo} to fly on {where}")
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
        say(f"{entry['label']}: {entry['successes']}/{entry['runs']} accomplished "
             f"({entry['success_low95']:.2f}-{entry['success_high95']:.2f}), contacts in "
             f"{entry['contact_rate'] * entry['runs']:.0f}, errors {entry['errors']}")  # fmt: skip
    for path in (outputs.parquet, outputs.summary, outputs.figure):
        if path.exists():
            say(f"wrote {path}")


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
            check_scenario_document(read_document(path, "scenario"))
        except InputError as error:
            problems.extend(error.diagnostics)
    if problems:
        report_problems(InputError(problems))
    runs = grid([str(path) for path in scenarios], chosen_seeds, [parse_resolution(kinect)], [()], chosen)
    outputs = SweepOutputs(output)
    workers = jobs or os.cpu_count() or 1
    say(f"{len(runs)} runs, {len(missing_runs(runs, outputs))} to fly on {workers} worker(s)")
    run_sweep(runs, outputs, workers)
    saved = load_rows(outputs.rows)
    table = markdown(comparison(saved[run.key] for run in runs if run.key in saved))
    output.mkdir(parents=True, exist_ok=True)
    (output / "compare.md").write_text(table)
    out.print(table, markup=False, end="")
