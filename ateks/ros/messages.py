"""ROS 2 Humble messages from core types and back: stamps, transforms, depth images, ranges.

Only this package speaks ROS (DESIGN.md, third wave, decision 4): the runner and behaviors never
see a message. Every function here is a plain conversion, so the bag writer and the replay agree
on units and frames by construction.
"""

from __future__ import annotations

import math

import numpy as np

from ateks.geometry import Pose2D
from ateks.ros.store import TYPES
from ateks.ros.topic_map import CAMERA

#: ``sensor_msgs/PointField`` datatype of a float32 field.
FLOAT32_FIELD = 7

Header = TYPES["std_msgs/msg/Header"]
Time = TYPES["builtin_interfaces/msg/Time"]
Vector3 = TYPES["geometry_msgs/msg/Vector3"]
Quaternion = TYPES["geometry_msgs/msg/Quaternion"]
Point = TYPES["geometry_msgs/msg/Point"]
Pose = TYPES["geometry_msgs/msg/Pose"]


def sonar_frame(name: str) -> str:
    """The frame of the sonar called ``name``: ``sonar_front`` for ``front``."""
    return f"sonar_{name}"


def stamp(nanoseconds: int) -> Time:
    return Time(sec=nanoseconds // 1_000_000_000, nanosec=nanoseconds % 1_000_000_000)


def header(nanoseconds: int, frame: str) -> Header:
    return Header(stamp=stamp(nanoseconds), frame_id=frame)


def stamp_ns(message_header: Header) -> int:
    """A header's stamp in nanoseconds."""
    return message_header.stamp.sec * 1_000_000_000 + message_header.stamp.nanosec


def seconds_to_ns(seconds: float) -> int:
    """Simulated seconds as a stamp: plants report whole nanoseconds, so this is exact."""
    return round(seconds * 1e9)


def yaw_quaternion(theta: float) -> Quaternion:
    return Quaternion(x=0.0, y=0.0, z=math.sin(theta / 2), w=math.cos(theta / 2))


def quaternion_yaw(q: Quaternion) -> float:
    """The heading of an orientation about the vertical (roll and pitch ignored)."""
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def matrix_quaternion(rotation: np.ndarray) -> Quaternion:
    """A rotation matrix (3, 3) as a unit quaternion (Shepperd's method: stable for any angle)."""
    m = rotation
    trace = m[0, 0] + m[1, 1] + m[2, 2]
    if trace > 0:
        s = 2.0 * math.sqrt(trace + 1.0)
        w, x, y, z = s / 4, (m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = 2.0 * math.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2])
        w, x, y, z = (m[2, 1] - m[1, 2]) / s, s / 4, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s
    elif m[1, 1] > m[2, 2]:
        s = 2.0 * math.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2])
        w, x, y, z = (m[0, 2] - m[2, 0]) / s, (m[0, 1] + m[1, 0]) / s, s / 4, (m[1, 2] + m[2, 1]) / s
    else:
        s = 2.0 * math.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1])
        w, x, y, z = (m[1, 0] - m[0, 1]) / s, (m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, s / 4
    return Quaternion(x=float(x), y=float(y), z=float(z), w=float(w))


def quaternion_matrix(q: Quaternion) -> np.ndarray:
    """A unit quaternion as a rotation matrix (3, 3)."""
    x, y, z, w = q.x, q.y, q.z, q.w
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])  # fmt: skip


def planar_pose(pose: Pose2D) -> Pose:
    return Pose(position=Point(x=pose.x, y=pose.y, z=0.0), orientation=yaw_quaternion(pose.theta))


def pose_planar(pose: Pose) -> Pose2D:
    return Pose2D(pose.position.x, pose.position.y, quaternion_yaw(pose.orientation))


def transform(nanoseconds: int, parent: str, child: str, matrix: np.ndarray):
    """A ``geometry_msgs/TransformStamped`` of a homogeneous (4, 4) transform child -> parent."""
    t = matrix[:3, 3]
    return TYPES["geometry_msgs/msg/TransformStamped"](
        header=header(nanoseconds, parent), child_frame_id=child,
        transform=TYPES["geometry_msgs/msg/Transform"](
            translation=Vector3(x=float(t[0]), y=float(t[1]), z=float(t[2])),
            rotation=matrix_quaternion(matrix[:3, :3])),
    )  # fmt: skip


def planar_transform(nanoseconds: int, parent: str, child: str, pose: Pose2D):
    matrix = np.eye(4)
    matrix[:2, :2] = pose.matrix()[:2, :2]
    matrix[:2, 3] = pose.x, pose.y
    return transform(nanoseconds, parent, child, matrix)


def transform_matrix(message) -> np.ndarray:
    """A ``geometry_msgs/Transform`` as a homogeneous (4, 4) matrix."""
    matrix = np.eye(4)
    matrix[:3, :3] = quaternion_matrix(message.rotation)
    t = message.translation
    matrix[:3, 3] = t.x, t.y, t.z
    return matrix


def matrix_planar(matrix: np.ndarray) -> Pose2D:
    """The planar part (x, y, heading) of a homogeneous (4, 4) transform."""
    return Pose2D(float(matrix[0, 3]), float(matrix[1, 3]), math.atan2(matrix[1, 0], matrix[0, 0]))


def depth_image(nanoseconds: int, depth: np.ndarray, frame: str = CAMERA):
    """A ``sensor_msgs/Image`` in ``32FC1`` metres (NaN: no return), little-endian."""
    height, width = depth.shape
    data = np.ascontiguousarray(depth, dtype="<f4").view(np.uint8).reshape(-1)
    return TYPES["sensor_msgs/msg/Image"](header=header(nanoseconds, frame), height=height,
                                          width=width, encoding="32FC1", is_bigendian=0,
                                          step=width * 4, data=data)  # fmt: skip


def camera_info(nanoseconds: int, width: int, height: int,
                intrinsics: tuple[float, float, float, float], frame: str = CAMERA):  # fmt: skip
    """A ``sensor_msgs/CameraInfo`` of an undistorted pinhole camera (fx, fy, cx, cy)."""
    fx, fy, cx, cy = intrinsics
    return TYPES["sensor_msgs/msg/CameraInfo"](
        header=header(nanoseconds, frame), height=height, width=width,
        distortion_model="plumb_bob", d=np.zeros(5),
        k=np.array([fx, 0.0, cx, 0.0, fy, cy, 0.0, 0.0, 1.0]),
        r=np.eye(3).reshape(-1),
        p=np.array([fx, 0.0, cx, 0.0, 0.0, fy, cy, 0.0, 0.0, 0.0, 1.0, 0.0]),
        binning_x=0, binning_y=0,
        roi=TYPES["sensor_msgs/msg/RegionOfInterest"](x_offset=0, y_offset=0, height=0, width=0,
                                                      do_rectify=False),
    )  # fmt: skip


def point_cloud(nanoseconds: int, points: np.ndarray, frame: str = CAMERA):
    """A ``sensor_msgs/PointCloud2`` of (N, 3) float32 points: fields x, y, z, one row."""
    field = TYPES["sensor_msgs/msg/PointField"]
    fields = [field(name=name, offset=4 * i, datatype=FLOAT32_FIELD, count=1)
              for i, name in enumerate("xyz")]  # fmt: skip
    data = np.ascontiguousarray(points, dtype="<f4").view(np.uint8).reshape(-1)
    return TYPES["sensor_msgs/msg/PointCloud2"](header=header(nanoseconds, frame), height=1,
                                                width=len(points), fields=fields, is_bigendian=False,
                                                point_step=12, row_step=12 * len(points), data=data,
                                                is_dense=True)  # fmt: skip


def sonar_range(nanoseconds: int, name: str, reading: float, cone: float, limits: tuple[float, float]):
    """A ``sensor_msgs/Range`` (ULTRASOUND); no echo is +inf, as REP 117 says."""
    Range = TYPES["sensor_msgs/msg/Range"]
    return Range(header=header(nanoseconds, sonar_frame(name)), radiation_type=Range.ULTRASOUND,
                 field_of_view=cone, min_range=limits[0], max_range=limits[1],
                 range=math.inf if math.isnan(reading) else reading)  # fmt: skip
