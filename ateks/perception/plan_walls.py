"""The plan's walls as far as the Kinect has not seen them missing.

Nearer than the Kinect sees (0.8 m), outside its 57 degrees and between the sonar cones, the plan
is all a chair knows of a wall: the jamb a front corner clips on its way out of a door, the wall
across the corridor it comes out into. But the plan's walls sit where the pose estimate puts
them, and a fix that is off (a biased positioning system) puts a jamb 10 cm into a real opening,
where a safety layer that trusts the plan stops a chair that steers by the jambs it senses.

So each wall point of the plan that the Kinect looks at (in its field of view, no nearer than it
sees, within the near field, nothing sensed in front of it and no wall of the plan) and sees
through, nothing sensed near it on the ray, is set aside, and stays set aside while it is out of
view, until the Kinect sees something there again. A wall point the Kinect has never looked at,
or one behind something nearer (a shelf's far face: a ray that grazes its near corner passes
between the sensed cells), stands as the plan draws it. Glass always stands: the Kinect sees
through it.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numba
import numpy as np

from ateks.geometry import MountPose, Pose2D
from ateks.perception.params import PerceptionParams

if TYPE_CHECKING:
    from ateks.plan import BuildingPlan

#: What the Kinect made of a wall point's ray (``_looked``).
HIDDEN, SEEN_THERE, SEEN_THROUGH = 0, 1, 2


class PlanWallEvidence:
    """World-frame wall points of the plan, and which the Kinect has seen through."""

    def __init__(self, points: np.ndarray, glass: np.ndarray, params: PerceptionParams, mount: MountPose,
                 hfov: float, visible_from: float = 1.0):  # fmt: skip
        """``points`` (N, 2), a few centimetres apart along each wall, and whether each is on
        glass (``BuildingPlan.solid_walls``, ``solid_glass``)."""
        self.points = np.asarray(points, float).reshape(-1, 2)
        self.glass = np.asarray(glass, np.bool_)
        self.params = params
        self.mount = mount
        self.half_fov = hfov / 2 - math.radians(3.0)
        self.visible_from = visible_from
        self.seen_through = np.zeros(len(self.points), np.bool_)
        self._standing: np.ndarray | None = None

    @classmethod
    def of_plan(cls, plan: BuildingPlan | None, params: PerceptionParams, mount: MountPose,
                hfov: float) -> PlanWallEvidence:  # fmt: skip
        """The evidence for ``plan``'s solid walls (none without a plan)."""
        if plan is None:
            return cls(np.zeros((0, 2)), np.zeros(0, np.bool_), params, mount, hfov)
        return cls(plan.solid_walls, plan.solid_glass, params, mount, hfov)

    def update(self, pose: Pose2D, near_robot: np.ndarray) -> None:
        """Judge the wall points in view by this frame's near-field cells (robot frame)."""
        p = self.params
        reach = math.hypot(p.near_extent_x, p.near_extent_y) + 0.05  # the near field's far corner
        nearby = np.flatnonzero((np.hypot(*(self.points - (pose.x, pose.y)).T) < reach) & ~self.glass)
        if not len(nearby):
            return
        local = pose.to_local(self.points[nearby])
        dx, dy = local[:, 0] - self.mount.x, local[:, 1] - self.mount.y
        bearing = np.abs(np.arctan2(dy, dx))
        in_view = ((np.hypot(dx, dy) >= self.visible_from) & (bearing <= self.half_fov)
                   & (local[:, 0] <= p.near_extent_x) & (np.abs(local[:, 1]) <= p.near_extent_y))  # fmt: skip
        if not in_view.any():
            return
        # What hides what behind it, as the plan has it: its standing points across the view.
        walls = local[~self.seen_through[nearby] & (bearing <= self.half_fov + math.radians(10.0))]
        looked = _looked(local[in_view], self.mount.x, self.mount.y, np.asarray(near_robot, float).reshape(-1, 2),
                         walls, p.near_cell * math.sqrt(0.5), p.near_cell)  # fmt: skip
        index = nearby[in_view]
        before = self.seen_through[index]
        self.seen_through[index[looked == SEEN_THROUGH]] = True
        self.seen_through[index[looked == SEEN_THERE]] = False
        if (self.seen_through[index] != before).any():
            self._standing = None

    @property
    def standing(self) -> np.ndarray:
        """The wall points (world frame) the Kinect has not seen through, (N, 2)."""
        if self._standing is None:
            self._standing = self.points[~self.seen_through]
        return self._standing


@numba.njit(cache=True, nogil=True)
def _looked(points, mount_x, mount_y, sensed, walls, width, depth):
    """For each wall point (robot frame), what the Kinect at the mount made of its ray: a sensed
    cell within ``width`` of the ray and ``depth`` of the point's range is something there; one
    nearer, or another of the plan's wall points ``walls`` nearer, hides it; none at all sees
    through it."""
    out = np.empty(points.shape[0], np.int8)
    for k in range(points.shape[0]):
        px, py = points[k, 0] - mount_x, points[k, 1] - mount_y
        reach = math.hypot(px, py)
        ux, uy = px / reach, py / reach
        state = SEEN_THROUGH
        for n in range(walls.shape[0]):
            wx, wy = walls[n, 0] - mount_x, walls[n, 1] - mount_y
            along = wx * ux + wy * uy
            if 0.0 < along < reach - depth and abs(wy * ux - wx * uy) <= width:
                state = HIDDEN
                break
        for m in range(sensed.shape[0]):
            sx, sy = sensed[m, 0] - mount_x, sensed[m, 1] - mount_y
            along = sx * ux + sy * uy
            if along <= 0.0 or abs(sy * ux - sx * uy) > width:
                continue
            if along >= reach - depth and along <= reach + depth:
                state = SEEN_THERE
                break
            if along < reach - depth:
                state = HIDDEN
        out[k] = state
    return out

