"""A chart as a diagram (Mermaid state diagram or Graphviz DOT), drawn from the chart file itself.

It shows what the author wrote, not how it compiles: routes leave the state that declares them
(a compound's ``done`` and ``timeout`` leave the compound), edges carry event names with
``[when]`` guards, ``H``/``H*`` mark history, finals are outlined (failures in red). No
python-statemachine internals (origin guards, pseudo-state ids) and no extra dependency.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

from ateks.chart.checks import inside
from ateks.chart.compiler import history_id
from ateks.chart.loader import Chart
from ateks.chart.schema import TIMEOUT

FORMATS = ("mermaid", "dot")


@dataclass(frozen=True)
class Edge:
    source: str
    target: str
    label: str
    #: The target is entered through its history (H / H*).
    through_history: bool


def edges(chart: Chart) -> list[Edge]:
    """Every route of the chart, in document order."""
    nodes = chart.nodes
    found = []
    for node in nodes.values():
        for section in ("outcomes", "on"):
            for event, _, route in node.routes(section):
                label = f"{event} ({node.spec.timeout:g} s)" if event == TIMEOUT else event
                if route.when is not None:
                    label += f" [{route.when}]"
                target = nodes[route.target]
                history = target.spec.history is not None and not inside(node.id, target.id, nodes)
                found.append(Edge(node.id, route.target, label, history))
    return found


def _ancestry(state: str, chart: Chart) -> list[str]:
    chain = []
    current: str | None = state
    while current is not None:
        chain.append(current)
        current = chart.nodes[current].parent
    return chain[::-1]


def _common_parent(a: str, b: str, chart: Chart) -> str | None:
    """The innermost compound holding both ``a`` and ``b`` (None: the chart's top level)."""
    common = None
    for x, y in zip(_ancestry(a, chart)[:-1], _ancestry(b, chart)[:-1], strict=False):
        if x != y:
            break
        common = x
    return common


def _id(state_id: str) -> str:
    """A state id both formats accept (an included state's ``door_a.align``: ``door_a__align``)."""
    return state_id.replace(".", "__")


def _label(text: str) -> str:
    return text.replace('"', "'").replace("\n", " ")


def _history_mark(kind: str | None) -> str:
    return "H*" if kind == "deep" else "H"


def mermaid(chart: Chart) -> str:
    """A Mermaid ``stateDiagram-v2``."""
    spec, nodes = chart.spec, chart.nodes
    by_parent: dict[str | None, list[Edge]] = {}
    for edge in edges(chart):
        by_parent.setdefault(_common_parent(edge.source, edge.target, chart), []).append(edge)
    lines = ["stateDiagram-v2"]

    def edge_lines(parent: str | None, indent: str) -> Iterator[str]:
        for edge in by_parent.get(parent, []):
            target = history_id(edge.target) if edge.through_history else edge.target
            yield f"{indent}{_id(edge.source)} --> {_id(target)} : {_label(edge.label)}"

    def body(children: tuple[str, ...] | list[str], initial: str | None, parallel: bool,
             parent: str | None, indent: str) -> Iterator[str]:  # fmt: skip
        for index, child in enumerate(children):
            if parallel and index:
                yield f"{indent}--"
            yield from state(child, indent)
        if initial is not None:
            yield f"{indent}[*] --> {_id(initial)}"
        yield from edge_lines(parent, indent)

    def state(state_id: str, indent: str) -> Iterator[str]:
        node = nodes[state_id]
        title = _label(node.spec.description or state_id.rsplit(".", 1)[-1])
        if node.children:
            yield f'{indent}state "{title}" as {_id(state_id)} {{'
            if node.spec.history is not None:
                mark = _history_mark(node.spec.history)
                yield f'{indent}    state "{mark}" as {_id(history_id(state_id))}'
            initial = None if node.spec.parallel else node.initial_child
            yield from body(node.children, initial, node.spec.parallel, state_id, indent + "    ")
            yield f"{indent}}}"
        else:
            yield f'{indent}state "{title}" as {_id(state_id)}'
            if node.spec.final:
                kind = "failure" if node.spec.result == "failure" else "final"
                yield f"{indent}class {_id(state_id)} {kind}"

    top = list(spec.states)
    if spec.parallel:
        lines.append(f'    state "{_label(spec.chart)}" as chart_{spec.chart.replace("-", "_")} {{')
        lines.extend(body(top, None, True, None, "        "))
        lines.append("    }")
    else:
        lines.extend(body(top, spec.initial or top[0], False, None, "    "))
    lines.append("    classDef final stroke-width:3px")
    lines.append("    classDef failure stroke-width:3px,stroke:#c0392b,color:#c0392b")
    return "\n".join(lines) + "\n"


def dot(chart: Chart) -> str:
    """Graphviz DOT: compounds are clusters; a compound's own routes leave its cluster."""
    spec, nodes = chart.spec, chart.nodes

    def anchor(state_id: str) -> str:
        """The node an edge to or from ``state_id`` attaches to (a compound: its first child)."""
        node = nodes[state_id]
        return anchor(node.children[0]) if node.children else _id(state_id)

    def cluster(state_id: str) -> str:
        return f"cluster_{_id(state_id)}"

    lines = [f'digraph "{_label(spec.chart)}" {{', "    compound=true;", "    rankdir=LR;",
             '    node [shape=box, style=rounded, fontname="Helvetica"];',
             '    edge [fontname="Helvetica", fontsize=10];']  # fmt: skip

    def state(state_id: str, indent: str) -> Iterator[str]:
        node = nodes[state_id]
        title = _label(node.spec.description or state_id.rsplit(".", 1)[-1])
        if node.children:
            yield f"{indent}subgraph {cluster(state_id)} {{"
            style = "dashed" if node.spec.parallel else "rounded"
            yield f'{indent}    label="{title}"; style={style};'
            if node.spec.history is not None:
                mark = _history_mark(node.spec.history)
                yield f'{indent}    {_id(history_id(state_id))} [label="{mark}", shape=circle];'
            if not node.spec.parallel:
                yield f'{indent}    init_{_id(state_id)} [shape=point, label=""];'
                yield f"{indent}    init_{_id(state_id)} -> {anchor(node.initial_child)};"
            for child in node.children:
                yield from state(child, indent + "    ")
            yield f"{indent}}}"
        elif node.spec.final:
            colour = ', color="#c0392b", fontcolor="#c0392b"' if node.spec.result == "failure" else ""
            yield f'{indent}{_id(state_id)} [label="{title}", peripheries=2{colour}];'
        else:
            yield f'{indent}{_id(state_id)} [label="{title}"];'

    top = list(spec.states)
    if not spec.parallel:
        lines.append('    init_ [shape=point, label=""];')
        lines.append(f"    init_ -> {anchor(spec.initial or top[0])};")
    for state_id in top:
        lines.extend(state(state_id, "    "))
    for edge in edges(chart):
        attributes = [f'label="{_label(edge.label)}"']
        if nodes[edge.source].children:
            attributes.append(f"ltail={cluster(edge.source)}")
        if edge.through_history:
            target = _id(history_id(edge.target))
        else:
            target = anchor(edge.target)
            if nodes[edge.target].children:
                attributes.append(f"lhead={cluster(edge.target)}")
        lines.append(f"    {anchor(edge.source)} -> {target} [{', '.join(attributes)}];")
    lines.append("}")
    return "\n".join(lines) + "\n"


def render(chart: Chart, fmt: str) -> str:
    """The chart in ``fmt`` (one of :data:`FORMATS`)."""
    if fmt == "mermaid":
        return mermaid(chart)
    if fmt == "dot":
        return dot(chart)
    raise ValueError(f"unknown format {fmt!r}; use {' or '.join(FORMATS)}")
