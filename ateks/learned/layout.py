"""The observation and action of a learned leg: what a behavior sees, as fixed-size arrays.

The Gymnasium environment (:mod:`ateks.gym.env`) and the ``learned_policy`` behavior build the
observation with the same :func:`observe`, so a policy trained on one flies in the other. Every
array is float32, in the units of :class:`ateks.behavior.Observation` (metres, radians, m/s), in
the chair's frame (x ahead, y to the left):

- ``sectors`` (S,): the mean range of each polar sector's occupied cells, right first (the paper's
  sector table, ``sector_angle_deg`` wide over the front half-plane); an empty sector reads as the
  leg's perception reach;
- ``sonar`` (M,): each sonar's range in ring order; no echo reads as ``SONAR_RANGE``;
- ``goal`` (2,): where the leg ends;
- ``points`` (2, 2): the leg's two control points (a door's near and far control points, a
  corridor's start and end, a room leg's next waypoint and its node);
- ``velocity`` (2,): the measured (v, w).

The action is (v, w), within the chair's limits (``v_max``, ``w_max``).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from ateks.geometry import Pose2D
from ateks.perception import PerceptionParams

#: The keys of an observation, in the order an exported policy takes them as inputs.
KEYS = ("sectors", "sonar", "goal", "points", "velocity")
#: What a sonar with no echo reads as [m] (the simulated ring's default maximum range).
SONAR_RANGE = 5.0
#: The farthest a point of the leg is written [m]; beyond, it is clipped (no world is larger).
POINT_RANGE = 100.0
#: The largest measured speeds written, as multiples of the limits (an encoder overshoots).
SPEED_SLACK = 2.0


def shapes(sectors: int, sonars: int) -> dict[str, tuple[int, ...]]:
    """The shape of each observation array for ``sectors`` sectors and ``sonars`` sonars."""
    return {"sectors": (sectors,), "sonar": (sonars,), "goal": (2,), "points": (2, 2), "velocity": (2,)}


def bounds(perception: PerceptionParams, sonars: int) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """(low, high) of each observation array."""
    found = {}
    for key, shape in shapes(perception.sector_count, sonars).items():
        if key == "sectors":
            high = np.full(shape, max(perception.d_max, perception.d_max_doorway, 10.0))
            low = np.zeros(shape)
        elif key == "sonar":
            low, high = np.zeros(shape), np.full(shape, SONAR_RANGE)
        elif key == "velocity":
            high = SPEED_SLACK * np.array([perception.v_max, perception.w_max])
            low = -high
        else:
            low, high = np.full(shape, -POINT_RANGE), np.full(shape, POINT_RANGE)
        found[key] = (low.astype(np.float32), high.astype(np.float32))
    return found


def action_bounds(perception: PerceptionParams) -> tuple[np.ndarray, np.ndarray]:
    """(low, high) of the action (v, w): the chair's velocity limits."""
    high = np.array([perception.v_max, perception.w_max], np.float32)
    return -high, high


def observe(pose: Pose2D, sector_ranges: np.ndarray, reach: float, sonar: np.ndarray,
            goal: tuple[float, float], points: tuple[tuple[float, float], tuple[float, float]],
            velocity: tuple[float, float], perception: PerceptionParams) -> dict[str, np.ndarray]:  # fmt: skip
    """The observation of one tick: ``pose`` is the chair's estimate, ``sector_ranges`` the sector
    table's mean ranges (inf where empty), ``sonar`` the ranges (NaN where no echo), ``goal`` and
    ``points`` world-frame."""
    limits = bounds(perception, len(sonar))
    sectors = np.where(np.isfinite(sector_ranges), sector_ranges, reach)
    heard = np.where(np.isfinite(sonar), sonar, SONAR_RANGE)
    local = pose.to_local(np.array([goal, *points], float))
    raw = {"sectors": sectors, "sonar": heard, "goal": local[0], "points": local[1:],
           "velocity": np.array(velocity, float)}  # fmt: skip
    return {key: np.clip(raw[key], *limits[key]).astype(np.float32) for key in KEYS}


def check_layout(found: Mapping[str, tuple[int, ...]], sectors: int, sonars: int) -> list[str]:
    """What in ``found`` (input name -> shape without the batch axis) differs from the layout
    for ``sectors`` and ``sonars``; empty when it matches."""
    wanted = shapes(sectors, sonars)
    problems = [f"no input {key!r} {list(shape)}" for key, shape in wanted.items() if key not in found]
    problems += [f"an input {key!r} the observation does not have" for key in found if key not in wanted]
    problems += [f"input {key!r} is {list(found[key])}, the observation's is {list(shape)}"
                 for key, shape in wanted.items() if key in found and tuple(found[key]) != shape]  # fmt: skip
    return problems
