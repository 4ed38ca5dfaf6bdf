"""The shipped example: its chart is what stand_in_chart writes, its scenario checks (the model
loads and takes the observation), and the policy it ships drives Scenario 1's first door leg.
What that policy reaches is measured by ``ateks bench learned`` (docs/learning.md), not here."""

from __future__ import annotations

import yaml

from ateks.files.resources import DEFAULT_CHART, REPO_ROOT
from ateks.gym.chart import stand_in_chart
from ateks.scenario import load_scenario
from ateks.session import run_scenario

EXAMPLES = REPO_ROOT / "examples"


def test_the_example_chart_is_the_built_in_one_with_its_door_state_stood_in_for():
    written = yaml.safe_load((EXAMPLES / "doorway_learned_chart.yaml").read_text())
    assert written == stand_in_chart(yaml.safe_load(DEFAULT_CHART.read_text()), "doorway_passing", "learned_policy",
                                     {"model": "doorway.onnx"}, timeout=60.0)  # fmt: skip


def test_the_shipped_policy_drives_scenario_1s_door_leg():
    scenario = load_scenario(EXAMPLES / "doorway_learned.yaml")
    params = scenario.chart.behaviors["doorway_passing"][1]
    assert params.model == (EXAMPLES / "doorway.onnx").resolve() and params.leg == "doorway_passing"
    result, _ = run_scenario(scenario, kinect=(160, 120))
    driven = [t for t, driver in enumerate(result.drivers) if driver == "doorway_passing"]
    assert len(driven) > 20 and max(result.command[t, 0] for t in driven) > 0.1
