"""The one clearance model: the footprint swept along a command, and sonar echoes as cones."""

import math

import numpy as np
import pytest

from ateks.perception import PerceptionParams, sonar_cone_points, swept_clearances

P = PerceptionParams()  # footprint 1.10 x 0.65 m


def test_driving_at_a_point_ahead_uses_up_the_gap():
    ahead = np.array([[1.55, 0.0]])  # 1.0 m in front of the chair's front
    straight, back = swept_clearances(ahead, [(0.5, 0.0), (-0.5, 0.0)], 1.0, P)
    assert straight == pytest.approx(0.5)
    # moving away, the least gap is at the first instant sampled (1/6 of the horizon)
    assert back == pytest.approx(1.0 + 0.5 / 6)


def test_turning_in_place_sweeps_the_corners_into_a_point_beside_the_chair():
    beside = np.array([[0.45, -0.45]])  # just outside the right side, near the front corner
    still, spin = swept_clearances(beside, [(0.0, 0.0), (0.0, -0.4)], 1.0, P)
    assert still == pytest.approx(0.125)
    assert spin < 0.01  # the front right corner swings through it (sampled at 6 instants)


def test_nothing_sensed_is_clear_for_every_command():
    assert np.isinf(swept_clearances(np.zeros((0, 2)), [(0.3, 0.1), (0.0, 0.0)], 1.0, P)).all()


def test_an_echo_spreads_across_its_cone_at_its_range():
    mounts = np.array([[0.3, 0.325, math.pi / 2], [0.55, 0.0, 0.0]])
    points = sonar_cone_points(np.array([0.5, np.nan]), mounts, cone_deg=20.0, spread=5)
    assert points.shape == (5, 2)  # the silent sonar adds nothing
    ranges = np.hypot(points[:, 0] - 0.3, points[:, 1] - 0.325)
    np.testing.assert_allclose(ranges, 0.5)
    bearings = np.degrees(np.arctan2(points[:, 1] - 0.325, points[:, 0] - 0.3))
    np.testing.assert_allclose(bearings, [80, 85, 90, 95, 100])
