"""Train PPO on ateks/Doorway-v0 and export the policy to ONNX for the learned_policy behavior.

    pip install -e ".[rl]"            # stable-baselines3, torch, onnx (docs/learning.md)
    python examples/train_doorway.py --steps 400000 --out examples/doorway.onnx
    ateks run examples/doorway_learned.yaml

Eight environments step in subprocesses (one numba thread each) at 160x120; the chart's safety
region watches the agent in training as it will in flight. The exported model takes the
observation's five arrays (ateks.learned.layout.KEYS) and gives the policy's mean action (v, w).
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path


def train(steps: int, envs: int, seed: int, log: Path | None):
    import torch
    from gymnasium.wrappers import RescaleAction
    from stable_baselines3 import PPO
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import SubprocVecEnv

    # "module:id": each subprocess imports ateks.gym, which registers the ids. The policy acts in
    # [-1, 1] (RescaleAction), where PPO's Gaussian starts sensibly wide; export() scales back.
    vector = make_vec_env("ateks.gym:ateks/Doorway-v0", n_envs=envs, seed=seed, vec_env_cls=SubprocVecEnv,
                          env_kwargs={"threads": 1, "max_seconds": 40.0},
                          wrapper_class=RescaleAction, wrapper_kwargs={"min_action": -1.0, "max_action": 1.0})  # fmt: skip
    torch.set_num_threads(1)  # the two cores are the environments'
    model = PPO("MultiInputPolicy", vector, n_steps=256, batch_size=512, n_epochs=5, gamma=0.99,
                learning_rate=3e-4, ent_coef=0.001, seed=seed, device="cpu", verbose=1,
                policy_kwargs={"log_std_init": -1.0},
                tensorboard_log=None if log is None else str(log))  # fmt: skip
    started = time.perf_counter()
    model.learn(total_timesteps=steps, progress_bar=False)
    vector.close()
    print(f"trained {steps} steps in {time.perf_counter() - started:.0f} s")
    return model


def export(model, path: Path) -> Path:
    """The policy's deterministic action, clipped to [-1, 1] and scaled to the chair's (v, w), as
    an ONNX graph of the observation's arrays."""
    import torch

    from ateks.learned.layout import KEYS, action_bounds
    from ateks.perception import PerceptionParams

    low, high = (torch.tensor(bound) for bound in action_bounds(PerceptionParams()))

    class MeanAction(torch.nn.Module):
        def __init__(self, policy):
            super().__init__()
            self.policy = policy

        def forward(self, *arrays):
            features = self.policy.extract_features(dict(zip(KEYS, arrays, strict=True)),
                                                    self.policy.pi_features_extractor)  # fmt: skip
            mean = self.policy.action_net(self.policy.mlp_extractor.forward_actor(features))
            return low + (torch.clamp(mean, -1.0, 1.0) + 1.0) / 2.0 * (high - low)

    space = model.observation_space
    examples = tuple(torch.zeros((1, *space[key].shape)) for key in KEYS)
    torch.onnx.export(MeanAction(model.policy).eval(), examples, str(path), input_names=list(KEYS),
                      output_names=["action"], dynamic_axes={k: {0: "batch"} for k in (*KEYS, "action")},
                      opset_version=17, dynamo=False)  # fmt: skip
    return path


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--steps", type=int, default=400_000, help="environment steps to train for")
    parser.add_argument("--envs", type=int, default=8, help="environments in the SubprocVecEnv")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", type=Path, default=Path(__file__).with_name("doorway.onnx"))
    parser.add_argument("--log", type=Path, default=None, help="a TensorBoard folder")
    args = parser.parse_args()
    model = train(args.steps, args.envs, args.seed, args.log)
    model.save(args.out.with_suffix(".zip"))
    print(f"exported {export(model, args.out)}")


if __name__ == "__main__":
    main()
