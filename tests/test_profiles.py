"""Profiles: the paper's method stands in for each behavior it has a variant of, per run, scenario
or leg, with params that belong to the class that runs; bad profiles are located input errors."""

import json

import pytest
from typer.testing import CliRunner

from ateks.behavior import registry
from ateks.chart.loader import load_chart
from ateks.cli import app
from ateks.files.diagnostics import InputError
from ateks.files.resources import REPO_ROOT
from ateks.mission import Leg
from ateks.plant import SimulatedPlant
from ateks.profiles import PROFILES, profile_problems, variants
from ateks.runner import Fault, Runner
from ateks.scenario import load_scenario
from ateks.sim import SimSpec, Simulation

TEKNOPARK = REPO_ROOT / "worlds" / "teknopark" / "world.yaml"
CHARTS = sorted((REPO_ROOT / "statecharts").glob("*.yaml"))
PAPER = variants("paper")


def test_the_paper_profile_stands_in_for_every_navigation_behavior():
    assert set(PAPER) == {"move_in_room", "follow_corridor", "doorway_passing", "turn", "parking",
                          "collision_avoidance"}  # fmt: skip
    assert variants("default") == {}
    for name, cls in PAPER.items():
        default = registry()[name]
        assert (cls.profile, cls.variant_of, cls.name) == ("paper", name, f"paper_{name}")
        assert set(cls.outcomes) <= set(default.outcomes)  # the chart routes what it raises
        assert cls.leg_needs == default.leg_needs


@pytest.mark.parametrize("chart", CHARTS, ids=lambda p: p.name)
@pytest.mark.parametrize("profile", PROFILES)
def test_every_shipped_chart_runs_under_every_profile(chart, profile):
    assert profile_problems(load_chart(chart), profile) == []


def runner_for(profile: str) -> Runner:
    scenario = load_scenario(REPO_ROOT / "worlds" / "teknopark" / "scenario1.yaml")
    plant = SimulatedPlant(Simulation(scenario.world, SimSpec(), seed=0))
    return Runner(scenario.chart, plant, scenario.mission, scenario.start, world=scenario.world,
                  profile=profile)  # fmt: skip


def test_a_legs_profile_wins_over_the_runs_and_params_follow_the_class_that_runs():
    turn, params = registry()["turn"], registry()["turn"].Params()
    runner = runner_for("default")
    assert runner._profiled(turn, params, Leg(kind="turn"))[0] is turn
    cls, chosen = runner._profiled(turn, params, Leg(kind="turn", profile="paper",
                                                     params={"paper_turn": {"tolerance_deg": 3.0},
                                                             "turn": {"gain": 2.0}}))  # fmt: skip
    assert cls is PAPER["turn"] and chosen.tolerance_deg == 3.0
    cls, chosen = runner_for("paper")._profiled(turn, params, Leg(kind="turn", profile="default",
                                                                  params={"turn": {"gain": 2.0}}))
    assert cls is turn and chosen.gain == 2.0
    with pytest.raises(Fault, match="paper_turn"):
        runner._profiled(turn, params, Leg(kind="turn", profile="paper",
                                           params={"paper_turn": {"gain": 2.0}}))  # fmt: skip


def write_scenario(tmp_path, **extra):
    text = {"name": "s", "world": str(TEKNOPARK), "chart": str(REPO_ROOT / "statecharts" / "ateks.yaml"),
            "start": {"node": 1}, "mission": [{"kind": "turn", "turn_by_deg": 90}], **extra}  # fmt: skip
    path = tmp_path / "scenario.yaml"
    path.write_text(json.dumps(text, indent=2))
    return path


def test_a_scenarios_profile_and_a_legs_are_checked_where_they_are_written(tmp_path):
    assert load_scenario(write_scenario(tmp_path, profile="paper")).spec.profile == "paper"
    with pytest.raises(InputError) as caught:
        load_scenario(write_scenario(tmp_path, profile="papier"))
    [problem] = caught.value.diagnostics
    assert problem.path == "profile" and "paper" in problem.message
    bad_params = [{"kind": "turn", "turn_by_deg": 90, "profile": "paper",
                   "params": {"paper_turn": {"gain": 2.0}}}]  # fmt: skip
    with pytest.raises(InputError) as caught:
        load_scenario(write_scenario(tmp_path, mission=bad_params))
    assert [d.path for d in caught.value.diagnostics] == ["mission.0.params.paper_turn.gain"]


def test_the_cli_refuses_an_unknown_profile_before_flying(tmp_path):
    done = CliRunner().invoke(app, ["run", str(write_scenario(tmp_path)), "--profile", "papier",
                                    "--out", str(tmp_path)])  # fmt: skip
    assert done.exit_code == 2 and "unknown profile" in done.output
    assert not list(tmp_path.glob("s-*"))


def test_the_default_run_folder_names_a_profile_other_than_the_default(tmp_path):
    from ateks.session import Outputs

    scenario = load_scenario(write_scenario(tmp_path))
    assert Outputs.default(scenario, 3, tmp_path).json.parent.name == "s-3"
    assert Outputs.default(scenario, 3, tmp_path, "paper").json.parent.name == "s-paper-3"
