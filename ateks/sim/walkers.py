"""Who walks where: a scenario's ``people:`` entries (:class:`PersonSpec`), and the walkers the
simulator flies (:class:`Walker`, routes in world coordinates) with the cylinders the sensors
see them as. How they move is :mod:`ateks.sim.people`."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from ateks.sim.obstacles import CIRCLE, KINECT_VISIBLE, SONAR_VISIBLE, Obstacles
from ateks.sim.world import NodeName, Point

#: A route point: coordinates [x, y] or the name of a node of the world.
Waypoint = Point | NodeName


class PersonSpec(BaseModel):
    """One entry of a scenario's ``people:`` list."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    name: str | None = Field(None, min_length=1, max_length=100,
                             description="default person-1, person-2, ... in list order")
    route: list[Waypoint] = Field(min_length=2, max_length=1000,
                                  description="points [x, y] or world node names, walked in order")
    speed: float = Field(1.2, gt=0, le=2.5, description="preferred walking speed [m/s]")
    start_time: float = Field(0.0, ge=0, le=86_400,
                              description="[s] stands at the first point until then")
    loop: bool = Field(False, description="walk the route back and forth for the whole run")
    reacts: bool = Field(True, description="avoid the chair, other people and walls (ORCA); "
                         "false: walk the route regardless (still stopping at walls)")
    radius: float = Field(0.25, ge=0.1, le=1.0, description="[m]")
    height: float = Field(1.75, ge=0.3, le=2.5, description="[m]")


@dataclass(frozen=True)
class Walker:
    """A person as the simulator flies it: its route in world coordinates."""

    name: str
    route: tuple[tuple[float, float], ...]
    speed: float = 1.2
    start_time: float = 0.0
    loop: bool = False
    reacts: bool = True
    radius: float = 0.25
    height: float = 1.75


def walkers_of(people: Sequence[PersonSpec], nodes: dict[str, tuple[float, float]]) -> tuple[Walker, ...]:
    """The scenario's people with their node names resolved (every name must be in ``nodes``)."""
    return tuple(
        Walker(person.name or f"person-{index + 1}",
               tuple((float(p[0]), float(p[1])) if not isinstance(p, str) else tuple(nodes[p])
                     for p in person.route),
               person.speed, person.start_time, person.loop, person.reacts, person.radius,
               person.height)
        for index, person in enumerate(people)
    )  # fmt: skip


def person_primitives(walkers: Sequence[Walker]) -> Obstacles:
    """One upright cylinder per walker at its first route point, seen by the Kinect and the sonar;
    the simulator moves their centres every period."""
    count = len(walkers)
    return Obstacles(
        kind=np.full(count, CIRCLE, np.int8),
        center=np.array([w.route[0] for w in walkers], float).reshape(count, 2),
        half=np.array([(w.radius, w.radius) for w in walkers], float).reshape(count, 2),
        cos=np.ones(count),
        sin=np.zeros(count),
        z=np.array([(0.0, w.height) for w in walkers], float).reshape(count, 2),
        flags=np.full(count, KINECT_VISIBLE | SONAR_VISIBLE, np.uint8),
        labels=tuple(f"person {w.name!r}" for w in walkers),
    )
