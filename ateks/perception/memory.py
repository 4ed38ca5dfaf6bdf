"""Near-field obstacle memory: what the Kinect saw close by, kept after it leaves the view.

Not in the paper. The Kinect sees 57 degrees ahead and nothing nearer than about 0.8 m, and sonar
cones are narrow at short range, so an obstacle the chair is turning past vanishes from every
sensor just when its corner is closest. The memory keeps the fine near-field cells of recent frames
in the world frame for ``memory_seconds`` (or the ``seconds`` it is made with), and those within
``reach`` of the chair's centre whatever their age: a chair beside a table top it saw on the way
in cannot see it again that close, however long it stands or turns there. Cells that fall inside
the part of the view where the Kinect would see them again, and do not show up, are forgotten at
once (free-space carving). So are cells a sonar looks straight through: on its axis and nearer
than its echo, where what the Kinect saw there reaches the height the ring listens at from above
and goes down to it, or on below the bottom of the Kinect's view (a person who stood beside the
chair and walked off; never a table top above the ring or a box below it, which no sonar hears).
"""

from __future__ import annotations

import math

import numba
import numpy as np

from ateks.geometry import MountPose, Pose2D, local_xy, parent_xy
from ateks.perception.clearance import sonar_bearings
from ateks.perception.movers import blob_labels
from ateks.perception.params import PerceptionParams


def sonar_audible(points: np.ndarray, heights: np.ndarray, mount: MountPose, vfov: float,
                  sonar_height: float, slack: float, blob_cell: float = 0.0,
                  blob_share: float = 0.5) -> np.ndarray:  # fmt: skip
    """Which near-field cells (robot-frame ``points`` (M, 2), each cell's lowest and highest
    point ``heights`` (M, 2)) a sonar listening at ``sonar_height`` would hear: the highest at or
    above it, the lowest within ``slack`` of it or of the bottom of the Kinect's view there
    (seen from 1 m up, a person's legs show only from about 0.8 m on). With ``blob_cell``, every
    cell reaching the ring's height of a blob (cells of ``blob_cell`` that touch) at least
    ``blob_share`` of whose cells are heard is heard too: the cells at a person's edge hold a
    few points that miss their legs, a table top's cells hardly any that reach the floor."""
    reach = np.hypot(points[:, 0] - mount.x, points[:, 1] - mount.y)
    bottom = mount.z - reach * math.tan(mount.tilt + vfov / 2)
    tall = heights[:, 1] >= sonar_height
    heard = tall & (heights[:, 0] <= np.maximum(bottom, sonar_height) + slack)
    if blob_cell <= 0 or not heard.any():
        return heard
    labels = blob_labels(points, blob_cell)
    share = np.bincount(labels, heard) / np.bincount(labels)
    return heard | (tall & (share[labels] >= blob_share))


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
        self.audible = np.zeros(0, np.bool_)

    def update(self, time: float, pose: Pose2D, near_robot: np.ndarray, reach: float = 0.0,
               audible: np.ndarray | None = None) -> None:  # fmt: skip
        """Add this frame's near-field cells (robot frame), ``audible`` where a sonar would hear
        them (none when omitted); forget stale and carved-out ones, keeping the stale ones within
        ``reach`` of the chair's centre."""
        near_robot = np.asarray(near_robot, float).reshape(-1, 2)
        heard = np.zeros(len(near_robot), np.bool_) if audible is None else np.asarray(audible, np.bool_)
        self.keys, self.points, self.seen, self.audible = _remember(
            self.keys, self.points, self.seen, self.audible, time - self.seconds, pose.x, pose.y,
            math.cos(pose.theta), math.sin(pose.theta), self.mount.x, self.mount.y,
            self.visible_from, self.half_fov, self.params.near_extent_x, near_robot, heard,
            self.params.near_cell, time, reach,
        )  # fmt: skip

    def forget_near(self, centres: np.ndarray, radii: np.ndarray, audible_only: bool = False) -> None:
        """Drop the cells within ``radii`` of world points ``centres`` (K, 2), only those a sonar
        would hear when ``audible_only``: where something that moves is now, what was
        remembered there was that thing; where a person stands, what reaches down to the ring
        (their legs) is them, and a table top above it is not."""
        if not len(self.points) or not len(centres):
            return
        gaps = np.hypot(*(self.points[:, None, :] - np.asarray(centres)[None, :, :]).transpose(2, 0, 1))
        keep = (gaps > np.asarray(radii)[None, :]).all(axis=1)
        self._keep(keep | ~self.audible if audible_only else keep)

    def carve_sonar(self, pose: Pose2D, mounts: np.ndarray, ranges: np.ndarray) -> None:
        """Drop the audible cells a sonar looks straight through: within ``carve_cone_deg`` of its
        axis and ``carve_margin`` nearer than its echo (no echo: nearer than ``carve_reach``)."""
        p = self.params
        heard = np.flatnonzero(self.audible)
        if not len(heard):
            return
        distance, off_axis = sonar_bearings(pose.to_local(self.points[heard]), mounts)
        free = np.where(np.isfinite(ranges), np.minimum(ranges, p.carve_reach), p.carve_reach) - p.carve_margin
        through = ((off_axis <= math.radians(p.carve_cone_deg) / 2) & (distance < free[None, :])).any(axis=1)
        if through.any():
            keep = np.ones(len(self.points), np.bool_)
            keep[heard[through]] = False
            self._keep(keep)

    def _keep(self, keep: np.ndarray) -> None:
        self.keys, self.points = self.keys[keep], self.points[keep]
        self.seen, self.audible = self.seen[keep], self.audible[keep]

    def robot_points(self, pose: Pose2D) -> np.ndarray:
        """Every remembered cell in the robot frame of ``pose``, shape (M, 2)."""
        return pose.to_local(self.points) if len(self.points) else np.zeros((0, 2))


@numba.njit(cache=True, nogil=True)
def _remember(keys, points, seen, audible, oldest, x, y, c, s, mount_x, mount_y, visible_from,
              half_fov, extent_x, near_robot, heard, cell, time, reach):  # fmt: skip
    """One update: the cells kept (seen since ``oldest`` or within ``reach`` of the chair at
    (x, y), and not in view, where the Kinect would see them again), then this frame's cells,
    each once (key order), with their first point and whether a sonar would hear it.

    A cell seen again moves to the end with the new time; keys are ``i * 1_000_003 + j`` of the
    world cell (i, j).
    """
    kept = np.zeros(keys.shape[0], np.bool_)
    for n in range(keys.shape[0]):
        if seen[n] < oldest and math.hypot(points[n, 0] - x, points[n, 1] - y) > reach:
            continue
        local_x, local_y = local_xy(points[n, 0], points[n, 1], x, y, c, s)
        dx, dy = local_x - mount_x, local_y - mount_y
        in_view = (math.hypot(dx, dy) >= visible_from and abs(math.atan2(dy, dx)) <= half_fov
                   and local_x <= extent_x)  # fmt: skip
        kept[n] = not in_view
    m = near_robot.shape[0]
    cells = np.empty((m, 2), np.int64)
    new_keys = np.empty(m, np.int64)
    for n in range(m):
        world_x, world_y = parent_xy(near_robot[n, 0], near_robot[n, 1], x, y, c, s)
        cells[n, 0] = math.floor(world_x / cell)
        cells[n, 1] = math.floor(world_y / cell)
        new_keys[n] = cells[n, 0] * 1_000_003 + cells[n, 1]
    order = np.argsort(new_keys, kind="mergesort")
    unique = np.empty(m, np.int64)
    first = np.empty(m, np.int64)
    u = 0
    for n in range(m):
        key = new_keys[order[n]]
        if u == 0 or unique[u - 1] != key:
            unique[u], first[u] = key, order[n]
            u += 1
    unique, first = unique[:u], first[:u]
    for n in range(keys.shape[0]):
        if kept[n] and u > 0:
            at = min(np.searchsorted(unique, keys[n]), u - 1)
            kept[n] = unique[at] != keys[n]
    old = np.flatnonzero(kept)
    total = old.shape[0] + u
    out_keys = np.empty(total, np.int64)
    out_points = np.empty((total, 2))
    out_seen = np.empty(total)
    out_audible = np.empty(total, np.bool_)
    for n in range(old.shape[0]):
        out_keys[n] = keys[old[n]]
        out_points[n, 0], out_points[n, 1] = points[old[n], 0], points[old[n], 1]
        out_seen[n] = seen[old[n]]
        out_audible[n] = audible[old[n]]
    for n in range(u):
        at = old.shape[0] + n
        out_keys[at] = unique[n]
        out_points[at, 0] = (cells[first[n], 0] + 0.5) * cell
        out_points[at, 1] = (cells[first[n], 1] + 0.5) * cell
        out_seen[at] = time
        out_audible[at] = heard[first[n]]
    return out_keys, out_points, out_seen, out_audible
