"""Static checks of a chart: everything wrong with it, each anchored at the offending key path.

They run before the chart is compiled, so a user reads ``ateks.yaml:41:18: states.mission...:
unknown target 'decid'`` instead of a python-statemachine traceback.
"""

from __future__ import annotations

import difflib
import re
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path

from pydantic import BaseModel, ValidationError
from statemachine import StateChart

from ateks.behavior import Behavior
from ateks.chart.expr import KEYWORDS, ExprError, Type, parse, parse_condition
from ateks.chart.include import Source, load_included
from ateks.chart.schema import (
    DONE,
    IDENTIFIER,
    TIMEOUT,
    ChartFile,
    DataKey,
    Route,
    StateSpec,
    retry_counter,
)
from ateks.chart.scope import guard_names
from ateks.files.diagnostics import Diagnostic
from ateks.files.yamlsource import Loc, YamlDocument, dotted

_IDENTIFIER = re.compile(IDENTIFIER)
#: Names no state, event or data key may take: python-statemachine's own attributes (an event
#: becomes one), the root region's id and the words of guard expressions.
RESERVED = (frozenset(name for name in dir(StateChart) if not name.startswith("_"))
            | {"root"} | KEYWORDS)  # fmt: skip


@dataclass(frozen=True)
class StateNode:
    """A state with its place in the tree and in the file."""

    id: str
    spec: StateSpec
    parent: str | None
    loc: Loc
    order: int
    children: tuple[str, ...]
    #: ``doorway_a.`` for a state of a sub-chart included by ``doorway_a`` ("" in the chart).
    namespace: str = ""

    def resolved(self, nodes: Mapping[str, StateNode]) -> StateNode:
        """A sub-chart state with its targets and initial child named by their full ids: a name
        is the sub-chart's own state where it has one, else the including chart's."""
        if not self.namespace:
            return self

        def full(name: str) -> str:
            return self.namespace + name if self.namespace + name in nodes else name

        def route(spec: str | Route | list[Route]) -> str | Route | list[Route]:
            if isinstance(spec, str):
                return full(spec)
            if isinstance(spec, Route):
                return spec.model_copy(update={"target": full(spec.target)})
            return [route(item) for item in spec]

        update: dict = {section: {event: route(target) for event, target in
                                  getattr(self.spec, section).items()} for section in ("outcomes", "on")}  # fmt: skip
        if self.spec.initial is not None and not self.spec.include:
            update["initial"] = full(self.spec.initial)
        if self.spec.retry is not None:
            update["retry"] = self.spec.retry.model_copy(update={"then": full(self.spec.retry.then)})
        return replace(self, spec=self.spec.model_copy(update=update))

    @property
    def initial_child(self) -> str | None:
        if not self.children:
            return None
        return self.spec.initial or self.children[0]

    def routes(self, section: str) -> list[tuple[str, tuple[int, ...], Route]]:
        """The state's routes as the chart runs them: those written, then what ``retry:``
        compiles to (for each of its outcomes: back into the state while the counter is below
        ``max``, counting; else ``then``, clearing it). Its written outcome routes clear the
        counter too, so a success starts the next attempt series at zero."""
        written = self.spec.routes(section)
        retry = self.spec.retry
        if section != "outcomes" or retry is None:
            return written
        counter = retry_counter(self.id)
        found = [(event, index, route if counter in route.assign else route.model_copy(
            update={"assign": {**route.assign, counter: 0}})) for event, index, route in written]  # fmt: skip
        for outcome in retry.on:
            found.append((outcome, (0,), Route(target=self.id, when=f"data.{counter} < {retry.max}",
                                               assign={counter: f"data.{counter} + 1"})))  # fmt: skip
            found.append((outcome, (1,), Route(target=retry.then, assign={counter: 0})))
        return found

    def routed(self) -> set[str]:
        """Outcomes (and timeout, done) this state routes, by ``outcomes:`` or ``retry:``."""
        return set(self.spec.outcomes) | set(self.spec.retry.on if self.spec.retry else ())


def inside(state: str | None, ancestor: str, nodes: Mapping[str, StateNode]) -> bool:
    """``state`` is ``ancestor`` or one of its descendants."""
    while state is not None:
        if state == ancestor:
            return True
        state = nodes[state].parent
    return False


def chart_data(chart: ChartFile, nodes: Mapping[str, StateNode]) -> dict[str, DataKey]:
    """The chart's data keys: those declared, then one retry counter per state with ``retry:``."""
    data = dict(chart.data)
    for node in nodes.values():
        if node.spec.retry is not None:
            data.setdefault(retry_counter(node.id), DataKey(
                type="number", default=0, description=f"retries of {node.id!r} so far"))  # fmt: skip
    return data


@dataclass
class Problems:
    """Collected (location, message, at-the-key) triples."""

    found: list[tuple[Loc, str, bool, int | None]] = field(default_factory=list)
    #: Problems located already (in an included file that could not be read or validated).
    diagnostics: list[Diagnostic] = field(default_factory=list)

    def add(self, loc: Loc, message: str, *, key: bool = False, offset: int | None = None) -> None:
        """``offset``: characters into the value (a column inside a guard expression)."""
        self.found.append((loc, message, key, offset))


def flatten(chart: ChartFile, problems: Problems, doc: YamlDocument | None = None
            ) -> dict[str, StateNode]:  # fmt: skip
    """Every state by id, in document order, with included sub-charts' states under their
    including state's id; duplicate and malformed ids are problems. ``doc``: the chart's own
    document, which ``include:`` paths are relative to (without it, includes are refused)."""
    nodes: dict[str, StateNode] = {}

    def visit(states: Mapping[str, StateSpec], parent: str | None, base: Loc, prefix: str,
              site: YamlDocument | None, chain: tuple[Path, ...]) -> tuple[str, ...]:  # fmt: skip
        ids = []
        for local_id, spec in states.items():
            loc = (*base, "states", local_id)
            state_id = prefix + local_id
            if not _IDENTIFIER.match(local_id):
                problems.add(loc, "state ids are lower-case identifiers (a-z, 0-9, _)", key=True)
            elif local_id in RESERVED:
                problems.add(loc, f"{local_id!r} is reserved; choose another state id", key=True)
            if state_id in nodes:
                first = dotted(tuple(p for p in nodes[state_id].loc if not isinstance(p, Source)))
                problems.add(loc, f"duplicate state id (state ids are global; first at {first})",
                             key=True)  # fmt: skip
                continue
            order = len(nodes)
            nodes[state_id] = StateNode(state_id, spec, parent, loc, order, (), prefix)
            children_specs, child_base, child_prefix, child_site, child_chain = (
                spec.states, loc, prefix, site, chain)  # fmt: skip
            if spec.include is not None:
                included = _include(spec, loc, site, chain)
                if included is None:  # said why; kept as a leaf so its parent's checks hold
                    ids.append(state_id)
                    continue
                spec = spec.model_copy(update={"states": included.spec.states, "initial": (
                    f"{state_id}.{included.spec.initial}" if included.spec.initial else None)})
                children_specs, child_base, child_prefix = (
                    included.spec.states, included.base, f"{state_id}.")  # fmt: skip
                child_site, child_chain = included.doc, (*chain, Path(included.doc.file).resolve())
            children = visit(children_specs, state_id, child_base, child_prefix, child_site,
                             child_chain)  # fmt: skip
            nodes[state_id] = StateNode(state_id, spec, parent, loc, order, children, prefix)
            ids.append(state_id)
        return tuple(ids)

    def _include(spec: StateSpec, loc: Loc, site: YamlDocument | None, chain: tuple[Path, ...]):
        if spec.states or spec.behavior or spec.parallel or spec.initial:
            problems.add((*loc, "include"), "an included state takes its children, initial and "
                         "behavior from the file; drop states/behavior/parallel/initial here")  # fmt: skip
            return None
        if site is None:
            problems.add((*loc, "include"), "includes need the chart's file (load it from a path)")
            return None
        site_loc = tuple(p for p in loc if not isinstance(p, Source))
        included, found = load_included(site, site_loc, spec.include, dict(spec.with_), chain)
        problems.diagnostics.extend(found)
        if included is not None and included.spec.initial is not None and \
                included.spec.initial not in included.spec.states:
            problems.add((*included.base, "initial"), f"initial {included.spec.initial!r} is not "
                         "a state of the sub-chart")  # fmt: skip
            return None
        return included

    visit(chart.states, None, (), "", doc, ())  # a chart is no sub-chart: it cannot be included
    return {state_id: node.resolved(nodes) for state_id, node in nodes.items()}


def check_structure(chart: ChartFile, nodes: dict[str, StateNode], problems: Problems) -> None:
    """Shape rules: what leaves, compounds and finals may say; targets and initials exist."""
    if chart.initial is not None and chart.initial not in chart.states:
        problems.add(("initial",), f"initial {chart.initial!r} is not a top-level state")
    if chart.done_when != "all" and not chart.parallel:
        problems.add(("done_when",), "done_when is for parallel charts (their regions)")
    for node in nodes.values():
        spec, loc = node.spec, node.loc
        if spec.include is not None and not node.children:
            continue  # the include failed, and said why
        if spec.final and (
            spec.behavior or spec.states or spec.outcomes or spec.on or spec.timeout or spec.retry
        ):
            problems.add(loc, "a final state takes no behavior, children, routes or timeout")
        if spec.done_when != "all" and not spec.parallel:
            problems.add((*loc, "done_when"), "done_when is for parallel states (their regions)")
        if spec.priority is not None and spec.final:
            problems.add((*loc, "priority"), "a final state runs no behavior to rank")
        if spec.result != "success" and not spec.final:
            problems.add((*loc, "result"), "only final states have a result")
        if spec.is_compound and spec.behavior:
            problems.add((*loc, "behavior"), "only leaf states run behaviors; move it to a child")
        if not spec.is_compound:
            if spec.initial is not None:
                problems.add((*loc, "initial"), "initial needs child states")
            if spec.parallel:
                problems.add((*loc, "parallel"), "parallel needs child states (its regions)")
            if spec.history is not None:
                problems.add((*loc, "history"), "history needs child states to remember")
        elif spec.history is not None and spec.parallel:
            problems.add((*loc, "history"), "history remembers one child; a parallel state "
                         "enters all of them (put history on a region instead)")  # fmt: skip
        if spec.initial is not None and spec.initial not in node.children:
            problems.add(
                (*loc, "initial"), f"initial {spec.initial!r} is not a child of {node.id!r}"
            )
        for section in ("outcomes", "on"):
            for name in getattr(spec, section):
                if not _IDENTIFIER.match(name):
                    problems.add(
                        (*loc, section, name), "names are lower-case identifiers", key=True
                    )
                elif name in RESERVED:
                    problems.add((*loc, section, name), f"{name!r} is reserved (a word of "
                                 "python-statemachine or of guards); choose another name", key=True)  # fmt: skip
                if name in nodes:
                    problems.add((*loc, section, name),
                                 f"event {name!r} has the name of a state; rename one", key=True)  # fmt: skip
            for name, index, route in spec.routes(section):
                if route.target not in nodes:
                    where = (*loc, section, name, *index) + (("target",) if index else ())
                    problems.add(where, f"unknown target {route.target!r}")
        if DONE in spec.on:
            problems.add((*loc, "on", DONE), "route completion under outcomes: (done)", key=True)
        if TIMEOUT in spec.on:
            problems.add((*loc, "on", TIMEOUT), "route timeouts under outcomes:", key=True)
        check_retry(node, nodes, chart, problems)
        if spec.timeout is not None and TIMEOUT not in node.routed():
            problems.add((*loc, "timeout"), "a timeout needs a route: outcomes: {timeout: TARGET}")
        if TIMEOUT in spec.outcomes and spec.timeout is None:
            problems.add((*loc, "outcomes", TIMEOUT), "a timeout route needs timeout: SECONDS",
                         key=True)  # fmt: skip
        if spec.retry is not None and TIMEOUT in spec.retry.on and spec.timeout is None:
            problems.add((*loc, "retry", "on", spec.retry.on.index(TIMEOUT)),
                         "retrying on timeout needs timeout: SECONDS")  # fmt: skip
        if DONE in spec.outcomes:
            if not spec.is_compound:
                problems.add(
                    (*loc, "outcomes", DONE), "only compound states complete (done)", key=True
                )
            elif not spec.parallel and not any(nodes[c].spec.final for c in node.children):
                problems.add((*loc, "outcomes", DONE), f"{node.id!r} has no final child to complete",
                             key=True)  # fmt: skip
        if not spec.is_compound and not spec.final and not spec.behavior:
            problems.add(loc, "a leaf state needs a behavior (or final: true)")
    check_events_and_data(chart, nodes, problems)


def check_retry(node: StateNode, nodes: Mapping[str, StateNode], chart: ChartFile,
                problems: Problems) -> None:  # fmt: skip
    """``retry:`` names a known ``then``, outcomes not also routed under ``outcomes:``, and a
    counter that no declared data key already takes."""
    retry, loc = node.spec.retry, node.loc
    if retry is None:
        return
    if retry.then not in nodes:
        problems.add((*loc, "retry", "then"), f"unknown target {retry.then!r}")
    for index, outcome in enumerate(retry.on):
        if outcome in node.spec.outcomes:
            problems.add((*loc, "retry", "on", index), f"{outcome!r} is routed under outcomes: "
                         "too; retry routes it (drop one)")  # fmt: skip
        if outcome == DONE:
            problems.add((*loc, "retry", "on", index), "retry on done would never leave the state")
    counter = retry_counter(node.id)
    if counter in chart.data:
        problems.add(("data", counter), f"{counter!r} is the retry counter of state {node.id!r}; "
                     "choose another key", key=True)  # fmt: skip


def outside_events(nodes: Mapping[str, StateNode]) -> set[str]:
    """Events routed under some ``on:``: what the timeline, the API, the CLI and ``emit:`` send."""
    return {event for node in nodes.values() for event in node.spec.on}


def check_events_and_data(chart: ChartFile, nodes: dict[str, StateNode], problems: Problems) -> None:
    """``data:`` keys, ``emit:`` names, and each route's ``when:`` guard and ``set:`` values."""
    for key in chart.data:
        if not _IDENTIFIER.match(key):
            problems.add(("data", key), "data keys are lower-case identifiers", key=True)
        elif key in RESERVED:
            problems.add(("data", key), f"{key!r} is reserved; choose another key", key=True)
    routed = outside_events(nodes)
    data = chart_data(chart, nodes)
    names = guard_names(data)
    for node in nodes.values():
        for index, event in enumerate(node.spec.emit):
            if event not in routed:
                listing = ", ".join(sorted(routed)) or "none"
                problems.add((*node.loc, "emit", index), f"no state routes {event!r} under on: "
                             f"(routed: {listing})")  # fmt: skip
        for section in ("outcomes", "on"):
            for event, index, route in node.spec.routes(section):
                where = (*node.loc, section, event, *index)
                check_route(route, where, data, names, problems)


def check_route(route: Route, loc: Loc, data: Mapping[str, DataKey], names: Mapping[str, Type],
                problems: Problems) -> None:  # fmt: skip
    """A route's guard parses and is a condition over known names; each ``set:`` fits its key."""
    if route.when is not None:
        try:
            parse_condition(route.when, names)
        except ExprError as error:
            problems.add((*loc, "when"), f"{error}", offset=error.offset)
    for key, value in route.assign.items():
        where = (*loc, "set", key)
        if key not in data:
            known = ", ".join(sorted(data)) or "none declared"
            problems.add(where, f"no data key {key!r} (keys: {known})", key=True)
            continue
        spec = data[key]
        if spec.is_expression(value):
            try:
                kind = parse(value).check(names)
            except ExprError as error:
                problems.add(where, f"{error}", offset=error.offset)
                continue
            if kind.kind != spec.type or kind.optional:
                problems.add(where, f"data.{key} is a {spec.type}; this is {kind.describe()}")
        elif (problem := spec.problem(value)) is not None:
            problems.add(where, f"data.{key}: {value!r} {problem}")


def check_behaviors(
    nodes: dict[str, StateNode], registry: Mapping[str, type[Behavior]], problems: Problems,
    params_errors: list[tuple[Loc, ValidationError, type[BaseModel]]],
    broken: Mapping[str, str] | None = None,
    folder: Path | None = None,
) -> dict[str, tuple[type[Behavior], BaseModel]]:  # fmt: skip
    """Resolve each leaf's behavior and params; check outcomes against what it declares.
    ``broken``: installed plugins that do not load, by name, so their error is the located one.
    Params are validated with ``context={"folder": ...}``: the folder of the chart file that
    writes them (``folder`` for the top chart), for params that name files (a model)."""
    bound: dict[str, tuple[type[Behavior], BaseModel]] = {}
    known = ", ".join(sorted(registry)) or "none installed"
    for node in nodes.values():
        spec, loc = node.spec, node.loc
        if spec.behavior is None:
            continue
        cls = registry.get(spec.behavior)
        if cls is None and broken and spec.behavior in broken:
            problems.add((*loc, "behavior"), f"behavior {spec.behavior!r} is installed but "
                                             f"broken: {broken[spec.behavior]}")  # fmt: skip
            continue
        if cls is None:
            hint = difflib.get_close_matches(spec.behavior, list(registry), n=1)
            did_you_mean = f"; did you mean {hint[0]!r}?" if hint else ""
            problems.add((*loc, "behavior"),
                         f"unknown behavior {spec.behavior!r} (known: {known}){did_you_mean}")
            continue
        written_in = Path(loc[0].doc.file).parent if loc and isinstance(loc[0], Source) else folder
        try:
            params = cls.Params.model_validate(spec.params, context={"folder": written_in})
        except ValidationError as exc:
            params_errors.append(((*loc, "params"), exc, cls.Params))
            continue
        bound[node.id] = (cls, params)
        declared = set(cls.declared_outcomes(params))
        written = [(o, (*loc, "outcomes", o), True) for o in spec.outcomes]
        if spec.retry is not None:
            written += [(o, (*loc, "retry", "on", i), False) for i, o in enumerate(spec.retry.on)]
        for outcome, where, at_key in written:
            if outcome not in declared and outcome not in (TIMEOUT, DONE):
                listing = ", ".join(sorted(declared)) or "none"
                problems.add(where, f"behavior {cls.name!r} has no outcome {outcome!r} "
                             f"(declared: {listing})", key=at_key)  # fmt: skip
        for outcome in sorted(declared - node.routed()):
            problems.add((*loc, "outcomes") if spec.outcomes else loc,
                         f"outcome {outcome!r} of behavior {cls.name!r} has no route")  # fmt: skip
    return bound


def entered_with(state_id: str, nodes: dict[str, StateNode]) -> set[str]:
    """States that become active when ``state_id`` is entered: its ancestors and default children."""
    active = set()
    parent = nodes[state_id].parent
    while parent is not None:
        active.add(parent)
        parent = nodes[parent].parent
    stack = [state_id]
    while stack:
        current = stack.pop()
        active.add(current)
        node = nodes[current]
        if node.spec.parallel:
            stack.extend(node.children)
        elif node.children:
            stack.append(node.initial_child)
    return active


def check_reachability(chart: ChartFile, nodes: dict[str, StateNode], problems: Problems) -> None:
    """Every state is reachable from the initial configuration, and some final state is."""
    top = list(chart.states)
    start = top if chart.parallel else [chart.initial or top[0]]
    reached: set[str] = set()
    frontier = [s for s in start if s in nodes]
    while frontier:
        state_id = frontier.pop()
        for entered in entered_with(state_id, nodes) - reached:
            reached.add(entered)
            targets = [route.target for section in ("outcomes", "on")
                       for _, _, route in nodes[entered].routes(section)]  # fmt: skip
            frontier.extend(t for t in targets if t in nodes)
    for node in nodes.values():
        if node.id not in reached:
            problems.add(
                node.loc, f"state {node.id!r} is unreachable from the initial state", key=True
            )
    if not any(nodes[s].spec.final for s in reached):
        problems.add(
            ("states",), "no final state is reachable: the mission could never end", key=True
        )
        return
    ends = [s for s in reached if nodes[s].spec.final and nodes[s].spec.result == "success"
            and (nodes[s].parent is None if not chart.parallel else nodes[s].parent in top)]  # fmt: skip
    if not ends:
        problems.add(("states",), "no final state with result success is reachable at the top "
                     "(or in a top region): the mission could never be accomplished", key=True)  # fmt: skip
