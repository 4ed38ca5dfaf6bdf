"""The hand-over metric reports the speed kept at each state change (the paper's Fig. 10 and 13
claim none is lost): the lowest commanded speed in the half second after over the speed before."""

import numpy as np
import pytest

from ateks.files.resources import REPO_ROOT
from ateks.mission import Leg
from ateks.record.metrics import moving_transitions
from ateks.runner import RunResult, StateInterval

DT = 0.1


def run_of(speeds: list[float], states: list[tuple[str, float, float]], legs: list | None = None) -> RunResult:
    ticks = len(speeds)
    time = np.arange(ticks) * DT
    command = np.column_stack((speeds, np.zeros(ticks)))
    intervals = [StateInterval(name, start, end) for name, start, end in states]
    return RunResult(True, "", time, np.zeros((ticks, 3)), np.zeros((ticks, 3)), command, command,
                     [None] * ticks, [], intervals, [], legs=legs or [])  # fmt: skip


CORRIDOR = Leg(kind="follow_corridor", corridor="main")
STOPPING_CORRIDOR = Leg(kind="follow_corridor", corridor="main", stop=True)
DOOR = Leg(kind="doorway_passing", door="door-e")


def hand_over(after: list[float], ending: Leg = CORRIDOR) -> RunResult:
    """follow_corridor at 0.5 m/s for 2 s (leg ``ending``), then ``after`` in the next state
    (the door's leg)."""
    speeds = [0.5] * 20 + after
    end = len(speeds) * DT
    return run_of(speeds, [("follow_corridor", 0.0, 2.0), ("doorway_passing", 2.0, end)],
                  [ending] * 20 + [DOOR] * len(after))  # fmt: skip


LEAVES = {"follow_corridor", "doorway_passing", "turn", "approach", "parking"}


@pytest.mark.parametrize(("after", "ratio"), [
    ([0.5] * 15, 1.0),
    ([0.47] * 15, 0.94),  # a 6 % dip
    ([0.25] * 15, 0.5),  # down by half
    ([0.5] * 3 + [0.3] * 12, 0.6),  # down within the half second after
    ([0.5] * 6 + [0.2] * 9 + [0.0] * 10, 1.0),  # stood still after the half second
    ([0.5] * 2 + [0.0] * 13, 0.0),  # stood still at once: all the speed lost
])  # fmt: skip
def test_the_speed_ratio_is_the_lowest_speed_in_the_half_second_after_over_the_speed_before(after, ratio):
    [transition] = moving_transitions(hand_over(after), LEAVES)
    assert (transition.source, transition.target) == ("follow_corridor", "doorway_passing")
    assert transition.v_before == pytest.approx(0.5)
    assert transition.speed_ratio == pytest.approx(ratio)
    assert transition.stop is False  # the plan does not stop there, whatever the chair did
    assert transition.as_dict()["from"] == "follow_corridor" and transition.as_dict()["to"] == "doorway_passing"


def test_a_stop_is_where_the_plan_says_so_out_of_its_leg_and_not_where_the_chair_stood():
    [planned] = moving_transitions(hand_over([0.5] * 15, STOPPING_CORRIDOR), LEAVES)
    assert planned.stop and planned.speed_ratio == 1.0
    [same_leg] = moving_transitions(run_of([0.5] * 35, [("follow_corridor", 0.0, 2.0), ("doorway_passing", 2.0, 3.5)],
                                           [STOPPING_CORRIDOR] * 35), LEAVES)  # fmt: skip
    assert not same_leg.stop  # a hand-over inside the leg that stops at its end


def test_a_hand_over_into_a_parking_is_a_planned_stop_and_a_turn_that_stops_the_chair_is_not():
    into_parking = run_of([0.5] * 20 + [0.0] * 20, [("approach", 0.0, 2.0), ("parking", 2.0, 4.0)])
    assert [t.stop for t in moving_transitions(into_parking, LEAVES)] == [True]
    assert moving_transitions(into_parking, LEAVES, parking_states=("park_here",))[0].stop is False
    into_turn = run_of([0.5] * 20 + [0.0] * 20, [("follow_corridor", 0.0, 2.0), ("turn", 2.0, 4.0)])
    [transition] = moving_transitions(into_turn, LEAVES)
    assert transition.target == "turn" and transition.speed_ratio == 0.0 and not transition.stop


def test_the_lowest_speed_ratio_leaves_out_only_the_planned_stops(tmp_path):
    """Scenario 2 parks at its end: that hand-over is the one stop; the door's hand-over to the
    turn that follows it counts, however little speed it keeps."""
    from ateks.scenario import load_scenario
    from ateks.session import run_scenario

    _, metrics = run_scenario(load_scenario(REPO_ROOT / "worlds" / "teknopark" / "scenario2.yaml"), kinect=(160, 120))
    transitions = metrics.transitions
    assert [t["to"] for t in transitions if t["stop"]] == ["parking"] and metrics.stopping_hand_overs == 1
    counted = [t["speed_ratio"] for t in transitions if not t["stop"]]
    assert metrics.lowest_speed_ratio == pytest.approx(min(counted), abs=1e-4)
    assert any(t["from"] == "door_pass" and t["to"] == "turn" for t in transitions if not t["stop"])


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
