"""Scenario files: a world, a chart, a start pose, the mission legs and a seed, checked together."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from ateks.behavior import Behavior
from ateks.chart.loader import Chart, load_chart
from ateks.diagnostics import InputError
from ateks.geometry import Pose2D
from ateks.mission import Leg, MissionPlan
from ateks.perception import PerceptionParams
from ateks.sim.simulation import SimSpec
from ateks.sim.world import NodeName, WorldFile, load_world
from ateks.yamlsource import YamlDocument, load_yaml, validate, validation_diagnostics


class StartPose(BaseModel):
    """Where the chair starts: a node (optionally with a heading) or explicit coordinates."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    node: NodeName | None = None
    x: float | None = None
    y: float | None = None
    theta_deg: float = 0.0

    @model_validator(mode="after")
    def _node_or_xy(self) -> StartPose:
        if (self.node is None) == (self.x is None or self.y is None):
            raise ValueError("give either node or both x and y")
        return self


class ScenarioFile(BaseModel):
    """The whole scenario file; paths are relative to the scenario file itself."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    name: str
    description: str = ""
    world: str = Field(description="world file")
    chart: str = Field(description="chart file")
    seed: int = Field(0, ge=0)
    start: StartPose
    time_limit: float = Field(600.0, gt=0, description="simulated seconds before the run fails")
    perception: dict[str, Any] = Field(
        default_factory=dict, description="PerceptionParams overrides"
    )
    sim: SimSpec = Field(default_factory=SimSpec, description="chair and sensor specs")
    mission: list[Leg] = Field(min_length=1)


@dataclass(frozen=True)
class Scenario:
    """A loaded scenario with its world, chart and mission resolved and cross-checked."""

    file: str
    spec: ScenarioFile
    world: WorldFile
    chart: Chart
    mission: MissionPlan
    perception: PerceptionParams
    start: Pose2D


def _leg_params_problems(doc: YamlDocument, mission: MissionPlan, chart: Chart) -> list:
    """Each leg's ``params`` must name behaviors of the chart and validate against their Params."""
    problems = []
    bound = {cls.name: (cls, params) for cls, params in chart.behaviors.values()}
    for index, leg in enumerate(mission.legs):
        for name, overrides in leg.params.items():
            base = ("mission", index, "params", name)
            if name not in bound:
                known = ", ".join(sorted(bound))
                problems.append(doc.diagnostic(base, f"chart {chart.name!r} runs no behavior {name!r} "
                                                     f"(it runs: {known})", key=True))  # fmt: skip
                continue
            cls, params = bound[name]
            try:
                cls.Params.model_validate({**params.model_dump(), **overrides})
            except ValidationError as exc:
                problems.extend(validation_diagnostics(doc, exc, cls.Params, base=base))
    return problems


def load_scenario(
    path: str | Path, behaviors: Mapping[str, type[Behavior]] | None = None
) -> Scenario:
    """Load a scenario and everything it names; raises :class:`InputError` with every problem."""
    return check_scenario_document(load_yaml(path), behaviors)


def check_scenario_document(
    doc: YamlDocument, behaviors: Mapping[str, type[Behavior]] | None = None
) -> Scenario:
    spec = validate(doc, ScenarioFile)
    base = Path(doc.file).parent
    problems = []
    world = chart = None
    for key in ("world", "chart"):
        if not (base / getattr(spec, key)).is_file():
            problems.append(doc.diagnostic((key,), f"no such file: {base / getattr(spec, key)}"))
    if problems:
        raise InputError(problems)
    nested: list = []
    try:
        world = load_world(base / spec.world)
    except InputError as error:
        nested.extend(error.diagnostics)
    try:
        chart = load_chart(base / spec.chart, behaviors)
    except InputError as error:
        nested.extend(error.diagnostics)
    if nested:
        raise InputError(nested)
    mission = MissionPlan(legs=spec.mission)
    for (index, key), message in mission.problems(world):
        problems.append(doc.diagnostic(("mission", index, key), message))
    problems.extend(_leg_params_problems(doc, mission, chart))
    routed = {outcome for node in chart.nodes.values() for outcome in node.spec.outcomes}
    for index, leg in enumerate(mission.legs):
        if leg.event() not in routed:
            problems.append(doc.diagnostic(("mission", index, "kind"),
                            f"chart {chart.name!r} routes no {leg.event()!r}: no state can fly a "
                            f"{leg.kind!r} leg"))  # fmt: skip
    try:
        perception = PerceptionParams.model_validate(
            {**PerceptionParams().model_dump(), **spec.perception}
        )
    except ValueError as exc:
        problems.append(doc.diagnostic(("perception",), str(exc).splitlines()[0]))
    if spec.start.node is not None and spec.start.node not in world.nodes:
        problems.append(
            doc.diagnostic(("start", "node"), f"no node {spec.start.node!r} in the world")
        )
    if problems:
        raise InputError(problems)
    if spec.start.node is not None:
        x, y = world.nodes[spec.start.node]
    else:
        x, y = spec.start.x, spec.start.y
    start = Pose2D(x, y, math.radians(spec.start.theta_deg))
    return Scenario(doc.file, spec, world, chart, mission, perception, start)
