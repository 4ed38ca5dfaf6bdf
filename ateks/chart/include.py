"""Sub-charts: ``include: FILE.yaml`` makes a state a compound whose children come from a file.

A sub-chart file says ``subchart:``, its ``parameters:`` (name -> default, ``null`` for required),
an ``initial:`` and its ``states:``. ``with: {name: value}`` at the include sets the parameters;
``${name}`` in any string of the file is replaced by its value (a string that is only
``${name}`` takes the value's type, so ``timeout: ${seconds}`` is a number; inside a flow
collection quote it, ``{seconds: "${seconds}"}``, as YAML reads ``{`` there). The included states
get ids under the including state's (``doorway_a.align``), so one file can be included many times;
a target inside the file names its own states first, then the including chart's. Problems point
into the included file at its own line; an include cycle is an error at the include that closes it.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict, Field

from ateks.chart.schema import DataValue, StateSpec
from ateks.files.diagnostics import Diagnostic, InputError
from ateks.files.yamlsource import Loc, YamlDocument, load_yaml, referenced_file, validate

#: Deepest chain of includes, so a long chain of files cannot exhaust the checker.
MAX_INCLUDE_DEPTH = 16
_PARAMETER = re.compile(r"\$\{([a-z][a-z0-9_]*)\}")


class SubChartFile(BaseModel):
    """A file meant to be included as the body of a state."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    subchart: str = Field(description="the sub-chart's name")
    description: str = ""
    parameters: dict[str, DataValue | None] = Field(
        default_factory=dict, description="name -> default (null: the include must give it)"
    )
    initial: str | None = Field(None, description="first state (default: the first)")
    states: dict[str, StateSpec] = Field(min_length=1)


@dataclass(frozen=True)
class Source:
    """Marks a key path as one inside an included file: diagnostics resolve it in ``doc``."""

    doc: YamlDocument


@dataclass(frozen=True)
class Included:
    """A loaded, substituted, validated sub-chart and where its states are written."""

    doc: YamlDocument
    spec: SubChartFile
    base: Loc


def located(doc: YamlDocument, loc: Loc, message: str, *, key: bool = False,
            offset: int | None = None) -> Diagnostic:  # fmt: skip
    """A diagnostic in the main document, or in the included one ``loc`` starts with."""
    if loc and isinstance(loc[0], Source):
        return loc[0].doc.diagnostic(loc[1:], message, key=key, offset=offset)
    return doc.diagnostic(loc, message, key=key, offset=offset)


def load_included(site: YamlDocument, site_loc: Loc, name: str, values: dict[str, Any],
                  chain: tuple[Path, ...]) -> tuple[Included | None, list[Diagnostic]]:  # fmt: skip
    """The sub-chart ``name`` as included at ``site_loc`` of ``site`` with ``values``."""
    include_loc = (*site_loc, "include")
    path, problems = referenced_file(site, include_loc, name)
    if path is None:
        return None, problems
    resolved = path.resolve()
    if resolved in chain:
        cycle = " -> ".join(p.name for p in (*chain[chain.index(resolved):], resolved))
        return None, [site.diagnostic(include_loc, f"include cycle: {cycle}")]
    if len(chain) >= MAX_INCLUDE_DEPTH:
        return None, [site.diagnostic(include_loc, f"includes nest more than {MAX_INCLUDE_DEPTH} deep")]
    try:
        doc = load_yaml(path)
    except InputError as error:
        return None, list(error.diagnostics)
    declared = doc.data.get("parameters") if isinstance(doc.data, dict) else None
    declared = declared if isinstance(declared, dict) else {}
    problems = []
    for key in values:
        if key not in declared:
            listing = ", ".join(sorted(declared)) or "none"
            problems.append(site.diagnostic((*site_loc, "with", key), f"sub-chart {name!r} has no "
                                            f"parameter {key!r} (parameters: {listing})", key=True))  # fmt: skip
    merged = {**declared, **values}
    for key, value in merged.items():
        if value is None:
            problems.append(site.diagnostic((*site_loc, "with") if values else include_loc,
                                            f"sub-chart {name!r} needs parameter {key!r}"))  # fmt: skip
    if problems:
        return None, problems
    _substitute(doc, merged, problems)
    if problems:
        return None, problems
    try:
        spec = validate(doc, SubChartFile)
    except InputError as error:
        return None, list(error.diagnostics)
    return Included(doc, spec, (Source(doc),)), []


def _text(value: Any) -> str:
    """A parameter's value inside a string, written as YAML would write it."""
    if isinstance(value, bool):
        return "true" if value else "false"
    return f"{value:g}" if isinstance(value, float) else str(value)


def _substitute(doc: YamlDocument, values: dict[str, Any], problems: list[Diagnostic]) -> None:
    """Replace ``${name}`` in every string below ``states`` (in place)."""

    def visit(value: Any, loc: Loc) -> Any:
        if isinstance(value, dict):
            return {key: visit(item, (*loc, key)) for key, item in value.items()}
        if isinstance(value, list):
            return [visit(item, (*loc, index)) for index, item in enumerate(value)]
        if not isinstance(value, str) or "${" not in value:
            return value
        whole = _PARAMETER.fullmatch(value)
        if whole and whole.group(1) in values:
            return values[whole.group(1)]
        for match in _PARAMETER.finditer(value):
            if match.group(1) not in values:
                listing = ", ".join(sorted(values)) or "none"
                problems.append(doc.diagnostic(loc, f"unknown parameter {match.group(1)!r} "
                                               f"(parameters: {listing})", offset=match.start()))  # fmt: skip
        return _PARAMETER.sub(lambda m: _text(values.get(m.group(1), m.group())), value)

    if isinstance(doc.data, dict) and "states" in doc.data:
        doc.data["states"] = visit(doc.data["states"], ("states",))
