import math

import numpy as np
import pytest

from ateks.geometry import MountPose, Pose2D, wrap_angle


@pytest.mark.parametrize(
    ("angle", "expected"),
    [(0.0, 0.0), (math.pi, math.pi), (-math.pi, math.pi), (3 * math.pi, math.pi), (-0.5, -0.5),
     (2 * math.pi + 0.25, 0.25), (-3 * math.pi / 2, math.pi / 2)],
)  # fmt: skip
def test_wrap_angle_lands_in_half_open_interval(angle, expected):
    assert wrap_angle(angle) == pytest.approx(expected)


def test_eq1_matrix_and_eq2_agree():
    pose = Pose2D(1.0, 2.0, math.pi / 2)
    points = np.array([[1.0, 0.0], [0.0, 1.0]])
    homogeneous = np.c_[points, np.ones(2)] @ pose.matrix().T
    np.testing.assert_allclose(pose.to_parent(points), homogeneous[:, :2])
    np.testing.assert_allclose(pose.to_parent(points), [[1.0, 3.0], [0.0, 2.0]], atol=1e-12)
    np.testing.assert_allclose(pose.to_local(pose.to_parent(points)), points, atol=1e-12)


def test_compose_then_back():
    a, b = Pose2D(1.0, -1.0, 0.3), Pose2D(0.5, 0.2, -1.0)
    c = a.compose(b)
    np.testing.assert_allclose(a.to_parent(np.array([[b.x, b.y]]))[0], [c.x, c.y])
    assert c.theta == pytest.approx(-0.7)


def test_mount_untilted_optical_axis_points_forward():
    mount = MountPose(x=0.3, y=0.1, z=1.0, tilt=0.0)
    t = mount.camera_to_robot_matrix()
    # 2 m along the optical axis (camera z), 0.5 m to the image right (camera x), 0.2 m down (camera y)
    point = t @ np.array([0.5, 0.2, 2.0, 1.0])
    np.testing.assert_allclose(point[:3], [2.3, -0.4, 0.8])


def test_mount_tilt_looks_down_at_the_floor():
    tilt = math.radians(30)
    t = MountPose(x=0.0, z=1.0, tilt=tilt).camera_to_robot_matrix()
    depth = 1.0 / math.sin(tilt)  # the optical axis meets the floor here
    point = t @ np.array([0.0, 0.0, depth, 1.0])
    np.testing.assert_allclose(point[:3], [1.0 / math.tan(tilt), 0.0, 0.0], atol=1e-12)


def test_docstring_examples_hold():
    import doctest

    import ateks.geometry

    outcome = doctest.testmod(ateks.geometry)
    assert outcome.attempted >= 3 and outcome.failed == 0  # every example ran, and held
