"""Where a walker held up by the chair steps aside to let it by: toward the wall on the side away
from the chair, far enough that the chair passes with room to spare.

Someone who meets a wheelchair in a corridor it fills steps against the wall and waits; turning
back along the route (what a walker does where there is no such room) leaves the two to meet again
at the next pass.
"""

from __future__ import annotations

import math

import numpy as np

from ateks.geometry import Pose2D
from ateks.sim.obstacles import Obstacles
from ateks.sim.raycast import footprint_distances

#: How far a walker looks for room beside its way [m].
ASIDE_REACH = 1.5
#: The room it leaves between itself and the line the chair drives along, beyond the chair's half
#: width: the chair's distance from people (collision avoidance's ``people_distance``) and more [m].
PASSING_ROOM = 0.35
#: How near the chair's heading lies to the walker's way (either direction) for it to drive along
#: it, as in a corridor [deg].
ALONG_DEG = 30.0
#: The spacing of the probes along the step aside [m].
PROBE = 0.05
#: The gap a walker keeps from a wall: ORCA's safety margin [m].
WALL_MARGIN = 0.05


def drives_along(chair: Pose2D, heading: np.ndarray) -> bool:
    """The chair heads along the unit vector ``heading`` (either way, within ``ALONG_DEG``):
    down the walker's corridor, or through the walker's door, not across its way."""
    return abs(math.cos(chair.theta) * heading[0] + math.sin(chair.theta) * heading[1]) >= math.cos(math.radians(ALONG_DEG))


def aside_point(static: Obstacles, blocking: np.ndarray, position: np.ndarray, radius: float,
                heading: np.ndarray, chair: Pose2D, chair_width: float) -> np.ndarray | None:  # fmt: skip
    """The point beside the walker at ``position``, walking along the unit vector ``heading``,
    to step to so that the chair drives by: across its way, on the side away from the chair (its
    right where the chair is straight ahead), as far as the walls let it up to ``ASIDE_REACH``;
    None where that leaves the chair, driving along the walker's way, less than ``PASSING_ROOM``
    beyond its half width, and None where the chair is not driving along that way (within
    ``ALONG_DEG``): in a room it may be heading anywhere, the spot beside the walker included."""
    if not drives_along(chair, heading):
        return None
    right = np.array([heading[1], -heading[0]])
    offset = np.array([chair.x, chair.y]) - position
    side = -right if float(offset @ right) > 0.1 else right  # away from the chair; right by default
    steps = np.arange(0.0, ASIDE_REACH + 1e-9, PROBE)
    probes = position + steps[:, None] * side
    # Every probe lies within ASIDE_REACH of the walker: a piece farther than that and its margin
    # cannot stop the step.
    near = blocking[np.hypot(*(static.center[blocking] - position).T) - static.reach()[blocking]
                    < ASIDE_REACH + radius + WALL_MARGIN + 1e-6]  # fmt: skip
    if len(near):
        gaps = footprint_distances(static.kind, static.center, static.half, static.cos, static.sin, near,
                                   np.ascontiguousarray(probes)).min(axis=1)  # fmt: skip
        blocked = np.flatnonzero(gaps < radius + WALL_MARGIN)
        probes = probes[: blocked[0]] if len(blocked) else probes
    if not len(probes):
        return None
    point = probes[-1]
    across = abs(float((point - np.array([chair.x, chair.y])) @ side))  # from the chair's line
    if across - radius < chair_width / 2 + PASSING_ROOM or math.dist(point, position) < PROBE:
        return None
    return point
