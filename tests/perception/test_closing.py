"""Someone closing in beside the Kinect's view, heard by the sonar ring alone."""

import math

import numpy as np

from ateks.geometry import Pose2D
from ateks.perception.closing import ClosingEchoes, ClosingParams
from ateks.sim.sonar import SonarSpec

MOUNTS = SonarSpec().mount_array()
LEFT = [m.name for m in SonarSpec().mounts].index("left")
DT = 0.1


def ranges_with(sonar: int, value: float) -> np.ndarray:
    ranges = np.full(len(MOUNTS), np.nan)
    ranges[sonar] = value
    return ranges


def heard(watch: ClosingEchoes, poses, left_ranges):
    return [watch.update(k * DT, pose, ranges_with(LEFT, r), MOUNTS)
            for k, (pose, r) in enumerate(zip(poses, left_ranges, strict=True))]  # fmt: skip


def test_an_echo_that_comes_at_a_standing_chair_at_walking_pace_is_someone_from_the_third_tick():
    watch = ClosingEchoes()
    found = heard(watch, [Pose2D()] * 5, [1.4 - 0.11 * k for k in range(5)])
    assert [len(f) for f in found] == [0, 0, 0, 1, 1]
    someone = found[3][0]
    mount = MOUNTS[LEFT]
    assert someone.moving and someone.walked and someone.heard
    # the echo's point, pushed a person's radius back along the axis
    assert abs(math.hypot(someone.x - mount[0], someone.y - mount[1]) - (1.4 - 0.33 + 0.25)) < 1e-9
    assert someone.vy < -1.0 and abs(someone.vx) < 1e-9  # down the left sonar's axis, at the chair


def test_the_chairs_own_motion_toward_a_box_is_no_one_closing_in():
    """The chair slides left at 1.1 m/s toward a box 1.4 m beside it: the echo closes in as fast
    as someone walking would, but where the last echo lies from the sonar now is where it is."""
    poses = [Pose2D(0.0, 0.11 * k, 0.0) for k in range(6)]
    found = heard(ClosingEchoes(), poses, [1.4 - 0.11 * k for k in range(6)])
    assert all(f == () for f in found)


def test_an_echo_on_a_plan_wall_or_beyond_reach_or_too_fast_is_no_one():
    mount = MOUNTS[LEFT]
    wall_at = mount[1] + 1.4 - 0.33  # where the fourth echo lands, on the sonar's axis
    walls = np.array([[-5.0, wall_at, 5.0, wall_at]])
    closing = [1.4 - 0.11 * k for k in range(5)]
    assert heard(ClosingEchoes(walls=walls), [Pose2D()] * 5, closing)[-1] == ()
    far = [2.4 - 0.11 * k for k in range(5)]
    assert heard(ClosingEchoes(ClosingParams(reach=1.5)), [Pose2D()] * 5, far)[-1] == ()
    jumping = [1.4 - 0.3 * k for k in range(5)]  # 3 m/s: the echo jumped to something else
    assert heard(ClosingEchoes(), [Pose2D()] * 5, jumping)[-1] == ()


def test_someone_heard_closing_in_walks_on_for_the_hold_then_is_gone():
    watch = ClosingEchoes(ClosingParams(hold=0.35))
    found = heard(watch, [Pose2D()] * 9, [1.4 - 0.11 * k for k in range(4)] + [np.nan] * 5)
    assert [len(f) for f in found] == [0, 0, 0, 1, 1, 1, 1, 0, 0]
    last, later = found[3][0], found[6][0]
    assert abs(later.y - (last.y + last.vy * 0.3)) < 1e-9 and later.x == last.x


def test_the_edge_of_a_side_sonars_cone_meeting_a_wall_ever_nearer_is_the_wall_not_someone():
    """Driving at 0.25 m/s up to a wall across its way, the left sonar's cone edge (10 degrees
    off its axis) meets the wall ever nearer, 1.4 m/s nearer along the axis: that is no one
    while the plan has the wall, and would seem someone without it."""
    mount = MOUNTS[LEFT]
    wall_x = mount[0] + 0.25
    poses = [Pose2D(0.025 * k, 0.0, 0.0) for k in range(5)]
    ranges = [(wall_x - mount[0] - 0.025 * k) / math.sin(math.radians(10)) for k in range(5)]
    walls = np.array([[wall_x, -5.0, wall_x, 5.0]])
    assert heard(ClosingEchoes(walls=walls), poses, ranges)[-1] == ()
    assert len(heard(ClosingEchoes(), poses, ranges)[-1]) == 1


def test_someone_walking_at_the_chair_in_front_of_a_wall_is_heard():
    """A wall 1.6 m beside the left sonar, someone closing in from 1.4 m: nearer than the wall."""
    mount = MOUNTS[LEFT]
    walls = np.array([[-5.0, mount[1] + 1.6, 5.0, mount[1] + 1.6]])
    found = heard(ClosingEchoes(walls=walls), [Pose2D()] * 5, [1.4 - 0.11 * k for k in range(5)])
    assert len(found[-1]) == 1
