"""``ateks bench nav``: fly many generated missions and report success, contact and stuck rates.

Mission ``i`` of a bench with ``--seed S`` is the generated world of seed ``S + i``, flown with that
seed; so any one of them is re-flown, alone, by ``ateks bench nav --set SET --count 1 --seed S+i``
with the same flags. Missions run on a local process pool, one numba thread per worker (two workers
with two threads each run several times slower on two cores than two with one).
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Callable, Iterator
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Literal

from ateks.generate.families import generate_world, option_text

NavSet = Literal["office", "clutter", "shop"]
#: The pose noise of ``--pose-noise``: what a real indoor fix gives (10 cm, 3 degrees).
POSE_NOISE = {"sigma_xy": 0.1, "sigma_theta_deg": 3.0}


@dataclass(frozen=True)
class NavCase:
    """One mission of a bench: which generator, which seed, which options."""

    set: NavSet
    seed: int
    pose_noise: bool = False
    kinect: tuple[int, int] | None = None
    door_width: tuple[float, float] | None = None
    density: float | None = None
    min_side_margin: float | None = None

    def command(self) -> str:
        """The one command that flies this mission again, alone."""
        words = ["ateks bench nav", f"--set {self.set}", "--count 1", f"--seed {self.seed}"]
        if self.pose_noise:
            words.append("--pose-noise")
        if self.kinect is not None:
            words.append(f"--kinect {self.kinect[0]}x{self.kinect[1]}")
        if self.door_width is not None:
            words.append(f"--door-width {self.door_width[0]:g},{self.door_width[1]:g}")
        if self.density is not None:
            words.append(f"--density {self.density:g}")
        if self.min_side_margin is not None:
            words.append(f"--min-side-margin {self.min_side_margin:g}")
        return " ".join(words)

    def generate(self):
        options = {"office": {"door_width": self.door_width},
                   "clutter": {"density": self.density, "min_side_margin": self.min_side_margin},
                   "shop": {}}[self.set]  # fmt: skip
        return generate_world(self.set, self.seed, [option_text(key, value)
                                                    for key, value in options.items() if value is not None])  # fmt: skip


@dataclass(frozen=True)
class NavOutcome:
    case: NavCase
    success: bool
    contact: bool
    reason: str
    sim_time: float
    stats: dict[str, float]


def fly(case: NavCase) -> NavOutcome:
    """Generate the case's world into a temporary folder and fly its mission (no outputs)."""
    from ateks.scenario import load_scenario
    from ateks.session import run_scenario

    generated = case.generate()
    if case.pose_noise:
        generated = replace(generated, scenario={**generated.scenario,
                                                 "sim": {"positioning": dict(POSE_NOISE)}})  # fmt: skip
    with tempfile.TemporaryDirectory(prefix="ateks-nav-") as folder:
        _, scenario_path = generated.write(Path(folder))
        scenario = load_scenario(scenario_path)
        result, _ = run_scenario(scenario, kinect=case.kinect)
    sim_time = float(result.time[-1]) if len(result.time) else 0.0
    return NavOutcome(case, result.success, bool(result.contacts), result.reason, sim_time,
                      generated.stats)  # fmt: skip


def one_thread() -> None:
    import numba

    numba.set_num_threads(1)


def fly_all(cases: list, jobs: int, flyer: Callable = fly) -> Iterator:
    """``flyer`` of every case, ``jobs`` at a time, yielding outcomes in case order."""
    if jobs <= 1:
        yield from map(flyer, cases)
        return
    with ProcessPoolExecutor(max_workers=jobs, initializer=one_thread) as pool:
        yield from pool.map(flyer, cases)


def summarise(outcomes: list[NavOutcome]) -> dict[str, float]:
    """The bench's rate lines: success, contact, stuck (failed without contact), mean time."""
    count = len(outcomes)
    successes = [o for o in outcomes if o.success]
    contacts = sum(o.contact for o in outcomes)
    stuck = sum(1 for o in outcomes if not o.success and not o.contact)
    return {
        "missions": count,
        "success_rate": len(successes) / count,
        "contact_rate": contacts / count,
        "stuck_rate": stuck / count,
        "mean_time_s": sum(o.sim_time for o in successes) / len(successes) if successes else 0.0,
    }


def run_bench(cases: list, jobs: int | None = None, progress: Callable | None = None,
              flyer: Callable = fly) -> list:  # fmt: skip
    """``flyer`` of each case (by default a generated mission, :func:`fly`) on a process pool of
    ``jobs`` workers (default: one per core), ``progress`` told of each outcome as it lands."""
    jobs = jobs or os.cpu_count() or 1
    outcomes = []
    for outcome in fly_all(cases, min(jobs, len(cases)), flyer):
        outcomes.append(outcome)
        if progress is not None:
            progress(outcome)
    return outcomes
