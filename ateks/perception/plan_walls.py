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

from ateks.geometry import MountPose, Pose2D, local_xy
from ateks.perception.params import PerceptionParams

if TYPE_CHECKING:
    from ateks.plan import BuildingPlan

#: What the Kinect made of a wall point's ray (``_looked``).
HIDDEN, SEEN_THERE, SEEN_THROUGH = 0, 1, 2
#: The standing points handed on reach at least this far from the chair [m] (``standing_near``).
WALL_REACH = 6.0
#: How far the chair may move before the points kept at hand are drawn again [m]: they are those
#: within ``WALL_REACH`` and this of where they were drawn, so a floor of thousands of wall
#: points is not searched every tick.
REDRAW = 3.0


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
        self._drawn_at: tuple[float, float] | None = None
        self._near = np.zeros(0, np.int64)  # the points at hand (``_at_hand``)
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
        changed = _judge(self.points, self._at_hand(pose), self.glass, self.seen_through, pose.x, pose.y,
                         math.cos(pose.theta), math.sin(pose.theta), self.mount.x, self.mount.y,
                         self.visible_from, self.half_fov, p.near_extent_x, p.near_extent_y,
                         np.asarray(near_robot, float).reshape(-1, 2), p.near_cell * math.sqrt(0.5), p.near_cell)  # fmt: skip
        if changed:
            self._standing = None

    def standing_near(self, pose: Pose2D) -> np.ndarray:
        """The wall points (world frame) the Kinect has not seen through, (N, 2): every one within
        ``WALL_REACH`` of the chair at ``pose``, and some further."""
        near = self._at_hand(pose)
        if self._standing is None:
            self._standing = self.points[near[~self.seen_through[near]]]
        return self._standing

    def _at_hand(self, pose: Pose2D) -> np.ndarray:
        """Indices of the points within ``WALL_REACH + REDRAW`` of where they were last drawn,
        drawn again once the chair is ``REDRAW`` from there."""
        if self._drawn_at is None or math.dist(self._drawn_at, (pose.x, pose.y)) > REDRAW:
            self._drawn_at = (float(pose.x), float(pose.y))
            self._near = np.flatnonzero(np.hypot(*(self.points - self._drawn_at).T) < WALL_REACH + REDRAW)
            self._standing = None
        return self._near


@numba.njit(cache=True, nogil=True)
def _judge(points, near, glass, seen_through, x, y, c, s, mount_x, mount_y, visible_from, half_fov,
           extent_x, extent_y, sensed, width, depth):  # fmt: skip
    """One update of ``seen_through`` (in place) for the points at hand ``near``: those in view
    (no nearer to the mount than ``visible_from``, within ``half_fov`` of its axis and the near
    field), judged by ``_looked`` against the sensed cells and the standing wall points across
    the view (10 degrees to spare); whether any changed."""
    far = math.hypot(extent_x, extent_y) + 0.05  # the near field's far corner
    local = np.empty((near.shape[0], 2))
    bearing = np.empty(near.shape[0])
    view = np.zeros(near.shape[0], np.bool_)
    hides = np.zeros(near.shape[0], np.bool_)
    for k in range(near.shape[0]):
        n = near[k]
        if glass[n]:
            continue
        lx, ly = local_xy(points[n, 0], points[n, 1], x, y, c, s)
        if math.hypot(lx, ly) > far:
            continue  # neither in view nor in front of what is: most of the points at hand
        local[k, 0], local[k, 1] = lx, ly
        bearing[k] = abs(math.atan2(ly - mount_y, lx - mount_x))
        view[k] = (math.hypot(lx - mount_x, ly - mount_y) >= visible_from and bearing[k] <= half_fov
                   and lx <= extent_x and abs(ly) <= extent_y)  # fmt: skip
        hides[k] = not seen_through[n] and bearing[k] <= half_fov + math.radians(10.0)
    if not view.any():
        return False
    looked = _looked(local[view], mount_x, mount_y, sensed, local[hides], width, depth)
    changed = False
    for k, n in enumerate(near[view]):
        after = True if looked[k] == SEEN_THROUGH else False if looked[k] == SEEN_THERE else seen_through[n]
        changed |= after != seen_through[n]
        seen_through[n] = after
    return changed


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

