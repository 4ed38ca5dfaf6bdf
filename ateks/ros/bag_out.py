"""A run as a rosbag2 (MCAP storage, ROS 2 Humble types, simulated nanoseconds): a recorder.

Each tick becomes the messages a chair's drivers and a navigation stack would have published:
tf, odometry, the command, the depth image and its camera info, the sonar ranges, the chart's
states and events, and (for evaluation) the simulator's true pose. ``/ateks/pose_fix`` carries the
positioning fix as ``geometry_msgs/Pose2D``, float64 heading and all, so a replay of the bag
(:mod:`ateks.ros.replay`) sees the readings the run saw, bit for bit.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ateks.geometry import Pose2D
from ateks.record.tick import RunResult, TickRecord
from ateks.ros import messages as msg
from ateks.ros.store import STORE, TYPES
from ateks.ros.topic_map import BASE, CAMERA
from ateks.ros.topic_map import MAP as MAP_FRAME
from ateks.ros.topic_map import ODOM as ODOM_FRAME
from ateks.sim.kinect import kinect_intrinsics
from ateks.sim.obstacles import compile_obstacles
from ateks.sim.raycast import footprint_distance
from ateks.sim.simulation import SimSpec
from ateks.sim.world import WorldFile

#: Cell size of ``/map`` [m].
MAP_RESOLUTION = 0.05


@dataclass(frozen=True)
class Topic:
    name: str
    type: str
    #: Latched (transient local): a late subscriber of ``ros2 bag play`` still gets it.
    latched: bool = False


def _qos(latched: bool):
    from rosbags.interfaces import (
        Qos,
        QosDurability,
        QosHistory,
        QosLiveliness,
        QosReliability,
        QosTime,  # fmt: skip
    )

    never = QosTime(sec=0, nsec=0)
    durability = QosDurability.TRANSIENT_LOCAL if latched else QosDurability.VOLATILE
    return Qos(QosHistory.KEEP_LAST, 1 if latched else 10, QosReliability.RELIABLE, durability,
               never, never, QosLiveliness.AUTOMATIC, never, False)  # fmt: skip


TF = Topic("/tf", "tf2_msgs/msg/TFMessage")
TF_STATIC = Topic("/tf_static", "tf2_msgs/msg/TFMessage", latched=True)
ODOM = Topic("/odom", "nav_msgs/msg/Odometry")
CMD_VEL = Topic("/cmd_vel", "geometry_msgs/msg/Twist")
GROUND_TRUTH = Topic("/ground_truth/pose", "geometry_msgs/msg/PoseStamped")
POSE_FIX = Topic("/ateks/pose_fix", "geometry_msgs/msg/Pose2D")
DEPTH = Topic("/camera/depth/image_raw", "sensor_msgs/msg/Image")
CAMERA_INFO = Topic("/camera/depth/camera_info", "sensor_msgs/msg/CameraInfo")
POINTS = Topic("/camera/depth/points", "sensor_msgs/msg/PointCloud2")
MAP = Topic("/map", "nav_msgs/msg/OccupancyGrid", latched=True)
STATE = Topic("/ateks/state", "std_msgs/msg/String")
EVENTS = Topic("/ateks/events", "std_msgs/msg/String")
SONAR_TYPE = "sensor_msgs/msg/Range"


def sonar_topic(name: str) -> Topic:
    return Topic(f"/sonar/{name}", SONAR_TYPE)


@dataclass
class _Odometry:
    """Dead reckoning from the encoders' v and w: the ``odom`` frame of REP 105."""

    pose: Pose2D = field(default_factory=Pose2D)

    def advance(self, v: float, w: float, dt: float) -> Pose2D:
        p = self.pose
        heading = p.theta + w * dt / 2
        self.pose = Pose2D(p.x + v * dt * math.cos(heading), p.y + v * dt * math.sin(heading),
                           math.remainder(p.theta + w * dt, 2 * math.pi))  # fmt: skip
        return self.pose


class BagRecorder:
    """Writes every tick to a rosbag2 folder; closed (and readable) however the run ends.

    ``spec`` and ``world`` give the sensor topics, the static transforms and ``/map``; without
    them only the commands, the chart's states and events are written (a replay's ``--bag-out``).
    """

    def __init__(self, path: Path, spec: SimSpec | None = None, world: WorldFile | None = None,
                 *, points: bool = False):  # fmt: skip
        from rosbags.rosbag2 import CompressionFormat, CompressionMode, StoragePlugin, Writer

        self.path = Path(path)
        if self.path.exists():
            raise FileExistsError(f"{self.path} exists: a bag is written into a new folder")
        self.spec, self.world, self.points = spec, world, points
        self._writer = Writer(self.path, version=8, storage_plugin=StoragePlugin.MCAP)
        # zstd inside the MCAP chunks, which Foxglove, Rerun and rosbag2 read as they are: a
        # scenario 1 bag at 160x120 is 7 MB instead of 56 MB, for about 5 % more writing time.
        self._writer.set_compression(CompressionMode.STORAGE, CompressionFormat.ZSTD)
        self._writer.open()
        self._connections: dict[str, object] = {}
        self._odometry = _Odometry()
        self._last_ns: int | None = None

    def _write(self, topic: Topic, nanoseconds: int, message) -> None:
        connection = self._connections.get(topic.name)
        if connection is None:
            connection = self._connections[topic.name] = self._writer.add_connection(
                topic.name, topic.type, typestore=STORE, offered_qos_profiles=[_qos(topic.latched)])  # fmt: skip
        self._writer.write(connection, nanoseconds, STORE.serialize_cdr(message, topic.type))

    def record(self, tick: TickRecord) -> None:
        ns = msg.seconds_to_ns(tick.time)
        if self._last_ns is None:
            self._once(ns)
        self._commands(tick, ns)
        if self.spec is not None:
            self._sensors(tick, ns)
        self._last_ns = ns

    def close(self, result: RunResult) -> None:
        self._writer.close()

    def _once(self, ns: int) -> None:
        if self.spec is None:
            return
        mounts = [msg.transform(ns, BASE, CAMERA, self.spec.kinect.mount.camera_to_robot_matrix())]
        sonar = self.spec.sonar
        for mount in sonar.mounts:
            matrix = np.eye(4)
            yaw = math.radians(mount.yaw_deg)
            matrix[:2, :2] = [[math.cos(yaw), -math.sin(yaw)], [math.sin(yaw), math.cos(yaw)]]
            matrix[:3, 3] = mount.x, mount.y, sonar.height
            mounts.append(msg.transform(ns, BASE, msg.sonar_frame(mount.name), matrix))
        self._write(TF_STATIC, ns, TYPES["tf2_msgs/msg/TFMessage"](transforms=mounts))
        if self.world is not None:
            self._write(MAP, ns, occupancy_grid(self.world, ns))

    def _commands(self, tick: TickRecord, ns: int) -> None:
        vector = msg.Vector3
        self._write(CMD_VEL, ns, TYPES["geometry_msgs/msg/Twist"](
            linear=vector(x=tick.v_cmd, y=0.0, z=0.0), angular=vector(x=0.0, y=0.0, z=tick.w_cmd)))  # fmt: skip
        state = {"active": list(tick.active_states), "driver": tick.driver}
        self._write(STATE, ns, TYPES["std_msgs/msg/String"](data=json.dumps(state)))
        for event in tick.events:
            text = json.dumps({"event": event.event, "origin": event.origin, "source": event.source})
            self._write(EVENTS, msg.seconds_to_ns(event.time), TYPES["std_msgs/msg/String"](data=text))

    def _sensors(self, tick: TickRecord, ns: int) -> None:
        readings, spec = tick.frame, self.spec
        dt = 0.0 if self._last_ns is None else (ns - self._last_ns) / 1e9
        odom = self._odometry.advance(readings.measured_v, readings.measured_w, dt)
        estimate = tick.pose_estimate
        map_to_odom = estimate.compose(_inverse(odom))
        self._write(TF, ns, TYPES["tf2_msgs/msg/TFMessage"](transforms=[
            msg.planar_transform(ns, MAP_FRAME, ODOM_FRAME, map_to_odom),
            msg.planar_transform(ns, ODOM_FRAME, BASE, odom)]))  # fmt: skip
        self._write(ODOM, ns, _odometry_message(ns, odom, readings.measured_v, readings.measured_w))
        fix = readings.pose_fix
        self._write(POSE_FIX, ns, TYPES["geometry_msgs/msg/Pose2D"](x=fix.x, y=fix.y, theta=fix.theta))
        self._write(GROUND_TRUTH, ns, TYPES["geometry_msgs/msg/PoseStamped"](
            header=msg.header(ns, MAP_FRAME), pose=msg.planar_pose(tick.true_pose)))  # fmt: skip
        if readings.depth is not None:
            kinect = spec.kinect
            depth = readings.depth
            in_range = (depth >= kinect.min_range) & (depth <= kinect.max_range)
            self._write(DEPTH, ns, msg.depth_image(ns, np.where(in_range, depth, np.float32(np.nan))))
            self._write(CAMERA_INFO, ns, msg.camera_info(ns, kinect.width, kinect.height,
                                                         kinect_intrinsics(kinect)))  # fmt: skip
            if self.points:
                self._write(POINTS, ns, msg.point_cloud(ns, readings.cloud))
        sonar = spec.sonar
        cone, limits = math.radians(sonar.cone_deg), (sonar.min_range, sonar.max_range)
        for mount, reading in zip(sonar.mounts, readings.sonar, strict=True):
            self._write(sonar_topic(mount.name), ns,
                        msg.sonar_range(ns, mount.name, float(reading), cone, limits))  # fmt: skip


def _inverse(pose: Pose2D) -> Pose2D:
    c, s = math.cos(pose.theta), math.sin(pose.theta)
    return Pose2D(-c * pose.x - s * pose.y, s * pose.x - c * pose.y, -pose.theta)


def _odometry_message(ns: int, pose: Pose2D, v: float, w: float):
    covariance = np.zeros(36)
    vector = msg.Vector3
    return TYPES["nav_msgs/msg/Odometry"](
        header=msg.header(ns, ODOM_FRAME), child_frame_id=BASE,
        pose=TYPES["geometry_msgs/msg/PoseWithCovariance"](pose=msg.planar_pose(pose),
                                                           covariance=covariance),
        twist=TYPES["geometry_msgs/msg/TwistWithCovariance"](
            twist=TYPES["geometry_msgs/msg/Twist"](linear=vector(x=v, y=0.0, z=0.0),
                                                   angular=vector(x=0.0, y=0.0, z=w)),
            covariance=covariance),
    )  # fmt: skip


def occupancy_grid(world: WorldFile, ns: int, resolution: float = MAP_RESOLUTION):
    """``nav_msgs/OccupancyGrid`` of the world's walls and furniture: 100 in every cell an
    obstacle's footprint comes within half a cell of the centre of (so a wall thinner than a cell
    still shows), 0 elsewhere (the world is fully known)."""
    obstacles = compile_obstacles(world)
    reaches = obstacles.half.max(axis=1) * 1.5  # beyond a rectangle's corners and a circle's rim
    low = np.floor((obstacles.center - reaches[:, None]).min(axis=0) / resolution) * resolution
    high = (obstacles.center + reaches[:, None]).max(axis=0)
    width, height = (int(n) for n in np.ceil((high - low) / resolution))
    cells = np.zeros((height, width), np.int8)
    for k in range(len(obstacles)):
        c0, r0 = ((obstacles.center[k] - reaches[k] - low) // resolution).astype(int)
        c1, r1 = ((obstacles.center[k] + reaches[k] - low) // resolution).astype(int) + 1
        c0, r0, c1, r1 = max(c0, 0), max(r0, 0), min(c1, width), min(r1, height)
        xs = low[0] + (np.arange(c0, c1) + 0.5) * resolution
        ys = low[1] + (np.arange(r0, r1) + 0.5) * resolution
        grid = np.stack(np.meshgrid(xs, ys), axis=-1)
        inside = footprint_distance(obstacles, np.array([k]), grid)[..., 0] <= resolution / 2
        cells[r0:r1, c0:c1][inside] = 100
    origin = Pose2D(float(low[0]), float(low[1]), 0.0)
    info = TYPES["nav_msgs/msg/MapMetaData"](map_load_time=msg.stamp(ns), resolution=resolution,
                                             width=width, height=height,
                                             origin=msg.planar_pose(origin))  # fmt: skip
    return TYPES["nav_msgs/msg/OccupancyGrid"](header=msg.header(ns, MAP_FRAME), info=info,
                                               data=cells.reshape(-1))  # fmt: skip
