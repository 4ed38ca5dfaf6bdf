"""YAML files that remember where every key and value came from.

PyYAML's composer keeps a mark on every node; we build plain Python data from the node tree and keep
a map from key path to ``(line, column)``, so a pydantic error at ``walls.3.thickness`` can be
reported as ``world.yaml:41:18: walls.3.thickness: ...``.
"""

from __future__ import annotations

import types
import typing
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TypeVar

import yaml
from pydantic import BaseModel, ValidationError

from ateks.diagnostics import Diagnostic, InputError

Loc = tuple[str | int, ...]
ModelT = TypeVar("ModelT", bound=BaseModel)


@dataclass
class YamlDocument:
    """Plain data of one YAML file plus the source position of every value and key."""

    file: str
    data: Any
    value_positions: dict[Loc, tuple[int, int]] = field(default_factory=dict)
    key_positions: dict[Loc, tuple[int, int]] = field(default_factory=dict)

    def resolve(self, loc: Loc) -> Loc:
        """The longest prefix of ``loc`` that exists in the file, skipping pydantic's union tags."""
        resolved: Loc = ()
        for element in loc:
            candidate = (*resolved, element)
            if candidate in self.value_positions:
                resolved = candidate
        return resolved

    def position(self, loc: Loc, *, key: bool = False) -> tuple[int, int]:
        """1-based (line, column) of the value (or, with ``key``, of the key) at ``loc``."""
        path = self.resolve(loc)
        if key and path in self.key_positions:
            return self.key_positions[path]
        return self.value_positions.get(path, (1, 1))

    def diagnostic(self, loc: Loc, message: str, *, key: bool = False) -> Diagnostic:
        """A diagnostic anchored at ``loc`` (the key path is printed as given, dot-joined)."""
        line, column = self.position(loc, key=key)
        return Diagnostic(self.file, line, column, dotted(loc), message)


def dotted(loc: Loc) -> str:
    """``('walls', 3, 'thickness')`` -> ``walls.3.thickness``."""
    return ".".join(str(part) for part in loc)


_SCALARS = yaml.SafeLoader("")


def _mark(node: yaml.Node) -> tuple[int, int]:
    return node.start_mark.line + 1, node.start_mark.column + 1


def _build(node: yaml.Node, loc: Loc, doc: YamlDocument, errors: list[Diagnostic]) -> Any:
    doc.value_positions[loc] = _mark(node)
    if isinstance(node, yaml.MappingNode):
        result: dict[Any, Any] = {}
        for key_node, value_node in node.value:
            if key_node.tag == "tag:yaml.org,2002:bool":
                key = (
                    key_node.value
                )  # YAML 1.1 reads `on:` / `yes:` keys as booleans; keep the text
            else:
                key = _build(key_node, (*loc, "<key>"), doc, errors)
                del doc.value_positions[(*loc, "<key>")]
            if not isinstance(key, str | int | float | bool):
                line, column = _mark(key_node)
                errors.append(
                    Diagnostic(doc.file, line, column, dotted(loc), "keys must be scalars")
                )
                continue
            if key in result:
                line, column = _mark(key_node)
                errors.append(
                    Diagnostic(doc.file, line, column, dotted((*loc, key)), "duplicate key")
                )
                continue
            doc.key_positions[(*loc, key)] = _mark(key_node)
            result[key] = _build(value_node, (*loc, key), doc, errors)
        return result
    if isinstance(node, yaml.SequenceNode):
        return [_build(item, (*loc, i), doc, errors) for i, item in enumerate(node.value)]
    return _SCALARS.construct_object(node)


def parse_yaml(text: str, file: str) -> YamlDocument:
    """Parse YAML text; raises :class:`InputError` for syntax errors and duplicate keys."""
    doc = YamlDocument(file=file, data=None)
    try:
        root = yaml.compose(text, Loader=yaml.SafeLoader)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line, column = (mark.line + 1, mark.column + 1) if mark else (1, 1)
        raise InputError(
            [Diagnostic(file, line, column, "", f"YAML syntax: {exc.problem}")]
        ) from None
    if root is None:
        raise InputError([Diagnostic(file, 1, 1, "", "the file is empty")])
    errors: list[Diagnostic] = []
    doc.data = _build(root, (), doc, errors)
    if errors:
        raise InputError(errors)
    return doc


def load_yaml(path: str | Path) -> YamlDocument:
    """Read and parse a YAML file; a missing or unreadable file is an :class:`InputError` too."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise InputError(
            [Diagnostic(str(path), 1, 1, "", f"cannot read file: {exc.strerror}")]
        ) from None
    return parse_yaml(text, str(path))


def validate(doc: YamlDocument, model: type[ModelT], *, context: dict | None = None) -> ModelT:
    """Validate a document against a pydantic model, converting every error to a diagnostic."""
    try:
        return model.model_validate(doc.data, context=context)
    except ValidationError as exc:
        raise InputError(validation_diagnostics(doc, exc, model)) from None


def validation_diagnostics(
    doc: YamlDocument, exc: ValidationError, model: type[BaseModel], base: Loc = ()
) -> list[Diagnostic]:
    """One diagnostic per pydantic error, anchored where the offending text is."""
    diagnostics = []
    for error in exc.errors(include_url=False):
        loc = (*base, *error["loc"])
        if error["type"] == "extra_forbidden":
            expected = _fields_at(model, tuple(error["loc"][:-1]))
            hint = f" (expected one of: {', '.join(expected)})" if expected else ""
            diagnostics.append(doc.diagnostic(loc, f"unknown key{hint}", key=True))
        elif error["type"] == "missing":
            diagnostics.append(doc.diagnostic(loc, "required key is missing"))
        else:
            message = error["msg"].removeprefix("Value error, ")
            diagnostics.append(doc.diagnostic(loc, message))
    return sorted(diagnostics, key=lambda d: (d.line, d.column))


def _fields_at(model: type[BaseModel], loc: Loc) -> list[str]:
    """Field names of the model reached by following ``loc`` through ``model``'s annotations."""
    candidates: list[Any] = [model]
    for element in loc:
        next_candidates: list[Any] = []
        for annotation in candidates:
            next_candidates.extend(_step(annotation, element))
        candidates = next_candidates or candidates
    for annotation in candidates:
        for member in _members(annotation):
            if isinstance(member, type) and issubclass(member, BaseModel):
                return list(member.model_fields)
    return []


def _members(annotation: Any) -> list[Any]:
    """Flatten Annotated / Union / Optional into their member types."""
    origin = typing.get_origin(annotation)
    if origin is typing.Annotated:
        return _members(typing.get_args(annotation)[0])
    if origin is typing.Union or origin is types.UnionType:
        return [m for arg in typing.get_args(annotation) for m in _members(arg)]
    return [annotation]


def _step(annotation: Any, element: str | int) -> list[Any]:
    stepped = []
    for member in _members(annotation):
        origin = typing.get_origin(member)
        if isinstance(member, type) and issubclass(member, BaseModel):
            if isinstance(element, str) and element in member.model_fields:
                stepped.append(member.model_fields[element].annotation)
        elif origin in (list, tuple) and isinstance(element, int):
            stepped.extend(typing.get_args(member)[:1])
        elif origin is dict:
            stepped.append(typing.get_args(member)[1])
    return stepped
