"""A scenario's timeline of outside events and ``ateks run --event``: checked before the run,
sent at their time, recorded in the metrics."""

import json

import pytest
from typer.testing import CliRunner

from ateks.cli import app
from ateks.files.resources import REPO_ROOT
from ateks.scenario import load_scenario
from tests.test_mission_and_scenario import TEKNOPARK

SHIPPED = (REPO_ROOT / "statecharts" / "ateks.yaml").read_text()


def abortable_chart(tmp_path):
    """The shipped chart with one outside route: ``abort`` fails the mission from anywhere in it."""
    text = SHIPPED.replace("    initial: start_mission\n",
                           "    initial: start_mission\n    on: {abort: mission_failed}\n", 1)
    path = tmp_path / "chart.yaml"
    path.write_text(text)
    return path


def scenario(tmp_path, **extra):
    fields = {"name": "s", "world": str(TEKNOPARK), "chart": str(abortable_chart(tmp_path)),
              "start": {"node": 1}, "mission": [{"kind": "move_in_room", "node": 2}], **extra}
    path = tmp_path / "scenario.yaml"
    path.write_text(json.dumps(fields, indent=2))
    return path


def test_timeline_events_are_checked_against_the_charts_on_routes(tmp_path):
    path = scenario(tmp_path, events=[{"at": 2.0, "event": "abort"},
                                      {"at": 3.0, "event": "abrot", "data": {"speed": 1}}])
    result = CliRunner().invoke(app, ["check", str(path)])
    assert result.exit_code == 2
    assert (f"{path}:21:16: events.1.event: chart 'ateks' routes no 'abrot' under on: "
            "(routed: abort)") in result.output
    assert f"{path}:23:9: events.1.data.speed: the chart declares no data key 'speed'" in result.output
    late = CliRunner().invoke(app, ["check", str(scenario(tmp_path, events=[{"at": 90000, "event": "abort"}]))])
    assert late.exit_code == 2 and "events.0.at: Input should be less than or equal to 86400" in late.output


def test_a_timeline_is_loaded_in_time_order_with_its_data(tmp_path):
    path = scenario(tmp_path, events=[{"at": 2.0, "event": "abort"}])
    loaded = load_scenario(path)
    assert [(e.at, e.event) for e in loaded.spec.events] == [(2.0, "abort")]


def test_run_event_sends_an_outside_event_that_the_metrics_record(tmp_path):
    metrics = tmp_path / "metrics.json"
    result = CliRunner().invoke(app, ["run", str(scenario(tmp_path)), "--kinect", "160x120",
                                      "--event", "1.5:abort", "--json", str(metrics)])
    assert result.exit_code == 1, result.output
    assert "failure state 'mission_failed' after 'abort'" in result.output
    recorded = json.loads(metrics.read_text())
    outside = [e for e in recorded["events"] if e["source"] != "outcome"]
    assert outside == [{"time": 1.5, "event": "abort", "origin": None, "source": "timeline"}]
    assert recorded["sim_time"] == pytest.approx(1.5)


def test_run_event_is_refused_before_the_run_when_bad(tmp_path):
    path = scenario(tmp_path)
    unrouted = CliRunner().invoke(app, ["run", str(path), "--event", "1:abrot"])
    assert unrouted.exit_code == 2
    assert "--event 1:abrot: chart 'ateks' routes no 'abrot' under on: (routed: abort)" in unrouted.output
    malformed = CliRunner().invoke(app, ["run", str(path), "--event", "soon:abort"])
    assert malformed.exit_code == 2 and "write SECONDS:EVENT" in malformed.output
