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
