"""A checked chart compiled into a python-statemachine ``StateChart`` class.

``statemachine.io.create_machine_class_from_definition`` builds compound and parallel states and
keeps the library's own structural checks. Behavior outcomes compile to transitions guarded by
their origin, so an outcome of one region's behavior never fires a same-named route elsewhere.
"""

from __future__ import annotations

from typing import Any

from statemachine import State, StateChart
from statemachine.io import create_machine_class_from_definition

from ateks.chart.checks import StateNode
from ateks.chart.schema import DONE, ChartFile

ROOT = "root"


def from_origin(origin: str | None = None, source: State | None = None, **_: Any) -> bool:
    """Guard of outcome transitions: the event was raised by the transition's own source state."""
    return source is not None and origin == source.id


def done_event(state_id: str) -> str:
    """The event python-statemachine raises when a compound state completes."""
    return f"done.state.{state_id}"


def _definition(node: StateNode, nodes: dict[str, StateNode], initial: bool) -> dict[str, Any]:
    spec = node.spec
    routes: dict[str, list[dict[str, Any]]] = {}
    for outcome, target in spec.outcomes.items():
        if outcome == DONE:
            routes[done_event(node.id)] = [{"target": target}]
        else:
            routes[outcome] = [{"target": target, "cond": from_origin}]
    for event, target in spec.on.items():
        routes.setdefault(event, []).append({"target": target})
    definition: dict[str, Any] = {
        "name": spec.description or node.id.replace("_", " ").capitalize()
    }
    if initial:
        definition["initial"] = True
    if spec.final:
        definition["final"] = True
    if spec.parallel:
        definition["parallel"] = True
    if node.children:
        first = node.initial_child
        definition["states"] = {
            child: _definition(nodes[child], nodes, child == first and not spec.parallel)
            for child in node.children
        }
    if routes:
        definition["on"] = routes
    return definition


def compile_chart(chart: ChartFile, nodes: dict[str, StateNode]) -> type[StateChart]:
    """The StateChart class of a chart that passed :mod:`ateks.chart.checks`."""
    top = [state_id for state_id in chart.states]
    first = chart.initial or top[0]
    states = {
        sid: _definition(nodes[sid], nodes, not chart.parallel and sid == first) for sid in top
    }
    if chart.parallel:
        states = {ROOT: {"name": chart.chart, "parallel": True, "initial": True, "states": states}}
    class_name = "".join(part.capitalize() for part in chart.chart.replace("-", "_").split("_"))
    return create_machine_class_from_definition(f"{class_name or 'Chart'}Chart", states=states)
