"""Sonar echoes closing on the chair faster than its own motion explains (ateks.perception.closing)."""

import math

import numpy as np
import pytest

from ateks.perception.closing import SLACK, ClosingEchoes
from ateks.sim.sonar import SonarSpec

MOUNTS = SonarSpec().mount_array()
NAMES = [m.name for m in SonarSpec().mounts]


def scans(readings, v=0.0, w=0.0, period=0.1):
    """Closing speeds after each scan; ``readings`` are {sonar name: range} per scan."""
    echoes, out = ClosingEchoes(), []
    for k, reading in enumerate(readings):
        ranges = np.full(len(NAMES), np.nan)
        for name, value in reading.items():
            ranges[NAMES.index(name)] = value
        out.append(echoes.update(k * period, ranges, MOUNTS, v, w))
    return out


def test_an_echo_closing_on_a_standing_chair_closes_at_its_speed_after_three_readings():
    closing = scans([{"left": 2.0}, {"left": 1.9}, {"left": 1.8}, {"left": 1.65}])
    left = NAMES.index("left")
    assert closing[0][left] == closing[1][left] == 0.0  # two readings tell nothing yet
    assert closing[2][left] == pytest.approx(1.0)
    assert closing[3][left] == pytest.approx(1.0)  # the lesser of the two last intervals
    assert np.delete(closing[3], left).max() == 0.0


def test_what_the_chairs_own_motion_explains_does_not_close():
    """Driving at 0.5 m/s at a wall square ahead of the front sonar, its echo closes 0.05 m a
    reading; reversing away from it, it opens. Neither is anyone coming."""
    front = NAMES.index("front")
    toward = scans([{"front": 2.0}, {"front": 1.95}, {"front": 1.9}], v=0.5)
    away = scans([{"front": 2.0}, {"front": 2.05}, {"front": 2.1}], v=-0.5)
    assert toward[-1][front] == pytest.approx(0.0, abs=1e-9) and away[-1][front] == 0.0
    coming = scans([{"front": 2.0}, {"front": 1.85}, {"front": 1.7}], v=0.5)
    assert coming[-1][front] == pytest.approx(1.0)  # 1.5 m/s closing, 0.5 of it the chair's


def test_a_cone_sliding_across_a_surface_seen_obliquely_is_allowed_for_not_the_turn():
    """Driving at 0.5 m/s, a side sonar's cone slides 0.5 m/s across its axis: an echo closing
    at 0.8 m/s there may be a wall seen at up to 60 degrees; standing, it is someone. A turn's
    sweep is left to the caller, who knows what is static there (a turning chair is where
    someone walking at its side meets a corner)."""
    left = NAMES.index("left")
    readings = [{"left": 2.16}, {"left": 2.08}, {"left": 2.0}]
    assert scans(readings, v=0.5)[-1][left] == 0.0 and 0.5 * SLACK > 0.8
    assert scans(readings)[-1][left] == pytest.approx(0.8)
    x, y = MOUNTS[left, :2]  # turning at 0.5 rad/s the mount moves 0.5 x along its axis, 0.5 y across
    assert scans(readings, w=0.5)[-1][left] == pytest.approx(0.8 - 0.5 * x - 0.5 * y * SLACK)


@pytest.mark.parametrize("second", [1.5, math.nan])
def test_a_jump_or_a_missing_reading_is_no_one_coming(second):
    """0.5 m in a reading is another surface entering the cone, not someone walking; three
    steady readings after it are."""
    closing = scans([{"left": 2.0}, {"left": second}, {"left": 1.4}, {"left": 1.3}, {"left": 1.2}])
    left = NAMES.index("left")
    assert closing[2][left] == 0.0 and closing[4][left] == pytest.approx(1.0)


def test_time_going_back_starts_the_readings_afresh():
    echoes = ClosingEchoes()
    left = NAMES.index("left")
    for time, value in ((0.0, 2.0), (0.1, 1.9), (0.0, 1.8), (0.1, 1.7)):
        ranges = np.full(len(NAMES), np.nan)
        ranges[left] = value
        closing = echoes.update(time, ranges, MOUNTS, 0.0, 0.0)
    assert closing[left] == 0.0  # only two readings of the new run
