"""The manoeuvre follower: runs in order, and a chair driven by its commands stays on the way."""

import math

import numpy as np

from ateks.geometry import Pose2D
from ateks.navigation.lattice import FORWARD, REVERSE, TURN, Manoeuvre
from ateks.navigation.tracking import ManoeuvreTracker, runs_of


def straight(points, heading, kind):
    return [(x, y, heading, kind) for x, y in points]


def manoeuvre_of(states) -> Manoeuvre:
    array = np.array(states, dtype=float)
    return Manoeuvre(array[:, :3], array[:, 3].astype(int))


def back_turn_forward() -> Manoeuvre:
    """Back 1 m along -x while facing +x, turn to +y on the spot, drive 1.5 m up."""
    back = straight([(-0.1 * i, 0.0) for i in range(11)], 0.0, REVERSE)
    back[0] = (0.0, 0.0, 0.0, FORWARD)  # the start
    turn = [(-1.0, 0.0, k * math.pi / 8, TURN) for k in (1, 2, 3, 4)]
    up = straight([(-1.0, 0.1 * i) for i in range(1, 16)], math.pi / 2, FORWARD)
    return manoeuvre_of(back + turn + up)


def off_path(points: np.ndarray, here) -> float:
    """Distance from ``here`` to the polyline through ``points``."""
    a, b = points[:-1], points[1:]
    ab = b - a
    t = np.clip(((np.asarray(here) - a) * ab).sum(axis=1) / np.maximum((ab * ab).sum(axis=1), 1e-12), 0, 1)
    return float(np.hypot(*(a + t[:, None] * ab - here).T).min())


def test_runs_cut_where_the_move_changes_and_start_where_the_last_ended():
    runs = runs_of(back_turn_forward())
    assert [run.sign for run in runs] == [-1, 0, 1]
    assert np.allclose(runs[1].poses[0, :2], runs[0].poses[-1, :2])
    assert math.isclose(runs[1].poses[-1, 2], math.pi / 2)
    assert np.allclose(runs[2].poses[0, :2], (-1.0, 0.0))


def test_a_unicycle_driven_by_the_tracker_backs_turns_and_ends_on_the_way():
    manoeuvre = back_turn_forward()
    tracker = ManoeuvreTracker(manoeuvre)
    x, y, theta, dt = 0.0, 0.0, 0.0, 0.05
    speeds = []
    for _ in range(2000):
        if tracker.done:
            break
        v, w = tracker.command(Pose2D(x, y, theta))
        speeds.append(v)
        x, y, theta = x + v * math.cos(theta) * dt, y + v * math.sin(theta) * dt, theta + w * dt
        assert off_path(manoeuvre.poses[:, :2], (x, y)) < 0.03
    assert tracker.done
    assert min(speeds) < 0 < max(speeds)
    assert math.dist((x, y), (-1.0, 1.5)) < 0.06
    assert abs(theta - math.pi / 2) < math.radians(8)


def test_a_chair_turned_far_off_its_run_stops_and_stays_stopped_until_planned_again():
    tracker = ManoeuvreTracker(back_turn_forward())
    assert tracker.command(Pose2D(0.0, 0.0, 0.0))[0] < 0  # backing along its first run
    assert tracker.command(Pose2D(-0.3, 0.0, math.radians(50))) == (0.0, 0.0)
    assert tracker.lost
    assert tracker.command(Pose2D(-0.3, 0.0, 0.0)) == (0.0, 0.0)  # back on the heading: still stopped
