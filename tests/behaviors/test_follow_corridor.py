import math

import numpy as np
import pytest

from ateks.geometry import Pose2D
from tests.behaviors.conftest import assert_within_limits
from tests.behaviors.harness import fly

CORRIDOR = {
    "walls": [{"points": [[-1, -1.05], [15, -1.05]]}, {"points": [[-1, 1.05], [15, 1.05]]},
              {"points": [[-1, -1.05], [-1, 1.05]]}],
    "corridors": [{"name": "c", "centerline": [[0, 0], [14, 0]], "width": 2.0}],
}  # fmt: skip


def sign_changes(w):
    nonzero = w[w != 0]
    return int(np.sum(np.sign(nonzero[1:]) != np.sign(nonzero[:-1])))


@pytest.mark.parametrize("start", [Pose2D(0.0, 0.3, 0.1), Pose2D(0.0, -0.3, -0.15)])
def test_keeps_the_centreline_without_oscillation(start):
    result, sim = fly(CORRIDOR, [{"kind": "follow_corridor", "corridor": "c"}], start,
                      "follow_corridor", safety=True)  # fmt: skip
    assert result.success, result.reason
    x, y, w = result.pose[:, 0], result.pose[:, 1], result.command[:, 1]
    measured = (x >= 2.0) & (x <= 12.0)  # 10 m after 2 m of settling
    assert np.std(y[measured]) <= 0.05
    assert sign_changes(w[measured]) <= 10.0 / 2.0  # at most one per 2 m
    assert sim.pose.x >= 14.0 - 0.5
    assert not sim.contacts
    assert_within_limits(result)


def test_toward_start_follows_the_centreline_the_other_way():
    leg = {"kind": "follow_corridor", "corridor": "c", "toward": "start"}
    result, sim = fly(CORRIDOR, [leg], Pose2D(6.0, 0.2, math.pi), "follow_corridor", safety=True)
    assert result.success, result.reason
    assert sim.pose.x <= 0.5 and abs(sim.pose.y) < 0.2
    assert not sim.contacts


def test_slows_for_something_in_its_path():
    box = {"center": [5.0, 0.0], "size": [0.4, 0.6], "z": [0, 0.9]}
    world = {**CORRIDOR, "boxes": [box]}
    result, sim = fly(world, [{"kind": "follow_corridor", "corridor": "c"}], Pose2D(0.0, 0.0, 0.0),
                      "follow_corridor", safety=True, time_limit=14)  # fmt: skip
    driving = np.array([d == "act" for d in result.drivers])
    gap = (5.0 - 0.2) - (result.pose[:, 0] + 0.55)  # box face to the chair's front
    free = driving & (gap > 3.0)
    near = driving & (gap < 0.9)
    assert result.command[free, 0].max() == pytest.approx(0.5)
    assert near.any() and result.command[near, 0].max() <= 0.35
    assert not sim.contacts
