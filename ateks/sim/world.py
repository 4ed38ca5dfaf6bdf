"""World files: the schema of ``worlds/**/world.yaml`` and its semantic checks.

Every obstacle is a 2D shape with a height band ``z: [z_min, z_max]`` (2.5D). Doors are named
openings cut into the wall they sit on; nodes, corridors and doors are what a mission refers to.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated, Any

import numpy as np
from pydantic import BaseModel, BeforeValidator, ConfigDict, Field, field_validator, model_validator

from ateks.files.diagnostics import InputError
from ateks.files.yamlsource import (
    WORLD_MAX_BYTES,
    WORLD_MAX_VALUES,
    Loc,
    YamlDocument,
    load_yaml,
    validate,
)
from ateks.geometry import polyline_faces

#: A world is a building: coordinates within 10 km of its origin and sizes up to 1 km, so no value
#: overflows the simulator's arithmetic or a figure's axes.
MAX_COORDINATE = 10_000.0
MAX_SIZE = 1_000.0
Coordinate = Annotated[float, Field(ge=-MAX_COORDINATE, le=MAX_COORDINATE)]
Point = tuple[Coordinate, Coordinate]
Positive = Annotated[float, Field(gt=0, le=MAX_SIZE)]


def _number_as_text(value: Any) -> Any:
    return str(value) if isinstance(value, int | float) and not isinstance(value, bool) else value


#: A node's name; YAML reads ``node: 6`` as a number, so numbers are taken as their text.
NodeName = Annotated[str, BeforeValidator(_number_as_text, json_schema_input_type=str | int | float)]


class _Strict(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")


class HeightBand(_Strict):
    """Vertical extent of an obstacle; written ``z: [z_min, z_max]`` in a world file."""

    z_min: float = Field(ge=0)
    z_max: float

    @classmethod
    def __get_pydantic_json_schema__(cls, core_schema: Any, handler: Any) -> dict[str, Any]:
        """Editors accept the pair form a world file uses as well as the mapping."""
        mapping = handler(core_schema)
        pair = {"type": "array", "minItems": 2, "maxItems": 2,
                "prefixItems": [{"type": "number", "minimum": 0}, {"type": "number"}]}  # fmt: skip
        return {"anyOf": [pair, mapping], "description": cls.__doc__}

    @model_validator(mode="before")
    @classmethod
    def _from_pair(cls, value: Any) -> Any:
        if isinstance(value, list | tuple):
            if len(value) != 2:
                raise ValueError("a height band is [z_min, z_max]")
            return {"z_min": value[0], "z_max": value[1]}
        return value

    @model_validator(mode="after")
    def _ordered(self) -> HeightBand:
        if self.z_max <= self.z_min:
            raise ValueError("z_max must be above z_min")
        return self


def _band(z_min: float, z_max: float) -> HeightBand:
    return HeightBand(z_min=z_min, z_max=z_max)


class Wall(_Strict):
    """A polyline of wall segments with a thickness; doors cut openings into it."""

    name: str | None = None
    points: list[Point] = Field(min_length=2)
    thickness: Positive = 0.1
    z: HeightBand = _band(0.0, 2.5)


class Door(_Strict):
    """A named opening in a wall; ``normal`` defaults to the wall's normal (pointing to +y / +x)."""

    name: str
    center: Point
    width: Positive
    normal: Point | None = None

    @field_validator("normal")
    @classmethod
    def _unit(cls, value: Point | None) -> Point | None:
        if value is None:
            return None
        length = math.hypot(*value)
        if length < 1e-9:
            raise ValueError("normal must not be zero")
        return (value[0] / length, value[1] / length)


class Box(_Strict):
    """A rectangular obstacle: cabinet, bed, wardrobe, wheelchair-height shelf."""

    name: str | None = None
    center: Point
    size: tuple[Positive, Positive]
    yaw_deg: float = 0.0
    z: HeightBand = _band(0.0, 1.0)


class Cylinder(_Strict):
    """A round obstacle: pillar, bin, plant pot, chair seen from above."""

    name: str | None = None
    center: Point
    radius: Positive
    z: HeightBand = _band(0.0, 1.0)


class Table(_Strict):
    """A table top (its own height band) on four square legs at its corners."""

    name: str | None = None
    center: Point
    size: tuple[Positive, Positive]
    yaw_deg: float = 0.0
    top: HeightBand = _band(0.70, 0.75)
    leg_size: Positive = 0.05
    leg_inset: float = Field(0.03, ge=0)

    @model_validator(mode="after")
    def _legs_fit(self) -> Table:
        if 2 * (self.leg_inset + self.leg_size) > min(self.size):
            raise ValueError("legs do not fit under the top (leg_size and leg_inset too large)")
        return self


class Glass(_Strict):
    """A glass panel: sonar hears it, the Kinect sees straight through it."""

    name: str | None = None
    points: list[Point] = Field(min_length=2)
    thickness: Positive = 0.02
    z: HeightBand = _band(0.0, 2.2)


class Corridor(_Strict):
    """A named corridor: its centreline from start to end and its width (for corridor following)."""

    name: str
    centerline: tuple[Point, Point]
    width: Positive


class WorldFile(_Strict):
    """The whole world file."""

    name: str
    description: str = ""
    walls: list[Wall] = []
    doors: list[Door] = []
    boxes: list[Box] = []
    cylinders: list[Cylinder] = []
    tables: list[Table] = []
    glass: list[Glass] = []
    corridors: list[Corridor] = []
    nodes: dict[NodeName, Point] = {}


def object_faces(world: WorldFile, name: str) -> list[tuple[Point, Point]]:
    """The straight faces (segments) of a named wall, box, table or glass panel, in world frame.

    A wall contributes both faces of each segment (offset by half its thickness); a box or table
    the four sides of its footprint. Raises KeyError for an unknown or round (cylinder) object.
    """
    faces: list[tuple[Point, Point]] = []
    for thick in (*world.walls, *world.glass):
        if thick.name == name:
            faces.extend(polyline_faces(thick.points, thick.thickness))
    for rect in (*world.boxes, *world.tables):
        if rect.name != name:
            continue
        c, s = math.cos(math.radians(rect.yaw_deg)), math.sin(math.radians(rect.yaw_deg))
        hx, hy = rect.size[0] / 2, rect.size[1] / 2
        corners = [(rect.center[0] + c * x - s * y, rect.center[1] + s * x + c * y)
                   for x, y in ((hx, hy), (-hx, hy), (-hx, -hy), (hx, -hy))]  # fmt: skip
        faces.extend(zip(corners, corners[1:] + corners[:1], strict=True))
    if not faces:
        raise KeyError(f"no wall, box, table or glass panel named {name!r} in world {world.name!r}")
    return faces


def door_wall_cuts(world: WorldFile) -> tuple[dict[int, list[tuple[int, int, float]]], list[Loc]]:
    """Which wall segment each door cuts: ``{door index: [(wall, segment, offset along it)]}``.

    Also returns the locations of doors that lie on no wall (a semantic error).
    """
    cuts: dict[int, list[tuple[int, int, float]]] = {}
    orphans: list[Loc] = []
    for d, door in enumerate(world.doors):
        centre = np.array(door.center)
        for w, wall in enumerate(world.walls):
            for s, (a, b) in enumerate(zip(wall.points, wall.points[1:], strict=False)):
                a_, b_ = np.array(a), np.array(b)
                length = float(np.hypot(*(b_ - a_)))
                if length < 1e-9:
                    continue
                direction = (b_ - a_) / length
                along = float(np.dot(centre - a_, direction))
                offset = centre - a_
                across = abs(float(direction[0] * offset[1] - direction[1] * offset[0]))
                if across <= wall.thickness / 2 + 1e-6 and 0 < along < length:
                    cuts.setdefault(d, []).append((w, s, along))
        if d not in cuts:
            orphans.append(("doors", d, "center"))
    return cuts, orphans


def semantic_problems(world: WorldFile) -> list[tuple[Loc, str]]:
    """Checks pydantic cannot express: unique names, doors on walls, doors that fit their wall."""
    problems: list[tuple[Loc, str]] = []
    for collection in ("doors", "corridors"):
        seen: dict[str, int] = {}
        for i, item in enumerate(getattr(world, collection)):
            if item.name in seen:
                problems.append(((collection, i, "name"), f"duplicate name {item.name!r}"))
            seen[item.name] = i
    named: dict[str, Loc] = {}
    for collection in ("walls", "boxes", "cylinders", "tables", "glass"):
        for i, item in enumerate(getattr(world, collection)):
            if item.name is None:
                continue
            if item.name in named:
                problems.append(((collection, i, "name"), f"duplicate object name {item.name!r}"))
            named[item.name] = (collection, i, "name")
    cuts, orphans = door_wall_cuts(world)
    for loc in orphans:
        problems.append((loc, "door does not lie on any wall segment"))
    for d, places in cuts.items():
        door = world.doors[d]
        for w, s, along in places:
            a, b = world.walls[w].points[s], world.walls[w].points[s + 1]
            length = math.hypot(b[0] - a[0], b[1] - a[1])
            if along - door.width / 2 < 0 or along + door.width / 2 > length:
                problems.append(
                    (("doors", d, "width"), f"door runs past the end of wall {w} segment {s}")
                )
    return problems


def load_world(path: str | Path) -> WorldFile:
    """Load and fully check a world file; raises :class:`InputError` listing every problem."""
    doc = load_yaml(path, max_bytes=WORLD_MAX_BYTES, max_values=WORLD_MAX_VALUES)
    return check_world_document(doc)


def check_world_document(doc: YamlDocument) -> WorldFile:
    """Validate an already-parsed world document (schema, then semantic checks)."""
    world = validate(doc, WorldFile)
    problems = semantic_problems(world)
    if problems:
        raise InputError([doc.diagnostic(loc, message) for loc, message in problems])
    return world
