"""YAML files that remember where every key and value came from.

PyYAML's composer keeps a mark on every node; we build plain Python data from the node tree and keep
a map from key path to ``(line, column)``, so a pydantic error at ``walls.3.thickness`` can be
reported as ``world.yaml:41:18: walls.3.thickness: ...``.
"""

from __future__ import annotations

import math
import types
import typing
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TypeVar

import yaml
from pydantic import BaseModel, ValidationError

from ateks.files.diagnostics import Diagnostic, InputError

Loc = tuple[str | int, ...]
ModelT = TypeVar("ModelT", bound=BaseModel)


@dataclass
class YamlDocument:
    """Plain data of one YAML file plus the source position of every value and key."""

    file: str
    data: Any
    value_positions: dict[Loc, tuple[int, int]] = field(default_factory=dict)
    key_positions: dict[Loc, tuple[int, int]] = field(default_factory=dict)
    #: Scalars written on one line, by how many characters their text starts after their position
    #: (1 for a quoted one), so a diagnostic can point inside the text (a guard expression's column).
    inline_scalars: dict[Loc, int] = field(default_factory=dict)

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

    def diagnostic(self, loc: Loc, message: str, *, key: bool = False,
                   offset: int | None = None) -> Diagnostic:  # fmt: skip
        """A diagnostic anchored at ``loc`` (the key path is printed as given, dot-joined);
        ``offset`` characters into a one-line scalar's text."""
        line, column = self.position(loc, key=key)
        if offset is not None and not key and self.resolve(loc) == loc and loc in self.inline_scalars:
            column += self.inline_scalars[loc] + offset
        return Diagnostic(self.file, line, column, dotted(loc), message)


def dotted(loc: Loc) -> str:
    """``('walls', 3, 'thickness')`` -> ``walls.3.thickness``."""
    return ".".join(str(part) for part in loc)


#: What one file may ask of the reader, so that a hostile file costs a second, not gigabytes: its
#: size, its values after every alias is expanded (a "billion laughs" file is a few hundred bytes),
#: and how deep its collections nest.
MAX_BYTES = 1_000_000
MAX_VALUES = 20_000
MAX_DEPTH = 64
#: World files may be larger: a map imported from a building (``ateks import rosmap``) is mostly
#: wall points. At this bound a file takes about 15 s to read and check.
WORLD_MAX_BYTES = 8_000_000
WORLD_MAX_VALUES = 250_000

_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)  # libyaml when PyYAML was built with it
_SCALARS = yaml.SafeLoader("")
_MAP, _SEQ, _MERGE = ("tag:yaml.org,2002:map", "tag:yaml.org,2002:seq",
                      "tag:yaml.org,2002:merge")  # fmt: skip


def _mark(node: yaml.Node | yaml.Event) -> tuple[int, int]:
    return node.start_mark.line + 1, node.start_mark.column + 1


class _Refused(Exception):
    """The file asks for more than the reader gives; carries where and why."""

    def __init__(self, where: tuple[int, int], message: str):
        super().__init__(message)
        self.where = where


def _check_bounds(text: str, max_values: int) -> None:
    """One pass over the parse events, before anything is built: nesting depth, the number of
    values with aliases expanded, and aliases used inside their own anchor (a cycle)."""
    sizes: dict[str, int] = {}
    open_anchors: list[tuple[str | None, int]] = []
    total = 0
    for event in yaml.parse(text, Loader=_LOADER):
        if isinstance(event, yaml.AliasEvent):
            if any(anchor == event.anchor for anchor, _ in open_anchors):
                raise _Refused(_mark(event), f"alias *{event.anchor} inside its own anchor: "
                                             "a structure that contains itself")  # fmt: skip
            total += sizes.get(event.anchor, 0)
        elif isinstance(event, yaml.ScalarEvent):
            total += 1
            if event.anchor is not None:
                sizes[event.anchor] = 1
        elif isinstance(event, yaml.CollectionStartEvent):
            total += 1
            open_anchors.append((event.anchor, total))
            if len(open_anchors) > MAX_DEPTH:
                raise _Refused(_mark(event), f"nested deeper than {MAX_DEPTH} levels")
        elif isinstance(event, yaml.CollectionEndEvent):
            anchor, first = open_anchors.pop()
            if anchor is not None:
                sizes[anchor] = total - first + 1
        if total > max_values:
            raise _Refused(_mark(event), f"more than {max_values} values with aliases expanded")


def _scalar(node: yaml.ScalarNode, loc: Loc, doc: YamlDocument, errors: list[Diagnostic]) -> Any:
    if node.start_mark.line == node.end_mark.line and node.style in (None, "'", '"'):
        doc.inline_scalars[loc] = 0 if node.style is None else 1
    try:
        value = _SCALARS.construct_object(node)
        if not isinstance(value, float) or math.isfinite(value):
            return value
        problem = f"{node.value!r}: only finite numbers are allowed"
    except yaml.constructor.ConstructorError as exc:
        problem = exc.problem or "cannot be read"
    except (ValueError, TypeError, OverflowError, KeyError, AttributeError, IndexError):
        # PyYAML's constructors raise these for a tagged scalar they cannot read
        # (``!!bool "maybe"`` is a KeyError, ``!!timestamp "x"`` an AttributeError)
        problem = f"{node.value!r} is not a valid {node.tag.rsplit(':', 1)[-1]}"
    line, column = _mark(node)
    errors.append(Diagnostic(doc.file, line, column, dotted(loc), problem))
    return None


def _merged(node: yaml.Node, loc: Loc, doc: YamlDocument, errors: list[Diagnostic]) -> list:
    """The (key node, value node) pairs a ``<<`` merge key brings in, from one mapping or a list
    of them; keys written in the mapping itself win over merged ones, as YAML 1.1 says."""
    sources = node.value if isinstance(node, yaml.SequenceNode) else [node]
    pairs: list = []
    for source in sources:
        if not isinstance(source, yaml.MappingNode):
            line, column = _mark(source)
            errors.append(Diagnostic(doc.file, line, column, dotted(loc),
                                     "a << merge key takes a mapping or a list of mappings"))  # fmt: skip
            continue
        pairs.extend(pair for pair in source.value if pair[0].tag != _MERGE)
    return pairs


def _build(node: yaml.Node, loc: Loc, doc: YamlDocument, errors: list[Diagnostic]) -> Any:
    doc.value_positions[loc] = _mark(node)
    if isinstance(node, yaml.MappingNode | yaml.SequenceNode) and node.tag not in (_MAP, _SEQ):
        line, column = _mark(node)
        errors.append(Diagnostic(doc.file, line, column, dotted(loc), f"tag {node.tag!r} is not "
                                 "allowed: write a plain mapping or list"))  # fmt: skip
        return None
    if isinstance(node, yaml.MappingNode):
        own = [pair for pair in node.value if pair[0].tag != _MERGE]
        merged = [pair for key_node, value_node in node.value if key_node.tag == _MERGE
                  for pair in _merged(value_node, loc, doc, errors)]  # fmt: skip
        result: dict[Any, Any] = {}
        for key_node, value_node in own:
            key = _key(key_node, loc, doc, errors)
            if key is None:
                continue
            if key in result:
                line, column = _mark(key_node)
                errors.append(
                    Diagnostic(doc.file, line, column, dotted((*loc, key)), "duplicate key")
                )
                continue
            doc.key_positions[(*loc, key)] = _mark(key_node)
            result[key] = _build(value_node, (*loc, key), doc, errors)
        for key_node, value_node in merged:
            key = _key(key_node, loc, doc, errors)
            if key is not None and key not in result:
                doc.key_positions[(*loc, key)] = _mark(key_node)
                result[key] = _build(value_node, (*loc, key), doc, errors)
        return result
    if isinstance(node, yaml.SequenceNode):
        return [_build(item, (*loc, i), doc, errors) for i, item in enumerate(node.value)]
    return _scalar(node, loc, doc, errors)


def _key(node: yaml.Node, loc: Loc, doc: YamlDocument, errors: list[Diagnostic]) -> Any:
    """A mapping key as plain data, or None (with an error) when it is not a scalar."""
    if node.tag == "tag:yaml.org,2002:bool":
        return node.value  # YAML 1.1 reads `on:` / `yes:` keys as booleans; keep the text
    if isinstance(node, yaml.ScalarNode):
        key = _scalar(node, (*loc, "<key>"), doc, errors)
        if isinstance(key, str | int | float | bool):
            return key
    line, column = _mark(node)
    errors.append(Diagnostic(doc.file, line, column, dotted(loc), "keys must be scalars"))
    return None


def _line_column(text: str, index: int) -> tuple[int, int]:
    line = text.count("\n", 0, index) + 1
    return line, index - (text.rfind("\n", 0, index) + 1) + 1


def parse_yaml(text: str, file: str, *, max_values: int = MAX_VALUES) -> YamlDocument:
    """Parse YAML text within the reader's bounds; raises :class:`InputError` for syntax errors,
    bad bytes, refused sizes, duplicate keys and values no safe loader builds, each located."""
    doc = YamlDocument(file=file, data=None)
    try:
        _check_bounds(text, max_values)
        root = yaml.compose(text, Loader=_LOADER)
    except _Refused as refused:
        raise InputError([Diagnostic(file, *refused.where, "", str(refused))]) from None
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line, column = (mark.line + 1, mark.column + 1) if mark else (1, 1)
        raise InputError(
            [Diagnostic(file, line, column, "", f"YAML syntax: {exc.problem}")]
        ) from None
    except yaml.reader.ReaderError as exc:
        line, column = _line_column(text, exc.position)
        code = exc.character if isinstance(exc.character, int) else ord(exc.character)
        raise InputError([Diagnostic(file, line, column, "", f"character U+{code:04X} (a control "
                                     "character) is not allowed in YAML")]) from None  # fmt: skip
    if root is None:
        raise InputError([Diagnostic(file, 1, 1, "", "the file is empty")])
    errors: list[Diagnostic] = []
    doc.data = _build(root, (), doc, errors)
    if errors:
        raise InputError(errors)
    return doc


def load_yaml(path: str | Path, *, max_bytes: int = MAX_BYTES, max_values: int = MAX_VALUES) -> YamlDocument:
    """Read and parse a YAML file; a missing, unreadable, oversized or non-UTF-8 file, and a
    directory, device or pipe, is an :class:`InputError` too."""
    path = Path(path)
    if path.exists() and not path.is_file():
        raise InputError([Diagnostic(str(path), 1, 1, "", "not a regular file")])
    try:
        with path.open("rb") as stream:
            data = stream.read(max_bytes + 1)
    except OSError as exc:
        raise InputError(
            [Diagnostic(str(path), 1, 1, "", f"cannot read file: {exc.strerror}")]
        ) from None
    if len(data) > max_bytes:
        raise InputError([Diagnostic(str(path), 1, 1, "", f"larger than {max_bytes} bytes")])
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        before = data[: exc.start].decode("utf-8", "replace")
        line, column = _line_column(before, len(before))
        raise InputError([Diagnostic(str(path), line, column, "",
                                     "not UTF-8 text (bytes no UTF-8 text contains)")]) from None  # fmt: skip
    return parse_yaml(text, str(path), max_values=max_values)


def referenced_file(doc: YamlDocument, loc: Loc, name: str) -> tuple[Path | None, list[Diagnostic]]:
    """The file a document names at ``loc``, by the one rule for references: relative to the
    naming file's folder, a regular file ending in ``.yaml`` or ``.yml``. Checked before the file
    is opened, so a scenario cannot have ``/etc/passwd`` parsed and echoed in an error."""
    path = Path(doc.file).parent / name
    if path.suffix.lower() not in (".yaml", ".yml"):
        return None, [doc.diagnostic(loc, f"{name!r} is not a .yaml or .yml file")]
    if not path.is_file():
        return None, [doc.diagnostic(loc, f"no such file: {path}")]
    return path, []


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
        loc = _written(doc, (*base, *error["loc"]), missing=error["type"] == "missing")
        if error["type"] == "extra_forbidden":
            expected = _fields_at(model, tuple(error["loc"][:-1]))
            hint = f" (expected one of: {', '.join(expected)})" if expected else ""
            diagnostics.append(doc.diagnostic(loc, f"unknown key{hint}", key=True))
        elif error["type"] == "missing":
            diagnostics.append(doc.diagnostic(loc, "required key is missing"))
        else:
            diagnostics.append(doc.diagnostic(loc, _message(error)))
    return sorted(diagnostics, key=lambda d: (d.line, d.column))


def validation_message(exc: ValidationError) -> str:
    """Every error of a pydantic validation on one line, each with the key it is about: for a
    value checked after its file was read (a leg's perception overrides on the scenario's)."""
    problems = []
    for error in exc.errors(include_url=False):
        where = ".".join(str(part) for part in error["loc"])
        problems.append(f"{where}: {_message(error)}" if where else _message(error))
    return "; ".join(problems)


def _message(error: dict) -> str:
    """A pydantic error's message as a diagnostic says it (a validator's own words as written)."""
    return error["msg"].removeprefix("Value error, ")


def _written(doc: YamlDocument, loc: Loc, *, missing: bool) -> Loc:
    """An error's path as the file writes it: pydantic's union tags (``str``, a discriminator's
    tag) left out, a missing key kept."""
    kept: Loc = ()
    for element in loc:
        if (*kept, element) in doc.value_positions or (*kept, element) in doc.key_positions:
            kept = (*kept, element)
    return (*kept, loc[-1]) if missing and loc and kept[-1:] != loc[-1:] else kept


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
                return [field.alias or name for name, field in member.model_fields.items()]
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
            written = {field.alias or name: field for name, field in member.model_fields.items()}
            if isinstance(element, str) and element in written:
                stepped.append(written[element].annotation)
        elif origin in (list, tuple) and isinstance(element, int):
            stepped.extend(typing.get_args(member)[:1])
        elif origin is dict:
            stepped.append(typing.get_args(member)[1])
    return stepped
