"""A chart with one leg kind's state flown by a policy: the built-in chart (or any chart with the
same mission states) where the state named after the kind (``doorway_passing``, a compound of
four phases, say) becomes one state running a stand-in behavior, routed where the old one went.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from ateks.files.resources import DEFAULT_CHART
from ateks.learned.legs import LEG_KINDS
from ateks.learned.stand_in import accomplished


def stand_in_chart(base: dict[str, Any], kind: str, behavior: str, params: dict[str, Any],
                   timeout: float, safety: bool = True) -> dict[str, Any]:  # fmt: skip
    """``base`` (a chart document's data) with ``states.mission.states.<kind>`` run by
    ``behavior`` with ``params`` (``leg`` added) and ``timeout``; ``<kind>_accomplished`` goes
    where the old state's ``done`` (a compound) or its own ``<kind>_accomplished`` went, and a
    timeout where its timeout went, by way of ``replan`` first where the old state's phases
    replanned (a door given up on). ``safety=False`` drops the chart's ``safety`` region (a
    policy trained to keep clear on its own). ValueError where the chart has no such state."""
    if kind not in LEG_KINDS:
        raise ValueError(f"no policy stands in for {kind!r} (kinds: {', '.join(LEG_KINDS)})")
    mission = base.get("states", {}).get("mission", {}).get("states", {})
    old = mission.get(kind)
    if old is None:
        raise ValueError(f"the chart has no state states.mission.states.{kind} to stand in for")
    routes = old.get("outcomes", {})
    onward = routes.get("done") if "states" in old else routes.get(accomplished(kind))
    if onward is None:
        raise ValueError(f"state {kind!r} of the chart routes no {'done' if 'states' in old else accomplished(kind)!r}")
    timed_out: Any = routes.get("timeout", "mission_failed")
    if "replan" in mission and _routes_to(old.get("states", {}), "replan"):  # a door the policy cannot pass
        timed_out = [{"target": "replan", "when": "mission.replans_left > 0"}, {"target": timed_out}]
    state = {"description": f"{old.get('description', kind)} (a learned policy)", "behavior": behavior,
             "params": {"leg": kind, **params}, "timeout": timeout,
             "outcomes": {accomplished(kind): onward, "timeout": timed_out}}  # fmt: skip
    states = {**base["states"], "mission": {**base["states"]["mission"], "states": {**mission, kind: state}}}
    if not safety:
        states.pop("safety", None)
    return {**base, "description": f"{base.get('description', '')} ({kind} by {behavior})".strip(), "states": states}


def _routes_to(states: dict[str, Any], target: str) -> bool:
    """Some outcome of ``states`` (a compound's children, at any depth) leads to ``target``."""
    for state in states.values():
        for route in state.get("outcomes", {}).values():
            routes = route if isinstance(route, list) else [route]
            if any((r.get("target") if isinstance(r, dict) else r) == target for r in routes):
                return True
        if _routes_to(state.get("states", {}), target):
            return True
    return False


def write_stand_in_chart(path: Path, kind: str, behavior: str, params: dict[str, Any], timeout: float,
                         base: Path = DEFAULT_CHART, safety: bool = True) -> Path:  # fmt: skip
    """Write :func:`stand_in_chart` of the chart file ``base`` to ``path``; returns ``path``."""
    data = yaml.safe_load(base.read_text())
    chart = stand_in_chart(data, kind, behavior, params, timeout, safety)
    path.write_text(yaml.safe_dump(chart, sort_keys=False))
    return path
