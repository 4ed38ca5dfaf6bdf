"""The paper's chart driven tick by tick with scripted behaviors on a kinematic plant."""

import textwrap

import numpy as np
import pytest

from ateks.behavior import Behavior, Command
from ateks.chart.loader import load_chart
from ateks.chart.runtime import ChartRuntime
from ateks.files.resources import REPO_ROOT
from ateks.geometry import Pose2D
from ateks.mission import Leg, MissionPlan
from ateks.plant import KinematicPlant
from ateks.runner import Runner, RunResult
from tests.chart.scripted import CollisionAvoidance, DoorwayPassing, paper_registry

PAPER_CHART = REPO_ROOT / "statecharts" / "ateks.yaml"
MISSION = MissionPlan(legs=[
    Leg(kind="move_in_room", node="2"),
    Leg(kind="doorway_passing", door="door-a"),
    Leg(kind="turn", heading_deg=0),
    Leg(kind="follow_corridor", corridor="main"),
    Leg(kind="move_in_room", node="13", park="outer"),
])  # fmt: skip


class Quiet(CollisionAvoidance):
    trigger_at = -1.0  # never fires


def run(mission=MISSION, safety=Quiet, chart_path=PAPER_CHART, **registry_overrides):
    chart = load_chart(chart_path, paper_registry(collision_avoidance=safety, **registry_overrides))
    return Runner(chart, KinematicPlant(), mission, Pose2D(1.5, 1.5, 0.0), time_limit=60).run()


def chart_of(tmp_path, text: str, **behaviors):
    """A chart written from ``text`` and loaded with the scripted paper behaviors (``behaviors``
    replace some of them)."""
    path = tmp_path / "chart.yaml"
    path.write_text(textwrap.dedent(text))
    return load_chart(path, paper_registry(**behaviors))


def mission_events(result):
    return [e.event for e in result.events if e.origin not in ("watching", "avoiding")]


def test_paper_chart_flies_every_leg_in_order_and_accomplishes():
    result = run()
    assert result.success, result.reason
    assert mission_events(result) == [
        "mission_started",
        "start_move_in_room", "move_in_room_accomplished",
        "start_doorway_passing", "at_control_point", "aligned", "doorway_passing_accomplished",
        "start_turn", "turn_accomplished",
        "start_follow_corridor", "follow_corridor_accomplished",
        "start_move_in_room", "start_parking", "parking_accomplished",
        "target_reached",
    ]  # fmt: skip


def test_parking_runs_inside_move_in_room():
    result = run()
    rooms = [i for i in result.intervals if i.state == "move_in_room"]
    parking = [i for i in result.intervals if i.state == "parking"]
    assert len(rooms) == 2 and len(parking) == 1
    last_room = rooms[-1]
    assert last_room.start <= parking[0].start and parking[0].end <= last_room.end
    assert not any(i.state == "parking" and i.start < rooms[0].end for i in result.intervals)


def test_transitions_cost_no_tick():
    result = run()
    # Decide runs and hands over within the tick: it never drives the chair.
    assert "decide" not in result.drivers
    doorway = next(i for i in result.intervals if i.state == "doorway_passing")
    tick = int(np.argmin(np.abs(result.time - doorway.start)))
    assert result.drivers[tick] == "door_approach"  # the compound's first phase drives at once
    assert result.command[tick, 0] == pytest.approx(0.4)


def test_safety_region_preempts_the_mission_command():
    result = run(safety=CollisionAvoidance)  # fires at t = 1.0 s for 0.5 s
    assert result.success, result.reason
    avoiding = [i for i in result.intervals if i.state == "avoiding"]
    assert len(avoiding) == 1 and avoiding[0].start == pytest.approx(1.0)
    during = (result.time >= 1.0 - 1e-9) & (result.time < 1.5 - 1e-9)
    assert set(np.array(result.drivers, dtype=object)[during]) == {"avoiding"}
    np.testing.assert_allclose(result.command[during], [[0.0, -0.3]] * during.sum())
    after = np.argmax(result.time >= 1.5 - 1e-9)
    assert result.drivers[after] != "avoiding"
    events = [(e.event, e.origin) for e in result.events]
    assert ("collision_imminent", "watching") in events and ("path_clear", "avoiding") in events


class Stuck(DoorwayPassing):
    """Every phase drives on and never finishes."""

    def step(self, observation):
        return Command(0.1, 0.0)


def test_timeout_ends_in_the_failure_state(tmp_path):
    chart = tmp_path / "chart.yaml"
    chart.write_text(PAPER_CHART.read_text().replace("timeout: 180", "timeout: 2"))
    result = run(chart_path=chart, doorway_passing=Stuck)
    assert not result.success
    assert result.reason == ("failure state 'mission_failed' after 'timeout' in 'doorway_passing' "
                             "on leg 1 (doorway_passing door door-a)")  # fmt: skip
    doorway = next(i for i in result.intervals if i.state == "doorway_passing")
    assert doorway.end - doorway.start == pytest.approx(2.0)
    assert ("timeout", "doorway_passing") in [(e.event, e.origin) for e in result.events]


class Exploding(Behavior):
    name = "turn"
    outcomes = ("turn_accomplished",)

    def step(self, observation):
        raise ZeroDivisionError("bad maths")


class Closing:
    def __init__(self):
        self.ticks, self.result = 0, None

    def record(self, tick):
        self.ticks += 1

    def close(self, result):
        self.result = result


def fly_paper_chart_with_turn(turn: type[Behavior]) -> tuple[RunResult, Closing]:
    recorder = Closing()
    chart = load_chart(PAPER_CHART, paper_registry(collision_avoidance=Quiet, turn=turn))
    return Runner(chart, KinematicPlant(), MISSION, Pose2D(), recorders=(recorder,)).run(), recorder


def test_a_failing_behavior_is_a_fault_and_recorders_still_close():
    result, recorder = fly_paper_chart_with_turn(Exploding)
    assert not result.success
    assert result.reason == ("fault: behavior 'turn' in state 'turn' raised ZeroDivisionError: "
                             "bad maths")  # fmt: skip
    assert recorder.result is result and recorder.ticks == len(result.time) > 0


class FailsToStart(Exploding):
    def start(self, context):
        raise KeyError("no such door")


def test_a_behavior_that_fails_to_start_inside_a_transition_is_a_fault():
    """python-statemachine turns an exception in an entry callback into an error event; the run
    still ends with the behavior's fault, not with a KeyError or a chart left half-entered."""
    result, recorder = fly_paper_chart_with_turn(FailsToStart)
    assert not result.success
    assert result.reason == ("fault: behavior 'turn' failed to start in state 'turn': "
                             "KeyError: 'no such door'")  # fmt: skip
    assert recorder.result is result


def test_outcomes_only_fire_routes_of_the_state_that_raised_them(tmp_path):
    chart = chart_of(tmp_path, """
        chart: regions
        parallel: true
        states:
          left:
            initial: fast
            states:
              fast:
                behavior: turn
                params: {seconds: 0.2}
                outcomes: {turn_accomplished: left_done}
              left_done: {final: true}
          right:
            initial: slow
            states:
              slow:
                behavior: turn
                params: {seconds: 1.0}
                outcomes: {turn_accomplished: right_done}
              right_done: {final: true}
    """)
    result = Runner(chart, KinematicPlant(), MISSION, Pose2D()).run()
    assert result.success
    ends = {i.state: i.end for i in result.intervals}
    assert ends["fast"] == pytest.approx(0.2) and ends["slow"] == pytest.approx(1.0)


def test_mission_time_limit():
    chart = load_chart(
        PAPER_CHART, paper_registry(collision_avoidance=Quiet, doorway_passing=Stuck)
    )
    result = Runner(chart, KinematicPlant(), MISSION, Pose2D(), time_limit=3.0).run()
    assert not result.success and result.reason.startswith("timeout")
    assert result.time[-1] == pytest.approx(3.0)


def test_leg_params_apply_to_that_legs_behavior_only():
    mission = MissionPlan(legs=[Leg(kind="turn", heading_deg=90, params={"turn": {"w": 0.2}}),
                                Leg(kind="turn", heading_deg=0)])  # fmt: skip
    result = run(mission=mission)
    turns = [i for i in result.intervals if i.state == "turn"]
    assert len(turns) == 2
    for interval, expected in zip(turns, (0.2, 0.4), strict=True):
        inside = (result.time >= interval.start) & (result.time < interval.end - 1e-9)
        assert np.allclose(result.command[inside, 1], expected)


class NeverClears(CollisionAvoidance):
    """Avoiding never clears the way, and escaping finds no safe motion."""

    def step(self, observation):
        if self.params.mode == "avoid":
            return Command(0.0, 0.0)
        if self.params.mode == "escape":
            return Command(0.0, 0.0, outcome="escape_failed")
        return super().step(observation)


def test_a_safety_failure_ends_the_run_with_its_reason_while_the_mission_is_underway():
    result = run(safety=NeverClears, doorway_passing=Stuck)  # the mission is still underway
    assert not result.success
    assert result.reason.startswith("failure state 'safety_failed' after 'escape_failed' in "
                                    "'escaping' on leg"), result.reason  # fmt: skip
    avoiding = next(i for i in result.intervals if i.state == "avoiding")
    assert avoiding.end - avoiding.start == pytest.approx(15.0)  # the chart's avoid timeout
    assert result.time[-1] < 60  # ended by the failure state, not the time limit


def regions_chart(tmp_path, left: str, right: str):
    """Two parallel regions, each one leaf running ``turn`` with the params given."""
    return chart_of(tmp_path, f"""
        chart: regions
        parallel: true
        states:
          left:
            initial: first
            states:
              first:
                behavior: turn
                params: {left}
                outcomes: {{turn_accomplished: left_done}}
              left_done: {{final: true}}
          right:
            initial: second
            states:
              second:
                behavior: turn
                params: {right}
                outcomes: {{turn_accomplished: right_done}}
              right_done: {{final: true}}
    """)


def test_a_priority_tie_goes_to_the_state_listed_first(tmp_path):
    chart = regions_chart(tmp_path, "{seconds: 1.0, v: 0.1}", "{seconds: 1.0, v: 0.3}")
    result = Runner(chart, KinematicPlant(), MISSION, Pose2D()).run()
    assert set(result.drivers[:-1]) == {"first"}
    np.testing.assert_allclose(result.command[:-1, 0], 0.1)


class Loud(Behavior):
    """Equal in name to the scripted turn, but it outranks every other behavior."""

    name = "turn"
    outcomes = ("turn_accomplished",)
    priority = 5

    def step(self, observation):
        return Command(0.2, 0.0, outcome="turn_accomplished" if observation.time >= 0.5 else None)


def test_a_higher_priority_wins_wherever_it_is_listed(tmp_path):
    chart = chart_of(tmp_path, """
        chart: ranks
        parallel: true
        states:
          left:
            initial: quiet
            states:
              quiet:
                behavior: move_in_room
                params: {seconds: 2.0, v: 0.1}
                outcomes: {move_in_room_accomplished: left_done, start_parking: left_done,
                           no_progress: left_done}
              left_done: {final: true}
          right:
            initial: loud
            states:
              loud:
                behavior: turn
                outcomes: {turn_accomplished: right_done}
              right_done: {final: true}
    """, turn=Loud)
    result = Runner(chart, KinematicPlant(), MISSION, Pose2D()).run()
    early = result.time < 0.5 - 1e-9
    assert set(np.array(result.drivers, dtype=object)[early]) == {"loud"}
    np.testing.assert_allclose(result.command[early, 0], 0.2)


def test_outcomes_that_fire_each_other_for_ever_are_a_fault_not_a_hang(tmp_path):
    chart = chart_of(tmp_path, """
        chart: cycle
        states:
          ping:
            behavior: turn
            params: {seconds: 0.0}
            timeout: 5
            outcomes: {turn_accomplished: pong, timeout: fin}
          pong:
            behavior: turn
            params: {seconds: 0.0}
            outcomes: {turn_accomplished: ping}
          fin: {final: true}
    """)
    result = Runner(chart, KinematicPlant(), MISSION, Pose2D()).run()
    assert not result.success
    assert "did not settle" in result.reason and len(result.time) <= 1  # on its first tick


def test_the_run_ends_at_the_first_contact(tmp_path):
    from tests.behaviors.harness import fly

    corridor = {"walls": [{"points": [[-1, -1.05], [6, -1.05]]}, {"points": [[-1, 1.05], [6, 1.05]]},
                          {"points": [[-1, -1.05], [-1, 1.05]]}],
                "boxes": [{"name": "crate", "center": [3.0, 0.0], "size": [0.4, 1.0], "z": [0, 0.9]}],
                "corridors": [{"name": "c", "centerline": [[0, 0], [5, 0]], "width": 2.0}]}  # fmt: skip
    result, sim = fly(corridor, [{"kind": "follow_corridor", "corridor": "c"}],
                      Pose2D(0.0, 0.0, 0.0), "follow_corridor", time_limit=60)  # fmt: skip
    assert not result.success and result.reason.startswith("collision with box 'crate'")
    assert len(result.contacts) >= 1
    assert result.time[-1] < 30  # it stopped there, long before the time limit
    assert result.time[-1] == pytest.approx(result.contacts[0].time, abs=0.11)


def test_a_compiled_route_fires_only_for_the_state_that_raised_its_outcome(tmp_path):
    """The same outcome name in two regions: sending it from one moves that region alone."""
    chart = regions_chart(tmp_path, "{seconds: 1.0}", "{seconds: 1.0}")
    runtime = ChartRuntime(chart, lambda state: None, lambda state: None)
    assert runtime.active_leaves() == ["first", "second"]
    runtime.send("turn_accomplished", origin="second")
    assert runtime.active_leaves() == ["first", "right_done"]
    runtime.send("turn_accomplished", origin="elsewhere")
    assert runtime.active_leaves() == ["first", "right_done"]
    runtime.send("turn_accomplished", origin="first")
    assert runtime.active_leaves() == ["left_done", "right_done"] and runtime.finished


def test_a_chart_starts_in_the_state_initial_names_not_the_first_listed(tmp_path):
    """At the top and inside a compound state, ``initial:`` picks where the run starts."""
    chart = chart_of(tmp_path, """
        chart: initial_not_first
        initial: box
        states:
          end: {final: true}
          box:
            initial: second
            outcomes: {done: end}
            states:
              first:
                behavior: turn
                params: {seconds: 0.5, v: 0.2}
                outcomes: {turn_accomplished: box_done}
              second:
                behavior: turn
                params: {seconds: 0.5, v: 0.1}
                outcomes: {turn_accomplished: first}
              box_done: {final: true}
    """)
    result = Runner(chart, KinematicPlant(), MISSION, Pose2D()).run()
    assert result.success, result.reason
    leaves = [i.state for i in result.intervals if i.state in ("first", "second")]
    assert leaves == ["second", "first"]


class BumpingPlant(KinematicPlant):
    """Reports one contact from t = 1 s on, as the simulator does after a touch."""

    @property
    def contacts(self):
        from ateks.sim.physics import Contact

        return [Contact(1.0, 2.5, 1.5, "box 'crate'")] if self.time >= 1.0 - 1e-9 else []


class TickIndices:
    def __init__(self):
        self.indices = []

    def record(self, tick):
        self.indices.append(tick.index)

    def close(self, result):
        pass


def test_a_single_contact_ends_the_run_on_its_tick_and_ticks_count_from_zero():
    chart = load_chart(PAPER_CHART, paper_registry(collision_avoidance=Quiet))
    ticks = TickIndices()
    result = Runner(chart, BumpingPlant(), MISSION, Pose2D(1.5, 1.5, 0.0), time_limit=60,
                    recorders=(ticks,)).run()  # fmt: skip
    assert not result.success and result.reason == "collision with box 'crate' at (2.50, 1.50)"
    assert result.time[-1] == pytest.approx(1.0)
    assert ticks.indices == list(range(len(result.time)))


def test_the_first_failure_names_the_run_when_a_second_follows(tmp_path):
    """Region left fails at 0.5 s, region right at 1.0 s (its success needs an event that never
    comes); the run ends when both are final and its reason is the first failure."""
    chart = chart_of(tmp_path, """
        chart: two_failures
        parallel: true
        states:
          left:
            initial: quick
            states:
              quick:
                behavior: turn
                params: {seconds: 0.5}
                outcomes: {turn_accomplished: left_failed}
              left_failed: {final: true, result: failure}
          right:
            initial: slow
            states:
              slow:
                behavior: turn
                params: {seconds: 1.0}
                outcomes: {turn_accomplished: right_failed}
                on: {all_clear: right_done}
              right_failed: {final: true, result: failure}
              right_done: {final: true}
    """)
    result = Runner(chart, KinematicPlant(), MISSION, Pose2D()).run()
    assert not result.success
    assert result.reason.startswith("failure state 'left_failed' after 'turn_accomplished' in 'quick'")


def test_a_loaded_chart_is_read_only():
    """Runs of a sweep share one loaded chart: none may change it for the others."""
    from pydantic import ValidationError

    chart = load_chart(PAPER_CHART, paper_registry())
    with pytest.raises(ValidationError, match="frozen"):
        chart.spec.chart = "other"
    state = next(iter(chart.nodes.values())).spec
    with pytest.raises(ValidationError, match="frozen"):
        state.timeout = 1.0


def test_the_result_keeps_the_measured_speeds_of_each_tick():
    """The kinematic plant measures what it was told the tick before: v and w both."""
    result = run()
    assert result.measured.shape == result.command.shape == (len(result.time), 2)
    np.testing.assert_allclose(result.measured[1:], result.command[:-1])
    assert np.abs(result.measured[:, 1]).max() > 0.1  # the turns were measured
