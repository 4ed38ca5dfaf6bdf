"""The behavior plugin contract, what a behavior sees each tick, and the entry-point registry.

A behavior is a small class in the spirit of py_trees' ``Behaviour``::

    class Turn(Behavior):
        name = "turn"
        outcomes = ("turn_accomplished",)
        Params = TurnParams

        def setup(self, context):   # optional: once per run, before the state's first start
            ...
        def start(self, context):   # the chart entered the state that names this behavior
            ...
        def step(self, observation):  # once per tick while the state is active
            return Command(v=0.0, w=0.3)
        def stop(self, reason):      # the chart left the state: done, preempted, timeout, event
            ...
        def resume(self, context):   # re-entered through a history: carry on where it was
            ...

It is found through the ``ateks.behaviors`` entry-point group, exactly like a third-party plugin.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from functools import cache
from importlib.metadata import entry_points
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np
from pydantic import BaseModel, ConfigDict

from ateks.geometry import Pose2D
from ateks.perception import (
    GridCounts,
    Percept,
    PerceptionParams,
    grid_counts,
    grid_key,
    perceive,
    sonar_cone_points,
)
from ateks.perception.movers import Mover
from ateks.readings import Readings

if TYPE_CHECKING:
    from ateks.building.goals import GoalPlanner
    from ateks.chart.data import DataWriter
    from ateks.mission import Leg, MissionCursor
    from ateks.plan import BuildingPlan

ENTRY_POINT_GROUP = "ateks.behaviors"
#: Why a behavior is stopped (the argument of :meth:`Behavior.stop`).
STOP_REASONS = ("done", "preempted", "timeout", "event")


class NoParams(BaseModel):
    """Params of a behavior that takes none."""

    model_config = ConfigDict(frozen=True, extra="forbid")


@dataclass(frozen=True, slots=True)
class Command:
    """A behavior's wish for this tick: velocities, optionally an outcome and a priority.

    The outcome becomes a chart event (routed by the state's ``outcomes:``); among several active
    behaviors the command with the highest priority drives the chair (ties: first in the chart).
    """

    v: float = 0.0
    w: float = 0.0
    outcome: str | None = None
    priority: int | None = None

    def __post_init__(self) -> None:
        if not (math.isfinite(self.v) and math.isfinite(self.w)):
            raise ValueError(f"a command must be finite, got v={self.v}, w={self.w}")


class PerceptionCache:
    """Computes each (params, reach, reliability) percept of a tick at most once, and the grid
    pass over the cloud once per :func:`~ateks.perception.grid.grid_key` (it does not depend on
    reach, sonar weights, alpha or the force gains)."""

    def __init__(self, frame: Readings, kinect_to_robot: np.ndarray, sonar_mounts: np.ndarray):
        self.frame = frame
        self.kinect_to_robot = kinect_to_robot
        self.sonar_mounts = sonar_mounts
        self._cache: dict[tuple, Percept] = {}
        self._grids: dict[tuple, GridCounts] = {}

    def get(self, params: PerceptionParams, reach: float | None = None,
            sonar_reliability: np.ndarray | None = None) -> Percept:  # fmt: skip
        reliability_key = (
            None if sonar_reliability is None else tuple(np.asarray(sonar_reliability))
        )
        key = (params, reach, reliability_key)
        if key not in self._cache:
            grid = grid_key(params)
            if grid not in self._grids:
                self._grids[grid] = grid_counts(self.frame.cloud, params, self.kinect_to_robot)
            self._cache[key] = perceive(
                self.frame.cloud, params, to_robot=self.kinect_to_robot,
                sonar_ranges=self.frame.sonar, sonar_mounts=self.sonar_mounts,
                sonar_reliability=sonar_reliability, reach=reach, grid=self._grids[grid],
            )  # fmt: skip
        return self._cache[key]


@dataclass(frozen=True)
class Observation:
    """What a behavior gets each tick: the pose estimate, the sensor readings, perception, and
    ``remembered``: near-field obstacle cells seen recently, robot frame (see NearFieldMemory);
    ``echoes``: sonar echoes of recent ticks, kept the same way. An echo says how near, not
    exactly where (it sits on its cone's axis), so it counts for clearance, never for an edge.
    ``mapped``: the same Kinect cells as ``remembered`` kept for ``map_seconds`` (60 s), robot
    frame, for planning routes; older cells have drifted with the pose estimate, so they are for
    where to go, not for how close the chair is.
    ``odometry``: the encoders' distance along the estimate's heading (see
    :class:`ateks.navigation.localization.Odometry`): smooth where the estimate's position jumps with each
    fix, for holding something sensed a few seconds ago in place relative to the chair. It is
    ``pose`` when not given.
    ``movers``: blobs of sensed points tracked with a velocity (:mod:`ateks.perception.movers`),
    world frame: a person is one of these, never a name or a true position.
    ``closing``: how fast each sonar's echo closes beyond what the chair's own motion explains
    [m/s] (:mod:`ateks.perception.closing`), one per sonar; empty when not given (none closes).
    ``audible``: which ``remembered`` cells reach the sonar ring's height (a person's legs, a
    box; not a table top above the ring), one per cell; empty when not known (none does).
    ``walls``: the plan's wall points the Kinect has not seen through, world frame, every one
    within 6 m of the chair (:mod:`ateks.perception.plan_walls`); None when not judged (the
    plan's walls as drawn).

    It holds what a real chair knows and nothing else: no true pose, no obstacle list.
    """

    time: float
    pose: Pose2D
    readings: Readings
    percepts: PerceptionCache
    remembered: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    echoes: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    mapped: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    odometry: Pose2D | None = None
    movers: tuple[Mover, ...] = ()
    closing: np.ndarray = field(default_factory=lambda: np.zeros(0))
    audible: np.ndarray = field(default_factory=lambda: np.zeros(0, bool))
    walls: np.ndarray | None = None

    def __post_init__(self):
        if self.odometry is None:
            object.__setattr__(self, "odometry", self.pose)

    def sensed_points(self, params: PerceptionParams) -> np.ndarray:
        """Everything sensed as robot-frame obstacle points, for the clearance model: the Kinect's
        near field, its memory, each sonar echo spread across its cone, and recent echoes."""
        near = self.percepts.get(params).near_points
        mounts = self.percepts.sonar_mounts
        cones = sonar_cone_points(self.readings.sonar, mounts, params.sonar_cone_deg)
        return np.concatenate((self.remembered, near, cones, self.echoes))

    def predicted_movers(self, seconds: Sequence[float], spokes: int = 8) -> np.ndarray:
        """Robot-frame points on the outline of each moving track at each of ``seconds`` from
        now, at its present velocity: for the clearance model, where someone walking will be is
        as solid as where they are."""
        moving = [m for m in self.movers if m.moving]
        return self._outlines([(m.at(t), m.radius) for m in moving for t in seconds], spokes)

    def unseen_people(self, spokes: int = 8) -> np.ndarray:
        """Robot-frame points on the outline of each person lost to the sensors, where they were
        last seen: until the tracker forgets them they are as solid as someone in view."""
        return self._outlines([((m.x, m.y), m.radius) for m in self.movers if not m.seen], spokes)

    def _outlines(self, circles: list[tuple[tuple[float, float], float]], spokes: int) -> np.ndarray:
        """Robot-frame points, ``spokes`` on each world-frame circle (centre, radius)."""
        if not circles:
            return np.zeros((0, 2))
        angles = np.linspace(0.0, 2 * np.pi, spokes, endpoint=False)
        ring = np.column_stack((np.cos(angles), np.sin(angles)))
        return self.pose.to_local(np.concatenate([np.asarray(c) + r * ring for c, r in circles]))

    @property
    def measured_v(self) -> float:
        """Linear velocity from the wheel encoders [m/s]."""
        return self.readings.measured_v

    @property
    def measured_w(self) -> float:
        """Angular velocity from the wheel encoders [rad/s]."""
        return self.readings.measured_w

    def perceive(self, params: PerceptionParams, reach: float | None = None,
                 sonar_reliability: np.ndarray | None = None) -> Percept:  # fmt: skip
        """The paper's perception of this tick, for a behavior's params and perception distance."""
        return self.percepts.get(params, reach, sonar_reliability)


@dataclass
class BehaviorContext:
    """What a behavior is told when it starts: where it runs, the building plan, the mission and
    ``data``: the chart's ``data:`` keys, to read and write (each write is recorded)."""

    state: str
    start_time: float
    mission: MissionCursor
    plan: BuildingPlan | None = None
    perception: PerceptionParams = field(default_factory=PerceptionParams)
    sonar_names: tuple[str, ...] = ()
    data: DataWriter | None = None
    #: Where the run started (the pose the chair was put at).
    home: Pose2D | None = None
    #: The goal's planner when the mission was planned from a goal (it plans again around a
    #: failed door); None for a hand-written mission.
    planner: GoalPlanner | None = None

    @property
    def leg(self) -> Leg | None:
        """The mission leg Decide selected last (None before the first one)."""
        return self.mission.current


class Behavior:
    """Base class of every behavior; subclasses set ``name``, ``outcomes`` and ``Params``."""

    name: ClassVar[str] = ""
    outcomes: ClassVar[tuple[str, ...]] = ()
    Params: ClassVar[type[BaseModel]] = NoParams
    #: Default arbitration priority; the safety layer uses a higher one.
    priority: ClassVar[int] = 0
    #: Leg fields (of :class:`ateks.mission.Leg`) this behavior cannot start without, when it
    #: runs in a state that a leg's ``start_<kind>`` enters; ``ateks check`` rejects a leg that
    #: lacks one, before the run.
    leg_needs: ClassVar[tuple[str, ...]] = ()
    #: The profile this class implements, and the behavior it stands in for under that profile
    #: (see :mod:`ateks.profiles`): ``paper_turn`` has ``profile = "paper"``, ``variant_of =
    #: "turn"``, and runs wherever a chart names ``turn`` while the paper profile is on.
    profile: ClassVar[str] = "default"
    variant_of: ClassVar[str | None] = None

    def __init__(self, params: BaseModel | None = None):
        self.params = params if params is not None else self.Params()
        self.context: BehaviorContext | None = None

    @classmethod
    def declared_outcomes(cls, params: BaseModel) -> tuple[str, ...]:
        """Outcomes this behavior can produce with ``params`` (by default, ``outcomes``)."""
        return cls.outcomes

    def setup(self, context: BehaviorContext) -> None:
        """Once per run, before the first ``start`` of this behavior's state (``context`` is that
        entry's): for work a run needs once, such as loading a model. A behavior that defines it
        is one instance for the whole run, re-started on each entry with that entry's params;
        one that does not is built afresh on each entry."""

    @classmethod
    def has_setup(cls) -> bool:
        """The class defines :meth:`setup`, and so lives for the run."""
        return cls.setup is not Behavior.setup

    def start(self, context: BehaviorContext) -> None:
        """The chart entered this behavior's state."""
        self.context = context

    def step(self, observation: Observation) -> Command | None:
        """One tick; ``None`` means no opinion this tick (a passive safety watch, say)."""
        raise NotImplementedError

    def stop(self, reason: str = "done") -> None:
        """The chart left this behavior's state; ``reason`` (see :data:`STOP_REASONS`):
        ``done`` (its own outcome led out), ``timeout`` (its state's or an enclosing one's),
        ``event`` (an outside event), ``preempted`` (anything else: another state's outcome)."""

    def resume(self, context: BehaviorContext) -> None:
        """The chart re-entered this state through a ``history:`` after leaving it: the same
        instance carries on (its attributes are as ``stop`` left them). ``context`` is the one
        of this entry; ``context.start_time`` is still the first start's. By default it only
        takes the new context, so a behavior that keeps its progress in attributes resumes."""
        self.context = context


@cache
def _scan() -> tuple[dict[str, type[Behavior]], dict[str, str], dict[str, tuple[str, str]]]:
    found: dict[str, type[Behavior]] = {}
    broken: dict[str, str] = {}
    sources: dict[str, tuple[str, str]] = {}
    for entry in entry_points(group=ENTRY_POINT_GROUP):
        package = entry.dist.name if entry.dist is not None else "an unknown package"
        sources[entry.name] = (package, entry.dist.version if entry.dist is not None else "")
        where = f"behavior plugin {entry.name!r} of {package} ({entry.value})"
        try:
            loaded: Any = entry.load()
        except Exception as exc:
            broken[entry.name] = f"{where} failed to load: {type(exc).__name__}: {exc}"
            continue
        if not (isinstance(loaded, type) and issubclass(loaded, Behavior)):
            broken[entry.name] = f"{where} is not a Behavior subclass"
        elif loaded.name != entry.name:
            broken[entry.name] = f"{where} loads a behavior named {loaded.name!r}"
        else:
            found[entry.name] = loaded
    return found, broken, sources


def registry() -> Mapping[str, type[Behavior]]:
    """Every behavior registered under the ``ateks.behaviors`` entry-point group, by name; one
    that does not load is left out (see :func:`broken_plugins`), so it breaks only the charts
    that use it."""
    return _scan()[0]


def plugin_packages() -> Mapping[str, tuple[str, str]]:
    """(package, version) of the distribution that registers each behavior entry point."""
    return _scan()[2]


def broken_plugins() -> Mapping[str, str]:
    """Entry points of the group that do not give a working behavior: name -> what is wrong."""
    return _scan()[1]
