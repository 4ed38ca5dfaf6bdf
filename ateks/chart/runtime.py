"""A running chart: sends events, reports the active states, tells a listener what was entered/left."""

from __future__ import annotations

from collections.abc import Callable

from statemachine import State

from ateks.chart.compiler import ROOT
from ateks.chart.data import ChartData
from ateks.chart.loader import Chart
from ateks.chart.scope import Scope

StateHook = Callable[[str], None]


class _Listener:
    """python-statemachine's generic enter/exit hooks, forwarded by state id."""

    def __init__(self, on_enter: StateHook, on_exit: StateHook):
        self._on_enter = on_enter
        self._on_exit = on_exit

    def on_enter_state(self, state: State, **_) -> None:
        if state.id != ROOT:
            self._on_enter(state.id)

    def on_exit_state(self, state: State, **_) -> None:
        if state.id != ROOT:
            self._on_exit(state.id)


class ChartRuntime:
    """One live instance of a compiled chart. Entering its initial states happens on construction;
    ``scope`` is what its guards read (by default: the chart's data at their defaults)."""

    def __init__(self, chart: Chart, on_enter: StateHook, on_exit: StateHook,
                 scope: Scope | None = None):  # fmt: skip
        self.chart = chart
        self.scope = scope if scope is not None else Scope(ChartData(chart.data))
        #: Compounds re-entered through their history during the current event.
        self.resuming: set[str] = set()
        self.machine = chart.machine(listeners=[_Listener(on_enter, on_exit)])
        self.machine.ateks_scope = self.scope
        self.machine.ateks_resuming = self.resuming
        self._active: list[str] | None = None
        self._leaves: list[str] | None = None

    def active(self) -> list[str]:
        """Active states, outermost first in document order (kept until the next event: the
        runner asks several times a tick)."""
        if self._active is None:
            ids = {state.id for state in self.machine.configuration} - {ROOT}
            self._active = sorted(ids, key=self.chart.leaf_order)
        return list(self._active)

    def active_leaves(self) -> list[str]:
        """Active states that run behaviors, in document order."""
        if self._leaves is None:
            self._leaves = [s for s in self.active() if not self.chart.nodes[s].children]
        return list(self._leaves)

    def send(self, event: str, origin: str | None = None) -> None:
        """Process one event to completion (python-statemachine runs the macrostep); ``origin``:
        the state whose behavior raised it, None for an outside event (routed by ``on:``)."""
        try:
            self.machine.send(event, origin=origin)
        finally:
            self.resuming.clear()
            self._active = self._leaves = None

    def failed_finals(self) -> list[str]:
        """Active final states whose ``result`` is failure."""
        nodes = self.chart.nodes
        return [
            s for s in self.active() if nodes[s].spec.final and nodes[s].spec.result == "failure"
        ]

    @property
    def finished(self) -> bool:
        """The mission is over: a failure final state is active anywhere, or every top-level
        region that has a successful final state is in a final state (with the chart's
        ``done_when: any``: one of them)."""
        spec, nodes = self.chart.spec, self.chart.nodes
        if self.failed_finals():
            return True
        active = set(self.active())
        if not spec.parallel:
            return any(nodes[s].spec.final for s in active if nodes[s].parent is None)
        regions = [r for r in spec.states
                   if any(nodes[c].spec.final and nodes[c].spec.result != "failure"
                          for c in nodes[r].children)]  # fmt: skip
        done = [any(c in active and nodes[c].spec.final for c in nodes[r].children)
                for r in regions]  # fmt: skip
        return bool(regions) and (any(done) if spec.done_when == "any" else all(done))
