"""Load a chart file: parse, validate, check statically, bind behaviors, compile."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

from pydantic import BaseModel
from statemachine import StateChart
from statemachine.exceptions import InvalidDefinition

from ateks.behavior import Behavior, broken_plugins, registry
from ateks.chart.checks import (
    Problems,
    StateNode,
    chart_data,
    check_behaviors,
    check_reachability,
    check_structure,
    flatten,
)
from ateks.chart.compiler import compile_chart
from ateks.chart.include import Source, located
from ateks.chart.schema import ChartFile, DataKey
from ateks.files.diagnostics import InputError
from ateks.files.yamlsource import YamlDocument, load_yaml, validate, validation_diagnostics


@dataclass(frozen=True)
class Chart:
    """A checked, compiled chart with every leaf bound to its behavior class and params."""

    file: str
    spec: ChartFile
    nodes: dict[str, StateNode]
    behaviors: dict[str, tuple[type[Behavior], BaseModel]]
    machine: type[StateChart]

    @property
    def name(self) -> str:
        return self.spec.chart

    @cached_property
    def data(self) -> dict[str, DataKey]:
        """Every data key of a run: those declared and the retry counters."""
        return chart_data(self.spec, self.nodes)

    def leaf_order(self, state_id: str) -> int:
        """Document order of a state, used to break priority ties."""
        return self.nodes[state_id].order

    @cached_property
    def remembered_states(self) -> frozenset[str]:
        """Leaf states a ``history:`` restores: children of a shallow-history compound and every
        descendant of a deep-history one. Their behaviors are kept when left, to resume."""
        remembered = set()
        for state, node in self.nodes.items():
            if node.children:
                continue
            parent, direct = node.parent, True
            while parent is not None:
                history = self.nodes[parent].spec.history
                if history == "deep" or (history == "shallow" and direct):
                    remembered.add(state)
                    break
                parent, direct = self.nodes[parent].parent, False
        return frozenset(remembered)

    @cached_property
    def priorities(self) -> dict[str, int]:
        """Each leaf's ``priority:`` from the chart: its own, else its nearest ancestor's."""
        found = {}
        for state, node in self.nodes.items():
            current: str | None = state
            while current is not None and self.nodes[current].spec.priority is None:
                current = self.nodes[current].parent
            if current is not None and not node.children:
                found[state] = self.nodes[current].spec.priority
        return found


def load_chart(path: str | Path, behaviors: Mapping[str, type[Behavior]] | None = None) -> Chart:
    """Load ``path``; raises :class:`InputError` listing every problem found."""
    return check_chart_document(load_yaml(path), behaviors)


def check_chart_document(
    doc: YamlDocument, behaviors: Mapping[str, type[Behavior]] | None = None
) -> Chart:
    """Validate, check and compile an already-parsed chart document."""
    spec = validate(doc, ChartFile)
    known = registry() if behaviors is None else behaviors
    problems = Problems()
    nodes = flatten(spec, problems, doc)
    check_structure(spec, nodes, problems)
    params_errors: list = []
    broken = broken_plugins() if behaviors is None else None
    bound = check_behaviors(nodes, known, problems, params_errors, broken, Path(doc.file).parent)
    if not problems.found and not problems.diagnostics:
        check_reachability(spec, nodes, problems)
    diagnostics = [located(doc, loc, msg, key=key, offset=offset)
                   for loc, msg, key, offset in problems.found]  # fmt: skip
    diagnostics.extend(problems.diagnostics)
    for base, exc, model in params_errors:
        if base and isinstance(base[0], Source):
            diagnostics.extend(validation_diagnostics(base[0].doc, exc, model, base=base[1:]))
        else:
            diagnostics.extend(validation_diagnostics(doc, exc, model, base=base))
    if diagnostics:
        unique = dict.fromkeys(diagnostics)  # a sub-chart included twice says its problem once
        raise InputError(sorted(unique, key=lambda d: (d.file != doc.file, d.file, d.line,
                                                       d.column)))  # fmt: skip
    try:
        machine = compile_chart(spec, nodes)
    except InvalidDefinition as exc:
        raise InputError(
            [doc.diagnostic((), f"python-statemachine rejects the chart: {exc}")]
        ) from None
    return Chart(doc.file, spec, nodes, bound, machine)
