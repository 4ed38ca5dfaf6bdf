"""`ateks chart export --format scxml`: a chart other statechart tools can open, and one that
python-statemachine's own SCXML reader runs the way our compiled chart does."""

import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from statemachine.io import load
from typer.testing import CliRunner

from ateks.chart.loader import load_chart
from ateks.chart.runtime import ChartRuntime
from ateks.chart.scxml import ATEKS_NS, SCXML_NS, ecmascript, export_scxml
from ateks.cli import app
from ateks.files.resources import REPO_ROOT

ROUNDTRIP = Path(__file__).with_name("roundtrip.yaml")
S, A = f"{{{SCXML_NS}}}", f"{{{ATEKS_NS}}}"


def test_the_subset_that_maps_runs_the_same_in_python_statemachines_scxml_reader():
    """Compound, parallel, deep history, done, outside events, data guards and assignments."""
    chart = load_chart(ROUNDTRIP)
    theirs = load(export_scxml(chart), format="scxml")()
    ours = ChartRuntime(chart, lambda state: None, lambda state: None)
    events = ["mission_started", "start_move_in_room", "start_parking", "user_stop", "resume",
              "parking_accomplished", "start_turn", "turn_accomplished", "user_stop", "resume",
              "turn_accomplished", "turn_accomplished", "target_reached"]  # fmt: skip
    for event in events:
        origin = next((s for s in ours.active() if event in chart.nodes[s].spec.outcomes), None)
        ours.send(event, origin=origin)
        theirs.send(event)
        assert sorted(ours.active()) == sorted(s.id for s in theirs.configuration if s.id != "root"), event
        assert ours.scope.data["tries"] == theirs.model.tries, event
    assert "accomplished" in ours.active()


@pytest.mark.parametrize("path", sorted((REPO_ROOT / "statecharts").glob("*.yaml")), ids=lambda p: p.name)
def test_every_shipped_chart_exports_and_loads_in_python_statemachine(path):
    chart = load_chart(path)
    text = export_scxml(chart)
    root = ET.fromstring(text.split("\n", 1)[1])
    assert root.tag == f"{S}scxml" and root.get("name") == chart.name
    ids = {e.get("id") for e in root.iter() if e.tag in (f"{S}state", f"{S}final", f"{S}parallel")}
    assert set(chart.nodes) <= ids
    assert sorted(s.id for s in load(text, format="scxml")().configuration) == sorted(
        {"root", *ChartRuntime(chart, lambda s: None, lambda s: None).active()})


def test_what_scxml_lacks_rides_in_the_ateks_namespace():
    chart = load_chart(REPO_ROOT / "statecharts" / "ateks.yaml")
    root = ET.fromstring(export_scxml(chart).split("\n", 1)[1])
    by_id = {e.get("id"): e for e in root.iter()}
    door_pass = by_id["door_pass"]
    assert door_pass.get(f"{A}behavior") == "doorway_passing"
    assert door_pass.get(f"{A}params") == '{"phase": "pass"}'
    sent = door_pass.find(f"{S}onentry/{S}send")
    assert (sent.get("event"), sent.get("delay")) == ("timeout.door_pass", "40s")
    assert door_pass.find(f"{S}onexit/{S}cancel").get("sendid") == "timeout.door_pass"
    routes = {t.get("event"): t for t in door_pass.findall(f"{S}transition")}
    assert routes["misaligned"].get(f"{A}kind") == "outcome"
    assert routes["timeout.door_pass"].get("target") == "door_back_out"
    assert by_id["move_in_room"].find(f"{S}transition").get("event") == "done.state.move_in_room"
    assert by_id["mission_failed"].tag == f"{S}final"
    assert by_id["mission_failed"].get(f"{A}result") == "failure"
    assert by_id["safety"].get(f"{A}priority") == "100"


@pytest.mark.parametrize("guard, condition", [
    ("data.tries < 2 and not data.armed", "tries < 2 && !armed"),
    ("data.mode == 'calm' or data.n != 1", "mode === 'calm' || n !== 1"),
    ("leg.park and data.n > 0", None),
])  # fmt: skip
def test_guards_translate_to_ecmascript_where_the_datamodel_has_their_names(guard, condition):
    assert ecmascript(guard) == condition


def test_the_cli_writes_scxml_and_refuses_other_formats(tmp_path):
    out = tmp_path / "chart.scxml"
    result = CliRunner().invoke(app, ["chart", "export", str(ROUNDTRIP), "-o", str(out)])
    assert result.exit_code == 0, result.output
    assert out.read_text().startswith('<?xml version="1.0" encoding="UTF-8"?>\n<scxml')
    result = CliRunner().invoke(app, ["chart", "export", str(ROUNDTRIP), "--format", "xmi"])
    assert result.exit_code == 2 and "unknown format 'xmi'; use scxml" in result.output


RESTART = """
        chart: restart
        states:
          job:
            history: deep
            initial: first
            on: {pause: paused}
            states:
              first:
                behavior: turn
                outcomes: {turn_accomplished: job}
          paused:
            behavior: follow_corridor
            outcomes: {follow_corridor_accomplished: done}
            on: {resume: job}
          done: {final: true}
"""


def test_a_route_from_inside_a_history_compound_to_it_enters_it_afresh(tmp_path):
    from tests.chart.test_runner import chart_of

    chart = chart_of(tmp_path, RESTART)
    root = ET.fromstring(export_scxml(chart).split("\n", 1)[1])
    targets = {(state.get("id"), t.get("event")): t.get("target")
               for state in root.iter() for t in state.findall(f"{S}transition")}  # fmt: skip
    assert targets[("first", "turn_accomplished")] == "job"  # from inside: afresh
    assert targets[("paused", "resume")] == "H_job"  # from outside: through the history
