"""ateks.gym's environments: Gymnasium's API checks, seeded episodes, the chart's safety region
around the agent, the reward's terms, vectors of environments and the rgb_array frame."""

from __future__ import annotations

import subprocess
import sys
import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import ateks.gym
from ateks.gym.env import REWARD, LegEnv


def _toward_goal(obs) -> np.ndarray:
    """Turn toward the near control point until 0.25 m from it, then toward the goal; drive
    when facing it within 20 degrees."""
    near = obs["points"][0]
    aim = near if np.hypot(*near) > 0.25 and near[0] > 0 else obs["goal"]
    bearing = np.arctan2(aim[1], aim[0])
    return np.array([0.3 if abs(bearing) < 0.35 else 0.0, np.clip(1.5 * bearing, -0.4, 0.4)], np.float32)


@pytest.fixture(scope="module")
def door_env():
    env = LegEnv("doorway_passing")
    yield env
    env.close()


@pytest.mark.parametrize("env_id", sorted(ateks.gym.ENVIRONMENTS))
def test_every_registered_id_passes_gymnasiums_checker(env_id):
    env = gymnasium.make(env_id, render_mode="rgb_array")
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a checker warning is a failure here
        check_env(env.unwrapped)
    env.close()


def test_make_from_a_fresh_interpreter_finds_the_ids_through_the_module_path():
    code = ("import gymnasium; env = gymnasium.make('ateks.gym:ateks/Corridor-v0'); "
            "obs, info = env.reset(seed=1); print(sorted(obs), info['success']); env.close()")  # fmt: skip
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert "['goal', 'points', 'sectors', 'sonar', 'velocity'] False" in done.stdout


def _episode(env, seed: int, steps: int) -> list:
    obs, info = env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    trace = [(info["world_seed"], *(obs[k].tobytes() for k in sorted(obs)))]
    for _ in range(steps):
        obs, reward, terminated, truncated, info = env.step(env.action_space.low + rng.random(2) * (
            env.action_space.high - env.action_space.low))  # fmt: skip
        trace.append((reward, terminated, truncated, *(obs[k].tobytes() for k in sorted(obs))))
        if terminated or truncated:
            break
    return trace


def test_a_seeded_random_policy_episode_is_the_same_episode_again(door_env):
    first = _episode(door_env, 11, 60)
    again = _episode(door_env, 11, 60)
    assert first == again
    assert _episode(door_env, 12, 5)[0][0] != first[0][0]  # another seed, another world


def test_driving_at_the_goal_passes_the_door_and_ends_the_episode_with_success(door_env):
    obs, info = door_env.reset(seed=1)
    assert not info["success"]
    total, steps = 0.0, 0
    while True:
        obs, reward, terminated, truncated, info = door_env.step(_toward_goal(obs))
        total, steps = total + reward, steps + 1
        if terminated or truncated:
            break
    assert terminated and not truncated
    assert info["success"] and info["cost"] == 0.0
    assert reward > REWARD["success"] - 1.0
    assert total > reward  # the progress paid on the way in outweighs the time and clearance costs
    with pytest.raises(RuntimeError, match="call reset"):
        door_env.step(np.zeros(2, np.float32))


def test_progress_is_rewarded_and_standing_still_costs_time(door_env):
    obs, _ = door_env.reset(seed=1)
    _, standing, *_ = door_env.step(np.zeros(2, np.float32))
    _, standing, *_ = door_env.step(np.zeros(2, np.float32))
    assert standing == pytest.approx(-REWARD["time"], abs=0.02)
    gains = []
    for _ in range(40):
        obs, reward, *_ = door_env.step(_toward_goal(obs))
        gains.append(reward)
    assert sum(gains) > 0.3  # turned toward the near point, then 0.3 m/s at it: 0.03 m a step


def _drive_straight(env, seed: int) -> tuple[list[float], dict, bool, bool]:
    obs, _ = env.reset(seed=seed)
    costs = []
    while True:
        obs, reward, terminated, truncated, info = env.step(np.array([0.5, 0.0], np.float32))
        costs.append(info["cost"])
        if terminated or truncated:
            return costs, info, terminated, truncated


def test_without_the_safety_region_driving_into_a_wall_is_a_contact_with_cost_one():
    env = LegEnv("move_in_room", safety=False, max_seconds=40.0)
    costs, info, terminated, _ = _drive_straight(env, 3)
    env.close()
    assert terminated and not info["success"]
    assert costs[-1] == 1.0 and sum(costs) == 1.0
    assert info["reason"].startswith("collision with ")


def test_the_contact_step_pays_the_contact_penalty():
    env = LegEnv("move_in_room", safety=False, max_seconds=40.0)
    env.reset(seed=3)
    while True:
        _, reward, terminated, truncated, info = env.step(np.array([0.5, 0.0], np.float32))
        if terminated or truncated:
            break
    env.close()
    assert info["cost"] == 1.0 and reward == pytest.approx(-REWARD["contact"], abs=0.2)


def test_turning_onto_the_doors_axis_is_paid_and_turning_off_it_costs():
    env = LegEnv("doorway_passing")
    obs, _ = env.reset(seed=1)
    off_axis = float(np.arctan2(*(obs["points"][1] - obs["points"][0])[::-1]))  # the axis's bearing
    toward = np.array([0.0, np.sign(off_axis) * 0.3], np.float32)
    onto = sum(env.step(toward)[1] for _ in range(8))
    away = sum(env.step(-toward)[1] for _ in range(8))
    env.close()
    assert abs(off_axis) > 0.1
    assert onto > 0.0 > away + 8 * REWARD["time"]


def test_what_the_runner_raises_is_raised_by_step(door_env):
    door_env.reset(seed=2)

    def broken(v, w):
        raise RuntimeError("the plant broke")

    door_env._plant.step = broken
    with pytest.raises(RuntimeError, match="the plant broke"):
        door_env.step(np.zeros(2, np.float32))
    door_env.reset(seed=2)  # and the environment flies again


def test_the_charts_safety_region_keeps_the_same_agent_off_the_wall():
    env = LegEnv("move_in_room", max_seconds=40.0)
    costs, info, _, _ = _drive_straight(env, 3)
    env.close()
    assert sum(costs) == 0.0 and not info["success"]


def test_an_episode_is_truncated_after_max_seconds():
    env = LegEnv("follow_corridor", max_seconds=2.0)
    env.reset(seed=2)
    steps, terminated, truncated = 0, False, False
    while not (terminated or truncated) and steps < 30:
        _, _, terminated, truncated, _ = env.step(np.zeros(2, np.float32))
        steps += 1
    env.close()
    assert truncated and not terminated and steps == 20


def test_rgb_array_draws_the_chair_in_the_middle_of_the_frame():
    env = gymnasium.make("ateks/Doorway-v0", render_mode="rgb_array")
    env.reset(seed=4)
    frame = env.render()
    env.close()
    assert frame.shape == (400, 400, 3) and frame.dtype == np.uint8
    assert env.metadata["render_fps"] == 10  # a step is one 0.1 s control period
    middle = frame[190:210, 190:210].reshape(-1, 3).astype(int)
    orange = (middle[:, 0] > 200) & (middle[:, 1] > 100) & (middle[:, 1] < 180) & (middle[:, 2] < 80)
    assert orange.mean() > 0.5


def test_environments_step_together_in_subprocesses():
    envs = gymnasium.vector.AsyncVectorEnv([lambda: gymnasium.make("ateks/Doorway-v0", threads=1)] * 2)
    obs, _ = envs.reset(seed=[1, 2])
    assert obs["sonar"].shape == (2, 10) and not np.array_equal(obs["goal"][0], obs["goal"][1])
    obs, rewards, *_ = envs.step(np.zeros((2, 2), np.float32))
    envs.close()
    assert rewards.shape == (2,) and np.isfinite(rewards).all()


def test_a_bad_leg_or_render_mode_is_refused():
    with pytest.raises(ValueError, match="leg must be one of"):
        LegEnv("turn")
    with pytest.raises(ValueError, match="render_mode"):
        LegEnv("doorway_passing", render_mode="human")


def test_reset_can_fly_a_given_world_and_says_when_it_has_no_such_leg():
    env = LegEnv("doorway_passing")
    _, info = env.reset(seed=3, options={"world_seed": 17})
    assert info["world_seed"] == 17 and info["scenario"].startswith("office-17-doorway_passing-")
    env.close()
    corridor = LegEnv("follow_corridor")
    with pytest.raises(RuntimeError, match="office world 0 has no follow_corridor leg"):  # two rooms side by side
        corridor.reset(seed=0, options={"world_seed": 0})
    corridor.close()
    with pytest.raises(RuntimeError, match="20 clutter worlds in a row have no doorway_passing leg"):
        LegEnv("doorway_passing", family="clutter")


def test_the_reward_docs_say_the_rewards_terms():
    from ateks.files.resources import REPO_ROOT

    docs = (REPO_ROOT / "docs" / "learning.md").read_text().split("## Reward", 1)[1].split("\n## ", 1)[0]
    r = REWARD
    for text in (f"`+{r['progress']}` per metre", f"`+{r['alignment']}` per unit of alignment",
                 f"`-{r['time']}` per step", f"`-{r['clearance']}` times how far the sensed clearance is inside {r['near']} m",
                 f"`+{r['success']:g}` when the leg is accomplished", f"`-{r['contact']:g}` on a contact",
                 f"`-{r['failure']:g}` when the chart fails the leg"):  # fmt: skip
        assert text in docs


def test_a_runner_thread_that_ends_without_a_word_is_an_error_not_a_hang():
    from ateks.gym.bridge import Bridge

    bridge = Bridge()
    bridge.thread = __import__("threading").Thread(target=lambda: None)
    bridge.thread.start()
    bridge.thread.join()
    with pytest.raises(RuntimeError, match="ended without its last word"):
        bridge.receive()
