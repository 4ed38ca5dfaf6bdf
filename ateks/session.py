"""One scenario run with its outputs: the Rerun recording, the figures, the metrics file.

The report is written by a recorder, so it is written from the runner's ``finally``: a run that
crashes or is interrupted with Ctrl-C still leaves a valid recording and the metrics of what ran.
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING

from ateks.chart.schema import TimedEvent
from ateks.faults import Fault, with_faults
from ateks.plant import Plant, SimulatedPlant
from ateks.profiles import DEFAULT_PROFILE
from ateks.record.metrics import Metrics, compute_metrics, mission_leaves
from ateks.record.tick import TickRecord
from ateks.runner import Runner, RunResult
from ateks.scenario import Scenario
from ateks.sim import KinectSpec, SimSpec, Simulation

if TYPE_CHECKING:
    from ateks.building.goals import GoalPlanner


@dataclass(frozen=True)
class Outputs:
    """Where a run writes; ``None`` leaves that output out."""

    rerun: Path | None = None
    plots: Path | None = None
    json: Path | None = None

    @classmethod
    def default(cls, scenario: Scenario, seed: int, base: Path = Path("runs"),
                profile: str = DEFAULT_PROFILE) -> Outputs:  # fmt: skip
        """``base/<scenario>-<seed>``, or ``base/<scenario>-<profile>-<seed>`` for another
        profile than the default, so two profiles' runs sit side by side."""
        tag = "" if profile == DEFAULT_PROFILE else f"-{profile}"
        folder = base / f"{scenario.spec.name}{tag}-{seed}"
        if folder.resolve().parent != base.resolve():
            raise ValueError(f"run folder {folder} is not inside {base}")
        return cls(folder / "run.rrd", folder / "plots", folder / "metrics.json")


class ReportRecorder:
    """Writes metrics (JSON) and the paper's figures when the run closes, however it closed."""

    def __init__(self, scenario: Scenario, outputs: Outputs, profile: str = DEFAULT_PROFILE):
        self.scenario = scenario
        self.outputs = outputs
        self.profile = profile
        self.started = time.perf_counter()
        self.metrics: Metrics | None = None
        #: The goal's planner of this run, whose plans (the first and each replan) the metrics list.
        self.planner: GoalPlanner | None = None

    def record(self, tick: TickRecord) -> None:
        pass

    def close(self, result: RunResult) -> None:
        wall = time.perf_counter() - self.started
        scenario = self.scenario
        if len(result.time) == 0:  # stopped before the first tick: say so, there is nothing else
            self._write_json({"success": False, "reason": result.reason,
                              "interrupted": result.interrupted})  # fmt: skip
            return
        chair = scenario.spec.sim.chair
        self.metrics = compute_metrics(result, scenario.world, scenario.chart, wall_time=wall,
                                       epsilon=scenario.perception.epsilon,
                                       footprint=(chair.length, chair.width),
                                       people=scenario.people)  # fmt: skip
        self._write_json(self.metrics.as_dict())
        if self.outputs.plots is not None:
            from ateks.record.plots import save_run_figures  # matplotlib: only for figures

            save_run_figures(result, scenario.world, mission_leaves(scenario.chart), self.outputs.plots,
                             self._title(), epsilon=scenario.perception.epsilon,
                             footprint=(chair.length, chair.width), people=scenario.people)  # fmt: skip


    def _title(self) -> str:
        name = self.scenario.spec.name
        return name if self.profile == DEFAULT_PROFILE else f"{name} (profile {self.profile})"

    def _write_json(self, metrics: dict) -> None:
        if self.outputs.json is None:
            return
        self.outputs.json.parent.mkdir(parents=True, exist_ok=True)
        report = {"scenario": self.scenario.spec.name, "file": self.scenario.file,
                  "profile": self.profile, **metrics}  # fmt: skip
        if self.planner is not None:
            report["plans"] = self.planner.history
        self.outputs.json.write_text(json.dumps(report, indent=2) + "\n")


class ProgressRecorder:
    """Calls ``update(tick)`` every tick (the CLI's progress bar and lines)."""

    def __init__(self, update: Callable[[TickRecord], None]):
        self.update = update

    def record(self, tick: TickRecord) -> None:
        self.update(tick)

    def close(self, result: RunResult) -> None:
        pass


def run_scenario(scenario: Scenario, *, seed: int | None = None, kinect: tuple[int, int] | None = None,
                 outputs: Outputs = Outputs(), progress: Callable[[TickRecord], None] | None = None,
                 cloud_stride: int = 100,
                 stop_request: Callable[[], str | None] | None = None,
                 faults: Sequence[Fault] = (),
                 events: Sequence[TimedEvent] = (),
                 profile: str | None = None,
                 recorders: Sequence = (),
                 ) -> tuple[RunResult, Metrics | None]:  # fmt: skip
    """Fly a scenario in the simulator and write the requested outputs; ``faults`` are injected
    on top of the scenario's own, ``events`` sent on top of its timeline; ``profile`` replaces
    the scenario's; ``recorders`` (a bag's, say) get every tick too."""
    spec = sim_spec(scenario, kinect)
    seed = scenario.spec.seed if seed is None else seed
    simulation = Simulation(scenario.world, spec, seed=seed, people=scenario.people)
    plant = with_faults(SimulatedPlant(simulation), [*scenario.spec.faults, *faults],
                        scenario.world, seed)  # fmt: skip
    return fly(scenario, plant, spec, outputs=outputs, progress=progress, cloud_stride=cloud_stride,
               stop_request=stop_request, events=events, profile=profile, recorders=recorders)  # fmt: skip


def sim_spec(scenario: Scenario, kinect: tuple[int, int] | None = None) -> SimSpec:
    """The scenario's simulated chair, with the Kinect at ``kinect`` (width, height) if given."""
    spec = scenario.spec.sim
    if kinect is None:
        return spec
    width, height = kinect
    return spec.model_copy(update={"kinect": KinectSpec.model_validate(
        {**spec.kinect.model_dump(), "width": width, "height": height})})  # fmt: skip


def fly(scenario: Scenario, plant: Plant, spec: SimSpec, *, outputs: Outputs = Outputs(),
        progress: Callable[[TickRecord], None] | None = None, cloud_stride: int = 100,
        stop_request: Callable[[], str | None] | None = None, events: Sequence[TimedEvent] = (),
        profile: str | None = None, recorders: Sequence = ()) -> tuple[RunResult, Metrics | None]:  # fmt: skip
    """Fly a scenario's chart and mission on any plant (the simulator, a recorded bag) and write
    the requested outputs; ``spec`` describes the chair's sensors; ``recorders`` are added."""
    profile = scenario.spec.profile if profile is None else profile
    report = ReportRecorder(scenario, outputs, profile)
    # A goal mission's planner and plan are the run's own: a replan closes doors and adds nodes.
    planner = report.planner = scenario.planner.fresh() if scenario.planner is not None else None
    plan = scenario.plan and replace(scenario.plan, nodes=dict(scenario.plan.nodes))
    recorders = list(recorders)
    if outputs.rerun is not None:
        from ateks.record.rerun_recorder import RerunRecorder  # rerun: only for a recording

        recorders.append(RerunRecorder(outputs.rerun, scenario.world, scenario.chart, spec,
                                       scenario.perception, cloud_stride=cloud_stride,
                                       profile=profile, plan=plan, planner=planner,
                                       people=scenario.people))  # fmt: skip
    if progress is not None:
        recorders.append(ProgressRecorder(progress))
    recorders.append(report)
    runner = Runner(scenario.chart, plant, scenario.mission, scenario.start,
                    world=scenario.world, perception=scenario.perception, recorders=tuple(recorders),
                    time_limit=scenario.spec.time_limit, stop_request=stop_request,
                    events=[*scenario.spec.events, *events], profile=profile,
                    plan=plan, planner=planner)  # fmt: skip
    result = runner.run()
    return result, report.metrics
