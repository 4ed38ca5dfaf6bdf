import math

import numpy as np
import pytest

from ateks.geometry import Pose2D
from ateks.sim import ChairSpec, PhysicsWorld, compile_obstacles
from tests.conftest import world_of

EMPTY = compile_obstacles(world_of())


def drive(physics, v, w, seconds):
    trace = []
    for _ in range(round(seconds / physics.dt)):
        physics.step(v, w)
        trace.append(physics.body_velocity())
    return np.array(trace)


def test_reaches_commanded_speed_with_bounded_overshoot_and_stops():
    physics = PhysicsWorld(EMPTY, ChairSpec())
    physics.set_pose(Pose2D())
    forward = drive(physics, 0.5, 0.0, 5.0)[:, 0]
    assert forward[-1] == pytest.approx(0.5, abs=0.01)
    assert forward.max() <= 0.5 * 1.15  # at most 15 % overshoot
    assert np.argmax(forward >= 0.45) * physics.dt < 1.5  # within 1.5 s of the command
    stopping = drive(physics, 0.0, 0.0, 3.0)[:, 0]
    assert abs(stopping[-1]) < 0.005
    assert stopping.min() > -0.05  # it does not roll back


def test_measured_velocity_lags_the_command():
    physics = PhysicsWorld(EMPTY, ChairSpec())
    physics.set_pose(Pose2D())
    forward = drive(physics, 0.5, 0.0, 0.5)[:, 0]
    assert 0.0 < forward[-1] < 0.5 * 0.8  # still accelerating half a second in


def test_turns_in_place_at_the_commanded_rate():
    physics = PhysicsWorld(EMPTY, ChairSpec())
    physics.set_pose(Pose2D(1.0, 1.0, 0.0))
    yaw_rate = drive(physics, 0.0, 0.4, 4.0)[:, 2]
    assert yaw_rate[-1] == pytest.approx(0.4, abs=0.01)
    assert physics.pose.distance_to(1.0, 1.0) < 0.01


def test_driving_into_a_wall_does_not_tunnel():
    world = world_of(walls=[{"name": "target", "points": [[3, -3], [3, 3]], "thickness": 0.1}])
    physics = PhysicsWorld(compile_obstacles(world), ChairSpec())
    physics.set_pose(Pose2D(1.0, 0.0, 0.0))
    drive(physics, 0.5, 0.0, 5.0)
    chair_front = physics.pose.x + ChairSpec().length / 2
    wall_face = 3.0 - 0.05
    assert chair_front - wall_face < 0.01  # less than 1 cm into the wall
    assert physics.max_penetration < 0.01
    assert physics.contacts and physics.contacts[0].obstacle == "wall 'target'"
    first = physics.contacts[0]
    assert first.x == pytest.approx(wall_face, abs=0.02)
    assert first.time == pytest.approx(0.0 + (wall_face - 1.55) / 0.5 + 0.4, abs=0.6)


def test_obstacles_above_the_chair_do_not_collide():
    world = world_of(boxes=[{"center": [2.5, 0], "size": [0.5, 2], "z": [1.5, 2.0]}])
    physics = PhysicsWorld(compile_obstacles(world), ChairSpec())
    physics.set_pose(Pose2D(1.0, 0.0, 0.0))
    drive(physics, 0.5, 0.0, 6.0)
    assert physics.pose.x > 3.0 and not physics.contacts


def test_spec_moment_is_that_of_a_box():
    spec = ChairSpec(mass=120.0, length=1.2, width=0.6)
    assert spec.moment == pytest.approx(120.0 * (1.44 + 0.36) / 12)
    assert math.isfinite(spec.moment)
