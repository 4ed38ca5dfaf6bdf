"""The hand-over metric reports the speed lost at each state change, as the paper's Fig. 10 and 13
claim none is lost: a drop by half, or a Turn that stops the chair, is a loss."""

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


@pytest.mark.parametrize(("after", "kept"), [
    ([0.5] * 15, True),
    ([0.47] * 15, True),  # a 6 % dip
    ([0.25] * 15, False),  # down by half
    ([0.5] * 5 + [0.3] * 10, False),  # down within the second after
    ([0.5] * 11 + [0.0] * 4, True),  # a stop more than a second later is the behavior's own
])  # fmt: skip
def test_a_hand_over_keeps_speed_only_within_ten_percent(after, kept):
    [transition] = moving_transitions(hand_over(after), LEAVES)
    assert (transition.source, transition.target) == ("follow_corridor", "doorway_passing")
    assert transition.v_before == pytest.approx(0.5)
    assert transition.kept_speed is kept


def test_a_turn_that_stops_the_chair_is_a_lost_hand_over():
    speeds = [0.5] * 20 + [0.0] * 20
    result = run_of(speeds, [("follow_corridor", 0.0, 2.0), ("turn", 2.0, 4.0)])
    [transition] = moving_transitions(result, LEAVES)
    assert transition.target == "turn" and not transition.kept_speed


def test_hand_overs_from_standstill_or_outside_the_mission_are_not_counted():
    standing = run_of([0.0] * 20 + [0.5] * 10, [("turn", 0.0, 2.0), ("follow_corridor", 2.0, 3.0)])
    assert moving_transitions(standing, LEAVES) == []
    outside = run_of([0.5] * 30, [("watching", 0.0, 2.0), ("follow_corridor", 2.0, 3.0)])
    assert moving_transitions(outside, LEAVES) == []


def test_the_shipped_charts_mission_leaves_leave_the_safety_and_user_regions_out():
    """A region with only a failure final (safety, user) does not end a mission: its states
    are not hand-overs of the mission (the first one used to read 'watching' -> 'door_approach')."""
    from ateks.chart.loader import load_chart
    from ateks.record.metrics import mission_leaves
    from ateks.resources import REPO_ROOT

    paper = mission_leaves(load_chart(REPO_ROOT / "statecharts" / "ateks.yaml"))
    assert {"approach", "door_pass", "follow_corridor", "turn"} <= paper
    assert not paper & {"watching", "avoiding", "escaping"}
    user = mission_leaves(load_chart(REPO_ROOT / "statecharts" / "ateks_user.yaml"))
    assert "paused" in user and not user & {"riding", "stopped", "watching"}
