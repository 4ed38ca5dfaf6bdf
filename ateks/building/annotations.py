"""``annotations.yaml``: what a user adds to a building graph that its world cannot say.

Rooms and doors are named by a point (a room by a point inside it, a door by a point near it), so
the names survive a re-import that numbers the derived regions differently.
"""

from __future__ import annotations

from pathlib import Path

from pydantic import BaseModel, ConfigDict, Field

from ateks.files.yamlsource import YamlDocument, load_yaml, validate
from ateks.sim.world import NodeName, Point

Name = str


class Annotations(BaseModel):
    """Names for rooms and doors, nodes to add, doors to close."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    rooms: dict[Name, Point] = Field(default_factory=dict,
                                     description="room name: a point inside the room")
    doors: dict[Name, Point] = Field(default_factory=dict,
                                     description="door name: a point within 1.5 m of the door")
    nodes: dict[NodeName, Point] = Field(default_factory=dict, description="nodes to add")
    closed: list[Name] = Field(default_factory=list, description="doors the planner must not use")


def load_annotations(path: str | Path) -> tuple[YamlDocument, Annotations]:
    """The annotations file and its validated content (an InputError, located, when invalid)."""
    doc = load_yaml(path)
    return doc, validate(doc, Annotations)
