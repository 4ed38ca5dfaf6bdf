"""Sonar ranges to robot-frame echo points, weighted by a per-sensor reliability factor.

The paper feeds the side and front-side sonars into force generation with a reliability factor that
depends on the behavior (doorway passing trusts the side sonars more).
"""

from __future__ import annotations

import math

import numba
import numpy as np


def sonar_points(
    ranges: np.ndarray, mounts: np.ndarray, reliability: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Echo points (M, 2) in the robot frame and their weights (M,), dropping NaN (no echo).

    ``mounts`` is (S, 3): each sonar's x, y and yaw in the robot frame; ``reliability`` (S,) in
    [0, 1] scales each sensor's force (1 everywhere when omitted; 0 ignores a sensor).
    """
    ranges = np.asarray(ranges, dtype=float)
    mounts = np.asarray(mounts, dtype=float).reshape(-1, 3)
    if ranges.shape != (len(mounts),):
        raise ValueError(f"expected {len(mounts)} sonar ranges, got shape {ranges.shape}")
    weights = np.ones(len(mounts)) if reliability is None else np.asarray(reliability, dtype=float)
    if weights.shape != ranges.shape:
        raise ValueError(f"expected {len(mounts)} reliability factors, got shape {weights.shape}")
    return _echo_points(ranges, mounts, weights)


@numba.njit(cache=True, nogil=True)
def _echo_points(ranges, mounts, weights):
    """The echoes (finite, non-negative ranges of sensors with a weight) as points and weights."""
    echo = np.flatnonzero(np.isfinite(ranges) & (ranges >= 0) & (weights > 0))
    points = np.empty((echo.shape[0], 2))
    for n in range(echo.shape[0]):
        r, (x, y, yaw) = ranges[echo[n]], mounts[echo[n]]
        points[n, 0] = x + r * math.cos(yaw)
        points[n, 1] = y + r * math.sin(yaw)
    return points, weights[echo]
