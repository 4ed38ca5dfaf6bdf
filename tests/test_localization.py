import math

import numpy as np

from ateks.geometry import Pose2D
from ateks.localization import PoseFilter


def test_filter_is_smoother_than_the_fixes_and_does_not_drift():
    rng = np.random.default_rng(0)
    pose_filter = PoseFilter()
    truth = Pose2D(0.0, 0.0, 0.0)
    raw, filtered = [], []
    for _ in range(400):
        truth = Pose2D(truth.x + 0.05, 0.0, 0.0)  # 0.5 m/s straight east, 0.1 s ticks
        fix = Pose2D(truth.x + 0.02 * rng.standard_normal(), 0.02 * rng.standard_normal(),
                     math.radians(0.5) * rng.standard_normal())  # fmt: skip
        estimate = pose_filter.update(fix, 0.5, 0.0, 0.1)
        raw.append((fix.y, fix.theta))
        filtered.append((estimate.x - truth.x, estimate.y, estimate.theta))
    raw, filtered = np.array(raw[50:]), np.array(filtered[50:])
    assert np.std(filtered[:, 1]) < 0.5 * np.std(raw[:, 0])
    assert np.std(filtered[:, 2]) < 0.5 * np.std(raw[:, 1])
    assert abs(np.mean(filtered[:, 0])) < 0.01  # no drift along the track
