"""The shipped example: its chart is what stand_in_chart writes, its scenario checks, and the
trained policy it ships flies Scenario 1's two doors under the chart's safety region."""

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


def test_the_shipped_policy_flies_scenario_1_through_both_doors_without_a_contact():
    scenario = load_scenario(EXAMPLES / "doorway_learned.yaml")
    result, _ = run_scenario(scenario, kinect=(160, 120))
    assert [e.event for e in result.events].count("doorway_passing_accomplished") == 2
    assert result.success and not result.contacts, result.reason
