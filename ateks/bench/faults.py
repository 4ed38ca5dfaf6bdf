"""``ateks bench faults``: Scenarios 1 and 2 x seeds x every built-in fault, contacts counted.

Each fault lasts long enough to matter: the Kinect goes dark for 3 s from 8 s on (the chair is
moving in the first room), the fix freezes, turns NaN or is 10 cm off for 20 s from 5 s on
(through the first door), the front-right sonar goes deaf, and pose noise, sonar drop-out, wheel
slip and a late actuator last the whole run.
"""

from __future__ import annotations

import os
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass

from pydantic import TypeAdapter

from ateks.faults import Fault

BENCH_FAULTS: dict[str, dict] = {
    "kinect_blackout": {"kind": "kinect_blackout", "at": 8.0, "duration": 3.0},
    "fix_freeze": {"kind": "fix_freeze", "at": 5.0, "duration": 20.0},
    "fix_nan": {"kind": "fix_nan", "at": 5.0, "duration": 20.0},
    "sonar_stuck": {"kind": "sonar_stuck", "sonar": "front_right", "range": 5.0},
    "sonar_dropout": {"kind": "sonar_dropout", "probability": 0.3},
    "pose_noise": {"kind": "pose_noise", "sigma_xy": 0.1, "sigma_theta_deg": 3.0},
    "fix_bias": {"kind": "fix_bias", "dx": 0.07, "dy": -0.07, "at": 5.0, "duration": 20.0},
    "wheel_slip": {"kind": "wheel_slip", "factor": 1.15},
    "actuator_delay": {"kind": "actuator_delay", "seconds": 0.2},
}
SCENARIOS = ("scenario1", "scenario2")


@dataclass(frozen=True)
class FaultRun:
    scenario: str
    seed: int
    fault: str
    accomplished: bool
    contact: bool
    reason: str


def _fly(args: tuple[str, int, str]) -> FaultRun:
    from ateks.files.resources import WORLDS
    from ateks.scenario import load_scenario
    from ateks.session import run_scenario

    name, seed, fault = args
    scenario = load_scenario(WORLDS / "teknopark" / f"{name}.yaml")
    injected = TypeAdapter(Fault).validate_python(BENCH_FAULTS[fault])
    result, _ = run_scenario(scenario, seed=seed, faults=[injected])
    return FaultRun(name, seed, fault, result.success, bool(result.contacts), result.reason)


def fault_runs(seeds: int, faults: list[str] | None = None, jobs: int | None = None) -> list[FaultRun]:
    """Every scenario x seed 0..seeds-1 x fault, on a local process pool (one numba thread each)."""
    from ateks.bench.nav import one_thread

    cases = [(name, seed, fault) for fault in (faults or list(BENCH_FAULTS))
             for name in SCENARIOS for seed in range(seeds)]  # fmt: skip
    jobs = min(jobs or os.cpu_count() or 1, len(cases))
    with ProcessPoolExecutor(max_workers=jobs, initializer=one_thread) as pool:
        return list(pool.map(_fly, cases))
