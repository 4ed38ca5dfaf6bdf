"""Scenario files: a world, a chart, a start pose, the mission legs and a seed, checked together."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from ateks.behavior import Behavior
from ateks.building.annotations import load_annotations
from ateks.building.goals import Goal, GoalPlanner, PlanError
from ateks.building.graph import build_graph
from ateks.chart.checks import outside_events
from ateks.chart.data import ChartData
from ateks.chart.loader import Chart, load_chart
from ateks.chart.schema import TimedEvent
from ateks.faults import Fault, fault_problems
from ateks.files.diagnostics import InputError
from ateks.files.yamlsource import (
    YamlDocument,
    load_yaml,
    referenced_file,
    validate,
    validation_diagnostics,
    validation_message,
)
from ateks.geometry import Pose2D
from ateks.mission import Leg, MissionPlan
from ateks.perception import PerceptionParams
from ateks.plan import BuildingPlan
from ateks.profiles import DEFAULT_PROFILE, PROFILES, Profile, profile_problems, rebind, variants
from ateks.sim.obstacles import Obstacles, compile_obstacles
from ateks.sim.raycast import footprint_distance
from ateks.sim.simulation import SimSpec
from ateks.sim.walkers import PersonSpec, Walker, walkers_of
from ateks.sim.world import Coordinate, NodeName, WorldFile, load_world


class StartPose(BaseModel):
    """Where the chair starts: a node (optionally with a heading) or explicit coordinates."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    node: NodeName | None = None
    x: Coordinate | None = None
    y: Coordinate | None = None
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
    time_limit: float = Field(600.0, gt=0, le=86_400, description="simulated seconds before the run fails")
    perception: dict[str, Any] = Field(
        default_factory=dict, description="PerceptionParams overrides"
    )
    sim: SimSpec = Field(default_factory=SimSpec, description="chair and sensor specs")
    profile: Profile = Field(DEFAULT_PROFILE, description="behavior profile: default (ours) or "
                             "paper (the paper's method); a leg's own profile wins for its leg")
    mission: list[Leg] | None = Field(None, min_length=1, description="the legs to fly (or goal:)")
    goal: Goal | None = Field(None, description="where to go; the legs are planned on the building "
                              "graph (instead of mission:)")
    annotations: str | None = Field(None, description="annotations file for the building graph "
                                    "(room and door names, nodes, closed doors)")
    faults: list[Fault] = Field(default_factory=list, max_length=100,
                                description="sensor and actuator faults to inject (ateks.faults)")
    events: list[TimedEvent] = Field(default_factory=list, max_length=1000,
                                     description="outside events sent at simulated times")
    people: list[PersonSpec] = Field(default_factory=list, max_length=200,
                                     description="people who walk through the world (docs/people.md)")

    @field_validator("name")
    @classmethod
    def _one_folder_name(cls, name: str) -> str:
        """A run's outputs go to ``OUT/<name>-<seed>``: the name must not lead out of OUT."""
        if (name in ("", ".", "..") or "/" in name or "\\" in name or not name.isprintable()
                or len(name) > 100):  # fmt: skip
            raise ValueError("the name is a run's folder name: printable, at most 100 "
                             "characters, no / or \\, not . or ..")
        return name

    @model_validator(mode="after")
    def _mission_or_goal(self) -> ScenarioFile:
        if (self.mission is None) == (self.goal is None):
            raise ValueError("give either mission: (the legs) or goal: (where to go), not both")
        if self.annotations is not None and self.goal is None:
            raise ValueError("annotations: name places for a goal: mission; this one gives mission:")
        return self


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
    #: With a goal: the planner (which plans again when a door fails) and the plan the behaviors
    #: see (detected doors and corridors, planned nodes); else None, and the world's plan is used.
    planner: GoalPlanner | None = None
    plan: BuildingPlan | None = None
    #: The people, their routes in world coordinates.
    people: tuple[Walker, ...] = ()


def _leg_params_problems(doc: YamlDocument, mission: MissionPlan, chart: Chart) -> list:
    """Each leg's ``params`` must name behaviors of the chart and validate against their Params."""
    problems = []
    bound = {}
    found = [variants(profile) for profile in PROFILES]
    for cls, params in chart.behaviors.values():
        bound[cls.name] = (cls, params)
        for variant in (by_name[cls.name] for by_name in found if cls.name in by_name):
            bound[variant.name] = (variant, params)  # a leg may tune what a profile runs instead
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
                rebind(cls, params, overrides)
            except ValidationError as exc:
                problems.extend(validation_diagnostics(doc, exc, cls.Params, base=base))
    return problems


def _entered_behaviors(chart: Chart, state: str) -> list[type[Behavior]]:
    """The behaviors a transition into ``state`` starts: its own, then down its initial children
    (every region of a parallel state)."""
    node = chart.nodes[state]
    found = [chart.behaviors[state][0]] if state in chart.behaviors else []
    children = node.children if node.spec.parallel else (node.initial_child,) if node.children else ()
    for child in children:
        found.extend(_entered_behaviors(chart, child))
    return found


def _leg_target_problems(doc: YamlDocument, mission: MissionPlan, chart: Chart) -> list:
    """Each leg gives what the behaviors its ``start_<kind>`` starts need (``leg_needs``)."""
    entered: dict[str, set[type[Behavior]]] = {}
    for node in chart.nodes.values():
        for outcome, _, route in node.routes("outcomes"):
            if route.target in chart.nodes:
                entered.setdefault(outcome, set()).update(_entered_behaviors(chart, route.target))
    problems = []
    for index, leg in enumerate(mission.legs):
        for cls in sorted(entered.get(leg.event(), ()), key=lambda c: c.name):
            missing = [need for need in cls.leg_needs if getattr(leg, need, None) is None]
            if missing:
                problems.append(doc.diagnostic(("mission", index), f"a {leg.kind!r} leg needs "
                                f"{' and '.join(missing)} (for behavior {cls.name!r})"))  # fmt: skip
    return problems


def timeline_problems(doc: YamlDocument, events: list[TimedEvent], chart: Chart) -> list:
    """Each timed event is routed by some ``on:`` of the chart and sets declared data only."""
    routed = outside_events(chart.nodes)
    data = ChartData(chart.data)
    problems = []
    for index, timed in enumerate(events):
        if timed.event not in routed:
            listing = ", ".join(sorted(routed)) or "none"
            problems.append(doc.diagnostic(("events", index, "event"), f"chart {chart.name!r} "
                            f"routes no {timed.event!r} under on: (routed: {listing})"))  # fmt: skip
        for key, value in timed.data.items():
            try:
                data.check(key, value)
            except (KeyError, ValueError) as exc:
                problems.append(doc.diagnostic(("events", index, "data", key), exc.args[0],
                                               key=isinstance(exc, KeyError)))  # fmt: skip
    return problems


def load_scenario(
    path: str | Path, behaviors: Mapping[str, type[Behavior]] | None = None
) -> Scenario:
    """Load a scenario and everything it names; raises :class:`InputError` with every problem."""
    return check_scenario_document(load_yaml(path), behaviors)


def check_scenario_document(
    doc: YamlDocument, behaviors: Mapping[str, type[Behavior]] | None = None
) -> Scenario:
    problems: list = []
    try:
        spec = validate(doc, ScenarioFile)
    except InputError as error:
        spec, problems = None, list(error.diagnostics)
    # The world and chart are checked even when the scenario itself has problems, so that one
    # `ateks check` lists everything at once.
    data = doc.data if isinstance(doc.data, dict) else {}
    paths = {}
    for key in ("world", "chart"):
        if isinstance(data.get(key), str):
            paths[key], found = referenced_file(doc, (key,), data[key])
            problems.extend(found)
    world = chart = None
    if paths.get("world") is not None:
        try:
            world = load_world(paths["world"])
        except InputError as error:
            problems.extend(error.diagnostics)
    if paths.get("chart") is not None:
        try:
            chart = load_chart(paths["chart"], behaviors)
        except InputError as error:
            problems.extend(error.diagnostics)
    if problems or spec is None or world is None or chart is None:
        raise InputError(problems)
    planner = plan = None
    nodes = world.nodes
    perception = None
    try:
        perception = PerceptionParams.model_validate(
            {**PerceptionParams().model_dump(), **spec.perception}
        )
    except ValidationError as exc:
        problems.append(doc.diagnostic(("perception",), validation_message(exc)))
    if spec.goal is not None:
        planner, plan = _planned(doc, spec, world)
        mission = MissionPlan(legs=planner.last.legs)
        nodes = plan.nodes
    else:
        mission = MissionPlan(legs=spec.mission)
        for (index, key), message in mission.problems(world, perception):
            problems.append(doc.diagnostic(("mission", index, key), message))
    problems.extend(_leg_params_problems(doc, mission, chart))
    problems.extend(_leg_target_problems(doc, mission, chart))
    problems.extend(doc.diagnostic(("profile",) if "profile" in data else (), message)
                    for message in profile_problems(chart, spec.profile))  # fmt: skip
    for index, leg in enumerate(mission.legs):
        if leg.profile is not None and leg.profile != spec.profile:
            problems.extend(doc.diagnostic(("mission", index, "profile"), message)
                            for message in profile_problems(chart, leg.profile))  # fmt: skip
    routed = {outcome for node in chart.nodes.values() for outcome in node.routed()}
    for index, leg in enumerate(mission.legs):
        if leg.event() not in routed:
            problems.append(doc.diagnostic(("mission", index, "kind"),
                            f"chart {chart.name!r} routes no {leg.event()!r}: no state can fly a "
                            f"{leg.kind!r} leg"))  # fmt: skip
    problems.extend(timeline_problems(doc, spec.events, chart))
    sonar_names = [mount.name for mount in spec.sim.sonar.mounts]
    for index, key, message in fault_problems(spec.faults, world, sonar_names):
        problems.append(doc.diagnostic(("faults", index, key), message))
    if spec.start.node is not None and spec.start.node not in nodes:
        problems.append(
            doc.diagnostic(("start", "node"), f"no node {spec.start.node!r} in the world")
        )
    obstacles = compile_obstacles(world)
    problems.extend(_people_problems(doc, spec.people, obstacles, nodes))
    if spec.start.node is None or spec.start.node in nodes:
        problems.extend(_start_problems(doc, spec, world, obstacles, nodes))
    if problems:
        raise InputError(problems)
    start = _start_pose(spec, nodes)
    people = walkers_of(spec.people, nodes)
    return Scenario(doc.file, spec, world, chart, mission, perception, start, planner, plan, people)


def _people_problems(doc: YamlDocument, people: list[PersonSpec], obstacles: Obstacles,
                     nodes: Mapping[str, tuple[float, float]]) -> list:  # fmt: skip
    """Every route point names a node, and a person standing there clears every wall and obstacle
    that reaches as high as the person."""
    problems = []
    names = [person.name for person in people if person.name is not None]
    for index, person in enumerate(people):
        if person.name is not None and names.count(person.name) > 1:
            problems.append(doc.diagnostic(("people", index, "name"), f"two people are called "
                                           f"{person.name!r}"))  # fmt: skip
        blocking = np.flatnonzero(obstacles.z[:, 0] < person.height)
        for step, point in enumerate(person.route):
            where = ("people", index, "route", step)
            if isinstance(point, str):
                if point not in nodes:
                    problems.append(doc.diagnostic(where, f"no node {point!r} in the world"))
                    continue
                point = nodes[point]
            if not len(blocking):
                continue
            gaps = footprint_distance(obstacles, blocking, np.asarray(point, float))
            nearest = int(np.argmin(gaps))
            if gaps[nearest] < person.radius:
                label = obstacles.labels[blocking[nearest]]
                problems.append(doc.diagnostic(where, f"[{point[0]:g}, {point[1]:g}] is inside {label} "
                                f"or nearer to it than the person's radius ({person.radius:g} m)"))  # fmt: skip
    return problems


def _start_problems(doc: YamlDocument, spec: ScenarioFile, world: WorldFile, obstacles: Obstacles,
                    nodes: Mapping[str, tuple[float, float]]) -> list:  # fmt: skip
    """The chair starts inside the walls' outline, its footprint clear of every wall and obstacle
    it would collide with: otherwise the run is a collision at 0 s."""
    start, chair = _start_pose(spec, nodes), spec.sim.chair
    where = ("start", "node") if spec.start.node is not None else ("start",)
    corners = np.array([point for wall in world.walls for point in wall.points], float).reshape(-1, 2)
    if len(corners):
        (x0, y0), (x1, y1) = corners.min(axis=0), corners.max(axis=0)
        if not (x0 <= start.x <= x1 and y0 <= start.y <= y1):
            return [doc.diagnostic(where, f"the start ({start.x:g}, {start.y:g}) is outside the "
                                   f"building (its walls span x {x0:g}..{x1:g}, y {y0:g}..{y1:g})")]  # fmt: skip
    hit = obstacles.overlapped_by(start.x, start.y, start.theta, chair.length, chair.width, chair.height)
    if not len(hit):
        return []
    names = ", ".join(dict.fromkeys(obstacles.labels[k] for k in hit))
    return [doc.diagnostic(where, f"the chair's {chair.length:g} x {chair.width:g} m footprint at "
                           f"({start.x:g}, {start.y:g}, {spec.start.theta_deg:g} deg) overlaps {names}: "
                           "the run would start in a collision")]  # fmt: skip


def _start_pose(spec: ScenarioFile, nodes: Mapping[str, tuple[float, float]]) -> Pose2D:
    if spec.start.node is not None:
        x, y = nodes[spec.start.node]
    else:
        x, y = spec.start.x, spec.start.y
    return Pose2D(x, y, math.radians(spec.start.theta_deg))


def _planned(doc: YamlDocument, spec: ScenarioFile, world: WorldFile) -> tuple[GoalPlanner, BuildingPlan]:
    """The goal planned on the world's building graph (with the scenario's annotations): the
    planner, holding the first plan, and the plan the behaviors see. Problems are InputErrors
    located in the scenario (the goal, the start) or the annotations file."""
    annotations = None
    if spec.annotations is not None:
        path, found = referenced_file(doc, ("annotations",), spec.annotations)
        if found:
            raise InputError(found)
        notes, annotations = load_annotations(path)
    try:
        graph, found = build_graph(world, annotations)
    except ValueError as error:  # a world with no walls
        raise InputError([doc.diagnostic(("goal",), f"cannot plan a goal: {error}")]) from None
    if found:
        raise InputError([notes.diagnostic(loc, message) for loc, message in found])
    planner = GoalPlanner(graph, spec.goal, spec.sim.chair.width, chair_length=spec.sim.chair.length)
    if spec.start.node is not None and spec.start.node not in graph.nodes:
        raise InputError([doc.diagnostic(("start", "node"), f"no node {spec.start.node!r} in the "
                                         "world or its annotations")])  # fmt: skip
    start = _start_pose(spec, graph.nodes)
    try:
        planned = planner.plan((start.x, start.y))
    except PlanError as error:
        raise InputError([doc.diagnostic(error.key, str(error))]) from None
    return planner, graph.building_plan(planned.nodes)
