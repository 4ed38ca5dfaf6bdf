"""The chart's safety region against an agent's arbitrary commands: random (v, w) in door legs,
where the Kinect keeps no memory and the rear and front corners swing where no sensor looks.
Before the plan's walls counted for reversing and turning, and the reverse speed a chair gaining
it may reach, these episodes backed a corner into a corridor wall."""

from __future__ import annotations

import numpy as np
import pytest

from ateks.gym.env import LegEnv


@pytest.fixture(scope="module")
def door_env():
    env = LegEnv("doorway_passing", max_seconds=30.0)
    yield env
    env.close()


@pytest.mark.parametrize("seed", [7, 21])
def test_random_commands_in_a_door_leg_never_touch_a_wall(door_env, seed):
    obs, _ = door_env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    costs = []
    while True:
        action = np.clip(rng.normal(0.0, 0.5, 2), -1.0, 1.0) * door_env.action_space.high
        obs, _, terminated, truncated, info = door_env.step(action.astype(np.float32))
        costs.append(info["cost"])
        if terminated or truncated:
            break
    assert sum(costs) == 0.0
    assert len(costs) > 100  # long enough to have backed and turned near the corridor's walls


def test_the_shipped_policy_never_touches_a_wall_under_the_safety_region():
    """The trained door policy drives slowly out of the door at a slant: before the plan's walls
    counted for forward motion too (and the jambs were in them corner to corner), its front
    corner ran into the wall across the corridor, and a side corner into the jamb, where no
    sensor looks (seeds 1018 and 1015, ``examples/doorway.onnx``)."""
    from ateks.files.resources import REPO_ROOT
    from ateks.learned.onnx_policy import load_policy

    policy = load_policy(REPO_ROOT / "examples" / "doorway.onnx")
    env = LegEnv("doorway_passing")
    try:
        for seed in (1018, 1015):
            obs, _ = env.reset(seed=seed)
            costs = []
            while True:
                obs, _, terminated, truncated, info = env.step(np.asarray(policy(obs), np.float32))
                costs.append(info["cost"])
                if terminated or truncated:
                    break
            assert sum(costs) == 0.0, (seed, info.get("reason"))
    finally:
        env.close()
