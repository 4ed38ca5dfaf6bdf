"""Outside events, guards, chart data and emit, flown by the runner on small charts."""

import threading

import numpy as np
import pytest

from ateks.behavior import Behavior, Command
from ateks.chart.schema import TimedEvent
from ateks.geometry import Pose2D
from ateks.mission import Leg, MissionPlan
from ateks.plant import KinematicPlant
from ateks.runner import Runner
from tests.chart.test_runner import chart_of

MISSION = MissionPlan(legs=[Leg(kind="turn", heading_deg=0)])

#: The left region raises the outcome ``turn_accomplished``; the right one routes an outside
#: event of the same name, and ``poke``.
REGIONS = """
    chart: outside
    parallel: true
    states:
      left:
        initial: spin
        states:
          spin:
            behavior: turn
            params: {seconds: 0.5}
            EMIT
            outcomes: {turn_accomplished: left_done}
          left_done: {final: true}
      right:
        initial: waiting
        states:
          waiting:
            behavior: follow_corridor
            params: {seconds: 100, v: 0.0}
            outcomes: {follow_corridor_accomplished: right_done}
            on: {turn_accomplished: right_done, poke: right_done}
          right_done: {final: true}
"""


def regions(tmp_path, emit: str = ""):
    return chart_of(tmp_path, REGIONS.replace("EMIT", emit))


def ends(result):
    return {i.state: i.end for i in result.intervals}


def test_an_outcome_never_fires_an_on_route_of_another_state(tmp_path):
    result = Runner(regions(tmp_path), KinematicPlant(), MISSION, Pose2D(), time_limit=2.0).run()
    assert not result.success and result.reason.startswith("timeout")
    assert ends(result)["spin"] == pytest.approx(0.5)
    assert ends(result)["waiting"] == pytest.approx(2.0)


def test_a_timeline_event_is_routed_by_on_at_its_time_and_recorded(tmp_path):
    runner = Runner(regions(tmp_path), KinematicPlant(), MISSION, Pose2D(), time_limit=5.0,
                    events=[TimedEvent(at=1.0, event="poke")])  # fmt: skip
    result = runner.run()
    assert result.success, result.reason
    assert ends(result)["waiting"] == pytest.approx(1.0)
    poke = [e for e in result.events if e.event == "poke"]
    assert [(e.time, e.origin, e.source) for e in poke] == [(pytest.approx(1.0), None, "timeline")]


def test_an_outside_event_of_an_outcomes_name_fires_only_the_on_route(tmp_path):
    runner = Runner(regions(tmp_path), KinematicPlant(), MISSION, Pose2D(), time_limit=5.0,
                    events=[TimedEvent(at=0.2, event="turn_accomplished")])  # fmt: skip
    result = runner.run()
    assert ends(result)["waiting"] == pytest.approx(0.2)
    assert ends(result)["spin"] == pytest.approx(0.5)  # its outcome route did not fire at 0.2


def test_emit_on_entry_sends_an_outside_event_in_the_same_tick(tmp_path):
    chart = regions(tmp_path, emit="emit: [poke]")
    result = Runner(chart, KinematicPlant(), MISSION, Pose2D(), time_limit=5.0).run()
    assert result.success, result.reason
    assert ends(result)["waiting"] == pytest.approx(0.0)
    emitted = [(e.event, e.origin, e.source) for e in result.events if e.source == "emit"]
    assert emitted == [("poke", "spin", "emit")]


class SendFromAnotherThread:
    """A recorder that, at t = 1 s, sends ``poke`` from a thread of its own."""

    def __init__(self):
        self.runner: Runner | None = None

    def record(self, tick):
        if abs(tick.time - 1.0) < 1e-6:
            sender = threading.Thread(target=self.runner.send, args=("poke",))
            sender.start()
            sender.join()

    def close(self, result):
        pass


def test_runner_send_from_another_thread_is_taken_at_the_next_tick(tmp_path):
    recorder = SendFromAnotherThread()
    runner = Runner(regions(tmp_path), KinematicPlant(), MISSION, Pose2D(), time_limit=5.0,
                    recorders=(recorder,))  # fmt: skip
    recorder.runner = runner
    result = runner.run()
    assert result.success, result.reason
    sent = [e for e in result.events if e.event == "poke"]
    assert len(sent) == 1 and sent[0].source == "api"
    assert sent[0].time == pytest.approx(1.0 + KinematicPlant().control_period)


def test_runner_send_refuses_an_unrouted_event_and_undeclared_data(tmp_path):
    runner = Runner(regions(tmp_path), KinematicPlant(), MISSION, Pose2D())
    with pytest.raises(ValueError, match=r"routes no event 'pokee' under on: \(routed: poke, "):
        runner.send("pokee")
    with pytest.raises(KeyError, match="declares no data key 'speed'"):
        runner.send("poke", speed=1.0)
    with pytest.raises(ValueError, match="routes no event 'later'"):
        Runner(regions(tmp_path), KinematicPlant(), MISSION, Pose2D(),
               events=[TimedEvent(at=1.0, event="later")])  # fmt: skip


COUNTING = """
    chart: counting
    data:
      tries: 0
      mode: {type: enum, values: [calm, hurry], default: calm}
    states:
      go:
        behavior: turn
        params: {seconds: 0.2}
        outcomes:
          turn_accomplished:
            - {target: go, when: "data.tries < 2 and state.elapsed >= 0.2", set: {tries: "data.tries + 1"}}
            - {target: done, set: {mode: hurry}}
      done: {final: true}
"""


def test_guards_are_tried_in_order_and_set_writes_data_on_the_way(tmp_path):
    chart = chart_of(tmp_path, COUNTING)
    result = Runner(chart, KinematicPlant(), MISSION, Pose2D(), time_limit=5.0).run()
    assert result.success, result.reason
    entries = [i.start for i in result.intervals if i.state == "go"]
    assert entries == pytest.approx([0.0, 0.2, 0.4])
    assert result.data == {"tries": 2.0, "mode": "hurry"}
    changes = [(round(c.time, 3), c.key, c.value) for c in result.data_changes]
    assert changes == [(0.2, "tries", 1.0), (0.4, "tries", 2.0), (0.6, "mode", "hurry")]
    assert result.data_changes[0].by == "go --turn_accomplished--> go"


class WritesData(Behavior):
    """Counts its own starts in ``data.starts``; writes ``data.mode = 'loud'`` when asked."""

    name = "follow_corridor"
    outcomes = ("follow_corridor_accomplished",)
    bad_value = False

    def start(self, context):
        super().start(context)
        context.data["starts"] = context.data["starts"] + 1
        if self.bad_value:
            context.data["starts"] = "many"

    def step(self, observation):
        return Command(0.2, 0.0, outcome="follow_corridor_accomplished")


BEHAVIOR_DATA = """
    chart: written
    data: {starts: 0}
    states:
      go:
        behavior: follow_corridor
        outcomes:
          follow_corridor_accomplished:
            - {target: go, when: "data.starts < 3"}
            - {target: done}
      done: {final: true}
"""


def test_behaviors_read_and_write_data_through_their_context_and_guards_see_it(tmp_path):
    chart = chart_of(tmp_path, BEHAVIOR_DATA, follow_corridor=WritesData)
    result = Runner(chart, KinematicPlant(), MISSION, Pose2D(), time_limit=5.0).run()
    assert result.success, result.reason
    assert result.data == {"starts": 3.0}
    assert [c.by for c in result.data_changes] == ["state 'go'"] * 3


def test_a_behavior_writing_the_wrong_type_is_a_fault_that_names_the_key(tmp_path):
    class Bad(WritesData):
        bad_value = True

    chart = chart_of(tmp_path, BEHAVIOR_DATA, follow_corridor=Bad)
    result = Runner(chart, KinematicPlant(), MISSION, Pose2D(), time_limit=5.0).run()
    assert not result.success
    assert "data.starts = 'many': the value is not a number" in result.reason


def test_event_data_is_set_before_the_event_is_routed(tmp_path):
    chart = chart_of(tmp_path, """
        chart: payload
        data: {target_node: "", armed: false}
        states:
          idle:
            behavior: follow_corridor
            params: {seconds: 100, v: 0.0}
            outcomes: {follow_corridor_accomplished: done}
            on:
              go:
                - {target: done, when: "data.armed and data.target_node == '13'"}
                - {target: idle}
          done: {final: true}
    """)  # fmt: skip
    runner = Runner(chart, KinematicPlant(), MISSION, Pose2D(), time_limit=5.0, events=[
        TimedEvent(at=0.5, event="go", data={"target_node": "13"}),
        TimedEvent(at=1.0, event="go", data={"armed": True}),
    ])  # fmt: skip
    result = runner.run()
    assert result.success, result.reason
    assert [i.start for i in result.intervals if i.state == "idle"] == pytest.approx([0.0, 0.5])
    assert result.time[-1] == pytest.approx(1.0)


class Progress(Behavior):
    """Counts its own steps and finishes after ten; logs its lifecycle in ``log``."""

    name = "follow_corridor"
    outcomes = ("follow_corridor_accomplished",)
    log: list = []

    def start(self, context):
        super().start(context)
        self.steps = 0
        self.log.append(("start", context.start_time))

    def resume(self, context):
        super().resume(context)
        self.log.append(("resume", context.start_time))

    def step(self, observation):
        self.steps += 1
        done = self.steps >= 10
        return Command(0.3, 0.0, outcome="follow_corridor_accomplished" if done else None)

    def stop(self, reason):
        self.log.append(("stop", reason, self.steps))


class OldStyleStop(Progress):
    """A plugin written before ``stop`` took a reason."""

    def stop(self):
        self.log.append(("old stop", self.steps))


RESUMABLE = """
    chart: resumable
    states:
      job:
        history: HISTORY
        initial: first
        on: {pause: paused}
        states:
          first:
            behavior: turn
            params: {seconds: 0.3}
            outcomes: {turn_accomplished: second}
          second:
            behavior: follow_corridor
            outcomes: {follow_corridor_accomplished: job_done}
          job_done: {final: true}
        outcomes: {done: finished}
      paused:
        behavior: turn
        params: {seconds: 100, v: 0.0, w: 0.0}
        outcomes: {turn_accomplished: finished}
        on: {resume: job}
      finished: {final: true}
"""


def fly_resumable(tmp_path, behavior=Progress, history="deep"):
    behavior.log = []
    chart = chart_of(tmp_path, RESUMABLE.replace("HISTORY", history), follow_corridor=behavior)
    runner = Runner(chart, KinematicPlant(), MISSION, Pose2D(), time_limit=10.0, events=[
        TimedEvent(at=0.5, event="pause"), TimedEvent(at=1.0, event="resume")])  # fmt: skip
    return runner.run()


def test_history_resumes_the_remembered_state_and_its_behavior_carries_on(tmp_path):
    result = fly_resumable(tmp_path)
    assert result.success, result.reason
    second = [(round(i.start, 3), round(i.end, 3)) for i in result.intervals if i.state == "second"]
    # 3 steps before the pause (its tick's step included: the pause outranks what it raised),
    # 7 after, the first in the tick of the resume
    assert second == [(0.3, 0.5), (1.0, 1.6)]
    assert not any(i.state == "first" and i.start > 0 for i in result.intervals)
    assert Progress.log == [("start", pytest.approx(0.3)), ("stop", "event", 3),
                            ("resume", pytest.approx(0.3)), ("stop", "done", 10)]  # fmt: skip


def test_without_history_re_entry_starts_afresh_and_old_plugins_still_stop(tmp_path):
    chart_text = RESUMABLE.replace("        history: HISTORY\n", "")
    OldStyleStop.log = []
    chart = chart_of(tmp_path, chart_text, follow_corridor=OldStyleStop)
    runner = Runner(chart, KinematicPlant(), MISSION, Pose2D(), time_limit=10.0, events=[
        TimedEvent(at=0.5, event="pause"), TimedEvent(at=1.0, event="resume")])  # fmt: skip
    result = runner.run()
    assert result.success, result.reason
    assert [i.state for i in result.intervals if i.start > 0.99][:2] == ["job", "first"]
    assert OldStyleStop.log == [("start", pytest.approx(0.3)), ("old stop", 3),
                                ("start", pytest.approx(1.3)), ("old stop", 10)]  # fmt: skip


def test_shallow_history_resumes_a_leaf_child_too(tmp_path):
    result = fly_resumable(tmp_path, history="shallow")
    assert [entry[0] for entry in Progress.log] == ["start", "stop", "resume", "stop"]
    assert result.success


def test_history_is_refused_on_a_leaf_and_on_a_parallel_state(tmp_path):
    from tests.chart.test_chart_errors import only, problems

    leaf = problems(tmp_path, "chart: t\nstates:\n  go:\n    behavior: turn\n    history: deep\n"
                              "    outcomes: {turn_accomplished: end}\n  end: {final: true}\n")
    assert only(leaf, "history needs child states")[:3] == (5, 14, "states.go.history")
    bad = problems(tmp_path, "chart: t\nstates:\n  both:\n    parallel: true\n    history: deep\n"
                             "    states:\n      a: {final: true}\n      b: {final: true}\n"
                             "    outcomes: {done: end}\n  end: {final: true}\n")
    assert only(bad, "a parallel state enters all of them")[:3] == (5, 14, "states.both.history")


def test_a_history_value_must_be_shallow_or_deep(tmp_path):
    from tests.chart.test_chart_errors import only, problems

    text = RESUMABLE.replace("HISTORY", "always")
    found = problems(tmp_path, "\n".join(line[4:] for line in text.splitlines()))
    assert only(found, "shallow")[2] == "states.job.history"


RETRYING = """
    chart: retrying
    states:
      try_it:
        behavior: follow_corridor
        params: {seconds: 100, v: 0.0}
        timeout: 0.5
        retry: {max: 2, on: [timeout], then: gave_up}
        outcomes: {follow_corridor_accomplished: done}
      gave_up: {final: true, result: failure}
      done: {final: true}
"""


def test_retry_re_enters_up_to_max_then_goes_on_with_the_counter_in_data(tmp_path):
    result = Runner(chart_of(tmp_path, RETRYING), KinematicPlant(), MISSION, Pose2D(),
                    time_limit=5.0).run()  # fmt: skip
    assert not result.success and "failure state 'gave_up' after 'timeout'" in result.reason
    assert [round(i.start, 2) for i in result.intervals if i.state == "try_it"] == [0.0, 0.5, 1.0]
    assert [(round(c.time, 2), c.key, c.value) for c in result.data_changes] == [
        (0.5, "try_it_retries", 1.0), (1.0, "try_it_retries", 2.0), (1.5, "try_it_retries", 0.0)]


class SucceedsOnTheSecondAttempt(Behavior):
    name = "follow_corridor"
    outcomes = ("follow_corridor_accomplished",)
    attempts = 0

    def start(self, context):
        super().start(context)
        type(self).attempts += 1

    def step(self, observation):
        done = type(self).attempts >= 2
        return Command(0.0, 0.0, outcome="follow_corridor_accomplished" if done else None)


def test_a_success_clears_the_retry_counter(tmp_path):
    SucceedsOnTheSecondAttempt.attempts = 0
    text = RETRYING.replace("        params: {seconds: 100, v: 0.0}\n", "")
    chart = chart_of(tmp_path, text, follow_corridor=SucceedsOnTheSecondAttempt)
    result = Runner(chart, KinematicPlant(), MISSION, Pose2D(), time_limit=5.0).run()
    assert result.success, result.reason
    assert [(round(c.time, 2), c.value, c.by) for c in result.data_changes] == [
        (0.5, 1.0, "try_it --timeout--> try_it"),
        (0.5, 0.0, "try_it --follow_corridor_accomplished--> done")]


def test_a_regions_priority_in_the_chart_outranks_a_region_listed_first(tmp_path):
    from tests.chart.test_runner import regions_chart

    chart = regions_chart(tmp_path, "{seconds: 1.0, v: 0.1}", "{seconds: 1.0, v: 0.3}")
    text = (tmp_path / "chart.yaml").read_text().replace(
        "  right:\n", "  right:\n    priority: 3\n")
    chart = chart_of(tmp_path, text)
    result = Runner(chart, KinematicPlant(), MISSION, Pose2D()).run()
    assert set(result.drivers[:-1]) == {"second"}
    np.testing.assert_allclose(result.command[:-1, 0], 0.3)


def test_a_state_priority_below_the_behaviors_own_demotes_it(tmp_path):
    from tests.chart.test_runner import Loud

    text = """
        chart: ranks
        parallel: true
        states:
          left:
            initial: quiet
            states:
              quiet:
                behavior: follow_corridor
                params: {seconds: 2.0, v: 0.1}
                outcomes: {follow_corridor_accomplished: left_done}
              left_done: {final: true}
          right:
            initial: loud
            states:
              loud:
                behavior: turn
                priority: -1
                outcomes: {turn_accomplished: right_done}
              right_done: {final: true}
    """
    result = Runner(chart_of(tmp_path, text, turn=Loud), KinematicPlant(), MISSION, Pose2D()).run()
    assert set(np.array(result.drivers, dtype=object)[result.time < 0.5 - 1e-9]) == {"quiet"}


DONE_WHEN = """
    chart: racing
    states:
      race:
        parallel: true
        done_when: WHEN
        states:
          fast_lane:
            initial: fast
            states:
              fast:
                behavior: turn
                params: {seconds: 0.3}
                outcomes: {turn_accomplished: fast_done}
              fast_done: {final: true}
          slow_lane:
            initial: slow
            states:
              slow:
                behavior: follow_corridor
                params: {seconds: 1.0}
                outcomes: {follow_corridor_accomplished: slow_done}
              slow_done: {final: true}
        outcomes: {done: finished}
      finished: {final: true}
"""


@pytest.mark.parametrize("when, finished_at", [("any", 0.3), ("all", 1.0)])
def test_done_when_completes_a_parallel_state_with_its_first_or_last_region(tmp_path, when,
                                                                          finished_at):  # fmt: skip
    chart = chart_of(tmp_path, DONE_WHEN.replace("WHEN", when))
    result = Runner(chart, KinematicPlant(), MISSION, Pose2D(), time_limit=5.0).run()
    assert result.success, result.reason
    assert result.time[-1] == pytest.approx(finished_at)
    stops = {i.state: round(i.end, 2) for i in result.intervals}
    assert stops["race"] == pytest.approx(finished_at)


def test_a_parallel_chart_with_done_when_any_ends_with_its_first_region(tmp_path):
    from tests.chart.test_runner import regions_chart

    regions_chart(tmp_path, "{seconds: 0.4}", "{seconds: 1.5}")
    text = (tmp_path / "chart.yaml").read_text().replace("parallel: true\n",
                                                         "parallel: true\ndone_when: any\n", 1)
    result = Runner(chart_of(tmp_path, text), KinematicPlant(), MISSION, Pose2D()).run()
    assert result.success and result.time[-1] == pytest.approx(0.4)


class SetUpOnce(Behavior):
    """Lives for the run: counts its setups and starts."""

    name = "follow_corridor"
    outcomes = ("follow_corridor_accomplished",)
    Params = SucceedsOnTheSecondAttempt.Params
    instances: list = []

    def setup(self, context):
        self.setups = getattr(self, "setups", 0) + 1
        self.instances.append(self)

    def start(self, context):
        super().start(context)
        self.starts = getattr(self, "starts", 0) + 1

    def step(self, observation):
        return None


def test_a_behavior_with_setup_is_set_up_once_per_run_and_started_on_each_entry(tmp_path):
    SetUpOnce.instances = []
    result = Runner(chart_of(tmp_path, RETRYING.replace("        params: {seconds: 100, v: 0.0}\n",
                                                        ""), follow_corridor=SetUpOnce),
                    KinematicPlant(), MISSION, Pose2D(), time_limit=5.0).run()  # fmt: skip
    assert [round(i.start, 2) for i in result.intervals if i.state == "try_it"] == [0.0, 0.5, 1.0]
    assert len(SetUpOnce.instances) == 1
    assert (SetUpOnce.instances[0].setups, SetUpOnce.instances[0].starts) == (1, 3)


def test_a_behavior_without_setup_is_built_afresh_on_each_entry(tmp_path):
    built = []

    class Fresh(SucceedsOnTheSecondAttempt):
        def __init__(self, params=None):
            super().__init__(params)
            built.append(self)

        def step(self, observation):
            return None

    Runner(chart_of(tmp_path, RETRYING.replace("        params: {seconds: 100, v: 0.0}\n", ""),
                    follow_corridor=Fresh),
           KinematicPlant(), MISSION, Pose2D(), time_limit=5.0).run()  # fmt: skip
    assert len(built) == 3 and len({id(b) for b in built}) == 3


class Slow(Behavior):
    """Takes 20 ms of wall time per step and finishes after ten."""

    name = "follow_corridor"
    outcomes = ("follow_corridor_accomplished",)

    def start(self, context):
        super().start(context)
        self.steps = 0

    def step(self, observation):
        import time

        time.sleep(0.02)
        self.steps += 1
        return Command(0.0, 0.0, outcome="follow_corridor_accomplished" if self.steps >= 10 else None)


def test_the_charts_share_of_a_tick_leaves_the_behaviors_steps_out(tmp_path):
    chart = chart_of(tmp_path, """
        chart: slow
        states:
          go:
            behavior: follow_corridor
            outcomes: {follow_corridor_accomplished: done}
          done: {final: true}
    """, follow_corridor=Slow)
    result = Runner(chart, KinematicPlant(), MISSION, Pose2D(), time_limit=5.0).run()
    assert result.success, result.reason
    assert 0.0 < result.chart_seconds < 0.1  # the steps took 0.2 s


class Reasons(Behavior):
    """Logs why it is stopped; finishes after ``steps`` ticks (never, with the default)."""

    name = "follow_corridor"
    outcomes = ("follow_corridor_accomplished",)
    log: list = []
    steps = 10_000

    def start(self, context):
        super().start(context)
        self.count = 0

    def step(self, observation):
        self.count += 1
        done = self.count >= self.steps
        return Command(0.0, 0.0, outcome="follow_corridor_accomplished" if done else None)

    def stop(self, reason):
        self.log.append((self.context.state, reason))


def test_stop_is_told_why_its_own_or_an_enclosing_timeout_or_an_event(tmp_path):
    text = """
        chart: reasons
        parallel: true
        states:
          work:
            initial: job
            states:
              job:
                timeout: 2.0
                initial: own_timeout
                states:
                  own_timeout:
                    behavior: follow_corridor
                    timeout: 0.5
                    outcomes: {follow_corridor_accomplished: outer_timeout, timeout: outer_timeout}
                  outer_timeout:
                    behavior: follow_corridor
                    outcomes: {follow_corridor_accomplished: job_done}
                  job_done: {final: true}
                outcomes: {timeout: finished, done: finished}
              finished: {final: true}
          other:
            initial: watch
            states:
              watch:
                behavior: follow_corridor
                on: {poke: other_done}
                outcomes: {follow_corridor_accomplished: other_done}
              other_done: {final: true}
    """
    Reasons.log = []
    chart = chart_of(tmp_path, text, follow_corridor=Reasons)
    Runner(chart, KinematicPlant(), MISSION, Pose2D(), time_limit=5.0,
           events=[TimedEvent(at=3.0, event="poke")]).run()  # fmt: skip
    assert Reasons.log == [("own_timeout", "timeout"), ("outer_timeout", "timeout"),
                           ("watch", "event")]  # fmt: skip


def test_stop_is_told_done_for_its_own_outcome_and_preempted_for_anothers(tmp_path):
    class Quick(Reasons):
        steps = 3

    text = """
        chart: racing
        states:
          both:
            parallel: true
            states:
              lane_a:
                initial: fast
                states:
                  fast:
                    behavior: follow_corridor
                    outcomes: {follow_corridor_accomplished: finished}
              lane_b:
                initial: slow
                states:
                  slow:
                    behavior: turn
                    params: {seconds: 100}
                    outcomes: {turn_accomplished: finished}
          finished: {final: true}
    """
    stopped = []

    class Slow(Reasons):
        name = "turn"
        outcomes = ("turn_accomplished",)
        Params = SucceedsOnTheSecondAttempt.Params

        def stop(self, reason):
            stopped.append((self.context.state, reason))

    Quick.log = []
    text = text.replace("                    params: {seconds: 100}\n", "")
    chart = chart_of(tmp_path, text, follow_corridor=Quick, turn=Slow)
    result = Runner(chart, KinematicPlant(), MISSION, Pose2D(), time_limit=5.0).run()
    assert result.success, result.reason
    assert Quick.log == [("fast", "done")] and stopped == [("slow", "preempted")]
