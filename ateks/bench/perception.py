"""``ateks bench perception``: a full 640x480 frame through the pipeline, against the paper's
Table II loop (the oracle)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ateks.bench.timing import POSES, median_seconds
from ateks.files.resources import DEFAULT_WORLD
from ateks.perception import (
    PerceptionParams,
    attraction,
    oracle,
    perceive,
    resultant,
    velocity_command,
)
from ateks.sim import Kinect, KinectSpec, compile_obstacles, load_world


def bench_perception(world_path: Path = DEFAULT_WORLD, repeats: int = 100) -> dict[str, float]:
    """A full 640x480 Kinect frame through grid, sectors, forces and (v, w), and the oracle."""
    obstacles = compile_obstacles(load_world(world_path))
    spec = KinectSpec()
    kinect = Kinect(spec, obstacles, np.random.default_rng(0))
    clouds = [kinect.render(pose) for pose in POSES]
    params = PerceptionParams()
    to_robot = spec.mount.camera_to_robot_matrix()
    goal = np.array([3.0, 1.0])

    def frame(i: int) -> tuple[float, float]:
        percept = perceive(clouds[i % len(clouds)], params, to_robot=to_robot)
        return velocity_command(resultant(attraction(goal), percept.repulsion, params), params)

    def oracle_frame(i: int) -> tuple[float, float]:
        cloud = clouds[i % len(clouds)].astype(np.float64)
        robot = cloud @ to_robot[:3, :3].T + to_robot[:3, 3]
        rows = oracle.sector_matrix(
            oracle.grid_matrix(robot.tolist(), params), params, params.d_max
        )
        return oracle.repulsion(rows, params, params.d_max)

    fast = median_seconds(frame, repeats)
    slow = median_seconds(oracle_frame, 5, warmup=0)
    return {
        "perception_640x480_ms": fast * 1e3,
        "table2_loop_ms": slow * 1e3,
        "speedup": slow / fast,
        "points_per_frame": float(np.mean([len(c) for c in clouds])),
    }
