import math

import pytest

from ateks.geometry import Pose2D
from tests.behaviors.conftest import assert_within_limits
from tests.behaviors.harness import fly

WALL_FACE = 0.05
ROOM = {
    "walls": [{"name": "south", "points": [[-2, 0], [6, 0]], "thickness": 0.1},
              {"points": [[6, 0], [6, 5], [-2, 5], [-2, 0]]}],
    "tables": [{"name": "desk", "center": [4.5, 3.5], "size": [1.6, 0.8]}],
    "nodes": {"spot": [2.0, 0.8], "desk_side": [4.5, 2.5]},
}  # fmt: skip


def side_gap(pose, face_y, below=True):
    """Gap between the chair's footprint and a horizontal face at ``face_y``."""
    c, s = math.cos(pose.theta), math.sin(pose.theta)
    ys = [pose.y + s * x + c * y for x in (-0.55, 0.55) for y in (-0.325, 0.325)]
    return min(ys) - face_y if below else face_y - max(ys)


@pytest.mark.parametrize("start", [Pose2D(0.0, 2.0, -0.6), Pose2D(2.0, 2.2, -1.57),
                                   Pose2D(3.5, 1.6, 2.8)])  # fmt: skip
def test_parks_parallel_to_a_wall_at_the_requested_gap(start):
    leg = {"kind": "parking", "node": "spot", "park": "south", "park_gap": 0.3}
    result, sim = fly(ROOM, [leg], start, "parking", safety=True)
    assert result.success, result.reason
    heading_error = abs(math.degrees(math.remainder(sim.pose.theta, math.pi)))
    assert heading_error <= 5.0
    assert side_gap(sim.pose, WALL_FACE) == pytest.approx(0.3, abs=0.10)
    assert abs(sim.pose.x - 2.0) <= 0.7  # beside the spot: the node lies along the footprint
    assert not sim.contacts
    assert_within_limits(result)


def test_parks_beside_a_table():
    leg = {"kind": "parking", "node": "desk_side", "park": "desk", "park_gap": 0.25}
    result, sim = fly(ROOM, [leg], Pose2D(1.5, 2.0, 0.0), "parking", safety=True)
    assert result.success, result.reason
    assert abs(math.degrees(math.remainder(sim.pose.theta, math.pi))) <= 5.0
    assert side_gap(sim.pose, 3.1, below=False) == pytest.approx(0.25, abs=0.10)
    assert not sim.contacts
