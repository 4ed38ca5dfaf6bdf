"""A recorded bag as a :class:`~ateks.plant.Plant`: the chart flies on what a chair recorded.

Open loop (shadow mode): the commands go nowhere, the readings are the bag's. The plant ticks at
the scenario's control rate from the first instant the bag has both a pose and odometry; at each
tick it hands the runner the newest reading of every sensor stamped at or before the tick, exactly
as the simulator would have: a depth frame that came since the last tick is this tick's cloud
(none: an empty cloud, as when a Kinect stops streaming), a sonar range older than
``stale_after`` is no echo, and a pose or odometry that old is an error. A bag written by
``ateks run --bag`` replays on the run's own clock and readings, so the chart commands what it
commanded in the run, tick for tick.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ateks.geometry import Pose2D
from ateks.plant import EndOfData
from ateks.readings import PlantFrame, Readings
from ateks.record.tick import RunResult, TickRecord
from ateks.ros import messages as msg
from ateks.ros.bag_in import POSE_TYPES, TF_TYPE, BagError, BagStream, Latest, Message, TfTree
from ateks.ros.topic_map import TopicMap
from ateks.sim.kinect import depth_points, pixel_rays
from ateks.sim.physics import Contact
from ateks.sim.simulation import SimSpec

if TYPE_CHECKING:
    from ateks.record.metrics import Metrics
    from ateks.scenario import Scenario

#: Messages are read this far past a tick before it is served: a message is logged a little after
#: its stamp [ns].
LOOKAHEAD_NS = 200_000_000
#: How far a camera's field of view may be from the scenario's Kinect's [deg]; the images are
#: projected with the camera's own intrinsics, principal point and all.
FOV_TOLERANCE = 0.5
#: How far the camera's mount in the bag's tf may be from the scenario's [m], [rad].
MOUNT_TOLERANCE = (0.02, math.radians(1.0))
DEPTH_TYPES = ("sensor_msgs/msg/Image",)
DEPTH_ENCODINGS = {"32FC1": 1.0, "16UC1": 0.001, "mono16": 0.001}


class BagPlant:
    """Plays a rosbag2 as the chair's sensors; the commands it is given are not acted on."""

    def __init__(self, bag: Path, spec: SimSpec, topics: TopicMap | None = None):
        topics = topics or TopicMap()
        self.bag, self.topics = Path(bag), topics
        wanted: dict[str, tuple[str, ...]] = {topics.odom: ("nav_msgs/msg/Odometry",)}
        if topics.pose is not None:
            wanted[topics.pose] = POSE_TYPES
        if topics.depth is not None:
            wanted[topics.depth] = DEPTH_TYPES
            wanted[topics.camera_info] = ("sensor_msgs/msg/CameraInfo",)
        elif topics.points is not None:
            wanted[topics.points] = ("sensor_msgs/msg/PointCloud2",)
        else:
            raise BagError(self.bag, "the topic map names neither depth nor points: no camera")
        self.sonar_topics = [topics.sonar_topic(m.name) for m in spec.sonar.mounts]
        wanted.update({topic: ("sensor_msgs/msg/Range",) for topic in self.sonar_topics if topic})
        optional = dict.fromkeys((topics.tf, topics.tf_static), (TF_TYPE,))
        if topics.truth is not None:
            optional[topics.truth] = (POSE_TYPES[1],)
        self.stream = BagStream(self.bag, wanted, optional)
        try:
            self.spec = self._camera(spec)
            self._check_mount()
        except BagError:
            self.stream.close()
            raise
        kinect = self.spec.kinect
        self.control_period = spec.substeps / spec.physics_rate_hz
        self.kinect_to_robot = kinect.mount.camera_to_robot_matrix()
        self.kinect_mount = kinect.mount
        self.kinect_hfov = math.radians(kinect.hfov_deg)
        self.kinect_vfov = math.radians(kinect.vfov_deg)
        self.sonar_mounts = spec.sonar.mount_array()
        self.sonar_height = spec.sonar.height
        self.sonar_names = tuple(m.name for m in spec.sonar.mounts)
        fix = spec.positioning
        self.fix_sigma = (fix.sigma_xy, math.radians(fix.sigma_theta_deg))

    @property
    def contacts(self) -> list[Contact]:
        return []

    def close(self) -> None:
        self.stream.close()

    def _camera(self, spec: SimSpec) -> SimSpec:
        """The scenario's sensors at the bag camera's resolution, its intrinsics checked."""
        topics = self.topics
        if topics.depth is None:
            self._rays = None
            return spec
        info = self.stream.first(topics.camera_info)
        if info is None:
            raise BagError(self.bag, "no camera info: the depth images cannot be projected",
                           topics.camera_info)  # fmt: skip
        camera = info.data
        # The simulator's limit of 640x480 does not bind a recorded camera: no validation here.
        kinect = spec.kinect.model_copy(update={"width": camera.width, "height": camera.height})
        fx, fy, cx, cy = camera.k[0], camera.k[4], camera.k[2], camera.k[5]
        if not (fx > 0 and fy > 0 and 0 <= cx < camera.width and 0 <= cy < camera.height):
            raise BagError(self.bag, f"no pinhole camera: K = {list(camera.k)}", topics.camera_info,
                           info.stamp)  # fmt: skip
        hfov = math.degrees(2 * math.atan(camera.width / 2 / fx))
        vfov = math.degrees(2 * math.atan(camera.height / 2 / fy))
        if abs(hfov - kinect.hfov_deg) > FOV_TOLERANCE or abs(vfov - kinect.vfov_deg) > FOV_TOLERANCE:
            raise BagError(self.bag, f"the camera sees {hfov:.1f} x {vfov:.1f} deg (fx {fx:.1f}, fy "
                           f"{fy:.1f} px at {camera.width}x{camera.height}), not the scenario's "
                           f"Kinect's {kinect.hfov_deg:g} x {kinect.vfov_deg:g} deg; set "
                           f"sim.kinect.hfov_deg: {hfov:.2f} and vfov_deg: {vfov:.2f} in the "
                           "scenario", topics.camera_info, info.stamp)  # fmt: skip
        self._image_size = (camera.width, camera.height)
        self._rays = pixel_rays(camera.width, camera.height, fx, fy, cx, cy)
        return spec.model_copy(update={"kinect": kinect})

    def _check_mount(self) -> None:
        """The camera's place in the bag's tf must be the scenario's Kinect mount."""
        tree = TfTree()
        for topic in (self.topics.tf_static, self.topics.tf):
            if any(c.topic == topic for c in self.stream.connections):
                for message in self.stream.all(topic) if topic == self.topics.tf_static else \
                        [m for m in [self.stream.first(topic)] if m is not None]:  # fmt: skip
                    tree.add(message.data)
        frames = self.topics.frames
        found = tree.lookup(frames.base, frames.camera)
        if found is None:
            raise BagError(self.bag, f"no transform from {frames.base} to {frames.camera} (the "
                           "camera's mount): record the chair's static transforms, or name the "
                           "frames in the topic map", self.topics.tf_static)  # fmt: skip
        matrix = found[0]
        expected = self.spec.kinect.mount.camera_to_robot_matrix()
        offset = float(np.linalg.norm(matrix[:3, 3] - expected[:3, 3]))
        turn = math.acos(min(1.0, max(-1.0, (np.trace(expected[:3, :3].T @ matrix[:3, :3]) - 1) / 2)))
        if offset > MOUNT_TOLERANCE[0] or turn > MOUNT_TOLERANCE[1]:
            x, y, z = matrix[:3, 3]
            mount = self.spec.kinect.mount
            raise BagError(self.bag, f"the camera sits at ({x:.3f}, {y:.3f}, {z:.3f}) m in "
                           f"{frames.base}, {offset:.3f} m and {math.degrees(turn):.1f} deg from "
                           f"the scenario's Kinect mount ({mount.x:g}, {mount.y:g}, {mount.z:g}) "
                           f"m, tilt {math.degrees(mount.tilt):.1f} deg; set sim.kinect.mount",
                           self.topics.tf_static)  # fmt: skip

    def reset(self, pose: Pose2D) -> PlantFrame:
        """The first frame: where the bag first has a pose and odometry (``pose`` is ignored:
        the bag's chair was where it was)."""
        self._begin()
        start = None
        while start is None and self._next is not None:
            until = self._next.logged
            self._pull(until)
            self._replay_tf(m for m in self._latest.advance(until) if m.type == TF_TYPE)
            start = self._start(until)
        if start is None:
            raise BagError(self.bag, "no instant has both a pose and odometry", self.topics.odom)
        self._begin()
        self.t0 = self.now = start
        return self._frame()

    def step(self, v: float, w: float) -> PlantFrame:
        self.now += round(self.control_period * 1e9)
        if self.now > self.stream.end:
            raise EndOfData(f"the bag ends at {(self.stream.end - self.t0) / 1e9:.3f} s")
        return self._frame()

    def _begin(self) -> None:
        self._messages = iter(self.stream)
        self._next: Message | None = next(self._messages, None)
        self._latest = Latest(self.bag)
        self._tf = TfTree()
        self._cloud_time = 0.0

    def _start(self, until: int) -> int | None:
        """When the pose and the odometry are both known, read up to log time ``until``."""
        odom = self._latest.latest.get(self.topics.odom)
        if odom is None:
            return None
        if self.topics.pose is not None:
            pose = self._latest.latest.get(self.topics.pose)
            return None if pose is None else max(pose.stamp, odom.stamp)
        found = self._tf.lookup(self.topics.frames.map, self.topics.frames.base)
        return None if found is None else max(until, odom.stamp)

    def _replay_tf(self, messages) -> None:
        for message in messages:
            self._tf.add(message.data)

    def _pull(self, until: int) -> None:
        while self._next is not None and self._next.logged <= until:
            self._latest.add(self._next)
            self._next = next(self._messages, None)

    def _frame(self) -> PlantFrame:
        now, topics, latest = self.now, self.topics, self._latest
        self._pull(now + LOOKAHEAD_NS)
        came = latest.advance(now)
        self._replay_tf(m for m in came if m.type == TF_TYPE)
        time = (now - self.t0) / 1e9
        odom = self._fresh_enough(topics.odom, required=True)
        twist = odom.data.twist.twist
        depth, cloud, cloud_time = self._cloud(came)
        truth = latest.latest.get(topics.truth) if topics.truth else None
        readings = Readings(time, self._pose(), cloud, self._sonar(), float(twist.linear.x),
                            float(twist.angular.z), cloud_time, depth)  # fmt: skip
        return PlantFrame(readings, msg.pose_planar(truth.data.pose) if truth is not None else None)

    def _fresh_enough(self, topic: str, *, required: bool) -> Message | None:
        message = self._latest.latest.get(topic)
        stale = message is None or self.now - message.stamp > self.topics.stale_after * 1e9
        if stale and required:
            last = "none yet" if message is None else f"the last at {(message.stamp - self.t0) / 1e9:.3f} s"
            raise BagError(self.bag, f"no message within stale_after = {self.topics.stale_after:g} "
                           f"s of this tick ({last})", topic, self.now)  # fmt: skip
        return None if stale else message

    def _pose(self) -> Pose2D:
        topics = self.topics
        if topics.pose is None:
            found = self._tf.lookup(topics.frames.map, topics.frames.base)
            if found is None or self.now - found[1] > topics.stale_after * 1e9:
                raise BagError(self.bag, f"no transform from {topics.frames.map} to "
                               f"{topics.frames.base} within stale_after of this tick", topics.tf,
                               self.now)  # fmt: skip
            return msg.matrix_planar(found[0])
        message = self._fresh_enough(topics.pose, required=True)
        data = message.data
        if message.type == POSE_TYPES[0]:
            return Pose2D(data.x, data.y, data.theta)
        pose = data.pose.pose if message.type in POSE_TYPES[2:] else data.pose
        return msg.pose_planar(pose)

    def _cloud(self, came: list[Message]) -> tuple[np.ndarray | None, np.ndarray, float | None]:
        """This tick's depth image and cloud, or none: no frame came since the last tick."""
        topics, kinect = self.topics, self.spec.kinect
        frames = [m for m in came if m.topic in (topics.depth, topics.points)]
        if not frames:
            return None, np.zeros((0, 3), np.float32), self._cloud_time
        frame = frames[-1]
        self._cloud_time = (frame.stamp - self.t0) / 1e9
        if frame.topic == topics.points:
            return None, point_cloud_points(frame, self.bag, topics.frames.camera), None
        depth = depth_image(frame, self.bag, self._image_size)
        return depth, depth_points(depth, self._rays, kinect.min_range, kinect.max_range), None

    def _sonar(self) -> np.ndarray:
        ranges = np.full(len(self.sonar_topics), np.nan)
        for i, topic in enumerate(self.sonar_topics):
            message = self._fresh_enough(topic, required=False) if topic else None
            if message is None:
                continue
            r = message.data
            if math.isfinite(r.range) and r.min_range <= r.range <= r.max_range:
                ranges[i] = r.range
        return ranges


def depth_image(message: Message, bag: Path, size: tuple[int, int]) -> np.ndarray:
    """A ``sensor_msgs/Image`` as (H, W) float32 metres, NaN where there is no depth."""
    image = message.data
    scale = DEPTH_ENCODINGS.get(image.encoding)
    if scale is None:
        raise BagError(bag, f"depth encoding {image.encoding!r} is not one of "
                       f"{', '.join(DEPTH_ENCODINGS)}", message.topic, message.stamp)  # fmt: skip
    if (image.width, image.height) != size:
        raise BagError(bag, f"a {image.width}x{image.height} image, but the camera info says "
                       f"{size[0]}x{size[1]}", message.topic, message.stamp)  # fmt: skip
    kind = np.dtype("f4" if scale == 1.0 else "u2").newbyteorder(">" if image.is_bigendian else "<")
    row = image.width * kind.itemsize
    if image.step < row or len(image.data) < image.step * image.height:
        raise BagError(bag, f"{len(image.data)} bytes do not hold {image.height} rows of "
                       f"{image.step} bytes", message.topic, message.stamp)  # fmt: skip
    rows = np.frombuffer(image.data, np.uint8)[: image.step * image.height].reshape(image.height, -1)
    values = rows[:, :row].copy().view(kind).reshape(image.height, image.width)
    if scale == 1.0:
        return values.astype(np.float32)
    depth = (values * scale).astype(np.float32)
    depth[values == 0] = np.nan
    return depth


def point_cloud_points(message: Message, bag: Path, camera_frame: str) -> np.ndarray:
    """A ``sensor_msgs/PointCloud2`` with float32 x, y, z in the camera frame as (N, 3) points."""
    cloud = message.data
    if cloud.header.frame_id != camera_frame:
        raise BagError(bag, f"points in frame {cloud.header.frame_id!r}, not the camera's "
                       f"{camera_frame!r}", message.topic, message.stamp)  # fmt: skip
    offsets = {f.name: f.offset for f in cloud.fields if f.datatype == msg.FLOAT32_FIELD}
    if not {"x", "y", "z"} <= offsets.keys():
        raise BagError(bag, "the cloud has no float32 x, y and z fields", message.topic, message.stamp)
    order = ">" if cloud.is_bigendian else "<"
    layout = np.dtype({"names": list("xyz"), "formats": [order + "f4"] * 3,
                       "offsets": [offsets[a] for a in "xyz"], "itemsize": cloud.point_step})  # fmt: skip
    count = cloud.width * cloud.height
    points = np.frombuffer(np.asarray(cloud.data, np.uint8)[: count * cloud.point_step].tobytes(),
                           layout, count=count)  # fmt: skip
    xyz = np.stack([points[a] for a in "xyz"], axis=1).astype(np.float32)
    return xyz[np.isfinite(xyz).all(axis=1)]


class CommandsRecorder:
    """``commands.csv``: each tick's time, commanded v and w, and the state that drove."""

    def __init__(self, path: Path):
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._file = self.path.open("w", newline="")
        self._csv = csv.writer(self._file)
        self._csv.writerow(["time", "v", "w", "driver"])

    def record(self, tick: TickRecord) -> None:
        self._csv.writerow([repr(float(tick.time)), repr(float(tick.v_cmd)), repr(float(tick.w_cmd)),
                            tick.driver or ""])  # repr: every bit of the number

    def close(self, result: RunResult) -> None:
        self._file.close()


def replay_bag(scenario: Scenario, bag: Path, out: Path, *, topics: TopicMap | None = None,
               bag_out: Path | None = None, profile: str | None = None,
               stop_request: Callable[[], str | None] | None = None,
               progress: Callable[[TickRecord], None] | None = None,
               ) -> tuple[RunResult, Metrics | None]:  # fmt: skip
    """Fly ``scenario``'s chart and mission on ``bag``, open loop; writes ``out/replay.rrd``,
    ``out/metrics.json``, ``out/commands.csv`` and, with ``bag_out``, the commands as a bag."""
    from ateks.ros.bag_out import BagRecorder
    from ateks.session import Outputs, fly

    plant = BagPlant(bag, scenario.spec.sim, topics)
    try:
        recorders: list = [CommandsRecorder(out / "commands.csv")]
        if bag_out is not None:
            recorders.append(BagRecorder(bag_out))
        outputs = Outputs(rerun=out / "replay.rrd", json=out / "metrics.json")
        return fly(scenario, plant, plant.spec, outputs=outputs, progress=progress,
                   stop_request=stop_request, profile=profile, recorders=recorders)  # fmt: skip
    finally:
        plant.close()
