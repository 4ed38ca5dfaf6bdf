"""Near-field obstacle memory: what the Kinect saw close by, kept after it leaves the view.

Not in the paper. The Kinect sees 57 degrees ahead and nothing nearer than about 0.8 m, and sonar
cones are narrow at short range, so an obstacle the chair is turning past vanishes from every
sensor just when its corner is closest. The memory keeps the fine near-field cells of recent frames
in the world frame for ``memory_seconds`` (or the ``seconds`` it is made with); cells that fall inside the part of the view where the
Kinect would see them again, and do not show up, are forgotten at once (free-space carving).
"""

from __future__ import annotations

import math

import numpy as np

from ateks.geometry import MountPose, Pose2D
from ateks.perception.params import PerceptionParams


class NearFieldMemory:
    """World-frame obstacle cells, each with the time it was last seen."""

    def __init__(self, params: PerceptionParams, mount: MountPose, hfov: float,
                 visible_from: float = 1.0, seconds: float | None = None):  # fmt: skip
        self.params = params
        self.seconds = params.memory_seconds if seconds is None else seconds
        self.mount = mount
        self.half_fov = hfov / 2 - math.radians(3.0)
        self.visible_from = visible_from
        self.keys = np.zeros(0, np.int64)
        self.points = np.zeros((0, 2))
        self.seen = np.zeros(0)

    def update(self, time: float, pose: Pose2D, near_robot: np.ndarray) -> None:
        """Add this frame's near-field cells (robot frame); forget stale and carved-out ones."""
        cell = self.params.near_cell
        keep = self.seen >= time - self.seconds
        if len(self.points):
            local = pose.to_local(self.points)
            dx, dy = local[:, 0] - self.mount.x, local[:, 1] - self.mount.y
            in_view = (
                (np.hypot(dx, dy) >= self.visible_from)
                & (np.abs(np.arctan2(dy, dx)) <= self.half_fov)
                & (local[:, 0] <= self.params.near_extent_x)
            )
            keep &= ~in_view
        keys, points, seen = self.keys[keep], self.points[keep], self.seen[keep]
        if len(near_robot):
            world = pose.to_parent(near_robot)
            ij = np.floor(world / cell).astype(np.int64)
            new_keys = ij[:, 0] * 1_000_003 + ij[:, 1]
            new_keys, first = np.unique(new_keys, return_index=True)
            # Sorted by np.unique: a binary search finds the cells seen again (np.isin sorts both).
            at = np.minimum(np.searchsorted(new_keys, keys), len(new_keys) - 1)
            old = new_keys[at] != keys
            keys = np.concatenate((keys[old], new_keys))
            points = np.concatenate((points[old], (ij[first] + 0.5) * cell))
            seen = np.concatenate((seen[old], np.full(len(new_keys), time)))
        self.keys, self.points, self.seen = keys, points, seen

    def robot_points(self, pose: Pose2D) -> np.ndarray:
        """Every remembered cell in the robot frame of ``pose``, shape (M, 2)."""
        return pose.to_local(self.points) if len(self.points) else np.zeros((0, 2))
