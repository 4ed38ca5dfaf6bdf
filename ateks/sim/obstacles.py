"""A world file compiled to flat arrays of 2.5D primitives (oriented rectangles and circles).

Both the ray casters and the physics read the same arrays, so what the sensors see and what the
chair bumps into can never disagree.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ateks.geometry import footprint_circle_gap
from ateks.sim.world import WorldFile, door_wall_cuts

RECT, CIRCLE = 0, 1
KINECT_VISIBLE, SONAR_VISIBLE = 1, 2
#: A rectangle's corners in units of its half extents, counter-clockwise from (+x, +y).
_CORNERS = np.array([[1.0, 1.0], [-1.0, 1.0], [-1.0, -1.0], [1.0, -1.0]])


@dataclass(frozen=True)
class Obstacles:
    """Primitive ``k`` is a rectangle (centre, half extents, heading) or a circle (radius in
    ``half[k, 0]``) occupying heights ``z[k, 0]..z[k, 1]``; ``labels[k]`` names it for contacts."""

    kind: np.ndarray
    center: np.ndarray
    half: np.ndarray
    cos: np.ndarray
    sin: np.ndarray
    z: np.ndarray
    flags: np.ndarray
    labels: tuple[str, ...]

    def __len__(self) -> int:
        return len(self.kind)

    def visible_to(self, flag: int) -> np.ndarray:
        """Indices of the primitives a sensor with ``flag`` can see."""
        return np.flatnonzero(self.flags & flag)

    def merged(self, other: Obstacles) -> Obstacles:
        """These primitives followed by ``other``'s."""
        return Obstacles(
            kind=np.concatenate((self.kind, other.kind)),
            center=np.concatenate((self.center, other.center)),
            half=np.concatenate((self.half, other.half)),
            cos=np.concatenate((self.cos, other.cos)),
            sin=np.concatenate((self.sin, other.sin)),
            z=np.concatenate((self.z, other.z)),
            flags=np.concatenate((self.flags, other.flags)),
            labels=self.labels + other.labels,
        )

    def reach(self) -> np.ndarray:
        """Each primitive's reach from its centre (a rectangle's corner, a circle's radius): no
        part of it lies nearer a point than the point's distance to its centre less its reach."""
        return np.where(self.kind == RECT, np.hypot(self.half[:, 0], self.half[:, 1]), self.half[:, 0])

    def rect_corners(self, k: int) -> np.ndarray:
        """The four corners (4, 2) of rectangle ``k``, counter-clockwise."""
        return self._corners(np.array([k]))[0]

    def _corners(self, rects: np.ndarray) -> np.ndarray:
        """The four corners (K, 4, 2) of each rectangle of ``rects``, counter-clockwise."""
        local = _CORNERS[None] * self.half[rects, None, :]
        c, s = self.cos[rects, None], self.sin[rects, None]
        return np.stack((c * local[..., 0] - s * local[..., 1], s * local[..., 0] + c * local[..., 1]),
                        axis=-1) + self.center[rects, None, :]  # fmt: skip

    def overlapped_by(self, x: float, y: float, theta: float, length: float, width: float,
                      below: float) -> np.ndarray:  # fmt: skip
        """Indices of the primitives reaching lower than ``below`` that a ``length`` x ``width``
        footprint at (x, y, theta) overlaps (the separating-axis test; touching is no overlap):
        where a chair placed there would start in a collision."""
        c, s = math.cos(theta), math.sin(theta)
        chair = _CORNERS * (length / 2, width / 2) @ np.array([[c, s], [-s, c]]) + (x, y)
        low = self.z[:, 0] < below
        rects = np.flatnonzero(low & (self.kind == RECT))
        circles = np.flatnonzero(low & (self.kind == CIRCLE))
        rx, ry = self.cos[rects], self.sin[rects]
        axes = np.stack((np.broadcast_to((c, s), (len(rects), 2)), np.broadcast_to((-s, c), (len(rects), 2)),
                         np.stack((rx, ry), -1), np.stack((-ry, rx), -1)), axis=1)  # (K, 4, 2)  # fmt: skip
        theirs = np.einsum("kcd,kad->kac", self._corners(rects), axes)
        ours = np.einsum("cd,kad->kac", chair, axes)
        apart = (ours.max(-1) <= theirs.min(-1)) | (theirs.max(-1) <= ours.min(-1))
        hit = rects[~apart.any(axis=1)]
        gaps = footprint_circle_gap(x, y, theta, self.center[circles, 0], self.center[circles, 1],
                                    self.half[circles, 0], length, width)  # fmt: skip
        return np.sort(np.concatenate((hit, circles[np.asarray(gaps) < 0])))


class _Builder:
    def __init__(self) -> None:
        self.rows: list[tuple[int, float, float, float, float, float, float, float, int, str]] = []

    def rect(self, cx, cy, hx, hy, yaw, z, flags, label) -> None:
        self.rows.append((RECT, cx, cy, hx, hy, yaw, z.z_min, z.z_max, flags, label))

    def circle(self, cx, cy, r, z, flags, label) -> None:
        self.rows.append((CIRCLE, cx, cy, r, r, 0.0, z.z_min, z.z_max, flags, label))

    def segment(self, a, b, thickness, z, flags, label, extend=(True, True)) -> None:
        """A thick segment as a rectangle, lengthened by half the thickness at joined ends."""
        a, b = np.asarray(a, float), np.asarray(b, float)
        length = float(np.hypot(*(b - a)))
        direction = (b - a) / length
        a = a - direction * (thickness / 2 if extend[0] else 0.0)
        b = b + direction * (thickness / 2 if extend[1] else 0.0)
        mid = (a + b) / 2
        half_length = float(np.hypot(*(b - a))) / 2
        yaw = math.atan2(direction[1], direction[0])
        self.rect(mid[0], mid[1], half_length, thickness / 2, yaw, z, flags, label)

    def build(self) -> Obstacles:
        if not self.rows:
            empty = np.zeros((0, 2))
            return Obstacles(np.zeros(0, np.int8), empty, empty, np.zeros(0), np.zeros(0),
                             empty, np.zeros(0, np.uint8), ())  # fmt: skip
        kind, cx, cy, hx, hy, yaw, z0, z1, flags, labels = zip(*self.rows, strict=True)
        yaw_arr = np.array(yaw)
        return Obstacles(
            kind=np.array(kind, np.int8),
            center=np.column_stack((cx, cy)).astype(float),
            half=np.column_stack((hx, hy)).astype(float),
            cos=np.cos(yaw_arr),
            sin=np.sin(yaw_arr),
            z=np.column_stack((z0, z1)).astype(float),
            flags=np.array(flags, np.uint8),
            labels=tuple(labels),
        )


def _label(kind: str, index: int, name: str | None) -> str:
    return f"{kind} {name!r}" if name else f"{kind} #{index}"


def compile_obstacles(world: WorldFile) -> Obstacles:
    """Turn every wall piece, box, cylinder, table part and glass panel into a primitive."""
    out = _Builder()
    both = KINECT_VISIBLE | SONAR_VISIBLE
    cuts, _ = door_wall_cuts(world)
    gaps: dict[tuple[int, int], list[tuple[float, float]]] = {}
    for d, places in cuts.items():
        for w, s, along in places:
            half = world.doors[d].width / 2
            gaps.setdefault((w, s), []).append((along - half, along + half))
    for w, wall in enumerate(world.walls):
        label = _label("wall", w, wall.name)
        for s, (a, b) in enumerate(zip(wall.points, wall.points[1:], strict=False)):
            a_, b_ = np.array(a, float), np.array(b, float)
            length = float(np.hypot(*(b_ - a_)))
            if length < 1e-9:
                continue
            direction = (b_ - a_) / length
            start, start_joined = 0.0, True
            for gap_start, gap_end in sorted(gaps.get((w, s), [])):
                if gap_start > start + 1e-6:
                    out.segment(a_ + direction * start, a_ + direction * gap_start,
                                wall.thickness, wall.z, both, label, (start_joined, False))  # fmt: skip
                start, start_joined = gap_end, False
            if length > start + 1e-6:
                out.segment(a_ + direction * start, b_, wall.thickness, wall.z, both, label,
                            (start_joined, True))  # fmt: skip
    for i, box in enumerate(world.boxes):
        out.rect(*box.center, box.size[0] / 2, box.size[1] / 2, math.radians(box.yaw_deg), box.z,
                 both, _label("box", i, box.name))  # fmt: skip
    for i, cyl in enumerate(world.cylinders):
        out.circle(*cyl.center, cyl.radius, cyl.z, both, _label("cylinder", i, cyl.name))
    for i, table in enumerate(world.tables):
        label = _label("table", i, table.name)
        yaw = math.radians(table.yaw_deg)
        out.rect(*table.center, table.size[0] / 2, table.size[1] / 2, yaw, table.top, both,
                 f"{label} top")  # fmt: skip
        leg_band = table.top.model_copy(update={"z_min": 0.0, "z_max": table.top.z_min})
        offset_x = table.size[0] / 2 - table.leg_inset - table.leg_size / 2
        offset_y = table.size[1] / 2 - table.leg_inset - table.leg_size / 2
        c, s = math.cos(yaw), math.sin(yaw)
        for n, (sx, sy) in enumerate(((1, 1), (-1, 1), (-1, -1), (1, -1))):
            lx, ly = sx * offset_x, sy * offset_y
            out.rect(table.center[0] + c * lx - s * ly, table.center[1] + s * lx + c * ly,
                     table.leg_size / 2, table.leg_size / 2, yaw, leg_band, both,
                     f"{label} leg {n + 1}")  # fmt: skip
    for i, pane in enumerate(world.glass):
        label = _label("glass", i, pane.name)
        for a, b in zip(pane.points, pane.points[1:], strict=False):
            out.segment(a, b, pane.thickness, pane.z, SONAR_VISIBLE, label)
    return out.build()
