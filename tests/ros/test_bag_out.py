"""A run's bag holds every topic docs/ros2.md lists, one message per tick where it says so, on
increasing stamps, with the sensors placed and described as the simulator's spec says."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from collections import defaultdict
from pathlib import Path

import numpy as np
import pytest
from rosbags.highlevel import AnyReader

from ateks.geometry import MountPose, Pose2D
from ateks.ros.bag_in import Message
from ateks.ros.bag_out import occupancy_grid
from ateks.ros.messages import quaternion_yaw, stamp_ns, transform_matrix
from ateks.ros.replay import point_cloud_points
from ateks.scenario import load_scenario
from ateks.sim.kinect import KinectSpec, depth_points, kinect_intrinsics, pixel_rays
from ateks.sim.obstacles import RECT, compile_obstacles
from ateks.sim.raycast import footprint_distance
from ateks.sim.sonar import SonarSpec
from tests.conftest import world_of
from tests.ros.bags import SCENARIO1

PER_TICK = {
    "/tf": "tf2_msgs/msg/TFMessage",
    "/odom": "nav_msgs/msg/Odometry",
    "/cmd_vel": "geometry_msgs/msg/Twist",
    "/ground_truth/pose": "geometry_msgs/msg/PoseStamped",
    "/ateks/pose_fix": "geometry_msgs/msg/Pose2D",
    "/camera/depth/image_raw": "sensor_msgs/msg/Image",
    "/camera/depth/camera_info": "sensor_msgs/msg/CameraInfo",
    "/camera/depth/points": "sensor_msgs/msg/PointCloud2",
    "/ateks/state": "std_msgs/msg/String",
    **{f"/sonar/{m.name}": "sensor_msgs/msg/Range" for m in SonarSpec().mounts},
}
ONCE = {"/tf_static": "tf2_msgs/msg/TFMessage", "/map": "nav_msgs/msg/OccupancyGrid"}


@pytest.fixture(scope="module")
def bag(scenario1_run):
    """Every message of the bag, decoded, by topic: [(log time, message)]."""
    found, types = defaultdict(list), {}
    with AnyReader([scenario1_run.bag]) as reader:
        for connection in reader.connections:
            types[connection.topic] = connection.msgtype
        for connection, logged, raw in reader.messages():
            found[connection.topic].append((logged, reader.deserialize(raw, connection.msgtype)))
    return types, found


def test_every_topic_is_there_with_its_type_and_a_message_per_tick(bag, scenario1_run):
    types, found = bag
    ticks = len(scenario1_run.result.time)
    assert types == {**PER_TICK, **ONCE, "/ateks/events": "std_msgs/msg/String"}
    assert {topic: len(found[topic]) for topic in PER_TICK} == dict.fromkeys(PER_TICK, ticks)
    assert {topic: len(found[topic]) for topic in ONCE} == dict.fromkeys(ONCE, 1)
    events = [json.loads(m.data) for _, m in found["/ateks/events"]]
    assert [e["event"] for e in events] == [e.event for e in scenario1_run.result.events]


def test_the_bag_is_rosbag2_version_8_with_zstd_mcap_chunks(scenario1_run):
    import yaml

    info = yaml.safe_load((scenario1_run.bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert (info["version"], info["storage_identifier"]) == (8, "mcap")
    (mcap,) = scenario1_run.bag.glob("*.mcap")
    assert b"zstd" in mcap.read_bytes()[:1_000_000]


def test_stamps_are_the_simulated_ticks_and_never_go_back(bag, scenario1_run):
    _, found = bag
    ticks = np.round(scenario1_run.result.time * 1e9).astype(np.int64)
    for topic, messages in found.items():
        logged = np.array([t for t, _ in messages])
        assert np.all(np.diff(logged) >= 0), topic
        if hasattr(messages[0][1], "header"):
            assert [stamp_ns(m.header) for _, m in messages] == logged.tolist(), topic
    assert [t for t, _ in found["/odom"]] == ticks.tolist()
    assert ticks[0] == 0 and np.all(np.diff(ticks) == 100_000_000)


def test_the_commands_and_poses_are_the_runs(bag, scenario1_run):
    _, found = bag
    result = scenario1_run.result
    commands = np.array([(m.linear.x, m.angular.z) for _, m in found["/cmd_vel"]])
    assert np.array_equal(commands, result.command)
    truth = np.array([(m.pose.position.x, m.pose.position.y, quaternion_yaw(m.pose.orientation))
                      for _, m in found["/ground_truth/pose"]])  # fmt: skip
    assert np.allclose(truth, result.pose, atol=1e-12)
    measured = np.array([(m.twist.twist.linear.x, m.twist.twist.angular.z) for _, m in found["/odom"]])
    assert np.array_equal(measured, result.measured)
    planar = [(t.linear.y, t.linear.z, t.angular.x, t.angular.y) for t in
              [m for _, m in found["/cmd_vel"]] + [m.twist.twist for _, m in found["/odom"]]]  # fmt: skip
    assert set(planar) == {(0.0, 0.0, 0.0, 0.0)}  # a wheelchair moves in the plane


def test_the_static_transforms_and_the_map_are_latched_the_rest_reliable_streams(scenario1_run):
    from rosbags.interfaces import QosDurability, QosHistory, QosLiveliness, QosReliability, QosTime

    with AnyReader([scenario1_run.bag]) as reader:
        offered = {c.topic: c.ext.offered_qos_profiles for c in reader.connections}
    never = QosTime(sec=0, nsec=0)
    for topic, (qos,) in offered.items():
        latched = topic in ("/tf_static", "/map")
        assert (qos.history, qos.depth, qos.reliability, qos.durability) == (
            QosHistory.KEEP_LAST, 1 if latched else 10, QosReliability.RELIABLE,
            QosDurability.TRANSIENT_LOCAL if latched else QosDurability.VOLATILE), topic  # fmt: skip
        assert (qos.deadline, qos.lifespan, qos.liveliness, qos.liveliness_lease_duration,
                qos.avoid_ros_namespace_conventions) == \
            (never, never, QosLiveliness.AUTOMATIC, never, False), topic  # fmt: skip


def test_tf_puts_the_chair_at_its_estimate_and_the_camera_where_the_spec_mounts_it(bag, scenario1_run):
    _, found = bag
    static = {t.child_frame_id: (t.header.frame_id, transform_matrix(t.transform))
              for t in found["/tf_static"][0][1].transforms}  # fmt: skip
    parent, camera = static["camera_depth_optical_frame"]
    assert parent == "base_link"
    assert np.allclose(camera, MountPose(x=0.35, y=0.0, z=1.0, tilt=math.radians(15.0))
                       .camera_to_robot_matrix(), atol=1e-12)  # fmt: skip
    sonar = SonarSpec()
    for mount in sonar.mounts:
        parent, matrix = static[f"sonar_{mount.name}"]
        assert parent == "base_link"
        assert np.allclose(matrix[:3, 3], (mount.x, mount.y, sonar.height))
        assert math.atan2(matrix[1, 0], matrix[0, 0]) == pytest.approx(math.radians(mount.yaw_deg))
    parents = {(t.child_frame_id, t.header.frame_id) for _, m in found["/tf"] for t in m.transforms}
    assert parents == {("odom", "map"), ("base_link", "odom")}


def test_odom_is_dead_reckoning_from_the_start_and_tf_composes_to_the_estimate(bag, scenario1_run):
    _, found = bag
    result = scenario1_run.result
    start = Pose2D(*result.pose[0])
    worst = 0.0
    for tick, ((_, odom), (_, tf)) in enumerate(zip(found["/odom"], found["/tf"], strict=True)):
        p = odom.pose.pose
        moved = start.to_local(result.pose[tick : tick + 1, :2])[0]  # the truth since the start
        worst = max(worst, math.dist((p.position.x, p.position.y), moved))
        turned = math.remainder(quaternion_yaw(p.orientation) - (result.pose[tick, 2] - start.theta), math.tau)
        assert abs(turned) < math.radians(1.0), tick
        edges = {t.child_frame_id: transform_matrix(t.transform) for t in tf.transforms}
        chair = edges["odom"] @ edges["base_link"]
        x, y, theta = result.estimate[tick]
        assert chair[:2, 3] == pytest.approx((x, y), abs=1e-9), tick
        assert math.remainder(math.atan2(chair[1, 0], chair[0, 0]) - theta, math.tau) == \
            pytest.approx(0.0, abs=1e-9), tick  # fmt: skip
    # Midpoint dead reckoning drifts 9 mm over the 21 m run; heading at the start of each period
    # (first order) drifts 15 mm, at its end 29 mm.
    assert worst < 0.012


def test_depth_images_are_32fc1_metres_with_the_specs_camera(bag):
    _, found = bag
    spec = KinectSpec(width=160, height=120)
    _, image = found["/camera/depth/image_raw"][100]
    _, info = found["/camera/depth/camera_info"][100]
    assert (image.encoding, image.width, image.height, image.step) == ("32FC1", 160, 120, 640)
    depth = np.frombuffer(image.data.tobytes(), "<f4").reshape(120, 160)
    valid = depth[np.isfinite(depth)]
    assert valid.size > 1000 and valid.min() >= spec.min_range and valid.max() <= spec.max_range
    fx, fy, cx, cy = kinect_intrinsics(spec)
    assert info.k.tolist() == [fx, 0.0, cx, 0.0, fy, cy, 0.0, 0.0, 1.0]
    assert info.p.tolist() == [fx, 0.0, cx, 0.0, 0.0, fy, cy, 0.0, 0.0, 0.0, 1.0, 0.0]
    assert info.r.tolist() == np.eye(3).reshape(-1).tolist() and not info.d.any()
    assert (info.width, info.height, info.header.frame_id) == (160, 120, "camera_depth_optical_frame")
    _, cloud = found["/camera/depth/points"][100]
    assert (cloud.height, cloud.point_step, cloud.row_step, cloud.is_dense) == (1, 12, 12 * cloud.width, True)
    points = point_cloud_points(Message("/camera/depth/points", "sensor_msgs/msg/PointCloud2", 0, 0,
                                        cloud), Path("bag"), "camera_depth_optical_frame")  # fmt: skip
    rays = pixel_rays(160, 120, fx, fy, cx, cy)
    assert points.tobytes() == depth_points(depth, rays, spec.min_range, spec.max_range).tobytes()


def test_sonar_ranges_say_ultrasound_their_cone_and_inf_for_no_echo(bag, scenario1_run):
    _, found = bag
    sonar = load_scenario(SCENARIO1).spec.sim.sonar
    ranges = [m for _, m in found["/sonar/front"]]
    assert {r.radiation_type for r in ranges} == {0}
    assert ranges[0].field_of_view == pytest.approx(math.radians(sonar.cone_deg))
    assert (ranges[0].min_range, ranges[0].max_range) == pytest.approx((sonar.min_range, sonar.max_range))
    values = np.array([r.range for m in SonarSpec().mounts for _, r in found[f"/sonar/{m.name}"]])
    assert np.isinf(values).any() and np.isfinite(values).any()


def test_the_map_has_the_worlds_walls_and_nothing_where_the_chair_drove(bag, scenario1_run):
    _, found = bag
    _, grid = found["/map"][0]
    info = grid.info
    cells = np.asarray(grid.data).reshape(info.height, info.width)
    assert set(np.unique(cells)) == {0, 100}

    def cell(x, y):
        col = int((x - info.origin.position.x) / info.resolution)
        row = int((y - info.origin.position.y) / info.resolution)
        return cells[row, col]

    assert all(cell(x, y) == 0 for x, y, _ in scenario1_run.result.pose[::20])
    obstacles = compile_obstacles(load_scenario(SCENARIO1).world)
    assert all(cell(x, y) == 100 for x, y in obstacles.center)


def test_rerun_reads_the_bag_as_mcap(scenario1_run, tmp_path):
    """``rerun run.mcap`` opens it: Rerun's own MCAP importer turns it into a valid recording."""
    rerun = Path(sys.executable).with_name("rerun")
    (mcap,) = scenario1_run.bag.glob("*.mcap")
    converted = subprocess.run([rerun, "mcap", "convert", mcap, "-o", tmp_path / "bag.rrd"],
                               capture_output=True, text=True, timeout=300)  # fmt: skip
    assert converted.returncode == 0, converted.stderr
    for entity in ("/camera/depth/image_raw", "/tf", "/odom", "/sonar/front", "/map"):
        assert f"{entity}," in converted.stderr
    verified = subprocess.run([rerun, "rrd", "verify", tmp_path / "bag.rrd"], capture_output=True,
                              text=True, timeout=300)  # fmt: skip
    assert verified.returncode == 0, verified.stderr


def test_the_map_is_every_cell_an_obstacle_comes_within_half_a_cell_of_and_holds_them_all():
    world = world_of(walls=[{"points": [[0, 0], [4, 0], [4, 3]], "thickness": 0.04}],
                     boxes=[{"center": [1.0, 2.0], "size": [1.2, 0.4], "yaw_deg": 30}],
                     cylinders=[{"center": [-1.5, 0.7], "radius": 0.3}])  # fmt: skip
    grid = occupancy_grid(world, 0, resolution=0.05)
    info = grid.info
    q = info.origin.orientation
    assert (q.x, q.y, q.z, q.w) == (0.0, 0.0, 0.0, 1.0)  # cells along the map's x and y
    cells = np.asarray(grid.data).reshape(info.height, info.width)
    xs = info.origin.position.x + (np.arange(info.width) + 0.5) * info.resolution
    ys = info.origin.position.y + (np.arange(info.height) + 0.5) * info.resolution
    centres = np.stack(np.meshgrid(xs, ys), axis=-1)
    obstacles = compile_obstacles(world)
    near = footprint_distance(obstacles, np.arange(len(obstacles)), centres).min(axis=-1)
    assert np.array_equal(cells == 100, near <= info.resolution / 2)
    corners = np.concatenate([obstacles.rect_corners(k) for k in range(len(obstacles))
                              if obstacles.kind[k] == RECT] + [[[-1.8, 0.7], [-1.2, 1.0]]])  # fmt: skip
    low = (info.origin.position.x, info.origin.position.y)
    high = (low[0] + info.width * info.resolution, low[1] + info.height * info.resolution)
    assert (corners >= low).all() and (corners <= high).all()
    assert cells[0].max() == cells[-1].max() == cells[:, 0].max() == cells[:, -1].max() == 0
