import math

import numpy as np
import pytest

from ateks.geometry import Pose2D
from ateks.navigation.localization import Odometry, PoseFilter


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


def test_a_noisier_fix_gets_a_smaller_gain_and_a_real_indoor_fix_is_smoothed_fivefold():
    default = PoseFilter.for_fix_noise(0.02, math.radians(0.5))
    assert default.gain == pytest.approx(0.15) and default.heading_gain == pytest.approx(0.15)
    noisy = PoseFilter.for_fix_noise(0.1, math.radians(3.0))
    assert noisy.gain < default.gain and noisy.heading_gain < default.heading_gain
    assert PoseFilter.for_fix_noise(0.0, 0.0).gain == 1.0  # exact fixes are taken as they come
    rng = np.random.default_rng(1)
    errors = []
    for i in range(600):
        truth_x = 0.05 * (i + 1)
        fix = Pose2D(truth_x + 0.1 * rng.standard_normal(), 0.1 * rng.standard_normal(),
                     math.radians(3.0) * rng.standard_normal())  # fmt: skip
        estimate = noisy.update(fix, 0.5, 0.0, 0.1)
        errors.append((estimate.y, estimate.theta))
    errors = np.array(errors[100:])
    assert np.std(errors[:, 0]) < 0.1 / 5
    assert np.std(errors[:, 1]) < math.radians(3.0) / 5


def test_odometry_drives_the_encoders_distance_along_the_heading_and_ignores_later_fixes():
    odometry = Odometry()
    start = Pose2D(1.0, 2.0, math.pi / 2)
    assert odometry.update(start, 0.5, math.pi / 2, 0.1) == start
    for _ in range(10):  # 1 s at 0.5 m/s north while the fixes jump about by 3 m and more
        pose = odometry.update(Pose2D(5.0, -3.0, 0.0), 0.5, math.pi / 2, 0.1)
    assert (pose.x, pose.y, pose.theta) == pytest.approx((1.0, 2.5, math.pi / 2))
    pose = odometry.update(Pose2D(0.0, 0.0, 0.0), 0.0, math.pi, 1.0)  # a quarter turn in place
    assert pose.theta == pytest.approx(math.pi) and (pose.x, pose.y) == pytest.approx((1.0, 2.5))


def test_a_nan_fix_is_no_fix_and_the_next_finite_one_is_taken():
    pose_filter = PoseFilter.for_fix_noise(0.1, math.radians(3.0))
    pose_filter.update(Pose2D(0.0, 0.0, 0.0), 0.0, 0.0, 0.1)
    for _ in range(20):  # 2 s of NaN fixes while driving east at 0.5 m/s
        pose = pose_filter.update(Pose2D(math.nan, math.nan, math.nan), 0.5, 0.0, 0.1)
    assert (pose.x, pose.y, pose.theta) == pytest.approx((1.0, 0.0, 0.0))  # odometry alone
    pose = pose_filter.update(Pose2D(1.05 + 1.0, 0.0, 0.0), 0.5, 0.0, 0.1)  # a fix 1 m ahead
    assert pose.x == pytest.approx(1.05 + pose_filter.gain * 1.0)
    pose = pose_filter.update(Pose2D(2.1, 0.0, 0.0), math.nan, math.inf, 0.1)
    assert all(map(math.isfinite, (pose.x, pose.y, pose.theta)))


def test_no_finite_fix_to_start_from_is_an_error():
    with pytest.raises(ValueError, match="not finite"):
        PoseFilter().update(Pose2D(math.nan, 0.0, 0.0), 0.0, 0.0, 0.1)
    with pytest.raises(ValueError, match="not finite"):
        Odometry().update(Pose2D(0.0, math.inf, 0.0), 0.0, 0.0, 0.1)
    odometry = Odometry()
    odometry.update(Pose2D(), 0.0, 0.0, 0.1)
    assert odometry.update(Pose2D(), math.nan, 0.0, 0.1) == Pose2D()
