"""Potential-field forces (paper eq. 3-5) and their conversion to (v, w) by ratios of Vmax, wmax."""

from __future__ import annotations

import math

import numba
import numpy as np

from ateks.geometry import Pose2D
from ateks.perception.numsum import pairwise_sum
from ateks.perception.params import PerceptionParams
from ateks.perception.sectors import SectorTable


def sector_repulsion(sectors: SectorTable, reach: float) -> np.ndarray:
    """Eq. 3-4: each sector with mean range R < reach pushes with (1 - R/reach) away along its bisector.

    Returns the summed robot-frame force (2,); each sector's share lies in [0, 1].
    """
    return _sector_repulsion(np.asarray(sectors.mean_range, float),
                             np.asarray(sectors.bisector, float), reach)


@numba.njit(cache=True, nogil=True)
def _sector_repulsion(mean_range, bisector, reach):
    n = mean_range.shape[0]
    fx, fy = np.empty(n), np.empty(n)
    for k in range(n):
        magnitude = min(max(1.0 - mean_range[k] / reach, 0.0), 1.0)
        fx[k] = magnitude * math.cos(bisector[k])
        fy[k] = magnitude * math.sin(bisector[k])
    out = np.empty(2)
    out[0] = -(0.0 + pairwise_sum(fx, 0, n))
    out[1] = -(0.0 + pairwise_sum(fy, 0, n))
    return out


def point_repulsion(points: np.ndarray, weights: np.ndarray, reach: float) -> np.ndarray:
    """Eq. 3-4 for individual points (sonar echoes): weight * (1 - r/reach) away from each point."""
    if len(points) == 0:
        return np.zeros(2)
    return _point_repulsion(np.asarray(points, float), np.asarray(weights, float), reach)


@numba.njit(cache=True, nogil=True)
def _point_repulsion(points, weights, reach):
    out = np.zeros(2)
    for n in range(points.shape[0]):
        x, y = points[n, 0], points[n, 1]
        distance = math.hypot(x, y)
        magnitude = weights[n] * min(max(1.0 - distance / reach, 0.0), 1.0)
        length = max(distance, 1e-9)
        out[0] += magnitude * (x / length)
        out[1] += magnitude * (y / length)
    return -out


def near_repulsion(points: np.ndarray, params: PerceptionParams, reach: float,
                   bins: int = 12) -> np.ndarray:  # fmt: skip
    """Eq. 3-4 on the near field all round the chair: per angular bin, the nearest point pushes
    with (1 - gap/reach), where gap is its distance from the footprint (not in the paper)."""
    if len(points) == 0:
        return np.zeros(2)
    gap = footprint_gaps(points, params)
    close = gap < reach
    if not close.any():
        return np.zeros(2)
    pts, gap = points[close], gap[close]
    bearing = np.arctan2(pts[:, 1], pts[:, 0])
    index = np.minimum(((bearing + math.pi) / (2 * math.pi) * bins).astype(np.intp), bins - 1)
    nearest = np.full(bins, np.inf)
    np.minimum.at(nearest, index, gap)
    used = np.isfinite(nearest)
    centre = -math.pi + (np.arange(bins) + 0.5) * 2 * math.pi / bins
    magnitude = 1.0 - nearest[used] / reach
    return -np.array(
        [np.sum(magnitude * np.cos(centre[used])), np.sum(magnitude * np.sin(centre[used]))]
    )


def free_distances(points: np.ndarray, headings: np.ndarray, half_width: float,
                   limit: float) -> np.ndarray:  # fmt: skip
    """How far the chair could drive straight along each robot-frame heading before a point would
    enter its swept corridor of ``half_width`` (VFH-style free-space profile; capped at ``limit``)."""
    if len(points) == 0:
        return np.full(len(headings), limit)
    ux, uy = np.cos(headings)[:, None], np.sin(headings)[:, None]
    along = points[:, 0][None] * ux + points[:, 1][None] * uy
    across = np.abs(points[:, 1][None] * ux - points[:, 0][None] * uy)
    blocked = (across < half_width) & (along > 0)
    return np.minimum(np.where(blocked, along, np.inf).min(axis=1), limit)


def goal_in_robot_frame(pose: Pose2D, goal_x: float, goal_y: float) -> np.ndarray:
    """Eq. 5's rotation: the goal offset (dGX, dGY) expressed in the robot frame by the yaw phi."""
    return pose.to_local(np.array([[goal_x, goal_y]]))[0]


def attraction(goal_robot: np.ndarray) -> np.ndarray:
    """Eq. 5: a unit vector toward the goal in the robot frame (zero at the goal itself)."""
    distance = float(np.hypot(goal_robot[0], goal_robot[1]))
    if distance < 1e-9:
        return np.zeros(2)
    return np.asarray(goal_robot, dtype=float) / distance


def resultant(
    goal_force: np.ndarray, repulsion: np.ndarray, params: PerceptionParams
) -> np.ndarray:
    """Weighted sum of attraction and repulsion; the repulsion is bounded to unit magnitude first."""
    push = np.asarray(repulsion, dtype=float)
    norm = float(np.hypot(push[0], push[1]))
    if norm > 1.0:
        push = push / norm
    return params.attraction_weight * np.asarray(goal_force) + params.repulsion_weight * push


def velocity_command(force: np.ndarray, params: PerceptionParams) -> tuple[float, float]:
    """Resultant force to (v, w) by ratios of Vmax and wmax, both clipped to their limits.

    v is Vmax times the forward component (never negative: the chair does not back up on forces);
    w is wmax times the resultant's bearing over ``turn_saturation_deg`` (a force straight behind
    turns left at the full rate).
    """
    fx, fy = float(force[0]), float(force[1])
    if math.hypot(fx, fy) < 1e-12:
        return 0.0, 0.0
    bearing = math.atan2(fy, fx)
    v = params.v_max * min(max(fx, 0.0), 1.0)
    w = params.w_max * min(max(bearing / math.radians(params.turn_saturation_deg), -1.0), 1.0)
    return v, w


def field_resultant(goal_force: np.ndarray, repulsion: np.ndarray) -> np.ndarray:
    """The paper's resultant: the attraction (eq. 5) plus the summed repulsions (eq. 3-4), neither
    scaled nor capped."""
    return np.asarray(goal_force, dtype=float) + np.asarray(repulsion, dtype=float)


def ratio_velocities(force: np.ndarray, params: PerceptionParams) -> tuple[float, float]:
    """The paper's ratio law: v = Vmax * Fx and w = wmax * Fy, the shares clipped to [0, 1] and
    [-1, 1]. v is never negative: the Kinect looks forward, so the chair does not back up on
    forces (a resultant pointing back stops it and turns it)."""
    fx, fy = float(force[0]), float(force[1])
    return params.v_max * min(max(fx, 0.0), 1.0), params.w_max * min(max(fy, -1.0), 1.0)


def goal_reached(pose: Pose2D, goal_x: float, goal_y: float, epsilon: float) -> bool:
    """The chair's centre lies inside the eps neighbourhood of the goal."""
    return pose.distance_to(goal_x, goal_y) <= epsilon


def footprint_gaps(points: np.ndarray, params: PerceptionParams) -> np.ndarray:
    """Each robot-frame (x, y) point's distance from the chair's footprint rectangle (0 inside)."""
    return np.hypot(np.maximum(np.abs(points[:, 0]) - params.footprint_length / 2, 0.0),
                    np.maximum(np.abs(points[:, 1]) - params.footprint_width / 2, 0.0))  # fmt: skip


def footprint_clearance(points: np.ndarray, params: PerceptionParams) -> tuple[float, float]:
    """Gaps from the chair's footprint to robot-frame (x, y) points: to the nearest point in any
    direction, and to the nearest point straight ahead of the footprint (inf when none)."""
    if len(points) == 0:
        return math.inf, math.inf
    nearest, ahead = _footprint_clearance(np.asarray(points, float), params.footprint_length / 2,
                                          params.footprint_width / 2)  # fmt: skip
    return float(nearest), float(ahead)


@numba.njit(cache=True, nogil=True)
def _footprint_clearance(points, half_length, half_width):
    """One pass for :func:`footprint_clearance` (every behavior asks it every tick)."""
    least = math.inf
    ahead = math.inf
    for n in range(points.shape[0]):
        gap_x = max(abs(points[n, 0]) - half_length, 0.0)
        gap_y = max(abs(points[n, 1]) - half_width, 0.0)
        least = min(least, gap_x * gap_x + gap_y * gap_y)
        if gap_y == 0 and points[n, 0] > 0:
            ahead = min(ahead, gap_x)
    return math.sqrt(least), ahead
