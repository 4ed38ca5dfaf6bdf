"""``ateks bench goals``: goal missions between random reachable points of a world, flown.

Mission ``i`` of a bench with ``--seed S`` draws its start, heading and goal from seed ``S + i``:
a start where the chair can turn on the spot (``START_CLEARANCE``), a goal with the planner's
clearance, at least ``min_distance`` apart in a straight line, with an open route between them
(drawn again until the planner finds one). So any mission is re-flown alone by ``ateks bench
goals WORLD --count 1 --seed S+i``.
"""

from __future__ import annotations

import json
import math
import os
import tempfile
from concurrent.futures import ProcessPoolExecutor
from contextlib import nullcontext
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ateks.bench.nav import one_thread
from ateks.building.goals import Goal, GoalPlanner, PlanError
from ateks.building.graph import BuildingGraph
from ateks.files.resources import DEFAULT_CHART

#: A start's clearance: the footprint (1.10 x 0.65 m) fits at any heading within 0.64 m.
START_CLEARANCE = 0.7
#: A goal's clearance: a little more than the planner's least, so the chair may arrive at any heading.
GOAL_CLEARANCE = 0.6
DRAWS = 200


@dataclass(frozen=True)
class GoalCase:
    """One mission of the bench: the world (and annotations) and the seed that draws it."""

    world: str
    seed: int
    annotations: str | None = None
    min_distance: float = 8.0

    def command(self) -> str:
        words = ["ateks bench goals", self.world, "--count 1", f"--seed {self.seed}"]
        if self.annotations is not None:
            words.append(f"--annotations {self.annotations}")
        if self.min_distance != 8.0:
            words.append(f"--min-distance {self.min_distance:g}")
        return " ".join(words)


@dataclass(frozen=True)
class GoalOutcome:
    case: GoalCase
    success: bool
    contact: bool
    reason: str
    sim_time: float
    distance: float


def draw_mission(graph: BuildingGraph, seed: int, min_distance: float, chair_width: float,
                 chair_length: float = 1.10) -> tuple[tuple[float, float, float], tuple[float, float]]:  # fmt: skip
    """A start pose (x, y, heading in degrees) and a goal point with an open route between them;
    a ValueError when ``DRAWS`` draws find none."""
    rng = np.random.default_rng(seed)
    clearance, labels = graph.raster.clearance, graph.labels
    starts = np.argwhere((labels > 0) & (clearance >= START_CLEARANCE))
    goals = np.argwhere((labels > 0) & (clearance >= GOAL_CLEARANCE))
    if len(starts) == 0:
        raise ValueError("no place in the world where the chair can turn on the spot")
    for _ in range(DRAWS):
        start = graph.raster.centre(*starts[rng.integers(len(starts))])
        points = np.array([graph.raster.centre(*cell) for cell in goals[rng.integers(len(goals), size=64)]])
        far = points[np.hypot(*(points - start).T) >= min_distance]
        heading = float(rng.uniform(-180.0, 180.0))
        for goal in far[:4]:
            target = (round(float(goal[0]), 3), round(float(goal[1]), 3))
            try:
                GoalPlanner(graph, Goal(x=target[0], y=target[1]), chair_width,
                            chair_length=chair_length).plan(start)  # fmt: skip
            except PlanError:
                continue
            return (round(start[0], 3), round(start[1], 3), round(heading, 1)), target
    raise ValueError(f"no two reachable points {min_distance:g} m apart in {DRAWS} draws")


def scenario_data(case: GoalCase, world: Path, annotations: Path | None, start, goal) -> dict:
    data = {"name": f"{Path(case.world).parent.name or 'world'}-goal-{case.seed}",
            "description": f"bench goals mission {case.seed}", "world": str(world.resolve()),
            "chart": str(DEFAULT_CHART), "seed": case.seed,
            "start": {"x": start[0], "y": start[1], "theta_deg": start[2]},
            "time_limit": 600, "goal": {"x": goal[0], "y": goal[1]}}  # fmt: skip
    if annotations is not None:
        data["annotations"] = str(annotations.resolve())
    return data


def fly(case: GoalCase) -> GoalOutcome:
    """Draw the case's mission on its world's graph and fly it (no outputs)."""
    from ateks.building.annotations import load_annotations
    from ateks.building.graph import build_graph
    from ateks.files.resources import builtin
    from ateks.scenario import load_scenario
    from ateks.session import run_scenario
    from ateks.sim.chair import ChairSpec
    from ateks.sim.world import load_world

    world_path = builtin(Path(case.world))
    notes_path = builtin(Path(case.annotations)) if case.annotations else None
    notes = load_annotations(notes_path)[1] if notes_path else None
    graph, _ = build_graph(load_world(world_path), notes)
    try:
        chair = ChairSpec()
        start, goal = draw_mission(graph, case.seed, case.min_distance, chair.width, chair.length)
    except ValueError as error:  # the world has no such mission: a failure with its reason
        return GoalOutcome(case, False, False, f"no mission drawn: {error}", 0.0, 0.0)
    with tempfile.TemporaryDirectory(prefix="ateks-goals-") as folder:
        path = Path(folder) / "scenario.yaml"
        path.write_text(json.dumps(scenario_data(case, world_path, notes_path, start, goal)))
        result, _ = run_scenario(load_scenario(path))
    sim_time = float(result.time[-1]) if len(result.time) else 0.0
    distance = math.dist(start[:2], goal)
    return GoalOutcome(case, result.success, bool(result.contacts), result.reason, sim_time, distance)


def run_goals(cases: list[GoalCase], jobs: int | None = None, progress=None) -> list[GoalOutcome]:
    """Fly ``cases`` on a process pool of ``jobs`` workers (default: one per core), in order."""
    jobs = min(jobs or os.cpu_count() or 1, len(cases))
    outcomes = []
    with ProcessPoolExecutor(jobs, initializer=one_thread) if jobs > 1 else nullcontext() as pool:
        for outcome in (pool.map(fly, cases) if pool is not None else map(fly, cases)):
            outcomes.append(outcome)
            if progress is not None:
                progress(outcome)
    return outcomes
