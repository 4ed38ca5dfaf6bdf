import math

import pytest

from ateks.geometry import Pose2D
from behaviors.parking import plan_maneuver


def test_straight_then_arc_lands_on_the_line_heading_along_it():
    line = Pose2D(0.0, 0.0, 0.0)  # park along the x axis, heading east
    start = Pose2D(-3.0, 2.0, -math.pi / 4)
    maneuver = plan_maneuver(start, line, radius=1.0, min_radius=0.5)
    assert maneuver is not None and maneuver.turn == 1.0 and maneuver.straight > 0
    end = maneuver.poses()[-1]
    assert end.y == pytest.approx(0.0, abs=0.02) and end.theta == pytest.approx(0.0, abs=1e-9)


def test_too_tight_or_facing_away_has_no_maneuver():
    line = Pose2D(0.0, 0.0, 0.0)
    assert plan_maneuver(Pose2D(0.0, 0.1, -math.pi / 2), line, 1.0, 0.5) is None  # needs r = 0.1
    assert plan_maneuver(Pose2D(0.0, 1.0, math.pi), line, 1.0, 0.5) is None  # facing away
    assert plan_maneuver(Pose2D(0.0, 0.5, 0.0), line, 1.0, 0.5) is None  # parallel but offset


def test_a_maneuvers_length_is_its_straight_run_plus_its_arc():
    from behaviors.parking import Maneuver

    line, start = Pose2D(0.0, 0.0, 1.0), Pose2D(0.0, -1.0, 1.5)  # 0.5 rad to turn
    assert Maneuver(line, start, 0.3, 2.0, -1.0).length == pytest.approx(0.3 + 2.0 * 0.5)


def test_within_three_degrees_and_five_centimetres_the_chair_is_already_on_the_line():
    line = Pose2D(0.0, 0.0, 0.0)
    on = plan_maneuver(Pose2D(-2.0, 0.01, math.radians(2.5)), line, 1.0, 0.5)
    assert on is not None and (on.straight, on.turn) == (0.0, 1.0)
    # 3.5 degrees off: a real (if tiny) maneuver, turning right back onto the line
    off = plan_maneuver(Pose2D(-2.0, -0.3, math.radians(3.5)), line, 1.0, 0.5)
    assert off is not None and off.turn == -1.0 and off.straight > 0
    assert plan_maneuver(Pose2D(-2.0, 0.1, math.radians(2.5)), line, 1.0, 0.5) is None  # 10 cm off
