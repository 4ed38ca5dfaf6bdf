"""The one clearance model: the chair's footprint swept along a command, against sensed points.

Every behavior and the safety region ask the same question, "how close does the footprint come to
what is sensed if the chair drives (v, w) for the next ``horizon`` seconds", so no two layers can
disagree about what is safe.
"""

from __future__ import annotations

import math

import numba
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


def sonar_bearings(points: np.ndarray, mounts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """How far each of ``points`` (robot frame, (P, 2)) lies from each sonar of ``mounts`` (S, 3:
    x, y, yaw) and how far off its axis [rad], both (P, S): where a sonar would hear them."""
    dx = points[:, None, 0] - mounts[None, :, 0]
    dy = points[:, None, 1] - mounts[None, :, 1]
    off_axis = np.abs((np.arctan2(dy, dx) - mounts[None, :, 2] + math.pi) % (2 * math.pi) - math.pi)
    return np.hypot(dx, dy), off_axis


#: A sensed point this near a plan wall is that wall [m].
ON_WALL = 0.15


def on_walls(points: np.ndarray, walls: np.ndarray) -> np.ndarray:
    """Which of ``points`` lie within ``ON_WALL`` of one of ``walls`` (points along the plan's
    solid walls, the same frame): those are the walls, known to be static."""
    if len(points) == 0 or len(walls) == 0:
        return np.zeros(len(points), bool)
    return np.hypot(*(points[:, None, :] - walls[None]).T).min(axis=0) <= ON_WALL


def berth_margin(points: np.ndarray, static: np.ndarray, command: tuple[float, float], horizon: float,
                 params: PerceptionParams, minimum: float, berth: float) -> float:  # fmt: skip
    """Room beyond what it must keep (negative: too near) of the footprint swept along
    ``command`` for ``horizon`` seconds (robot frame throughout), for the motions that go where
    the Kinect does not look (a turn on the spot, reversing). Points within ``ON_WALL`` of
    ``static`` (what is known not to be anyone: the plan's solid walls, say) keep ``minimum``;
    everything else sensed keeps ``berth`` at least: it may be someone standing by, whose
    circle bulges between the cells and echoes that place them. Points beyond the swept
    footprint's reach by more than both gaps leave room and are passed over (inf: none is
    nearer)."""
    keep = max(berth, minimum)
    reach = math.hypot(params.footprint_length, params.footprint_width) / 2 + abs(command[0]) * horizon + keep
    points = points[np.hypot(*points.T) <= reach] if len(points) else points
    if len(points) == 0:
        return math.inf
    known = on_walls(points, static[np.hypot(*static.T) <= reach + ON_WALL])
    motion = np.array([command], float)
    return min(float(swept_clearances(points[known], motion, horizon, params)[0]) - minimum,
               float(swept_clearances(points[~known], motion, horizon, params)[0]) - keep)  # fmt: skip


def into_walls(walls: np.ndarray, commands: np.ndarray, horizon: float, params: PerceptionParams,
               berth: float, gain: float) -> np.ndarray:  # fmt: skip
    """Which of ``commands`` (K, 2) sweep the footprint within ``berth`` of ``walls`` (the plan's
    wall points, robot frame) over ``horizon`` and nearer than it is now by more than ``gain``,
    (K,): a motion that leaves a wall, or runs along it, is never into it, so a pose error that
    puts a wall at the footprint does not hold the chair there."""
    commands = np.asarray(commands, float).reshape(-1, 2)
    if not len(walls):
        return np.zeros(len(commands), np.bool_)
    swept = swept_clearances(walls, commands, horizon, params)
    now = float(swept_clearances(walls, np.zeros((1, 2)), horizon, params, steps=1)[0])
    return (swept < berth) & (swept < now - gain)


def heard_past(points: np.ndarray, ranges: np.ndarray, mounts: np.ndarray, cone_deg: float,
               margin: float) -> np.ndarray:  # fmt: skip
    """Which of ``points`` (robot frame) a sonar hears past: within ``cone_deg`` of its axis and
    ``margin`` nearer than its echo, (P,). A sonar that hears nothing says nothing: it may have
    lost its echo."""
    if not len(points):
        return np.zeros(0, np.bool_)
    distance, off_axis = sonar_bearings(points, mounts)
    echo = np.where(np.isfinite(ranges), ranges, -np.inf)
    return ((off_axis <= math.radians(cone_deg) / 2) & (distance < echo[None, :] - margin)).any(axis=1)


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
    return _swept_clearances(np.asarray(points, float), commands, t, params.footprint_length / 2,
                             params.footprint_width / 2)  # fmt: skip


@numba.njit(cache=True, nogil=True)
def _swept_clearances(points, commands, times, half_length, half_width):
    """The loops of :func:`swept_clearances`: per command, per instant, the footprint there
    against every point (arcs of w = 0 are straight)."""
    out = np.full(commands.shape[0], np.inf)
    for k in range(commands.shape[0]):
        v, w = commands[k, 0], commands[k, 1]
        straight = abs(w) < 1e-9
        least = math.inf
        for t in times:
            theta = w * t
            if straight:
                dx, dy = v * t, 0.0
            else:
                dx = v / w * math.sin(theta)
                dy = v / w * (1 - math.cos(theta))
            c, s = math.cos(theta), math.sin(theta)
            for n in range(points.shape[0]):
                rx = points[n, 0] - dx
                ry = points[n, 1] - dy
                lx = c * rx + s * ry
                ly = -s * rx + c * ry
                least = min(least, math.hypot(max(abs(lx) - half_length, 0.0),
                                              max(abs(ly) - half_width, 0.0)))  # fmt: skip
        out[k] = least
    return out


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
