"""Draw one test run of every built-in behavior over its test world (for docs/behaviors.md).

python -m tests.behaviors.figures -o docs/figures
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from ateks.files.resources import DEFAULT_CHART  # noqa: E402
from ateks.geometry import Pose2D  # noqa: E402
from ateks.record.worldmap import draw_world  # noqa: E402
from ateks.sim.world import WorldFile  # noqa: E402
from tests.behaviors import (  # noqa: E402
    test_collision_avoidance,
    test_doorway_passing,
    test_follow_corridor,
    test_move_in_room,
    test_parking,
    test_turn,
)
from tests.behaviors.harness import fly  # noqa: E402

RUNS = {
    "turn": (test_turn.ROOM, [{"kind": "turn", "turn_by_deg": 180}], Pose2D(0, 0, 0.3), False),
    "move_in_room": (test_move_in_room.ROOM, [{"kind": "move_in_room", "node": "goal"}],
                     Pose2D(0, 0, 0), True),
    "parking": (test_parking.ROOM, [{"kind": "parking", "node": "spot", "park": "south",
                                     "park_gap": 0.3}], Pose2D(0.0, 2.0, -0.6), True),
    "doorway_passing": (test_doorway_passing.door_world(), test_doorway_passing.LEG,
                        Pose2D(-1.5, -2.5, math.radians(45)), True),
    "follow_corridor": (test_follow_corridor.CORRIDOR, [{"kind": "follow_corridor", "corridor": "c"}],
                        Pose2D(0.0, 0.3, 0.1), True),
    "collision_avoidance": (test_collision_avoidance.OPEN, [{"kind": "move_in_room", "node": "far"}],
                            Pose2D(0, 0, 0), True),
}  # fmt: skip


def draw(name: str, directory: Path) -> Path:
    world, legs, start, safety = RUNS[name]
    behavior = "move_in_room" if name == "collision_avoidance" else name
    spawner = None
    if name == "collision_avoidance":
        spawner = test_collision_avoidance.BoxAhead()
        world = {**world}
    result, sim = _fly(world, legs, start, behavior, safety, spawner)
    fig, ax = plt.subplots(figsize=(8, 5))
    shown = WorldFile.model_validate({"name": name, **world})
    draw_world(ax, shown, epsilon=None)
    if spawner is not None and spawner.spawned_at is not None:
        for k in range(len(sim.kinect.obstacles) - 1, len(sim.obstacles) - 1, -1):
            corners = sim.kinect.obstacles.rect_corners(k)
            ax.fill(
                corners[:, 0],
                corners[:, 1],
                color="tab:orange",
                alpha=0.7,
                label="box that appears",
            )
    ax.plot(result.pose[:, 0], result.pose[:, 1], color="tab:blue", lw=1.5, label="path")
    avoiding = [d == "avoiding" for d in result.drivers]
    if any(avoiding):
        ax.plot(result.pose[avoiding, 0], result.pose[avoiding, 1], ".", color="tab:red", ms=3,
                label="collision avoidance drives")  # fmt: skip
    ax.plot(*result.pose[0, :2], "o", color="tab:green", label="start")
    x, y, theta = result.pose[-1]
    corners = np.array([(-1, -1), (1, -1), (1, 1), (-1, 1), (-1, -1)]) * np.array([0.55, 0.325])
    c, s = np.cos(theta), np.sin(theta)
    ax.plot(x + c * corners[:, 0] - s * corners[:, 1], y + s * corners[:, 0] + c * corners[:, 1],
            color="black", lw=1.2, label="final footprint")  # fmt: skip
    ax.set_title(f"{name}: {result.reason}, {result.time[-1]:.1f} s, contacts {len(sim.contacts)}")
    ax.legend(fontsize=7, loc="best")
    path = directory / f"behavior_{name}.png"
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _fly(world, legs, start, behavior, safety, spawner):
    if behavior == "doorway_passing":  # its phases are states of the shipped chart
        return fly(world, legs, start, chart=DEFAULT_CHART)
    if spawner is None:
        return fly(world, legs, start, behavior, safety=safety)
    from tests.behaviors import harness

    original = harness.Simulation

    class Tracked(original):
        def __init__(self, *args, **kwargs):
            super().__init__(*args, **kwargs)
            spawner.simulation = self

    harness.Simulation = Tracked
    try:
        return fly(world, legs, start, behavior, safety=safety, time_limit=40, on_tick=spawner)
    finally:
        harness.Simulation = original


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("-o", "--output", type=Path, default=Path("docs/figures"))
    args = parser.parse_args()
    args.output.mkdir(parents=True, exist_ok=True)
    for name in RUNS:
        print(f"wrote {draw(name, args.output)}")


if __name__ == "__main__":
    main()
