"""A chart as W3C SCXML, so other statechart tools (SCXML editors, QtSCXML, python-statemachine's
own reader) can open it.

What maps: states, compounds with ``initial``, parallel states, finals, history (``<history>``
with a default transition), every route as a ``<transition>`` (``done`` as ``done.state.ID``),
timeouts as a delayed ``<send>`` on entry cancelled on exit, ``data:`` as an ECMAScript
``<datamodel>``, ``set:`` as ``<assign>``, ``when:`` as an ECMAScript ``cond``, ``emit:`` as
``<send>`` on entry, included sub-charts flattened under their namespaced ids, retries as the
counted routes they compile to. What SCXML has no word for rides along in the ``ateks:``
namespace: each leaf's behavior and params, a route's kind (``outcome``: only the state that
raised it routes it, a rule SCXML's broadcast events do not have), guards naming ``leg.``,
``obs.``, ``mission.`` or ``state.`` (kept as ``ateks:when``, no ``cond``), priorities,
``done_when`` and a final's ``result``.
"""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET

from ateks.chart.checks import inside
from ateks.chart.compiler import done_event, history_id
from ateks.chart.expr import tokens
from ateks.chart.loader import Chart
from ateks.chart.schema import DONE, TIMEOUT

SCXML_NS = "http://www.w3.org/2005/07/scxml"
ATEKS_NS = "https://github.com/ateks/ateks/scxml"
_ECMASCRIPT = {"and": "&&", "or": "||", "not": "!", "==": "===", "!=": "!=="}


def ecmascript(expression: str) -> str | None:
    """A guard as an ECMAScript condition over the datamodel (``data.tries`` is ``tries``), or
    None when it reads names SCXML's datamodel does not have."""
    parts = []
    for token in tokens(expression):
        if token.kind == "end":
            break
        if token.kind == "name":
            group, _, field = token.text.partition(".")
            if group != "data":
                return None
            parts.append(field)
        else:
            parts.append(_ECMASCRIPT.get(token.text, token.text))
    return " ".join(parts).replace("! ", "!")


def _literal(value: object) -> str:
    return json.dumps(value)


def export_scxml(chart: Chart) -> str:
    """The chart as an SCXML document (UTF-8 text)."""
    ET.register_namespace("", SCXML_NS)
    ET.register_namespace("ateks", ATEKS_NS)
    spec, nodes = chart.spec, chart.nodes
    data = chart.data
    root = ET.Element(f"{{{SCXML_NS}}}scxml", {"version": "1.0", "name": spec.chart,
                      "datamodel": "ecmascript" if data else "null"})  # fmt: skip
    if data:
        model = ET.SubElement(root, f"{{{SCXML_NS}}}datamodel")
        for key, key_spec in data.items():
            ET.SubElement(model, f"{{{SCXML_NS}}}data", {"id": key, "expr": _literal(key_spec.default)})

    def tag(name: str) -> str:
        return f"{{{SCXML_NS}}}{name}"

    def ateks(name: str) -> str:
        return f"{{{ATEKS_NS}}}{name}"

    def target_of(source: str, target: str) -> str:
        into_history = nodes[target].spec.history and not inside(source, target, nodes)
        return history_id(target) if into_history else target

    def state(parent: ET.Element, state_id: str) -> None:
        node = nodes[state_id]
        s = node.spec
        kind = "final" if s.final else "parallel" if s.parallel else "state"
        element = ET.SubElement(parent, tag(kind), {"id": state_id})
        if node.children and not s.parallel:
            element.set("initial", node.initial_child)
        if s.final and s.result != "success":
            element.set(ateks("result"), s.result)
        if state_id in chart.behaviors:
            element.set(ateks("behavior"), chart.behaviors[state_id][0].name)
            if s.params:
                element.set(ateks("params"), json.dumps(s.params, sort_keys=True))
        if s.priority is not None:
            element.set(ateks("priority"), str(s.priority))
        if s.parallel and s.done_when != "all":
            element.set(ateks("done_when"), s.done_when)
        if s.timeout is not None or s.emit:
            entry = ET.SubElement(element, tag("onentry"))
            if s.timeout is not None:
                ET.SubElement(entry, tag("send"), {"event": f"{TIMEOUT}.{state_id}",
                              "delay": f"{s.timeout:g}s", "id": f"{TIMEOUT}.{state_id}"})  # fmt: skip
            for event in s.emit:
                ET.SubElement(entry, tag("send"), {"event": event})
            if s.timeout is not None:
                leaving = ET.SubElement(element, tag("onexit"))
                ET.SubElement(leaving, tag("cancel"), {"sendid": f"{TIMEOUT}.{state_id}"})
        if s.history is not None:
            history = ET.SubElement(element, tag("history"),
                                    {"id": history_id(state_id), "type": s.history})  # fmt: skip
            ET.SubElement(history, tag("transition"), {"target": node.initial_child})
        for section in ("outcomes", "on"):
            for event, _, route in node.routes(section):
                name = (done_event(state_id) if event == DONE
                        else f"{TIMEOUT}.{state_id}" if event == TIMEOUT else event)  # fmt: skip
                attributes = {"event": name, "target": target_of(state_id, route.target)}
                if section == "outcomes" and event not in (DONE, TIMEOUT):
                    attributes[ateks("kind")] = "outcome"
                if route.when is not None:
                    condition = ecmascript(route.when)
                    if condition is not None:
                        attributes["cond"] = condition
                    attributes[ateks("when")] = route.when
                transition = ET.SubElement(element, tag("transition"), attributes)
                for key, value in route.assign.items():
                    if data[key].is_expression(value):
                        expr = ecmascript(value) or value
                    else:
                        expr = _literal(value)
                    ET.SubElement(transition, tag("assign"), {"location": key, "expr": expr})
        for child in node.children:
            state(element, child)

    top = list(spec.states)
    if spec.parallel:
        region = ET.SubElement(root, tag("parallel"), {"id": "root"})
        if spec.done_when != "all":
            region.set(ateks("done_when"), spec.done_when)
        for state_id in top:
            state(region, state_id)
    else:
        root.set("initial", spec.initial or top[0])
        for state_id in top:
            state(root, state_id)
    ET.indent(root, space="  ")
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"
