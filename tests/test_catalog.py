"""`ateks behaviors`: every installed behavior with its package, outcomes and parameters; and
`ateks check --list-events`."""

import json
import os
import subprocess
import sys

from typer.testing import CliRunner

from ateks.behavior import registry
from ateks.cli import app
from ateks.files.resources import REPO_ROOT
from tests.chart.test_plugins import install_plugin


def listed(*args):
    result = CliRunner().invoke(app, ["behaviors", *args])
    return result.exit_code, result.output


def test_the_json_lists_every_installed_behavior_with_every_parameter():
    code, output = listed("--json")
    assert code == 0
    entries = {entry["name"]: entry for entry in json.loads(output)}
    assert set(entries) == set(registry())
    for name, cls in registry().items():
        parameters = entries[name]["parameters"]
        assert [p["name"] for p in parameters] == list(cls.Params.model_fields)
        defaults = cls.Params.model_construct()  # a required param (a model file) has none
        for item in parameters:
            assert item["required"] == cls.Params.model_fields[item["name"]].is_required()
            if not item["required"]:
                assert item["default"] == json.loads(json.dumps(getattr(defaults, item["name"]), default=str))
    turn = {p["name"]: p for p in entries["turn"]["parameters"]}
    assert turn["tolerance_deg"]["type"] == "number" and turn["tolerance_deg"]["bounds"] == "> 0"
    assert turn["manoeuvre_depth"]["type"] == "integer" and turn["manoeuvre_depth"]["bounds"] == ">= 1"
    assert entries["turn"]["package"] == "ateks" and entries["turn"]["outcomes"] == ["turn_accomplished"]
    assert entries["collision_avoidance"]["outcomes"] == ["collision_imminent", "path_clear", "escape_failed"]
    assert entries["collision_avoidance"]["priority"] == 100
    assert entries["doorway_passing"]["leg_needs"] == ["door"]
    model = {p["name"]: p for p in entries["learned_policy"]["parameters"]}["model"]
    assert model["required"] and model["default"] is None
    mode = {p["name"]: p for p in entries["collision_avoidance"]["parameters"]}["mode"]
    assert mode["type"] == "one of watch, avoid, escape"


def test_one_behavior_in_text_and_an_unknown_one_with_a_suggestion():
    code, output = listed("turn")
    assert code == 0 and output.startswith("turn (ateks ")
    assert "outcomes: turn_accomplished; priority 0" in output and "tolerance_deg" in output
    assert "``" not in output and ":func:" not in listed("go_home")[1]
    code, output = listed("trun")
    assert code == 2 and "no behavior 'trun' is installed" in output and "did you mean 'turn'?" in output


def test_a_third_party_behavior_is_listed_with_its_package(tmp_path):
    site = tmp_path / "site"
    site.mkdir()
    install_plugin(site)
    done = subprocess.run([sys.executable, "-c", "from ateks.cli import app; app()", "behaviors",
                           "wiggle", "--json"], env={**os.environ, "PYTHONPATH": str(site)},
                          capture_output=True, text=True)  # fmt: skip
    assert done.returncode == 0, done.stderr
    (entry,) = json.loads(done.stdout)
    assert (entry["package"], entry["version"], entry["outcomes"]) == ("wiggle-plugin", "1.0", ["wiggled"])
    assert entry["description"] == "Turns left and right, then reports it wiggled."


def test_check_lists_a_charts_events_and_a_scenarios_charts():
    result = CliRunner().invoke(app, ["check", "--list-events",
                                      str(REPO_ROOT / "worlds" / "teknopark" / "scenario3.yaml")])
    assert result.exit_code == 0, result.output
    assert "  outside events (a timeline, --event, Runner.send, emit:):" in result.output
    assert "    user_stop: flying -> paused; riding -> stopped" in result.output
    assert "    done: move_in_room -> decide; doorway_passing -> decide" in result.output
    plain = CliRunner().invoke(app, ["check", "--list-events", str(REPO_ROOT / "statecharts" / "ateks.yaml")])
    assert "  outside events (a timeline, --event, Runner.send, emit:):\n    none\n" in plain.output
