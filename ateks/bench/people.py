"""``ateks bench people``: fly many generated missions among people; success, chair contacts and
the share of moving time spent inside someone's intimate space.

Sets: ``corridor`` (office floors with corridor traffic: people coming toward the chair, people
walking ahead of it, someone stepping out of a door on its way), ``crowd`` (a hall of 6-12 reactive
people crossing the chair's way), ``office`` (office floors with ``--people`` walkers about) and
``scenario5`` (``worlds/teknopark/scenario5.yaml``, Scenario 1 with three people, flown with each
seed). Mission ``i`` of a bench with ``--seed S`` is world ``S + i`` flown with that seed (the one
Teknopark world, for ``scenario5``), re-flown alone by the command each failure prints.
"""

from __future__ import annotations

import tempfile
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Literal

from ateks.bench import nav
from ateks.bench.nav import POSE_NOISE
from ateks.bench.teknopark import with_pose_noise
from ateks.generate.families import generate_world

PeopleSet = Literal["corridor", "crowd", "office", "scenario5"]
PEOPLE_SETS: tuple[str, ...] = PeopleSet.__args__
FAMILY = {"corridor": "corridor-traffic", "crowd": "crowd", "office": "office"}
#: Walkers on an office floor of the ``office`` set.
OFFICE_PEOPLE = 6


@dataclass(frozen=True)
class PeopleCase:
    """One mission of the bench: which set, which seed, which options."""

    set: PeopleSet
    seed: int
    pose_noise: bool = False
    kinect: tuple[int, int] | None = None
    people: int = OFFICE_PEOPLE

    def command(self) -> str:
        """The one command that flies this mission again, alone."""
        words = ["ateks bench people", f"--set {self.set}", "--count 1", f"--seed {self.seed}"]
        if self.pose_noise:
            words.append("--pose-noise")
        if self.kinect is not None:
            words.append(f"--kinect {self.kinect[0]}x{self.kinect[1]}")
        if self.set == "office" and self.people != OFFICE_PEOPLE:
            words.append(f"--people {self.people}")
        return " ".join(words)

    def generate(self):
        options = [f"people={float(self.people)!r}"] if self.set == "office" else []
        return generate_world(FAMILY[self.set], self.seed, options)


@dataclass(frozen=True)
class PeopleOutcome:
    case: PeopleCase
    success: bool
    chair_contact: bool
    person_contacts: int
    reason: str
    sim_time: float
    intimate_s: float
    min_distance: float | None


def fly(case: PeopleCase) -> PeopleOutcome:
    """Generate the case's world into a temporary folder and fly its mission (no outputs)."""
    from ateks.scenario import load_scenario
    from ateks.session import run_scenario

    if case.set == "scenario5":
        result, metrics = run_scenario(_scenario5(case.pose_noise), seed=case.seed, kinect=case.kinect)
        return _outcome(case, result, metrics)
    generated = case.generate()
    if case.pose_noise:
        generated = replace(generated, scenario={**generated.scenario,
                                                 "sim": {"positioning": dict(POSE_NOISE)}})  # fmt: skip
    with tempfile.TemporaryDirectory(prefix="ateks-people-") as folder:
        _, scenario_path = generated.write(Path(folder))
        result, metrics = run_scenario(load_scenario(scenario_path), kinect=case.kinect)
    return _outcome(case, result, metrics)


def _scenario5(pose_noise: bool):
    """Teknopark's Scenario 5, with the 10 cm / 3 degree fix when ``pose_noise``."""
    from ateks.files.resources import WORLDS
    from ateks.scenario import load_scenario

    scenario = load_scenario(WORLDS / "teknopark" / "scenario5.yaml")
    return with_pose_noise(scenario) if pose_noise else scenario


def _outcome(case: PeopleCase, result, metrics) -> PeopleOutcome:
    people = metrics.people if metrics is not None else {}
    return PeopleOutcome(case, result.success, bool(result.contacts), len(result.person_contacts),
                         result.reason, float(result.time[-1]) if len(result.time) else 0.0,
                         people.get("intimate_s", 0.0), people.get("min_distance"))  # fmt: skip


def summarise(outcomes: list[PeopleOutcome]) -> dict[str, float]:
    """The bench's lines: success, chair contacts, time in intimate space over mission time,
    mean time of the successes, person contacts (people who walked into a standing chair)."""
    count = len(outcomes)
    successes = [o for o in outcomes if o.success]
    flown = sum(o.sim_time for o in outcomes)
    gaps = [o.min_distance for o in outcomes if o.min_distance is not None]
    return {
        "missions": count,
        "success_rate": len(successes) / count,
        "chair_contact_rate": sum(o.chair_contact for o in outcomes) / count,
        "intimate_fraction": sum(o.intimate_s for o in outcomes) / flown if flown > 0 else 0.0,
        "mean_time_s": sum(o.sim_time for o in successes) / len(successes) if successes else 0.0,
        "person_contacts": sum(o.person_contacts for o in outcomes),
        "least_distance_m": min(gaps) if gaps else 0.0,
    }


def run_bench(cases: list[PeopleCase], jobs: int | None = None,
              progress: Callable[[PeopleOutcome], None] | None = None) -> list[PeopleOutcome]:  # fmt: skip
    """Fly ``cases`` on a process pool of ``jobs`` workers (default: one per core)."""
    return nav.run_bench(cases, jobs, progress, flyer=fly)
