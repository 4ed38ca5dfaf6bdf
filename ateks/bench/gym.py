"""``ateks bench gym``: environment steps per second of ``envs`` environments of one id stepping
in subprocesses (Stable-Baselines3's ``SubprocVecEnv`` when it is installed, else Gymnasium's
``AsyncVectorEnv``, the same one-process-per-environment model), random actions, resets included;
and how many contacts those random actions made under the chart's safety region.
"""

from __future__ import annotations

import time

import numpy as np


def bench_gym(env_id: str = "ateks/Doorway-v0", envs: int = 8, seconds: float = 20.0,
              kinect: tuple[int, int] = (160, 120)) -> dict[str, float | str]:  # fmt: skip
    """``env_steps_per_s`` over ``seconds`` after a warm-up, the ``episodes`` that ended and the
    ``contacts`` among them (uniform random actions under the chart's safety region)."""
    vector, backend = _vector(env_id, envs, kinect)
    try:
        rng = np.random.default_rng(0)
        space = vector.action_space if backend.startswith("SB3") else vector.single_action_space
        low, high = np.tile(space.low, (envs, 1)), np.tile(space.high, (envs, 1))
        _reset(vector, backend)
        for _ in range(20):  # the kernels loaded in every process
            _step(vector, backend, low + rng.random(low.shape) * (high - low))
        steps, episodes, contacts, started = 0, 0, 0.0, time.perf_counter()
        while time.perf_counter() - started < seconds:
            ended, cost = _step(vector, backend, low + rng.random(low.shape) * (high - low))
            episodes, contacts, steps = episodes + int(np.sum(ended)), contacts + cost, steps + envs
        elapsed = time.perf_counter() - started
    finally:
        vector.close()
    return {"env_id": env_id, "vector": backend, "envs": envs, "kinect": f"{kinect[0]}x{kinect[1]}",
            "env_steps_per_s": steps / elapsed, "episodes": episodes, "contacts": int(contacts)}  # fmt: skip


def _vector(env_id: str, envs: int, kinect: tuple[int, int]):
    kwargs = {"threads": 1, "kinect": kinect}
    module_id = f"ateks.gym:{env_id}"  # every subprocess imports ateks.gym, which registers the ids
    try:
        from stable_baselines3.common.env_util import make_vec_env
        from stable_baselines3.common.vec_env import SubprocVecEnv
    except ImportError:
        import gymnasium

        vector = gymnasium.vector.AsyncVectorEnv([lambda: gymnasium.make(module_id, **kwargs)] * envs)
        return vector, "gymnasium AsyncVectorEnv"
    return make_vec_env(module_id, n_envs=envs, seed=0, vec_env_cls=SubprocVecEnv, env_kwargs=kwargs), "SB3 SubprocVecEnv"


def _reset(vector, backend: str) -> None:
    if backend.startswith("SB3"):
        vector.reset()
    else:
        vector.reset(seed=0)


def _step(vector, backend: str, actions: np.ndarray) -> tuple[np.ndarray, float]:
    """One step of every environment: which ones ended an episode, and their contacts."""
    if backend.startswith("SB3"):
        _, _, done, infos = vector.step(actions.astype(np.float32))
        return done, float(sum(info["cost"] for info in infos))
    _, _, terminated, truncated, infos = vector.step(actions.astype(np.float32))
    return terminated | truncated, float(np.sum(infos["cost"]))
