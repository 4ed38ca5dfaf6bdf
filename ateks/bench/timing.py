"""What every speed bench shares: the median of timed calls, and poses that see the teknopark
world's walls, doors, clutter and furniture."""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np

from ateks.geometry import Pose2D

#: Poses in the teknopark world that look at walls, doors, clutter and furniture.
POSES = (
    Pose2D(1.5, 1.5, 0.8),
    Pose2D(4.0, 7.1, 0.0),
    Pose2D(12.0, 9.4, 1.0),
    Pose2D(18.0, 4.6, -0.8),
    Pose2D(21.0, 12.3, -1.6),
)


def median_seconds(action: Callable[[int], object], repeats: int, warmup: int = 3) -> float:
    """Median wall time of ``action(i)`` over ``repeats`` calls, after ``warmup`` untimed calls."""
    for i in range(warmup):
        action(i)
    samples = []
    for i in range(repeats):
        start = time.perf_counter()
        action(i)
        samples.append(time.perf_counter() - start)
    return float(np.median(samples))
