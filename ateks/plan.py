"""The building plan: what a real chair may know of a building before it drives in it.

Walls (with glass partitions), doors with their normals, corridors and mission nodes; never the
furniture, which a behavior knows only from sensing. The runner derives the plan from the world
file and hands behaviors the plan, so a behavior cannot lean on the simulator's obstacle list.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING

import numpy as np

from ateks.geometry import polyline_faces, segment_points

if TYPE_CHECKING:
    from ateks.sim.world import WorldFile

Point = tuple[float, float]
Segment = tuple[Point, Point]


@dataclass(frozen=True)
class PlanWall:
    """A wall polyline (or glass partition) as drawn in the plan, openings not cut."""

    name: str | None
    points: tuple[Point, ...]
    thickness: float

    def faces(self) -> list[Segment]:
        """Both faces of each segment, half the thickness off the centre line."""
        return polyline_faces(self.points, self.thickness)

    def outline(self) -> list[Segment]:
        """The wall's whole outline as the simulator builds it: each segment's faces run on half
        the thickness past its ends, and the polyline's two ends are closed. For obstacle points:
        a 0.6 m shelf ends 0.3 m past its centre line's end, and a chair turning there meets it."""
        outline: list[Segment] = []
        points = [p for p, q in zip(self.points, (*self.points[1:], None), strict=True) if q != p]
        if len(points) < 2:
            return outline
        last = len(points) - 2 if points[0] != points[-1] else None  # a closed polyline has no ends
        for index, (a, b) in enumerate(zip(points, points[1:], strict=False)):
            dx, dy = b[0] - a[0], b[1] - a[1]
            length = math.hypot(dx, dy)
            ux, uy = dx / length * self.thickness / 2, dy / length * self.thickness / 2
            nx, ny = -uy, ux
            start, end = (a[0] - ux, a[1] - uy), (b[0] + ux, b[1] + uy)
            outline.append(((start[0] + nx, start[1] + ny), (end[0] + nx, end[1] + ny)))
            outline.append(((start[0] - nx, start[1] - ny), (end[0] - nx, end[1] - ny)))
            if index == 0 and last is not None:
                outline.append(((start[0] + nx, start[1] + ny), (start[0] - nx, start[1] - ny)))
            if index == last:
                outline.append(((end[0] + nx, end[1] + ny), (end[0] - nx, end[1] - ny)))
        return outline


@dataclass(frozen=True)
class PlanDoor:
    """A door: its centre, width and unit normal (from the world file or its wall); ``drawn``
    when the plan's walls run across it (a world's declared door, not one the building graph
    found in a gap)."""

    name: str
    center: Point
    width: float
    normal: Point
    drawn: bool = True


@dataclass(frozen=True)
class PlanCorridor:
    name: str
    centerline: tuple[Point, Point]
    width: float


@dataclass(frozen=True)
class BuildingPlan:
    """Walls, doors, corridors and nodes of one building."""

    name: str
    walls: tuple[PlanWall, ...]
    doors: dict[str, PlanDoor]
    corridors: dict[str, PlanCorridor]
    nodes: dict[str, Point]

    @classmethod
    def from_world(cls, world: WorldFile) -> BuildingPlan:
        """The plan of a world file: its walls, glass, doors, corridors and nodes."""
        from ateks.sim.world import door_wall_cuts

        cuts, _ = door_wall_cuts(world)
        doors = {}
        for index, door in enumerate(world.doors):
            if door.normal is not None:
                normal = door.normal
            else:
                w, s, _ = cuts[index][0]
                (ax, ay), (bx, by) = world.walls[w].points[s], world.walls[w].points[s + 1]
                length = math.hypot(bx - ax, by - ay)
                normal = (-(by - ay) / length, (bx - ax) / length)
            doors[door.name] = PlanDoor(door.name, door.center, door.width, normal)
        walls = tuple(PlanWall(item.name, tuple(item.points), item.thickness)
                      for item in (*world.walls, *world.glass))  # fmt: skip
        corridors = {c.name: PlanCorridor(c.name, c.centerline, c.width) for c in world.corridors}
        return cls(world.name, walls, doors, corridors, dict(world.nodes))

    def wall_faces(self, name: str) -> list[Segment]:
        """The faces of the plan's wall ``name``; empty when the plan has no such wall."""
        return [face for wall in self.walls if wall.name == name for face in wall.faces()]

    def wall_segments(self) -> np.ndarray:
        """Every wall's outline as segments (S, 4: ax, ay, bx, by), for telling walls from
        things that move."""
        segments = [(*a, *b) for wall in self.walls for a, b in wall.outline()]
        return np.array(segments, float).reshape(-1, 4)

    def wall_points(self, spacing: float = 0.05) -> np.ndarray:
        """Points every ``spacing`` metres along every wall's outline, (N, 2) world frame."""
        chunks = []
        for wall in self.walls:
            chunks += [segment_points(a, b, spacing) for a, b in wall.outline()]
        return np.vstack(chunks) if chunks else np.zeros((0, 2))

    @cached_property
    def solid_walls(self) -> np.ndarray:
        """``solid_wall_points`` at their default spacing, computed once per plan: the safety
        layer and Doorway Passing read them every tick, on every leg."""
        return self.solid_wall_points()

    def solid_wall_points(self, spacing: float = 0.05) -> np.ndarray:
        """``wall_points`` without those in a door's opening (the plan draws walls across it):
        where something sensed is known to be static."""
        points = self.wall_points(spacing)
        for door in self.doors.values():
            points = points[np.hypot(*(points - door.center).T) > door.width / 2]
        return points
