"""``ateks bench scenario``: real-time factors and tick times of Scenario 1, alone and beside a
busy core."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from ateks.bench.startup import first_run_compile_seconds, startup_seconds
from ateks.files.resources import DEFAULT_WORLD
from ateks.sim.walkers import Walker


def bench_scenario(scenario_path: Path | None = None, repeats: int = 3) -> dict[str, float]:
    """Real-time factors of Scenario 1: full resolution, with the Rerun recording, at 160x120;
    ``chart_step_us``, the chart's side of a tick (events, transitions, arbitration); and
    ``recording_kb_per_sim_s``, the size of the full-resolution recording per simulated second;
    ``tick_..._ms``, the wall time of a tick (``tick_160x120_people10_ms``: with ten walkers in the
    corridor, :func:`corridor_walkers`); ``cotenant_slowdown`` (and ``..._160x120``), the
    tick time with a busy loop pinned on another core over the tick time without; ``startup_s``
    and ``first_run_compile_s`` (``ateks.bench.startup``): a fresh interpreter to Scenario 1's
    first tick on a warm kernel cache, and what an empty cache adds to flying it.

    Each figure is the median over ``repeats`` runs, taken in turns so that a slow spell of the
    machine touches every case alike; an untimed run first loads the compiled kernels.
    """
    import tempfile
    from dataclasses import replace

    from ateks.scenario import load_scenario
    from ateks.session import Outputs, run_scenario

    scenario = load_scenario(scenario_path or DEFAULT_WORLD.with_name("scenario1.yaml"))
    run_scenario(scenario, kinect=(160, 120), outputs=Outputs())
    crowded = replace(scenario, people=corridor_walkers())
    run_scenario(crowded, kinect=(160, 120), outputs=Outputs())
    samples: dict[str, list[float]] = {"rtf_full": [], "rtf_recording": [], "rtf_160x120": [],
                                       "rtf_people": []}  # fmt: skip
    chart_step: list[float] = []
    recorded: list[float] = []
    with tempfile.TemporaryDirectory() as folder:
        cases = (
            ("rtf_full", scenario, None, Outputs()),
            ("rtf_recording", scenario, None, Outputs(rerun=Path(folder) / "run.rrd")),
            ("rtf_160x120", scenario, (160, 120), Outputs()),
            ("rtf_people", crowded, (160, 120), Outputs()),
        )
        for _ in range(repeats):
            for name, flown, kinect, outputs in cases:
                start = time.perf_counter()
                result, _ = run_scenario(flown, kinect=kinect, outputs=outputs)
                if flown is crowded:
                    samples[name].append(float(result.time[-1]) / (time.perf_counter() - start))
                    continue
                samples[name].append(float(result.time[-1]) / (time.perf_counter() - start))
                chart_step.append(result.chart_seconds / len(result.time) * 1e6)
                if outputs.rerun is not None:
                    recorded.append(outputs.rerun.stat().st_size / 1e3 / float(result.time[-1]))
    people = samples.pop("rtf_people")
    figures = {name: float(np.median(values)) for name, values in samples.items()}
    figures["rtf_full_min"] = min(samples["rtf_full"])
    figures["chart_step_us"] = min(chart_step)  # the least disturbed: a VM's noise only adds
    figures["recording_kb_per_sim_s"] = float(np.median(recorded))
    figures["sim_seconds"] = float(result.time[-1])
    figures["tick_640x480_ms"] = float(result.time[1] - result.time[0]) / figures["rtf_full"] * 1e3
    figures["tick_160x120_ms"] = float(result.time[1] - result.time[0]) / figures["rtf_160x120"] * 1e3
    figures["tick_160x120_people10_ms"] = float(result.time[1] - result.time[0]) / float(np.median(people)) * 1e3
    for name, kinect in (("cotenant_slowdown", None), ("cotenant_slowdown_160x120", (160, 120))):
        ratio = cotenant_slowdown(scenario, kinect, repeats)
        if ratio is not None:
            figures[name] = ratio
    figures["startup_s"] = startup_seconds(repeats)
    figures["first_run_compile_s"] = first_run_compile_seconds()
    return figures


def corridor_walkers(count: int = 10) -> tuple[Walker, ...]:
    """``count`` reactive people walking teknopark's corridor to and fro, both ways, on lanes
    across its width, setting off three seconds apart."""
    lanes = np.linspace(6.5, 7.7, count)
    return tuple(Walker(f"walker-{i + 1}", ((23.0, y), (1.0, y)) if i % 2 == 0 else ((1.0, y), (23.0, y)),
                        speed=0.8 + 0.05 * i, start_time=3.0 * i, loop=True)
                 for i, y in enumerate(map(float, lanes)))  # fmt: skip


def _tick_seconds(scenario, kinect: tuple[int, int] | None) -> float:
    """Wall seconds per tick of one run of ``scenario`` with no outputs."""
    from ateks.session import Outputs, run_scenario

    start = time.perf_counter()
    result, _ = run_scenario(scenario, kinect=kinect, outputs=Outputs())
    return (time.perf_counter() - start) / len(result.time)


def cotenant_slowdown(scenario, kinect: tuple[int, int] | None, repeats: int) -> float | None:
    """Tick time of ``scenario`` with a busy loop pinned on another core over the tick time
    without, medians over ``repeats`` runs taken in turns; None on a single core."""
    import os
    import subprocess
    import sys

    cores = sorted(os.sched_getaffinity(0))
    if len(cores) < 2:
        return None
    quiet, loaded = [], []
    for _ in range(repeats):
        quiet.append(_tick_seconds(scenario, kinect))
        busy = subprocess.Popen([sys.executable, "-c", "while True: pass"])
        try:
            os.sched_setaffinity(busy.pid, {cores[-1]})
            time.sleep(0.2)  # let it take its core
            loaded.append(_tick_seconds(scenario, kinect))
        finally:
            busy.kill()
            busy.wait()
    return float(np.median(loaded) / np.median(quiet))
