"""What the installed behaviors are: names, packages, outcomes and parameters, for `ateks behaviors`
(the FlexBE state library's view, from the plugins themselves)."""

from __future__ import annotations

import inspect
import re
import sys
import typing
from collections.abc import Mapping
from typing import Any

from pydantic import ValidationError

from ateks.behavior import Behavior, plugin_packages, registry
from ateks.chart.loader import Chart

_RST_ROLE = re.compile(r":\w+:`([^`]*)`")
_BOUNDS = (("minimum", ">="), ("exclusiveMinimum", ">"), ("maximum", "<="), ("exclusiveMaximum", "<"),
           ("minItems", "items >="), ("maxItems", "items <="))  # fmt: skip


def _type_of(schema: dict[str, Any]) -> str:
    """A parameter's type as a reader says it: ``number``, ``one of approach, align``, ..."""
    if "enum" in schema:
        return "one of " + ", ".join(map(str, schema["enum"]))
    if "anyOf" in schema:
        return " or ".join(_type_of(option) for option in schema["anyOf"])
    if schema.get("type") == "array" and "prefixItems" in schema:
        return "[" + ", ".join(_type_of(item) for item in schema["prefixItems"]) + "]"
    if schema.get("type") == "array" and "items" in schema:
        return f"list of {_type_of(schema['items'])}"
    return str(schema.get("type", "any"))


def _bounds(schema: dict[str, Any]) -> str:
    found = [f"{word} {schema[key]:g}" if isinstance(schema[key], float) else f"{word} {schema[key]}"
             for key, word in _BOUNDS if key in schema]  # fmt: skip
    return ", ".join(found)


def _summary(cls: type[Behavior]) -> str:
    """The first paragraph of the class's docstring (else its module's), as one plain line."""
    doc = cls.__dict__.get("__doc__") or sys.modules[cls.__module__].__doc__ or ""
    first = _RST_ROLE.sub(r"\1", inspect.cleandoc(doc).split("\n\n")[0])
    return " ".join(first.replace("``", "").split())


def _outcomes(cls: type[Behavior]) -> list[str]:
    """Every outcome the behavior can raise: with its default params and, where its outcomes
    depend on a choice (``mode``, ``phase``), with each value of it."""
    found = list(cls.outcomes)
    variants = [{}]
    for name, field in cls.Params.model_fields.items():
        if typing.get_origin(field.annotation) is typing.Literal:
            variants += [{name: value} for value in typing.get_args(field.annotation)]
    for variant in variants:
        try:
            found += cls.declared_outcomes(cls.Params(**variant))
        except ValidationError:  # Params that need values: the class's own list is what there is
            continue
    return list(dict.fromkeys(found))


def describe(cls: type[Behavior], package: tuple[str, str] = ("", "")) -> dict[str, Any]:
    """One behavior as plain data: what a chart author needs to use it."""
    schema = cls.Params.model_json_schema()
    parameters = []
    for name, field in cls.Params.model_fields.items():
        prop = schema.get("properties", {}).get(name, {})
        if field.is_required():
            default = None
        else:
            default = field.default if field.default_factory is None else field.default_factory()
        parameters.append({"name": name, "type": _type_of(prop), "default": default,
                           "required": field.is_required(), "bounds": _bounds(prop),
                           "description": field.description or ""})  # fmt: skip
    return {"name": cls.name, "package": package[0], "version": package[1],
            "description": _summary(cls), "outcomes": _outcomes(cls),
            "priority": cls.priority, "leg_needs": list(cls.leg_needs),
            "parameters": parameters}  # fmt: skip


def catalog(behaviors: Mapping[str, type[Behavior]] | None = None) -> list[dict[str, Any]]:
    """Every installed behavior (or those given), by name."""
    known = registry() if behaviors is None else behaviors
    packages = plugin_packages()
    return [describe(cls, packages.get(name, ("", ""))) for name, cls in sorted(known.items())]


def chart_events(chart: Chart) -> dict[str, dict[str, list[tuple[str, str]]]]:
    """The events a chart routes, by kind (``on``: sent from outside; ``outcomes``: raised by
    behaviors, ``timeout`` and ``done`` included), each with its (source, target) routes."""
    found: dict[str, dict[str, list[tuple[str, str]]]] = {"on": {}, "outcomes": {}}
    for node in chart.nodes.values():
        for section in ("on", "outcomes"):
            for event, _, route in node.routes(section):
                pair = (node.id, route.target)
                routes = found[section].setdefault(event, [])
                if pair not in routes:
                    routes.append(pair)
    return {kind: dict(sorted(events.items())) for kind, events in found.items()}
