"""Sonar ranges to robot-frame echo points, weighted by a per-sensor reliability factor.

The paper feeds the side and front-side sonars into force generation with a reliability factor that
depends on the behavior (doorway passing trusts the side sonars more).
"""

from __future__ import annotations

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
    echo = np.isfinite(ranges) & (ranges >= 0) & (weights > 0)
    r, m = ranges[echo], mounts[echo]
    points = np.stack((m[:, 0] + r * np.cos(m[:, 2]), m[:, 1] + r * np.sin(m[:, 2])), axis=1)
    return points, weights[echo]
