"""Fly an exported door policy's mean action on ateks/Doorway-v0 episodes; print its rates.

    python examples/eval_doorway.py --model examples/doorway.onnx --seeds 1000-1039

Each episode is one doorway_passing leg of a generated office floor (the environment's seed picks
the floor), flown until it ends; it prints ``episodes:``, ``success_rate:`` and
``contact_rate:``, then each episode that did not succeed with its seed.
"""

from __future__ import annotations

import argparse
from pathlib import Path


def evaluate(model: Path, seeds: range) -> dict[str, float]:
    import gymnasium
    import numpy as np

    import ateks.gym  # noqa: F401  (registers the environments)
    from ateks.learned.onnx_policy import load_policy

    policy = load_policy(model)
    env = gymnasium.make("ateks/Doorway-v0")
    successes, contacts = 0, 0
    for seed in seeds:
        observation, _ = env.reset(seed=seed)
        while True:
            observation, _, terminated, truncated, info = env.step(np.asarray(policy(observation), np.float32))
            if terminated or truncated:
                break
        successes += bool(info["success"])
        contacts += bool(info["cost"])
        if not info["success"]:
            print(f"seed {seed}: {'contact' if info['cost'] else 'not accomplished'} at {info['time']:.1f} s")
    env.close()
    return {"episodes": len(seeds), "success_rate": successes / len(seeds), "contact_rate": contacts / len(seeds)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--model", type=Path, default=Path(__file__).with_name("doorway.onnx"))
    parser.add_argument("--seeds", default="1000-1039", help="first-last, inclusive")
    args = parser.parse_args()
    first, last = (int(part) for part in args.seeds.split("-"))
    for name, value in evaluate(args.model, range(first, last + 1)).items():
        print(f"{name}: {value:g}")


if __name__ == "__main__":
    main()
