"""The learned_policy behavior: a fixed tiny ONNX model flies a door leg of teknopark under the
chart's safety region, and a bad model is an `ateks check` error at its file:line:column."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from ateks.files.diagnostics import InputError
from ateks.files.resources import DEFAULT_CHART, DEFAULT_WORLD
from ateks.gym.chart import stand_in_chart, write_stand_in_chart
from ateks.learned.stand_in import SPEED_LEAD
from ateks.scenario import load_scenario
from ateks.session import run_scenario
from tests.gym.models import steering_model


def _door_scenario(folder: Path, chart: Path, start: str = "{node: 2, theta_deg: 90}") -> Path:
    path = folder / "scenario.yaml"
    path.write_text(f"name: learned-door\nworld: {DEFAULT_WORLD}\nchart: {chart}\nseed: 0\n"
                    f"start: {start}\ntime_limit: 40\n"
                    "mission:\n  - {kind: doorway_passing, door: door-a}\n")  # fmt: skip
    return path


def _chart(folder: Path, model: str | Path) -> Path:
    return write_stand_in_chart(folder / "chart.yaml", "doorway_passing", "learned_policy",
                                {"model": str(model)}, timeout=30.0)  # fmt: skip


def test_a_tiny_fixed_model_passes_door_a_and_its_commands_drive_the_chair(tmp_path):
    model = steering_model(tmp_path / "steer.onnx", speed=0.25, gain=1.5)
    result, _ = run_scenario(load_scenario(_door_scenario(tmp_path, _chart(tmp_path, model))), kinect=(160, 120))
    assert result.success, result.reason
    assert not result.contacts
    assert result.pose[-1, 1] > 6.0 + 0.55  # the rear is through door A (its centre line at y = 6)
    driven = [tick for tick in range(len(result.time)) if result.drivers[tick] == "doorway_passing"]
    assert len(driven) > 20
    # the model's v, once the chair's measured speed is within SPEED_LEAD of it; until then that lead
    assert result.command[driven[0], 0] == pytest.approx(SPEED_LEAD, abs=1e-9)
    steady = [t for t in driven[:-1] if result.measured[t, 0] > 0.25 - SPEED_LEAD]
    assert len(steady) > 15 and max(abs(result.command[t, 0] - 0.25) for t in steady) < 1e-6


def test_the_model_steers_the_chair_onto_the_goal(tmp_path):
    """Started 0.3 m right of node 2 and heading 20 degrees off the axis, the model's w (1.5 x the
    goal's lateral offset) turns the chair toward the far control point: it ends on the axis."""
    model = steering_model(tmp_path / "steer.onnx", speed=0.2, gain=1.5)
    scenario = load_scenario(_door_scenario(tmp_path, _chart(tmp_path, model), "{x: 4.15, y: 4.4, theta_deg: 100}"))
    result, _ = run_scenario(scenario, kinect=(160, 120))
    assert result.success, result.reason
    assert abs(result.pose[-1, 0] - 4.0) < 0.12


def test_a_relative_model_path_is_found_from_the_chart_file(tmp_path):
    (tmp_path / "models").mkdir()
    steering_model(tmp_path / "models" / "steer.onnx")
    chart = _chart(tmp_path, "models/steer.onnx")
    scenario = load_scenario(_door_scenario(tmp_path, chart))
    params = scenario.chart.behaviors["doorway_passing"][1]
    assert params.model == (tmp_path / "models" / "steer.onnx").resolve()


def _located(error: InputError, file: Path) -> str:
    text = str(error)
    assert f"{file}:" in text
    return text


def test_a_missing_model_is_a_located_check_error(tmp_path):
    chart = _chart(tmp_path, "nowhere.onnx")
    with pytest.raises(InputError) as caught:
        load_scenario(_door_scenario(tmp_path, chart))
    text = _located(caught.value, chart)
    line = next(i for i, row in enumerate(chart.read_text().splitlines(), 1) if "nowhere.onnx" in row)
    assert f"{chart}:{line}:" in text
    assert "nowhere.onnx not found" in text


def test_a_file_that_is_not_onnx_is_a_located_check_error(tmp_path):
    (tmp_path / "bad.onnx").write_bytes(b"not a model")
    chart = _chart(tmp_path, "bad.onnx")
    with pytest.raises(InputError) as caught:
        load_scenario(_door_scenario(tmp_path, chart))
    assert "is not an ONNX model" in _located(caught.value, chart)


def test_a_model_without_the_observation_inputs_is_a_located_check_error(tmp_path):
    steering_model(tmp_path / "odd.onnx", names=("goal", "speed"))
    chart = _chart(tmp_path, "odd.onnx")
    with pytest.raises(InputError) as caught:
        load_scenario(_door_scenario(tmp_path, chart))
    text = _located(caught.value, chart)
    assert "no input 'sectors'" in text and "an input 'speed'" in text


def test_a_model_for_another_sonar_ring_fails_the_leg_start_with_both_counts(tmp_path):
    steering_model(tmp_path / "six.onnx", sonars=6)
    result, _ = run_scenario(load_scenario(_door_scenario(tmp_path, _chart(tmp_path, "six.onnx"))), kinect=(160, 120))
    assert not result.success
    assert "input 'sonar' is [6], the observation's is [10]" in result.reason


def test_the_stand_in_chart_routes_where_the_door_compound_routed():
    base = yaml.safe_load(DEFAULT_CHART.read_text())
    chart = stand_in_chart(base, "doorway_passing", "learned_policy", {"model": "m.onnx"}, timeout=50.0)
    state = chart["states"]["mission"]["states"]["doorway_passing"]
    assert state["behavior"] == "learned_policy"
    assert state["params"] == {"leg": "doorway_passing", "model": "m.onnx"}
    assert state["outcomes"]["doorway_passing_accomplished"] == "decide"
    assert state["outcomes"]["timeout"] == [{"target": "replan", "when": "mission.replans_left > 0"},
                                            {"target": "mission_failed"}]  # fmt: skip
    assert "safety" in chart["states"]
    corridor = stand_in_chart(base, "follow_corridor", "learned_policy", {}, timeout=50.0, safety=False)
    assert corridor["states"]["mission"]["states"]["follow_corridor"]["outcomes"] == {
        "follow_corridor_accomplished": "decide", "timeout": "mission_failed"}
    assert "safety" not in corridor["states"]
    assert base["states"]["mission"]["states"]["doorway_passing"]["states"]  # the base is not changed


def test_a_timeout_replans_wherever_in_the_compound_a_phase_replanned():
    nested = {"states": {"mission": {"states": {
        "replan": {"behavior": "replan"},
        "doorway_passing": {"states": {"phases": {"states": {"deep": {"outcomes": {"gave_up": [{"target": "replan"}]}}}}},
                            "outcomes": {"done": "decide", "timeout": "mission_failed"}}}}}}  # fmt: skip
    state = stand_in_chart(nested, "doorway_passing", "learned_policy", {}, 10.0)["states"]["mission"]["states"]["doorway_passing"]
    assert state["outcomes"]["timeout"][0] == {"target": "replan", "when": "mission.replans_left > 0"}
    del nested["states"]["mission"]["states"]["doorway_passing"]["states"]["phases"]["states"]["deep"]["outcomes"]
    state = stand_in_chart(nested, "doorway_passing", "learned_policy", {}, 10.0)["states"]["mission"]["states"]["doorway_passing"]
    assert state["outcomes"]["timeout"] == "mission_failed"


def test_a_chart_without_the_state_is_refused():
    with pytest.raises(ValueError, match="no state states.mission.states.move_in_room"):
        stand_in_chart({"states": {"mission": {"states": {}}}}, "move_in_room", "x", {}, 1.0)
    with pytest.raises(ValueError, match="no policy stands in for 'turn'"):
        stand_in_chart({"states": {}}, "turn", "x", {}, 1.0)
