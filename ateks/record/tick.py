"""The immutable record of one control tick, what a run produced, and the recorder contract fed
with both."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np

from ateks.geometry import Pose2D

if TYPE_CHECKING:
    from ateks.behavior import PerceptionCache
    from ateks.chart.data import DataChange
    from ateks.mission import Leg
    from ateks.readings import Readings
    from ateks.sim.physics import Contact


@dataclass(frozen=True, slots=True)
class ChartEvent:
    """An event the chart processed: when, its name, the state that raised it (None for one sent
    from outside) and ``source``: outcome, timeout, emit (a state's entry), timeline or api."""

    time: float
    event: str
    origin: str | None
    source: str = "outcome"


@dataclass(frozen=True, slots=True)
class TickRecord:
    """Everything that happened in one tick; Rerun, plots and metrics all read this."""

    index: int
    time: float
    true_pose: Pose2D
    pose_estimate: Pose2D
    v_cmd: float
    w_cmd: float
    measured_v: float
    measured_w: float
    active_states: tuple[str, ...]
    driver: str | None
    events: tuple[ChartEvent, ...]
    frame: Readings
    percepts: PerceptionCache
    data_changes: tuple[DataChange, ...] = ()
    #: The mission leg Decide picked last (None, index -1, before the first), of how many legs.
    leg_index: int = -1
    leg_count: int = 0
    leg: Leg | None = None
    #: Each active behavior's wish this tick, (state, v, w); ``driver`` names the one that won.
    commands: tuple[tuple[str, float, float], ...] = ()
    #: Where the simulator's people are (P, 2), the truth (None: a world with nobody in it).
    people: np.ndarray | None = None


@dataclass(frozen=True)
class StateInterval:
    """A state was active from ``start`` to ``end`` (simulated seconds)."""

    state: str
    start: float
    end: float


@dataclass
class RunResult:
    """What a run produced, as arrays over ticks plus the chart's history."""

    success: bool
    reason: str
    time: np.ndarray
    pose: np.ndarray
    estimate: np.ndarray
    command: np.ndarray
    measured: np.ndarray
    drivers: list[str | None]
    events: list[ChartEvent]
    intervals: list[StateInterval]
    contacts: list[Contact]
    interrupted: bool = False
    data: dict[str, Any] = field(default_factory=dict)
    data_changes: list[DataChange] = field(default_factory=list)
    #: Wall seconds the chart's side of the ticks took (events, transitions, arbitration; the
    #: behaviors' steps left out), for ``ateks bench scenario``'s ``chart_step_us``.
    chart_seconds: float = 0.0
    #: Where each person was at each tick (T, P, 2); P is 0 in a world with nobody in it.
    people: np.ndarray = field(default_factory=lambda: np.zeros((0, 0, 2)))
    #: Contacts of people who walked into the chair (``contacts`` holds the chair's own).
    person_contacts: list[Contact] = field(default_factory=list)
    #: The mission leg in effect at each tick (None before Decide picked the first).
    legs: list[Leg | None] = field(default_factory=list)


class Recorder(Protocol):
    """Receives every tick, then the result; ``close`` runs even when the run failed."""

    def record(self, tick: TickRecord) -> None: ...

    def close(self, result: RunResult) -> None: ...
