import math

import numpy as np
import pytest

from ateks.geometry import Pose2D
from tests.behaviors.conftest import assert_within_limits
from tests.behaviors.harness import fly, ticks_in

WORLD = {
    "walls": [{"points": [[-4, 0], [4, 0]], "thickness": 0.1},
              {"points": [[-4, -4], [4, -4], [4, 4], [-4, 4], [-4, -4]]}],
    "doors": [{"name": "d", "center": [0.0, 0.0], "width": 0.90}],
}  # fmt: skip


@pytest.mark.parametrize(
    "start",
    [Pose2D(0.0, -2.5, math.pi / 2),  # straight on
     Pose2D(-1.5, -2.5, math.radians(45)),  # 45 degrees from the left
     Pose2D(1.6, -2.2, math.radians(135)),  # 45 degrees from the right
     Pose2D(-1.8, -1.5, 0.0)],  # alongside the wall
)  # fmt: skip
def test_passes_a_90_cm_door_without_contact(start):
    result, sim = fly(WORLD, [{"kind": "doorway_passing", "door": "d"}], start, "doorway_passing",
                      safety=True)  # fmt: skip
    assert result.success, result.reason
    assert not sim.contacts
    assert sim.pose.y - 0.55 > 0.05  # the whole chair is through
    in_door = np.abs(result.pose[:, 1]) < 0.6
    assert np.abs(result.pose[in_door, 0]).max() < 0.45 - 0.325  # centred in the frame
    assert_within_limits(result)


def test_turns_toward_the_far_control_point_before_the_door():
    start = Pose2D(-1.5, -2.5, math.radians(45))
    result, _ = fly(WORLD, [{"kind": "doorway_passing", "door": "d"}], start, "doorway_passing")
    passing = ticks_in(result, "act")
    turning = passing & (np.abs(result.command[:, 0]) < 1e-9) & (np.abs(result.command[:, 1]) > 0.1)
    assert turning.any()
    assert result.pose[turning, 1].max() < -0.5  # it turned on the near side of the door
