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
