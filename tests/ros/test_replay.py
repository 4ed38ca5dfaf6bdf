"""``ateks replay``: the run's own bag gives the run's commands tick for tick; another program's
bag replays through a topic map; a bad bag is a located error with exit 2, and what was replayed
before it is kept."""

from __future__ import annotations

import csv
import json
import math
import shutil

import numpy as np
import pytest
from rosbags.rosbag2 import StoragePlugin
from typer.testing import CliRunner

from ateks.cli import app
from ateks.ros.replay import BagPlant, replay_bag
from ateks.ros.topic_map import TopicMap
from ateks.scenario import load_scenario
from tests.ros.bags import SCENARIO1, STORE, rewrite, same

SECOND = 1_000_000_000


def invoke(*args):
    return CliRunner().invoke(app, [str(a) for a in args])


def played(bag, ticks: int, topics: TopicMap | None = None):
    """The first ``ticks`` + 1 frames a bag plays (the commands go nowhere), and its plant."""
    plant = BagPlant(bag, load_scenario(SCENARIO1).spec.sim, topics)
    try:
        return [plant.reset(None)] + [plant.step(0.0, 0.0) for _ in range(ticks)], plant
    finally:
        plant.close()


def test_the_runs_bag_replays_to_the_runs_commands_on_every_tick(scenario1_run, tmp_path):
    result, metrics = replay_bag(load_scenario(SCENARIO1), scenario1_run.bag, tmp_path)
    run = scenario1_run.result
    assert (result.success, result.reason) == (run.success, run.reason)
    assert np.array_equal(result.time, run.time)
    assert np.array_equal(result.command, run.command)
    assert np.array_equal(result.estimate, run.estimate)
    assert np.allclose(result.pose, run.pose, atol=1e-9)  # the truth, from /ground_truth/pose
    assert result.drivers == run.drivers
    assert [(e.time, e.event, e.origin) for e in result.events] == \
        [(e.time, e.event, e.origin) for e in run.events]  # fmt: skip
    with (tmp_path / "commands.csv").open() as file:
        rows = list(csv.DictReader(file))
    assert [(float(r["v"]), float(r["w"])) for r in rows] == [tuple(c) for c in run.command]
    assert json.loads((tmp_path / "metrics.json").read_text())["success"] is True
    assert (tmp_path / "replay.rrd").stat().st_size > 0


def test_the_commands_go_out_as_a_bag_of_their_own(scenario1_run, tmp_path):
    done = invoke("replay", scenario1_run.bag, "--scenario", SCENARIO1, "--out", tmp_path / "out",
                  "--bag-out", tmp_path / "commands")  # fmt: skip
    assert done.exit_code == 0, done.output
    from rosbags.highlevel import AnyReader

    with AnyReader([tmp_path / "commands"]) as reader:
        topics = {c.topic: c.msgcount for c in reader.connections}
        twists = [reader.deserialize(raw, c.msgtype) for c, _, raw in reader.messages()
                  if c.topic == "/cmd_vel"]  # fmt: skip
    ticks = len(scenario1_run.result.time)
    assert topics["/cmd_vel"] == topics["/ateks/state"] == ticks and "/camera/depth/image_raw" not in topics
    assert [(t.linear.x, t.angular.z) for t in twists] == [tuple(c) for c in scenario1_run.result.command]


FOREIGN_MAP = """\
depth: /kinect/depth/image_rect_raw
camera_info: /kinect/depth/camera_info
odom: /wheel/odom
pose: null
truth: null
sonar: {front: /ultrasound/front, left: /ultrasound/left, right: /ultrasound/right,
        front_left: null, front_right: null, rear_left_side: null, rear_right_side: null,
        rear_left: null, rear_right: null, rear: null}
frames: {odom: wheel_odom, base: base_footprint, camera: kinect_optical}
"""
FRAMES = {"odom": "wheel_odom", "base_link": "base_footprint",
          "camera_depth_optical_frame": "kinect_optical"}  # fmt: skip
KEPT_SONARS = {"/sonar/front": "/ultrasound/front", "/sonar/left": "/ultrasound/left",
               "/sonar/right": "/ultrasound/right"}  # fmt: skip


def _renamed(header) -> None:
    header.frame_id = FRAMES.get(header.frame_id, header.frame_id)


def as_another_recorder(topic, kind, logged, message):
    """What a real chair's recorder might have: its own names, millimetre depth at 16UC1 and a
    camera that drops every fourth frame, three sonars, the pose in tf only, log times 3 ms after
    the stamps, no ATEKS topics."""
    later = logged + 3_000_000
    if hasattr(message, "header"):
        _renamed(message.header)
    if topic in ("/tf", "/tf_static"):
        for stamped in message.transforms:
            _renamed(stamped.header)
            stamped.child_frame_id = FRAMES.get(stamped.child_frame_id, stamped.child_frame_id)
        return [(topic, kind, later, message)]
    if topic == "/odom":
        message.child_frame_id = "base_footprint"
        return [("/wheel/odom", kind, later, message)]
    if topic == "/camera/depth/image_raw":
        if (logged // 100_000_000) % 4 == 3:
            return []
        metres = np.frombuffer(message.data.tobytes(), "<f4").reshape(message.height, message.width)
        millimetres = np.where(np.isfinite(metres), np.round(metres * 1000), 0).astype("<u2")
        message.encoding, message.step = "16UC1", message.width * 2
        message.data = millimetres.view(np.uint8).reshape(-1)
        return [("/kinect/depth/image_rect_raw", kind, later, message)]
    if topic == "/camera/depth/camera_info":
        return [("/kinect/depth/camera_info", kind, later, message)]
    if topic in KEPT_SONARS:
        return [(KEPT_SONARS[topic], kind, later, message)]
    return []


def test_another_programs_bag_replays_through_a_topic_map(scenario1_run, tmp_path):
    bag = rewrite(scenario1_run.bag, tmp_path / "chair", as_another_recorder,
                  storage=StoragePlugin.SQLITE3)  # fmt: skip
    topics = tmp_path / "topics.yaml"
    topics.write_text(FOREIGN_MAP)
    done = invoke("replay", bag, "--scenario", SCENARIO1, "--topics", topics, "--out", tmp_path / "out")
    assert done.exit_code == 0, done.output
    with (tmp_path / "out" / "commands.csv").open() as file:
        rows = list(csv.DictReader(file))
    run = scenario1_run.result
    # The bag starts when the pose and odometry are both there: at the first tf, 3 ms in.
    assert len(rows) >= len(run.time) - 2 and float(rows[0]["time"]) == 0.0
    replayed = np.array([(float(r["v"]), float(r["w"])) for r in rows])
    # The same chart on the same drive, from a pose the bag's filter smoothed and coarser depth:
    assert np.abs(replayed[:600] - run.command[:600]).mean() < 0.02
    assert {r["driver"] for r in rows} >= {"approach", "door_pass", "follow_corridor", "turn"}
    assert (tmp_path / "out" / "replay.rrd").stat().st_size > 0


def _broken(bag, tmp_path, change, until=3 * SECOND):
    return rewrite(bag, tmp_path / "broken", change, until_ns=until)


def _depth_as(encoding):
    def change(topic, kind, logged, message):
        if topic == "/camera/depth/image_raw" and logged == 2 * SECOND:
            message.encoding = encoding
        return [(topic, kind, logged, message)]
    return change


def _without(name):
    def change(topic, kind, logged, message):
        return [] if topic == name else [(topic, kind, logged, message)]
    return change


def _odom_back_in_time(topic, kind, logged, message):
    if topic == "/odom" and logged == SECOND:
        message.header.stamp.sec, message.header.stamp.nanosec = 0, 500_000_000
    return [(topic, kind, logged, message)]


def _wider_camera(topic, kind, logged, message):
    if topic == "/camera/depth/camera_info":
        message.k = message.k * np.array([1.2, *[1.0] * 8])
    return [(topic, kind, logged, message)]


def _camera_info_k(k):
    def change(topic, kind, logged, message):
        if topic == "/camera/depth/camera_info":
            message.k = np.array(k, float)
        return [(topic, kind, logged, message)]
    return change


def _odometry_stops(topic, kind, logged, message):
    return [] if topic == "/odom" and logged > SECOND else [(topic, kind, logged, message)]


def _camera_moved(topic, kind, logged, message):
    if topic == "/tf_static":
        for stamped in message.transforms:
            if stamped.child_frame_id == "camera_depth_optical_frame":
                stamped.transform.translation.z += 0.1
    return [(topic, kind, logged, message)]


def _camera_turned(degrees, lift=0.0):
    """The camera's static transform pitched ``degrees`` further down and raised ``lift``."""
    from ateks.ros.messages import matrix_quaternion, quaternion_matrix

    def change(topic, kind, logged, message):
        if topic == "/tf_static":
            for stamped in message.transforms:
                if stamped.child_frame_id == "camera_depth_optical_frame":
                    rotation = quaternion_matrix(stamped.transform.rotation)
                    c, s = math.cos(math.radians(degrees)), math.sin(math.radians(degrees))
                    about_x = np.array([[1, 0, 0], [0, c, -s], [0, s, c]])  # the optical x axis
                    stamped.transform.rotation = matrix_quaternion(rotation @ about_x)
                    stamped.transform.translation.z += lift
        return [(topic, kind, logged, message)]
    return change


def _static_one_per_message(topic, kind, logged, message):
    """/tf_static as a robot_state_publisher and a camera driver write it: a message each, the
    camera's last."""
    if topic != "/tf_static":
        return [(topic, kind, logged, message)]
    return [(topic, kind, logged, type(message)(transforms=[t])) for t in reversed(message.transforms)]


def test_the_cameras_mount_is_found_in_any_static_transform_message(scenario1_run, tmp_path):
    bag = _broken(scenario1_run.bag, tmp_path, _static_one_per_message, until=SECOND)
    BagPlant(bag, load_scenario(SCENARIO1).spec.sim).close()


def test_a_camera_mount_within_two_centimetres_and_a_degree_is_the_scenarios(scenario1_run, tmp_path):
    bag = _broken(scenario1_run.bag, tmp_path, _camera_turned(0.8, lift=0.015), until=SECOND)
    BagPlant(bag, load_scenario(SCENARIO1).spec.sim).close()


@pytest.mark.parametrize(("change", "says"), [
    (_camera_turned(3.0), ["/tf_static", "0.000 m and 3.0 deg from"]),
    (_camera_turned(1.1), ["/tf_static", "0.000 m and 1.1 deg from"]),
    (_depth_as("rgb8"), ["/camera/depth/image_raw at 2.000 s", "'rgb8'"]),
    (_without("/tf_static"), ["no transform from base_link to camera_depth_optical_frame"]),
    (_camera_moved, ["/tf_static", "0.100 m", "sim.kinect.mount"]),
    (_odom_back_in_time, ["/odom at 0.500 s", "out of order"]),
    (_wider_camera, ["/camera/depth/camera_info at 0.000 s", "not the scenario's Kinect"]),
    (_camera_info_k([0.0] * 9), ["/camera/depth/camera_info at 0.000 s", "no pinhole camera"]),
    (_camera_info_k([146.0, 0, 160.0, 0, 145.0, 59.5, 0, 0, 1]), ["no pinhole camera"]),
    (_odometry_stops, ["/odom at 1.600 s", "stale_after = 0.5 s", "the last at 1.000 s"]),
    (_without("/odom"), ["/odom", "no such topic"]),
], ids=["camera-turned", "camera-turned-a-little", "encoding", "no-tf", "camera-moved",
        "out-of-order", "camera-info", "uncalibrated", "principal-point-outside", "stale-odometry",
        "missing-topic"])  # fmt: skip
def test_a_bad_bag_is_a_located_error_with_exit_2(scenario1_run, tmp_path, change, says):
    bag = _broken(scenario1_run.bag, tmp_path, change)
    done = invoke("replay", bag, "--scenario", SCENARIO1, "--out", tmp_path / "out")
    assert done.exit_code == 2, done.output
    assert str(bag) in done.output and "Traceback" not in done.output
    for text in says:
        assert text in done.output


def test_what_was_replayed_before_a_bad_message_is_kept(scenario1_run, tmp_path):
    bag = _broken(scenario1_run.bag, tmp_path, _odometry_stops)
    assert invoke("replay", bag, "--scenario", SCENARIO1, "--out", tmp_path / "out").exit_code == 2
    metrics = json.loads((tmp_path / "out" / "metrics.json").read_text())
    assert metrics["success"] is False and metrics["reason"].startswith("error: BagError")
    assert metrics["sim_time"] == pytest.approx(1.5)
    with (tmp_path / "out" / "commands.csv").open() as file:
        assert len(list(csv.DictReader(file))) == 16


def test_a_truncated_bag_is_an_error_not_a_traceback(scenario1_run, tmp_path):
    bag = tmp_path / "cut"
    shutil.copytree(scenario1_run.bag, bag)
    (storage,) = bag.glob("*.mcap")
    storage.write_bytes(storage.read_bytes()[: storage.stat().st_size // 3])
    done = invoke("replay", bag, "--scenario", SCENARIO1, "--out", tmp_path / "out")
    assert done.exit_code == 2, done.output
    assert str(bag) in done.output and "cannot" in done.output and "Traceback" not in done.output


def test_a_topic_map_with_a_bad_key_is_a_located_error(scenario1_run, tmp_path):
    topics = tmp_path / "topics.yaml"
    topics.write_text("odom: /odom\nfames: {base: chassis}\nstale_after: 0\n")
    done = invoke("replay", scenario1_run.bag, "--scenario", SCENARIO1, "--topics", topics)
    assert done.exit_code == 2
    assert f"{topics}:2:1" in done.output and f"{topics}:3:14" in done.output


def test_a_bag_that_ends_before_the_mission_ends_says_so(scenario1_run, tmp_path):
    bag = _broken(scenario1_run.bag, tmp_path, same, until=2 * SECOND)
    result, _ = replay_bag(load_scenario(SCENARIO1), bag, tmp_path / "out")
    assert not result.success and result.reason == "end of data: the bag ends at 2.000 s"
    assert len(result.time) == 21


def test_a_camera_with_its_own_principal_point_is_projected_with_it(scenario1_run, tmp_path):
    def off_centre(topic, kind, logged, message):
        if topic == "/camera/depth/camera_info":
            message.k = message.k + np.array([0, 0, 6.5, 0, 0, -3.0, 0, 0, 0])
        return [(topic, kind, logged, message)]

    clouds = [played(_broken(scenario1_run.bag, tmp_path, change, until=SECOND), 0)[0][0].readings.cloud
              for change in (same, off_centre)]  # fmt: skip
    shift = clouds[0][:, 0] / clouds[0][:, 2] - clouds[1][:, 0] / clouds[1][:, 2]
    fx = (160 / 2) / math.tan(math.radians(57.0) / 2)
    assert len(clouds[0]) == len(clouds[1]) and np.allclose(shift, 6.5 / fx, atol=1e-6)


def test_a_missing_frame_leaves_an_empty_cloud_stamped_with_the_last_frame_on_the_bags_clock(
        scenario1_run, tmp_path):  # fmt: skip
    later = 1_700_000_000 * SECOND  # a wall-clock bag

    def odd_frames_lost(topic, kind, logged, message):
        if topic == "/camera/depth/image_raw" and (logged // 100_000_000) % 2:
            return []
        for stamped in [message] + list(getattr(message, "transforms", [])):
            if hasattr(stamped, "header"):
                stamped.header.stamp.sec += later // SECOND
        return [(topic, kind, logged + later, message)]

    bag = _broken(scenario1_run.bag, tmp_path, odd_frames_lost, until=SECOND)
    frames, _ = played(bag, 4)
    readings = [f.readings for f in frames]
    assert [r.time for r in readings] == [0.0, 0.1, 0.2, 0.3, 0.4]
    assert [r.cloud_time for r in readings] == [None, 0.0, None, 0.2, None]
    assert [len(r.cloud) > 0 for r in readings] == [True, False, True, False, True]
    assert [r.depth is None for r in readings] == [False, True, False, True, False]
    assert readings[1].cloud_age == pytest.approx(0.1)


def test_a_sonar_that_stops_hearing_reads_no_echo_after_stale_after(scenario1_run, tmp_path):
    def front_stops(topic, kind, logged, message):
        return [] if topic == "/sonar/front" and logged > SECOND else [(topic, kind, logged, message)]

    bag = _broken(scenario1_run.bag, tmp_path, front_stops)
    frames, plant = played(bag, 20, TopicMap(stale_after=0.25))
    front = [f.readings.sonar[plant.sonar_names.index("front")] for f in frames]
    assert not math.isnan(front[10]) and front[10] == front[11] == front[12]  # held, not yet stale
    assert np.isnan(front[13:]).all()


def test_a_range_outside_its_own_limits_or_infinite_is_no_echo(scenario1_run, tmp_path):
    def front_out_of_limits(topic, kind, logged, message):
        if topic == "/sonar/front":
            message.range = {0: message.max_range + 1.0, 1: -math.inf}.get(logged // 100_000_000,
                                                                           message.range)  # fmt: skip
        return [(topic, kind, logged, message)]

    bag = _broken(scenario1_run.bag, tmp_path, front_out_of_limits, until=SECOND)
    frames, plant = played(bag, 2)
    front = [f.readings.sonar[plant.sonar_names.index("front")] for f in frames]
    assert math.isnan(front[0]) and math.isnan(front[1]) and not math.isnan(front[2])


def test_store_has_every_type_the_bags_use():
    from ateks.ros import bag_out

    topics = [value for value in vars(bag_out).values() if isinstance(value, bag_out.Topic)]
    assert topics and all(topic.type in STORE.types for topic in topics)
