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
