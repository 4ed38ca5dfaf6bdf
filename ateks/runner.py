"""The deterministic tick loop: sense -> perceive -> behave -> chart -> actuate -> record.

Each tick the runner steps the behaviors of the active leaf states, turns their outcomes (and
expired timeouts, and the outside events due: the timeline's, :meth:`Runner.send`'s, ``emit:``'s)
into chart events and lets the chart run to completion; behaviors of states entered during the
tick are stepped in the same tick, so a transition costs no control period. The
highest-priority command of the active behaviors drives the plant.
"""

from __future__ import annotations

import inspect
import threading
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from pydantic import BaseModel

from ateks.behavior import Behavior, BehaviorContext, Command, Observation, PerceptionCache
from ateks.chart.checks import outside_events
from ateks.chart.compiler import done_event
from ateks.chart.data import ChartData, DataChange
from ateks.chart.loader import Chart
from ateks.chart.runtime import ChartRuntime
from ateks.chart.schema import TIMEOUT, TimedEvent
from ateks.chart.scope import Scope
from ateks.geometry import Pose2D
from ateks.mission import Leg, MissionCursor, MissionPlan
from ateks.navigation.localization import Odometry, PoseFilter
from ateks.perception import NearFieldMemory, PerceptionParams
from ateks.perception.closing import ClosingEchoes
from ateks.perception.memory import sonar_audible
from ateks.perception.movers import MoverTracker
from ateks.perception.plan_walls import PlanWallEvidence
from ateks.plan import BuildingPlan
from ateks.plant import EndOfData, Plant
from ateks.profiles import DEFAULT_PROFILE, PROFILES, rebind, variants
from ateks.readings import PlantFrame
from ateks.record.tick import ChartEvent, Recorder, RunResult, StateInterval, TickRecord
from ateks.sim.world import WorldFile

if TYPE_CHECKING:
    from ateks.building.goals import GoalPlanner

#: Remembered cells this much beyond a person's radius in the tracker were that person [m].
FORGET_MARGIN = 0.1
#: Chart steps one tick may take before the runner calls it a livelock.
MAX_MICROSTEPS = 32


class Fault(RuntimeError):
    """A behavior or the chart failed during a run; the run ends with this reason."""


@dataclass
class _Active:
    behavior: Behavior | None
    entered: float
    command: Command | None = None
    stepped: bool = False


@dataclass(frozen=True)
class _Pending:
    """An event waiting for the chart: ``origin`` raised it (None: from outside, routed by on:)."""

    event: str
    origin: str | None
    source: str
    data: tuple[tuple[str, Any], ...] = ()


@dataclass
class _History:
    """What the result keeps of each tick: numbers only, so a long run stays small."""

    rows: list[tuple[float, ...]] = field(default_factory=list)
    drivers: list[str | None] = field(default_factory=list)
    events: list[ChartEvent] = field(default_factory=list)
    intervals: list[StateInterval] = field(default_factory=list)
    data_changes: list[DataChange] = field(default_factory=list)
    people: list[np.ndarray] = field(default_factory=list)
    legs: list = field(default_factory=list)

    def add(self, tick: TickRecord) -> None:
        t, e = tick.true_pose, tick.pose_estimate
        self.rows.append((tick.time, t.x, t.y, t.theta, e.x, e.y, e.theta, tick.v_cmd, tick.w_cmd,
                          tick.measured_v, tick.measured_w))  # fmt: skip
        self.drivers.append(tick.driver)
        self.legs.append(tick.leg)
        if tick.people is not None:
            self.people.append(tick.people)


def stop_with_reason(behavior: Behavior, reason: str) -> None:
    """``behavior.stop(reason)``, or ``stop()`` for a plugin written before stop took a reason."""
    if _stop_takes_reason(type(behavior)):
        behavior.stop(reason)
    else:
        behavior.stop()


_STOP_SIGNATURES: dict[type, bool] = {}


def _stop_takes_reason(cls: type) -> bool:
    if cls not in _STOP_SIGNATURES:
        parameters = inspect.signature(cls.stop).parameters.values()
        positional = [p for p in parameters if p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD,
                                                          p.VAR_POSITIONAL)]  # fmt: skip
        _STOP_SIGNATURES[cls] = len(positional) >= 2 or any(
            p.kind == p.VAR_POSITIONAL for p in positional)  # fmt: skip
    return _STOP_SIGNATURES[cls]


class Runner:
    """Runs one mission of a chart on a plant, deterministically."""

    def __init__(
        self,
        chart: Chart,
        plant: Plant,
        mission: MissionPlan,
        start: Pose2D,
        *,
        world: WorldFile | None = None,
        perception: PerceptionParams | None = None,
        recorders: tuple[Recorder, ...] = (),
        time_limit: float = 600.0,
        stop_on_contact: bool = True,
        stop_request: Callable[[], str | None] | None = None,
        events: Sequence[TimedEvent] = (),
        profile: str = DEFAULT_PROFILE,
        plan: BuildingPlan | None = None,
        planner: GoalPlanner | None = None,
    ):
        self.chart = chart
        self.profile = profile
        self._variants = {name: variants(name) for name in PROFILES}
        self.plant = plant
        self.mission = mission
        self.start_pose = start
        if plan is None and world is not None:
            plan = BuildingPlan.from_world(world)
        self.plan = plan
        self.planner = planner
        self.perception = perception or PerceptionParams()
        self.recorders = recorders
        self.time_limit = time_limit
        self.stop_on_contact = stop_on_contact
        self.stop_request = stop_request
        self.outside_events = frozenset(outside_events(chart.nodes))
        self._data_check = ChartData(chart.data)
        self.timeline = sorted(events, key=lambda e: e.at)
        for timed in self.timeline:
            self._check_outside(timed.event, timed.data)
        self._inbox: list[_Pending] = []
        self._inbox_lock = threading.Lock()
        self._remembered = chart.remembered_states
        self._priorities = chart.priorities

    def send(self, event: str, **data: Any) -> None:
        """Send an outside event from any thread; the chart takes it at the next tick. ``data``
        sets chart data keys just before. Raises ValueError/KeyError for an event no ``on:``
        routes or data the chart does not declare, so a typo fails where it is made."""
        self._check_outside(event, data)
        with self._inbox_lock:
            self._inbox.append(_Pending(event, None, "api", tuple(data.items())))

    def _check_outside(self, event: str, data: dict[str, Any]) -> None:
        if event not in self.outside_events:
            routed = ", ".join(sorted(self.outside_events)) or "none"
            raise ValueError(f"chart {self.chart.name!r} routes no event {event!r} under on: "
                             f"(routed: {routed})")  # fmt: skip
        for key, value in data.items():
            self._data_check.check(key, value)

    def run(self) -> RunResult:
        """Fly the mission to a final state, the time limit, a contact or a fault."""
        self._history = _History()
        self._active: dict[str, _Active] = {}
        self._cursor = MissionCursor(self.mission)
        self._filter = PoseFilter.for_fix_noise(*self.plant.fix_sigma)
        self._odometry = Odometry()
        self._memory = NearFieldMemory(self.perception, self.plant.kinect_mount,
                                       self.plant.kinect_hfov)  # fmt: skip
        self._echoes = NearFieldMemory(self.perception, self.plant.kinect_mount,
                                       self.plant.kinect_hfov)  # fmt: skip
        self._map = NearFieldMemory(self.perception, self.plant.kinect_mount,
                                    self.plant.kinect_hfov, seconds=self.perception.map_seconds)
        self._walls = PlanWallEvidence.of_plan(self.plan, self.perception, self.plant.kinect_mount, self.plant.kinect_hfov)
        self._closing = ClosingEchoes()
        self._movers = MoverTracker(walls=self.plan.wall_segments() if self.plan is not None else None)
        self._time = 0.0
        self._chart_seconds = self._stepping = 0.0
        self._data = ChartData(self.chart.data, self._data_changed)
        self._scope = Scope(self._data, self._cursor, self._entered_at, self.planner)
        self._due = list(self.timeline)
        self._emitted: list[_Pending] = []
        self._sending: tuple[str | None, str] | None = None
        self._sending_source = "outcome"
        self._suspended: dict[str, Behavior] = {}
        self._instances: dict[str, Behavior] = {}
        self._failure: str | None = None
        self._fault: Fault | None = None
        self._interrupted = False
        success, reason = False, "interrupted"
        result: RunResult | None = None
        try:
            frame = self.plant.reset(self.start_pose)
            self._runtime = ChartRuntime(self.chart, self._enter, self._exit, self._scope)
            self._raise_fault()
            success, reason = self._loop(frame)
        except Fault as fault:
            success, reason = False, f"fault: {fault}"
        except EndOfData as end:
            success, reason = False, f"end of data: {end}"
        except KeyboardInterrupt:
            self._interrupted = True
            raise
        except Exception as exc:  # a plant's bad data, say: the record says why, then it goes on up
            reason = f"error: {type(exc).__name__}: {exc}"
            raise
        finally:
            result = self._result(success, reason)
            for recorder in self.recorders:
                recorder.close(result)
        return result

    def _loop(self, frame: PlantFrame) -> tuple[bool, str]:
        index = 0
        seen_contacts = 0
        while True:
            why = self.stop_request() if self.stop_request is not None else None
            if why is not None:
                self._interrupted = True
                return False, f"interrupted by {why}"
            readings = frame.readings
            self._time = readings.time
            changes_before = len(self._history.data_changes)
            percepts = PerceptionCache(readings, self.plant.kinect_to_robot, self.plant.sonar_mounts)
            motion = (readings.measured_v, readings.measured_w, self.plant.control_period)
            try:
                pose = self._filter.update(readings.pose_fix, *motion)
                odometry = self._odometry.update(readings.pose_fix, readings.measured_v, pose.theta,
                                                 self.plant.control_period)  # fmt: skip
            except ValueError as exc:
                raise Fault(f"localisation: {exc}") from exc
            percept = percepts.get(self.perception)
            leg = self._cursor.current
            reach = leg.memory_reach(self.perception) if leg is not None else self.perception.memory_reach
            if readings.cloud_age <= 1e-9:  # a Kinect that stopped streaming carves nothing out
                moving = self._movers.update(readings.time, pose, percept.near_points,
                                             readings.measured_w)  # fmt: skip
                still = percept.near_points[~moving] if moving.any() else percept.near_points
                p = self.perception
                heard = sonar_audible(still, percept.near_heights[~moving], self.plant.kinect_mount,
                                      self.plant.kinect_vfov, self.plant.sonar_height, p.sonar_slack,
                                      p.audible_cell, p.audible_share)  # fmt: skip
                self._memory.update(readings.time, pose, still, reach, heard)
                self._map.update(readings.time, pose, still)
                self._forget_movers()
                self._walls.update(pose, percept.near_points)
            self._memory.carve_sonar(pose, self.plant.sonar_mounts, readings.sonar)
            self._echoes.update(readings.time, pose, percept.sonar_points)
            self._movers.hear(readings.time, pose, readings.sonar, self.plant.sonar_mounts, self.perception.sonar_cone_deg)
            closing = self._closing.update(readings.time, readings.sonar, self.plant.sonar_mounts,
                                           readings.measured_v, readings.measured_w)  # fmt: skip
            observation = Observation(readings.time, pose, readings, percepts,
                                      self._memory.robot_points(pose),
                                      self._echoes.robot_points(pose),
                                      self._map.robot_points(pose), odometry,
                                      self._movers.movers, closing, self._memory.audible, self._walls.standing_near(pose))  # fmt: skip
            self._scope.observation = observation
            events, command, driver = self._tick(observation)
            truth = frame.truth if frame.truth is not None else readings.pose_fix
            tick = TickRecord(
                index, readings.time, truth, pose, command.v, command.w,
                readings.measured_v, readings.measured_w, tuple(self._runtime.active()), driver,
                tuple(events), readings, percepts, tuple(self._history.data_changes[changes_before:]),
                self._cursor.index, len(self._cursor.plan.legs),
                self._cursor.current,
                tuple((state, active.command.v, active.command.w) for state, active in self._active.items()
                      if active.command is not None),
                frame.people,
            )  # fmt: skip
            self._history.add(tick)
            for recorder in self.recorders:
                recorder.record(tick)
            contacts = self.plant.contacts
            caused = [c for c in contacts[seen_contacts:] if c.by == "chair"]
            if self.stop_on_contact and caused:
                first = caused[0]
                return False, f"collision with {first.obstacle} at ({first.x:.2f}, {first.y:.2f})"
            seen_contacts = len(contacts)
            if self._runtime.finished:
                failed = self._runtime.failed_finals()
                if failed:
                    return False, self._failure or f"the chart ended in failure state {failed[0]!r}"
                return True, "mission accomplished"
            if readings.time >= self.time_limit - 1e-9:
                return False, f"timeout: mission time limit of {self.time_limit:g} s reached"
            frame = self.plant.step(command.v, command.w)
            index += 1

    def _forget_movers(self) -> None:
        """What a moving track covers now was that track; where someone who walked stands in view
        (``MoverTracker.people_in_view``), what a sonar would hear is them, not an obstacle to
        keep, and a table top above the ring stays whatever the tracker makes of its edge."""
        standing = [m for m in self._movers.people_in_view() if not m.moving]
        for people, audible_only in (([m for m in self._movers.movers if m.moving], False), (standing, True)):
            if people:
                centres = np.array([(m.x, m.y) for m in people])
                radii = np.array([m.radius + FORGET_MARGIN for m in people])
                self._memory.forget_near(centres, radii, audible_only)
                self._map.forget_near(centres, radii, audible_only)

    def _tick(self, observation: Observation) -> tuple[list[ChartEvent], Command, str | None]:
        started, self._stepping = time.perf_counter(), 0.0
        try:
            return self._chart_tick(observation)
        finally:
            self._chart_seconds += time.perf_counter() - started - self._stepping

    def _chart_tick(self, observation: Observation) -> tuple[list[ChartEvent], Command, str | None]:
        for active in self._active.values():
            active.stepped = False
        events: list[ChartEvent] = []
        pending = self._expired_timeouts() + self._outside_due()
        for _ in range(MAX_MICROSTEPS):
            pending, self._emitted = self._emitted + pending, []
            for state in self._runtime.active_leaves():
                active = self._active[state]
                if active.behavior is None or active.stepped:
                    continue
                active.command = self._step(state, active.behavior, observation)
                active.stepped = True
                if active.command is not None and active.command.outcome is not None:
                    pending.append(_Pending(active.command.outcome, state, "outcome"))
            if not pending:
                break
            for item in pending:
                from_outside = item.source not in ("outcome", TIMEOUT)
                if from_outside or item.origin in self._active:
                    events.append(ChartEvent(self._time, item.event, item.origin, item.source))
                    self._history.events.append(events[-1])
                    for key, value in item.data:
                        self._data.set(key, value, by=f"event {item.event!r}")
                    self._sending, self._sending_source = (item.origin, item.event), item.source
                    self._runtime.send(item.event, origin=None if from_outside else item.origin)
                    self._raise_fault()
            pending = []
        else:
            raise Fault(f"the chart did not settle within {MAX_MICROSTEPS} steps in one tick "
                        "(a cycle of outcomes that fire at once?)")  # fmt: skip
        command, driver = self._arbitrate()
        return events, command, driver

    def _step(self, state: str, behavior: Behavior, observation: Observation) -> Command | None:
        started = time.perf_counter()
        try:
            command = behavior.step(observation)
        except Exception as exc:
            raise Fault(f"behavior {behavior.name!r} in state {state!r} raised "
                        f"{type(exc).__name__}: {exc}") from exc  # fmt: skip
        finally:
            self._stepping += time.perf_counter() - started
        if command is not None and not isinstance(command, Command):
            raise Fault(
                f"behavior {behavior.name!r} returned {type(command).__name__}, not Command"
            )
        return command

    def _raise_fault(self) -> None:
        """Raise a fault a behavior's start or stop raised inside a transition: python-statemachine
        turns exceptions in callbacks into error events, so it would not reach the run loop."""
        if self._fault is not None:
            raise self._fault

    def _expired_timeouts(self) -> list[_Pending]:
        expired = []
        for state, active in self._active.items():
            timeout = self.chart.nodes[state].spec.timeout
            if timeout is not None and self._time - active.entered >= timeout - 1e-9:
                expired.append(_Pending(TIMEOUT, state, TIMEOUT))
        return expired

    def _outside_due(self) -> list[_Pending]:
        """The timeline's events whose time has come, then those sent through :meth:`send`."""
        due = []
        while self._due and self._due[0].at <= self._time + 1e-9:
            timed = self._due.pop(0)
            due.append(_Pending(timed.event, None, "timeline", tuple(timed.data.items())))
        with self._inbox_lock:
            due.extend(self._inbox)
            self._inbox.clear()
        return due

    def _entered_at(self, state: str) -> float | None:
        active = self._active.get(state)
        return None if active is None else active.entered

    def _data_changed(self, key: str, value: Any, by: str) -> None:
        self._history.data_changes.append(DataChange(self._time, key, value, by))

    def _arbitrate(self) -> tuple[Command, str | None]:
        """The highest priority wins (a command's own, else the chart's ``priority:`` for its
        state, else its behavior's); ties go to the state that comes first in the chart."""
        best: tuple[int, int] | None = None
        chosen, driver = Command(0.0, 0.0), None
        for state in self._runtime.active_leaves():
            active = self._active[state]
            if active.command is None or active.behavior is None:
                continue
            priority = active.command.priority
            if priority is None:
                priority = self._priorities.get(state, active.behavior.priority)
            rank = (-priority, self.chart.leaf_order(state))
            if best is None or rank < best:
                best, chosen, driver = rank, active.command, state
        return Command(chosen.v, chosen.w), driver

    def _failure_reason(self, state: str) -> str:
        """Why the chart entered failure state ``state``: the event, where it came from, the leg."""
        origin, event = self._sending or (None, "?")
        reason = f"failure state {state!r} after {event!r}"
        if origin is not None:
            reason += f" in {origin!r}"
        leg = self._cursor.current
        if leg is not None:
            target = next((f"{key} {getattr(leg, key)}" for key in ("door", "corridor", "node")
                           if getattr(leg, key) is not None), "")  # fmt: skip
            reason += f" on leg {self._cursor.index} ({f'{leg.kind} {target}'.strip()})"
        return reason

    def _enter(self, state: str) -> None:
        spec = self.chart.nodes[state].spec
        if spec.final and spec.result == "failure" and self._failure is None:
            self._failure = self._failure_reason(state)
        self._emitted.extend(_Pending(event, state, "emit") for event in spec.emit)
        if spec.final:
            self._emitted.extend(self._completions(state))
        bound = self.chart.behaviors.get(state)
        behavior = None
        suspended = self._suspended.pop(state, None)
        resuming = suspended is not None and bool(self._ancestors(state) & self._runtime.resuming)
        if bound is not None:
            cls, params = bound
            leg = self._cursor.current
            try:
                cls, params = self._profiled(cls, params, leg)
            except Fault as fault:
                self._fault = self._fault or fault
                raise
            first_start = suspended.context.start_time if resuming and suspended.context else None
            context = BehaviorContext(
                state=state, start_time=self._time if first_start is None else first_start,
                mission=self._cursor, plan=self.plan, perception=self.perception,
                sonar_names=self.plant.sonar_names, data=self._data.writer(f"state {state!r}"),
                home=self.start_pose, planner=self.planner,
            )  # fmt: skip
            try:
                if resuming:
                    behavior = suspended
                    behavior.resume(context)
                else:
                    behavior = self._instance(state, cls, params, context)
                    behavior.start(context)
            except Exception as exc:
                verb = "resume" if resuming else "start"
                self._fault = self._fault or Fault(
                    f"behavior {cls.name!r} failed to {verb} in state {state!r}: "
                    f"{type(exc).__name__}: {exc}")  # fmt: skip
                raise self._fault from exc
        self._active[state] = _Active(behavior, self._time)

    def _profiled(self, cls: type[Behavior], params: BaseModel,
                  leg: Leg | None) -> tuple[type[Behavior], BaseModel]:  # fmt: skip
        """The class the leg's profile (else the run's) runs for ``cls``, with the chart state's
        params and the leg's overrides for that class (``params: {paper_turn: ...}`` for the
        paper's Turn: params belong to one implementation)."""
        profile = leg.profile if leg is not None and leg.profile is not None else self.profile
        chosen = self._variants[profile].get(cls.name, cls)
        overrides = leg.params.get(chosen.name, {}) if leg is not None else {}
        try:
            if chosen is not cls or overrides:
                params = rebind(chosen, params, overrides)
        except ValueError as exc:
            raise Fault(f"behavior {chosen.name!r} (profile {profile}) does not take the params "
                        f"given for {cls.name!r}: {exc}") from exc  # fmt: skip
        return chosen, params

    def _completions(self, final: str) -> list[_Pending]:
        """A final state completes its region; a ``done_when: any`` parallel state completes
        with its first region (python-statemachine itself waits for all of them)."""
        nodes = self.chart.nodes
        region = nodes[final].parent
        owner = nodes[region].parent if region is not None else None
        if owner is None or not nodes[owner].spec.parallel or nodes[owner].spec.done_when != "any":
            return []
        return [_Pending(done_event(owner), final, "done")]

    def _instance(self, state: str, cls: type[Behavior], params: BaseModel,
                  context: BehaviorContext) -> Behavior:  # fmt: skip
        """A behavior with ``setup`` lives for the run: built and set up at its state's first
        entry, given each entry's params after. One without is built afresh for each entry, as
        plugins written before ``setup`` expect."""
        if not cls.has_setup():
            return cls(params)
        behavior = self._instances.get(state)
        if behavior is None:
            behavior = self._instances[state] = cls(params)
            behavior.setup(context)
        behavior.params = params
        return behavior

    def _ancestors(self, state: str) -> set[str]:
        found, parent = set(), self.chart.nodes[state].parent
        while parent is not None:
            found.add(parent)
            parent = self.chart.nodes[parent].parent
        return found

    def _stop_reason(self, state: str) -> str:
        """Why ``state`` is being left, from the event the chart is processing."""
        origin, source = (self._sending or (None, ""))[0], self._sending_source
        if source == TIMEOUT and (origin == state or origin in self._ancestors(state)):
            return "timeout"
        if source == "outcome" and origin == state:
            return "done"
        return "event" if source in ("timeline", "api", "emit") else "preempted"

    def _exit(self, state: str) -> None:
        active = self._active.pop(state)
        self._history.intervals.append(StateInterval(state, active.entered, self._time))
        if active.behavior is not None:
            if state in self._remembered:
                self._suspended[state] = active.behavior
            try:
                stop_with_reason(active.behavior, self._stop_reason(state))
            except Exception as exc:
                self._fault = self._fault or Fault(
                    f"behavior {active.behavior.name!r} failed to stop in state {state!r}: "
                    f"{type(exc).__name__}: {exc}")  # fmt: skip
                raise self._fault from exc

    def _result(self, success: bool, reason: str) -> RunResult:
        rows = np.array(self._history.rows, dtype=float).reshape(-1, 11)
        intervals = list(self._history.intervals)
        intervals += [StateInterval(s, a.entered, self._time) for s, a in self._active.items()]
        return RunResult(
            success=success,
            reason=reason,
            time=rows[:, 0],
            pose=rows[:, 1:4],
            estimate=rows[:, 4:7],
            command=rows[:, 7:9],
            measured=rows[:, 9:11],
            drivers=list(self._history.drivers),
            events=list(self._history.events),
            intervals=sorted(intervals, key=lambda i: (i.start, self.chart.leaf_order(i.state))),
            contacts=[c for c in self.plant.contacts if c.by == "chair"],
            person_contacts=[c for c in self.plant.contacts if c.by == "person"],
            people=np.array(self._history.people, float) if self._history.people
            else np.zeros((len(rows), 0, 2)),
            interrupted=self._interrupted,
            data=dict(self._data),
            data_changes=list(self._history.data_changes),
            chart_seconds=self._chart_seconds,
            legs=list(self._history.legs),
        )
