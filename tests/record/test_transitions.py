"""The hand-over metric reports the speed kept at each state change (the paper's Fig. 10 and 13
claim none is lost): the lowest commanded speed in the half second after over the speed before."""

import numpy as np
import pytest

from ateks.record.metrics import moving_transitions
from ateks.runner import RunResult, StateInterval

DT = 0.1


def run_of(speeds: list[float], states: list[tuple[str, float, float]]) -> RunResult:
    ticks = len(speeds)
    time = np.arange(ticks) * DT
    command = np.column_stack((speeds, np.zeros(ticks)))
    intervals = [StateInterval(name, start, end) for name, start, end in states]
    return RunResult(True, "", time, np.zeros((ticks, 3)), np.zeros((ticks, 3)), command, command,
                     [None] * ticks, [], intervals, [])  # fmt: skip


def hand_over(after: list[float]) -> RunResult:
    """follow_corridor at 0.5 m/s for 2 s, then ``after`` in the next state."""
    speeds = [0.5] * 20 + after
    end = len(speeds) * DT
    return run_of(speeds, [("follow_corridor", 0.0, 2.0), ("doorway_passing", 2.0, end)])


LEAVES = {"follow_corridor", "doorway_passing", "turn"}


@pytest.mark.parametrize(("after", "ratio", "stop"), [
    ([0.5] * 15, 1.0, False),
    ([0.47] * 15, 0.94, False),  # a 6 % dip
    ([0.25] * 15, 0.5, False),  # down by half
    ([0.5] * 3 + [0.3] * 12, 0.6, False),  # down within the half second after
    ([0.5] * 6 + [0.2] * 9 + [0.0] * 10, 1.0, True),  # stood still within 1 m: into a stop
    ([0.5] * 22 + [0.0] * 9, 1.0, False),  # a stop 1.1 m later is the state's own
    ([0.5] * 2 + [0.0] * 13, 0.0, True),  # stood still at once: a stop
])  # fmt: skip
def test_the_speed_ratio_is_the_lowest_speed_in_the_half_second_after_over_the_speed_before(
        after, ratio, stop):  # fmt: skip
    [transition] = moving_transitions(hand_over(after), LEAVES)
    assert (transition.source, transition.target) == ("follow_corridor", "doorway_passing")
    assert transition.v_before == pytest.approx(0.5)
    assert transition.speed_ratio == pytest.approx(ratio)
    assert transition.stop is stop
    assert transition.as_dict()["from"] == "follow_corridor" and transition.as_dict()["to"] == "doorway_passing"


def test_a_turn_that_stops_the_chair_loses_all_its_speed():
    speeds = [0.5] * 20 + [0.0] * 20
    result = run_of(speeds, [("follow_corridor", 0.0, 2.0), ("turn", 2.0, 4.0)])
    [transition] = moving_transitions(result, LEAVES)
    assert transition.target == "turn" and transition.speed_ratio == 0.0 and transition.stop


def test_hand_overs_from_standstill_or_outside_the_mission_are_not_counted():
    standing = run_of([0.0] * 20 + [0.5] * 10, [("turn", 0.0, 2.0), ("follow_corridor", 2.0, 3.0)])
    assert moving_transitions(standing, LEAVES) == []
    outside = run_of([0.5] * 30, [("watching", 0.0, 2.0), ("follow_corridor", 2.0, 3.0)])
    assert moving_transitions(outside, LEAVES) == []


def test_the_shipped_charts_mission_leaves_leave_the_safety_and_user_regions_out():
    """A region with only a failure final (safety, user) does not end a mission: its states
    are not hand-overs of the mission (the first one used to read 'watching' -> 'door_approach')."""
    from ateks.chart.loader import load_chart
    from ateks.files.resources import REPO_ROOT
    from ateks.record.metrics import mission_leaves

    paper = mission_leaves(load_chart(REPO_ROOT / "statecharts" / "ateks.yaml"))
    assert {"approach", "door_pass", "follow_corridor", "turn"} <= paper
    assert not paper & {"watching", "avoiding", "escaping"}
    user = mission_leaves(load_chart(REPO_ROOT / "statecharts" / "ateks_user.yaml"))
    assert "paused" in user and not user & {"riding", "stopped", "watching"}


def test_a_swing_of_w_is_a_crossing_beyond_the_band_and_counted_per_stretch_of_travel():
    from ateks.record.metrics import most_within, swing_places, w_swings

    travelled = np.arange(40) * 0.1
    w = np.where(travelled < 1.0, 0.02, np.where(travelled < 1.5, -0.02, 0.02))
    w[30:] = 0.005 * (-1) ** np.arange(10)  # noise inside the band: no swing
    assert swing_places(w, travelled) == pytest.approx([1.0, 1.5])
    assert w_swings(w) == 2
    assert most_within(np.array([1.0, 1.5, 4.0]), 2.0) == 2
    assert most_within(np.array([1.0, 3.5, 6.0]), 2.0) == 1
    assert most_within(np.array([]), 2.0) == 0
