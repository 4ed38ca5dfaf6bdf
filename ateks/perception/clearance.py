"""The one clearance model: the chair's footprint swept along a command, against sensed points.

Every behavior and the safety region ask the same question, "how close does the footprint come to
what is sensed if the chair drives (v, w) for the next ``horizon`` seconds", so no two layers can
disagree about what is safe.
"""

from __future__ import annotations

import math

import numpy as np

from ateks.perception.params import PerceptionParams


def sonar_cone_points(ranges: np.ndarray, mounts: np.ndarray, cone_deg: float,
                      spread: int = 5) -> np.ndarray:  # fmt: skip
    """Each echo as ``spread`` robot-frame points across its cone at the echo's range.

    An echo says how near something is, not where in the cone: the clearance model must assume it
    may be anywhere across it (a wall beside the chair returns one echo, yet spans the whole cone).
    """
    ranges = np.asarray(ranges, float)
    echo = np.isfinite(ranges) & (ranges >= 0)
    if not echo.any():
        return np.zeros((0, 2))
    r, m = ranges[echo][:, None], np.asarray(mounts, float)[echo]
    yaw = m[:, 2:3] + np.linspace(-0.5, 0.5, spread)[None] * math.radians(cone_deg)
    points = np.stack((m[:, 0:1] + r * np.cos(yaw), m[:, 1:2] + r * np.sin(yaw)), axis=-1)
    return points.reshape(-1, 2)


def swept_clearances(points: np.ndarray, commands: np.ndarray, horizon: float,
                     params: PerceptionParams, steps: int = 6) -> np.ndarray:  # fmt: skip
    """Smallest footprint-to-point gap along each command's arc (robot frame), shape (K,).

    ``points`` is (N, 2) in the robot frame, ``commands`` (K, 2) of (v, w). The arc is sampled at
    ``steps`` instants in (0, horizon]; a point inside the footprint has gap 0. No points: inf.
    """
    commands = np.asarray(commands, float).reshape(-1, 2)
    if len(points) == 0:
        return np.full(len(commands), np.inf)
    t = np.linspace(0.0, horizon, steps + 1)[1:]
    v, w = commands[:, 0:1], commands[:, 1:2]
    theta = w * t
    straight = np.abs(w) < 1e-9
    safe_w = np.where(straight, 1.0, w)
    dx = np.where(straight, v * t, v / safe_w * np.sin(theta))
    dy = np.where(straight, 0.0, v / safe_w * (1 - np.cos(theta)))
    c, s = np.cos(theta)[..., None], np.sin(theta)[..., None]
    rx = points[:, 0] - dx[..., None]
    ry = points[:, 1] - dy[..., None]
    lx, ly = c * rx + s * ry, -s * rx + c * ry
    gap = np.hypot(np.maximum(np.abs(lx) - params.footprint_length / 2, 0.0),
                   np.maximum(np.abs(ly) - params.footprint_width / 2, 0.0))  # fmt: skip
    return gap.min(axis=(1, 2))


def points_after(points: np.ndarray, v: float, w: float, duration: float) -> np.ndarray:
    """Robot-frame ``points`` (N, 2) seen from where the chair is after driving (v, w) for
    ``duration``: for judging a second motion that starts where the first one ends."""
    theta = w * duration
    if abs(w) < 1e-9:
        dx, dy = v * duration, 0.0
    else:
        dx, dy = v / w * np.sin(theta), v / w * (1 - np.cos(theta))
    c, s = np.cos(theta), np.sin(theta)
    rx, ry = points[:, 0] - dx, points[:, 1] - dy
    return np.column_stack((c * rx + s * ry, -s * rx + c * ry))
