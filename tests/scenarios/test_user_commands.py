"""worlds/teknopark/scenario3.yaml: scenario 1 with the user chart; the user stops the chair in
the corridor for 5 s and resumes it, and the corridor leg carries on where it was."""

import numpy as np
import pytest

from ateks.behaviors.follow_corridor import FollowCorridor
from ateks.files.resources import REPO_ROOT
from ateks.scenario import load_scenario
from ateks.session import Outputs, run_scenario

SCENARIO3 = REPO_ROOT / "worlds" / "teknopark" / "scenario3.yaml"


@pytest.fixture(scope="module")
def flown(tmp_path_factory):
    calls = []
    original_start, original_resume = FollowCorridor.start, FollowCorridor.resume

    def start(self, context):
        calls.append(("start", id(self)))
        original_start(self, context)

    def resume(self, context):
        calls.append(("resume", id(self)))
        original_resume(self, context)

    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(FollowCorridor, "start", start)
        patch.setattr(FollowCorridor, "resume", resume)
        folder = tmp_path_factory.mktemp("scenario3")
        outputs = Outputs(rerun=folder / "run.rrd", json=folder / "metrics.json")
        result, _ = run_scenario(load_scenario(SCENARIO3), outputs=outputs)
    return result, calls, folder


def test_the_paused_mission_is_accomplished_without_a_contact(flown):
    result, *_ = flown
    assert result.success, result.reason
    assert result.contacts == []
    outside = [(e.time, e.event) for e in result.events if e.source == "timeline"]
    assert outside == [(pytest.approx(33.0), "user_stop"), (pytest.approx(38.0), "resume")]


def test_the_corridor_leg_is_entered_once_and_resumed_once_by_the_same_behavior(flown):
    result, calls, _ = flown
    assert [kind for kind, _ in calls] == ["start", "resume"]
    assert calls[0][1] == calls[1][1]
    corridor = [(round(i.start, 1), round(i.end, 1)) for i in result.intervals
                if i.state == "follow_corridor"]  # fmt: skip
    assert len(corridor) == 2 and corridor[0][1] == 33.0 and corridor[1][0] == 38.0
    assert sum(e.event == "start_follow_corridor" for e in result.events) == 1
    paused = [(round(i.start, 1), round(i.end, 1)) for i in result.intervals if i.state == "paused"]
    stopped = [(round(i.start, 1), round(i.end, 1)) for i in result.intervals if i.state == "stopped"]
    assert paused == stopped == [(33.0, 38.0)]
    assert not {"riding", "stopped"} & set(result.drivers)  # the user region never drives


def test_the_recording_and_the_metrics_show_the_users_events(flown):
    import json

    from rerun import chunk as rc

    _, _, folder = flown
    logged = [text for c in rc.RrdReader(str(folder / "run.rrd")).stream()
              if c.entity_path == "/events" and not c.is_static
              for text in c.to_record_batch().column("TextLog:text").to_pylist()]  # fmt: skip
    assert ["user_stop  (from timeline)"] in logged and ["resume  (from timeline)"] in logged
    metrics = json.loads((folder / "metrics.json").read_text())
    outside = [(e["time"], e["event"]) for e in metrics["events"] if e["source"] == "timeline"]
    assert outside == [(33.0, "user_stop"), (38.0, "resume")]


def test_the_chair_brakes_to_a_stop_and_stays_for_the_pause(flown):
    result, *_ = flown
    t, v_cmd, v = result.time, result.command[:, 0], result.measured[:, 0]
    pause = (t >= 33.0 - 1e-9) & (t < 38.0 - 1e-9)
    assert np.all(v_cmd[pause] == 0.0)
    assert np.abs(v[(t >= 35.0) & (t < 38.0)]).max() < 0.005  # the drive brakes within 2 s
    assert v[(t > 33.0 - 0.15) & (t < 33.0)].max() > 0.2  # it was moving when stopped


SCENARIO4 = REPO_ROOT / "worlds" / "teknopark" / "scenario4.yaml"


def test_go_home_in_the_corridor_retraces_the_way_to_the_start_node_without_a_contact():
    result, metrics = run_scenario(load_scenario(SCENARIO4))
    assert result.success, result.reason
    assert result.contacts == []
    after = [e.event for e in result.events if e.time >= 33.0 and e.origin not in ("watching", "avoiding")]
    assert after[:3] == ["go_home", "home_planned", "start_turn"]
    assert after.count("start_doorway_passing") == 1 and after[-1] == "target_reached"
    x, y, _ = result.pose[-1]
    assert np.hypot(x - 1.5, y - 1.5) < 0.5  # node 1, where the run started
    assert "6" not in metrics.nodes_reached


def test_an_emergency_ends_the_run_in_the_users_failure_state():
    import dataclasses

    from ateks.chart.schema import TimedEvent

    scenario = load_scenario(SCENARIO3)
    spec = scenario.spec.model_copy(update={"events": [TimedEvent(at=4.0, event="emergency")]})
    result, _ = run_scenario(dataclasses.replace(scenario, spec=spec), kinect=(160, 120))
    assert not result.success
    assert result.reason.startswith("failure state 'emergency_stopped' after 'emergency'")
    assert result.time[-1] == pytest.approx(4.0)
