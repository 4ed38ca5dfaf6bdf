"""JSON Schemas of the files users write, for editors' YAML language support and check-jsonschema.

They are pydantic's schemas of the file models, made to say what ``ateks check`` says where a
schema can: a state's ``behavior`` is one of the installed behaviors and its ``params`` are that
behavior's own (``if``/``then`` on ``behavior``), a leg's ``params`` are keyed by behavior, and the
descriptions are plain text. What needs the other files (a target state, a leg's door, an event a
chart routes) is left to ``ateks check``.
"""

from __future__ import annotations

import json
import re
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from ateks.behavior import Behavior, registry
from ateks.building.annotations import Annotations
from ateks.chart.include import SubChartFile
from ateks.chart.schema import ChartFile
from ateks.ros.topic_map import TopicMap
from ateks.scenario import ScenarioFile
from ateks.sim.world import WorldFile
from ateks.sweep.spec import SweepFile

FILES = {"chart": ChartFile, "subchart": SubChartFile, "world": WorldFile, "scenario": ScenarioFile,
         "sweep": SweepFile, "annotations": Annotations, "topics": TopicMap}
_RST_LITERAL = re.compile(r"``([^`]*)``")


def file_schema(kind: str, behaviors: Mapping[str, type[Behavior]] | None = None) -> dict[str, Any]:
    """The JSON Schema of one kind of file (one of :data:`FILES`)."""
    known = dict(registry() if behaviors is None else behaviors)
    schema = FILES[kind].model_json_schema()
    defs = schema.setdefault("$defs", {})
    params = _params_schemas(known, defs)
    if "StateSpec" in defs:
        _type_behaviors(defs["StateSpec"], params)
    if "Leg" in defs:
        defs["Leg"]["properties"]["params"] = {
            "type": "object", "additionalProperties": False, "properties": params,
            "description": "params overrides per behavior name, for this leg only"}  # fmt: skip
    schema = _plain_text(schema)
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    schema["title"] = f"ATEKS {kind} file"
    return schema


def _params_schemas(known: Mapping[str, type[Behavior]], defs: dict[str, Any]) -> dict[str, Any]:
    """Each behavior's ``Params`` schema, its own definitions merged into ``defs`` under a prefix."""
    found = {}
    for name, cls in sorted(known.items()):
        prefix = f"{name}__"
        sub = cls.Params.model_json_schema(ref_template=f"#/$defs/{prefix}{{model}}")
        for key, value in sub.pop("$defs", {}).items():
            defs[prefix + key] = value
        found[name] = sub
    return found


def _type_behaviors(state: dict[str, Any], params: dict[str, Any]) -> None:
    state["properties"]["behavior"] = {
        "anyOf": [{"enum": sorted(params)}, {"type": "null"}],
        "description": "behavior plugin run while this leaf is active (one installed: "
                       "`ateks behaviors` lists them)"}  # fmt: skip
    state["allOf"] = [{"if": {"properties": {"behavior": {"const": name}}, "required": ["behavior"]},
                       "then": {"properties": {"params": schema}}}
                      for name, schema in params.items()]  # fmt: skip


def _plain_text(value: Any) -> Any:
    """Descriptions without reStructuredText's double backticks (editors show them raw)."""
    if isinstance(value, dict):
        return {key: (_RST_LITERAL.sub(r"\1", item) if key == "description" and isinstance(item, str)
                      else _plain_text(item)) for key, item in value.items()}  # fmt: skip
    if isinstance(value, list):
        return [_plain_text(item) for item in value]
    return value


def write_schemas(directory: str | Path,
                  behaviors: Mapping[str, type[Behavior]] | None = None) -> list[Path]:  # fmt: skip
    """Write ``<kind>.schema.json`` for every file kind into ``directory``."""
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    written = []
    for kind in FILES:
        path = directory / f"{kind}.schema.json"
        path.write_text(json.dumps(file_schema(kind, behaviors), indent=2) + "\n")
        written.append(path)
    return written
