"""`ateks bench learned` and `ateks bench gym`: what they fly and count, and their bad input."""

from __future__ import annotations

from pathlib import Path

from typer.testing import CliRunner

from ateks.bench.gym import bench_gym
from ateks.bench.learned import LearnedCase, LearnedOutcome, cases, fly, summarise
from ateks.bench.nav import NavCase
from ateks.cli import app
from tests.gym.models import steering_model


def test_a_learned_mission_counts_the_legs_it_started_and_passed(tmp_path):
    model = steering_model(tmp_path / "steer.onnx")
    learned, builtin = cases([NavCase("office", 0, kinect=(160, 120))], model, "doorway_passing")
    assert learned.learned and not builtin.learned
    flown = fly(learned)
    assert (flown.legs, flown.passed) == (2, 2) and flown.success and not flown.contact
    assert learned.command() == (f"ateks bench learned --model {model} --leg doorway_passing "
                                 "--set office --count 1 --seed 0 --kinect 160x120")  # fmt: skip


def _outcome(learned: bool, success: bool, legs: int, passed: int, contact: bool = False) -> LearnedOutcome:
    case = LearnedCase(NavCase("office", 0), Path("m.onnx"), "doorway_passing", learned)
    return LearnedOutcome(case, success, contact, "", 10.0, legs, passed)


def test_the_summary_keeps_the_two_sides_apart():
    figures = summarise([_outcome(True, True, 2, 2), _outcome(True, False, 2, 1, contact=True),
                         _outcome(False, True, 2, 2), _outcome(False, True, 1, 1)])  # fmt: skip
    assert figures["learned_success_rate"] == 0.5 and figures["learned_contact_rate"] == 0.5
    assert figures["learned_legs"] == 4 and figures["learned_leg_pass_rate"] == 0.75
    assert figures["builtin_success_rate"] == 1.0 and figures["builtin_leg_pass_rate"] == 1.0


def test_a_side_that_started_no_leg_passed_none():
    figures = summarise([_outcome(True, False, 0, 0), _outcome(False, True, 2, 2)])
    assert figures["learned_legs"] == 0 and figures["learned_leg_pass_rate"] == 0.0


def test_a_learned_leg_that_never_moves_times_out_after_60_s(tmp_path):
    from tests.gym.models import steering_model as standing

    model = standing(tmp_path / "stand.onnx", speed=0.0, gain=0.0)
    flown = fly(LearnedCase(NavCase("office", 0, kinect=(160, 120)), model, "doorway_passing", True))
    assert (flown.legs, flown.passed) == (1, 0) and not flown.success and not flown.contact
    assert "after 'timeout' in 'doorway_passing'" in flown.reason
    assert 60.0 < flown.sim_time < 60.0 + 20.0  # the room leg before it took under 20 s


def test_the_gym_bench_steps_environments_in_subprocesses():
    figures = bench_gym("ateks/Corridor-v0", envs=2, seconds=1.0)
    assert figures["envs"] == 2 and figures["kinect"] == "160x120"
    assert figures["env_steps_per_s"] > 10 and figures["contacts"] >= 0


def test_bad_bench_input_is_a_message_not_a_traceback(tmp_path):
    runner = CliRunner()
    missing = runner.invoke(app, ["bench", "learned", "--model", str(tmp_path / "none.onnx")])
    assert missing.exit_code == 2 and "none.onnx not found" in missing.output
    assert "Traceback" not in missing.output
    wrong = runner.invoke(app, ["bench", "gym", "--id", "ateks/Nowhere-v0"])
    assert wrong.exit_code == 2 and "ateks/Doorway-v0" in wrong.output


def test_without_stable_baselines3_the_gym_bench_uses_gymnasiums_vector(monkeypatch):
    import sys

    sb3 = [name for name in sys.modules if name.split(".")[0] == "stable_baselines3"]
    for name in {"stable_baselines3", "stable_baselines3.common", *sb3}:  # as in an install without [rl]
        monkeypatch.setitem(sys.modules, name, None)
    figures = bench_gym("ateks/Corridor-v0", envs=2, seconds=1.0)
    assert figures["vector"] == "gymnasium AsyncVectorEnv" and figures["env_steps_per_s"] > 10
