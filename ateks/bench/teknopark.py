"""``ateks bench teknopark``: Scenarios 1 and 2 over many seeds, accomplished and contact rates."""

from __future__ import annotations

import os
from concurrent.futures import ProcessPoolExecutor
from dataclasses import replace

from ateks.bench.nav import POSE_NOISE, one_thread


def with_pose_noise(scenario):
    """``scenario`` with the 10 cm / 3 degree fix of ``--pose-noise``."""
    sim = scenario.spec.sim
    noisy = sim.model_copy(update={"positioning": sim.positioning.model_copy(update=POSE_NOISE)})
    return replace(scenario, spec=scenario.spec.model_copy(update={"sim": noisy}))


def _fly_teknopark(args: tuple[str, int, bool]) -> tuple[str, int, bool, bool, bool, str]:
    from ateks.files.resources import WORLDS
    from ateks.scenario import load_scenario
    from ateks.session import run_scenario

    name, seed, pose_noise = args
    scenario = load_scenario(WORLDS / "teknopark" / f"{name}.yaml")
    result, _ = run_scenario(with_pose_noise(scenario) if pose_noise else scenario, seed=seed)
    return name, seed, pose_noise, result.success, bool(result.contacts), result.reason


def teknopark_rates(seeds: int, pose_noise: bool, jobs: int | None = None) -> list[tuple]:
    """Scenarios 1 and 2 over seeds 0..seeds-1: (scenario, seed, pose_noise, success, contact,
    reason) per run, on a local process pool."""
    cases = [(name, seed, pose_noise)
             for name in ("scenario1", "scenario2") for seed in range(seeds)]  # fmt: skip
    jobs = jobs or os.cpu_count() or 1
    with ProcessPoolExecutor(max_workers=jobs, initializer=one_thread) as pool:
        return list(pool.map(_fly_teknopark, cases))
