"""Conversions between core types and ROS messages: exact where a replay needs them to be, and
the encodings real drivers use (16UC1 millimetres, big-endian, padded rows, PointCloud2 layouts)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from ateks.geometry import MountPose, Pose2D
from ateks.ros import messages as msg
from ateks.ros.bag_in import BagError, Message, TfTree
from ateks.ros.replay import depth_image, point_cloud_points
from ateks.ros.store import TYPES

BAG = Path("some.bag")
angles = st.floats(-math.pi, math.pi)


@given(angles, st.floats(-0.6, 0.6), st.floats(-math.pi, math.pi))
def test_a_rotation_matrix_survives_the_quaternion_round_trip(yaw, tilt, roll):
    matrix = MountPose(x=0.1, y=-0.2, z=0.9, yaw=yaw, tilt=tilt).camera_to_robot_matrix()
    c, s = math.cos(roll), math.sin(roll)
    matrix[:3, :3] = matrix[:3, :3] @ np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    q = msg.matrix_quaternion(matrix[:3, :3])
    assert math.isclose(q.x ** 2 + q.y ** 2 + q.z ** 2 + q.w ** 2, 1.0, abs_tol=1e-12)
    assert np.allclose(msg.quaternion_matrix(q), matrix[:3, :3], atol=1e-12)


@given(angles)
def test_a_heading_survives_its_quaternion_to_rounding(theta):
    assert msg.quaternion_yaw(msg.yaw_quaternion(theta)) == pytest.approx(theta, abs=1e-12) or \
        abs(abs(theta) - math.pi) < 1e-12  # fmt: skip


def test_planar_transforms_compose_like_poses():
    a, b = Pose2D(1.0, 2.0, 0.5), Pose2D(-0.3, 0.7, -1.2)
    composed = msg.transform_matrix(msg.planar_transform(0, "a", "b", a).transform) @ \
        msg.transform_matrix(msg.planar_transform(0, "b", "c", b).transform)  # fmt: skip
    expected = a.compose(b)
    got = msg.matrix_planar(composed)
    assert (got.x, got.y, got.theta) == pytest.approx((expected.x, expected.y, expected.theta))


def test_stamps_split_into_seconds_and_nanoseconds_and_back():
    ns = 1_700_000_123_456_789_012
    header = msg.header(ns, "map")
    assert (header.stamp.sec, header.stamp.nanosec) == (1_700_000_123, 456_789_012)
    assert msg.stamp_ns(header) == ns
    assert msg.seconds_to_ns(12.3) == 12_300_000_000


def _image(values: np.ndarray, encoding: str, *, big: bool = False, pad: int = 0):
    dtype = np.dtype("f4" if encoding == "32FC1" else "u2").newbyteorder(">" if big else "<")
    rows = values.astype(dtype).view(np.uint8).reshape(values.shape[0], -1)
    rows = np.pad(rows, ((0, 0), (0, pad)))
    image = TYPES["sensor_msgs/msg/Image"](header=msg.header(5, "cam"), height=values.shape[0],
                                           width=values.shape[1], encoding=encoding,
                                           is_bigendian=int(big), step=rows.shape[1],
                                           data=rows.reshape(-1))  # fmt: skip
    return Message("/depth", "sensor_msgs/msg/Image", 5, 5, image)


@pytest.mark.parametrize("big", [False, True])
@pytest.mark.parametrize("pad", [0, 6])
def test_depth_images_decode_to_metres_in_any_byte_order_and_row_padding(big, pad):
    metres = np.array([[1.25, np.nan, 3.5], [0.9, 2.0, np.nan]], np.float32)
    got = depth_image(_image(metres, "32FC1", big=big, pad=pad), BAG, (3, 2))
    assert got.dtype == np.float32 and np.array_equal(got, metres, equal_nan=True)
    millimetres = np.array([[1250, 0, 3500], [900, 2001, 0]])
    got = depth_image(_image(millimetres, "16UC1", big=big, pad=pad), BAG, (3, 2))
    expected = np.array([[1.25, np.nan, 3.5], [0.9, 2.001, np.nan]], np.float32)
    assert np.allclose(got, expected, equal_nan=True, atol=1e-6)


def test_a_depth_image_that_is_not_what_it_says_is_a_located_error():
    with pytest.raises(BagError, match=r"some.bag: /depth at 0.000 s \(stamp 5 ns\): depth encoding 'bgr8'"):
        depth_image(_image(np.zeros((2, 3)), "bgr8"), BAG, (3, 2))
    with pytest.raises(BagError, match="a 3x2 image, but the camera info says 4x2"):
        depth_image(_image(np.zeros((2, 3)), "32FC1"), BAG, (4, 2))
    image = _image(np.zeros((2, 3)), "32FC1").data
    short = TYPES["sensor_msgs/msg/Image"](header=image.header, height=2, width=3, encoding="32FC1",
                                           is_bigendian=0, step=12, data=image.data[:10])  # fmt: skip
    with pytest.raises(BagError, match="10 bytes do not hold 2 rows of 12 bytes"):
        depth_image(Message("/depth", "sensor_msgs/msg/Image", 5, 5, short), BAG, (3, 2))


def _cloud(points: np.ndarray, frame="cam", *, extra: bool = False):
    field = TYPES["sensor_msgs/msg/PointField"]
    names = ["intensity", "x", "y", "z"] if extra else ["x", "y", "z"]
    fields = [field(name=n, offset=4 * i, datatype=msg.FLOAT32_FIELD, count=1) for i, n in enumerate(names)]
    rows = np.column_stack([np.full(len(points), 7.0), points]) if extra else points
    data = np.ascontiguousarray(rows, "<f4").view(np.uint8).reshape(-1)
    cloud = TYPES["sensor_msgs/msg/PointCloud2"](header=msg.header(0, frame), height=1,
                                                 width=len(points), fields=fields, is_bigendian=False,
                                                 point_step=4 * len(names), row_step=4 * len(names) * len(points),
                                                 data=data, is_dense=False)  # fmt: skip
    return Message("/points", "sensor_msgs/msg/PointCloud2", 0, 0, cloud)


@pytest.mark.parametrize("extra", [False, True])
def test_a_point_cloud_reads_its_xyz_fields_wherever_they_sit_and_drops_nan(extra):
    points = np.array([[0.1, 0.2, 1.5], [np.nan, 0.0, 1.0], [-0.4, 0.1, 2.5]], np.float32)
    got = point_cloud_points(_cloud(points, extra=extra), BAG, "cam")
    assert got.dtype == np.float32 and np.array_equal(got, points[[0, 2]])
    with pytest.raises(BagError, match="points in frame 'base', not the camera's 'cam'"):
        point_cloud_points(_cloud(points, "base"), BAG, "cam")


def test_the_tf_tree_chains_the_newest_transforms_up_to_the_target():
    tree = TfTree()
    tf = TYPES["tf2_msgs/msg/TFMessage"]
    tree.add(tf(transforms=[msg.planar_transform(10, "map", "odom", Pose2D(1.0, 0.0, 0.0)),
                            msg.planar_transform(20, "odom", "base", Pose2D(0.0, 2.0, math.pi / 2))]))  # fmt: skip
    tree.add(tf(transforms=[msg.planar_transform(30, "map", "odom", Pose2D(5.0, 0.0, 0.0))]))
    matrix, newest = tree.lookup("map", "base")
    assert msg.matrix_planar(matrix).x == pytest.approx(5.0) and newest == 30
    assert tree.lookup("base", "map") is None and tree.lookup("map", "camera") is None
