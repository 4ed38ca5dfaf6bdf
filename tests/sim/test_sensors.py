import math

import numpy as np
import pytest

from ateks.geometry import Pose2D
from ateks.sim import KinectSpec, SimSpec, Simulation, SonarRing, SonarSpec, compile_obstacles
from ateks.sim.kinect import Kinect, depth_points, depth_sigma, kinect_intrinsics, pixel_rays
from ateks.sim.positioning import PositioningSpec
from tests.conftest import world_of

WALL_X = 3.0
WALL = {"points": [[WALL_X, -6], [WALL_X, 6]], "thickness": 0.1}
WALL_FACE = WALL_X - 0.05


def render(world, pose=None, **spec):
    kinect = Kinect(KinectSpec(**spec), compile_obstacles(world), np.random.default_rng(7))
    cloud = kinect.render(pose or Pose2D())
    robot = cloud.astype(np.float64) @ kinect.to_robot[:3, :3].T + kinect.to_robot[:3, 3]
    return kinect, cloud, robot


def test_cloud_is_float32_in_the_camera_frame_without_invalid_pixels():
    kinect, cloud, _ = render(world_of(walls=[WALL]))
    assert cloud.dtype == np.float32 and cloud.ndim == 2 and cloud.shape[1] == 3
    assert np.isfinite(cloud).all()
    assert (cloud[:, 2] >= 0.8).all() and (cloud[:, 2] <= 4.0).all()
    assert len(cloud) == 640 * 480  # the wall fills the whole image
    _, open_floor, _ = render(world_of())
    assert 0 < len(open_floor) < 640 * 480 * 0.6  # pixels that see nothing in range are dropped


def test_the_depth_image_is_float32_and_gives_the_cloud_bit_for_bit():
    """What a 32FC1 image carries is all a frame's cloud is made of: a bag replays it exactly."""
    spec = KinectSpec(width=160, height=120)
    world = world_of(walls=[{"points": [[1.5, -6], [1.5, 6]], "thickness": 0.1}],
                     boxes=[{"center": [1.2, 0.3], "size": [0.3, 0.3], "z": [0.0, 0.5]}])
    kinect = Kinect(spec, compile_obstacles(world), np.random.default_rng(3))
    depth, cloud = kinect.capture(Pose2D(0.2, 0.0, 0.1))
    assert depth.dtype == np.float32 and depth.shape == (120, 160)
    inside = (depth >= spec.min_range) & (depth <= spec.max_range)
    assert inside.sum() == len(cloud) and (~inside).any()  # the floor close in: too near
    again = depth_points(depth.copy(), pixel_rays(160, 120, *kinect_intrinsics(spec)),
                         spec.min_range, spec.max_range)  # fmt: skip
    assert again.tobytes() == cloud.tobytes()


def test_sonar_readings_are_float32_values_as_a_range_message_carries_them():
    ring = SonarRing(SonarSpec(noise_sigma=0.013), compile_obstacles(world_of(walls=[WALL])),
                     np.random.default_rng(2))  # fmt: skip
    ranges = np.concatenate([ring.scan(Pose2D(0.0, y, 0.3 * y)) for y in np.linspace(-2, 2, 9)])
    heard = ranges[np.isfinite(ranges)]
    assert heard.size > 9 and np.array_equal(heard.astype(np.float32).astype(float), heard)


def test_flat_wall_depth_is_exact_without_noise():
    _, _, robot = render(world_of(walls=[WALL]), noise=False, quantization=False)
    wall = robot[robot[:, 2] > 0.02]
    assert len(wall) > 50_000
    np.testing.assert_allclose(wall[:, 0], WALL_FACE, atol=1e-5)


def test_flat_wall_depth_error_follows_the_noise_model():
    kinect, cloud, robot = render(world_of(walls=[WALL]))
    on_wall = robot[:, 2] > 0.05
    depth = cloud[on_wall, 2].astype(np.float64)
    camera_x = kinect.spec.mount.x
    true_depth = depth * (WALL_FACE - camera_x) / (robot[on_wall, 0] - camera_x)
    error = depth - true_depth
    sigma = depth_sigma(true_depth)
    step = kinect.spec.disparity_step * true_depth**2
    assert np.all(np.abs(error) <= 3.5 * sigma + step)
    assert abs(np.mean(error / sigma)) < 0.1
    assert 0.8 < np.std(error / sigma) < 1.6  # unit noise, widened by quantisation


def test_table_top_is_seen_at_its_height_and_not_below_it():
    table = {"center": [2.2, 0.0], "size": [1.0, 1.2], "top": [0.70, 0.75], "leg_size": 0.05}
    _, _, robot = render(world_of(tables=[table]), noise=False, quantization=False)
    under = (np.abs(robot[:, 0] - 2.2) < 0.5 - 0.09) & (np.abs(robot[:, 1]) < 0.6 - 0.09)
    heights = robot[under, 2]
    assert np.sum(np.abs(heights - 0.75) < 1e-6) > 1000  # the top surface itself
    assert not np.any((heights > 0.02) & (heights < 0.70 - 1e-6))  # nothing below the top
    front_face = (np.abs(robot[:, 0] - 1.7) < 1e-4) & (np.abs(robot[:, 1]) < 0.5)
    face_heights = robot[front_face & (robot[:, 2] > 0.02), 2]  # the floor below is not the face
    assert len(face_heights) > 100
    assert face_heights.min() >= 0.70 - 1e-6 and face_heights.max() <= 0.75 + 1e-6
    assert face_heights.min() < 0.71 and face_heights.max() > 0.74  # the face's whole thickness


def test_floor_is_not_seen_inside_the_blind_zone():
    kinect, _, robot = render(world_of(), noise=False, quantization=False)
    floor = robot[np.abs(robot[:, 2]) < 1e-6]
    assert len(floor) > 10_000
    mount = kinect.spec.mount
    blind = mount.z / math.tan(mount.tilt + math.radians(kinect.spec.vfov_deg) / 2)
    distance = np.hypot(floor[:, 0] - mount.x, floor[:, 1])
    assert blind == pytest.approx(1.35, abs=0.05)
    assert distance.min() >= blind * 0.99
    assert distance.min() <= blind * 1.05


def test_glass_is_invisible_to_the_kinect_but_not_to_sonar():
    glass = {"points": [[1.8, -3], [1.8, 3]]}
    world = world_of(walls=[WALL], glass=[glass])
    _, _, robot = render(world, noise=False, quantization=False)
    raised = robot[robot[:, 2] > 0.02]
    assert np.allclose(raised[:, 0], WALL_FACE, atol=1e-5)
    ring = SonarRing(SonarSpec(), compile_obstacles(world), np.random.default_rng(0))
    front = ring.scan(Pose2D())[0]
    assert front == pytest.approx(1.8 - 0.01 - 0.55, abs=0.011)


def test_sonar_reads_a_wall_at_one_metre():
    world = world_of(walls=[{"points": [[1.55 + 0.05, -3], [1.55 + 0.05, 3]], "thickness": 0.1}])
    ring = SonarRing(SonarSpec(), compile_obstacles(world), np.random.default_rng(0))
    reading = ring.scan(Pose2D())[0]  # the front sonar sits 0.55 m ahead of the centre
    assert reading == pytest.approx(1.00, abs=0.01)


def test_sonar_in_a_closed_room_never_reads_nan():
    room = {"points": [[-2, -2], [3, -2], [3, 2], [-2, 2], [-2, -2]]}
    ring = SonarRing(
        SonarSpec(), compile_obstacles(world_of(walls=[room])), np.random.default_rng(0)
    )
    for theta in np.linspace(-math.pi, math.pi, 13):
        readings = ring.scan(Pose2D(0.3, -0.2, theta))
        assert not np.isnan(readings).any()
        assert np.all(readings <= 5.0)


def test_sonar_hears_table_legs_not_the_top_and_nothing_is_nan_beyond_range():
    table = {"center": [2.0, 0.0], "size": [0.6, 1.0], "leg_size": 0.06, "leg_inset": 0.0}
    ring = SonarRing(
        SonarSpec(), compile_obstacles(world_of(tables=[table])), np.random.default_rng(0)
    )
    readings = ring.scan(Pose2D(0.0, 0.47, 0.0))  # the front sonar faces the legs at y = 0.47
    assert readings[0] == pytest.approx(2.0 - 0.3 - 0.55, abs=0.011)
    readings = ring.scan(Pose2D(0.0, 0.0, 0.0))  # between the legs, under the top
    assert np.isnan(readings[0])


def test_sonar_faults_are_opt_in():
    world = world_of(walls=[{"points": [[-6, 1.0], [6, 1.0]]}])
    obstacles = compile_obstacles(world)
    dead = SonarRing(SonarSpec(dropout_probability=1.0), obstacles, np.random.default_rng(0))
    assert np.isnan(dead.scan(Pose2D())).all()
    clean = SonarRing(SonarSpec(), obstacles, np.random.default_rng(0))
    grazing = SonarRing(SonarSpec(specular_limit_deg=30), obstacles, np.random.default_rng(0))
    front_left = 1  # faces 35 degrees to the left: it meets the wall at 55 degrees incidence
    assert np.isfinite(clean.scan(Pose2D())[front_left])
    assert np.isnan(grazing.scan(Pose2D())[front_left])
    assert np.isfinite(grazing.scan(Pose2D())[3])  # the left sonar meets it head-on


def test_same_seed_same_readings_and_trajectory():
    world = world_of(walls=[WALL], cylinders=[{"center": [2.0, 0.8], "radius": 0.3}])
    spec = SimSpec(sonar=SonarSpec(noise_sigma=0.01, dropout_probability=0.1))

    def run(seed):
        sim = Simulation(world, spec, seed=seed)
        frames = [sim.reset(Pose2D())] + [sim.step(0.3, 0.1) for _ in range(5)]
        return frames

    first, second, other = run(3), run(3), run(4)
    for a, b in zip(first, second, strict=True):
        assert np.array_equal(a.cloud, b.cloud)
        assert np.array_equal(a.sonar, b.sonar, equal_nan=True)
        assert a.pose_estimate == b.pose_estimate and a.true_pose == b.true_pose
    assert not np.array_equal(first[-1].cloud, other[-1].cloud)


def test_positioning_is_noisy_and_held_between_fixes():
    spec = SimSpec(positioning=PositioningSpec(rate_hz=2.0))  # one fix per five 10 Hz ticks
    sim = Simulation(world_of(), spec, seed=1)
    frames = [sim.reset(Pose2D(1.0, 1.0, 0.0))] + [sim.step(0.2, 0.0) for _ in range(10)]
    assert frames[0].pose_estimate != frames[0].true_pose
    assert frames[0].pose_estimate.distance_to(1.0, 1.0) < 0.1
    estimates = [f.pose_estimate for f in frames]
    assert estimates[0] == estimates[4] and estimates[5] == estimates[9]  # held while moving
    assert estimates[4] != estimates[5] and estimates[9] != estimates[10]  # a new fix every 0.5 s
    assert frames[4].true_pose != frames[0].true_pose
