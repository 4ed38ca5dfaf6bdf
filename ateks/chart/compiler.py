"""A checked chart compiled into a python-statemachine ``StateChart`` class.

``statemachine.io.create_machine_class_from_definition`` builds compound and parallel states and
keeps the library's own structural checks. Behavior outcomes compile to transitions guarded by
their origin, so an outcome of one region's behavior never fires a same-named route elsewhere;
``on:`` routes are guarded to fire for outside events only (sent with no origin). ``when:``
guards and ``set:`` assignments read and write the running chart's :class:`Scope`, which
:class:`ateks.chart.runtime.ChartRuntime` puts on the machine as ``ateks_scope``.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from statemachine import State, StateChart
from statemachine.io import create_machine_class_from_definition

from ateks.chart.checks import StateNode, chart_data, inside
from ateks.chart.expr import Expr, parse, truth
from ateks.chart.schema import DONE, ChartFile, DataKey, Route

ROOT = "root"


def from_origin(origin: str | None = None, source: State | None = None, **_: Any) -> bool:
    """Guard of outcome transitions: the event was raised by the transition's own source state."""
    return source is not None and origin == source.id


def from_outside(origin: str | None = None, **_: Any) -> bool:
    """Guard of ``on:`` transitions: the event came from outside the chart, not from a behavior."""
    return origin is None


def _when(expr: Expr) -> Callable[..., bool]:
    def when(machine: StateChart, source: State | None = None, **_: Any) -> bool:
        scope = machine.ateks_scope
        return truth(expr.evaluate(scope.lookup_for(source.id if source is not None else None)))

    return when


def _assign(values: dict[str, Any], data: dict[str, DataKey], by: str) -> Callable[..., None]:
    """A ``set:`` as a transition's ``before`` action (its ``on`` content runs twice on a route
    into a history state in python-statemachine 3.2)."""
    parsed = {key: parse(value) if data[key].is_expression(value) else value
              for key, value in values.items()}  # fmt: skip

    def assign(machine: StateChart, source: State | None = None, **_: Any) -> None:
        scope = machine.ateks_scope
        lookup = scope.lookup_for(source.id if source is not None else None)
        for key, value in parsed.items():
            scope.data.set(key, value.evaluate(lookup) if isinstance(value, Expr) else value, by)

    return assign


def history_id(state_id: str) -> str:
    """The id of a compound's history pseudo-state (upper case: no chart state can take it)."""
    return f"H_{state_id}"


def _resuming(compound: str) -> Callable[..., None]:
    """Tells the runtime that this transition re-enters ``compound`` through its history, so the
    behaviors it restores resume instead of starting afresh."""

    def mark(machine: StateChart, **_: Any) -> None:
        machine.ateks_resuming.add(compound)

    return mark


def _transition(route: Route, guards: list, source: StateNode, nodes: dict[str, StateNode],
                data: dict[str, DataKey], by: str) -> dict[str, Any]:  # fmt: skip
    conds = list(guards)
    if route.when is not None:
        conds.append(_when(parse(route.when)))
    target, before = route.target, []
    if nodes[target].spec.history is not None and not inside(source.id, target, nodes):
        target = history_id(route.target)
        before.append(_resuming(route.target))
    transition: dict[str, Any] = {"target": target}
    if conds:
        transition["cond"] = conds
    if route.assign:
        before.insert(0, _assign(dict(route.assign), data, by))
    if before:
        transition["before"] = before
    return transition


def done_event(state_id: str) -> str:
    """The event python-statemachine raises when a compound state completes."""
    return f"done.state.{state_id}"


def _definition(node: StateNode, nodes: dict[str, StateNode], initial: bool,
                data: dict[str, DataKey]) -> dict[str, Any]:  # fmt: skip
    spec = node.spec
    routes: dict[str, list[dict[str, Any]]] = {}
    for outcome, _, route in node.routes("outcomes"):
        event, guards = (done_event(node.id), []) if outcome == DONE else (outcome, [from_origin])
        by = f"{node.id} --{outcome}--> {route.target}"
        routes.setdefault(event, []).append(_transition(route, guards, node, nodes, data, by))
    for event, _, route in node.routes("on"):
        by = f"{node.id} --{event}--> {route.target}"
        routes.setdefault(event, []).append(
            _transition(route, [from_outside], node, nodes, data, by)
        )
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
            child: _definition(nodes[child], nodes, child == first and not spec.parallel, data)
            for child in node.children
        }
    if spec.history is not None:
        definition["history"] = {history_id(node.id): {
            "type": spec.history, "transitions": [{"target": node.initial_child}]}}  # fmt: skip
    if routes:
        definition["on"] = routes
    return definition


def compile_chart(chart: ChartFile, nodes: dict[str, StateNode]) -> type[StateChart]:
    """The StateChart class of a chart that passed :mod:`ateks.chart.checks`."""
    top = [state_id for state_id in chart.states]
    first = chart.initial or top[0]
    data = chart_data(chart, nodes)
    states = {
        sid: _definition(nodes[sid], nodes, not chart.parallel and sid == first, data)
        for sid in top
    }
    if chart.parallel:
        states = {ROOT: {"name": chart.chart, "parallel": True, "initial": True, "states": states}}
    class_name = "".join(part.capitalize() for part in chart.chart.replace("-", "_").split("_"))
    return create_machine_class_from_definition(f"{class_name or 'Chart'}Chart", states=states)
