"""`--set OWNER.KEY=VALUE`: a parameter changed for one run or a sweep configuration, checked
before anything flies."""

import json

import pytest
from typer.testing import CliRunner

from ateks.cli import app
from ateks.files.resources import WORLDS
from ateks.overrides import parse_set, with_overrides
from ateks.scenario import load_scenario
from ateks.sweep.plan import grid

SCENARIO2 = WORLDS / "teknopark" / "scenario2.yaml"


def test_an_override_is_read_as_yaml_and_checked_against_its_owner():
    assert parse_set("turn.gain=1.5") == ("turn", "gain", 1.5)
    assert parse_set("turn.arc=false") == ("turn", "arc", False)
    assert parse_set("perception.d_max=2") == ("perception", "d_max", 2)
    for bad, says in [("gain=1", "OWNER.KEY=VALUE"), ("tunr.gain=1", "no behavior 'tunr'"),
                      ("turn.gian=1", "turn has no 'gian'"), ("turn.gain=fast", "valid number"),
                      ("perception.alpha=0", "greater than or equal to 1"),
                      ("turn.gain=[1", "not YAML")]:  # fmt: skip
        with pytest.raises(ValueError, match=says):
            parse_set(bad)


def test_overrides_apply_to_every_leg_over_its_own_params_and_to_perception():
    scenario = load_scenario(SCENARIO2)
    tuned = with_overrides(scenario, ["move_in_room.progress_time=50", "perception.d_max=2.0"])
    assert tuned.perception.d_max == 2.0 and scenario.perception.d_max == 2.5
    table_leg = tuned.mission.legs[6]  # its own params: route off, kept
    assert table_leg.params["move_in_room"] == {"route": False, "progress_time": 50}
    assert all(leg.params["move_in_room"]["progress_time"] == 50 for leg in tuned.mission.legs)
    assert with_overrides(scenario, []) is scenario
    with pytest.raises(ValueError, match="height_cut"):  # each fine alone, not together
        with_overrides(scenario, ["perception.floor_cut=1.5"])


def test_a_run_flies_with_the_override(tmp_path):
    done = CliRunner().invoke(app, ["-q", "run", "teknopark/scenario1", "--kinect", "160x120",
                                    "--set", "perception.v_max=0.3", "--json", "-"])  # fmt: skip
    assert done.exit_code == 0, done.output
    metrics = json.loads(done.stdout)
    assert metrics["success"] and 0.25 < metrics["max_abs_v"] <= 0.3 + 1e-9


def test_a_sweep_takes_overrides_as_an_axis_and_refuses_bad_ones(tmp_path):
    runs = grid(["a.yaml"], [0], [None], [()], [None], [(), ("turn.gain=2",)])
    assert runs[0].key != runs[1].key and runs[0].key == grid(["a.yaml"], [0], [None], [()])[0].key
    assert runs[1].config.label == "a turn.gain=2"
    assert runs[1].config.refly(4) == "ateks run a.yaml --seed 4 --set turn.gain=2"
    done = CliRunner().invoke(app, ["sweep", str(SCENARIO2), "--set", "turn.gian=2",
                                    "--out", str(tmp_path / "s")])  # fmt: skip
    assert done.exit_code == 2 and "turn has no 'gian'" in done.output
    spec = tmp_path / "sweep.yaml"
    spec.write_text(f"sweep: s\nscenarios: [{SCENARIO2}]\nsets:\n  - []\n  - [turn.gian=2]\n")
    done = CliRunner().invoke(app, ["check", str(spec)])
    assert done.exit_code == 2 and "sweep.yaml:5:" in done.output and "gian" in done.output


def test_a_goal_missions_replan_keeps_the_overrides():
    """The legs a replan writes (after a door failed) fly with the same --set as the first plan's."""
    scenario = load_scenario(WORLDS / "blocked_door" / "scenario.yaml")
    tuned = with_overrides(scenario, ["move_in_room.progress_time=50", "turn.gain=2"])
    assert all(leg.params["move_in_room"]["progress_time"] == 50 for leg in tuned.mission.legs)
    again = tuned.planner.fresh().replan((4.0, 2.5), "door-ac")
    assert again.doors == ["door-ab", "door-bc"]
    assert all(leg.params["move_in_room"]["progress_time"] == 50 and leg.params["turn"] == {"gain": 2}
               for leg in again.legs)  # fmt: skip
    plain = scenario.planner.fresh().replan((4.0, 2.5), "door-ac")
    assert all("move_in_room" not in leg.params for leg in plain.legs)  # the scenario is not changed
