"""What a guard may read, by name and type (for ``ateks check``), and their values during a run.

- ``data.KEY``: the chart's ``data:`` keys;
- ``leg.FIELD``: the current mission leg's fields (``leg.kind``, ``leg.park``, ...), unset before
  the first leg and where the leg leaves them out;
- ``mission.index`` (0-based, -1 before the first leg), ``mission.remaining`` (legs not yet
  started) and ``mission.replans_left`` (how often a goal mission may still plan again around a
  failed door; 0 for a hand-written mission);
- ``obs.*``: a summary of the last observation: ``obs.time``, the pose estimate ``obs.x``,
  ``obs.y``, ``obs.heading_deg``, the encoders' ``obs.v`` and ``obs.w``, and ``obs.sonar_min``,
  the shortest sonar range;
- ``state.elapsed``: seconds since the route's own state was entered.
"""

from __future__ import annotations

import math
import types
import typing
from collections.abc import Callable, Mapping
from typing import TYPE_CHECKING, Any

from ateks.chart.data import ChartData
from ateks.chart.expr import NUMBER, Type
from ateks.chart.schema import DataKey

if TYPE_CHECKING:
    from ateks.behavior import Observation
    from ateks.building.goals import GoalPlanner
    from ateks.mission import MissionCursor

#: Leg fields a guard cannot use: lists and mappings.
_UNGUARDED_LEG_FIELDS = ("control_points", "perception", "params")

OBSERVATION_NAMES: dict[str, Type] = {
    f"obs.{name}": NUMBER for name in ("time", "x", "y", "heading_deg", "v", "w", "sonar_min")
}
MISSION_NAMES = {"mission.index": NUMBER, "mission.remaining": NUMBER, "mission.replans_left": NUMBER}
STATE_NAMES = {"state.elapsed": NUMBER}


def _leg_type(annotation: Any) -> Type | None:
    union = typing.get_origin(annotation) in (typing.Union, types.UnionType)
    members = typing.get_args(annotation) if union else ()
    inner = [m for m in members if m is not type(None)] or [annotation]
    base = typing.get_args(inner[0])[0] if typing.get_origin(inner[0]) is typing.Annotated else inner[0]
    if typing.get_origin(base) is typing.Literal:
        return Type("string", True, tuple(typing.get_args(base)))
    if base is str:
        return Type("string", True)
    if base in (float, int):
        return Type("number", True)
    return None


def leg_names() -> dict[str, Type]:
    """``leg.*`` from :class:`ateks.mission.Leg` itself, so a new leg field is a guard name too.
    Every one may be unset: there is no leg before Decide picks the first."""
    from ateks.mission import Leg

    names = {}
    for field_name, info in Leg.model_fields.items():
        kind = None if field_name in _UNGUARDED_LEG_FIELDS else _leg_type(info.annotation)
        if kind is not None:
            names[f"leg.{field_name}"] = kind
    return names


def guard_names(data: Mapping[str, DataKey]) -> dict[str, Type]:
    """Every name a guard of a chart with these ``data:`` keys may read, with its type."""
    names = {f"data.{key}": spec.kind for key, spec in data.items()}
    return {**names, **leg_names(), **MISSION_NAMES, **OBSERVATION_NAMES, **STATE_NAMES}


class Scope:
    """The values behind the guard names during a run; the runner keeps ``observation`` current."""

    def __init__(self, data: ChartData, cursor: MissionCursor | None = None,
                 entered: Callable[[str], float | None] | None = None,
                 planner: GoalPlanner | None = None):  # fmt: skip
        self.data = data
        self.cursor = cursor
        self.entered = entered
        self.planner = planner
        self.observation: Observation | None = None

    def lookup_for(self, state: str | None) -> Callable[[str], Any]:
        """The name resolver of a guard on a route out of ``state``."""
        return lambda name: self.value(name, state)

    def value(self, name: str, state: str | None = None) -> Any:
        group, _, field = name.partition(".")
        if group == "data":
            return self.data[field]
        if group == "leg":
            leg = self.cursor.current if self.cursor is not None else None
            if leg is None:
                return None
            return getattr(leg, field)
        if group == "mission":
            return self._mission(field)
        if group == "obs":
            return self._observed(field)
        if group == "state" and field == "elapsed":
            since = self.entered(state) if self.entered is not None and state else None
            now = self.observation.time if self.observation is not None else None
            return None if since is None or now is None else now - since
        raise KeyError(name)

    def _mission(self, field: str) -> float:
        if field == "replans_left":
            return float(self.planner.replans_left) if self.planner is not None else 0.0
        if self.cursor is None:
            return -1.0 if field == "index" else 0.0
        index = self.cursor.index
        legs = len(self.cursor.plan.legs)
        return float(min(index, legs)) if field == "index" else float(max(legs - index - 1, 0))

    def _observed(self, field: str) -> float | None:
        seen = self.observation
        if seen is None:
            return None
        if field == "time":
            return seen.time
        if field in ("x", "y"):
            return getattr(seen.pose, field)
        if field == "heading_deg":
            return math.degrees(seen.pose.theta)
        if field == "v":
            return seen.measured_v
        if field == "w":
            return seen.measured_w
        ranges = [r for r in seen.readings.sonar if math.isfinite(r)]
        return min(ranges) if ranges else None
