"""Benchmarks behind ``ateks bench``: each returns ``{name: value}`` of medians over repetitions."""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from ateks.geometry import Pose2D
from ateks.perception import (
    PerceptionParams,
    attraction,
    oracle,
    perceive,
    resultant,
    velocity_command,
)
from ateks.resources import DEFAULT_WORLD
from ateks.sim import (
    ChairSpec,
    Kinect,
    KinectSpec,
    PhysicsWorld,
    SonarRing,
    SonarSpec,
    compile_obstacles,
    load_world,
)

#: Poses in the teknopark world that look at walls, doors, clutter and furniture.
POSES = (
    Pose2D(1.5, 1.5, 0.8),
    Pose2D(4.0, 7.1, 0.0),
    Pose2D(12.0, 9.4, 1.0),
    Pose2D(18.0, 4.6, -0.8),
    Pose2D(21.0, 12.3, -1.6),
)


def median_seconds(action: Callable[[int], object], repeats: int, warmup: int = 3) -> float:
    """Median wall time of ``action(i)`` over ``repeats`` calls, after ``warmup`` untimed calls."""
    for i in range(warmup):
        action(i)
    samples = []
    for i in range(repeats):
        start = time.perf_counter()
        action(i)
        samples.append(time.perf_counter() - start)
    return float(np.median(samples))


def bench_sensors(world_path: Path = DEFAULT_WORLD, repeats: int = 200) -> dict[str, float]:
    """Kinect at two resolutions, one sonar scan and one physics step with the AKBL controller."""
    obstacles = compile_obstacles(load_world(world_path))
    rng = np.random.default_rng(0)
    figures = {}
    for width, height in ((640, 480), (160, 120)):
        kinect = Kinect(KinectSpec(width=width, height=height), obstacles, rng)
        seconds = median_seconds(lambda i, k=kinect: k.render(POSES[i % len(POSES)]), repeats)
        figures[f"kinect_{width}x{height}_ms"] = seconds * 1e3
    sonar = SonarRing(SonarSpec(), obstacles, rng)
    figures["sonar_scan_ms"] = median_seconds(lambda i: sonar.scan(POSES[i % len(POSES)]),
                                              repeats * 5) * 1e3  # fmt: skip
    physics = PhysicsWorld(obstacles, ChairSpec())
    physics.set_pose(POSES[1])
    figures["physics_step_us"] = median_seconds(lambda i: physics.step(0.3, 0.05),
                                                repeats * 10) * 1e6  # fmt: skip
    return figures


def bench_perception(world_path: Path = DEFAULT_WORLD, repeats: int = 100) -> dict[str, float]:
    """A full 640x480 Kinect frame through grid, sectors, forces and (v, w), and the oracle."""
    obstacles = compile_obstacles(load_world(world_path))
    spec = KinectSpec()
    kinect = Kinect(spec, obstacles, np.random.default_rng(0))
    clouds = [kinect.render(pose) for pose in POSES]
    params = PerceptionParams()
    to_robot = spec.mount.camera_to_robot_matrix()
    goal = np.array([3.0, 1.0])

    def frame(i: int) -> tuple[float, float]:
        percept = perceive(clouds[i % len(clouds)], params, to_robot=to_robot)
        return velocity_command(resultant(attraction(goal), percept.repulsion, params), params)

    def oracle_frame(i: int) -> tuple[float, float]:
        cloud = clouds[i % len(clouds)].astype(np.float64)
        robot = cloud @ to_robot[:3, :3].T + to_robot[:3, 3]
        rows = oracle.sector_matrix(
            oracle.grid_matrix(robot.tolist(), params), params, params.d_max
        )
        return oracle.repulsion(rows, params, params.d_max)

    fast = median_seconds(frame, repeats)
    slow = median_seconds(oracle_frame, 5, warmup=0)
    return {
        "perception_640x480_ms": fast * 1e3,
        "table2_loop_ms": slow * 1e3,
        "speedup": slow / fast,
        "points_per_frame": float(np.mean([len(c) for c in clouds])),
    }


def bench_scenario(scenario_path: Path | None = None, repeats: int = 3) -> dict[str, float]:
    """Real-time factors of Scenario 1: full resolution, with the Rerun recording, at 160x120;
    ``chart_step_us``, the chart's side of a tick (events, transitions, arbitration); and
    ``recording_kb_per_sim_s``, the size of the full-resolution recording per simulated second;
    ``tick_..._ms``, the wall time of a tick; ``cotenant_slowdown`` (and ``..._160x120``), the
    tick time with a busy loop pinned on another core over the tick time without.

    Each figure is the median over ``repeats`` runs, taken in turns so that a slow spell of the
    machine touches every case alike; an untimed run first loads the compiled kernels.
    """
    import tempfile

    from ateks.scenario import load_scenario
    from ateks.session import Outputs, run_scenario

    scenario = load_scenario(scenario_path or DEFAULT_WORLD.with_name("scenario1.yaml"))
    run_scenario(scenario, kinect=(160, 120), outputs=Outputs())
    samples: dict[str, list[float]] = {"rtf_full": [], "rtf_recording": [], "rtf_160x120": []}
    chart_step: list[float] = []
    recorded: list[float] = []
    with tempfile.TemporaryDirectory() as folder:
        cases = (
            ("rtf_full", None, Outputs()),
            ("rtf_recording", None, Outputs(rerun=Path(folder) / "run.rrd")),
            ("rtf_160x120", (160, 120), Outputs()),
        )
        for _ in range(repeats):
            for name, kinect, outputs in cases:
                start = time.perf_counter()
                result, _ = run_scenario(scenario, kinect=kinect, outputs=outputs)
                samples[name].append(float(result.time[-1]) / (time.perf_counter() - start))
                chart_step.append(result.chart_seconds / len(result.time) * 1e6)
                if outputs.rerun is not None:
                    recorded.append(outputs.rerun.stat().st_size / 1e3 / float(result.time[-1]))
    figures = {name: float(np.median(values)) for name, values in samples.items()}
    figures["rtf_full_min"] = min(samples["rtf_full"])
    figures["chart_step_us"] = min(chart_step)  # the least disturbed: a VM's noise only adds
    figures["recording_kb_per_sim_s"] = float(np.median(recorded))
    figures["sim_seconds"] = float(result.time[-1])
    figures["tick_640x480_ms"] = float(result.time[1] - result.time[0]) / figures["rtf_full"] * 1e3
    figures["tick_160x120_ms"] = float(result.time[1] - result.time[0]) / figures["rtf_160x120"] * 1e3
    for name, kinect in (("cotenant_slowdown", None), ("cotenant_slowdown_160x120", (160, 120))):
        ratio = cotenant_slowdown(scenario, kinect, repeats)
        if ratio is not None:
            figures[name] = ratio
    return figures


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


def bench_sweep(seeds: int = 32, jobs: int | None = None) -> dict[str, float]:
    """Runs per hour of Scenario 1 swept at 160x120 and at 640x480, start-up and worker imports
    included (what a user waits for): on the local pool of ``jobs`` workers (default: the cores),
    and, when Ray is installed, on a Ray started on this machine (``..._ray``, and its share of
    the local figure)."""
    import importlib.util
    import os
    import tempfile

    from ateks.sweep.command import SweepOutputs, sweep
    from ateks.sweep.plan import grid

    scenario = str(DEFAULT_WORLD.with_name("scenario1.yaml"))
    workers = jobs or os.cpu_count() or 1
    figures: dict[str, float] = {"workers": workers, "seeds": seeds}
    backends = ["local"] + (["ray"] if importlib.util.find_spec("ray") is not None else [])
    for backend in backends:
        tag = "" if backend == "local" else "_ray"
        for width, height in ((160, 120), (640, 480)):
            with tempfile.TemporaryDirectory() as folder:
                runs = grid([scenario], list(range(seeds)), [(width, height)], [()])
                started = time.perf_counter()
                summary = sweep(runs, SweepOutputs(Path(folder)), workers, backend=backend)
                elapsed = time.perf_counter() - started
            figures[f"runs_per_hour_{width}{tag}"] = len(runs) / elapsed * 3600
            figures[f"success_rate_{width}{tag}"] = summary[0]["success_rate"]
            if tag:
                figures[f"ray_over_local_{width}"] = (figures[f"runs_per_hour_{width}{tag}"]
                                                      / figures[f"runs_per_hour_{width}"])  # fmt: skip
    return figures
