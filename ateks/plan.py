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
    glass: bool = False  #: a glass partition: the sonar hears it, the Kinect sees through it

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
    """Walls, doors, corridors and nodes of one building; ``jambs`` are the faces that run
    across a wall's thickness at each edge of a door's opening (the simulator cuts them), which
    the walls' outlines, drawn across the openings, do not hold."""

    name: str
    walls: tuple[PlanWall, ...]
    doors: dict[str, PlanDoor]
    corridors: dict[str, PlanCorridor]
    nodes: dict[str, Point]
    jambs: tuple[Segment, ...] = ()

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
        walls = (*(PlanWall(item.name, tuple(item.points), item.thickness) for item in world.walls),
                 *(PlanWall(item.name, tuple(item.points), item.thickness, glass=True) for item in world.glass))  # fmt: skip
        corridors = {c.name: PlanCorridor(c.name, c.centerline, c.width) for c in world.corridors}
        return cls(world.name, walls, doors, corridors, dict(world.nodes), _jambs(world, cuts))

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
        return self._outline_points(spacing)[0]

    def _outline_points(self, spacing: float) -> tuple[np.ndarray, np.ndarray]:
        """``wall_points`` and which of them lie on a glass partition."""
        chunks = [(segment_points(a, b, spacing), wall.glass) for wall in self.walls for a, b in wall.outline()]
        if not chunks:
            return np.zeros((0, 2)), np.zeros(0, np.bool_)
        return np.vstack([c for c, _ in chunks]), np.concatenate([np.full(len(c), on) for c, on in chunks])

    @property
    def solid_walls(self) -> np.ndarray:
        """``solid_wall_points`` at their default spacing, computed once per plan: the safety
        layer and Doorway Passing read them every tick, on every leg."""
        return self._solid[0]

    @property
    def solid_glass(self) -> np.ndarray:
        """Which of ``solid_walls`` lie on a glass partition, (N,): the Kinect sees through them."""
        return self._solid[1]

    @cached_property
    def _solid(self) -> tuple[np.ndarray, np.ndarray]:
        """``solid_walls`` and ``solid_glass``, from one pass."""
        return self._solid_points(0.05)

    def solid_wall_points(self, spacing: float = 0.05) -> np.ndarray:
        """``wall_points`` without those in a door's opening (the plan draws walls across it),
        with the jambs: where something sensed is known to be static."""
        return self._solid_points(spacing)[0]

    def _solid_points(self, spacing: float) -> tuple[np.ndarray, np.ndarray]:
        """``solid_wall_points`` and which of them lie on a glass partition."""
        points, glass = self._outline_points(spacing)
        for door in self.doors.values():
            keep = np.hypot(*(points - door.center).T) > door.width / 2
            points, glass = points[keep], glass[keep]
        # The jambs, corner to corner: the points along the faces stop up to ``spacing`` short
        # of the opening's edge, where a front corner leaving the door meets the wall.
        jambs = np.vstack([np.zeros((0, 2)), *(segment_points(a, b, spacing) for a, b in self.jambs)])
        return np.vstack([points, jambs]), np.concatenate([glass, np.zeros(len(jambs), np.bool_)])


def _jambs(world: WorldFile, cuts: dict[int, list[tuple[int, int, float]]]) -> tuple[Segment, ...]:
    """Both jambs of every door's opening, as the simulator cuts it: along the wall segment the
    door sits on, half the door's width each side of its centre, across the wall's thickness."""
    jambs = []
    for d, places in cuts.items():
        half = world.doors[d].width / 2
        for w, s, along in places:
            wall = world.walls[w]
            (ax, ay), (bx, by) = wall.points[s], wall.points[s + 1]
            length = math.hypot(bx - ax, by - ay)
            ux, uy = (bx - ax) / length, (by - ay) / length
            nx, ny = -uy * wall.thickness / 2, ux * wall.thickness / 2
            for edge in (along - half, along + half):
                x, y = ax + ux * edge, ay + uy * edge
                jambs.append(((x - nx, y - ny), (x + nx, y + ny)))
    return tuple(jambs)
