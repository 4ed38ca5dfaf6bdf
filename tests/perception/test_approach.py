"""Sonar echoes that come at the chair faster than its own motion explains."""

import math

import numpy as np
import pytest

from ateks.geometry import Pose2D
from ateks.perception.approach import ApproachParams, SonarApproach
from ateks.sim.sonar import SonarSpec

MOUNTS = SonarSpec().mount_array()
FRONT, LEFT = 0, 3  # the front sonar looks straight ahead, the left one at 90 degrees
NOTHING = np.zeros((0, 2))
ORIGIN = Pose2D()


def heard(approach: SonarApproach, echoes: list[float], sonar: int = FRONT, v: float = 0.0, w: float = 0.0,
          mapped: np.ndarray = NOTHING, pose: Pose2D = ORIGIN) -> list[bool]:  # fmt: skip
    """Whether ``sonar`` hears something coming at each of ``echoes`` (one reading per 0.1 s)."""
    said = []
    for k, echo in enumerate(echoes):
        ranges = np.full(len(MOUNTS), np.nan)
        ranges[sonar] = echo
        said.append(bool(approach.update(0.1 * k, pose, ranges, v, w, mapped)[sonar]))
    return said


def test_an_echo_closing_at_walking_pace_on_a_standing_chair_comes_at_it_from_the_second_interval():
    assert heard(SonarApproach(MOUNTS, 20.0), [1.5, 1.38, 1.26, 1.14]) == [False, False, True, True]


def test_the_chairs_own_speed_explains_an_echo_closing_that_fast_and_no_faster():
    """Rolling at 0.5 m/s at a wall ahead, the echo closes at 0.5 m/s: nothing comes. Someone
    walking at it at 0.6 m/s closes at 1.1 m/s, beyond 0.5 + ``approach_speed``."""
    assert heard(SonarApproach(MOUNTS, 20.0), [1.8, 1.75, 1.7, 1.65, 1.6], v=0.5) == [False] * 5
    assert heard(SonarApproach(MOUNTS, 20.0), [1.8, 1.69, 1.58, 1.47], v=0.5)[-1]
    assert not heard(SonarApproach(MOUNTS, 20.0), [1.8, 1.71, 1.62, 1.53], v=0.5)[-1]  # 0.9 m/s


def test_turning_explains_closing_by_the_turn_rate_times_the_echos_distance_from_the_centre():
    """The left sonar sits 0.44 m from the centre: turning at 0.5 rad/s, an echo 1 m off may
    close at 0.72 m/s, and only beyond 1.22 m/s does something come."""
    assert not any(heard(SonarApproach(MOUNTS, 20.0), [1.2, 1.1, 1.0, 0.9], sonar=LEFT, w=0.5))
    assert heard(SonarApproach(MOUNTS, 20.0), [1.2, 1.07, 0.94, 0.81], sonar=LEFT, w=0.5)[-1]
    assert math.hypot(*MOUNTS[LEFT, :2]) == pytest.approx(0.44, abs=0.01)


def test_a_range_that_drops_faster_than_anyone_walks_or_is_lost_starts_the_count_again():
    """A jamb entering the cone drops the range by a metre at once; a lost echo is no reading:
    after either, two more intervals of steady closing are needed."""
    assert heard(SonarApproach(MOUNTS, 20.0), [2.0, 1.4, 0.9, 0.78, 0.66]) == [False, False, False, False, True]
    assert heard(SonarApproach(MOUNTS, 20.0), [1.5, 1.38, math.nan, 1.14, 1.02, 0.9]) == \
        [False, False, False, False, False, True]  # fmt: skip


def test_nothing_comes_from_beyond_reach():
    far = ApproachParams().reach + 0.5
    assert not any(heard(SonarApproach(MOUNTS, 20.0), [far, far - 0.12, far - 0.24, far - 0.36]))


def test_an_echo_near_a_plan_wall_or_a_kinect_map_cell_is_that_and_the_band_widens_with_range():
    """Beside a slanted wall a side sonar hears the echo close faster than the chair rolls: the
    wall, known to the plan, is not someone coming; nor is a cell of the Kinect map. At 1.2 m a
    10 degree half cone spreads 0.21 m beyond the 0.25 m band."""
    closing = [1.6, 1.45, 1.3, 1.2]  # the left sonar's echo lies at (0.3, 0.325 + range)
    echo = np.array([0.3, 0.325 + 1.2])
    wall = np.array([[-1.0, echo[1] + 0.4, 1.0, echo[1] + 0.4]])
    assert not heard(SonarApproach(MOUNTS, 20.0, walls=wall), closing, sonar=LEFT)[-1]
    assert not heard(SonarApproach(MOUNTS, 20.0), closing, sonar=LEFT, mapped=np.array([echo + (0.0, 0.4)]))[-1]
    assert heard(SonarApproach(MOUNTS, 20.0), closing, sonar=LEFT, mapped=np.array([echo + (0.0, 0.5)]))[-1]
    moved = Pose2D(5.0, 2.0, math.pi / 2)  # the plan's walls are world frame
    world_wall = np.concatenate((moved.to_parent(wall[:, :2]), moved.to_parent(wall[:, 2:])), axis=1)
    assert not heard(SonarApproach(MOUNTS, 20.0, walls=world_wall), closing, sonar=LEFT, pose=moved)[-1]
    assert heard(SonarApproach(MOUNTS, 20.0, walls=world_wall), closing, sonar=LEFT)[-1]


def test_a_ring_of_the_wrong_size_is_an_error():
    with pytest.raises(ValueError, match="expected 10 sonar ranges"):
        SonarApproach(MOUNTS, 20.0).update(0.0, Pose2D(), np.zeros(3), 0.0, 0.0, NOTHING)
